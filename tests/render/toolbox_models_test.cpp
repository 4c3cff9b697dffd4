// The calibration toolboxes' central models (unified, kannala_brandt, double_sphere,
// scaramuzza) through the renderer: the exact unified form of a hyperbolic camera renders the
// hyperbolic camera's image, and every model renders every pixel it has a ray for (no holes)
// and nothing elsewhere.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "../optics/camera_params.h"
#include "cli_runner.h"
#include "omnisim/optics/conversion.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

// A closed room of six coloured walls round the camera, with balls and boxes inside: every
// ray of the camera meets something.
scene::Scene Room(const optics::Camera& camera, const Eigen::Isometry3d& world_T_sensor) {
  scene::Scene s;
  const Vec3 c = world_T_sensor.translation();
  s.world.primitives.push_back(Box("floor", c + Vec3(0, 0, -1.0), Vec3(8, 8, 0.1), {0.4f, 0.4f, 0.4f}));
  s.world.primitives.push_back(Box("ceiling", c + Vec3(0, 0, 2.0), Vec3(8, 8, 0.1), {0.8f, 0.8f, 0.7f}));
  s.world.primitives.push_back(Box("wall_x", c + Vec3(3.0, 0, 0.5), Vec3(0.1, 8, 4), {0.2f, 0.5f, 0.8f}));
  s.world.primitives.push_back(Box("wall_mx", c + Vec3(-3.5, 0, 0.5), Vec3(0.1, 8, 4), {0.8f, 0.3f, 0.2f}));
  s.world.primitives.push_back(Box("wall_y", c + Vec3(0, 2.5, 0.5), Vec3(8, 0.1, 4), {0.3f, 0.7f, 0.3f}));
  s.world.primitives.push_back(Box("wall_my", c + Vec3(0, -3.0, 0.5), Vec3(8, 0.1, 4), {0.7f, 0.6f, 0.2f}));
  s.world.primitives.push_back(Sphere("ball_1", c + Vec3(1.2, 0.4, -0.7), 0.11));
  s.world.primitives.push_back(Sphere("ball_2", c + Vec3(-0.6, -1.1, -0.5), 0.2, {0.1f, 0.2f, 0.9f}));
  s.world.primitives.push_back(Box("box", c + Vec3(0.3, 1.5, -0.6), Vec3(0.4, 0.4, 0.8), {0.9f, 0.9f, 0.9f}));
  s.world.primitives.push_back(Sphere("ball_3", c + Vec3(0.2, -0.4, 1.2), 0.15, {0.9f, 0.1f, 0.6f}));
  s.cameras.push_back(StaticCamera(camera, world_T_sensor));
  return s;
}

// Pixels with a ray and no object, and pixels without a ray and an object or a colour.
void ExpectNoHoles(const char* name, const optics::Camera& camera, const Eigen::Isometry3d& world_T_sensor) {
  Renderer renderer(Room(camera, world_T_sensor));
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  int rays = 0, holes = 0, stray = 0;
  for (int v = 0; v < out.ids.rows; ++v) {
    for (int u = 0; u < out.ids.cols; ++u) {
      const bool ray = camera.Unproject(Vec2(u, v)).has_value();
      const bool hit = out.ids.at<std::uint16_t>(v, u) != 0;
      rays += ray;
      holes += ray && !hit;
      stray += !ray && (hit || out.colour.at<cv::Vec3b>(v, u) != cv::Vec3b(0, 0, 0));
    }
  }
  std::printf("[ measure ] %s: %d pixels with a ray, %d holes, %d lit without a ray\n", name, rays, holes, stray);
  EXPECT_GT(rays, 1000) << name;
  EXPECT_EQ(holes, 0) << name;
  EXPECT_EQ(stray, 0) << name;
}

TEST(RenderToolboxModels, EveryModelRendersEveryPixelItHasARayFor) {
  using namespace optics::testing;
  const Eigen::Isometry3d pose = SomePose();
  ExpectNoHoles("unified A", optics::Camera(optics::UnifiedCamera(UnifiedSetA())), pose);
  ExpectNoHoles("unified B", optics::Camera(optics::UnifiedCamera(UnifiedSetB())), pose);
  ExpectNoHoles("kannala_brandt A", optics::Camera(optics::KannalaBrandtCamera(KannalaBrandtSetA())), pose);
  ExpectNoHoles("kannala_brandt C", optics::Camera(optics::KannalaBrandtCamera(KannalaBrandtSetC())), pose);
  ExpectNoHoles("double_sphere A", optics::Camera(optics::DoubleSphereCamera(DoubleSphereSetA())), pose);
  ExpectNoHoles("double_sphere B", optics::Camera(optics::DoubleSphereCamera(DoubleSphereSetB())), pose);
  ExpectNoHoles("scaramuzza A", optics::Camera(optics::ScaramuzzaCamera(ScaramuzzaSetA())), pose);
  ExpectNoHoles("scaramuzza B", optics::Camera(optics::ScaramuzzaCamera(ScaramuzzaSetB())), pose);
}

// The hand-written examples of the toolboxes' files (cameras/examples), imported by
// `omnisim camera import`, render without holes.
TEST(RenderToolboxModels, TheImportedToolboxExamplesRender) {
  const struct {
    const char* format;
    const char* file;
    const char* extra;
  } rows[] = {{"opencv-omnidir", "omnidir_calibration.yaml", ""}, {"opencv-fisheye", "fisheye_calibration.yaml", ""},
              {"ocamcalib", "calib_results.txt", ""},             {"kalibr", "camchain_omni.yaml", ""},
              {"kalibr", "camchain_ds.yaml", ""},                 {"kalibr", "camchain_ds.yaml", " --camera cam1"}};
  for (const auto& row : rows) {
    const std::string out = ::testing::TempDir() + "/render_import_" + row.format + "_" + row.file + ".yaml";
    const auto run = omnisim::testing::RunOmnisim(std::string("camera import ") + row.format + " '" + OMNISIM_SOURCE_DIR +
                                                  "/cameras/examples/" + row.file + "' --out '" + out + "'" + row.extra);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    ExpectNoHoles((std::string(row.format) + " " + row.file + row.extra).c_str(), config::LoadCameraFile(out), SomePose());
  }
}

TEST(RenderToolboxModels, TheUnifiedFormOfTheDefaultHyperbolicCameraRendersItsImage) {
  const optics::Camera hyperbolic = CameraFromFile("default_hyperbolic.yaml");
  const auto& params = std::get<optics::HyperbolicCamera>(hyperbolic.model()).params();
  const optics::UnifiedFromHyperbolicResult conversion = optics::UnifiedFromHyperbolic(params);
  const optics::Camera unified{optics::UnifiedCamera(conversion.params)};
  const Eigen::Isometry3d pose = SomePose();
  // The unified frame is the hyperbolic one turned by pi about x.
  Eigen::Isometry3d unified_pose = pose;
  unified_pose.linear() = pose.linear() * conversion.unified_R_hyperbolic.transpose();
  Renderer a(Room(hyperbolic, pose));
  Renderer b(Room(unified, unified_pose));
  RenderOutputs ha, ub;
  a.Render(0, {}, &ha);
  b.Render(0, {}, &ub);
  int pixels = 0, id_differs = 0;
  double colour_sum = 0.0, colour_max = 0.0;
  for (int v = 0; v < ha.ids.rows; ++v) {
    for (int u = 0; u < ha.ids.cols; ++u) {
      ++pixels;
      id_differs += ha.ids.at<std::uint16_t>(v, u) != ub.ids.at<std::uint16_t>(v, u);
      for (int k = 0; k < 3; ++k) {
        const double d = std::abs(ha.colour.at<cv::Vec3b>(v, u)[k] - ub.colour.at<cv::Vec3b>(v, u)[k]);
        colour_sum += d;
        colour_max = std::max(colour_max, d);
      }
    }
  }
  const double colour_mean = colour_sum / (3.0 * pixels);
  std::printf("[ measure ] default_hyperbolic vs its unified form: %d of %d ids differ, colour mean |diff| %.4f, "
              "max %.0f grey levels\n", id_differs, pixels, colour_mean, colour_max);
  // The two cameras' rays agree to 1e-12; the renderer may still pick its environment cube's
  // faces differently in the two frames, which moves edge pixels' anti-aliasing only.
  EXPECT_LE(id_differs, pixels / 2000);
  EXPECT_LT(colour_mean, 0.5);
}

}  // namespace
}  // namespace omnisim::render
