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
}

const int registered = (Register(), 0);

}  // namespace
