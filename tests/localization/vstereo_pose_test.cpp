// Localization from the four posts of the vertical stereo field (localization/vstereo_pose.h):
// eq. (2) and the least-squares pose on exact bearings over the whole carpet, the singular
// circle, noisy bearings against the stated covariance, and the filter on a drive.
#include "omnisim/localization/vstereo_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/core/random.h"

namespace omnisim::localization {
namespace {

// worlds/vertical_stereo_field.yaml: posts at (+-2.010, +-1.000) m on a 5 x 3 m carpet.
const PostRectangle kField{2.010, 1.000};
constexpr double kSigma = 0.005;  // rad, bearing noise of the noisy tests

FourPostBearings Bearings(const Pose2& pose, core::Rng* rng = nullptr, double sigma = kSigma) {
  const auto posts = kField.Posts();
  double b[4];
  for (int i = 0; i < 4; ++i) {
    b[i] =
        BearingTo(pose, posts[static_cast<std::size_t>(i)]) + (rng ? sigma * rng->Normal() : 0.0);
  }
  return {b[0], b[1], b[2], b[3]};
}

double RadiusFromCentre(const Pose2& pose) { return std::hypot(pose.x, pose.y); }

// Poses on a 0.1 m grid over the carpet, yaw varying, none within 5 cm of a post.
std::vector<Pose2> CarpetGrid() {
  std::vector<Pose2> poses;
  int k = 0;
  for (int i = -24; i <= 24; ++i) {
    for (int j = -14; j <= 14; ++j) {
      const Pose2 pose{0.1 * i + 0.013, 0.1 * j + 0.007, WrapAngle(0.7 * k++)};
      bool near_post = false;
      for (const Vec2& post : kField.Posts())
        near_post |= (post - pose.translation()).norm() < 0.05;
      if (!near_post) poses.push_back(pose);
    }
  }
  return poses;
}

bool BeyondShortSide(const Pose2& p) {
  return std::abs(p.x) > kField.half_length && std::abs(p.y) < kField.half_width;
}

TEST(PostAngles, AreTheAnglesBetweenNeighbouringPosts) {
  const PostAngles at_centre = PostAnglesOf(Bearings(Pose2{0.0, 0.0, 0.3}));
  const double end = 2.0 * std::atan(1.0 / 2.010), side = 2.0 * std::atan(2.010 / 1.0);
  EXPECT_NEAR(at_centre.theta1, end, 1e-12);
  EXPECT_NEAR(at_centre.theta3, end, 1e-12);
  EXPECT_NEAR(at_centre.theta2, side, 1e-12);
  EXPECT_NEAR(at_centre.theta4, side, 1e-12);
  const PostAngles up = PostAnglesOf(Bearings(Pose2{0.4, 0.5, -2.0}));
  EXPECT_NEAR(up.theta1 + up.theta2 + up.theta3 + up.theta4, core::kTwoPi, 1e-12);
  EXPECT_GT(up.theta4, up.theta2);  // nearer the side y = +W, which theta4 subtends
}

// Exact bearings: eq. (2) within 1e-6 m (and the heading within 1e-9 rad) wherever it is not
// singular; singular only within 0.45 m of the singular circle and never beyond it. The paper's
// sign rule mirrors Y exactly where the robot is beyond a short side, and only there.
TEST(PaperEq2, ExactOverTheCarpetAwayFromTheSingularCircle) {
  PaperEq2Options predicted;
  predicted.sign_rule = SignRule::kPredicted;
  int solved = 0, singular = 0;
  for (const Pose2& truth : CarpetGrid()) {
    const FourPostBearings bearings = Bearings(truth);
    const PaperFix fix = SolvePaperEq2(kField, bearings, predicted);
    const double off_circle = std::abs(RadiusFromCentre(truth) - kField.SingularRadius());
    EXPECT_FALSE(std::isnan(fix.conditioning));
    if (fix.singular) {
      ++singular;
      EXPECT_FALSE(fix.world_T_robot);
      EXPECT_LT(off_circle, 0.45) << truth.x << " " << truth.y;
      continue;
    }
    ++solved;
    ASSERT_TRUE(fix.world_T_robot);
    EXPECT_LT(PositionDistance(*fix.world_T_robot, truth), 1e-6) << truth.x << " " << truth.y;
    EXPECT_LT(HeadingDistance(*fix.world_T_robot, truth), 1e-9);
    const PaperFix paper = SolvePaperEq2(kField, bearings);
    ASSERT_TRUE(paper.world_T_robot);
    const double mirrored =
        std::hypot(paper.world_T_robot->x - truth.x, paper.world_T_robot->y + truth.y);
    if (BeyondShortSide(truth)) {
      EXPECT_LT(mirrored, 1e-6) << truth.x << " " << truth.y;
    } else {
      EXPECT_LT(PositionDistance(*paper.world_T_robot, truth), 1e-6) << truth.x << " " << truth.y;
    }
  }
  EXPECT_GT(solved, 1000);
  EXPECT_GT(singular, 20);
  EXPECT_LT(singular, (solved + singular) / 4);  // 19 % of the carpet's grid
}

// On the singular circle (away from the posts) and 5 cm either side of it: singular, no pose,
// no NaN anywhere in the result.
TEST(PaperEq2, SingularOnAndNearTheCircle) {
  const double R = kField.SingularRadius();
  const double post_angle = std::atan2(1.0, 2.010);
  for (int k = 0; k < 72; ++k) {
    const double phi = 5.0 * k * core::kDegToRad + 0.01;
    bool near_post = false;
    for (const double a : {post_angle, core::kPi - post_angle}) {
      near_post |= std::abs(WrapAngle(std::abs(WrapAngle(phi)) - a)) < 8.0 * core::kDegToRad;
    }
    if (near_post) continue;
    for (const double dr : {0.0, -0.05, 0.05}) {
      const Pose2 truth{(R + dr) * std::cos(phi), (R + dr) * std::sin(phi), 0.4};
      const PaperFix fix = SolvePaperEq2(kField, Bearings(truth));
      EXPECT_TRUE(fix.singular) << phi << " " << dr << " conditioning " << fix.conditioning;
      EXPECT_FALSE(fix.world_T_robot);
      for (const double v : {fix.conditioning, fix.a1, fix.a3, fix.r1, fix.r3, fix.y_squared}) {
        EXPECT_FALSE(std::isnan(v));
      }
      if (dr == 0.0) {
        EXPECT_NEAR(fix.a1 - fix.a3, 0.0, 1e-9);
        EXPECT_NEAR(fix.a1, 0.0, 1e-9);
      }
    }
  }
  // Non-finite bearings: singular, no pose, infinite conditioning.
  const PaperFix bad = SolvePaperEq2(kField, {NAN, 0.0, 1.0, 2.0});
  EXPECT_TRUE(bad.singular);
  EXPECT_FALSE(bad.world_T_robot);
  EXPECT_TRUE(std::isinf(bad.conditioning));
}

// The conditioning's closed-form derivatives against central differences of eq. (2) as printed:
// moving post a's bearing by h moves theta1 by h, post c's moves theta3 by h. Within 1e-5
// (relative) at poses across the field, and it grows towards the singular circle.
TEST(PaperEq2, ConditioningIsTheDerivativeOfTheIntersection) {
  PaperEq2Options options;
  options.sign_rule = SignRule::kPredicted;
  options.max_conditioning = 1e6;
  const double h = 1e-6, W = kField.half_width;
  for (const Pose2& truth : {Pose2{0.0, 0.0, 0.2}, Pose2{-1.5, 0.3, 1.0}, Pose2{1.1, -0.7, -2.0},
                             Pose2{0.3, 1.3, 0.5}, Pose2{2.35, 0.2, 3.0}, Pose2{-1.9, 0.5, 0.0}}) {
    const FourPostBearings b = Bearings(truth);
    const auto at = [&](double da, double dc) {
      FourPostBearings moved = b;
      moved.a += da;
      moved.c += dc;
      const PaperFix fix = SolvePaperEq2(kField, moved, options);
      EXPECT_TRUE(fix.world_T_robot);
      return Vec2(fix.world_T_robot ? fix.world_T_robot->x : 0.0, fix.y_squared / (2.0 * W));
    };
    Eigen::Matrix2d J;
    J.col(0) = (at(h, 0.0) - at(-h, 0.0)) / (2.0 * h);
    J.col(1) = (at(0.0, h) - at(0.0, -h)) / (2.0 * h);
    const double expected =
        std::sqrt(2.0) * Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues()[0];
    const PaperFix fix = SolvePaperEq2(kField, b, options);
    EXPECT_NEAR(fix.conditioning / expected, 1.0, 1e-5) << truth.x << " " << truth.y;
  }
  double previous = 0.0;
  for (const double r : {1.0, 1.6, 2.0, 2.15, 2.2, 2.23}) {
    const double conditioning =
        SolvePaperEq2(kField, Bearings(Pose2{-r, 0.1, 0.0}), options).conditioning;
    EXPECT_GT(conditioning, previous) << r;
    previous = conditioning;
  }
}

// Broken options throw, naming the key.
TEST(VStereoPose, InvalidOptionsNameTheirKey) {
  const auto message = [](const auto& call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  PaperEq2Options eq2;
  eq2.max_conditioning = -1.0;
  EXPECT_NE(message([&] { SolvePaperEq2(kField, {}, eq2); }).find("max_conditioning"),
            std::string::npos);
  EXPECT_NE(message([&] {
              SolvePaperEq2(PostRectangle{0.0, 1.0}, {});
            }).find("half_length"),
            std::string::npos);
  BearingPoseOptions lsq;
  lsq.bearing_sigma = 0.0;
  EXPECT_NE(message([&] { SolveBearingPose({}, lsq); }).find("bearing_sigma"), std::string::npos);
  BearingFilterOptions filter;
  filter.gate_sigma = NAN;
  EXPECT_NE(message([&] { BearingPoseFilter f(filter); }).find("gate_sigma"), std::string::npos);
}

// The heading from a known position: exact from any post, nothing without posts or from a post.
TEST(VStereoPose, HeadingFromBearings) {
  const Pose2 truth{0.4, -0.3, 2.5};
  const std::vector<PostBearing> all = ToPostBearings(kField, Bearings(truth));
  for (std::size_t n = 1; n <= all.size(); ++n) {
    const std::vector<PostBearing> some(all.begin(), all.begin() + static_cast<long>(n));
    const auto yaw = HeadingFromBearings(truth.translation(), some);
    ASSERT_TRUE(yaw);
    EXPECT_NEAR(WrapAngle(*yaw - truth.yaw), 0.0, 1e-12);
  }
  EXPECT_FALSE(HeadingFromBearings(truth.translation(), {}));
  EXPECT_FALSE(HeadingFromBearings(kField.Posts()[0], all));
  // A start given explicitly is used (and refined to the truth).
  const auto fix = SolveBearingPose(all, {}, std::nullopt, Pose2{0.0, 0.0, 2.0});
  ASSERT_TRUE(fix);
  EXPECT_LT(PositionDistance(fix->world_T_robot, truth), 1e-6);
}

// Noisy bearings (sigma 0.005 rad, seeded) over the carpet where the robot can stand (its
// centre at least 0.25 m from a post: half its 0.40 m footprint and the post's radius): every
// fix eq. (2) gives is within 0.75 m of the truth (no wild jump), fewer than 1 % of them beyond
// four position_sigma; the mean error inside the posts' rectangle is stated. (Within a
// position sigma of a post, eq. (2)'s X can fall on the post's other side, and the sign of Y
// with it: a 2 m mirror jump, which the 0.25 m keeps out.)
TEST(PaperEq2, NoWildJumpsWithNoisyBearings) {
  core::Rng rng(13);
  PaperEq2Options options;
  options.sign_rule = SignRule::kPredicted;
  double worst = 0.0, sum = 0.0;
  int inside = 0, fixes = 0, beyond = 0;
  for (const Pose2& truth : CarpetGrid()) {
    bool near_post = false;
    for (const Vec2& post : kField.Posts()) near_post |= (post - truth.translation()).norm() < 0.25;
    if (near_post) continue;
    for (int trial = 0; trial < 4; ++trial) {
      const PaperFix fix = SolvePaperEq2(kField, Bearings(truth, &rng), options);
      if (!fix.world_T_robot) continue;
      const double e = PositionDistance(*fix.world_T_robot, truth);
      ++fixes;
      beyond += e > 4.0 * fix.position_sigma;
      worst = std::max(worst, e);
      if (std::abs(truth.x) < 1.9 && std::abs(truth.y) < 0.9) {
        sum += e;
        ++inside;
      }
    }
  }
  EXPECT_LT(worst, 0.75);
  EXPECT_LT(beyond, fixes / 100);
  EXPECT_LT(sum / inside, 0.1);
  std::printf(
      "eq. (2), sigma %.3f rad: worst %.3f m, %d of %d fixes beyond 4 position_sigma, "
      "mean inside the posts %.3f m\n",
      kSigma, worst, beyond, fixes, sum / inside);
}

// Exact bearings: the least-squares pose within 1e-6 m from all four posts and from every
// subset of three, everywhere off the singular circle by more than 5 cm.
TEST(BearingPose, ExactFromAnySubsetOfThreeOrMorePosts) {
  const std::vector<std::vector<int>> subsets = {
      {0, 1, 2, 3}, {0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const Pose2& truth : CarpetGrid()) {
    if (std::abs(RadiusFromCentre(truth) - kField.SingularRadius()) < 0.05) continue;
    const std::vector<PostBearing> all = ToPostBearings(kField, Bearings(truth));
    for (const auto& subset : subsets) {
      std::vector<PostBearing> seen;
      for (const int i : subset) seen.push_back(all[static_cast<std::size_t>(i)]);
      const auto fix = SolveBearingPose(seen);
      ASSERT_TRUE(fix);
      EXPECT_LT(PositionDistance(fix->world_T_robot, truth), 1e-6) << truth.x << " " << truth.y;
      EXPECT_LT(HeadingDistance(fix->world_T_robot, truth), 1e-6);
      EXPECT_TRUE(fix->converged);
    }
  }
  EXPECT_FALSE(SolveBearingPose({}));
  EXPECT_FALSE(SolveBearingPose({{Vec2(1, 0), 0.0}, {Vec2(0, 1), 1.0}}));
}

// On the singular circle the bearings of the four posts are the same (up to a common rotation,
// taken by the yaw) from every point of an arc: the pose is unobservable along the circle. The
// least-squares pose fits the bearings exactly somewhere on the circle, and its covariance says
// the position is unknown along it; with a prior (the odometry's) it is right again.
TEST(BearingPose, OnTheSingularCircleTheCovarianceShowsTheUnobservableDirection) {
  const double R = kField.SingularRadius();
  for (const double phi_deg : {0.0, 10.0, 40.0, 60.0, 90.0, 180.0}) {
    const double phi = phi_deg * core::kDegToRad;
    const Pose2 truth{R * std::cos(phi), R * std::sin(phi), 1.0};
    if (std::abs(truth.y) > 1.5 || std::abs(truth.x) > 2.5) continue;  // off the carpet
    const std::vector<PostBearing> bearings = ToPostBearings(kField, Bearings(truth));
    const auto fix = SolveBearingPose(bearings);
    ASSERT_TRUE(fix);
    EXPECT_LT(fix->rms_residual, 1e-9);
    EXPECT_NEAR(RadiusFromCentre(fix->world_T_robot), R, 1e-6);
    EXPECT_GT(fix->position_sigma_max, 1.0) << phi_deg;
    EXPECT_GT(fix->conditioning, 1e4) << phi_deg;
    // Another point of the same arc gives the same bearings but for the yaw.
    const Pose2 along{R * std::cos(phi + 0.05), R * std::sin(phi + 0.05), 0.0};
    const PostAngles here = PostAnglesOf(Bearings(truth)), there = PostAnglesOf(Bearings(along));
    EXPECT_NEAR(here.theta1, there.theta1, 1e-12);
    EXPECT_NEAR(here.theta2, there.theta2, 1e-12);
    // With a prior of 5 cm and 2 degrees around a pose 4 cm off the truth.
    PosePrior prior;
    prior.world_T_robot = Pose2{truth.x + 0.03, truth.y - 0.03, truth.yaw + 0.01};
    prior.covariance =
        Vec3(0.05 * 0.05, 0.05 * 0.05, std::pow(2.0 * core::kDegToRad, 2)).asDiagonal();
    const auto with_prior = SolveBearingPose(bearings, {}, prior);
    ASSERT_TRUE(with_prior);
    EXPECT_LT(PositionDistance(with_prior->world_T_robot, truth), 0.045);
    EXPECT_LT(with_prior->position_sigma_max, 0.05);
    EXPECT_TRUE(with_prior->observable);
  }
}

// Noisy bearings (sigma 0.005 rad, 400 seeded draws per pose): the normalized error squared of
// the least-squares pose averages 3 within 0.45 at poses across the field, and the mean position
// error is under 3 cm away from the singular circle (6 cm at 9 cm from it).
TEST(BearingPose, NoisyErrorsMatchTheCovariance) {
  core::Rng rng(2026);
  for (const Pose2& truth : {Pose2{0.0, 0.0, 0.0}, Pose2{-1.5, 0.0, 0.5}, Pose2{1.2, -0.8, 3.0},
                             Pose2{-0.5, 1.3, -1.0}, Pose2{2.3, 0.4, 2.0}}) {
    double nees = 0.0, error = 0.0;
    const int n = 400;
    for (int k = 0; k < n; ++k) {
      const auto fix = SolveBearingPose(ToPostBearings(kField, Bearings(truth, &rng)));
      ASSERT_TRUE(fix);
      Vec3 e = fix->world_T_robot.vector() - truth.vector();
      e[2] = WrapAngle(e[2]);
      nees += e.dot(fix->covariance.inverse() * e);
      error += PositionDistance(fix->world_T_robot, truth);
    }
    EXPECT_NEAR(nees / n, 3.0, 0.45) << truth.x << " " << truth.y;
    // (2.3, 0.4) is 9 cm outside the singular circle: 4.7 cm mean error, which the NEES shows
    // the covariance knows.
    const bool near_circle = std::abs(RadiusFromCentre(truth) - kField.SingularRadius()) < 0.2;
    EXPECT_LT(error / n, near_circle ? 0.06 : 0.03) << truth.x << " " << truth.y;
  }
}

// The filter on the paper's drive, (-1.5, 0) to (1.5, 0) in 7 s at 10 Hz, with odometry 3 % long
// and turning 0.02 rad/m: with the bearings (sigma 0.005 rad, seeded) it ends within 3 cm and
// its normalized error squared stays bounded; dead reckoning alone ends more than 8 cm off with a
// covariance that only grows. A bearing 0.5 rad off is gated out.
TEST(BearingPoseFilter, DriveAcrossTheField) {
  core::Rng rng(7);
  const int steps = 70;
  const double step = 3.0 / steps;
  const Pose2 start{-1.5, 0.0, 0.0};
  const Mat3 start_covariance = Vec3(1e-4, 1e-4, 1e-4).asDiagonal();
  BearingPoseFilter fused, dead;
  fused.Initialise(start, start_covariance);
  dead.Initialise(start, start_covariance);
  double max_nees = 0.0;
  int rejected = 0;
  for (int k = 1; k <= steps; ++k) {
    const Pose2 truth{-1.5 + step * k, 0.0, 0.0};
    const Pose2 odometry{1.03 * step, 0.0, 0.02 * step};
    const double previous_trace = dead.covariance().trace();
    fused.Predict(odometry);
    dead.Predict(odometry);
    EXPECT_GT(dead.covariance().trace(), previous_trace);
    std::vector<PostBearing> bearings = ToPostBearings(kField, Bearings(truth, &rng));
    if (k == 35) bearings[2].bearing += 0.5;
    rejected += fused.UpdateBearings(bearings).rejected;
    Vec3 e = fused.world_T_robot().vector() - truth.vector();
    e[2] = WrapAngle(e[2]);
    max_nees = std::max(max_nees, e.dot(fused.covariance().inverse() * e));
  }
  const Pose2 goal{1.5, 0.0, 0.0};
  EXPECT_LT(PositionDistance(fused.world_T_robot(), goal), 0.03);
  EXPECT_GT(PositionDistance(dead.world_T_robot(), goal), 0.08);
  EXPECT_GT(dead.covariance().trace(), 10.0 * fused.covariance().trace());
  EXPECT_LT(max_nees, 16.3);  // chi-square 3 dof, 99.9 %
  EXPECT_EQ(rejected, 1);
  EXPECT_THROW(BearingPoseFilter().Predict(Pose2{}), std::logic_error);
}

// A drive along the singular circle beyond the short side x = -L (from 168 to 192 degrees
// around the centre; nearer post a or b, at 206.4 and 153.6 degrees, the singularity thins): eq.
// (2) is singular at every step and the least-squares pose's covariance says it is unknown along
// the circle, while the filter, whose odometry bridges that direction, stays within 6 cm. A pose
// fix 1 m off is gated out; the truth's is taken.
TEST(BearingPoseFilter, DriveAlongTheSingularCircle) {
  core::Rng rng(11);
  const double R = kField.SingularRadius();
  const auto truth_at = [&](double phi) {
    return Pose2{R * std::cos(phi), R * std::sin(phi), WrapAngle(phi - core::kHalfPi)};
  };
  const double phi0 = 168.0 * core::kDegToRad, phi1 = 192.0 * core::kDegToRad;
  const int steps = 60;
  BearingPoseFilter filter;
  filter.Initialise(truth_at(phi0), Vec3(1e-4, 1e-4, 1e-4).asDiagonal());
  Pose2 previous = truth_at(phi0);
  for (int k = 1; k <= steps; ++k) {
    const Pose2 truth = truth_at(phi0 + (phi1 - phi0) * k / steps);
    Pose2 odometry = Between(previous, truth);
    odometry.x *= 1.03;
    odometry.yaw += 0.002;
    previous = truth;
    filter.Predict(odometry);
    const FourPostBearings bearings = Bearings(truth, &rng);
    EXPECT_TRUE(SolvePaperEq2(kField, bearings).singular) << k;
    const auto lsq = SolveBearingPose(ToPostBearings(kField, bearings));
    ASSERT_TRUE(lsq);
    EXPECT_LT(lsq->rms_residual, 3.0 * kSigma) << k;  // it fits the bearings...
    EXPECT_GT(lsq->position_sigma_max, 0.3)
        << k << " at " << lsq->world_T_robot.x << " " << lsq->world_T_robot.y << " r "
        << RadiusFromCentre(lsq->world_T_robot) << " err "
        << PositionDistance(lsq->world_T_robot, truth) << " rms " << lsq->rms_residual;
    filter.UpdateBearings(ToPostBearings(kField, bearings));
    EXPECT_LT(PositionDistance(filter.world_T_robot(), truth), 0.06) << k;
  }
  const Pose2 end = truth_at(phi1);
  const Mat3 fix_covariance = Vec3(1e-4, 1e-4, 1e-4).asDiagonal();
  EXPECT_FALSE(filter.UpdatePose(Pose2{end.x + 1.0, end.y, end.yaw}, fix_covariance));
  EXPECT_TRUE(filter.UpdatePose(end, fix_covariance));
  EXPECT_LT(PositionDistance(filter.world_T_robot(), end), 0.02);
}

}  // namespace
}  // namespace omnisim::localization
