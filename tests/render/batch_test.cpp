// Renderer::RenderBatch: several cameras of one tick rendered together (the poses, every part's
// world pose and the shadow casters once, the odd cameras on a second GL context and thread)
// give exactly the bytes of rendering them one by one, tick after tick, including the
// auto-exposure's state that each camera carries from frame to frame.
#include <stdexcept>

#include <gtest/gtest.h>

#include "omnisim/scene/pose.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

constexpr int kRobots = 4;

// A floor with shade variation, a wall, a post and four robots, each with the default
// hyperbolic camera on its mast, and the ball. Camera 1 has noise and auto-exposure, camera 2
// noise, camera 3 a 10 ms exposure (a shutter: its sub-frames have poses of their own).
scene::Scene BatchScene() {
  scene::Scene s;
  scene::Primitive floor = Box("floor", Vec3(0, 0, -0.05), Vec3(12, 8, 0.1), {0.1f, 0.45f, 0.15f});
  floor.material.variation = 0.3f;
  s.world.primitives.push_back(floor);
  s.world.primitives.push_back(Box("wall", Vec3(6.5, 0.0, 1.0), Vec3(0.2, 8.0, 2.0), {0.7f, 0.7f, 0.75f}));
  s.world.primitives.push_back(Box("post", Vec3(-3.0, 2.0, 0.5), Vec3(0.12, 0.12, 1.0), {0.9f, 0.8f, 0.1f}));
  const optics::Camera omni = CameraFromFile("default_hyperbolic.yaml");
  for (int r = 0; r < kRobots; ++r) {
    scene::Body robot;
    robot.name = "robot_" + std::to_string(r);
    robot.parts.push_back(Box(robot.name, Vec3(0, 0, 0.3), Vec3(0.45, 0.45, 0.6), {0.15f, 0.15f, 0.15f}));
    robot.world_T_body.translation() = Vec3(-2.0 + 1.3 * r, 0.8 * (r % 2) - 0.4, 0.0);
    s.bodies.push_back(robot);
    scene::SceneCamera camera{"omni_" + std::to_string(r), "", omni, {}, robot.name,
                              scene::PoseFromRpyDeg(Vec3(0, 0, 0.708), Vec3(0, 0, 0))};
    if (r == 1) {
      camera.sensor.noise_sigma = 2.0;
      camera.sensor.auto_exposure = true;
    }
    if (r == 2) camera.sensor.noise_sigma = 1.5;
    if (r == 3) camera.sensor.exposure_s = 0.01;
    s.cameras.push_back(camera);
  }
  scene::Body ball;
  ball.name = "ball";
  ball.parts.push_back(Sphere("ball", Vec3(0, 0, 0.11), 0.11));
  ball.world_T_body.translation() = Vec3(0.6, 0.3, 0.0);
  s.bodies.push_back(ball);
  return s;
}

// The bodies at tick `tick`, `age_s` before it: the robots drive along x and turn, the ball rolls.
std::vector<Eigen::Isometry3d> PosesAt(const scene::Scene& s, int tick, double age_s) {
  std::vector<Eigen::Isometry3d> poses;
  const double t = tick / 30.0 - age_s;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    Eigen::Isometry3d p = s.bodies[b].world_T_body;
    p.translate(Vec3(0.9 * t * (b % 2 == 0 ? 1.0 : -1.0), 0.4 * t, 0.0));
    p.rotate(Eigen::AngleAxisd(0.7 * t * static_cast<double>(b + 1), Vec3::UnitZ()));
    poses.push_back(p);
  }
  return poses;
}

void ExpectSameOutputs(const RenderOutputs& a, const RenderOutputs& b, const std::string& what) {
  EXPECT_TRUE(SameBytes(a.colour, b.colour)) << what << ": colour";
  EXPECT_TRUE(SameBytes(a.ids, b.ids)) << what << ": ids";
  EXPECT_TRUE(SameBytes(a.distance, b.distance)) << what << ": distance";
}

void ExpectBatchMatchesOneByOne(const RenderOptions& options) {
  const scene::Scene s = BatchScene();
  Renderer single(s, options);
  Renderer batch(s, options);
  for (int tick = 0; tick < 3; ++tick) {
    const Renderer::BodyPosesAt poses_at = [&](double age_s, std::vector<Eigen::Isometry3d>* p) {
      *p = PosesAt(s, tick, age_s);
    };
    std::vector<RenderOutputs> one(kRobots), many(kRobots);
    std::vector<BatchItem> items;
    // Not in camera order: the order of the items does not matter.
    for (const int c : {2, 0, 3, 1}) {
      const auto frame = static_cast<std::uint64_t>(100 * c + tick);
      single.RenderExposure(static_cast<std::size_t>(c), poses_at, &one[static_cast<std::size_t>(c)], {}, frame);
      items.push_back({static_cast<std::size_t>(c), frame, &many[static_cast<std::size_t>(c)]});
    }
    batch.RenderBatch(items, poses_at);
    for (int c = 0; c < kRobots; ++c) {
      ExpectSameOutputs(one[static_cast<std::size_t>(c)], many[static_cast<std::size_t>(c)],
                        "tick " + std::to_string(tick) + ", camera " + std::to_string(c));
      EXPECT_EQ(single.auto_exposure_ev(static_cast<std::size_t>(c)),
                batch.auto_exposure_ev(static_cast<std::size_t>(c)));
    }
    // The ball's id is seen by every camera, and the cameras see different things.
    EXPECT_FALSE(SameBytes(many[0].colour, many[2].colour));
  }
  EXPECT_NE(batch.auto_exposure_ev(1), 0.0);  // the auto-exposure did work
  // After the batches, a single frame of an odd camera (rendered on the second lane, which
  // holds its auto-exposure) and of an even one are the one-by-one renderer's bytes.
  for (const std::size_t c : {std::size_t{1}, std::size_t{0}}) {
    RenderOutputs a, b;
    const std::vector<Eigen::Isometry3d> poses = PosesAt(s, 7, 0.0);
    single.Render(c, poses, &a, {}, 7);
    batch.Render(c, poses, &b, {}, 7);
    ExpectSameOutputs(a, b, "single frame after the batches, camera " + std::to_string(c));
  }
}

TEST(RenderBatch, SameBytesAsRenderingTheCamerasOneByOne) {
  ExpectBatchMatchesOneByOne(RenderOptions{});
}

TEST(RenderBatch, SameBytesWithShadowsCastOncePerTick) {
  RenderOptions options;
  options.shadows = true;
  ExpectBatchMatchesOneByOne(options);
}

TEST(RenderBatch, AKnockedMountMovesTheCameraOnEitherLane) {
  const scene::Scene s = BatchScene();
  Renderer single(s), batch(s);
  const std::vector<Eigen::Isometry3d> poses = PosesAt(s, 0, 0.0);
  const Renderer::BodyPosesAt poses_at = [&](double, std::vector<Eigen::Isometry3d>* p) { *p = poses; };
  std::vector<RenderOutputs> first(2), unused(2);
  batch.RenderBatch({{0, 0, &first[0]}, {1, 0, &first[1]}}, poses_at);  // makes the second lane
  for (std::size_t c = 0; c < 2; ++c) single.Render(c, poses, &unused[c], {}, 0);  // camera 1's exposure
  const Eigen::Isometry3d knocked = scene::PoseFromRpyDeg(Vec3(0, 0, 0.708), Vec3(3, -2, 10));
  for (const std::size_t c : {std::size_t{0}, std::size_t{1}}) {
    single.SetCameraMount(c, knocked);
    batch.SetCameraMount(c, knocked);
  }
  std::vector<RenderOutputs> a(2), b(2);
  for (std::size_t c = 0; c < 2; ++c) single.Render(c, poses, &a[c], {}, 1);
  batch.RenderBatch({{0, 1, &b[0]}, {1, 1, &b[1]}}, poses_at);
  for (std::size_t c = 0; c < 2; ++c) {
    ExpectSameOutputs(a[c], b[c], "knocked camera " + std::to_string(c));
    EXPECT_FALSE(SameBytes(first[c].ids, b[c].ids));  // the knock moved the picture
  }
}

TEST(RenderBatch, RejectsBadItems) {
  const scene::Scene s = BatchScene();
  Renderer renderer(s);
  const Renderer::BodyPosesAt poses_at = [&](double, std::vector<Eigen::Isometry3d>* p) { *p = PosesAt(s, 0, 0.0); };
  RenderOutputs a, b;
  EXPECT_THROW(renderer.RenderBatch({{0, 0, &a}, {9, 0, &b}}, poses_at), std::invalid_argument);
  EXPECT_THROW(renderer.RenderBatch({{0, 0, &a}, {1, 0, &a}}, poses_at), std::invalid_argument);
  EXPECT_THROW(renderer.RenderBatch({{0, 0, nullptr}}, poses_at), std::invalid_argument);
  const Renderer::BodyPosesAt too_few = [](double, std::vector<Eigen::Isometry3d>* p) { p->resize(1); };
  EXPECT_THROW(renderer.RenderBatch({{0, 0, &a}, {1, 0, &b}}, too_few), std::invalid_argument);
  // An empty batch renders nothing and is no error.
  EXPECT_NO_THROW(renderer.RenderBatch({}, poses_at));
}

}  // namespace
}  // namespace omnisim::render
