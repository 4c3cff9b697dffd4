// Ground truth never reaches perception, estimation or control: the types they receive are
// pinned field by field, and an estimator sees the same inputs whatever the truth does when the
// images and the encoders are the same.
#include <set>
#include <sstream>
#include <type_traits>

#include <gtest/gtest.h>

#include "omnisim/runner/interfaces.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/registry.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

template <typename A, typename B>
constexpr bool kSame = std::is_same_v<A, B>;

// Structured bindings only compile with exactly as many names as the type has fields, so each
// function below fails to build when a field is added; the static_asserts pin each field's
// type. A new field must be reviewed against the no-truth rule (interfaces.h) here.
[[maybe_unused]] void CameraFrameHasOnlyTheImageAndCalibration(const CameraFrame& f) {
  const auto& [stamp, index, camera, model, robot_T_sensor, image] = f;
  static_assert(kSame<std::decay_t<decltype(stamp)>, double>);
  static_assert(kSame<std::decay_t<decltype(index)>, std::uint64_t>);
  static_assert(kSame<std::decay_t<decltype(camera)>, std::string>);
  static_assert(kSame<std::decay_t<decltype(model)>, std::shared_ptr<const optics::Camera>>);
  static_assert(kSame<std::decay_t<decltype(robot_T_sensor)>, Eigen::Isometry3d>);
  static_assert(kSame<std::decay_t<decltype(image)>, cv::Mat>);
}

// A calibration frame is a CameraFrame and the scenario's own numbers for the ball it shows
// (where a person put it with a tape), never the truth camera or the ball's simulated state.
[[maybe_unused]] void CalibrationFrameHasOnlyAFrameAndTheScenariosPlacement(const CalibrationFrame& c) {
  const auto& [frame, distance_m, azimuth_rad, check] = c;
  static_assert(kSame<std::decay_t<decltype(frame)>, CameraFrame>);
  static_assert(kSame<std::decay_t<decltype(distance_m)>, double>);
  static_assert(kSame<std::decay_t<decltype(azimuth_rad)>, double>);
  static_assert(kSame<std::decay_t<decltype(check)>, bool>);
}

[[maybe_unused]] void OdometryReadingHasOnlyWhatTheRobotMeasures(const OdometryReading& o) {
  const auto& [stamp, command_robot, wheel_twist_robot, wheel_angles, odom_T_robot] = o;
  static_assert(kSame<std::decay_t<decltype(stamp)>, double>);
  static_assert(kSame<std::decay_t<decltype(command_robot)>, sim::Twist2>);
  static_assert(kSame<std::decay_t<decltype(wheel_twist_robot)>, sim::Twist2>);
  static_assert(kSame<std::decay_t<decltype(wheel_angles)>, Eigen::VectorXd>);
  static_assert(kSame<std::decay_t<decltype(odom_T_robot)>, sim::Pose2>);
}

[[maybe_unused]] void EstimatorInputIsOdometryAndPerception(const EstimatorInput& in) {
  const auto& [t, odometry, perceptions] = in;
  static_assert(kSame<std::decay_t<decltype(t)>, double>);
  static_assert(kSame<std::decay_t<decltype(odometry)>, OdometryReading>);
  static_assert(kSame<std::decay_t<decltype(perceptions)>, std::vector<PerceptionOutput>>);
}

[[maybe_unused]] void PerceptionOutputIsDetections(const PerceptionOutput& p, const Detection& d) {
  // `observations` is whatever the perception made of the CameraFrame, which holds no truth.
  const auto& [stamp, camera, detections, observations] = p;
  static_assert(kSame<std::decay_t<decltype(stamp)>, double>);
  static_assert(kSame<std::decay_t<decltype(camera)>, std::string>);
  static_assert(kSame<std::decay_t<decltype(detections)>, std::vector<Detection>>);
  static_assert(kSame<std::decay_t<decltype(observations)>, std::any>);
  const auto& [label, pixel, sensor_direction, range, score] = d;
  static_assert(kSame<std::decay_t<decltype(label)>, std::string>);
  static_assert(kSame<std::decay_t<decltype(pixel)>, Eigen::Vector2d>);
  static_assert(kSame<std::decay_t<decltype(sensor_direction)>, Eigen::Vector3d>);
  static_assert(kSame<std::decay_t<decltype(range)>, std::optional<double>>);
  static_assert(kSame<std::decay_t<decltype(score)>, double>);
}

[[maybe_unused]] void ControllerInputIsTheEstimate(const ControllerInput& c) {
  const auto& [t, estimate] = c;
  static_assert(kSame<std::decay_t<decltype(t)>, double>);
  static_assert(kSame<std::decay_t<decltype(estimate)>, Estimate>);
}

[[maybe_unused]] void RobotContextKnowsNoTruth(const RobotContext& r, const CameraInfo& c) {
  const auto& [robot, drive, limits, known_start, cameras, control_period, seed] = r;
  static_assert(kSame<std::decay_t<decltype(robot)>, std::string>);
  static_assert(kSame<std::decay_t<decltype(drive)>, sim::DriveKind>);
  static_assert(kSame<std::decay_t<decltype(limits)>, sim::RobotLimits>);
  static_assert(kSame<std::decay_t<decltype(known_start)>, sim::Pose2>);
  static_assert(kSame<std::decay_t<decltype(cameras)>, std::vector<CameraInfo>>);
  static_assert(kSame<std::decay_t<decltype(control_period)>, double>);
  static_assert(kSame<std::decay_t<decltype(seed)>, std::uint64_t>);
  const auto& [name, model, robot_T_sensor, rate_hz] = c;
  static_assert(kSame<std::decay_t<decltype(name)>, std::string>);
  static_assert(kSame<std::decay_t<decltype(model)>, std::shared_ptr<const optics::Camera>>);
  static_assert(kSame<std::decay_t<decltype(robot_T_sensor)>, Eigen::Isometry3d>);
  static_assert(kSame<std::decay_t<decltype(rate_hz)>, double>);
}

// What a stage's factory is given. `world` is Scenario::software_world: the world as rendered,
// or with `survey:` its surveyed copy (the landmarks moved by seeded errors; the walls are still
// the world's, issue 14). No camera is given here: the belief comes with RobotContext::cameras,
// the truth camera (CameraMount::truth, camera_truth.h) never leaves the runner and the
// renderer.
[[maybe_unused]] void StageSetupHasNoCamera(const StageSetup& s) {
  const auto& [scenario_file, world_file, world, ball_radius] = s;
  static_assert(kSame<std::decay_t<decltype(scenario_file)>, std::string>);
  static_assert(kSame<std::decay_t<decltype(world_file)>, std::string>);
  static_assert(kSame<std::decay_t<decltype(world)>, const scene::World*>);
  static_assert(kSame<std::decay_t<decltype(ball_radius)>, double>);
}

// The stages' entry points take exactly these inputs.
static_assert(kSame<decltype(&Perception::Process), PerceptionOutput (Perception::*)(const CameraFrame&)>);
static_assert(kSame<decltype(&Estimator::Update), Estimate (Estimator::*)(const EstimatorInput&)>);
static_assert(kSame<decltype(&Controller::Command), sim::Twist2 (Controller::*)(const ControllerInput&)>);
static_assert(kSame<Maker<Estimator>, std::function<std::unique_ptr<Estimator>(const RobotContext&)>>);

// The omnisim headers that `header` includes, directly or not (paths like "omnisim/sim/robot.h").
void Includes(const std::string& header, std::set<std::string>* seen) {
  const std::string module = header.substr(8, header.find('/', 8) - 8);  // "omnisim/<module>/..."
  const std::string text = testing::ReadFile(testing::SourceDir() + "/" + module + "/include/" + header);
  EXPECT_FALSE(text.empty()) << header;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const std::string prefix = "#include \"omnisim/";
    if (line.rfind(prefix, 0) != 0) continue;
    const std::string included = line.substr(10, line.rfind('"') - 10);
    if (seen->insert(included).second) Includes(included, seen);
  }
}

TEST(NoTruth, StageHeadersDoNotIncludeTheSimulationState) {
  // sim/simulation.h declares SimState, RobotState and BallState (the truth): the stage
  // interfaces must not even see those types.
  std::set<std::string> seen;
  Includes("omnisim/runner/interfaces.h", &seen);
  EXPECT_TRUE(seen.count("omnisim/sim/types.h"));
  EXPECT_FALSE(seen.count("omnisim/sim/simulation.h"));
  const std::string header =
      testing::ReadFile(testing::SourceDir() + "/runner/include/omnisim/runner/interfaces.h");
  // The only world_T_robot fields are the estimator's own output: Estimate::world_T_robot and
  // ScoredEstimate::world_T_robot (which the runner scores; no stage reads it).
  int fields = 0;
  for (std::size_t at = header.find(" world_T_robot;"); at != std::string::npos;
       at = header.find(" world_T_robot;", at + 1)) {
    ++fields;
    const std::size_t owner = header.rfind("struct ", at);
    ASSERT_NE(owner, std::string::npos);
    const std::string name = header.substr(owner + 7, header.find(' ', owner + 7) - owner - 7);
    EXPECT_TRUE(name == "Estimate" || name == "ScoredEstimate")
        << "a world_T_robot in struct " << name << ": stages must not see the true pose";
  }
  EXPECT_EQ(fields, 2);
}

// Scripted drive straight ahead: in run A nothing is in the way, in run B an occluder blocks
// the robot after ~1.5 m. The truth differs, but the wheels turn the same (they slip against
// the occluder), the encoders and their noise are the same, and the camera frames (blank: no
// images in this test) have the same stamps, so the estimator must see identical inputs.
TEST(NoTruth, EstimatorInputsDependOnlyOnImagesAndEncoders) {
  auto run = [](double occluder_y, std::string* recorded, std::string* truth) {
    auto log = std::make_shared<testing::TruthLog>();
    auto inputs = std::make_shared<std::string>();
    const Registry registry = testing::RegistryWithTestEstimators(log, inputs);
    const Scenario s = testing::LoadText(R"(
world: robocup_msl_2004
duration: 3
seed: 5
robots:
  - name: r1
    team: cyan
    start: {position: [-3, -2], yaw_deg: 0}
    cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.8]}, rate_hz: 30}]
    processing_time: 0.05
    localization: {type: recording}
    controller: {type: scripted, commands: [{t: 0, vx: 1.2}, {t: 2.5, vx: 0}]}
occluders:
  - {name: block, team: magenta, footprint: [0.5, 0.5], start: {position: [-1.0, )" +
                                             std::to_string(occluder_y) + R"(]}}
)",
                                         "no_truth", registry);
    log->Reset(s);
    const RunResult result = RunScenario(s, testing::OptionsRecording(log));
    *recorded = *inputs;
    *truth = TruthCsv(result);
    return result;
  };
  std::string inputs_a, inputs_b, truth_a, truth_b;
  const RunResult a = run(2.0, &inputs_a, &truth_a);   // out of the way
  const RunResult b = run(-2.0, &inputs_b, &truth_b);  // in the way
  EXPECT_NE(truth_a, truth_b) << "the occluder must change what really happens";
  EXPECT_GT(a.metrics.at("control.distance_m") - b.metrics.at("control.distance_m"), 0.5);
  EXPECT_GT(b.metrics.at("odometry.slip_m"), 0.5) << "blocked, the wheels slip";
  ASSERT_FALSE(inputs_a.empty());
  EXPECT_EQ(inputs_a, inputs_b) << "the estimator's inputs must not depend on the truth";
  EXPECT_EQ(a.frames_rendered, b.frames_rendered);
}

}  // namespace
}  // namespace omnisim::runner
