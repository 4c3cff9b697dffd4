// The ball's motion as the tracker (stuttgart_tracker.h) predicts it: the simulation's ball model
// (sim/ball.h, docs/physics.md "The ball") mirrored as options, without linking sim.
//
//   in the air      a = g - k |v| v + a_M,  k = rho Cd pi r^2 / (2 m)   (drag, and the Magnus
//                   lift a_M = rho A C_L |v|^2 unit(omega x v) / (2 m), C_L = min(slope S, max),
//                   S = r |omega| / |v|, of sim/ball.h)
//   bounce          the centre reaches z = r moving down: v_z' = -e v_z; the contact point
//                   slides at v_c = v_t + omega x (-r z), and the tangential velocity loses
//                   min(mu (1 + e) |v_z|, k_I / (1 + k_I) |v_c|) along unit(v_c) (a friction
//                   impulse, at most what stops the sliding; k_I = I / (m r^2)), whose angular
//                   impulse turns the spin: d omega = (-z x dv) / (k_I r). A kicked ball without
//                   spin loses 40 % at its first bounce; it then spins as it rolls, and the next
//                   bounces take little off.
//
// The spin omega (world, rad/s) is a parameter the propagation carries, not a state of the
// filter: it starts at what the caller gives (zero: a ball kicked without spin) and changes
// only at bounces and while rolling (omega x (-r z) = -v_t).
//   on the floor    when |v_z| after a bounce is below bounce_min_speed the ball rolls: z = r,
//                   v_z = 0, a = -c_rr g / (1 + k_I) unit(v_t) - k |v| v, and it stops at 0.
//                   A state slowly falling just above the floor (OnFloor; a filter's) bounces now.
//
// State: world frame, z up, the floor z = 0, x = (p, v) in metres and m/s. Integration by the
// midpoint rule with steps of at most max_step; the Jacobian is propagated with it (the bounce
// map's, without the impact-time term).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "omnisim/core/param_error.h"

namespace omnisim::localization {

using BallState = Eigen::Matrix<double, 6, 1>;      // (p, v), world frame
using BallJacobian = Eigen::Matrix<double, 6, 6>;

// A static box the ball bounces off (a goal's post, crossbar or wall, from the field map the
// robot knows), in the world frame: centred at `centre`, turned by `yaw` about z. At contact the
// velocity's component along the contact normal n is reversed and scaled by the restitution,
// v' = v - (1 + e) (v . n) n; the tangential part and the spin are kept.
struct BallObstacle {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     // m
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // m, > 0 each
  double yaw = 0.0;                                     // rad
  double restitution = 0.6;                             // sim/world.h kPostBallRestitution
};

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
  // The share of the tangential velocity (and of the spin) a bounce keeps after the friction
  // impulse; 1: the impulse alone. 0.944: identified from the simulator's ball (Bullet's
  // contact, rolling friction included, takes 5.6 % more off at every bounce of
  // stuttgart_kick's first chip: 0.566 of v_t kept at the first bounce where the impulse alone
  // keeps 0.6, and 0.948, 0.939, 0.944 at the next three, where a ball spinning as it rolls
  // loses next to nothing to the impulse); docs/stuttgart_method.md.
  double bounce_retention = 0.944;
  double magnus_lift_slope = 1.0;  // dC_L/dS (sim/ball.h); 0: no Magnus force
  double magnus_max_lift = 0.35;   // the cap on C_L (sim/ball.h)
  std::vector<BallObstacle> obstacles;  // what the ball bounces off besides the floor

  std::optional<core::ParamError> Validate() const;

  // k in a_drag = -k |v| v, 1/m.
  double DragFactor() const;
  // True when |v_z| < bounce_min_speed and the centre is less than the height such a hop reaches
  // (v^2 / 2g, 2 mm) above the radius height: rolling, resting, or about to stop bouncing.
  bool OnFloor(const BallState& x) const;
};

// The state dt >= 0 seconds later; with `jacobian`, d(result)/d(x) at the given spin.
// `bounced` (when given) is set when a bounce (off the floor or an obstacle) happened on the way. `spin` (when given): the
// spin at x on entry, at the result on return; without it the ball starts without spin.
BallState PropagateBall(const BallFlightModel& model, const BallState& x, double dt,
                        BallJacobian* jacobian = nullptr, bool* bounced = nullptr,
                        Eigen::Vector3d* spin = nullptr);

struct BallEvent {
  double dt = 0.0;                                   // s from the state given
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, the centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world, just before the event
};

// The next touch of the floor (the centre at radius height, moving down) within `horizon`
// seconds, or nullopt (already on the floor, or still in the air at the horizon).
std::optional<BallEvent> PredictLanding(const BallFlightModel& model, const BallState& x,
                                        double horizon = 5.0,
                                        const Eigen::Vector3d& spin = Eigen::Vector3d::Zero());
// The first crossing of the vertical plane x = plane_x (world) within `horizon` seconds, bounces
// and rolling included, or nullopt (moving away, stopping short, beyond the horizon). A state
// already on the plane gives dt = 0.
std::optional<BallEvent> PredictPlaneCrossing(const BallFlightModel& model, const BallState& x,
                                              double plane_x, double horizon = 5.0,
                                              const Eigen::Vector3d& spin = Eigen::Vector3d::Zero());

}  // namespace omnisim::localization
