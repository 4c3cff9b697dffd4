// omnisim learn-colours: colour classes learned from rendered frames and their id images.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli.h"
#include "omnisim/config/input_error.h"
#include "omnisim/vision/colour.h"

namespace omnisim::cli {
namespace {

namespace fs = std::filesystem;

struct LearnArgs {
  std::vector<std::string> folders;
  std::string out;
  std::string camera;  // only frames whose file name starts with this ("" = all)
  std::string objects = "msl";  // which objects teach which classes: msl, vertical_stereo
};

LearnArgs ParseLearnArgs(const Args& args) {
  LearnArgs r;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> const std::string& { return OptionValue(args, &i, what); };
    if (a == "--out") {
      r.out = value("a file");
    } else if (a == "--camera") {
      r.camera = value("a name (ROBOT.CAMERA)");
    } else if (a == "--objects") {
      r.objects = value("msl or vertical_stereo");
      if (r.objects != "msl" && r.objects != "vertical_stereo") {
        throw UsageError{"--objects must be msl or vertical_stereo, not '" + r.objects + "'"};
      }
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else {
      r.folders.push_back(a);
    }
  }
  if (r.folders.empty()) throw UsageError{"expected at least one frames folder"};
  if (r.out.empty()) throw UsageError{"--out FILE.yaml is required"};
  if (fs::path(r.out).extension() != ".yaml") throw UsageError{"--out must name a .yaml file"};
  CheckOutputFile(r.out, "--out");
  return r;
}

// ids.json as render::IdLegend::ToJson writes it: {"none": 0, "ids": {"1": "carpet", ...}}.
std::map<std::uint16_t, std::string> ReadLegend(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw config::InputError(path, 0, "ids.json",
                             "missing: run the scenario with `frames: {every: N, ids: true}`");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::map<std::uint16_t, std::string> legend;
  const std::regex entry("\"([0-9]+)\"\\s*:\\s*\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it) {
    // At most five digits are read as a number: a longer one is out of range anyway (stoul
    // would throw out_of_range on 20 digits, exit 4).
    const std::string digits = (*it)[1].str();
    const unsigned long id = digits.size() <= 5 ? std::stoul(digits) : 0;
    if (id == 0 || id > 65535) {
      throw config::InputError(path, 0, digits, "ids lie in [1, 65535], but one is '" + digits + "'");
    }
    legend[static_cast<std::uint16_t>(id)] = (*it)[2].str();
  }
  if (legend.empty()) throw config::InputError(path, 0, "ids", "the legend names no object");
  return legend;
}

std::vector<vision::LabelledImage> ReadFrames(const std::string& folder, const std::string& camera,
                                              std::vector<std::string>* names) {
  if (!fs::is_directory(folder)) {
    throw config::InputError(folder, 0, "folder", "is not a folder (give a run's frames/ folder)");
  }
  const std::map<std::uint16_t, std::string> legend = ReadLegend((fs::path(folder) / "ids.json").string());
  std::vector<fs::path> ids_files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    const std::string suffix = "_ids.png";
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        name.rfind(camera, 0) == 0) {
      ids_files.push_back(e.path());
    }
  }
  std::sort(ids_files.begin(), ids_files.end());
  std::vector<vision::LabelledImage> images;
  for (const fs::path& ids_path : ids_files) {
    std::string colour_path = ids_path.string();
    colour_path.replace(colour_path.size() - 8, 8, ".png");
    vision::LabelledImage image;
    image.bgr = cv::imread(colour_path, cv::IMREAD_COLOR);
    image.ids = cv::imread(ids_path.string(), cv::IMREAD_UNCHANGED);
    if (image.bgr.empty()) throw config::InputError(colour_path, 0, "image", "cannot be read");
    if (image.ids.type() != CV_16UC1 || image.ids.size() != image.bgr.size()) {
      throw config::InputError(ids_path.string(), 0, "image",
                               "must be a 16-bit single-channel PNG of the colour image's size");
    }
    image.legend = legend;
    images.push_back(std::move(image));
    names->push_back(colour_path);
  }
  if (images.empty()) {
    throw config::InputError(folder, 0, "frames",
                             "holds no *_ids.png" + (camera.empty() ? std::string() : " of camera " + camera));
  }
  return images;
}

}  // namespace

int RunLearnColours(const Args& args) {
  const LearnArgs a = ParseLearnArgs(args);
  std::vector<vision::LabelledImage> images;
  std::vector<std::string> names;
  for (const std::string& folder : a.folders) {
    std::vector<vision::LabelledImage> more = ReadFrames(folder, a.camera, &names);
    for (vision::LabelledImage& m : more) images.push_back(std::move(m));
  }
  vision::ColourThresholds thresholds;
  try {
    thresholds = vision::LearnColourThresholds(images, a.objects == "msl"
                                                           ? vision::MslLearningOptions()
                                                           : vision::VerticalStereoLearningOptions());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "omnisim learn-colours: %s\n", e.what());
    return kNoResult;
  }
  std::string folders;
  for (const std::string& f : a.folders) folders += (folders.empty() ? "" : ", ") + f;
  thresholds.description = "learned by omnisim learn-colours from " + std::to_string(images.size()) +
                           " frames of " + folders;
  // Written beside and moved into place: the file appears whole or not at all.
  const std::string staging = a.out + ".partial";
  vision::WriteColourThresholds(thresholds, staging);
  fs::rename(staging, a.out);
  std::printf("%s: %zu classes from %zu frames\n", a.out.c_str(), thresholds.classes.size(),
              images.size());
  for (const auto& [c, box] : thresholds.classes) {
    std::printf("  %-15s hue %5.1f..%5.1f  lightness %.2f..%.2f  saturation %.2f..%.2f\n",
                vision::ColourClassName(c), box.hue_min_deg, box.hue_max_deg, box.lightness_min,
                box.lightness_max, box.saturation_min, box.saturation_max);
  }
  return kOk;
}

}  // namespace omnisim::cli
