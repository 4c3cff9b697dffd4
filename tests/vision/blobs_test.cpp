// Blobs: the +-180 degree seam (paper Fig. 7: a goal split, the ball split), K and E on blobs
// with known answers, and K's rotation invariance in the panorama against the original image
// (paper Fig. 5).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/vision/blobs.h"

namespace omnisim::vision {
namespace {

constexpr std::uint8_t kYellow = static_cast<std::uint8_t>(ColourClass::kGoalYellow);
constexpr std::uint8_t kBall = static_cast<std::uint8_t>(ColourClass::kBall);

CylindricalProjection PaperProjection() {
  return CylindricalProjection::FromCircle({167, 127, 8, 112}, {320, 240}, {360, 104});
}

TEST(ExtractPanoramaBlobs, AGoalSplitAtTheSeamIsOneBlob) {
  cv::Mat labels(104, 360, CV_8UC1, cv::Scalar(0));
  // A goal from column 340 to 369: columns 340..359 and 0..9, rows 30..59.
  labels(cv::Rect(340, 30, 20, 30)).setTo(kYellow);
  labels(cv::Rect(0, 30, 10, 30)).setTo(kYellow);
  const auto blobs = ExtractPanoramaBlobs(labels, ColourClass::kGoalYellow);
  ASSERT_EQ(blobs.size(), 1u);
  const Blob& b = blobs[0];
  EXPECT_TRUE(b.split_at_seam);
  EXPECT_EQ(b.area, 30 * 30);
  EXPECT_DOUBLE_EQ(b.left, 340.0);
  EXPECT_DOUBLE_EQ(b.right, 370.0);
  EXPECT_DOUBLE_EQ(b.centroid_x, 355.0);
  EXPECT_DOUBLE_EQ(b.k(), 1.0);
  // Centre azimuth 355 columns = +175 degrees.
  EXPECT_NEAR(PaperProjection().ColumnAzimuth(b.centroid_x) * 180.0 / core::kPi, 175.0, 1e-9);
  // Without mending: two blobs, the larger one first.
  BlobOptions no_merge;
  no_merge.merge_seam = false;
  const auto halves = ExtractPanoramaBlobs(labels, ColourClass::kGoalYellow, no_merge);
  ASSERT_EQ(halves.size(), 2u);
  EXPECT_EQ(halves[0].area, 600);
  EXPECT_EQ(halves[1].area, 300);
}

TEST(ExtractPanoramaBlobs, TheBallSplitAtTheSeamKeepsItsCentre) {
  const auto projection = PaperProjection();
  for (double centre : {359.2, 0.4, 360.0, 1.7}) {
    cv::Mat labels(104, 360, CV_8UC1, cv::Scalar(0));
    // A disc of radius 4 px drawn with wrap-around: every pixel by its distance.
    const double cy = 70.0;
    for (int i = 0; i < 104; ++i) {
      for (int j = 0; j < 360; ++j) {
        double dx = std::remainder(j + 0.5 - centre, 360.0);
        if (std::hypot(dx, i + 0.5 - cy) <= 4.0) labels.at<std::uint8_t>(i, j) = kBall;
      }
    }
    const auto blobs = ExtractPanoramaBlobs(labels, ColourClass::kBall);
    ASSERT_EQ(blobs.size(), 1u) << centre;
    const double azimuth = projection.ColumnAzimuth(blobs[0].centroid_x);
    const double expected = projection.ColumnAzimuth(centre);
    EXPECT_NEAR(std::remainder(azimuth - expected, 2 * core::kPi) * 180.0 / core::kPi, 0.0, 0.5) << centre;
    EXPECT_NEAR(blobs[0].k(), core::kPi / 4.0, 0.1);
  }
}

TEST(ExtractPanoramaBlobs, JoinsDiagonallyAcrossTheSeam) {
  cv::Mat labels(104, 360, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(355, 10, 5, 10)).setTo(kBall);  // rows 10..19
  labels(cv::Rect(0, 20, 5, 10)).setTo(kBall);    // rows 20..29: touches only diagonally
  EXPECT_EQ(ExtractPanoramaBlobs(labels, ColourClass::kBall).size(), 1u);
  labels(cv::Rect(0, 20, 5, 1)).setTo(0);         // now a row apart
  EXPECT_EQ(ExtractPanoramaBlobs(labels, ColourClass::kBall).size(), 2u);
}

TEST(ExtractPanoramaBlobs, DropsNoise) {
  cv::Mat labels(104, 360, CV_8UC1, cv::Scalar(0));
  labels.at<std::uint8_t>(50, 50) = kBall;
  labels(cv::Rect(100, 50, 3, 3)).setTo(kBall);
  BlobOptions options;
  options.min_area = 3;
  const auto blobs = ExtractPanoramaBlobs(labels, ColourClass::kBall, options);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].area, 9);
}

// K = A / (w h) and E = r (theta_r - theta_l) / 180 with r = H - bottom row.
TEST(BlobShape, KAndEOfKnownBlobs) {
  const auto projection = PaperProjection();
  cv::Mat labels(104, 360, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(100, 30, 30, 50)).setTo(kYellow);  // columns 100..129, rows 30..79
  // A right triangle in columns 200..239, rows 40..79: half its box.
  for (int i = 0; i < 40; ++i) labels(cv::Rect(200, 40 + i, i + 1, 1)).setTo(kYellow);
  const auto blobs = ExtractPanoramaBlobs(labels, ColourClass::kGoalYellow);
  ASSERT_EQ(blobs.size(), 2u);
  const Blob& rect = blobs[0];
  EXPECT_DOUBLE_EQ(rect.k(), 1.0);
  EXPECT_EQ(rect.bottom_row(), 79);
  EXPECT_DOUBLE_EQ(EigenArea(rect, projection), 25.0 * 30.0 / 180.0);  // r = 104 - 79
  const Blob& triangle = blobs[1];
  EXPECT_NEAR(triangle.k(), 820.0 / 1600.0, 1e-12);  // 1 + 2 + ... + 40 of 40 x 40
  EXPECT_DOUBLE_EQ(EigenArea(triangle, projection), 25.0 * 40.0 / 180.0);
  EXPECT_DOUBLE_EQ(EigenArea(10.0, -20.0, 16.0), 2.0);
}

// A goal is a sector of the ring in the omni image: its box there changes with the robot's
// heading, so K changes; in the panorama it is a rectangle at every heading (paper Fig. 5).
TEST(BlobShape, KIsRotationInvariantInThePanoramaOnly) {
  const auto projection = PaperProjection();
  const ImageCircle circle = projection.circle();
  double k_cp_min = 1.0, k_cp_max = 0.0, k_orig_min = 1.0, k_orig_max = 0.0;
  for (double heading = 0.0; heading < 360.0; heading += 15.0) {
    cv::Mat image(240, 320, CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < 240; ++v) {
      for (int u = 0; u < 320; ++u) {
        const double r = std::hypot(u - circle.cx, v - circle.cy);
        const double a = std::atan2(v - circle.cy, u - circle.cx) * 180.0 / core::kPi;
        const double d = std::remainder(a - heading, 360.0);
        // A 30-degree goal, 40 px tall.
        if (r >= 50.0 && r <= 90.0 && std::abs(d) <= 15.0) image.at<std::uint8_t>(v, u) = kYellow;
      }
    }
    cv::Mat panorama;
    projection.Apply(image, &panorama, cv::INTER_NEAREST);
    const auto pano = ExtractPanoramaBlobs(panorama, ColourClass::kGoalYellow);
    const auto orig = ExtractCircularBlobs(image, ColourClass::kGoalYellow, circle);
    ASSERT_EQ(pano.size(), 1u);
    ASSERT_EQ(orig.size(), 1u);
    k_cp_min = std::min(k_cp_min, pano[0].k());
    k_cp_max = std::max(k_cp_max, pano[0].k());
    k_orig_min = std::min(k_orig_min, orig[0].box.k());
    k_orig_max = std::max(k_orig_max, orig[0].box.k());
    // The circular image's polar description agrees with the panorama's columns.
    EXPECT_NEAR(std::remainder(orig[0].azimuth_centroid * 180.0 / core::kPi - heading, 360.0), 0.0, 0.5);
    EXPECT_NEAR(std::remainder(projection.ColumnAzimuth(pano[0].centroid_x) * 180.0 / core::kPi - heading, 360.0),
                0.0, 0.5);
  }
  std::printf("K over a full turn: panorama %.3f..%.3f, original image %.3f..%.3f\n", k_cp_min,
              k_cp_max, k_orig_min, k_orig_max);
  EXPECT_GT(k_cp_min, 0.9);
  EXPECT_LT(k_cp_max - k_cp_min, 0.1);
  EXPECT_GT(k_orig_max - k_orig_min, 0.2);
}

}  // namespace
}  // namespace omnisim::vision
