// The vertical stereo rig's calibration in the loop (vision/vstereo_calibration.h) on rendered
// frames of scenes/vertical_stereo.yaml whose physical cameras differ from the camera files:
// each camera's mirror centre from its dark centre disc, and the upper camera's azimuth against
// the lower's from the four posts. The truth camera is compared with only to judge the result
// (no stage ever gets it).
#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/optics/hyperbolic.h"
#include "omnisim/render/renderer.h"
#include "omnisim/vision/vstereo_calibration.h"
#include "omnisim/vision/vstereo_detector.h"
#include "vstereo_rig.h"

namespace omnisim::vision {
namespace {

constexpr double kDeg = core::kDegToRad;

struct Rig : omnisim::testing::VStereoRig {
  Rig() : VStereoRig(OMNISIM_SOURCE_DIR) {}
};

// A physical camera: the believed one with its centre moved, its focal length scaled and its
// mirror tilted and moved against the lens (runner/src/camera_truth.cpp's errors).
optics::Camera Decalibrated(const optics::Camera& believed, Eigen::Vector2d centre_shift, double focal_scale,
                            Eigen::Vector2d tilt_deg, Eigen::Vector3d offset_m) {
  optics::HyperbolicCamera::Params p = std::get<optics::HyperbolicCamera>(believed.model()).params();
  p.pinhole.cx += centre_shift.x();
  p.pinhole.cy += centre_shift.y();
  p.pinhole.fx *= focal_scale;
  p.pinhole.fy *= focal_scale;
  p.mirror_tilt = tilt_deg * kDeg;
  p.mirror_offset = offset_m;
  return optics::Camera(optics::HyperbolicCamera(p));
}

Eigen::Vector2d Centre(const optics::Camera& c) {
  const auto& p = std::get<optics::HyperbolicCamera>(c.model()).params().pinhole;
  return {p.cx, p.cy};
}

cv::Mat RenderFrame(render::Renderer& r, std::size_t camera, const std::vector<Eigen::Isometry3d>& poses,
                    std::uint64_t frame) {
  render::RenderOutputs out;
  r.Render(camera, poses, &out, {true, false, false}, frame);
  return out.colour;
}

struct Decalibration {
  Eigen::Vector2d centre_px;
  double focal_scale;
  Eigen::Vector2d tilt_deg;
  Eigen::Vector3d offset_m;
};

// The largest azimuth error (rad) of `model` against `truth` over pixels whose truth rays lie
// from `min_radius` rows out from the truth's disc to the rim, every 5 degrees of azimuth: the
// error a ball's ray has there.
double WorstAzimuthError(const optics::Camera& model, const optics::Camera& truth, double min_radius) {
  const auto& p = std::get<optics::HyperbolicCamera>(truth.model()).params().pinhole;
  const double x_scale = p.fx / p.fy;
  double worst = 0.0;
  for (int k = 0; k < 72; ++k) {
    const double a = 5.0 * k * kDeg;
    for (double r = min_radius; r < 120.0; r += 2.0) {
      const Eigen::Vector2d px(p.cx + r * x_scale * std::cos(a), p.cy + r * std::sin(a));
      const auto t = truth.Unproject(px);
      const auto m = model.Unproject(px);
      if (!t || !m) continue;
      const double e = std::abs(core::WrapAngle(std::atan2(m->direction.y(), m->direction.x()) -
                                                std::atan2(t->direction.y(), t->direction.x())));
      worst = std::max(worst, e);
    }
  }
  return worst;
}

TEST(VStereoCalibration, TheMirrorCentreFromItsDiscBringsTheAzimuthsOfADecalibratedCameraBack) {
  // The profile's errors (scenarios/vstereo_grid_real.yaml): a centre only; then seed 2's draws
  // of both cameras (out/vstereo_grid_real/camera_truth.yaml), mirror tilt and offset included.
  const Decalibration cases[] = {
      {{1.2, -0.7}, 1.0, {0.0, 0.0}, {0.0, 0.0, 0.0}},
      {{-1.909, -0.389}, 0.9829, {0.112, 0.161}, {0.000574, 0.000614, -0.000538}},
      {{0.455, -0.027}, 1.0035, {0.859, 0.211}, {-0.000951, -0.00124, 0.000765}},
  };
  for (std::size_t camera = 0; camera < 2; ++camera) {
    for (const Decalibration& d : cases) {
      Rig rig;
      const optics::Camera believed = rig.scene.cameras[camera].camera;
      const optics::Camera truth = Decalibrated(believed, d.centre_px, d.focal_scale, d.tilt_deg, d.offset_m);
      rig.scene.cameras[camera].camera = truth;
      render::Renderer renderer(rig.scene);
      const core::Pose2 pose{-1.5, 0.0, 0.0};
      const auto poses = rig.Poses(pose, rig.BallAt(pose, 1.0, 0.2, 0.5));
      const std::optional<Eigen::Vector2d> centre = MeasureMirrorCentre(RenderFrame(renderer, camera, poses, 1), believed);
      ASSERT_TRUE(centre.has_value());
      const optics::Camera calibrated = WithPrincipalPoint(believed, *centre);
      const Eigen::Vector2d error = *centre - Centre(truth);
      const double before = WorstAzimuthError(believed, truth, 15.0), after = WorstAzimuthError(calibrated, truth, 15.0);
      std::printf("%s camera, centre (%+.2f, %+.2f) px, focal x%.4f, tilt (%.2f, %.2f) deg, offset (%.2f, %.2f, %.2f) mm: "
                  "centre found %.3f px from the principal point; worst azimuth error %.3f -> %.3f deg\n",
                  rig.scene.cameras[camera].name.c_str(), d.centre_px.x(), d.centre_px.y(), d.focal_scale,
                  d.tilt_deg.x(), d.tilt_deg.y(), 1e3 * d.offset_m.x(), 1e3 * d.offset_m.y(), 1e3 * d.offset_m.z(),
                  error.norm(), before / kDeg, after / kDeg);
      EXPECT_GT(before, 1.0 * kDeg);
      if (d.offset_m.isZero() && d.tilt_deg.isZero()) {
        // An aligned mirror: the disc's centre is the principal point, and what is left is
        // that error over the radius (0.07 px at 15 px: 0.3 degrees).
        EXPECT_LT(error.norm(), 0.1);
        EXPECT_LT(after, 0.4 * kDeg);
      } else {
        // A misaligned mirror: no principal point makes the model exact (the disc moves with
        // the mirror, the world's image not quite); the disc removes most of the error, the
        // posts the rest of what the match needs (below).
        EXPECT_LT(after, 0.15 * before);
      }
    }
  }
}

// The azimuth at which `model` sees, through the pixel where `truth` images it, the robot-frame
// direction `w` of a camera turned by `yaw` about the common axis.
std::optional<double> SeenAzimuth(const optics::Camera& model, const optics::Camera& truth, double yaw,
                                  const Eigen::Vector3d& w) {
  const Eigen::Vector3d sensor = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * w;
  const auto px = truth.Project(sensor);
  if (!px) return std::nullopt;
  const auto ray = model.Unproject(*px);
  if (!ray) return std::nullopt;
  return std::atan2(ray->direction.y(), ray->direction.x());
}

TEST(VStereoCalibration, ThePostsPutTheUpperCamerasAzimuthsOnTheLowerOnes) {
  // Seed 2's draws of the profile (camera_truth.yaml of vstereo_grid_real): both cameras'
  // centres, focal lengths, mirrors and mount yaws.
  const Decalibration truth_of[2] = {
      {{-1.909, -0.389}, 0.9829, {0.112, 0.161}, {0.000574, 0.000614, -0.000538}},
      {{0.455, -0.027}, 1.0035, {0.859, 0.211}, {-0.000951, -0.00124, 0.000765}}};
  const double yaw[2] = {-0.226 * kDeg, 0.635 * kDeg};
  Rig rig;
  optics::Camera believed[2] = {rig.scene.cameras[0].camera, rig.scene.cameras[1].camera};
  optics::Camera truth[2] = {believed[0], believed[1]};
  for (std::size_t k = 0; k < 2; ++k) {
    const Decalibration& d = truth_of[k];
    truth[k] = Decalibrated(believed[k], d.centre_px, d.focal_scale, d.tilt_deg, d.offset_m);
    rig.scene.cameras[k].camera = truth[k];
    rig.scene.cameras[k].parent_T_sensor.linear() =
        Eigen::AngleAxisd(yaw[k], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  render::Renderer renderer(rig.scene);
  const core::Pose2 pose{0.0, 0.0, 0.0};  // vstereo_grid_real's robot
  const auto poses = rig.Poses(pose, Eigen::Vector3d(0, 0, -10));
  VStereoDetections seen[2];
  optics::Camera calibrated[2] = {believed[0], believed[1]};
  for (std::size_t k = 0; k < 2; ++k) {
    const std::optional<Eigen::Vector2d> centre = MeasureMirrorCentre(RenderFrame(renderer, k, poses, 1), believed[k]);
    ASSERT_TRUE(centre.has_value());
    calibrated[k] = WithPrincipalPoint(believed[k], *centre);
    seen[k] = VStereoDetector(calibrated[k], rig.colours).Detect(RenderFrame(renderer, k, poses, 2));
  }
  const std::optional<AzimuthDifference> difference = PostAzimuthDifference(seen[0], seen[1]);
  ASSERT_TRUE(difference.has_value());
  std::printf("upper - lower: %.3f + %.3f cos + %.3f sin deg\n", difference->offset_rad / kDeg,
              difference->cos_rad / kDeg, difference->sin_rad / kDeg);
  // Over the directions Table 1's balls are seen in (every 10 degrees of azimuth, -50 to +30
  // degrees of elevation from the lower camera's focus, the upper camera 0.3 m higher seeing
  // them from above): the two cameras' azimuths of one point, upper minus lower, against the
  // match's 1 degree tolerance, without and with the posts' difference.
  double worst_raw = 0.0, worst_aligned = 0.0;
  for (int a = -180; a < 180; a += 10) {
    for (double l = 0.4; l <= 1.8; l += 0.2) {
      for (double z = 0.0; z <= 0.7; z += 0.1) {
        const Eigen::Vector3d p(l * std::cos(a * kDeg), l * std::sin(a * kDeg), z);
        const auto lower = SeenAzimuth(calibrated[0], truth[0], yaw[0], p);
        const auto upper = SeenAzimuth(calibrated[1], truth[1], yaw[1], p - Eigen::Vector3d(0, 0, 0.3));
        if (!lower || !upper) continue;
        const double raw = core::WrapAngle(*upper - *lower);
        worst_raw = std::max(worst_raw, std::abs(raw));
        worst_aligned = std::max(worst_aligned, std::abs(core::WrapAngle(raw - difference->At(*lower))));
      }
    }
  }
  std::printf("worst upper - lower azimuth of one point: %.3f deg with the centres alone, %.3f with the posts\n",
              worst_raw / kDeg, worst_aligned / kDeg);
  EXPECT_GT(worst_raw, 1.0 * kDeg);
  // Measured 3.49 -> 0.52 degrees; held under 0.6, well inside the match's 1 degree floor.
  EXPECT_LT(worst_aligned, 0.6 * kDeg);
  // Aligned, the upper camera's posts are at the lower camera's azimuths.
  const VStereoDetections aligned = AlignedToLower(seen[1], *difference);
  for (const VStereoPost& p : seen[0].posts) {
    const VStereoPost* u = aligned.Post(p.colour);
    ASSERT_NE(u, nullptr);
    ASSERT_TRUE(p.seen() && u->seen());
    EXPECT_LT(std::abs(core::WrapAngle(u->azimuth_rad - p.azimuth_rad)), 0.1 * kDeg) << ColourClassName(p.colour);
    EXPECT_NEAR(std::atan2(u->ray.y(), u->ray.x()), u->azimuth_rad, 1e-9);
  }
}

}  // namespace
}  // namespace omnisim::vision
