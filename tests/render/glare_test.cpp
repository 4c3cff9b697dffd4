// The lens's veiling glare (sensor `glare`, render/src/glare.cpp; docs/rendering.md "Veiling
// glare"): the light above saturation spread as a wide, low halo, against the halo computed
// here from the lamp's pixels and the glare's kernel.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

constexpr double kAmbient = 0.02;
constexpr double kEmission = 10.0;

// A perspective camera 2 m above a grey floor in a dim hall (ambient 0.02, no directional light),
// looking down at one white lamp of emission 10: its radiance is 10.02, its light above
// saturation 9.02; the floor's is 0.5 x 0.02 = 0.01.
scene::Scene GlareScene(const optics::SensorModel& sensor, double emission = kEmission) {
  scene::Scene s;
  s.world.illumination.ambient = static_cast<float>(kAmbient);
  s.world.illumination.directional.clear();
  s.world.primitives.push_back(Box("floor", Vec3(0, 0, -0.05), Vec3(8, 8, 0.1), {0.5f, 0.5f, 0.5f}));
  scene::Primitive lamp;
  lamp.name = "lamp";
  lamp.shape = scene::Shape::kDisc;
  lamp.world_T_body.translation() = Vec3(0.6, 0.4, 0.01);
  lamp.size = Vec3(0.08, 0.08, 0.0);
  lamp.material.colour = {1.0f, 1.0f, 1.0f};
  lamp.material.emission = static_cast<float>(emission);
  s.world.primitives.push_back(lamp);
  scene::SceneCamera camera = DownwardCamera(320, 240, 250.0, 2.0);
  camera.sensor = sensor;
  s.cameras.push_back(camera);
  return s;
}

RenderOutputs RenderGlare(const optics::SensorModel& sensor, double emission = kEmission) {
  Renderer renderer(GlareScene(sensor, emission));
  RenderOutputs out;
  OutputSelection all;
  all.ids = true;
  renderer.Render(0, {}, &out, all, 0);
  return out;
}

TEST(RenderGlare, LiftsTheDarkFloorByTheScatteredLightAboveSaturation) {
  const RenderOutputs ideal = RenderGlare({});
  optics::SensorModel sensor;
  sensor.glare = 0.1;
  sensor.glare_sigma_px = 40.0;
  const RenderOutputs glared = RenderGlare(sensor);
  // The lamp's pixels (its id at the pixel centre): each carries 9.02 above saturation.
  const std::uint16_t lamp_id = 2;  // floor 1, lamp 2 (order of first appearance)
  std::vector<cv::Point> lamp;
  for (int v = 0; v < ideal.ids.rows; ++v) {
    for (int u = 0; u < ideal.ids.cols; ++u) {
      if (ideal.ids.at<std::uint16_t>(v, u) == lamp_id) lamp.emplace_back(u, v);
    }
  }
  // 0.08 m at 2 m, f 250: a disc of radius 10 px.
  ASSERT_NEAR(static_cast<double>(lamp.size()), core::kPi * 100.0, 25.0);
  cv::Point2d centre(0.0, 0.0);
  for (const cv::Point& q : lamp) centre += cv::Point2d(q.x, q.y) * (1.0 / static_cast<double>(lamp.size()));
  const double excess = kAmbient + kEmission - 1.0;
  const double s2 = sensor.glare_sigma_px * sensor.glare_sigma_px;
  // Floor pixels in three rings round the lamp's centre: the lift they get
  // against the halo the lamp's pixels spread, mean over each ring, linear light.
  const double rings[][2] = {{25.0, 45.0}, {45.0, 75.0}, {75.0, 120.0}};
  for (const auto& ring : rings) {
    double measured = 0.0, expected = 0.0;
    int n = 0;
    for (int v = 0; v < ideal.ids.rows; ++v) {
      for (int u = 0; u < ideal.ids.cols; ++u) {
        const double r = std::hypot(u - centre.x, v - centre.y);
        if (r < ring[0] || r >= ring[1] || ideal.ids.at<std::uint16_t>(v, u) != 1) continue;
        const cv::Vec3b a = ideal.colour.at<cv::Vec3b>(v, u), b = glared.colour.at<cv::Vec3b>(v, u);
        measured += SrgbToLinear(b[1]) - SrgbToLinear(a[1]);
        double halo = 0.0;
        for (const cv::Point& q : lamp) {
          const double d2 = (u - q.x) * (u - q.x) + (v - q.y) * (v - q.y);
          halo += std::exp(-0.5 * d2 / s2);
        }
        expected += sensor.glare * excess * halo / (2.0 * core::kPi * s2);
        ++n;
      }
    }
    ASSERT_GT(n, 500);
    measured /= n;
    expected /= n;
    EXPECT_GT(expected, 0.001) << "ring " << ring[0];
    EXPECT_NEAR(measured / expected, 1.0, 0.1) << "ring " << ring[0] << " px: " << measured << " against " << expected;
    std::printf("ring %.0f-%.0f px: lift %.5f, expected %.5f (%.3f)\n", ring[0], ring[1], measured, expected,
                measured / expected);
  }
  // The lamp's saturated pixels stay saturated.
  int saturated = 0;
  for (const cv::Point& q : lamp) {
    if (ideal.colour.at<cv::Vec3b>(q)[1] < 255) continue;
    ++saturated;
    ASSERT_EQ(glared.colour.at<cv::Vec3b>(q)[1], 255);
  }
  EXPECT_GT(saturated, 250);
}

TEST(RenderGlare, LightBelowSaturationScattersNothing) {
  optics::SensorModel sensor;
  sensor.glare = 0.2;
  sensor.glare_sigma_px = 40.0;
  // Emission 0.9: the lamp's radiance 0.92, below saturation.
  const RenderOutputs ideal = RenderGlare({}, 0.9);
  const RenderOutputs glared = RenderGlare(sensor, 0.9);
  cv::Mat diff;
  cv::absdiff(ideal.colour, glared.colour, diff);
  double worst = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LE(worst, 1.0);  // the linear image's half floats against the direct encoding
}

TEST(RenderGlare, TheSameFrameTwiceGivesTheSameBytes) {
  optics::SensorModel sensor;
  sensor.glare = 0.05;
  sensor.noise_sigma = 2.0;
  sensor.bloom = 0.3;
  const RenderOutputs a = RenderGlare(sensor), b = RenderGlare(sensor);
  ASSERT_EQ(a.colour.size(), b.colour.size());
  EXPECT_EQ(std::memcmp(a.colour.data, b.colour.data, a.colour.total() * a.colour.elemSize()), 0);
}

TEST(RenderGlare, TheKeysRulesNameThem) {
  optics::SensorModel s;
  s.glare = 0.3;
  ASSERT_TRUE(optics::SensorModel::Validate(s));
  EXPECT_EQ(optics::SensorModel::Validate(s)->key, "sensor.glare");
  s.glare = 0.05;
  s.glare_sigma_px = 10.0;
  ASSERT_TRUE(optics::SensorModel::Validate(s));
  EXPECT_EQ(optics::SensorModel::Validate(s)->key, "sensor.glare_sigma_px");
}

}  // namespace
}  // namespace omnisim::render
