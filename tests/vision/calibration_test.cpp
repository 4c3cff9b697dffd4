// Calibration without interaction: the centre and rim radius of a synthetic rim image (an
// antialiased textured disc on black, cut by the image border, with dark robots at the rim
// and a dark blind centre) within 0.5 px, and of a synthetic frame of the paper's camera.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/vision/calibration.h"
#include "vision_fixtures.h"

namespace omnisim::vision {
namespace {

// Drawn 8 times larger, then shrunk with pixel-area averaging: an exactly antialiased edge.
cv::Mat RimImage(double cx, double cy, double radius, double inner, bool robots) {
  const int k = 8;
  cv::Mat big(240 * k, 320 * k, CV_8UC3, cv::Scalar::all(0));
  auto at = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x + 0.5) * k - 0.5)),
                     static_cast<int>(std::lround((y + 0.5) * k - 0.5)));
  };
  cv::circle(big, at(cx, cy), static_cast<int>(std::lround(radius * k)), cv::Scalar(90, 160, 70),
             cv::FILLED);
  // Texture: a few bright and dark patches inside the mirror.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 60; ++i) {
    const double r = (0.2 + 0.7 * std::abs(u(rng))) * radius, a = core::kPi * u(rng);
    cv::circle(big, at(cx + r * std::cos(a), cy + r * std::sin(a)), 6 * k,
               cv::Scalar(40 + 100 * std::abs(u(rng)), 200 * std::abs(u(rng)), 220), cv::FILLED);
  }
  if (robots) {  // black robots standing at the rim
    for (double a : {0.3, 2.0, -2.4}) {
      cv::circle(big, at(cx + (radius - 4) * std::cos(a), cy + (radius - 4) * std::sin(a)),
                 9 * k, cv::Scalar::all(5), cv::FILLED);
    }
  }
  if (inner > 0) cv::circle(big, at(cx, cy), static_cast<int>(std::lround(inner * k)), cv::Scalar::all(0), cv::FILLED);
  cv::Mat small;
  cv::resize(big, small, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  return small;
}

TEST(EstimateImageCircle, FindsTheRimWithinHalfAPixel) {
  struct Case { double cx, cy, radius, inner; bool robots; } cases[] = {
      {167.0, 127.0, 112.0, 8.0, false},  // the paper's: the rim touches the bottom border
      {167.3, 126.6, 111.7, 8.0, true},
      {160.8, 119.4, 104.2, 0.0, true},
      {171.2, 131.9, 118.4, 12.0, false},  // cut by the top and bottom borders
  };
  for (const Case& c : cases) {
    const auto estimate = EstimateImageCircle(RimImage(c.cx, c.cy, c.radius, c.inner, c.robots));
    ASSERT_TRUE(estimate);
    std::printf("rim (%.1f, %.1f) r %.1f: found (%.3f, %.3f) r %.3f, inner %.2f, %d of %d points\n",
                c.cx, c.cy, c.radius, estimate->circle.cx, estimate->circle.cy,
                estimate->circle.outer_radius, estimate->circle.inner_radius, estimate->inliers,
                estimate->edge_points);
    EXPECT_NEAR(estimate->circle.cx, c.cx, 0.5);
    EXPECT_NEAR(estimate->circle.cy, c.cy, 0.5);
    EXPECT_NEAR(estimate->circle.outer_radius, c.radius, 0.5);
    if (c.inner > 0) {
      EXPECT_NEAR(estimate->circle.inner_radius, c.inner, 0.75);
    } else {
      EXPECT_EQ(estimate->circle.inner_radius, 0.0);
    }
  }
}

TEST(EstimateImageCircle, FindsTheSunCamerasRingInARenderedFrame) {
  const auto frame = testing::Frame({-1.0, 0.5, 0.4}, localization::Vec2(0.0, 0.0));
  const auto estimate = EstimateImageCircle(frame.bgr);
  ASSERT_TRUE(estimate);
  const ImageCircle truth = CylindricalProjection::RingOf(testing::SunCamera());
  std::printf("rendered frame: (%.3f, %.3f) r %.3f inner %.3f; truth (%.1f, %.1f) r %.3f inner %.3f\n",
              estimate->circle.cx, estimate->circle.cy, estimate->circle.outer_radius,
              estimate->circle.inner_radius, truth.cx, truth.cy, truth.outer_radius, truth.inner_radius);
  EXPECT_NEAR(estimate->circle.cx, truth.cx, 0.5);
  EXPECT_NEAR(estimate->circle.cy, truth.cy, 0.5);
  EXPECT_NEAR(estimate->circle.outer_radius, truth.outer_radius, 0.5);
  EXPECT_NEAR(estimate->circle.inner_radius, truth.inner_radius, 0.75);
}

TEST(EstimateImageCircle, NothingToFindInAUniformImage) {
  EXPECT_FALSE(EstimateImageCircle(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(128))).has_value());
}

}  // namespace
}  // namespace omnisim::vision
