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
#include "omnisim/localization/vstereo_pose.h"
#include "omnisim/optics/hyperbolic.h"
#include "omnisim/render/renderer.h"
#include "omnisim/scene/pose.h"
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

// One camera as the profile drew it (out/vstereo_grid_real/camera_truth.yaml): the lens and
// mirror, and the mount's rotation (roll, pitch, yaw) and shift against its nominal place.
struct DrawnCamera {
  Decalibration optics;
  Eigen::Vector3d rotate_deg;
  Eigen::Vector3d position_m;
};

// The elevation (rad) at which `model` sees, through the pixel where the physical camera images
// it, the robot-frame point `p`; the physical camera's mount is `robot_T_sensor`.
std::optional<std::pair<double, double>> SeenAzimuthElevation(const optics::Camera& model,
                                                                const optics::Camera& truth,
                                                                const Eigen::Isometry3d& robot_T_sensor,
                                                                const Eigen::Vector3d& p) {
  const auto px = truth.Project(robot_T_sensor.inverse() * p);
  if (!px) return std::nullopt;
  const auto ray = model.Unproject(*px);
  if (!ray) return std::nullopt;
  const Eigen::Vector3d& d = ray->direction;
  return std::make_pair(std::atan2(d.y(), d.x()), std::atan2(d.z(), std::hypot(d.x(), d.y())));
}

TEST(VStereoCalibration, ThePostsTopsBringBothCamerasElevationsBack) {
  // Seeds 1 and 2 of the profile (camera_truth.yaml of vstereo_grid_real), everything drawn:
  // centres, focal lengths, mirrors, mounts.
  const DrawnCamera seeds[2][2] = {
      {{{{-1.024, -0.995}, 0.97759, {-0.415, -0.297}, {0.0000047, 0.000234, -0.000745}},
        {0.437, 0.579, 0.016}, {0.00149, 0.00081, -0.00218}},
       {{{0.840, 0.705}, 1.00348, {0.800, -0.224}, {-0.000178, 0.000776, 0.0000304}},
        {-0.319, -0.326, 0.140}, {-0.00024, 0.00389, 0.00051}}},
      {{{{-1.909, -0.389}, 0.98293, {0.112, 0.161}, {0.000574, 0.000614, -0.000538}},
        {0.150, 0.084, -0.226}, {-0.00005, -0.00066, -0.00342}},
       {{{0.455, -0.027}, 1.00354, {0.859, 0.211}, {-0.000951, -0.00124, 0.000765}},
        {-0.154, 0.132, 0.635}, {0.00241, 0.00116, 0.00238}}}};
  const localization::PostRectangle field{2.010, 1.000};
  const double post_height = 1.0, post_radius = 0.05;  // worlds/vertical_stereo_field.yaml's posts
  for (int seed = 0; seed < 2; ++seed) {
    Rig rig;
    const optics::Camera believed[2] = {rig.scene.cameras[0].camera, rig.scene.cameras[1].camera};
    const Eigen::Isometry3d nominal[2] = {rig.scene.cameras[0].parent_T_sensor, rig.scene.cameras[1].parent_T_sensor};
    optics::Camera truth[2] = {believed[0], believed[1]};
    Eigen::Isometry3d mount[2] = {nominal[0], nominal[1]};
    for (std::size_t k = 0; k < 2; ++k) {
      const DrawnCamera& d = seeds[seed][k];
      truth[k] = Decalibrated(believed[k], d.optics.centre_px, d.optics.focal_scale, d.optics.tilt_deg,
                              d.optics.offset_m);
      mount[k].linear() = scene::PoseFromRpyDeg(Eigen::Vector3d::Zero(), d.rotate_deg).linear() * nominal[k].linear();
      mount[k].translation() += d.position_m;
      rig.scene.cameras[k].camera = truth[k];
      rig.scene.cameras[k].parent_T_sensor = mount[k];
    }
    render::Renderer renderer(rig.scene);
    const core::Pose2 pose{0.0, 0.0, 0.0};  // vstereo_grid_real's robot
    const auto poses = rig.Poses(pose, Eigen::Vector3d(0, 0, -10));
    // What the software does: each camera's centre from its disc (frame 1), then three frames'
    // posts; the pose from the lower camera's bearings; the tops' errors fitted per frame, the
    // median over the three.
    optics::Camera calibrated[2] = {believed[0], believed[1]};
    for (std::size_t k = 0; k < 2; ++k) {
      const auto centre = MeasureMirrorCentre(RenderFrame(renderer, k, poses, 1), believed[k]);
      ASSERT_TRUE(centre.has_value());
      calibrated[k] = WithPrincipalPoint(believed[k], *centre);
    }
    const double heights[2] = {nominal[0].translation().z(), nominal[1].translation().z()};
    ElevationCalibration calibration[2] = {ElevationCalibration(3), ElevationCalibration(3)};
    for (std::uint64_t frame = 2; frame <= 4; ++frame) {
      VStereoDetections seen[2];
      cv::Mat image[2];
      for (std::size_t k = 0; k < 2; ++k) {
        image[k] = RenderFrame(renderer, k, poses, frame);
        seen[k] = VStereoDetector(calibrated[k], rig.colours).Detect(image[k]);
      }
      std::vector<localization::PostBearing> bearings;
      const auto classes = VStereoDetectorOptions::FieldPostClasses();
      for (std::size_t i = 0; i < 4; ++i) {
        const VStereoPost* p = seen[0].Post(classes[i]);
        if (p && p->seen()) bearings.push_back({field.Posts()[i], p->azimuth_rad});
      }
      ASSERT_EQ(bearings.size(), 4u);
      const auto fix = localization::SolveBearingPose(bearings);
      ASSERT_TRUE(fix && fix->converged);
      for (std::size_t k = 0; k < 2; ++k) {
        std::vector<PostTopElevation> tops;
        for (std::size_t i = 0; i < 4; ++i) {
          const VStereoPost* p = seen[k].Post(classes[i]);
          if (!p || !p->seen()) continue;
          const auto top = MeasurePostTop(image[k], calibrated[k], *p);
          if (!top) continue;
          const Eigen::Vector2d q = fix->world_T_robot.Inverse() * field.Posts()[i];
          tops.push_back({p->azimuth_rad, *top, ExpectedPostTop(q.norm(), post_height, post_radius, heights[k])});
        }
        EXPECT_GE(tops.size(), 3u) << "camera " << k << ", frame " << frame;
        calibration[k].Add(tops);
      }
    }
    for (std::size_t k = 0; k < 2; ++k) {
      const ElevationError& e = calibration[k].error();
      std::printf("seed %d, %s camera: measured - expected elevation %.3f + %.3f cos + %.3f sin deg (%d frames)\n",
                  seed + 1, rig.scene.cameras[k].name.c_str(), e.offset_rad / kDeg, e.cos_rad / kDeg,
                  e.sin_rad / kDeg, calibration[k].found());
      EXPECT_EQ(calibration[k].found(), 3);
    }
    // Judged against the truth over Table 1's points (every 10 degrees of azimuth, L 0.4 to 1.8
    // m, Z 0 to 0.7 m above the lower focus): each camera's elevation error, and the horizontal
    // distance of eq. (1), L = B / (tan el_1 - tan el_2) with the believed baseline, without and
    // with the correction.
    const double baseline = heights[1] - heights[0];
    double el_before[2] = {0, 0}, el_after[2] = {0, 0};
    double dl_before = 0, dl_after = 0, far_before = 0, far_after = 0;
    int n = 0, n_far = 0;
    for (int a = -180; a < 180; a += 10) {
      for (int li = 2; li <= 9; ++li) {
        const double l = 0.2 * li;
        for (int zi = 0; zi <= 7; ++zi) {
          const double z = heights[0] + 0.1 * zi;
          const Eigen::Vector3d p(l * std::cos(a * kDeg), l * std::sin(a * kDeg), z);
          double tan_before[2], tan_after[2];
          bool ok = true;
          for (std::size_t k = 0; k < 2 && ok; ++k) {
            const auto seen = SeenAzimuthElevation(calibrated[k], truth[k], mount[k], p);
            if (!seen) {
              ok = false;
              break;
            }
            const double true_el = std::atan2(z - heights[k], l);
            const double corrected = seen->second - calibration[k].error().At(seen->first);
            el_before[k] = std::max(el_before[k], std::abs(seen->second - true_el));
            el_after[k] = std::max(el_after[k], std::abs(corrected - true_el));
            tan_before[k] = std::tan(seen->second);
            tan_after[k] = std::tan(corrected);
          }
          if (!ok) continue;
          const double before = std::abs(baseline / (tan_before[0] - tan_before[1]) - l);
          const double after = std::abs(baseline / (tan_after[0] - tan_after[1]) - l);
          dl_before += before;
          dl_after += after;
          ++n;
          if (li >= 7) {
            far_before += before;
            far_after += after;
            ++n_far;
          }
        }
      }
    }
    ASSERT_GT(n, 1900);
    dl_before /= n;
    dl_after /= n;
    far_before /= n_far;
    far_after /= n_far;
    std::printf("seed %d: worst elevation error lower %.3f -> %.3f deg, upper %.3f -> %.3f deg; eq. (1)'s mean |L| "
                "error %.1f -> %.1f mm (L >= 1.4 m: %.1f -> %.1f mm) over %d points\n",
                seed + 1, el_before[0] / kDeg, el_after[0] / kDeg, el_before[1] / kDeg, el_after[1] / kDeg,
                1e3 * dl_before, 1e3 * dl_after, 1e3 * far_before, 1e3 * far_after, n);
    // Measured: 164.9 -> 14.6 mm (seed 1) and 153.9 -> 18.5 mm (seed 2), 274 -> 22 and 250 -> 24
    // mm at L >= 1.4 m; worst elevation error 0.82 -> 0.49 and 2.21 -> 0.48 degrees (seed 1),
    // 1.72 -> 0.95 and 2.17 -> 0.55 (seed 2; the worst far from the posts' elevations).
    EXPECT_GT(dl_before, 0.1);
    EXPECT_LT(dl_after, 0.03);
    EXPECT_LT(dl_after, 0.2 * dl_before);
    EXPECT_LT(far_after, 0.035);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(el_after[k], 1.1 * kDeg) << k;
      EXPECT_LT(el_after[k], 0.7 * el_before[k]) << k;  // 0.60 for seed 1's lower camera
    }
  }
}

TEST(VStereoCalibration, TheElevationErrorIsFittedAndTakenOffTheBlobs) {
  // Four posts at the field's azimuths from the centre, an error 0.5 + 0.8 cos - 0.3 sin degrees.
  const ElevationError truth{0.5 * kDeg, 0.8 * kDeg, -0.3 * kDeg};
  std::vector<PostTopElevation> tops;
  for (double az : {26.45, 153.55, -153.55, -26.45}) {
    const double expected = ExpectedPostTop(2.245, 1.0, 0.05, 0.4);
    tops.push_back({az * kDeg, expected + truth.At(az * kDeg), expected});
  }
  EXPECT_NEAR(ExpectedPostTop(2.245, 1.0, 0.05, 0.4), std::atan2(0.6, 2.195), 1e-12);
  EXPECT_NEAR(ExpectedPostTop(2.245, 1.0, 0.05, 1.2), std::atan2(-0.2, 2.295), 1e-12);
  const std::optional<ElevationError> fit = FitElevationError(tops);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->offset_rad, truth.offset_rad, 1e-9);
  EXPECT_NEAR(fit->cos_rad, truth.cos_rad, 1e-9);
  EXPECT_NEAR(fit->sin_rad, truth.sin_rad, 1e-9);
  // Two posts: the offset alone, their mean.
  tops.resize(2);
  const std::optional<ElevationError> two = FitElevationError(tops);
  ASSERT_TRUE(two.has_value());
  EXPECT_NEAR(two->offset_rad, 0.5 * (truth.At(26.45 * kDeg) + truth.At(153.55 * kDeg)), 1e-12);
  EXPECT_EQ(two->cos_rad, 0.0);
  EXPECT_FALSE(FitElevationError({}).has_value());
  // The median over the pairs; a pair without posts does not count.
  ElevationCalibration calibration(2);
  calibration.Add({});
  EXPECT_EQ(calibration.found(), 0);
  calibration.Add({{0.0, 0.010, 0.0}});
  calibration.Add({{0.0, 0.020, 0.0}});
  calibration.Add({{0.0, 0.900, 0.0}});  // past the pairs: not measured
  EXPECT_EQ(calibration.found(), 2);
  EXPECT_NEAR(calibration.error().offset_rad, 0.015, 1e-12);
  // A blob's ray moved down by the error at its azimuth, its azimuth kept.
  VStereoDetections seen;
  VStereoBlob b;
  b.azimuth_rad = 0.7;
  b.elevation_rad = -0.2;
  b.ray = Eigen::Vector3d(std::cos(-0.2) * std::cos(0.7), std::cos(-0.2) * std::sin(0.7), std::sin(-0.2));
  seen.blobs.push_back(b);
  const VStereoDetections corrected = ElevationCorrected(seen, truth);
  const Eigen::Vector3d& r = corrected.blobs[0].ray;
  EXPECT_NEAR(r.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::atan2(r.y(), r.x()), 0.7, 1e-12);
  EXPECT_NEAR(std::atan2(r.z(), std::hypot(r.x(), r.y())), -0.2 - truth.At(0.7), 1e-12);
  EXPECT_NEAR(corrected.blobs[0].elevation_rad, -0.2 - truth.At(0.7), 1e-12);
}

}  // namespace
}  // namespace omnisim::vision
