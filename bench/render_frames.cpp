// build/omnisim-render-frames: renders a fixed number of frames of the renderer benchmarks' scene
// (bench_scene.h) and prints their wall times. Its work does not depend on the machine's load,
// so that under callgrind the instructions of its frames (all threads; the set-up is left out
// where valgrind's header was found at build time) measure the renderer's cost in a way that
// other programs on the machine do not move (docs/benchmarks.md, "Instructions per frame").
//
//   omnisim-render-frames --camera hyperbolic|fisheye|conical|perspective [--width 640]
//                         [--frames 100] [--supersampling 2] [--ground-truth] [--profile]
//                         [--no-paint-filter] [--shadows] [--cameras N [--batch]]
//                         [--image last.png] [--exposure-s 0.02] [--motion-samples 4]
//                         [--shutter global|rolling|interlaced --readout-s 0.02]
//
// --cameras N puts the same camera on N robots (cyan_4's first, then the scene's other robots in
// order, at most 8) and renders all of them every frame, one after another, or with --batch as
// one Renderer::RenderBatch (the closed loop's tick); the times and counts are then per camera
// frame.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define OMNISIM_CALLGRIND 1
#endif

#include "bench_scene.h"
#include "omnisim/render/renderer.h"

namespace {

using namespace omnisim;

struct Options {
  bench::Model model = bench::kHyperbolic;
  int width = 640;
  int frames = 100;
  int supersampling = 2;
  bool ground_truth = false;
  bool profile = false;
  bool paint_filter = true;
  bool shadows = false;
  std::string image;
  optics::SensorModel shutter;  // its exposure_s, shutter and readout_s: the shutter's frames
  int motion_samples = 4;
  int cameras = 1;
  bool batch = false;
};

[[noreturn]] void Usage(const std::string& error) {
  std::fprintf(stderr,
               "omnisim-render-frames: %s\n"
               "usage: omnisim-render-frames --camera hyperbolic|fisheye|conical|perspective "
               "[--width W] [--frames N] [--supersampling S] [--ground-truth] [--profile] [--no-paint-filter] [--shadows] "
               "[--image FILE.png] [--exposure-s E] [--motion-samples K] [--cameras N [--batch]] "
               "[--shutter global|rolling|interlaced --readout-s R]\n",
               error.c_str());
  std::exit(2);
}

int IntValue(const std::string& flag, const std::string& text, int lo, int hi) {
  const std::optional<int> value = bench::IntInRange(text, lo, hi);
  if (!value) {
    Usage(flag + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
          "], got '" + text + "'");
  }
  return *value;
}

double Seconds(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value >= 0.0 && value <= 1.0)) {
    Usage(flag + " must be a number of seconds in [0, 1], got '" + text + "'");
  }
  return value;
}

Options Parse(int argc, char** argv) {
  Options o;
  bool camera = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(flag + " needs a value");
      return argv[++i];
    };
    if (flag == "--camera") {
      const std::string name = value();
      const std::optional<bench::Model> model = bench::ModelFromName(name);
      if (!model) Usage("--camera: unknown model '" + name + "'");
      o.model = *model;
      camera = true;
    } else if (flag == "--width") {
      o.width = IntValue(flag, value(), 16, 4096);
    } else if (flag == "--frames") {
      o.frames = IntValue(flag, value(), 0, 1000000);
    } else if (flag == "--supersampling") {
      o.supersampling = IntValue(flag, value(), 1, 4);
    } else if (flag == "--ground-truth") {
      o.ground_truth = true;
    } else if (flag == "--profile") {
      o.profile = true;
    } else if (flag == "--no-paint-filter") {
      o.paint_filter = false;
    } else if (flag == "--shadows") {
      o.shadows = true;
    } else if (flag == "--cameras") {
      o.cameras = IntValue(flag, value(), 1, 8);
    } else if (flag == "--batch") {
      o.batch = true;
    } else if (flag == "--image") {
      o.image = value();
    } else if (flag == "--exposure-s") {
      o.shutter.exposure_s = Seconds(flag, value());
    } else if (flag == "--readout-s") {
      o.shutter.readout_s = Seconds(flag, value());
    } else if (flag == "--motion-samples") {
      o.motion_samples = IntValue(flag, value(), 1, 16);
    } else if (flag == "--shutter") {
      const std::optional<optics::Shutter> s = optics::ShutterFromName(value());
      if (!s) Usage("--shutter must be global, rolling or interlaced");
      o.shutter.shutter = *s;
    } else {
      Usage("unknown argument '" + flag + "'");
    }
  }
  if (!camera) Usage("--camera is required");
  if (const auto error = optics::SensorModel::Validate(o.shutter)) Usage(error->Message());
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  try {
    scene::Scene scene = bench::BenchScene(o.model, o.width);
    scene.cameras[0].sensor.exposure_s = o.shutter.exposure_s;
    scene.cameras[0].sensor.shutter = o.shutter.shutter;
    scene.cameras[0].sensor.readout_s = o.shutter.readout_s;
    for (const scene::Body& body : scene.bodies) {
      if (static_cast<int>(scene.cameras.size()) >= o.cameras) break;
      if (body.name == scene.cameras[0].mounted_on || body.name == "ball") continue;
      scene::SceneCamera copy = scene.cameras[0];
      copy.name += "_" + body.name;
      copy.mounted_on = body.name;
      scene.cameras.push_back(copy);
    }
    if (static_cast<int>(scene.cameras.size()) < o.cameras) Usage("--cameras: the scene has fewer robots");
    const std::size_t cameras = scene.cameras.size();
    render::RenderOptions options;
    options.supersampling = o.supersampling;
    options.motion_samples = o.motion_samples;
    options.profile = o.profile;
    options.paint_filter = o.paint_filter;
    options.shadows = o.shadows;
    render::Renderer renderer(scene, options);
    render::OutputSelection selection;
    selection.ids = selection.distance = o.ground_truth;
    std::vector<render::RenderOutputs> outs(cameras);
    render::RenderOutputs& out = outs[0];
    std::vector<render::BatchItem> items;
    for (std::size_t c = 0; c < cameras; ++c) items.push_back({c, 0, &outs[c]});
    int current = 0;
    const render::Renderer::BodyPosesAt poses_at = [&](double age_s, std::vector<Eigen::Isometry3d>* poses) {
      *poses = bench::MovedBodies(scene, current - static_cast<std::int64_t>(std::llround(30.0 * age_s)));
    };
    double draws = 0, triangles = 0;  // all the frames' cameras together
    // One frame of every camera: one by one, or as one batch.
    const auto render_all = [&](std::uint64_t frame, bool shutter) {
      if (o.batch) {
        for (render::BatchItem& item : items) item.frame = frame;
        renderer.RenderBatch(items, poses_at, selection);
        draws += static_cast<double>(renderer.last_timings().draws);
        triangles += static_cast<double>(renderer.last_timings().triangles);
        return;
      }
      for (std::size_t c = 0; c < cameras; ++c) {
        if (shutter) {
          renderer.RenderExposure(c, poses_at, &outs[c], selection, frame);
        } else {
          renderer.Render(c, bench::MovedBodies(scene, current), &outs[c], selection, frame);
        }
        draws += static_cast<double>(renderer.last_timings().draws);
        triangles += static_cast<double>(renderer.last_timings().triangles);
      }
    };
    render_all(0, false);  // set-up: the cameras' ray tables, the programs (the second lane)
    for (int frame = 0; frame < 5; ++frame) {   // warm-up: every program the motion needs
      current = frame;
      render_all(0, false);
    }
    using Clock = std::chrono::steady_clock;
    std::vector<double> ms;
    double prepare = 0, rasterise = 0, map = 0, readback = 0;
    draws = triangles = 0;
#ifdef OMNISIM_CALLGRIND
    CALLGRIND_ZERO_STATS;  // under callgrind: count the frames only, not the set-up
#endif
    // With a shutter: the sub-frames' bodies where the motion put them that long before, at
    // MovedBodies' 30 frames per second (the workload's cost, not a smooth motion).
    const bool shutter = o.shutter.temporal();
    for (int frame = 0; frame < o.frames; ++frame) {
      const auto t0 = Clock::now();
      current = frame;
      render_all(static_cast<std::uint64_t>(frame), shutter);
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count() /
                   static_cast<double>(cameras));
      const render::RenderTimings& t = renderer.last_timings();
      prepare += t.prepare;
      rasterise += t.rasterise;
      map += t.map;
      readback += t.readback;
    }
#ifdef OMNISIM_CALLGRIND
    CALLGRIND_DUMP_STATS_AT("frames");
#endif
    if (!o.image.empty() && !cv::imwrite(o.image, out.colour)) {
      std::fprintf(stderr, "omnisim-render-frames: cannot write %s\n", o.image.c_str());
      return 1;
    }
    std::printf("frames %d, %dx%d, supersampling %d%s\n", o.frames, out.colour.cols,
                out.colour.rows, o.supersampling, o.ground_truth ? ", ground truth" : "");
    if (cameras > 1) {
      std::printf("cameras %zu, %s; times and counts per camera frame\n", cameras,
                  o.batch ? "one RenderBatch a frame" : "one by one");
    }
    if (!ms.empty()) {
      double sum = 0;
      for (const double v : ms) sum += v;
      std::sort(ms.begin(), ms.end());
      const double n = static_cast<double>(ms.size());
      std::printf("wall ms per frame: mean %.3f, median %.3f, min %.3f\n", sum / n,
                  ms[ms.size() / 2], ms.front());
      const double camera_frames = n * static_cast<double>(cameras);
      std::printf("per frame: %.1f instanced draws, %.0f triangles\n", draws / camera_frames,
                  triangles / camera_frames);
      if (o.profile) {
        std::printf("stages ms: prepare %.3f, raster %.3f, map %.3f, readback %.3f\n",
                    prepare / n, rasterise / n, map / n, readback / n);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omnisim-render-frames: %s\n", e.what());
    return 1;
  }
  return 0;
}
