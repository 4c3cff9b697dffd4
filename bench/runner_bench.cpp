// Scenario-runner benchmarks (docs/benchmarks.md, "Scenario runner"): the real-time factor of
// the whole closed loop (physics, rendering every camera frame, perception, estimation,
// control, truth and metrics) for one MSL robot with one 640 x 480 omni camera at 30 Hz on the
// odometry estimator; the same loop without rendering; and the loop with 8 robots and the ball
// and no cameras. Physics alone (no runner) is bench/physics_bench.cpp's
// BM_PhysicsRealTimeFactor.
#include <string>

#include <benchmark/benchmark.h>

#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"

namespace {

using namespace omnisim;

// One MSL robot driving a waypoint course on odometry; `camera` is a `cameras:` list.
std::string OneRobot(const std::string& camera, int supersampling) {
  return R"(
world: robocup_msl_2004
duration: 10
render: {supersampling: )" + std::to_string(supersampling) + R"(}
robots:
  - name: r1
    team: magenta
    start: {position: [-4, -2]}
    height: 0.60
    mast_height: 0.785
    mirror_radius: 0.037
    mirror_height: 0.0165
    cameras: )" + camera + R"(
    localization: {type: odometry}
    controller:
      type: waypoint
      speed: 1.5
      waypoints: [{position: [-1.5, -2]}, {position: [-1.5, 1.5]}, {position: [-4, 1.5]}, {position: [-4, -2]}]
occluders:
  - {name: o1, team: cyan, start: {position: [2, 0]}, motion: {type: random_walk, speed: 1, area: {min: [1, -3], max: [4, 3]}}}
ball:
  position: [0, 1]
  kicks: [{t: 2, speed: 7.5, azimuth_deg: 195, elevation_deg: 35}]
)";
}

std::string EightRobots() {
  std::string robots;
  for (int i = 0; i < 8; ++i) {
    const double x = -5.0 + 1.3 * i;
    robots += "  - {name: r" + std::to_string(i) + ", team: " + (i % 2 ? "cyan" : "magenta") +
              ", start: {position: [" + std::to_string(x) + ", -3]}, controller: {type: waypoint, speed: 2, "
              "waypoints: [{position: [" + std::to_string(x) + ", 3]}, {position: [" + std::to_string(-x) +
              ", 0]}, {position: [" + std::to_string(x) + ", -3]}]}}\n";
  }
  return "world: robocup_msl_2004\nduration: 10\nrobots:\n" + robots +
         "ball:\n  position: [0, 0]\n  kicks: [{t: 1, speed: 8, azimuth_deg: 30, elevation_deg: 30}]\n";
}

void RunLoop(benchmark::State& state, const std::string& text, runner::FrameMode mode) {
  const runner::Scenario scenario = runner::LoadScenarioString(text, "bench.yaml");
  runner::RunOptions options;
  options.frame_mode = mode;
  double sim_seconds = 0.0, wall = 0.0, render_ms = 0.0, frames = 0.0;
  for (auto _ : state) {
    const runner::RunResult result = runner::RunScenario(scenario, options);
    sim_seconds += scenario.duration;
    wall += result.wall_seconds;
    frames += result.frames_rendered;
    if (result.metrics.count("timing.render_ms.mean")) {
      render_ms += result.metrics.at("timing.render_ms.mean");
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = sim_seconds / wall;
  state.counters["render_ms"] = render_ms / n;
  state.counters["frames"] = frames / n;
}

const char* const kOmni640 =
    "[{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.80]}, rate_hz: 30}]";

// 10 s of simulated time per iteration, a 640 x 480 omni camera rendered at 30 Hz (300 frames).
void BM_ScenarioOmni640(benchmark::State& state) {
  RunLoop(state, OneRobot(kOmni640, static_cast<int>(state.range(0))), runner::FrameMode::kRender);
}
BENCHMARK(BM_ScenarioOmni640)->ArgName("supersampling")->Arg(2)->Arg(1)->Iterations(2)->Unit(benchmark::kSecond)->UseRealTime();

// The same loop with truth and belief apart (issue 14): the camera's truth block (centre,
// focal length, mirror and mount errors, drawn) and a surveyed map; against
// BM_ScenarioOmni640/supersampling:2 it is their cost to the closed loop.
const char* const kOmni640Truth =
    "[{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.80]}, rate_hz: 30,\n"
    "      truth: {centre_px: {sigma: [1.0, 1.0]}, focal_scale: {sigma: 0.005}, params: {mirror.a: 0.0002},\n"
    "              mount: {position_m: {sigma: [0.002, 0.002, 0.002]}, rotate_deg: {sigma: [0.3, 0.3, 0.3]}}}}]";
void BM_ScenarioOmni640TruthApart(benchmark::State& state) {
  RunLoop(state, OneRobot(kOmni640Truth, 2) + "survey: {sigma_m: 0.02, height_sigma_m: 0.01, scale: {sigma: 0.001}}\n",
          runner::FrameMode::kRender);
}
BENCHMARK(BM_ScenarioOmni640TruthApart)->Iterations(2)->Unit(benchmark::kSecond)->UseRealTime();

// The same loop through the shutter: a 20 ms exposure in 4 time slices (motion blur).
const char* const kOmni640Blur =
    "[{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.80]}, rate_hz: 30,\n"
    "      sensor: {exposure_s: 0.02}}]";
void BM_ScenarioOmni640MotionBlur(benchmark::State& state) {
  RunLoop(state, OneRobot(kOmni640Blur, 2), runner::FrameMode::kRender);
}
BENCHMARK(BM_ScenarioOmni640MotionBlur)->Iterations(2)->Unit(benchmark::kSecond)->UseRealTime();

// The same loop with blank frames: the runner's own cost around the renderer.
void BM_ScenarioOmni640NoRendering(benchmark::State& state) {
  RunLoop(state, OneRobot(kOmni640, 2), runner::FrameMode::kBlank);
}
BENCHMARK(BM_ScenarioOmni640NoRendering)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

// Eight robots on waypoint courses (odometry), the ball, collisions; no cameras.
void BM_ScenarioEightRobotsNoCamera(benchmark::State& state) {
  RunLoop(state, EightRobots(), runner::FrameMode::kRender);
}
BENCHMARK(BM_ScenarioEightRobotsNoCamera)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
