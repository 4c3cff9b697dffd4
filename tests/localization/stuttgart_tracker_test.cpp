// The ball tracker (localization/stuttgart_tracker.h) on a simulated chip towards the robot,
// seen by the two unsynchronized 30 Hz cameras of the shipped rig with pixel noise: against the
// paper's single-frame methods, each frame paired with the other camera's latest.
#include "omnisim/localization/stuttgart_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <stdexcept>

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
  Eigen::Isometry3d world_T_robot = Eigen::Isometry3d::Identity();  // at the stamp
};

// The robot's pose at time t.
using RobotPath = std::function<Eigen::Isometry3d(double)>;

// Every frame of both cameras in [t0, t1) in which the ball is imaged, in stamp order, the robot
// on `path`.
std::vector<Frame> Frames(const FlightTruth& truth, const RobotPath& path, double t0, double t1, std::uint64_t seed) {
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
      const Eigen::Isometry3d world_T_robot = path(t);
      const Vec3 robot_p = world_T_robot.inverse() * world_p;
      if (robot_p.head<2>().norm() < 1.0) continue;  // at the robot
      const std::optional<BallRay> ray = ObserveBall(is_omni ? omni : front, robot_p, t, noise, &rng,
                                                     is_omni ? omni_options : front_options);
      if (ray) frames.push_back({*ray, world_p, world_T_robot});
    }
  }
  return frames;
}

std::vector<Frame> Frames(const FlightTruth& truth, const Eigen::Isometry3d& world_T_robot, double t0, double t1,
                          std::uint64_t seed) {
  return Frames(truth, [world_T_robot](double) { return world_T_robot; }, t0, t1, seed);
}

BallTrackerOptions Options() { return {}; }

double Rms(const std::vector<double>& errors) {
  double sum = 0.0;
  for (const double e : errors) sum += e * e;
  return errors.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(errors.size()));
}

// Five noise seeds of the same chip. The tracker is consistent (the position's normalized error
// squared averages about its 3 degrees of freedom), far better than the paired methods, and
// better than the perspective size estimate, whose range noise (2 % per frame at 4-5 m) it can
// only average down as fast as the flight lets it learn the velocity.
TEST(StuttgartTracker, BeatsEverySingleFrameMethodOnAnUnsynchronizedChip) {
  const Eigen::Isometry3d world_T_robot = WorldTRobot();
  const BallFlightModel model;
  const FlightTruth truth(model, KickTowardsRobot(world_T_robot), 2.0);
  const Vec3 true_landing = truth.bounces().front().head<3>();
  const double true_time = truth.bounce_times().front();
  double sum_track = 0.0, sum_persp = 0.0, sum_landing = 0.0;
  const int seeds = 5;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    SCOPED_TRACE(seed);
    const std::vector<Frame> frames = Frames(truth, world_T_robot, 0.0, 2.0, seed);
    ASSERT_GT(frames.size(), 40u);
    BallTracker tracker(Options());
    std::optional<BallRay> last_omni, last_front;
    std::vector<double> omni_e, persp_e, tri_e, comb_e, track_e;
    double nees = 0.0;
    int nees_frames = 0;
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
      EXPECT_NE(tracker.Add(f.ray, world_T_robot), TrackerUpdate::kTooOld);
      ASSERT_TRUE(tracker.latest());
      const BallEstimate est = *tracker.latest();
      EXPECT_NEAR(est.stamp, f.ray.stamp, 1e-12);
      EXPECT_TRUE(est.state.allFinite() && est.covariance.allFinite());
      const Vec3 e = est.position() - f.truth;
      if (f.ray.stamp >= 0.2) track_e.push_back(e.norm());
      if (f.ray.stamp >= 0.1) {  // after the restart in 3D
        nees += e.dot(est.covariance.topLeftCorner<3, 3>().ldlt().solve(e));
        ++nees_frames;
      }
      if (!landing && f.ray.stamp >= 0.4) {
        landing = tracker.PredictLanding();
        landing_asked = est.stamp;
      }
    }
    ASSERT_TRUE(landing);
    const double landing_error = (landing->position - true_landing).norm();
    std::printf("seed %d: RMS 3D error: omni %.3f, perspective %.3f, triangulation %.3f, combination %.3f, "
                "tracker %.3f m; NEES %.2f; landing (asked at %.2f s) %.3f m, %.3f s off\n",
                static_cast<int>(seed), Rms(omni_e), Rms(persp_e), Rms(tri_e), Rms(comb_e), Rms(track_e),
                nees / nees_frames, landing_asked, landing_error, landing_asked + landing->dt - true_time);
    // The track starts on the ball lying still (the omni ground estimate); the kick is taken up
    // without a restart: the first rejected fix near the lying ball re-opens the velocity.
    EXPECT_EQ(tracker.starts(), 1);
    EXPECT_EQ(tracker.kicks(), 1);
    EXPECT_LT(Rms(track_e), 0.25 * Rms(tri_e));
    EXPECT_LT(Rms(track_e), 0.7 * Rms(comb_e));
    EXPECT_GT(nees / nees_frames, 1.0);
    EXPECT_LT(nees / nees_frames, 6.0);
    EXPECT_LT(landing_error, 0.35);
    EXPECT_NEAR(landing_asked + landing->dt, true_time, 0.03);
    sum_track += Rms(track_e);
    sum_persp += Rms(persp_e);
    sum_landing += landing_error;
  }
  std::printf("mean over %d seeds: tracker %.3f m, perspective %.3f m; landing %.3f m\n", seeds, sum_track / seeds,
              sum_persp / seeds, sum_landing / seeds);
  EXPECT_LT(sum_track, 0.75 * sum_persp);
  EXPECT_LT(sum_landing / seeds, 0.15);
}

// The frames of the chip (seed 1), as the first test sees them.
struct Chip {
  Eigen::Isometry3d world_T_robot = WorldTRobot();
  FlightTruth truth{BallFlightModel{}, KickTowardsRobot(WorldTRobot()), 2.0};
  std::vector<Frame> frames = Frames(truth, world_T_robot, 0.0, 2.0, 1);
};

TEST(StuttgartTracker, LateFramesAreReplayedInStampOrder) {
  const Chip chip;
  BallTracker in_order(Options()), shuffled(Options());
  std::vector<Frame> late = chip.frames;
  // After 0.3 s every front frame arrives after the omni frame half a period later.
  for (std::size_t i = 0; i + 1 < late.size(); ++i) {
    if (late[i].ray.stamp > 0.3 && late[i].ray.camera == StereoCamera::kPerspective &&
        late[i + 1].ray.camera == StereoCamera::kOmni && late[i + 1].ray.stamp - late[i].ray.stamp < 0.6 / kRate) {
      std::swap(late[i], late[i + 1]);
      ++i;
    }
  }
  for (const Frame& f : chip.frames) in_order.Add(f.ray, chip.world_T_robot);
  int replayed = 0;
  for (const Frame& f : late) {
    const double newest = shuffled.latest() ? shuffled.latest()->stamp : -1.0;
    const TrackerUpdate r = shuffled.Add(f.ray, chip.world_T_robot);
    if (f.ray.stamp < newest) {
      ++replayed;
      EXPECT_EQ(r, TrackerUpdate::kAccepted) << f.ray.stamp << " newest " << newest;
    }
  }
  EXPECT_GT(replayed, 10);
  ASSERT_TRUE(in_order.latest() && shuffled.latest());
  EXPECT_EQ(in_order.latest()->stamp, shuffled.latest()->stamp);
  EXPECT_LT((in_order.latest()->state - shuffled.latest()->state).norm(), 1e-9);
  EXPECT_LT((in_order.latest()->covariance - shuffled.latest()->covariance).norm(), 1e-9);
  // Older than the replay window: refused, nothing changes.
  BallRay old = chip.frames.front().ray;
  const BallEstimate before = *shuffled.latest();
  EXPECT_EQ(shuffled.Add(old, chip.world_T_robot), TrackerUpdate::kTooOld);
  EXPECT_EQ((shuffled.latest()->state - before.state).norm(), 0.0);
}

TEST(StuttgartTracker, GatesAnOutlierAndPredictsAhead) {
  const Chip chip;
  BallTracker tracker(Options());
  bool injected = false;
  for (const Frame& f : chip.frames) {
    if (!injected && f.ray.stamp > 0.5 && f.ray.camera == StereoCamera::kPerspective) {
      BallRay wrong = f.ray;  // a false detection 10 degrees off
      wrong.direction = Eigen::AngleAxisd(10.0 * core::kDegToRad, Vec3::UnitZ()) * wrong.direction;
      const Vec3 before = tracker.latest()->position();
      EXPECT_EQ(tracker.Add(wrong, chip.world_T_robot), TrackerUpdate::kRejected);
      EXPECT_LT((tracker.latest()->position() - before).norm(), 0.2);  // predicted, not pulled
      EXPECT_EQ(tracker.rejected_in_a_row(), 1);
      injected = true;
    }
    tracker.Add(f.ray, chip.world_T_robot);
    if (injected) {
      EXPECT_EQ(tracker.rejected_in_a_row(), 0);
    }
    if (f.ray.stamp > 0.6) break;
  }
  ASSERT_TRUE(injected);
  EXPECT_EQ(tracker.starts(), 1);  // the kick is taken up without a restart
  EXPECT_EQ(tracker.kicks(), 1);
  // The state 0.1 s ahead, and never for the past.
  const double now = tracker.latest()->stamp;
  const std::optional<BallEstimate> ahead = tracker.StateAt(now + 0.1);
  ASSERT_TRUE(ahead);
  EXPECT_LT((ahead->position() - chip.truth.At(now + 0.1).head<3>()).norm(), 0.05);
  EXPECT_GT(ahead->covariance.trace(), tracker.latest()->covariance.trace());
  EXPECT_FALSE(tracker.StateAt(now - 0.01));
  // A ball no camera sees any more (behind the robot, in a goal) sends no rays: the track is
  // lost lost_after after its last accepted update, and is not predicted on beyond it.
  const double lost = tracker.options().lost_after;
  EXPECT_TRUE(tracker.StateAt(now + 0.9 * lost));
  EXPECT_FALSE(tracker.StateAt(now + 1.1 * lost));
}

// A goalkeeper's question: where and when does the ball cross the goal line's plane?
TEST(StuttgartTracker, PredictsWhereThePathCrossesAPlane) {
  const Chip chip;
  BallTracker tracker(Options());
  EXPECT_FALSE(tracker.PredictPlaneCrossing(0.0));
  for (const Frame& f : chip.frames) {
    if (f.ray.stamp > 0.5) break;
    tracker.Add(f.ray, chip.world_T_robot);
  }
  const double now = tracker.latest()->stamp;
  const double t_cross = 1.0;  // s, after the first bounce
  const Vec3 truth = chip.truth.At(t_cross).head<3>();
  const std::optional<BallEvent> crossing = tracker.PredictPlaneCrossing(truth.x());
  ASSERT_TRUE(crossing);
  std::printf("plane crossing predicted at %.2f s: %.3f m and %.3f s off\n", now,
              (crossing->position - truth).norm(), now + crossing->dt - t_cross);
  EXPECT_LT((crossing->position - truth).norm(), 0.2);
  EXPECT_NEAR(now + crossing->dt, t_cross, 0.08);
}

// A flat shot: rolling along the floor towards the robot at 6 m/s. The floor model holds the
// height; the tracker follows the ball and says where it crosses a plane, and that it will not
// land.
TEST(StuttgartTracker, FollowsAFlatShotOnTheFloor) {
  const Eigen::Isometry3d world_T_robot = WorldTRobot();
  BallState start;
  start << world_T_robot * Vec3(6.0, 0.5, 0.11), world_T_robot.linear() * Vec3(-6.0, -0.3, 0.0);
  const FlightTruth truth(BallFlightModel{}, start, 1.2);
  const std::vector<Frame> frames = Frames(truth, world_T_robot, 0.0, 1.2, 3);
  BallTracker tracker(Options());
  std::vector<double> errors;
  std::optional<BallEvent> crossing;
  double asked = 0.0;
  const double t_cross = 0.7;
  const Vec3 at_cross = truth.At(t_cross).head<3>();
  for (const Frame& f : frames) {
    tracker.Add(f.ray, world_T_robot);
    if (f.ray.stamp >= 0.2) errors.push_back((tracker.latest()->position() - f.truth).norm());
    if (!crossing && f.ray.stamp >= 0.3) {
      EXPECT_FALSE(tracker.PredictLanding());
      crossing = tracker.PredictPlaneCrossing(at_cross.x());
      asked = tracker.latest()->stamp;
    }
  }
  ASSERT_TRUE(crossing);
  std::printf("flat shot: RMS %.3f m over %zu frames; crossing asked at %.2f s: %.3f m, %.3f s off\n", Rms(errors),
              errors.size(), asked, (crossing->position - at_cross).norm(), asked + crossing->dt - t_cross);
  // The first start (the omni ground estimate, at rest) is rejected by the moving ball; the
  // restart fits the fixes' velocity.
  EXPECT_LE(tracker.starts(), 2);
  EXPECT_LT(Rms(errors), 0.05);
  EXPECT_LT((crossing->position - at_cross).norm(), 0.1);
  EXPECT_NEAR(asked + crossing->dt, t_cross, 0.05);
}

// The robot drives (1 m/s sideways) and turns (20 degrees/s) while the chip flies: every frame
// comes with the pose at its own stamp, and the world track is as good as from a robot at rest.
TEST(StuttgartTracker, FusesFramesFromAMovingRobot) {
  const RobotPath path = [](double t) {
    Eigen::Isometry3d pose = WorldTRobot();
    pose.translate(Vec3(0.0, 1.0 * t, 0.0));
    pose.rotate(Eigen::AngleAxisd(20.0 * core::kDegToRad * t, Vec3::UnitZ()));
    return pose;
  };
  const FlightTruth truth(BallFlightModel{}, KickTowardsRobot(WorldTRobot()), 1.0);
  const std::vector<Frame> frames = Frames(truth, path, 0.0, 1.0, 2);
  BallTracker tracker(Options());
  std::vector<double> errors;
  for (const Frame& f : frames) {
    tracker.Add(f.ray, f.world_T_robot);
    if (f.ray.stamp >= 0.2) errors.push_back((tracker.latest()->position() - f.truth).norm());
  }
  std::printf("moving robot: tracker RMS %.3f m over %zu frames\n", Rms(errors), errors.size());
  EXPECT_GT(errors.size(), 20u);
  EXPECT_LT(Rms(errors), 0.06);
}

TEST(StuttgartTracker, OptionsAreValidated) {
  EXPECT_FALSE(BallTrackerOptions{}.Validate());
  BallTrackerOptions o;
  o.model.restitution = -0.1;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->key, "model.restitution");
  o = {};
  o.reset_after = 0;
  EXPECT_EQ(o.Validate()->key, "reset_after");
  EXPECT_THROW(BallTracker{o}, std::invalid_argument);
}

}  // namespace
}  // namespace omnisim::localization
