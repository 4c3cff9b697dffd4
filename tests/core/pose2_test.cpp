// Planar poses: wrapping, composition, inverse, the motion between two poses, the exponential.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"

namespace omnisim::core {
namespace {

TEST(WrapAngle, KeepsAnglesInMinusPiToPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2.0 * kPi, 1e-15);
}

TEST(CircularMean, AveragesAcrossTheSeam) {
  const double angles[2] = {kPi - 0.1, -kPi + 0.1};
  const double weights[2] = {1.0, 1.0};
  EXPECT_NEAR(std::abs(CircularMean(angles, weights, 2)), kPi, 1e-12);
}

TEST(Pose2, ComposeInverseAndBetweenAreConsistent) {
  const Pose2 a{1.0, -2.0, 0.7}, b{-0.3, 0.4, -2.9};
  const Pose2 ab = a * b;
  const Vec2 p(0.25, -1.5);
  EXPECT_NEAR(((a * b) * p - a * (b * p)).norm(), 0.0, 1e-12);
  const Pose2 identity = a * a.Inverse();
  EXPECT_NEAR(identity.translation().norm(), 0.0, 1e-12);
  EXPECT_NEAR(identity.yaw, 0.0, 1e-12);
  const Pose2 back = Between(a, ab);
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.yaw, b.yaw, 1e-12);
}

// The one WrapAngle replaced two (fmod in sim, remainder in localization): the result must be
// the same bits as the fmod version, so that no run changes.
double FmodWrap(double angle) {
  double wrapped = std::fmod(angle, kTwoPi);
  if (wrapped <= -kPi) wrapped += kTwoPi;
  if (wrapped > kPi) wrapped -= kTwoPi;
  return wrapped;
}

TEST(WrapAngle, SameBitsAsTheFmodFormula) {
  std::mt19937_64 engine(7);
  for (int i = 0; i < 200000; ++i) {
    const double scale = i % 3 == 0 ? 4.0 : (i % 3 == 1 ? 40.0 : 4e6);
    const double a = (static_cast<double>(engine() >> 11) * 0x1.0p-53 - 0.5) * scale;
    ASSERT_EQ(WrapAngle(a), FmodWrap(a)) << "angle " << a;
  }
  for (const double a : {kPi, -kPi, kTwoPi, -kTwoPi, 3.0 * kPi, -3.0 * kPi, 0.0, -0.0}) {
    EXPECT_EQ(WrapAngle(a), FmodWrap(a)) << "angle " << a;
  }
}

TEST(Pose2, ToIsometry3MatchesThePlanarMotion) {
  const Pose2 a_T_b{0.5, -1.25, 2.0};
  const Vec2 p_b(0.3, 0.7);
  const Eigen::Vector3d p_a = a_T_b.ToIsometry3() * Eigen::Vector3d(p_b.x(), p_b.y(), 0.0);
  EXPECT_NEAR((p_a.head<2>() - a_T_b * p_b).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(p_a.z(), 0.0);
  EXPECT_EQ(Pose2::FromVector(a_T_b.vector()).yaw, a_T_b.yaw);
}

TEST(ExpSE2, StraightAndCurvedMotion) {
  const Pose2 straight = ExpSE2({1.5, -0.5, 0.0});
  EXPECT_DOUBLE_EQ(straight.x, 1.5);
  EXPECT_DOUBLE_EQ(straight.y, -0.5);
  EXPECT_DOUBLE_EQ(straight.yaw, 0.0);
  // A quarter circle of radius 1: forward at 1 m/s while turning at pi/2 rad/s for 1 s.
  const Pose2 quarter = ExpSE2({kHalfPi, 0.0, kHalfPi});
  EXPECT_NEAR(quarter.x, 1.0, 1e-12);
  EXPECT_NEAR(quarter.y, 1.0, 1e-12);
  EXPECT_NEAR(quarter.yaw, kHalfPi, 1e-15);
  // Near zero rotation (the series below 1e-9 rad, the closed form above, where 1 - cos loses
  // its digits) the sideways drift y = theta / 2 stays within a nanometre.
  const Pose2 small = ExpSE2({1.0, 0.0, 2e-9});
  const Pose2 tiny = ExpSE2({1.0, 0.0, 5e-10});
  EXPECT_NEAR(small.y, 1e-9, 1e-9);
  EXPECT_NEAR(tiny.y, 2.5e-10, 1e-18);
  EXPECT_NEAR(small.x, 1.0, 1e-15);
}

}  // namespace
}  // namespace omnisim::core
