// Running a scenario: the closed loop over the physics, the renderer and each robot's stages.
//
// Per physics step n (time t = n dt), in this order:
//   0. placements due at t move their robot or the ball; mount events due at t turn their
//      camera's true mount (scenario.h: MountEvent);
//   1. truth.csv rows, every output interval;
//   2. camera frames due at t (frame k of a camera is due at phase + k / rate, on the step grid):
//      the bodies' poses from the physics (robots tilted by their camera-mount swing) are
//      rendered, the image goes to the robot's Perception, and its output is queued until
//      t + processing_time;
//   3. control ticks due at t: the robot's Estimator gets the odometry reading now and the
//      perception outputs that have become available; the Controller gets the estimate and its
//      command goes to the physics; occluders get their scripted commands;
//   4. one physics step;
//   5. the shot at a goal kicked in this step starts its window; a ball entering the goal
//      scores for the shot whose window it is (scenario.h: ShotSchedule).
// Nothing but CameraFrame and OdometryReading reaches a stage (interfaces.h).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omnisim/runner/scenario.h"
#include "omnisim/sim/simulation.h"

namespace omnisim::runner {

struct TruthRow {
  double t = 0.0;       // s
  int entity = 0;       // index into RunResult::entities
  double x = 0.0, y = 0.0, z = 0.0;             // m
  double roll = 0.0, pitch = 0.0, yaw = 0.0;    // rad
};

struct EstimateRow {
  double t = 0.0;      // s, when the controller used the estimate
  int robot = 0;       // index into Scenario::robots
  int quantity = 0;    // index into kEstimateQuantities
  double estimate = 0.0, truth = 0.0, error = 0.0;
  double age = 0.0;    // s, t - Estimate::stamp
};

// One scored estimate (interfaces.h: ScoredEstimate) with the truth at its stamp: a row of
// scored.csv. Ball entries: x, y are the ball's, yaw and heading_error are 0; 3D ball entries
// also have z and truth_z (position_error stays horizontal).
struct ScoredRow {
  double t = 0.0;  // s, the estimate's stamp
  int robot = 0;   // index into Scenario::robots
  std::string name;
  double x = 0.0, y = 0.0, yaw = 0.0;
  double truth_x = 0.0, truth_y = 0.0, truth_yaw = 0.0;
  double position_error = 0.0;  // m
  double heading_error = 0.0;   // deg, absolute
  std::optional<double> z, truth_z;  // m, 3D ball entries only
};

// One shot of `ball: {shots: ...}` (scenario.h: Shot) and what became of it: a row of shots.csv.
struct ShotRow {
  double t = 0.0;                    // s, the kick
  double from_x = 0.0, from_y = 0.0;  // m, where the ball was kicked from
  double aim_y = 0.0;                 // m, the aim point on the goal line, goal frame
  double speed = 0.0;                 // m/s
  double elevation_deg = 0.0;
  bool on_target = false;  // the same kick in the world without robots enters the goal within every_s
  std::string outcome;     // "goal", "saved" (on target, no goal) or "off_target"
};

// One cell of a grid metric (scenario.h: GridMetric) at the end of the run: a row of grid.csv.
struct GridCellRow {
  std::string name;          // GridMetric::name
  long long l_mm = 0, z_mm = 0;  // the node, mm
  int count = 0;             // estimates binned here
  // Means over those estimates, mm: |estimate - truth| horizontally, and Z_est - Z_true
  // (signed); nullopt when count is 0 (not seen).
  std::optional<double> horizontal_error_mm, vertical_error_mm;
};

// The quantities of estimates.csv: x, y (m), yaw (rad), ball_x, ball_y, ball_z (m).
extern const std::vector<std::string> kEstimateQuantities;

struct ThresholdResult {
  Threshold threshold;
  double value = 0.0;
  bool passed = false;
};

struct RunResult {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string belief = "calibrated";  // the scenario's `belief:` (BeliefName), metrics.json's header
  std::vector<std::string> entities;  // robots, occluders, then "ball" when there is one
  std::vector<TruthRow> truth;
  std::vector<EstimateRow> estimates;
  std::vector<ScoredRow> scored;
  std::vector<ShotRow> shots;  // the shots taken before the end, in order
  std::vector<GridCellRow> grid;  // every cell of every grid metric, in file order, L then Z
  std::map<std::string, double> metrics;
  std::vector<ThresholdResult> expectations;
  bool passed = true;  // every expectation met
  // For the picture: each robot's course (its controller's), estimated trajectory (x, y).
  std::vector<std::vector<sim::Vec2>> courses;
  std::vector<std::vector<sim::Vec2>> estimated_paths;
  int frames_rendered = 0;
  int frames_written = 0;
  double wall_seconds = 0.0;
};

enum class FrameMode {
  kRender,  // render::Renderer: real images (what the CLI does)
  kBlank,   // frames carry an empty image: the loop's timing without the rendering (tests)
};

struct RunOptions {
  FrameMode frame_mode = FrameMode::kRender;
  // Where Scenario::frames writes its images ("" = nowhere, even if the scenario asks).
  std::string frames_folder;
  // Called after every physics step with the new state. For tests (the test-only perfect
  // estimator reads the truth here); nothing in the library uses it.
  std::function<void(const sim::SimState&)> on_step;
  // Called with every frame a robot's perception got (index into Scenario::robots, the frame,
  // what perception made of it), after Process. For programs that watch a run (SteppedRun);
  // nothing in the library uses it.
  std::function<void(std::size_t robot, const CameraFrame& frame, const PerceptionOutput& output)> on_frame;
  // Called about every 0.1 s of simulated time: simulated time so far and wall seconds so far.
  std::function<void(double sim_seconds, double wall_seconds)> progress;
};

// Runs the scenario to its end. Throws std::runtime_error when the renderer cannot start.
RunResult RunScenario(const Scenario& scenario, const RunOptions& options = {});

// The same run one physics step at a time, for a program that watches it as it happens (the
// Python package's Scenario.step(), docs/python.md): Step() is one pass of the loop above;
// Finish() runs the steps left and scores the run, giving exactly what RunScenario gives. It
// keeps its own copies of the scenario and the options.
class SteppedRun {
 public:
  explicit SteppedRun(const Scenario& scenario, const RunOptions& options = {});
  ~SteppedRun();
  SteppedRun(const SteppedRun&) = delete;
  SteppedRun& operator=(const SteppedRun&) = delete;

  // Step n (time n dt); false, doing nothing, once the last step (n = steps: the final truth
  // row) is done or the run is finished.
  bool Step();
  bool ended() const;
  double time() const;                   // s, the time of the next step
  const sim::SimState& state() const;    // the truth now
  const RunResult& so_far() const;       // the rows so far; the metrics come with Finish()
  const Scenario& scenario() const;
  // The remaining steps, then the metrics and the expectations; once (std::logic_error after).
  RunResult Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnisim::runner
