// BallDetector on rendered frames: scenes/msl_stuttgart.yaml (RFC Stuttgart's robot, the
// hyperbolic omni camera and the front perspective camera, 2.5 grey levels of noise and 0.5 px
// blur as in scenarios/stuttgart_training.yaml) with the ball moved over the floor ahead of the
// robot, and the colour classes learned for these cameras (colours/stuttgart.yaml).
//
// The truth is the ball's exact outline in the image: the sphere's silhouette seen from the
// camera's viewpoint (the circle of tangent points), projected through the camera model and
// fitted with a circle. (The projection of the sphere's centre is not the centre of its image
// outline: off the axis a sphere's perspective image is an ellipse stretched away from the
// principal point, and the mirror bends it too.)
#include <cmath>

#include <gtest/gtest.h>

#include "omnisim/render/renderer.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/ball_detector.h"
#include "omnisim/vision/colour.h"

namespace omnisim::vision {
namespace {

constexpr double kBallRadius = 0.11;  // m: scenes' ball (FIFA size 5)

struct Outline {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius_px = 0.0;
  int points = 0;  // silhouette points the camera images
};

// The silhouette of a sphere (centre `c`, sensor frame) seen from the sensor origin, projected;
// its centre and radius as the least-squares circle through the projected points (Kasa).
Outline ProjectedOutline(const optics::Camera& camera, const Eigen::Vector3d& c, double radius) {
  const double d = c.norm();
  const Eigen::Vector3d axis = c / d;
  const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
  // Tangent points: at distance sqrt(d^2 - R^2) from the origin, angle asin(R / d) off the axis.
  const double along = (d * d - radius * radius) / d, across = radius * std::sqrt(d * d - radius * radius) / d;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Outline out;
  for (int k = 0; k < 360; ++k) {
    const double t = 2.0 * M_PI * k / 360.0;
    const auto px = camera.Project(along * axis + across * (std::cos(t) * u + std::sin(t) * v));
    if (!px) continue;
    const Eigen::Vector3d row(px->x(), px->y(), 1.0);
    a += row * row.transpose();
    b -= row * px->squaredNorm();
    ++out.points;
  }
  const Eigen::Vector3d x = a.fullPivLu().solve(b);
  out.centre = Eigen::Vector2d(-0.5 * x[0], -0.5 * x[1]);
  out.radius_px = std::sqrt(out.centre.squaredNorm() - x[2]);
  return out;
}

struct Rig {
  scene::Scene scene = scene::LoadSceneFile(OMNISIM_SOURCE_DIR "/scenes/msl_stuttgart.yaml");
  ColourLut colours{ReadColourThresholds(OMNISIM_SOURCE_DIR "/colours/stuttgart.yaml")};
  std::size_t ball = 0, robot = 0, opponent = 0;

  Rig() {
    for (auto& c : scene.cameras) {
      c.sensor.noise_sigma = 2.5;
      c.sensor.blur_sigma = 0.5;
    }
    for (std::size_t k = 0; k < scene.bodies.size(); ++k) {
      if (scene.bodies[k].name == "ball") ball = k;
      if (scene.bodies[k].name == "opponent_2") opponent = k;
      if (scene.bodies[k].name == scene.cameras.front().mounted_on) robot = k;
    }
  }
  Eigen::Isometry3d WorldTSensor(std::size_t camera) const {
    return scene.bodies[robot].world_T_body * scene.cameras[camera].parent_T_sensor;
  }
};

TEST(BallDetectorRender, StuttgartCamerasFindTheBallOnItsOutline) {
  Rig rig;
  ASSERT_EQ(rig.scene.cameras.size(), 2u);
  ASSERT_EQ(rig.scene.bodies[rig.ball].name, "ball");
  render::Renderer renderer(rig.scene);
  const std::vector<BallDetector> detectors = {
      BallDetector(BallImageGeometry::FromCamera(rig.scene.cameras[0].camera), {}),
      BallDetector(BallImageGeometry::FromCamera(rig.scene.cameras[1].camera), {})};
  // Ball positions on the floor (world), the robot at (-1, 0) facing +x: 1.4 to 3 m ahead,
  // straight ahead and off to either side.
  const std::vector<Eigen::Vector2d> balls = {{0.4, 0.0}, {1.0, 0.3}, {2.0, -0.6}, {0.8, -0.45}};
  std::uint64_t frame = 0;
  for (const Eigen::Vector2d& xy : balls) {
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& body : rig.scene.bodies) poses.push_back(body.world_T_body);
    poses[rig.ball].translation() = Eigen::Vector3d(xy.x(), xy.y(), kBallRadius);
    for (std::size_t c = 0; c < 2; ++c) {
      render::RenderOutputs out;
      renderer.Render(c, poses, &out, {true, false, false}, ++frame);
      const BallDetections d = detectors[c].Detect(out.colour, rig.colours);
      const std::string where = rig.scene.cameras[c].name + " ball at (" + std::to_string(xy.x()) + ", " +
                                std::to_string(xy.y()) + ")";
      ASSERT_FALSE(d.balls.empty()) << where;
      const BallCandidate& b = d.balls.front();
      const Eigen::Vector3d centre_sensor = rig.WorldTSensor(c).inverse() * poses[rig.ball].translation();
      const Outline truth = ProjectedOutline(rig.scene.cameras[c].camera, centre_sensor, kBallRadius);
      ASSERT_EQ(truth.points, 360) << where;
      // Within 0.3 px of the outline's centre and 0.2 px of its radius (a 4 to 8 px ball in the
      // omni image, 20 to 50 px in the front one; rendered with 2 x 2 rays per pixel, shaded,
      // noisy, blurred).
      EXPECT_LT((b.centre - truth.centre).norm(), 0.3) << where;
      EXPECT_NEAR(b.radius_px, truth.radius_px, 0.2) << where;
      // The cone on the viewing sphere: its axis is the ray to the ball's centre and its
      // half-angle asin(R / d), both within 0.3 px (in angle: the pixel pitch there; measured:
      // up to 0.22 px for the ray in the omni image, 0.04 px in the front one).
      const optics::Camera& camera = rig.scene.cameras[c].camera;
      const auto ray = camera.Unproject(truth.centre), next = camera.Unproject(truth.centre + Eigen::Vector2d(1, 0));
      ASSERT_TRUE(ray && next) << where;
      const double pixel = std::acos(ray->direction.dot(next->direction));
      ASSERT_TRUE(b.centre_ray.has_value()) << where;
      const double ray_error = std::acos(std::min(1.0, b.centre_ray->dot(centre_sensor.normalized())));
      const double radius_error = b.angular_radius_rad - std::asin(kBallRadius / centre_sensor.norm());
      EXPECT_LT(ray_error, 0.3 * pixel) << where;
      EXPECT_LT(std::abs(radius_error), 0.3 * pixel) << where;
      EXPECT_FALSE(b.cut) << where;
      EXPECT_GT(b.arc_fraction, 0.7) << where;
    }
  }
}


// The far ball: the front camera's size range rests on the detected radius, and out at 7 to
// 9 m (6 to 8 px) its bias depends on what lies behind the ball. The robot at (-3, 0) as in
// scenarios/stuttgart_kick.yaml; six noisy frames per place. Printed (docs/results/stuttgart.md,
// "The far ball's size"): the mean radius error in px and as the range error it makes. Bounded
// here at 0.15 px. The whole-profile edge integral (edge_window_px 0) broke it in front of
// the goal's white post (+0.14 px) and above the goal's floor edge (+0.17 px).
TEST(BallDetectorRender, FarBallRadiusBiasStaysUnderFifteenHundredthsOfAPixel) {
  Rig rig;
  render::Renderer renderer(rig.scene);
  const BallDetector detector(BallImageGeometry::FromCamera(rig.scene.cameras[1].camera), {});
  struct Place {
    Eigen::Vector2d xy;
    const char* behind;
    double z = kBallRadius;  // the ball's centre above the floor
    int min_seen = 6;        // of the six frames
  };
  const std::vector<Place> places = {{{-1.0, 0.0}, "carpet"},
                                     {{1.0, 0.0}, "carpet"},
                                     {{3.0, 0.0}, "carpet"},
                                     {{5.5, 0.5}, "the yellow goal"},
                                     {{5.66, -1.19}, "the goal's white post and the grey wall"},
                                     {{4.0, 2.0}, "the grey wall, the field's edge below"},
                                     {{5.0, -2.5}, "the grey wall, the field's edge below"},
                                     {{6.2, 0.1}, "the yellow goal's back wall, inside the goal"},
                                     // Flying 6 cm above the floor: the outline's lower arc lies
                                     // on the line where the goal's back wall meets its floor.
                                     // That arc's edge points then mix three colours and half
                                     // the frames are refused (too many points outside the
                                     // circle) rather than seen 0.17 px large, as the whole-
                                     // profile integral (edge_window_px 0) saw them.
                                     {{5.64, 0.1}, "the goal's back wall meeting its floor", 0.17, 3}};
  std::uint64_t frame = 100;
  for (const Place& place : places) {
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& body : rig.scene.bodies) poses.push_back(body.world_T_body);
    poses[rig.robot].translation().head<2>() = Eigen::Vector2d(-3.0, 0.0);
    poses[rig.ball].translation() = Eigen::Vector3d(place.xy.x(), place.xy.y(), place.z);
    // The scene's opponent_2 stands in the yellow goal's mouth: out of the way.
    poses[rig.opponent].translation().head<2>() = Eigen::Vector2d(5.4, -3.5);
    const Eigen::Isometry3d world_T_sensor = poses[rig.robot] * rig.scene.cameras[1].parent_T_sensor;
    const Eigen::Vector3d centre = world_T_sensor.inverse() * poses[rig.ball].translation();
    const Outline truth = ProjectedOutline(rig.scene.cameras[1].camera, centre, kBallRadius);
    const double alpha = std::asin(kBallRadius / centre.norm());
    const double rad_per_px = alpha / truth.radius_px;
    double sum = 0.0;
    int seen = 0;
    for (int k = 0; k < 6; ++k) {
      render::RenderOutputs out;
      renderer.Render(1, poses, &out, {true, false, false}, ++frame);
      const BallDetections d = detector.Detect(out.colour, rig.colours);
      if (d.balls.empty()) continue;
      sum += d.balls.front().angular_radius_rad - alpha;
      ++seen;
    }
    ASSERT_GE(seen, place.min_seen) << place.behind;
    const double bias_px = sum / seen / rad_per_px;
    std::printf("ball at (%5.2f, %5.2f), %.2f m, %5.2f px, behind it %s: radius %+.3f px, range %+.2f %%\n",
                place.xy.x(), place.xy.y(), centre.norm(), truth.radius_px, place.behind, bias_px,
                -100.0 * sum / seen / alpha);
    EXPECT_LT(std::abs(bias_px), 0.15) << place.behind;
  }
}

}  // namespace
}  // namespace omnisim::vision
