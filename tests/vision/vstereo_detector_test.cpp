// VStereoDetector and MatchRadial on rendered frames of the vertical stereo pair
// (scenes/vertical_stereo.yaml: the lower and upper 256 x 240 hyperbolic cameras 0.40 and 0.70 m
// up on the robot at (-1.5, 0), the four posts; with 2.5 grey levels of noise and 0.5 px blur
// as in scenarios/vstereo_training.yaml) and the learned colours/vstereo.yaml. The scene's ball
// and its stand become one body that the tests move, and a second ball is added.
//
// Truth: the ray from each camera's viewpoint to the ball's centre (the axis of the cone of
// rays to its outline) and the bearing of each post's axis, in the camera's sensor frame.
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"
#include "omnisim/render/renderer.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/vstereo_detector.h"
#include "vstereo_rig.h"

namespace omnisim::vision {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kBallRadius = 0.075;  // m: the scene's ball obstacle
constexpr double kDeg = core::kDegToRad;

double AngleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The scene with the ball and its stand as body `obstacle` and a second ball (tests/support/vstereo_rig.h),
// with the vstereo scenarios' noise and blur.
struct Rig : omnisim::testing::VStereoRig {
  Rig() : VStereoRig(OMNISIM_SOURCE_DIR) {}
};

// The seen ball blob nearest a true ray, or nullptr.
const VStereoBlob* Nearest(const VStereoDetections& d, const Vec3& truth, bool seen_only = true) {
  const VStereoBlob* best = nullptr;
  for (const VStereoBlob& b : d.blobs) {
    if (seen_only && !b.seen()) continue;
    if (!best || AngleBetween(b.ray, truth) < AngleBetween(best->ray, truth)) best = &b;
  }
  return best;
}
// The blob points into `d`: a temporary would be gone before the pointer is read.
const VStereoBlob* Nearest(VStereoDetections&& d, const Vec3& truth, bool seen_only = true) = delete;

bool Finite(const VStereoDetections& d) {
  for (const VStereoBlob& b : d.blobs) {
    if (!b.ray.allFinite() || !std::isfinite(b.sigma_rad) || !std::isfinite(b.radial_px) ||
        !b.centre_px.allFinite() || !std::isfinite(b.angular_radius_rad)) {
      return false;
    }
  }
  for (const VStereoPost& p : d.posts) {
    if (!p.ray.allFinite() || !std::isfinite(p.azimuth_rad) || !std::isfinite(p.sigma_rad)) return false;
  }
  return true;
}

class VStereoRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rig_ = new Rig();
    renderer_ = new render::Renderer(rig_->scene);
    lower_ = new VStereoDetector(rig_->scene.cameras[0].camera, rig_->colours);
    upper_ = new VStereoDetector(rig_->scene.cameras[1].camera, rig_->colours);
  }
  static void TearDownTestSuite() {
    delete upper_;
    delete lower_;
    delete renderer_;
    delete rig_;
  }
  cv::Mat Render(std::size_t camera, const std::vector<Eigen::Isometry3d>& poses) {
    render::RenderOutputs out;
    renderer_->Render(camera, poses, &out, {true, false, false}, ++frame_);
    return out.colour;
  }
  static Rig* rig_;
  static render::Renderer* renderer_;
  static VStereoDetector* lower_;  // default options, one per camera
  static VStereoDetector* upper_;
  std::uint64_t frame_ = 0;
};
Rig* VStereoRender::rig_ = nullptr;
render::Renderer* VStereoRender::renderer_ = nullptr;
VStereoDetector* VStereoRender::lower_ = nullptr;
VStereoDetector* VStereoRender::upper_ = nullptr;

const core::Pose2 kStart{-1.5, 0.0, 0.0};  // the scene's robot pose, the drive's start

TEST_F(VStereoRender, BallRaysAreWithinAFractionOfAPixelAndMatchRadially) {
  const Rig& rig = *rig_;
  const VStereoDetector& lower = *lower_;
  const VStereoDetector& upper = *upper_;
  const core::Pose2 world_T_robot = kStart;
  // (L, Z) cells of Table 1 that both cameras see, at three azimuths each.
  const double cells[][2] = {{0.6, 0.2}, {0.8, 0.0}, {1.0, 0.4}, {1.4, 0.0}, {1.4, 0.6}, {1.8, 0.3}};
  const double azimuths[] = {20.0, 135.0, -100.0};
  double worst[2] = {0.0, 0.0}, worst_pixels[2] = {0.0, 0.0}, worst_sigmas[2] = {0.0, 0.0};
  for (const auto& cell : cells) {
    for (double azimuth : azimuths) {
      const Vec3 ball = rig.BallAt(world_T_robot, cell[0], cell[1], azimuth * kDeg);
      const auto poses = rig.Poses(world_T_robot, ball);
      const std::string where = "L " + std::to_string(cell[0]) + " Z " + std::to_string(cell[1]) +
                                " azimuth " + std::to_string(azimuth);
      VStereoDetections d[2] = {lower.Detect(Render(0, poses)), upper.Detect(Render(1, poses))};
      Vec3 truth[2];
      int index[2] = {-1, -1};
      for (std::size_t c = 0; c < 2; ++c) {
        ASSERT_TRUE(Finite(d[c])) << where;
        truth[c] = (rig.WorldTSensor(poses, c).inverse() * ball).normalized();
        const VStereoBlob* b = Nearest(d[c], truth[c]);
        ASSERT_NE(b, nullptr) << rig.scene.cameras[c].name << " " << where << ": rejected " << d[c].ball_fit.too_small
                              << " too small, " << d[c].ball_fit.too_few_points << " too few points, "
                              << d[c].ball_fit.short_arc << " short arc, " << d[c].ball_fit.bad_fit << " bad fit; "
                              << d[c].blobs.size() << " blobs";
        index[c] = static_cast<int>(b - d[c].blobs.data());
        const double error = AngleBetween(b->ray, truth[c]);
        // Under 0.6 degree and 0.65 of the pixel pitch (the cone re-measured from the
        // silhouette's area per sector, BallMomentOptions, of a 2 to 10 px radius ball;
        // rendered 2 x 2 rays per pixel, shaded, noisy, blurred; measured: up to 0.50 degree,
        // 0.57 px (a 7 px ball at L = 0.8 m, where a pixel is 0.7 degree)). The half-angle:
        // within 0.6 px.
        EXPECT_LT(error, 0.6 * kDeg) << rig.scene.cameras[c].name << " " << where;
        EXPECT_LT(error, 0.65 * b->pitch_rad) << rig.scene.cameras[c].name << " " << where;
        const double truth_radius = std::asin(kBallRadius / (rig.WorldTSensor(poses, c).inverse() * ball).norm());
        EXPECT_NEAR(b->angular_radius_rad, truth_radius, 0.6 * b->pitch_rad) << where;
        worst[c] = std::max(worst[c], error);
        worst_pixels[c] = std::max(worst_pixels[c], error / b->pitch_rad);
        worst_sigmas[c] = std::max(worst_sigmas[c], error / b->sigma_rad);
      }
      const std::vector<RadialMatch> matches = MatchRadial(d[0], d[1]);
      ASSERT_EQ(matches.size(), 1u) << where;
      EXPECT_EQ(matches[0].lower, index[0]) << where;
      EXPECT_EQ(matches[0].upper, index[1]) << where;
      EXPECT_EQ(matches[0].colour, ColourClass::kBall);
      EXPECT_GT(matches[0].lower_elevation_rad, matches[0].upper_elevation_rad);
      EXPECT_LT(std::abs(core::WrapAngle(matches[0].azimuth_rad - std::atan2(truth[0].y(), truth[0].x()))),
                0.5 * kDeg) << where;
      // For the record (the triangulation is not this module's): the paper's eq. (1) in the
      // vertical plane of the pair's azimuth, from the two rays and the 0.30 m baseline.
      const Vec3& e1 = matches[0].lower_ray;
      const Vec3& e2 = matches[0].upper_ray;
      const double h1 = std::hypot(e1.x(), e1.y()), h2 = std::hypot(e2.x(), e2.y());
      const double baseline = rig.scene.cameras[1].parent_T_sensor.translation().z() -
                              rig.scene.cameras[0].parent_T_sensor.translation().z();
      const double l = h1 * h2 * baseline / (h2 * e1.z() - e2.z() * h1);
      std::printf("  L %.1f Z %.1f azimuth %6.1f: triangulated L %+6.1f mm, Z %+6.1f mm off\n", cell[0], cell[1],
                  azimuth, 1000.0 * (l - cell[0]), 1000.0 * (l * e1.z() / h1 - cell[1]));
    }
  }
  std::printf("ball ray error, worst: lower %.3f deg (%.2f px, %.1f sigma), upper %.3f deg (%.2f px, %.1f sigma)\n",
              worst[0] / kDeg, worst_pixels[0], worst_sigmas[0], worst[1] / kDeg, worst_pixels[1], worst_sigmas[1]);
}

TEST_F(VStereoRender, PostBearingsAreWithinHalfADegree) {
  const Rig& rig = *rig_;
  const VStereoDetector* detectors[2] = {lower_, upper_};
  // The posts' axes (world xy) from the world file: a red, b green, c blue, d yellow.
  const std::pair<ColourClass, Eigen::Vector2d> posts[] = {
      {ColourClass::kPostRed, {-2.010, -1.000}},
      {ColourClass::kPostGreen, {-2.010, 1.000}},
      {ColourClass::kGoalBlue, {2.010, 1.000}},
      {ColourClass::kGoalYellow, {2.010, -1.000}}};
  const core::Pose2 robots[] = {{-1.5, 0.0, 0.0}, {0.0, 0.0, 0.7}, {1.0, -0.5, -2.0},
                                {-0.5, 0.8, 2.8}, {0.3, -0.2, -0.3}};
  double worst = 0.0, worst_sigmas = 0.0;
  for (const core::Pose2& world_T_robot : robots) {
    const auto poses = rig.Poses(world_T_robot, Vec3(0, 0, -10));  // no ball
    for (std::size_t c = 0; c < 2; ++c) {
      const VStereoDetections d = detectors[c]->Detect(Render(c, poses));
      ASSERT_TRUE(Finite(d));
      ASSERT_EQ(d.posts.size(), 4u);
      const Eigen::Isometry3d sensor_T_world = rig.WorldTSensor(poses, c).inverse();
      for (const auto& [colour, xy] : posts) {
        const VStereoPost* p = d.Post(colour);
        ASSERT_NE(p, nullptr);
        const std::string where = rig.scene.cameras[c].name + " " + ColourClassName(colour) + " robot at (" +
                                  std::to_string(world_T_robot.x) + ", " + std::to_string(world_T_robot.y) + ")";
        ASSERT_TRUE(p->seen()) << where << ": " << VisibilityName(p->visibility);
        const Vec3 axis = sensor_T_world * Vec3(xy.x(), xy.y(), 0.5);
        const double error = std::abs(core::WrapAngle(p->azimuth_rad - std::atan2(axis.y(), axis.x())));
        EXPECT_LT(error, 0.5 * kDeg) << where;
        EXPECT_GT(p->sigma_rad, 0.0) << where;
        worst = std::max(worst, error);
        worst_sigmas = std::max(worst_sigmas, error / p->sigma_rad);
      }
    }
  }
  std::printf("post bearing error, worst: %.3f deg (%.1f sigma)\n", worst / kDeg, worst_sigmas);
}

TEST_F(VStereoRender, ABallCutByTheRimOrTheBlindCentreIsNotSeen) {
  const Rig& rig = *rig_;
  const VStereoDetector& lower = *lower_;
  const VStereoDetector& upper = *upper_;
  const core::Pose2 world_T_robot = kStart;
  // On the lower camera's rim (elevation 37.2 degrees, 8.6 degrees in radius; the rim at 37.5):
  // the upper camera sees it whole.
  {
    const Vec3 ball = rig.BallAt(world_T_robot, 0.5, 0.38, 60.0 * kDeg);
    const auto poses = rig.Poses(world_T_robot, ball);
    const VStereoDetections dl = lower.Detect(Render(0, poses)), du = upper.Detect(Render(1, poses));
    ASSERT_TRUE(Finite(dl) && Finite(du));
    const Vec3 truth_lower = (rig.WorldTSensor(poses, 0).inverse() * ball).normalized();
    const Vec3 truth_upper = (rig.WorldTSensor(poses, 1).inverse() * ball).normalized();
    EXPECT_EQ(Nearest(dl, truth_lower), nullptr);  // no seen ball in the lower image
    const VStereoBlob* cut = Nearest(dl, truth_lower, false);
    // Too little of its outline is left for the fit (short arc), or it is reported cut.
    if (cut) {
      EXPECT_EQ(cut->visibility, Visibility::kCutByRim);
    } else {
      EXPECT_GT(dl.ball_fit.short_arc + dl.ball_fit.too_few_points + dl.ball_fit.bad_fit, 0);
    }
    const VStereoBlob* seen = Nearest(du, truth_upper);
    ASSERT_NE(seen, nullptr);
    EXPECT_LT(AngleBetween(seen->ray, truth_upper), 0.5 * kDeg);
    EXPECT_TRUE(MatchRadial(dl, du).empty());
  }
  // Under the upper camera, beside the axis (63 degrees down, 13 in radius; the blind centre
  // ends 72.9 degrees down): cut there, while the lower camera sees it whole.
  {
    const Vec3 ball = rig.BallAt(world_T_robot, 0.15, 0.0, -30.0 * kDeg);
    const auto poses = rig.Poses(world_T_robot, ball);
    const VStereoDetections dl = lower.Detect(Render(0, poses)), du = upper.Detect(Render(1, poses));
    ASSERT_TRUE(Finite(dl) && Finite(du));
    const Vec3 truth_upper = (rig.WorldTSensor(poses, 1).inverse() * ball).normalized();
    EXPECT_EQ(Nearest(du, truth_upper), nullptr);
    const VStereoBlob* cut = Nearest(du, truth_upper, false);
    ASSERT_NE(cut, nullptr);
    EXPECT_EQ(cut->visibility, Visibility::kCutByBlindCentre);
    // The lower camera sees it whole, but the pair has no match.
    const Vec3 truth_lower = (rig.WorldTSensor(poses, 0).inverse() * ball).normalized();
    EXPECT_NE(Nearest(dl, truth_lower), nullptr);
    EXPECT_TRUE(MatchRadial(dl, du).empty());
  }
}

TEST_F(VStereoRender, BlockedSectorsHideBallsAndPosts) {
  const Rig& rig = *rig_;
  const core::Pose2 world_T_robot = kStart;
  const Vec3 ball = rig.BallAt(world_T_robot, 1.0, 0.2, 40.0 * kDeg);
  const auto poses = rig.Poses(world_T_robot, ball);
  const cv::Mat image = Render(0, poses);
  const Vec3 truth = (rig.WorldTSensor(poses, 0).inverse() * ball).normalized();
  const double ball_azimuth = std::atan2(truth.y(), truth.x());
  const Vec3 red = rig.WorldTSensor(poses, 0).inverse() * Vec3(-2.010, -1.000, 0.5);
  const double red_azimuth = std::atan2(red.y(), red.x());
  // A 10-degree sector just beside the ball (its edge 2 degrees from the ball's outline) and one
  // over the red post.
  const double ball_half_width = std::asin(kBallRadius / (rig.WorldTSensor(poses, 0).inverse() * ball).norm()) /
                                 std::cos(std::asin(truth.z()));
  VStereoDetectorOptions options;
  options.blocked_sectors = {{red_azimuth - 3 * kDeg, red_azimuth + 3 * kDeg}};
  {
    const VStereoDetections d = VStereoDetector(rig.scene.cameras[0].camera, rig.colours, options).Detect(image);
    ASSERT_NE(Nearest(d, truth), nullptr);  // the ball is clear of the sector
    EXPECT_EQ(d.Post(ColourClass::kPostRed)->visibility, Visibility::kBlockedSector);
    EXPECT_TRUE(d.Post(ColourClass::kPostGreen)->seen());
    EXPECT_TRUE(d.Post(ColourClass::kGoalBlue)->seen());
  }
  options.blocked_sectors.push_back(
      {ball_azimuth + ball_half_width + 2 * kDeg, ball_azimuth + ball_half_width + 12 * kDeg});
  {
    const VStereoDetections d = VStereoDetector(rig.scene.cameras[0].camera, rig.colours, options).Detect(image);
    ASSERT_NE(Nearest(d, truth), nullptr);  // 2 degrees clear: still seen
  }
  options.blocked_sectors.back() = {ball_azimuth + 0.5 * ball_half_width, ball_azimuth + 10 * kDeg};
  {
    const VStereoDetections d = VStereoDetector(rig.scene.cameras[0].camera, rig.colours, options).Detect(image);
    EXPECT_EQ(Nearest(d, truth), nullptr);  // half the ball behind the sector: not seen
    const VStereoBlob* hidden = Nearest(d, truth, false);
    ASSERT_NE(hidden, nullptr);
    EXPECT_EQ(hidden->visibility, Visibility::kBlockedSector);
  }
  // A sector that wraps through +-180 degrees, over the ball behind the robot.
  {
    const Vec3 behind = rig.BallAt(world_T_robot, 0.8, 0.0, 178.0 * kDeg);
    const auto p = rig.Poses(world_T_robot, behind);
    const cv::Mat back = Render(0, p);
    const Vec3 t = (rig.WorldTSensor(p, 0).inverse() * behind).normalized();
    VStereoDetectorOptions wrap;
    wrap.blocked_sectors = {{175.0 * kDeg, -175.0 * kDeg}};
    const VStereoDetections open = lower_->Detect(back);
    const VStereoDetections shut = VStereoDetector(rig.scene.cameras[0].camera, rig.colours, wrap).Detect(back);
    EXPECT_NE(Nearest(open, t), nullptr);
    EXPECT_EQ(Nearest(shut, t), nullptr);
  }
}

TEST_F(VStereoRender, TwoBallsOnOneRadialLineMatchByTheirSizes) {
  const Rig& rig = *rig_;
  const VStereoDetector& lower = *lower_;
  const VStereoDetector& upper = *upper_;
  const core::Pose2 world_T_robot = kStart;
  // Near and low, far and high, at the same azimuth: in neither image does one hide the other,
  // and the azimuth alone cannot tell the pairs apart.
  const Vec3 near = rig.BallAt(world_T_robot, 0.8, 0.0, 30.0 * kDeg);
  const Vec3 far = rig.BallAt(world_T_robot, 1.6, 0.5, 30.0 * kDeg);
  const auto poses = rig.Poses(world_T_robot, near, far);
  const VStereoDetections dl = lower.Detect(Render(0, poses)), du = upper.Detect(Render(1, poses));
  const Eigen::Isometry3d lower_T_world = rig.WorldTSensor(poses, 0).inverse();
  const Eigen::Isometry3d upper_T_world = rig.WorldTSensor(poses, 1).inverse();
  const std::vector<RadialMatch> matches = MatchRadial(dl, du);
  ASSERT_EQ(matches.size(), 2u);
  for (const Vec3& ball : {near, far}) {
    const Vec3 tl = (lower_T_world * ball).normalized(), tu = (upper_T_world * ball).normalized();
    int found = 0;
    for (const RadialMatch& m : matches) {
      if (AngleBetween(m.lower_ray, tl) < 0.5 * kDeg) {
        ++found;
        EXPECT_LT(AngleBetween(m.upper_ray, tu), 0.5 * kDeg);
      }
    }
    EXPECT_EQ(found, 1);
  }
  // Without the size check the near ball's lower ray could pair with the far one's upper ray.
  RadialMatchOptions loose;
  loose.size_tolerance = 100.0;
  EXPECT_EQ(MatchRadial(dl, du, loose).size(), 2u);
}

// A synthetic image with a known answer for the ball's model fit (BallModelOptions): the upper
// camera's image of a cone of rays (axis `axis`, half-angle `radius`) in the ball class's
// colour (its box centre) on a grey background, each pixel's colour the share of 16 x 16 points
// of its area whose rays (the camera model's Unproject) fall in the cone, blurred by a 0.5 px
// Gaussian in linear light, 8-bit sRGB, with `noise` grey levels of seeded noise.
// The unit direction of an elevation and an azimuth (rad), sensor frame.
Vec3 Direction(double elevation, double azimuth) {
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

cv::Mat SyntheticBall(const optics::Camera& camera, const HlsBox& ball_class, const Vec3& axis, double radius,
                      double noise, std::uint64_t seed) {
  const int w = camera.image().width, h = camera.image().height;
  const cv::Mat hls(1, 1, CV_32FC3,
                    cv::Scalar(0.5 * (ball_class.hue_min_deg + ball_class.hue_max_deg),
                               0.5 * (ball_class.lightness_min + ball_class.lightness_max),
                               0.5 * (ball_class.saturation_min + ball_class.saturation_max)));
  cv::Mat bgr_ball;
  cv::cvtColor(hls, bgr_ball, cv::COLOR_HLS2BGR);
  const auto linear = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  const cv::Vec3f b = bgr_ball.at<cv::Vec3f>(0, 0);
  const Vec3 ball(linear(b[0]), linear(b[1]), linear(b[2]));
  const Vec3 grey = Vec3::Constant(linear(170.0 / 255.0));
  cv::Mat share = cv::Mat::zeros(h, w, CV_64FC1);
  const auto centre = camera.Project(axis);
  const int n = 16;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (!centre || std::abs(u - centre->x()) > 12 || std::abs(v - centre->y()) > 12) continue;
      int inside = 0;
      for (int a = 0; a < n; ++a) {
        for (int c = 0; c < n; ++c) {
          const auto ray = camera.Unproject(Eigen::Vector2d(u + (a + 0.5) / n - 0.5, v + (c + 0.5) / n - 0.5));
          if (ray && AngleBetween(ray->direction, axis) < radius) ++inside;
        }
      }
      share.at<double>(v, u) = static_cast<double>(inside) / (n * n);
    }
  }
  cv::GaussianBlur(share, share, cv::Size(0, 0), 0.5);
  cv::RNG rng(seed);
  cv::Mat out(h, w, CV_8UC3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double a = share.at<double>(v, u);
      const Vec3 c = a * ball + (1.0 - a) * grey;
      for (int k = 0; k < 3; ++k) {
        const double s = c[k] <= 0.0031308 ? 12.92 * c[k] : 1.055 * std::pow(c[k], 1.0 / 2.4) - 0.055;
        out.at<cv::Vec3b>(v, u)[k] = cv::saturate_cast<std::uint8_t>(255.0 * s + noise * rng.gaussian(1.0));
      }
    }
  }
  return out;
}

// The model fit on synthetic balls (SyntheticBall) of 1.8 to 2.8 px radius at eight sub-pixel
// phases, without and with 2.5 grey levels of noise: the ray within 0.05 px of the truth and the
// half-angle within 0.05 px without noise, 0.1 px with it. Measured (printed): up to 0.024 px
// (ray) and 0.008 px (half-angle) without noise, 0.053 and 0.012 px with it. The moments alone
// (the fit off) on the same images, printed for comparison, are as good on these ideal uniform
// balls (0.026 and 0.036 px): what the fit adds is on rendered balls (shaded, aliased; the
// Sweep below, docs/results/vstereo.md) and the seeds (next test).
TEST_F(VStereoRender, TheBallModelFitFindsASyntheticBallsConeToAFewHundredthsOfAPixel) {
  const optics::Camera& camera = rig_->scene.cameras[1].camera;
  const HlsBox& ball_class = *rig_->colours.Find(ColourClass::kBall);
  VStereoDetectorOptions off;
  off.ball_model.enabled = false;
  const VStereoDetector without(camera, rig_->colours, off);
  double worst[2][2] = {{0, 0}, {0, 0}}, worst_radius[2] = {0, 0};  // [noise][moments, model]
  for (int noisy = 0; noisy < 2; ++noisy) {
    for (int k = 0; k < 8; ++k) {
      const Vec3 axis = Direction((-25.0 + 0.37 * k) * kDeg, (30.0 + 0.53 * k) * kDeg);
      const double radius = 0.05 + 0.004 * k;  // rad: 1.8 to 2.8 px here
      const cv::Mat image = SyntheticBall(camera, ball_class, axis, radius, noisy ? 2.5 : 0.0, 17 + k);
      const VStereoDetections fitted = upper_->Detect(image);
      const VStereoBlob* a = Nearest(fitted, axis);
      const VStereoDetections moments = without.Detect(image);
      const VStereoBlob* b = Nearest(moments, axis);
      ASSERT_NE(a, nullptr) << k;
      ASSERT_NE(b, nullptr) << k;
      const double error = AngleBetween(a->ray, axis) / a->pitch_rad;
      const double radius_error = std::abs(a->angular_radius_rad - radius) / a->pitch_rad;
      EXPECT_LT(error, noisy ? 0.1 : 0.05) << "k " << k << " noise " << noisy;
      EXPECT_LT(radius_error, noisy ? 0.1 : 0.05) << "k " << k << " noise " << noisy;
      worst[noisy][1] = std::max(worst[noisy][1], error);
      worst_radius[noisy] = std::max(worst_radius[noisy], radius_error);
      worst[noisy][0] = std::max(worst[noisy][0], AngleBetween(b->ray, axis) / b->pitch_rad);
    }
  }
  std::printf("synthetic balls, worst ray error (px): no noise: moments %.3f, model %.3f (half-angle %.3f); "
              "2.5 grey levels: moments %.3f, model %.3f (half-angle %.3f)\n",
              worst[0][0], worst[0][1], worst_radius[0], worst[1][0], worst[1][1], worst_radius[1]);
}

// Far balls of 1.1 to 1.4 px radius, too small for the ball detector (its minimum radius and
// pixel count): not seen with the model's seeds off (seed_saturation_scale 1); with them
// (the defaults) each is found, its ray within 0.1 px (0.15 px with 2.5 grey levels of noise)
// and its half-angle within 0.15 px. An image with no ball gets no seeded ball.
TEST_F(VStereoRender, TheModelsSeedsFindFarBallsTooSmallForTheBallDetector) {
  const optics::Camera& camera = rig_->scene.cameras[1].camera;
  const HlsBox& ball_class = *rig_->colours.Find(ColourClass::kBall);
  VStereoDetectorOptions no_seeds;
  no_seeds.ball_model.seed_saturation_scale = 1.0;
  const VStereoDetector without(camera, rig_->colours, no_seeds);
  double worst[2] = {0, 0}, worst_radius = 0.0;
  for (int noisy = 0; noisy < 2; ++noisy) {
    for (int k = 0; k < 4; ++k) {
      const Vec3 axis = Direction((-21.0 + 0.41 * k) * kDeg, (91.0 + 0.57 * k) * kDeg);
      const double radius = 0.030 + 0.003 * k;  // rad: 1.1 to 1.4 px here
      const cv::Mat image = SyntheticBall(camera, ball_class, axis, radius, noisy ? 2.5 : 0.0, 5 + k);
      const VStereoDetections plain = without.Detect(image);
      EXPECT_EQ(Nearest(plain, axis), nullptr) << k;
      const VStereoDetections seeded = upper_->Detect(image);
      const VStereoBlob* b = Nearest(seeded, axis);
      ASSERT_NE(b, nullptr) << "k " << k << " noise " << noisy;
      const double error = AngleBetween(b->ray, axis) / b->pitch_rad;
      const double radius_error = std::abs(b->angular_radius_rad - radius) / b->pitch_rad;
      EXPECT_LT(error, noisy ? 0.15 : 0.1) << "k " << k << " noise " << noisy;
      EXPECT_LT(radius_error, 0.15) << "k " << k << " noise " << noisy;
      worst[noisy] = std::max(worst[noisy], error);
      worst_radius = std::max(worst_radius, radius_error);
    }
  }
  std::printf("seeded far balls, worst ray error: %.3f px (no noise), %.3f px (2.5 grey levels); half-angle %.3f px\n",
              worst[0], worst[1], worst_radius);
  int seen = 0;
  for (const VStereoBlob& blob : upper_->Detect(SyntheticBall(camera, ball_class, Vec3::UnitX(), 0.0, 2.5, 6)).blobs) {
    if (blob.colour == ColourClass::kBall) ++seen;
  }
  EXPECT_EQ(seen, 0);
}

// vstereo_grid's L1400_Z700 at azimuth 0 (the robot at the origin facing +x, the ball held
// without its stand, rendered as the vstereo scenarios render: 4 texels per pixel, 4 x 4 rays):
// the lower camera sees the ball just above the +x wall's top, against the black void, with a
// dark gap between the wall's grey and the ball. Without the fit's dark pixels and shading
// (BallModelOptions dark_fraction, shading) its ray was 0.46 degree off (the moments' cone: the
// fit did not converge); with them, within a tenth of a degree.
TEST(VStereoDetector, ABallAgainstTheVoidAboveAWallIsFittedByItsLitOutline) {
  testing::VStereoRigOptions rig_options;
  rig_options.stand = false;
  const testing::VStereoRig rig(OMNISIM_SOURCE_DIR, rig_options);
  render::RenderOptions render_options;
  render_options.texels_per_pixel = 4.0;
  render_options.supersampling = 4;
  render::Renderer renderer(rig.scene, render_options);
  const core::Pose2 world_T_robot{0.0, 0.0, 0.0};
  const Vec3 ball = rig.BallAt(world_T_robot, 1.4, 0.7, 0.0);
  const auto poses = rig.Poses(world_T_robot, ball);
  render::RenderOutputs out;
  renderer.Render(0, poses, &out, {true, false, false}, 1);
  const Vec3 truth = (rig.WorldTSensor(poses, 0).inverse() * ball).normalized();
  VStereoDetectorOptions before;
  before.ball_model.dark_fraction = 0.0;
  before.ball_model.shading = false;
  double error[2] = {0.0, 0.0};
  const VStereoDetectorOptions options[2] = {VStereoDetectorOptions(), before};
  for (int k = 0; k < 2; ++k) {
    const VStereoDetector detector(rig.scene.cameras[0].camera, rig.colours, options[k]);
    const auto found = detector.Detect(out.colour);  // Nearest points into it: keep it alive
    const VStereoBlob* b = Nearest(found, truth);
    ASSERT_NE(b, nullptr) << k;
    error[k] = AngleBetween(b->ray, truth);
  }
  std::printf("ball against the void: ray %.3f deg off (%.3f without the dark pixels and shading)\n", error[0] / kDeg,
              error[1] / kDeg);
  EXPECT_LT(error[0], 0.12 * kDeg);
  EXPECT_GT(error[1], 0.3 * kDeg);
}

// Obstacles other than the ball (`obstacle_classes`): a dark person-sized cylinder (0.2 m radius,
// 1.7 m, the `robot` class's dark grey) 1.6 m from the robot at 40 degrees, and the robot's own
// body, whose pixels the self mask (SelfBody) takes out.
TEST(VStereoDetector, ADarkObstacleIsFoundAtItsFootItsBearingAndItsWidth) {
  Rig rig;
  scene::Primitive cylinder;
  cylinder.name = "person";
  cylinder.shape = scene::Shape::kCylinder;
  cylinder.size = Vec3(0.2, 0.0, 1.7);
  cylinder.world_T_body.translation() = Vec3(0.0, 0.0, 0.85);
  cylinder.material.colour = Eigen::Vector3f(0.10f, 0.10f, 0.11f);
  rig.scene.bodies.push_back(scene::Body{"person", {cylinder}, Eigen::Isometry3d::Identity()});
  render::Renderer renderer(rig.scene);
  const double bearing = 40.0 * core::kDegToRad, range = 1.6;
  std::vector<Eigen::Isometry3d> poses = rig.Poses(kStart, Vec3(0, 0, -20));
  poses.back().translation() = Vec3(kStart.x + range * std::cos(bearing), kStart.y + range * std::sin(bearing), 0.0);
  const std::array<double, 2> min_elevation = {-90.0, -54.0};  // the upper camera: above its own mirror
  for (std::size_t c = 0; c < 2; ++c) {
    render::RenderOutputs out;
    renderer.Render(c, poses, &out, {true, false, false}, c + 1);
    VStereoDetectorOptions options;
    options.obstacle_classes = {ColourClass::kRobot};
    options.obstacle_min_elevation_deg = min_elevation[c];
    const VStereoDetections without = VStereoDetector(rig.scene.cameras[c].camera, rig.colours, options).Detect(out.colour);
    options.self_body = SelfBody{Eigen::Vector2d(0.40, 0.40), 0.30, rig.scene.cameras[c].parent_T_sensor};
    const VStereoDetector detector(rig.scene.cameras[c].camera, rig.colours, options);
    const VStereoDetections with = detector.Detect(out.colour);
    EXPECT_GT(cv::countNonZero(detector.self()), 0);
    const auto big = [](const VStereoDetections& d) {
      std::vector<const VStereoBlob*> blobs;
      for (const VStereoBlob& b : d.blobs) {
        if (b.colour == ColourClass::kRobot && b.seen() && b.pixel_count >= 20) blobs.push_back(&b);
      }
      return blobs;
    };
    // With the mask: the cylinder alone, at its bearing, its foot where its near side meets the
    // floor (1.4 m from the camera's axis, the camera 0.40 or 0.70 m up).
    const std::vector<const VStereoBlob*> found = big(with);
    ASSERT_EQ(found.size(), 1u) << "camera " << c;
    const double height = rig.scene.cameras[c].parent_T_sensor.translation().z();
    EXPECT_NEAR(found[0]->azimuth_rad, bearing, 1.0 * core::kDegToRad) << "camera " << c;
    EXPECT_NEAR(found[0]->elevation_rad, std::atan2(-height, range - 0.2), 1.5 * core::kDegToRad) << "camera " << c;
    EXPECT_NEAR(found[0]->azimuth_half_width_rad, std::asin(0.2 / range), 1.5 * core::kDegToRad) << "camera " << c;
    // The mask only takes away: without it the cylinder is found the same.
    const std::vector<const VStereoBlob*> unmasked = big(without);
    ASSERT_FALSE(unmasked.empty()) << "camera " << c;
    EXPECT_TRUE(Finite(with));
  }
  // The two feet match along their radial line.
  {
    VStereoDetectorOptions lo, up;
    lo.obstacle_classes = up.obstacle_classes = {ColourClass::kRobot};
    up.obstacle_min_elevation_deg = -54.0;
    lo.self_body = SelfBody{Eigen::Vector2d(0.40, 0.40), 0.30, rig.scene.cameras[0].parent_T_sensor};
    up.self_body = SelfBody{Eigen::Vector2d(0.40, 0.40), 0.30, rig.scene.cameras[1].parent_T_sensor};
    render::RenderOutputs a, b;
    renderer.Render(0, poses, &a, {true, false, false}, 11);
    renderer.Render(1, poses, &b, {true, false, false}, 12);
    const VStereoDetections dl = VStereoDetector(rig.scene.cameras[0].camera, rig.colours, lo).Detect(a.colour);
    const VStereoDetections du = VStereoDetector(rig.scene.cameras[1].camera, rig.colours, up).Detect(b.colour);
    int robots = 0;
    for (const RadialMatch& m : MatchRadial(dl, du)) robots += m.colour == ColourClass::kRobot;
    EXPECT_EQ(robots, 1);
  }
}

TEST(VStereoDetector, BadOptionsAndImagesAreRejected) {
  const Rig rig;
  VStereoDetectorOptions options;
  options.post_classes = {ColourClass::kBall};
  EXPECT_THROW(VStereoDetector(rig.scene.cameras[0].camera, rig.colours, options), std::invalid_argument);
  options = {};
  options.edge_sigma_px = 0.0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "edge_sigma_px");
  options = {};
  options.ball_moments.min_sectors = options.ball_moments.sectors + 1;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "ball_moments.min_sectors");
  options = {};
  options.ball_model.subsamples = 0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "ball_model.subsamples");
  options = {};
  options.ball_model.seed_saturation_scale = 0.0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "ball_model.seed_saturation_scale");
  options = {};
  options.obstacle_classes = {ColourClass::kBall};
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "obstacle_classes");
  options.obstacle_classes = {ColourClass::kPostRed};
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "obstacle_classes");
  options = {};
  options.self_body = SelfBody{Eigen::Vector2d(0.4, 0.0), 0.3, Eigen::Isometry3d::Identity()};
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->key, "self_body");
  const VStereoDetector detector(rig.scene.cameras[0].camera, rig.colours);
  EXPECT_THROW(detector.Detect(cv::Mat::zeros(10, 10, CV_8UC3)), std::invalid_argument);
  RadialMatchOptions match;
  match.max_azimuth_tolerance_deg = 0.1;
  EXPECT_THROW(MatchRadial({}, {}, match), std::invalid_argument);
  // A black image: nothing seen, nothing NaN.
  const VStereoDetections d = detector.Detect(cv::Mat::zeros(240, 256, CV_8UC3));
  EXPECT_TRUE(d.blobs.empty());
  for (const VStereoPost& p : d.posts) EXPECT_EQ(p.visibility, Visibility::kNotFound);
}

}  // namespace
}  // namespace omnisim::vision
