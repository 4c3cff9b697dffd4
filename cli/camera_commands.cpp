// omnisim project / unproject / camera: the camera models from the command line.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/input_error.h"
#include "omnisim/render/camera_grid.h"

namespace omnisim::cli {
namespace {

// Reads all of stdin as rows of `count` numbers, before anything is printed, so that a
// malformed line gives exit 2 without half-written output.
std::vector<std::vector<double>> ReadRows(int count, const char* names) {
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int number = 1; std::getline(std::cin, line); ++number) {
    std::istringstream fields(line);
    std::vector<std::string> words;
    for (std::string w; fields >> w;) words.push_back(w);
    if (static_cast<int>(words.size()) != count) {
      throw config::InputError("stdin", number, "",
                               std::string("expected '") + names + "', but the line is '" +
                                   line + "'");
    }
    std::vector<double> row;
    for (const auto& w : words) {
      try {
        row.push_back(ParseNumber(w, "a value"));
      } catch (const UsageError& e) {
        throw config::InputError("stdin", number, "", e.message);
      }
    }
    rows.push_back(row);
  }
  return rows;
}

void PrintPixel(const optics::Vec2& px) { std::printf("%.9f %.9f\n", px.x(), px.y()); }

void PrintRay(const optics::Ray& ray) {
  std::printf("%.12f %.12f %.12f %.12f %.12f %.12f\n", ray.origin.x(), ray.origin.y(),
              ray.origin.z(), ray.direction.x(), ray.direction.y(), ray.direction.z());
}

}  // namespace

int RunProject(const Args& args) {
  if (args.size() != 2 && args.size() != 4) {
    throw UsageError{"expected CAMERA.yaml followed by X Y Z, or by '-'"};
  }
  if (args.size() == 2 && args[1] != "-") throw UsageError{"expected X Y Z or '-'"};
  std::vector<std::vector<double>> points;
  if (args.size() == 4) {
    points.push_back({ParseNumber(args[1], "X"), ParseNumber(args[2], "Y"),
                      ParseNumber(args[3], "Z")});
  }
  const optics::Camera camera = config::LoadCameraFile(args[0]);
  if (args.size() == 2) points = ReadRows(3, "X Y Z");
  for (const auto& p : points) {
    const auto px = camera.Project({p[0], p[1], p[2]});
    if (px) {
      PrintPixel(*px);
    } else if (args.size() == 4) {
      std::fprintf(stderr, "not visible: the camera does not image (%g, %g, %g)\n", p[0], p[1],
                   p[2]);
      return kNoResult;
    } else {
      std::printf("none\n");
    }
  }
  return kOk;
}

int RunUnproject(const Args& args) {
  if (args.size() != 2 && args.size() != 3) {
    throw UsageError{"expected CAMERA.yaml followed by U V, or by '-'"};
  }
  if (args.size() == 2 && args[1] != "-") throw UsageError{"expected U V or '-'"};
  std::vector<std::vector<double>> pixels;
  if (args.size() == 3) pixels.push_back({ParseNumber(args[1], "U"), ParseNumber(args[2], "V")});
  const optics::Camera camera = config::LoadCameraFile(args[0]);
  if (args.size() == 2) pixels = ReadRows(2, "U V");
  for (const auto& px : pixels) {
    const auto ray = camera.Unproject({px[0], px[1]});
    if (ray) {
      PrintRay(*ray);
    } else if (args.size() == 3) {
      std::fprintf(stderr, "no ray: pixel (%g, %g) sees nothing\n", px[0], px[1]);
      return kNoResult;
    } else {
      std::printf("none\n");
    }
  }
  return kOk;
}

int RunCamera(const Args& args) {
  std::string camera_file, out;
  render::CameraGridOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
      return args[++i];
    };
    if (a == "--out") {
      out = value();
    } else if (a == "--azimuth-step") {
      options.azimuth_step_deg = ParseNumber(value(), a);
    } else if (a == "--polar-step") {
      options.polar_step_deg = ParseNumber(value(), a);
    } else if (a == "--no-legend") {
      options.legend = false;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (camera_file.empty()) {
      camera_file = a;
    } else {
      throw UsageError{"unexpected argument '" + a + "'"};
    }
  }
  if (camera_file.empty()) throw UsageError{"expected CAMERA.yaml"};
  if (out.empty()) throw UsageError{"expected --out GRID.png"};
  for (const double step : {options.azimuth_step_deg, options.polar_step_deg}) {
    if (!(step >= 0.5 && step <= 90.0)) {
      throw UsageError{"--azimuth-step and --polar-step must lie in [0.5, 90] degrees"};
    }
  }
  const std::filesystem::path out_path(out);
  if (out_path.extension() != ".png") {
    throw config::InputError(out, 0, "--out", "the grid image must be a .png file");
  }
  const auto dir = out_path.has_parent_path() ? out_path.parent_path() : ".";
  if (!std::filesystem::is_directory(dir)) {
    throw config::InputError(out, 0, "--out", "the folder '" + dir.string() + "' does not exist");
  }
  CheckOutputFile(out, "--out");
  const optics::Camera camera = config::LoadCameraFile(camera_file);
  const cv::Mat image = render::DrawCameraGrid(camera, options);
  // Write beside the target and rename, so that a failed write leaves no partial file.
  const std::filesystem::path partial = out_path.string() + ".partial.png";
  if (!cv::imwrite(partial.string(), image)) {
    std::filesystem::remove(partial);
    throw config::InputError(out, 0, "--out", "cannot write the image");
  }
  std::filesystem::rename(partial, out_path);
  std::printf("wrote %s (%dx%d, %s camera)\n", out.c_str(), image.cols, image.rows,
              std::string(camera.model_name()).c_str());
  return kOk;
}

}  // namespace omnisim::cli
