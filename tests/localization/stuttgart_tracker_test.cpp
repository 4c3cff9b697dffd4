// The ball tracker (localization/stuttgart_tracker.h) on a simulated chip towards the robot,
// seen by the two unsynchronized 30 Hz cameras of the shipped rig with pixel noise: against the
// paper's single-frame methods, each frame paired with the other camera's latest.
#include "omnisim/localization/stuttgart_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "stuttgart_fixtures.h"
#include "stuttgart_flight_truth.h"

namespace omnisim::localization {
namespace {

using testing::FlightTruth;
using testing::ObserveBall;
using Vec3 = Eigen::Vector3d;

constexpr double kRate = 30.0;  // Hz, both cameras; the front camera half a frame later

Eigen::Isometry3d WorldTRobot() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Vec3(1.0, 2.0, 0.0));
  t.rotate(Eigen::AngleAxisd(30.0 * core::kDegToRad, Vec3::UnitZ()));
  return t;
}

// A chip from 6 m ahead towards the robot: 7 m/s at 35 degrees, landing some 2 m ahead.
BallState KickTowardsRobot(const Eigen::Isometry3d& world_T_robot, Vec3 robot_p = Vec3(6.0, 0.8, 0.11),
                           double speed = 7.0) {
  const Vec3 heading = Vec3(-1.0, -0.12, 0.0).normalized();
  const double elevation = 35.0 * core::kDegToRad;
  const Vec3 robot_v = speed * (std::cos(elevation) * heading + std::sin(elevation) * Vec3::UnitZ());
  BallState x;
  x << world_T_robot * robot_p, world_T_robot.linear() * robot_v;
  return x;
}

struct Frame {
  BallRay ray;   // robot frame
  Vec3 truth;    // world, at the stamp
};

// Every frame of both cameras in [t0, t1) in which the ball is imaged, in stamp order.
std::vector<Frame> Frames(const FlightTruth& truth, const Eigen::Isometry3d& world_T_robot, double t0, double t1,
                          std::uint64_t seed) {
  core::Rng rng(seed);
  const testing::DetectionNoise noise{0.5, 0.3};
  BallRayOptions omni_options;
  omni_options.pixel_sigma = 0.5;
  omni_options.radius_sigma_px = 0.3;
  omni_options.size_range = false;
  BallRayOptions front_options = omni_options;
  front_options.size_range = true;
  const MountedCamera omni = testing::StuttgartOmni();
  const MountedCamera front = testing::StuttgartFront();
  std::vector<Frame> frames;
  for (int k = 0;; ++k) {
    const double t_omni = t0 + k / kRate;
    if (t_omni >= t1) break;
    for (const double t : {t_omni, t_omni + 0.5 / kRate}) {
      const bool is_omni = t == t_omni;
      const Vec3 world_p = truth.At(t - t0).head<3>();
      const Vec3 robot_p = world_T_robot.inverse() * world_p;
      if (robot_p.head<2>().norm() < 1.0) continue;  // at the robot
      const std::optional<BallRay> ray = ObserveBall(is_omni ? omni : front, robot_p, t, noise, &rng,
                                                     is_omni ? omni_options : front_options);
      if (ray) frames.push_back({*ray, world_p});
    }
  }
  return frames;
}

BallTrackerOptions Options() { return {}; }

double Rms(const std::vector<double>& errors) {
  double sum = 0.0;
  for (const double e : errors) sum += e * e;
  return errors.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(errors.size()));
}

TEST(StuttgartTracker, BeatsEverySingleFrameMethodOnAnUnsynchronizedChip) {
  const Eigen::Isometry3d world_T_robot = WorldTRobot();
  const BallFlightModel model;
  const FlightTruth truth(model, KickTowardsRobot(world_T_robot), 2.0);
  const std::vector<Frame> frames = Frames(truth, world_T_robot, 0.0, 2.0, 1);
  ASSERT_GT(frames.size(), 40u);

  BallTracker tracker(Options());
  std::optional<BallRay> last_omni, last_front;
  std::vector<double> omni_e, persp_e, tri_e, comb_e, track_e;
  std::optional<BallEvent> landing;
  double landing_asked = 0.0;
  for (const Frame& f : frames) {
    const Vec3 robot_truth = world_T_robot.inverse() * f.truth;
    (f.ray.camera == StereoCamera::kOmni ? last_omni : last_front) = f.ray;
    if (f.ray.camera == StereoCamera::kOmni) {
      if (const auto e = EstimateOmni(f.ray)) omni_e.push_back((*e - robot_truth).norm());
    } else if (const auto e = EstimatePerspective(f.ray)) {
      persp_e.push_back((*e - robot_truth).norm());
    }
    if (last_omni && last_front) {
      if (const auto e = EstimateTriangulation(*last_omni, *last_front)) tri_e.push_back((*e - robot_truth).norm());
      if (const auto e = EstimateCombination(*last_omni, *last_front)) comb_e.push_back((*e - robot_truth).norm());
    }
    const TrackerUpdate result = tracker.Add(f.ray, world_T_robot);
    EXPECT_NE(result, TrackerUpdate::kTooOld);
    ASSERT_TRUE(tracker.latest());
    EXPECT_NEAR(tracker.latest()->stamp, f.ray.stamp, 1e-12);
    EXPECT_TRUE(tracker.latest()->state.allFinite());
    if (f.ray.stamp >= 0.2) track_e.push_back((tracker.latest()->position() - f.truth).norm());
    if (!landing && f.ray.stamp >= 0.4) {
      landing = tracker.PredictLanding();
      landing_asked = tracker.latest()->stamp;
    }
  }
  std::printf("RMS 3D error: omni %.3f, perspective %.3f, triangulation %.3f, combination %.3f, tracker %.3f m "
              "(%zu tracker frames)\n",
              Rms(omni_e), Rms(persp_e), Rms(tri_e), Rms(comb_e), Rms(track_e), track_e.size());
  // The track starts on the ball lying still (the omni ground estimate); the kick leaves the
  // floor model behind, the gate rejects reset_after frames and the track restarts in 3D.
  EXPECT_EQ(tracker.starts(), 2);
  // The target: at most half the best single-frame method's RMS.
  EXPECT_LT(Rms(track_e), 0.5 * std::min({Rms(persp_e), Rms(tri_e), Rms(comb_e)}));
  // Where and when the chip first lands, asked 0.4 s into the flight.
  ASSERT_TRUE(landing);
  const Vec3 true_landing = truth.bounces().front().head<3>();
  const double true_time = truth.bounce_times().front();
  std::printf("landing predicted at %.2f s: %.3f m and %.3f s off\n", landing_asked,
              (landing->position - true_landing).norm(), landing_asked + landing->dt - true_time);
  EXPECT_LT((landing->position - true_landing).norm(), 0.15);
  EXPECT_NEAR(landing_asked + landing->dt, true_time, 0.03);
}

}  // namespace
}  // namespace omnisim::localization
