// Beyond the paper: one extended Kalman filter over the ball's position and velocity in the
// world frame that fuses every camera's BallRay at its own stamp (no pairing by arrival), with
// the ballistic model of stuttgart_ball_flight.h. The paper's Figs. 6 and 7 show the zig-zag
// that pairing unsynchronized frames makes; predicting to each frame's stamp removes it.
//
//   predict   PropagateBall to the stamp, covariance F P F^T + Q, Q white acceleration noise
//             (accel_sigma^2 per second, each axis) plus bounce_velocity_sigma^2 on the
//             velocity when a bounce happened on the way;
//   update    the direction from the viewpoint to the predicted centre, expressed in two
//             angles about the measured direction (noise: the ray's direction_covariance), plus
//             the size range |p - o| when the ray carries range_rel_sigma;
//   gate      innovations with Mahalanobis distance^2 above gate_chi2 are rejected; after
//             reset_after consecutive rejections the track restarts (a new kick); the first
//             warmup_updates after a start are not gated;
//   start     every ray gives a fix where it can: the perspective size estimate, else the
//             combination (or triangulation) with the other camera's latest ray when they are
//             at most pair_max_dt apart (nearly synchronized: a skew of half a 30 Hz frame puts
//             a fast ball's pair tens of centimetres off). With at least 3 fixes in the last
//             fit_window seconds spanning a third of it, a track starts from their fit
//             (ballistic, or linear on the floor) at the oldest of them (init_position_sigma,
//             init_fit_velocity_sigma) and fuses the rays kept since, ungated; else at the
//             latest fix with velocity zero (init_velocity_sigma); without a fix, at the omni
//             ground estimate (init_ground_sigma). A new track's large covariance widens the
//             gate by itself, so warmup_updates is 0 by default.
//
// The rays: BallRayOptions::size_range off for the omni camera (its size range is poor), on
// for the perspective camera. Query the track at any later time (StateAt), where it lands
// (PredictLanding) and where it crosses a vertical plane (PredictPlaneCrossing, a goalkeeper's
// question).
//
// Out-of-order stamps: the filter keeps the last replay_window seconds of measurements and the
// state before each; a late one is inserted and the window replayed. Older ones are rejected.
#pragma once

#include <algorithm>
#include <array>
#include <deque>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omnisim/core/param_error.h"
#include "omnisim/localization/stuttgart.h"
#include "omnisim/localization/stuttgart_ball_flight.h"

namespace omnisim::localization {

using BallCovariance = Eigen::Matrix<double, 6, 6>;

struct BallTrackerOptions {
  BallFlightModel model;
  StereoOptions stereo;            // for the fixes (ball radius, ray angles) and the size range
  double accel_sigma = 1.0;        // m/s^2/sqrt(s): white acceleration noise
  double bounce_velocity_sigma = 0.5;  // m/s, added at a bounce
  double init_position_sigma = 0.3;    // m, each axis, for a stereo start
  double init_ground_sigma = 0.5;      // m, each axis, for an omni-ground start
  double init_velocity_sigma = 6.0;    // m/s, each axis, for a start without a fitted velocity
  // m/s, each axis, for a fitted velocity: a few size ranges say little along the line of sight.
  double init_fit_velocity_sigma = 5.0;
  double fit_window = 0.15;        // s of fixes for the start's velocity
  double pair_max_dt = 0.005;      // s: rays this close in time make a stereo fix
  double gate_chi2 = 16.0;         // Mahalanobis distance^2 above which an update is rejected
  int warmup_updates = 0;          // updates after a start that are never gated
  int reset_after = 3;             // consecutive rejections that restart the track
  double replay_window = 0.2;      // s kept for late measurements
  double lost_after = 1.0;         // s without an accepted update: the track is dropped
  // A kick: a ray the gate rejects while the track lies or rolls on the floor slower than
  // kick_max_speed, whose fix (perspective size, or a stereo pair) lies within kick_max_jump of
  // the track, re-opens the velocity (kick_velocity_sigma, m/s, each axis; 0: off) and the
  // position (init_position_sigma) and is fused ungated, at once (no reset_after wait).
  double kick_velocity_sigma = 6.0;
  double kick_max_speed = 1.5;     // m/s
  double kick_max_jump = 0.8;      // m
  // A fix farther than kick_max_jump from a track lying or rolling slower than kick_max_speed
  // restarts the track at once from that fix (the ball was put elsewhere: a new shot, a
  // placement), instead of after reset_after rejections.
  bool restart_when_moved = true;

  std::optional<core::ParamError> Validate() const;
};

struct BallEstimate {
  double stamp = 0.0;                                 // s
  BallState state = BallState::Zero();                // world (p, v)
  BallCovariance covariance = BallCovariance::Zero();
  // rad/s, world: the spin the model carries (not estimated: zero at a start or a kick, then
  // what the bounces and the rolling give it; stuttgart_ball_flight.h).
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();
  Eigen::Vector3d position() const { return state.head<3>(); }
  Eigen::Vector3d velocity() const { return state.tail<3>(); }
};

enum class TrackerUpdate {
  kAccepted,    // fused
  kStarted,     // the track (re)started from this measurement
  kRejected,    // gated out, or no start possible yet
  kTooOld,      // older than the replay window, or before the track started
};

class BallTracker {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit BallTracker(BallTrackerOptions options = {});

  // One camera frame's ray (robot frame at its stamp) with the robot's pose at that stamp.
  TrackerUpdate Add(const BallRay& robot_ray, const Eigen::Isometry3d& world_T_robot);

  bool tracking() const { return track_.has_value(); }
  // The latest posterior (at the newest fused stamp), or nullopt before a start.
  std::optional<BallEstimate> latest() const;
  // The state predicted to time t (>= the latest stamp; covariance grown by Q), or nullopt
  // before a start, for t earlier than the latest stamp, or when t is more than lost_after
  // past the last accepted update (the ball is lost, even if no camera has sent a ray since).
  std::optional<BallEstimate> StateAt(double t) const;
  // Where and when (BallEvent::dt: seconds after latest()->stamp) the ball next touches the
  // floor, or nullopt (no track, on the floor).
  std::optional<BallEvent> PredictLanding(double horizon = 5.0) const;
  // Where and when the predicted path crosses the plane x = plane_x (world), or nullopt.
  std::optional<BallEvent> PredictPlaneCrossing(double plane_x, double horizon = 5.0) const;

  void Reset();
  const BallTrackerOptions& options() const { return options_; }
  // The longer of the two cameras' current runs of rejected rays.
  int rejected_in_a_row() const { return std::max(rejected_in_a_row_[0], rejected_in_a_row_[1]); }
  int starts() const { return starts_; }
  int kicks() const { return kicks_; }  // kicks taken up without a restart

 private:
  struct Entry {
    BallRay world_ray;
    std::optional<BallEstimate> before;  // the track before this entry (nullopt: none)
    int updates_before = 0;
    std::array<int, 2> rejected_before{0, 0};
    double last_accepted_before = 0.0;
  };
  TrackerUpdate Process(const BallRay& world_ray);
  bool TryStart(const BallRay& world_ray, const std::optional<Eigen::Vector3d>& fix);
  std::optional<Eigen::Vector3d> Fix(const BallRay& world_ray) const;
  bool Update(const BallRay& world_ray, bool gate);
  void Predict(double t, BallEstimate* estimate) const;

  BallTrackerOptions options_;
  std::optional<BallEstimate> track_;
  int updates_since_start_ = 0;
  std::array<int, 2> rejected_in_a_row_{0, 0};  // per camera (omni, perspective)
  static int CameraIndex(const BallRay& ray);
  int starts_ = 0;
  int kicks_ = 0;
  double last_accepted_ = 0.0;
  std::optional<BallRay> latest_omni_, latest_perspective_;  // world frame
  struct TimedFix {
    double stamp;
    Eigen::Vector3d world_p;
  };
  std::deque<TimedFix> fixes_;  // the last fit_window seconds
  std::deque<Entry> history_;
};

}  // namespace omnisim::localization
