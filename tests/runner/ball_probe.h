// Shared by the runner tests of 3D ball scoring: the ball's true centre recorded through
// RunOptions::on_step, and a test-only estimator that reports it (exactly and shifted) as scored
// estimates. Only tests read the truth like this; the library never passes it to a stage.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omnisim/runner/registry.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::runner::testing {

// The ball's true centre at every step, recorded through RunOptions::on_step (test only).
struct BallLog {
  double dt = 0.001;
  std::vector<Eigen::Vector3d> centres;  // [step]
  Eigen::Vector3d At(double t) const {
    const auto k = static_cast<std::size_t>(std::llround(t / dt));
    return centres[std::min(k, centres.size() - 1)];
  }
};

// Test-only estimator: for every perception output, the true ball centre at its stamp as
// "probe.ball3d", the same moved by `offset` (world frame) as "probe.shifted", and a 2D ball
// entry "probe.ball2d".
class BallProbe : public Estimator {
 public:
  BallProbe(std::shared_ptr<const BallLog> log, Eigen::Vector3d offset) : log_(std::move(log)), offset_(offset) {}
  Estimate Update(const EstimatorInput& input) override {
    Estimate e;
    e.stamp = input.t;
    for (const PerceptionOutput& p : input.perceptions) {
      const Eigen::Vector3d truth = log_->At(p.stamp);
      ScoredEstimate exact{"probe.ball3d", p.stamp, std::nullopt, std::nullopt};
      exact.world_p_ball_3d = truth;
      ScoredEstimate shifted{"probe.shifted", p.stamp, std::nullopt, std::nullopt};
      shifted.world_p_ball_3d = truth + offset_;
      e.scored.push_back(exact);
      e.scored.push_back(shifted);
      e.scored.push_back({"probe.ball2d", p.stamp, std::nullopt, Eigen::Vector2d(truth.head<2>())});
    }
    return e;
  }

 private:
  std::shared_ptr<const BallLog> log_;
  Eigen::Vector3d offset_;
};

inline Registry ProbeRegistry(std::shared_ptr<const BallLog> log, const Eigen::Vector3d& offset) {
  Registry registry = Registry::WithBuiltins();
  std::vector<std::string> names = ScoredMetricNames("probe.ball3d", ScoredKind::kBall3d);
  for (const std::string& n : ScoredMetricNames("probe.shifted", ScoredKind::kBall3d)) names.push_back(n);
  for (const std::string& n : ScoredMetricNames("probe.ball2d", ScoredKind::kBall)) names.push_back(n);
  registry.AddEstimator("ball_probe", {"test only",
                                       [log, offset](config::MapReader&, const StageSetup&) -> Maker<Estimator> {
                                         return [log, offset](const RobotContext&) {
                                           return std::make_unique<BallProbe>(log, offset);
                                         };
                                       },
                                       names, false});
  return registry;
}

// A robot at (1, 1) facing +y with the Stuttgart front camera at 10 Hz (frames at 0.05, 0.15,
// ... s) and the ball probe as its localization, for 1 s: a scenario's head, to which a test
// adds its `ball:` (and whatever else it needs).
inline const char* kProbeRobot = R"(
world: robocup_msl_2004
duration: 1.0
seed: 1
robots:
  - name: r1
    team: cyan
    start: {position: [1, 1], yaw_deg: 90}
    cameras:
      - {name: front, file: cameras/stuttgart_front.yaml, pose: {position: [0, 0, 0.5]}, rate_hz: 10, phase_s: 0.05}
    localization: {type: ball_probe}
    controller: {type: scripted, commands: [{t: 0}]}
)";

inline RunOptions Blank() {
  RunOptions options;
  options.frame_mode = FrameMode::kBlank;
  return options;
}

inline RunOptions RecordingBall(const Scenario& s, std::shared_ptr<BallLog> log) {
  log->dt = s.time_step;
  log->centres = {s.ball.position};
  RunOptions options;
  options.frame_mode = FrameMode::kBlank;
  options.on_step = [log](const sim::SimState& state) { log->centres.push_back(state.ball.world_p_ball); };
  return options;
}

}  // namespace omnisim::runner::testing
