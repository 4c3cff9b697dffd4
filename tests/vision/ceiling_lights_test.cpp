// Ceiling-light detection (Gamallo et al.) on synthetic IR fisheye frames: spots drawn at known
// sub-pixel positions through cameras/gamallo_fisheye.yaml, noise, a speck and a light near the
// horizon.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/core.hpp>

#include "omnisim/config/camera_file.h"
#include "omnisim/core/math.h"
#include "omnisim/vision/ceiling_lights.h"

namespace omnisim::vision {
namespace {

std::shared_ptr<const optics::Camera> Fisheye() {
  return std::make_shared<const optics::Camera>(
      config::LoadCameraFile(OMNISIM_SOURCE_DIR "/cameras/gamallo_fisheye.yaml"));
}

// A Gaussian spot of `peak` grey levels (clipped at 255) centred at `centre`.
void DrawSpot(cv::Mat* grey, const Eigen::Vector2d& centre, double sigma, double peak) {
  const int r = static_cast<int>(std::ceil(4 * sigma));
  for (int v = static_cast<int>(centre.y()) - r; v <= static_cast<int>(centre.y()) + r; ++v) {
    for (int u = static_cast<int>(centre.x()) - r; u <= static_cast<int>(centre.x()) + r; ++u) {
      if (u < 0 || v < 0 || u >= grey->cols || v >= grey->rows) continue;
      const double d2 = std::pow(u - centre.x(), 2) + std::pow(v - centre.y(), 2);
      const double value = grey->at<std::uint8_t>(v, u) + peak * std::exp(-0.5 * d2 / (sigma * sigma));
      grey->at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::min(255.0, std::round(value)));
    }
  }
}

TEST(CeilingLights, SubPixelCentroidsAndTheHorizonRule) {
  const auto camera = Fisheye();
  CeilingLightOptions options;
  options.max_zenith_deg = 70.0;
  const CeilingLightDetector detector(camera, options);
  ASSERT_TRUE(detector.horizon_radius_px().has_value());
  EXPECT_NEAR(*detector.horizon_radius_px(), camera->Project(Eigen::Vector3d(
                  std::sin(70 * core::kPi / 180), 0, std::cos(70 * core::kPi / 180)))->x() - 319.5, 1e-9);

  cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(10));
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int v = 0; v < grey.rows; ++v) {
    for (int u = 0; u < grey.cols; ++u) {
      grey.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::clamp(10.0 + noise(rng), 0.0, 255.0));
    }
  }
  // Lights at zeniths 5..65 degrees, all azimuths, at sub-pixel positions.
  std::vector<Eigen::Vector2d> truth;
  for (int k = 0; k < 7; ++k) {
    const double zenith = (5.0 + 10.0 * k) * core::kPi / 180.0, azimuth = 0.9 * k + 0.3;
    const auto px = camera->Project(Eigen::Vector3d(std::sin(zenith) * std::cos(azimuth),
                                                    std::sin(zenith) * std::sin(azimuth),
                                                    std::cos(zenith)));
    ASSERT_TRUE(px.has_value());
    truth.push_back(*px);
    DrawSpot(&grey, *px, 1.2 + 0.2 * k, 400.0 - 20 * k);  // saturated cores, like the renders
  }
  // Near the horizon (80 degrees): a real light the rule must set apart.
  const double z80 = 80.0 * core::kPi / 180.0;
  const Eigen::Vector2d low = *camera->Project(Eigen::Vector3d(0, std::sin(z80), std::cos(z80)));
  DrawSpot(&grey, low, 1.5, 300.0);
  // A one-pixel speck.
  grey.at<std::uint8_t>(100, 320) = 250;

  const CeilingLightDetections found = detector.Detect(grey);
  ASSERT_EQ(found.lights.size(), truth.size());
  EXPECT_EQ(found.too_small, 1);
  ASSERT_EQ(found.near_horizon.size(), 1u);
  EXPECT_LT((found.near_horizon[0].pixel - low).norm(), 0.1);
  EXPECT_GT(found.near_horizon[0].zenith, options.max_zenith_deg * core::kPi / 180.0);
  for (const Eigen::Vector2d& t : truth) {
    double best = 1e9;
    const CeilingLight* match = nullptr;
    for (const CeilingLight& light : found.lights) {
      const double d = (light.pixel - t).norm();
      if (d < best) {
        best = d;
        match = &light;
      }
    }
    EXPECT_LT(best, 0.08) << t.transpose();
    ASSERT_TRUE(match->sensor_direction.has_value());
    EXPECT_NEAR(match->sensor_direction->norm(), 1.0, 1e-12);
    EXPECT_GT(match->area, 3);
  }
  // Highest flux first.
  for (std::size_t i = 1; i < found.lights.size(); ++i) {
    EXPECT_GE(found.lights[i - 1].flux, found.lights[i].flux);
  }
  // The same on a BGR copy.
  cv::Mat bgr;
  cv::Mat channels[] = {grey, grey, grey};
  cv::merge(channels, 3, bgr);
  EXPECT_EQ(detector.Detect(bgr).lights.size(), truth.size());
}

TEST(CeilingLights, OptionsAndInputsAreChecked) {
  CeilingLightOptions options;
  options.threshold = 255;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "threshold");
  options = {};
  options.max_area = 1;
  options.min_area = 2;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "max_area");
  options = {};
  options.max_zenith_deg = 0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "max_zenith_deg");
  EXPECT_THROW(CeilingLightDetector(Fisheye(), options), std::invalid_argument);
  EXPECT_THROW(CeilingLightDetector(nullptr, CeilingLightOptions{}), std::invalid_argument);
  const CeilingLightDetector detector(Fisheye(), CeilingLightOptions{});
  EXPECT_THROW(detector.Detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(detector.Detect(cv::Mat(480, 640, CV_32FC1, cv::Scalar(0))), std::invalid_argument);
  // A flooded image is one component, too large to be a lamp.
  const CeilingLightDetections flooded = detector.Detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(200)));
  EXPECT_TRUE(flooded.lights.empty());
  EXPECT_EQ(flooded.too_large, 1);
}

}  // namespace
}  // namespace omnisim::vision
