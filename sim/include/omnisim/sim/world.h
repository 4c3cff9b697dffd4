// The static world the physics sees: a list of primitive colliders given as plain data.
//
// Nothing in sim/ knows a field size: the world-file loader (or a test helper) fills a
// WorldDescription with the floor, goals (posts, crossbar, net), corner posts and walls.
//
// Frames and units: world frame z up, metres; each collider is placed by world_T_body, and its
// shape is described in its body frame, centred on the body origin.
//
// Materials. Bullet combines the coefficients of two touching bodies: restitution and sliding
// friction multiply, rolling friction is r0 * f1 + r1 * f0. The ball's own coefficients are set
// to restitution 1, friction 1, rolling 0, so a collider's Material *is* its contact with the
// ball. Against a robot, the collider's coefficients are multiplied by the robot's.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/core/param_error.h"
#include "omnisim/sim/types.h"

namespace omnisim::sim {

// Contact coefficients of a surface against the ball (see the header comment).
struct Material {
  double restitution = 0.5;         // [0, 1], normal speed out / normal speed in
  double friction = 0.5;            // >= 0, Coulomb sliding friction
  // >= 0, dimensionless c_rr: a ball rolling on this surface feels a resisting torque
  // c_rr * N * r_ball, equivalent to a horizontal force c_rr * N at its centre. A rolling ball
  // of inertia k m r^2 then decelerates at c_rr * g / (1 + k) (docs/physics.md).
  double rolling_resistance = 0.0;
};

// Documented defaults for the Middle Size League field (reasoning in docs/physics.md).
// Carpet against the ball: FIFA turf rebound 0.60-0.85 m from 2 m gives e = 0.55-0.65; MSL's
// thin carpet on a hard floor sits at the top of that range.
inline constexpr double kCarpetBallRestitution = 0.65;
// Carpet against the ball: rubber/PU cover on carpet fibres.
inline constexpr double kCarpetBallFriction = 0.5;
// Carpet rolling resistance: 0.71 m/s^2 for a thin-shell ball, a FIFA ramp roll of 8.3 m
// (FIFA Quality Pro turf: 4-8 m; a flat carpet is at the fast end).
inline constexpr double kCarpetBallRollingResistance = 0.12;
Material CarpetMaterial();
// Goal frame, posts and walls against the ball: painted aluminium / wood boards.
inline constexpr double kPostBallRestitution = 0.6;
inline constexpr double kPostBallFriction = 0.3;
Material PostMaterial();
// Goal net against the ball: it swallows the ball's speed.
inline constexpr double kNetBallRestitution = 0.1;
inline constexpr double kNetBallFriction = 0.8;
Material NetMaterial();

struct BoxShape {
  Vec3 size = Vec3::Zero();  // m, full edge lengths along body x, y, z
};
struct CylinderShape {
  double radius = 0.0;  // m
  double height = 0.0;  // m, along body z, centred on the body origin
};
struct SphereShape {
  double radius = 0.0;  // m
};
// The solid half-space below the body's z = 0 plane (outward normal = body +z).
struct HalfSpaceShape {};

using Shape = std::variant<BoxShape, CylinderShape, SphereShape, HalfSpaceShape>;

enum class ColliderRole {
  kObstacle,  // collides with the ball and the robots (goals, posts, walls)
  kGround,    // the surface the robots drive on: only the ball collides with it; robots are
              // held at z = 0 and their wheels' traction model replaces the contact
};

struct StaticCollider {
  std::string name;  // unique within the world, e.g. "goal_blue.left_post"
  Shape shape;
  Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
  Material material;
  ColliderRole role = ColliderRole::kObstacle;
};

struct WorldDescription {
  std::vector<StaticCollider> colliders;
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  // m/s^2
  double air_density = 1.2;             // kg/m^3, sea level at 20 C; 0 switches air forces off

  // The first broken rule when a value is out of range or a name repeats, or nothing. The key
  // is the field's path, the rule names the collider: {"colliders[3].shape.radius", "cylinder
  // radius must be > 0 (collider 'goal.post')"}.
  std::optional<core::ParamError> Validate() const;
};

}  // namespace omnisim::sim
