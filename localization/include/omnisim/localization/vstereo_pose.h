// Localization from the bearings of posts at known positions (seed 002, Sec. 3.1; derivations,
// conventions and thresholds in docs/vstereo_method.md).
//
//   SolvePaperEq2     the paper's eq. (2): four posts a, b, c, d on a rectangle; the circles
//                     through a, b and the robot (centre (a1, 0), radius r1) and through c, d and
//                     the robot ((a3, 0), r3); their intersection (X, +-Y), the sign of Y by the
//                     rule on theta_2 and theta_4; the heading from the bearings. On and near the
//                     singular circle (Fig. 8, the circle through all four posts, where
//                     a1 = a3 = 0 and the two circles coincide) it reports `singular` and no pose.
//   SolveBearingPose  beyond the paper: the least-squares pose (x, y, yaw) from any >= 3 posts'
//                     bearings (Levenberg-Marquardt on wrapped residuals) with its covariance.
//   BearingPoseFilter beyond the paper: an EKF over (x, y, yaw) fusing odometry increments with
//                     the bearings (or a pose fix), each gated.
//
// Frames: world frame of the field (the paper's Sigma_B, metres, z up); robot frame x ahead,
// y left. A bearing is the robot-frame azimuth of a post, atan2(y, x), rad, counter-clockwise.
// The posts' bearings fix the pose only up to the robot's place on a circle through all the
// posts seen (the danger circle of resection; with the four posts of the paper, the singular
// circle): there every bearing method, not only eq. (2), has an unobservable direction, which
// SolveBearingPose's covariance shows and the filter bridges with the odometry.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/pose.h"

namespace omnisim::localization {

// The paper's field: posts a = (-L, -W), b = (-L, +W), c = (+L, +W), d = (+L, -W), world frame,
// L = half_length, W = half_width (2.010 and 1.000 m in the paper and in
// worlds/vertical_stereo_field.yaml). Eq. (2) is written for this layout: a, b on x = -L and
// c, d on x = +L, symmetric about the x axis.
struct PostRectangle {
  double half_length = 0.0;  // m
  double half_width = 0.0;   // m

  std::optional<core::ParamError> Validate() const;  // both finite and > 0
  std::array<Vec2, 4> Posts() const;                 // a, b, c, d, world frame, m
  double SingularRadius() const { return std::hypot(half_length, half_width); }  // m, Fig. 8
};

// Robot-frame bearings of the four posts (rad).
struct FourPostBearings {
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0;
};

// The four angles between neighbouring posts, each the counter-clockwise angle in [0, 2 pi)
// from one post's bearing to the next's (inside the rectangle, the angle X-r-Y of the paper;
// the four sum to 2 pi):
//   theta1 = a-r-b = ccw(b -> a)  (the side x = -L)
//   theta2 = a-r-d = ccw(a -> d)  (the side y = -W)
//   theta3 = c-r-d = ccw(d -> c)  (the side x = +L)
//   theta4 = b-r-c = ccw(c -> b)  (the side y = +W)
// theta1 and theta3 are the paper's; theta2 and theta4 are defined by the side they subtend, so
// that the paper's rule "theta4 >= theta2 then Y >= 0" holds in this file's labelling (the docs
// explain why the paper's own labels, which run the other way round, give the same rule).
struct PostAngles {
  double theta1 = 0.0, theta2 = 0.0, theta3 = 0.0, theta4 = 0.0;  // rad, [0, 2 pi)
};
PostAngles PostAnglesOf(const FourPostBearings& bearings);

// How eq. (2) chooses between its two intersections (X, +Y) and (X, -Y).
enum class SignRule {
  // The paper's: theta4 >= theta2 then Y >= 0. Right inside the rectangle and beyond its long
  // sides (|y| > W), wrong beyond its short sides (|x| > L, |y| < W), where the near post of the
  // side x = -+L makes the other side's angle larger.
  kPaper,
  // Beyond the paper: the candidate whose own four angles are nearest the measured ones (sum of
  // squared wrapped differences). Right everywhere for exact bearings; with noise, unsure only
  // within about a position sigma of the lines y = +-W near the posts.
  kPredicted,
};

struct PaperEq2Options {
  // Singular when `conditioning` exceeds this (m/rad): with bearings good to 0.005 rad, a
  // position sigma of about 0.1 m. docs/vstereo_method.md gives the measure and the band it
  // marks (from about 0.3 m inside to 0.45 m outside the singular circle, thinner near the
  // posts).
  double max_conditioning = 20.0;  // m/rad
  SignRule sign_rule = SignRule::kPaper;
  double bearing_sigma = 0.005;  // rad, for PaperFix::position_sigma only

  std::optional<core::ParamError> Validate() const;
};

struct PaperFix {
  // The pose, nullopt when singular (or the bearings are not finite).
  std::optional<Pose2> world_T_robot;
  bool singular = true;
  // m/rad: sqrt(2) times the largest singular value of d(X, Y^2 / (2 W)) / d(theta1, theta3),
  // the position's sigma per radian of bearing noise (each theta is the difference of two
  // bearings, hence sqrt(2)); Y^2 / (2 W) in place of Y keeps the tangency of the two circles
  // on the x axis (where the map is a fold, not singular) out of the measure. +infinity on the
  // singular circle itself (a3 - a1 = 0), on the lines of the short sides (sin theta = 0) and
  // for non-finite bearings. Never NaN.
  double conditioning = 0.0;
  // m: the position's spread for bearings of options.bearing_sigma, X to first order and |Y|
  // through the square root of Y^2 moved by its first-order spread. Unlike `conditioning` it
  // includes the fold on the x axis, where the two circles touch and |Y| moves as the square
  // root of the noise (0.27 m at (-1.5, 0) for 0.005 rad): weight or gate eq. (2)'s fixes by it.
  // +infinity where `conditioning` is.
  double position_sigma = 0.0;
  PostAngles angles;
  double a1 = 0.0, r1 = 0.0, a3 = 0.0, r3 = 0.0;  // m: the circles (zero when undefined)
  // Y^2 of eq. (2) before its square root; negative when noise keeps the circles from meeting
  // (near the x axis, where they touch), and Y is then 0.
  double y_squared = 0.0;
};

// Eq. (2) from the four bearings. Throws std::invalid_argument on an invalid rectangle or
// options.
PaperFix SolvePaperEq2(const PostRectangle& field, const FourPostBearings& bearings,
                       const PaperEq2Options& options = {});

// One post's bearing, with the post's known position.
struct PostBearing {
  Vec2 world_p_post = Vec2::Zero();  // m
  double bearing = 0.0;              // rad, robot frame
};

// The four posts' bearings as PostBearings, in the order a, b, c, d.
std::vector<PostBearing> ToPostBearings(const PostRectangle& field,
                                        const FourPostBearings& bearings);

// The robot-frame bearing of a world point seen from a pose (rad, (-pi, pi]); 0 for the pose's
// own position.
double BearingTo(const Pose2& world_T_robot, const Vec2& world_p);

// The heading once the position is known: the circular mean over the posts of
// atan2(post - position) - bearing. nullopt without posts or when a post is at the position.
std::optional<double> HeadingFromBearings(const Vec2& world_p_robot,
                                          const std::vector<PostBearing>& bearings);

// A Gaussian prior on the pose (the odometry's prediction, say), for SolveBearingPose.
struct PosePrior {
  Pose2 world_T_robot;
  Mat3 covariance = Mat3::Identity();  // m^2, rad^2; symmetric positive definite
};

struct BearingPoseOptions {
  double bearing_sigma = 0.005;  // rad, each bearing's standard deviation
  int max_iterations = 50;
  double step_tolerance = 1e-12;  // stop when the step's norm (m, rad) is below this
  // Information below this (per m^2 or rad^2) counts as none: the covariance's variances are
  // capped at its inverse (1e6: sigma 1000 m), finite where a direction is unobservable.
  double min_information = 1e-6;

  std::optional<core::ParamError> Validate() const;
};

struct BearingPoseFix {
  Pose2 world_T_robot;
  // m^2, rad^2: the inverse of the information J^T J / sigma^2 (plus the prior's), its
  // eigenvalues below min_information raised to it.
  Mat3 covariance = Mat3::Identity();
  double position_sigma_max = 0.0;  // m, sqrt of the largest eigenvalue of the position block
  // sqrt(largest / smallest eigenvalue) of the information (x, y in m, yaw in rad), with the
  // smallest raised to min_information: large where a direction is unobservable.
  double conditioning = 0.0;
  double rms_residual = 0.0;  // rad, of the wrapped bearing residuals
  int iterations = 0;
  bool converged = false;
  bool observable = true;  // false when an eigenvalue of the information was below the floor
};

// The least-squares pose from the bearings (>= 3 without a prior, >= 1 with one). The start is
// `initial` if given, else the prior's mean if given, else the algebraic solution of the
// bearing constraints (each post's direction through the pose, linear in cos yaw, sin yaw and
// the translation; exact for exact bearings off the danger circle). nullopt for too few or
// non-finite bearings, or when no start exists. Throws std::invalid_argument on invalid options.
std::optional<BearingPoseFix> SolveBearingPose(const std::vector<PostBearing>& bearings,
                                               const BearingPoseOptions& options = {},
                                               const std::optional<PosePrior>& prior = std::nullopt,
                                               const std::optional<Pose2>& initial = std::nullopt);

struct BearingFilterOptions {
  // Odometry noise: variances grow linearly with the distance d and rotation |dyaw| of each
  // increment (so they add up the same however the motion is cut into increments).
  double translation_variance_per_metre = 4e-4;  // m^2 / m (2 cm after 1 m)
  double rotation_variance_per_radian = 1e-3;    // rad^2 / rad
  double rotation_variance_per_metre = 1e-4;     // rad^2 / m
  double bearing_sigma = 0.005;                  // rad
  double gate_sigma = 3.5;        // bearing innovations beyond this many sigma are rejected
  double pose_gate_chi2 = 16.27;  // pose fixes beyond this Mahalanobis^2 (3 dof, 99.9 %) too

  std::optional<core::ParamError> Validate() const;
};

struct FilterUpdateCount {
  int accepted = 0;
  int rejected = 0;
};

// An EKF over (x, y, yaw): dead reckoning with Predict alone, corrected by whatever fixes come.
class BearingPoseFilter {
 public:
  // Throws std::invalid_argument when the options are not valid.
  explicit BearingPoseFilter(BearingFilterOptions options = {});

  void Initialise(const Pose2& world_T_robot, const Mat3& covariance);
  bool initialised() const { return initialised_; }

  // The odometry's motion since the last call, robot frame (odom_T_prev^-1 * odom_T_now).
  // Throws std::logic_error before Initialise.
  void Predict(const Pose2& robot_increment);
  // Each bearing in turn, linearised at the current estimate and gated on its innovation.
  FilterUpdateCount UpdateBearings(const std::vector<PostBearing>& bearings);
  // A pose fix (SolveBearingPose's), gated on the squared Mahalanobis distance of its
  // innovation against pose_gate_chi2. True when accepted.
  bool UpdatePose(const Pose2& world_T_robot, const Mat3& covariance);

  const Pose2& world_T_robot() const { return world_T_robot_; }
  const Mat3& covariance() const { return covariance_; }
  const BearingFilterOptions& options() const { return options_; }

 private:
  void RequireInitialised() const;

  BearingFilterOptions options_;
  bool initialised_ = false;
  Pose2 world_T_robot_;
  Mat3 covariance_ = Mat3::Identity();
};

}  // namespace omnisim::localization
