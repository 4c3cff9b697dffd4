// The museum's window in the IR-pass fisheye (worlds/museum_domus.yaml; docs/scenes.md
// "Daylight and reflections"): daylight through it at the level its emission predicts, and the
// lamps' mirror images in its glass where a plane mirror puts them (Camera::Project of each
// lamp reflected in the glass's inner face, computed here).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/scene/world_effects.h"
#include "omnisim/scene/world_file.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

const Vec3 kCamera(5.0, -5.0, 1.80);  // scenes/museum_domus.yaml's guide robot, looking up
constexpr double kGlassY = -13.48;    // the window's inner face (box at y -13.49, 0.02 thick)

scene::World Museum() {
  return scene::LoadWorldFile(std::string(OMNISIM_SOURCE_DIR) + "/worlds/museum_domus.yaml");
}

struct Frame {
  RenderOutputs out;
  IdLegend legend;
};

Frame RenderMuseum(const scene::WorldEffects& effects) {
  scene::Scene s;
  s.world = scene::ApplyWorldEffects(Museum(), effects);
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  world_T_sensor.translation() = kCamera;
  scene::SceneCamera camera = StaticCamera(CameraFromFile("gamallo_fisheye.yaml"), world_T_sensor);
  camera.sensor = {};
  camera.sensor.ir_filter = true;
  s.cameras.push_back(camera);
  Renderer renderer(s);
  Frame f;
  OutputSelection all;
  all.ids = true;
  renderer.Render(0, {}, &f.out, all, 0);
  f.legend = renderer.legend();
  return f;
}

double Luma(const Eigen::Vector3f& c) { return 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(); }

// The mean linear radiance (green channel) of the pixels of `name`, 2 px inside its outline.
double MeanOf(const Frame& f, const std::string& name, int* count) {
  const cv::Mat mask = f.out.ids == f.legend.Id(name);
  cv::Mat inner;
  cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  double sum = 0.0;
  *count = 0;
  for (int v = 0; v < inner.rows; ++v) {
    for (int u = 0; u < inner.cols; ++u) {
      if (!inner.at<std::uint8_t>(v, u)) continue;
      sum += SrgbToLinear(f.out.colour.at<cv::Vec3b>(v, u)[1]);
      ++*count;
    }
  }
  return *count ? sum / *count : 0.0;
}

TEST(MuseumDaylight, TheWindowShinesInTheIrImageAtItsEmission) {
  const scene::World world = Museum();
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();
  for (const scene::Primitive& p : world.primitives) {
    if (p.name == "window") colour = p.material.colour;
  }
  // The IR filter (docs/rendering.md): emission x max(luminance, 0.25) + 3 % of the visible
  // luminance; the window faces north, away from the sun: lit by the ambient 0.30 alone.
  const double luma = Luma(colour);
  const double emission = world.illumination.daylight_emission;
  const double night = 0.03 * luma * 0.30;
  const double day = emission * luma + 0.03 * luma * (0.30 + emission);
  int n_night = 0, n_day = 0;
  const double measured_night = MeanOf(RenderMuseum({}), "window", &n_night);
  const double measured_day = MeanOf(RenderMuseum({true, false}), "window", &n_day);
  ASSERT_GT(n_night, 200);
  ASSERT_EQ(n_day, n_night);
  EXPECT_NEAR(measured_night, night, 0.003);
  EXPECT_NEAR(measured_day, day, 0.01);
  std::printf("window in IR: %.4f (predicted %.4f) without daylight, %.4f (%.4f) with it\n", measured_night, night,
              measured_day, day);
  EXPECT_GT(measured_day, 20.0 * measured_night);
}

TEST(MuseumDaylight, TheLampsReflectionsInTheGlassAppearWhereAPlaneMirrorPutsThem) {
  const Frame f = RenderMuseum({false, true});
  const optics::Camera camera = CameraFromFile("gamallo_fisheye.yaml");
  const std::uint16_t id = f.legend.Id("reflection");
  ASSERT_NE(id, IdLegend::kNone);
  const cv::Mat mask = f.out.ids == id;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  // Each lamp reflected in the plane y = kGlassY, and where the line of sight to its image
  // crosses the glass: well inside the pane (x -5..25, z 6..8) it must be seen whole.
  std::vector<Vec2> whole, any;
  const scene::World world = Museum();
  for (const scene::Primitive& lamp : world.primitives) {
    if (lamp.material.emission <= 0.0f) continue;
    const Vec3 p = lamp.world_T_body.translation();
    const Vec3 image(p.x(), 2.0 * kGlassY - p.y(), p.z());
    const double t = (kGlassY - kCamera.y()) / (image.y() - kCamera.y());
    const Vec3 at_glass = kCamera + t * (image - kCamera);
    const std::optional<Vec2> px = camera.Project(image - kCamera);
    if (!px) continue;
    const double margin = 0.3;
    if (at_glass.x() > -5.0 + margin && at_glass.x() < 25.0 - margin && at_glass.z() > 6.0 + margin &&
        at_glass.z() < 8.0 - margin) {
      whole.push_back(*px);
    }
    if (at_glass.x() > -5.3 && at_glass.x() < 25.3 && at_glass.z() > 5.7 && at_glass.z() < 8.3) any.push_back(*px);
  }
  ASSERT_GE(whole.size(), 2u);  // A2 and A6 from here
  // Every reflection seen whole: a blob whose centroid is its projection within a pixel, as
  // bright as the glass's share of the lamp (0.0817 x 8 x 0.95, over the dark glass).
  const double peak_expected = world.reflections[0].reflectance * 8.0 * 0.95;
  for (const Vec2& px : whole) {
    int best = -1;
    double best_d = 1e9;
    for (int k = 1; k < n; ++k) {
      const double d = std::hypot(centroids.at<double>(k, 0) - px.x(), centroids.at<double>(k, 1) - px.y());
      if (d < best_d) best_d = d, best = k;
    }
    ASSERT_GE(best, 1);
    EXPECT_LT(best_d, 1.0) << "predicted at " << px.transpose();
    std::printf("reflection predicted at (%.2f, %.2f): blob centroid %.3f px away\n", px.x(), px.y(), best_d);
    double peak = 0.0;
    for (int v = 0; v < labels.rows; ++v) {
      for (int u = 0; u < labels.cols; ++u) {
        if (labels.at<int>(v, u) == best) peak = std::max(peak, SrgbToLinear(f.out.colour.at<cv::Vec3b>(v, u)[1]));
      }
    }
    EXPECT_GT(peak, 0.5 * peak_expected);
    EXPECT_LT(peak, peak_expected + 0.03);
  }
  // And nothing else: every blob is the image of a lamp seen through the glass.
  for (int k = 1; k < n; ++k) {
    double best_d = 1e9;
    for (const Vec2& px : any) {
      best_d = std::min(best_d, std::hypot(centroids.at<double>(k, 0) - px.x(), centroids.at<double>(k, 1) - px.y()));
    }
    EXPECT_LT(best_d, 6.0) << "blob " << k << " at " << centroids.at<double>(k, 0) << ", " << centroids.at<double>(k, 1);
  }
  // Off: no reflections.
  const Frame off = RenderMuseum({});
  EXPECT_EQ(off.legend.Id("reflection"), IdLegend::kNone);
}

}  // namespace
}  // namespace omnisim::render
