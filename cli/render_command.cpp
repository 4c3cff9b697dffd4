// omnisim render: one frame of a scene through one of its cameras, with ground truth.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli.h"
#include "omnisim/config/input_error.h"
#include "omnisim/render/renderer.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/scene/world_effects.h"

namespace omnisim::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string scene, camera, out, ids, legend, depth;
  double time = 0.0;
  bool verbose = false;
  scene::WorldEffects effects;  // --daylight, --reflections
  render::RenderOptions options;
};

RenderArgs ParseRenderArgs(const Args& args) {
  RenderArgs r;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
      return args[++i];
    };
    if (a == "--camera") {
      r.camera = value();
    } else if (a == "--time") {
      r.time = ParseNumber(value(), a);
    } else if (a == "--out") {
      r.out = value();
    } else if (a == "--ids") {
      r.ids = value();
    } else if (a == "--legend") {
      r.legend = value();
    } else if (a == "--depth") {
      r.depth = value();
    } else if (a == "--supersampling") {
      const double s = ParseNumber(value(), a);
      if (s != std::floor(s) || s < 1 || s > 4) throw UsageError{a + " must be 1, 2, 3 or 4"};
      r.options.supersampling = static_cast<int>(s);
    } else if (a == "--seed") {
      const double s = ParseNumber(value(), a);
      if (s != std::floor(s) || s < 0 || s > 9007199254740992.0) {
        throw UsageError{a + " must be a whole number >= 0"};
      }
      r.options.noise_seed = static_cast<std::uint64_t>(s);
    } else if (a == "--verbose") {
      r.verbose = true;
    } else if (a == "--no-paint-filter") {
      r.options.paint_filter = false;
    } else if (a == "--shadows") {
      r.options.shadows = true;
    } else if (a == "--daylight") {
      r.effects.daylight = true;
    } else if (a == "--reflections") {
      r.effects.reflections = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (r.scene.empty()) {
      r.scene = a;
    } else {
      throw UsageError{"unexpected argument '" + a + "'"};
    }
  }
  if (r.scene.empty()) throw UsageError{"expected SCENE.yaml"};
  if (r.camera.empty()) throw UsageError{"expected --camera NAME"};
  if (r.out.empty()) throw UsageError{"expected --out IMAGE.png"};
  if (!(r.time >= 0.0)) throw UsageError{"--time must be >= 0 seconds"};
  return r;
}

// An output path must have one of `extensions` and an existing folder; checked before any
// rendering, so that bad arguments never leave half the outputs written.
void CheckOutput(const std::string& path, const std::string& option,
                 const std::vector<std::string>& extensions, const std::string& what) {
  const fs::path p(path);
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  bool ok = false;
  for (const auto& e : extensions) ok = ok || ext == e;
  if (!ok) throw config::InputError(path, 0, option, what);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) {
    throw config::InputError(path, 0, option, "the folder '" + dir.string() + "' does not exist");
  }
  CheckOutputFile(path, option);
}

// Writes beside the target and renames, so that a failed write leaves no partial file.
fs::path PartialPath(const std::string& path) {
  const fs::path p(path);
  return p.parent_path() / (p.stem().string() + ".partial" + p.extension().string());
}

void WriteImage(const std::string& path, const std::string& option, const cv::Mat& image) {
  const fs::path partial = PartialPath(path);
  bool written = false;
  try {
    written = cv::imwrite(partial.string(), image);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw config::InputError(path, 0, option, "cannot write the image");
  }
  fs::rename(partial, path);
}

void WriteText(const std::string& path, const std::string& option, const std::string& text) {
  const fs::path partial = PartialPath(path);
  {
    std::ofstream out(partial, std::ios::binary);
    out << text;
    if (!out) {
      std::error_code ignored;
      fs::remove(partial, ignored);
      throw config::InputError(path, 0, option, "cannot write the file");
    }
  }
  fs::rename(partial, path);
}

}  // namespace

int RunRender(const Args& args) {
  const RenderArgs r = ParseRenderArgs(args);
  CheckOutput(r.out, "--out", {".png"}, "the image must be a .png file");
  if (!r.ids.empty()) CheckOutput(r.ids, "--ids", {".png"}, "the id image must be a .png file");
  if (!r.legend.empty()) {
    CheckOutput(r.legend, "--legend", {".json"}, "the legend must be a .json file");
  }
  if (!r.depth.empty()) {
    CheckOutput(r.depth, "--depth", {".exr", ".tiff", ".tif"},
                "the depth image must be a .exr or .tiff file (32-bit float, metres)");
  }

  scene::Scene scene = scene::LoadSceneFile(r.scene);
  if (r.effects.daylight && scene.world.illumination.daylight_windows.empty()) {
    throw config::InputError(r.scene, 0, "--daylight", "the world '" + scene.world.name + "' has no illumination.daylight");
  }
  if (r.effects.reflections && scene.world.reflections.empty()) {
    throw config::InputError(r.scene, 0, "--reflections", "the world '" + scene.world.name + "' has no reflections:");
  }
  scene.world = scene::ApplyWorldEffects(scene.world, r.effects);
  std::size_t camera = scene.cameras.size();
  std::string names;
  for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
    if (scene.cameras[i].name == r.camera) camera = i;
    names += (i ? ", " : "") + scene.cameras[i].name;
  }
  if (camera == scene.cameras.size()) {
    throw config::InputError(r.scene, 0, "--camera",
                             "the scene has no camera named '" + r.camera + "'" +
                                 (names.empty() ? " (it has none)" : " (it has: " + names + ")"));
  }
  // Scenes are static until the simulator moves their bodies: every time shows the same poses;
  // the time still numbers the frame for the sensor noise.
  const auto frame = static_cast<std::uint64_t>(std::llround(r.time * 1e6));

  render::Renderer renderer(scene, r.options);
  if (r.verbose) {
    std::printf("GL_RENDERER: %s\nGL_VERSION: %s\n", renderer.gl_renderer().c_str(),
                renderer.gl_version().c_str());
  }
  render::OutputSelection selection;
  selection.ids = !r.ids.empty();
  selection.distance = !r.depth.empty();
  render::RenderOutputs out;
  renderer.Render(camera, {}, &out, selection, frame);
  // A second frame shows the steady per-frame cost (the first builds the camera's ray table).
  const render::RenderTimings first = renderer.last_timings();

  WriteImage(r.out, "--out", out.colour);
  if (!r.ids.empty()) WriteImage(r.ids, "--ids", out.ids);
  if (!r.legend.empty()) WriteText(r.legend, "--legend", renderer.legend().ToJson());
  if (!r.depth.empty()) {
    ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
    WriteImage(r.depth, "--depth", out.distance);
  }

  const scene::SceneCamera& c = scene.cameras[camera];
  if (r.verbose) {
    std::printf("camera: %s (%s, %dx%d, file %s)\n", c.name.c_str(),
                std::string(c.camera.model_name()).c_str(), c.camera.image().width,
                c.camera.image().height, c.file.c_str());
    const auto faces = renderer.face_sizes(camera);
    const auto face_names = renderer.face_names(camera);
    std::printf("%s (texels):", face_names.size() == 1 ? "environment" : "cube faces");
    for (std::size_t f = 0; f < faces.size(); ++f) {
      std::printf(" %s %dx%d", face_names[f].c_str(), faces[f].first, faces[f].second);
    }
    std::printf("\n");
    std::printf("supersampling: %d x %d rays per pixel\n", r.options.supersampling,
                r.options.supersampling);
    std::printf("objects in the legend: %zu\n", renderer.legend().size());
    std::printf("first frame: %.1f ms (with the camera's ray table)\n", first.total);
  }
  std::printf("wrote %s (%dx%d, %s camera '%s', t = %g s)\n", r.out.c_str(), out.colour.cols,
              out.colour.rows, std::string(c.camera.model_name()).c_str(), c.name.c_str(),
              r.time);
  return kOk;
}

}  // namespace omnisim::cli
