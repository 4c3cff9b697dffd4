// The ball's motion as the tracker (stuttgart_tracker.h) predicts it: the simulation's ball model
// (sim/ball.h, docs/physics.md "The ball") mirrored as options, without linking sim.
//
//   in the air      a = g - k |v| v,  k = rho Cd pi r^2 / (2 m)        (drag; no Magnus: no spin
//                                                                       in the state)
//   bounce          the centre reaches z = r moving down: v_z' = -e v_z; the tangential velocity
//                   loses min(mu (1 + e) |v_z|, k_I / (1 + k_I) |v_t|) (a friction impulse, at
//                   most what makes a spinless ball roll; k_I = I / (m r^2))
//   on the floor    when |v_z| after a bounce is below bounce_min_speed the ball rolls: z = r,
//                   v_z = 0, a = -c_rr g / (1 + k_I) unit(v_t) - k |v| v, and it stops at 0.
//                   A state slowly falling just above the floor (OnFloor; a filter's) bounces now.
//
// State: world frame, z up, the floor z = 0, x = (p, v) in metres and m/s. Integration by the
// midpoint rule with steps of at most max_step; the Jacobian is propagated with it (the bounce
// map's, without the impact-time term).
#pragma once

#include <optional>

#include <Eigen/Core>

#include "omnisim/core/param_error.h"

namespace omnisim::localization {

using BallState = Eigen::Matrix<double, 6, 1>;      // (p, v), world frame
using BallJacobian = Eigen::Matrix<double, 6, 6>;

struct BallFlightModel {
  double radius = 0.11;            // m          (sim/ball.h, FIFA size 5)
  double mass = 0.43;              // kg         (sim/ball.h)
  double inertia_factor = 2.0 / 3.0;  // I / (m r^2), a thin shell (sim/ball.h)
  double drag_coefficient = 0.25;  // Cd         (sim/ball.h, docs/physics.md)
  double air_density = 1.2;        // kg/m^3     (sim/world.h)
  double gravity = 9.81;           // m/s^2
  double restitution = 0.65;       // ball-carpet (docs/physics.md)
  double friction = 0.5;           // ball-carpet (docs/physics.md)
  double rolling_resistance = 0.12;  // c_rr (docs/physics.md)
  double bounce_min_speed = 0.2;   // m/s: slower impacts do not bounce (Bullet's threshold)
  double max_step = 0.002;         // s, integration step

  std::optional<core::ParamError> Validate() const;

  // k in a_drag = -k |v| v, 1/m.
  double DragFactor() const;
  // True when |v_z| < bounce_min_speed and the centre is less than the height such a hop reaches
  // (v^2 / 2g, 2 mm) above the radius height: rolling, resting, or about to stop bouncing.
  bool OnFloor(const BallState& x) const;
};

// The state dt >= 0 seconds later; with `jacobian`, d(result)/d(x). `bounced` (when given) is
// set when a bounce happened on the way.
BallState PropagateBall(const BallFlightModel& model, const BallState& x, double dt,
                        BallJacobian* jacobian = nullptr, bool* bounced = nullptr);

struct BallEvent {
  double dt = 0.0;                                   // s from the state given
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, the centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world, just before the event
};

// The next touch of the floor (the centre at radius height, moving down) within `horizon`
// seconds, or nullopt (already on the floor, or still in the air at the horizon).
std::optional<BallEvent> PredictLanding(const BallFlightModel& model, const BallState& x,
                                        double horizon = 5.0);
// The first crossing of the vertical plane x = plane_x (world) within `horizon` seconds, bounces
// and rolling included, or nullopt (moving away, stopping short, beyond the horizon). A state
// already on the plane gives dt = 0.
std::optional<BallEvent> PredictPlaneCrossing(const BallFlightModel& model, const BallState& x,
                                              double plane_x, double horizon = 5.0);

}  // namespace omnisim::localization
