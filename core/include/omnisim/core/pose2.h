// Planar poses and twists: the one SE(2) vocabulary of the physics, the odometry, the
// localizers and the controllers.
//
// Frames and units (docs/physics.md): the world frame is right-handed with z up; lengths in
// metres, times in seconds, angles in radians, counter-clockwise. A robot's base frame sits on
// the floor under its centre with x ahead and y to the left. A pose is named by the frames it
// connects: world_T_robot maps a point p_robot to p_world = world_T_robot * p_robot. Yaws are
// kept in (-pi, pi].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omnisim::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// Wraps an angle into (-pi, pi]; exact (the result differs from `angle` by a multiple of 2 pi
// computed without rounding).
double WrapAngle(double angle);  // rad

// Mean direction of angles (rad), each with a weight; (-pi, pi]. Needs a positive total weight.
double CircularMean(const double* angles, const double* weights, int count);

// A rigid motion of the plane: a rotation by yaw followed by the translation (x, y).
struct Pose2 {
  double x = 0.0;    // m
  double y = 0.0;    // m
  double yaw = 0.0;  // rad, kept in (-pi, pi]

  Vec2 translation() const { return {x, y}; }
  Vec3 vector() const { return {x, y, yaw}; }  // (x, y, yaw)
  static Pose2 FromVector(const Vec3& v);      // wraps the yaw
  // a_T_b * p_b = p_a.
  Vec2 operator*(const Vec2& p) const;
  // a_T_b * b_T_c = a_T_c.
  Pose2 operator*(const Pose2& b_T_c) const;
  Pose2 Inverse() const;
  // The same motion in 3D, with the base frame on the floor (z = 0).
  Eigen::Isometry3d ToIsometry3() const;
};

// a_T_b^-1 * a_T_c = b_T_c: the motion from pose b to pose c, expressed in b.
Pose2 Between(const Pose2& a_T_b, const Pose2& a_T_c);

// Euclidean distance between two poses' positions (m) and absolute heading difference (rad).
double PositionDistance(const Pose2& a, const Pose2& b);
double HeadingDistance(const Pose2& a, const Pose2& b);

// A planar velocity: linear (vx, vy) and angular (omega, about z). The frame its components
// are expressed in is in the variable's name (command_robot, world_v_robot).
struct Twist2 {
  double vx = 0.0;     // m/s
  double vy = 0.0;     // m/s
  double omega = 0.0;  // rad/s
};

// Exact SE(2) exponential: the pose reached after moving with a constant body twist for 1 s
// (pass twist * dt for an increment over dt).
Pose2 ExpSE2(const Twist2& body_increment);

}  // namespace omnisim::core
