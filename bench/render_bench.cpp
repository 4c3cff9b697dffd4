// Renderer benchmarks (docs/benchmarks.md): frames per second of the full RoboCup MSL field with
// eight robots and the ball (scenes/msl_8robots.yaml), through every camera model, at 640 x 480
// and 320 x 240, from the scene update (new body poses) to the finished 8-bit image; and where
// the time goes (rasterising the cube, mapping the rays, reading back).
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_scene.h"
#include "omnisim/render/renderer.h"

namespace {

using namespace omnisim;
using bench::BenchScene;
using bench::Model;
using bench::MovedBodies;

// CPU seconds of every thread of the process (llvmpipe rasterises on worker threads).
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void RenderFrames(benchmark::State& state, Model model, int width, bool ground_truth,
                  bool profile, int supersampling) {
  const scene::Scene scene = BenchScene(model, width);
  render::RenderOptions options;
  options.profile = profile;
  options.supersampling = supersampling;
  render::Renderer renderer(scene, options);
  render::OutputSelection selection;
  selection.ids = selection.distance = ground_truth;
  render::RenderOutputs out;
  renderer.Render(0, {}, &out, selection);  // builds the camera's ray table
  std::int64_t frame = 0;
  const double cpu0 = ProcessCpuSeconds();
  double prepare = 0, rasterise = 0, map = 0, readback = 0;
  for (auto _ : state) {
    renderer.Render(0, MovedBodies(scene, frame), &out, selection, static_cast<std::uint64_t>(frame));
    benchmark::DoNotOptimize(out.colour.data);
    const render::RenderTimings& t = renderer.last_timings();
    prepare += t.prepare;
    rasterise += t.rasterise;
    map += t.map;
    readback += t.readback;
    ++frame;
  }
  state.counters["cpu_ms"] = 1e3 * (ProcessCpuSeconds() - cpu0) / double(std::max<std::int64_t>(frame, 1));
  state.counters["fps"] = benchmark::Counter(double(frame), benchmark::Counter::kIsRate);
  state.counters["face"] = renderer.face_size(0);
  state.counters["triangles"] = double(renderer.last_timings().triangles);
  if (profile && frame > 0) {
    state.counters["prepare_ms"] = prepare / double(frame);
    state.counters["raster_ms"] = rasterise / double(frame);
    state.counters["map_ms"] = map / double(frame);
    state.counters["readback_ms"] = readback / double(frame);
  }
}

// The shutter (render/shutter.h): a frame through a sensor that exposes over time, the
// sub-frames' bodies where MovedBodies' motion at 30 frames per second put them that long
// before (the workload's cost, as omnisim-render-frames --exposure-s). `sensor` replaces
// the camera's own sensor model; `motion_samples` the render option.
void RenderShutterFrames(benchmark::State& state, Model model, int width, optics::SensorModel sensor,
                         int motion_samples) {
  scene::Scene scene = BenchScene(model, width);
  scene.cameras[0].sensor = sensor;
  render::RenderOptions options;
  options.motion_samples = motion_samples;
  render::Renderer renderer(scene, options);
  render::OutputSelection selection;
  selection.ids = selection.distance = false;
  render::RenderOutputs out;
  std::int64_t frame = 0;
  const render::Renderer::BodyPosesAt poses_at = [&](double age_s, std::vector<Eigen::Isometry3d>* poses) {
    *poses = MovedBodies(scene, frame - static_cast<std::int64_t>(std::llround(30.0 * age_s)));
  };
  renderer.RenderExposure(0, poses_at, &out, selection);  // builds the camera's ray table
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    renderer.RenderExposure(0, poses_at, &out, selection, static_cast<std::uint64_t>(frame));
    benchmark::DoNotOptimize(out.colour.data);
    ++frame;
  }
  state.counters["cpu_ms"] = 1e3 * (ProcessCpuSeconds() - cpu0) / double(std::max<std::int64_t>(frame, 1));
  state.counters["fps"] = benchmark::Counter(double(frame), benchmark::Counter::kIsRate);
}

void Register() {
  const struct {
    const char* name;
    Model model;
  } models[] = {{"hyperbolic", bench::kHyperbolic},
                {"fisheye", bench::kFisheye},
                {"conical", bench::kConical},
                {"perspective", bench::kPerspective}};
  const auto add = [](const std::string& name, Model model, int width, bool ground_truth,
                      bool profile, int supersampling) {
    benchmark::RegisterBenchmark(name.c_str(), RenderFrames, model, width, ground_truth, profile,
                                 supersampling)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(2.0)
        ->UseRealTime();
  };
  for (const auto& m : models) {
    const std::string base = std::string("Render/") + m.name;
    add(base + "/640x480", m.model, 640, false, false, 2);       // the default quality
    add(base + "/320x240", m.model, 320, false, false, 2);
    add(base + "/640x480/supersampling:1", m.model, 640, false, false, 1);
    add(base + "/640x480/ground_truth", m.model, 640, true, false, 2);  // + ids and distance
    add(std::string("RenderStages/") + m.name + "/640x480", m.model, 640, false, true, 2);
    add(std::string("RenderStages/") + m.name + "/640x480/ground_truth", m.model, 640, true, true, 2);
  }
  // The shutter's effects on the hyperbolic camera at the default quality (2 x 2 rays).
  const auto shutter = [](const std::string& name, optics::SensorModel sensor, int motion_samples) {
    benchmark::RegisterBenchmark(("RenderShutter/hyperbolic/640x480/" + name).c_str(), RenderShutterFrames,
                                 bench::kHyperbolic, 640, sensor, motion_samples)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(2.0)
        ->UseRealTime();
  };
  optics::SensorModel blur;
  blur.exposure_s = 0.02;
  shutter("motion_blur:4", blur, 4);
  shutter("motion_blur:8", blur, 8);
  optics::SensorModel interlaced;
  interlaced.shutter = optics::Shutter::kInterlaced;
  interlaced.readout_s = 0.02;
  shutter("interlaced", interlaced, 4);
  optics::SensorModel rolling;
  rolling.shutter = optics::Shutter::kRolling;
  rolling.readout_s = 0.03;
  shutter("rolling:8", rolling, 4);
}

const int registered = (Register(), 0);

}  // namespace
