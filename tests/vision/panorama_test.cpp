// The cylindrical projection's lookup table: the paper's data reduction, every column at its
// azimuth and every row at its radius (or elevation), checked on an image drawn with the
// camera model, and the orientation conventions.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/vision/panorama.h"
#include "vision_fixtures.h"

namespace omnisim::vision {
namespace {

using testing::SunCamera;

// An image whose every pixel holds what the camera model says about its ray: cos and sin of
// its azimuth, its elevation (rad) and its radius from the principal point (px).
cv::Mat RayImage(const optics::Camera& camera, double cx, double cy) {
  cv::Mat image(camera.image().height, camera.image().width, CV_32FC4, cv::Scalar::all(0));
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const auto ray = camera.Unproject(optics::Vec2(u, v));
      if (!ray) continue;
      const auto& d = ray->direction;
      const double azimuth = std::atan2(d.y(), d.x());
      image.at<cv::Vec4f>(v, u) =
          cv::Vec4f(static_cast<float>(std::cos(azimuth)), static_cast<float>(std::sin(azimuth)),
                    static_cast<float>(std::atan2(d.z(), std::hypot(d.x(), d.y()))),
                    static_cast<float>(std::hypot(u - cx, v - cy)));
    }
  }
  return image;
}

TEST(CylindricalProjection, ThePapersDataReduction) {
  const auto small = CylindricalProjection::FromCircle({167, 127, 8, 112}, {320, 240},
                                                       PaperPanoramaSize({320, 240}));
  EXPECT_EQ(small.size().width, 360);
  EXPECT_EQ(small.size().height, 104);
  EXPECT_DOUBLE_EQ(small.data_ratio(), 0.4875);  // "48.75 % of the original image size"
  const auto large = CylindricalProjection::FromCircle({334, 254, 16, 226}, {640, 480},
                                                       PaperPanoramaSize({640, 480}));
  EXPECT_EQ(large.size().height, 210);
  EXPECT_NEAR(large.data_ratio(), 0.246, 0.0005);  // "(24.6 %)"
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(10, 20, 30)), panorama;
  large.Apply(image, &panorama);
  EXPECT_EQ(panorama.cols, 360);
  EXPECT_EQ(panorama.rows, 210);
}

TEST(CylindricalProjection, TheRingOfTheSunCamera) {
  const ImageCircle ring = CylindricalProjection::RingOf(SunCamera());
  EXPECT_DOUBLE_EQ(ring.cx, 167.0);
  EXPECT_DOUBLE_EQ(ring.cy, 127.0);
  // cameras/sun2004_conical.yaml: blind tip at "8 px" (7.81), rim at 112 px: the 104 rows.
  EXPECT_NEAR(ring.inner_radius, 7.81, 0.01);
  EXPECT_NEAR(ring.outer_radius, 112.0, 0.15);
}

// Every panorama pixel of the paper's table sees the ray of its column's azimuth (within
// 0.5 degrees) at its row's radius (within 0.5 px).
TEST(CylindricalProjection, ColumnsAreAzimuthsAndRowsAreRadii) {
  const ImageCircle ring = CylindricalProjection::RingOf(SunCamera());
  const auto projection = CylindricalProjection::FromCircle(ring, {320, 240}, {360, 104});
  cv::Mat panorama;
  projection.Apply(RayImage(SunCamera(), ring.cx, ring.cy), &panorama);
  double worst_azimuth = 0.0, worst_radius = 0.0;
  // The outermost and innermost rows interpolate with the masked border: skip them.
  for (int i = 1; i < panorama.rows - 1; ++i) {
    for (int j = 0; j < panorama.cols; ++j) {
      const cv::Vec4f p = panorama.at<cv::Vec4f>(i, j);
      const double azimuth = std::atan2(p[1], p[0]);
      worst_azimuth = std::max(worst_azimuth, std::abs(std::remainder(
                                                  azimuth - projection.ColumnAzimuth(j + 0.5), 2 * core::kPi)));
      worst_radius = std::max(worst_radius, std::abs(p[3] - projection.RowRadius(i + 0.5)));
    }
  }
  std::printf("paper table: worst azimuth error %.4f deg, radius error %.4f px\n",
              worst_azimuth / core::kDegToRad, worst_radius);
  EXPECT_LT(worst_azimuth, 0.5 * core::kDegToRad);
  EXPECT_LT(worst_radius, 0.5);
  // Row i's centre is at radius outer - (i + 0.5) (outer - inner) / H: 1 px per row here.
  EXPECT_NEAR(projection.RowRadius(0.5), ring.outer_radius - 0.5 * (ring.outer_radius - ring.inner_radius) / 104, 1e-12);
  EXPECT_EQ(projection.RadialIndex(103), 1);
  EXPECT_EQ(projection.RadialIndex(0), 104);
}

// The model's table: rows evenly spaced in elevation.
TEST(CylindricalProjection, FromTheCameraRowsAreElevations) {
  const ImageCircle ring = CylindricalProjection::RingOf(SunCamera());
  const auto projection = CylindricalProjection::FromCamera(SunCamera(), ring.inner_radius + 0.01,
                                                            ring.outer_radius - 0.01, {360, 104});
  cv::Mat panorama;
  projection.Apply(RayImage(SunCamera(), ring.cx, ring.cy), &panorama);
  double worst_azimuth = 0.0, worst_elevation = 0.0;
  for (int i = 1; i < panorama.rows - 1; ++i) {
    for (int j = 0; j < panorama.cols; ++j) {
      const cv::Vec4f p = panorama.at<cv::Vec4f>(i, j);
      worst_azimuth = std::max(worst_azimuth, std::abs(std::remainder(
          std::atan2(p[1], p[0]) - projection.ColumnAzimuth(j + 0.5), 2 * core::kPi)));
      worst_elevation = std::max(worst_elevation, std::abs(p[2] - *projection.RowElevation(i + 0.5)));
    }
  }
  // The elevations: -39.8 degrees at the blind tip (-39.7 at 8 px, docs/seed_cameras.md),
  // +7.5 at the rim.
  EXPECT_NEAR(*projection.RowElevation(104.0) / core::kDegToRad, -39.8, 0.1);
  EXPECT_NEAR(*projection.RowElevation(0.0) / core::kDegToRad, 7.5, 0.1);
  // How far the paper's rows (linear in radius) are from the model's (linear in elevation).
  const auto paper = CylindricalProjection::FromCircle(ring, {320, 240}, {360, 104});
  double worst_row_radius = 0.0;
  for (int i = 0; i < 104; ++i) {
    worst_row_radius = std::max(worst_row_radius,
                                std::abs(projection.RowRadius(i + 0.5) - paper.RowRadius(i + 0.5)));
  }
  std::printf("model table: worst azimuth error %.4f deg, elevation error %.4f deg; "
              "rows differ from the paper's by up to %.2f px\n",
              worst_azimuth / core::kDegToRad, worst_elevation / core::kDegToRad, worst_row_radius);
  EXPECT_LT(worst_azimuth, 0.5 * core::kDegToRad);
  // Half a row is 0.23 degrees; the rest is bilinear sampling of a non-linear image and
  // cv::remap's 1/32 px fixed point near the centre.
  EXPECT_LT(worst_elevation, 0.3 * core::kDegToRad);
  EXPECT_GT(worst_row_radius, 1.0);  // the two tables do differ
}

// A point projected by the model lands in the column of its azimuth and the row of its radius.
TEST(CylindricalProjection, ProjectedPointsLandInTheirColumnAndRow) {
  const ImageCircle ring = CylindricalProjection::RingOf(SunCamera());
  const auto projection = CylindricalProjection::FromCircle(ring, {320, 240}, {360, 104});
  for (double azimuth_deg = -179.0; azimuth_deg < 180.0; azimuth_deg += 7.3) {
    const double a = azimuth_deg * core::kDegToRad;
    const auto px = SunCamera().Project(optics::Vec3(3.0 * std::cos(a), 3.0 * std::sin(a), -0.6));
    ASSERT_TRUE(px);
    const double radius = std::hypot(px->x() - ring.cx, px->y() - ring.cy);
    const double column = projection.AzimuthColumn(a);
    const double row = (ring.outer_radius - radius) * 104 / (ring.outer_radius - ring.inner_radius);
    const cv::Point2d back = projection.SourcePixel(column, row);
    EXPECT_NEAR(back.x, px->x(), 1e-6);
    EXPECT_NEAR(back.y, px->y(), 1e-6);
    EXPECT_NEAR(projection.ColumnAzimuth(column), a, 1e-12);
  }
}

// Azimuth 0 (sensor +x, the robot's front) is the middle of the panorama; +y (the robot's
// left, drawn below the centre in the omni image) is three quarters along.
TEST(CylindricalProjection, Orientation) {
  const auto projection = CylindricalProjection::FromCircle({167, 127, 8, 112}, {320, 240});
  EXPECT_DOUBLE_EQ(projection.AzimuthColumn(0.0), 180.0);
  EXPECT_DOUBLE_EQ(projection.AzimuthColumn(core::kPi / 2), 270.0);
  EXPECT_DOUBLE_EQ(projection.AzimuthColumn(-core::kPi / 2), 90.0);
  EXPECT_DOUBLE_EQ(projection.ColumnAzimuth(0.0), -core::kPi);
  cv::Mat image(240, 320, CV_8UC1, cv::Scalar(0)), panorama;
  cv::circle(image, {167, 127 + 60}, 3, 255, cv::FILLED);  // below the centre: sensor +y
  projection.Apply(image, &panorama);
  const cv::Moments m = cv::moments(panorama, false);
  EXPECT_NEAR(m.m10 / m.m00 + 0.5, 270.0, 0.5);
  EXPECT_NEAR(projection.RowRadius(m.m01 / m.m00 + 0.5), 60.0, 0.5);
}

TEST(CylindricalProjection, RejectsBadRings) {
  EXPECT_THROW(CylindricalProjection::FromCircle({167, 127, 50, 40}, {320, 240}),
               std::invalid_argument);
  EXPECT_THROW(CylindricalProjection::FromCircle({167, 127, 8, 112}, {320, 240}, {0, 104}),
               std::invalid_argument);
}

}  // namespace
}  // namespace omnisim::vision
