// omnisim sun2004-view: what Sun et al.'s vision sees in omni frames, drawn (docs/results/
// sun2004.md): the omni image with the detected blobs outlined, the panorama with the
// seam-merged blobs boxed, and the area ratio K of the goals and the ball per frame in the
// panorama and in the original circular image (the paper's Fig. 5 comparison).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/input_error.h"
#include "omnisim/sim/ball.h"
#include "omnisim/vision/blobs.h"
#include "omnisim/vision/calibration.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/perception.h"
#include "omnisim/vision/range_calibration.h"

namespace omnisim::cli {
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  std::vector<std::string> frames;
  std::string camera, colours, out;
  double height = 0.60;
  double ball_radius = sim::kFifaSize5Radius;  // m
  int scale = 3;
};

ViewArgs ParseViewArgs(const Args& args) {
  ViewArgs r;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> const std::string& { return OptionValue(args, &i, what); };
    if (a == "--camera") {
      r.camera = value("a camera file");
    } else if (a == "--colours") {
      r.colours = value("a colour-thresholds file");
    } else if (a == "--out") {
      r.out = value("a folder");
    } else if (a == "--height") {
      r.height = ParseNumber(value("metres"), "--height");
      if (!(r.height > 0.0 && r.height < 10.0)) throw UsageError{"--height must lie in (0, 10) m"};
    } else if (a == "--ball-radius") {
      r.ball_radius = ParseNumber(value("metres"), "--ball-radius");
      if (!(r.ball_radius > 0.0 && r.ball_radius < 1.0)) throw UsageError{"--ball-radius must lie in (0, 1) m"};
    } else if (a == "--scale") {
      const double s = ParseNumber(value("a factor"), "--scale");
      if (s < 1 || s > 8 || s != std::floor(s)) throw UsageError{"--scale must be a whole number in [1, 8]"};
      r.scale = static_cast<int>(s);
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else {
      r.frames.push_back(a);
    }
  }
  if (r.frames.empty()) throw UsageError{"expected at least one frame (PNG)"};
  if (r.camera.empty()) throw UsageError{"--camera CAMERA.yaml is required"};
  if (r.colours.empty()) throw UsageError{"--colours COLOURS.yaml is required"};
  if (r.out.empty()) throw UsageError{"--out DIR is required"};
  return r;
}

const char* ClassName(vision::ColourClass c) {
  switch (c) {
    case vision::ColourClass::kGoalBlue: return "goal_blue";
    case vision::ColourClass::kGoalYellow: return "goal_yellow";
    case vision::ColourClass::kBall: return "ball";
    case vision::ColourClass::kRobot: return "robot";
    default: return "other";
  }
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A panorama blob's box as the figure script draws it (report/omnisim_report.py sun2004-frame):
// its outline in the omni image, an annular sector through the projection (source pixels, the
// pixel centre at +0.5), and its box in the panorama (a seam-merged blob runs past the right
// edge: the script draws both halves).
std::string BlobJson(const vision::CylindricalProjection& p, const vision::Blob& b, const std::string& label) {
  std::string outline;
  auto add = [&](double column, double row) {
    const cv::Point2d s = p.SourcePixel(std::fmod(column, p.size().width), row);
    outline += std::string(outline.empty() ? "" : ", ") + "[" + Num(s.x + 0.5) + ", " + Num(s.y + 0.5) + "]";
  };
  const int steps = std::max(2, static_cast<int>(b.width()));
  for (int k = 0; k <= steps; ++k) add(b.left + b.width() * k / steps, b.top);
  for (int k = steps; k >= 0; --k) add(b.left + b.width() * k / steps, std::min(b.bottom, p.size().height - 0.01));
  return "{\"class\": \"" + std::string(ClassName(b.colour)) + "\", \"label\": \"" + label +
         (b.split_at_seam ? " (seam)" : "") + "\", \"box\": [" + Num(b.left) + ", " + Num(b.top) + ", " +
         Num(b.right) + ", " + Num(b.bottom) + "], \"omni_outline\": [" + outline + "]}";
}

using KRow = vision::KComparison;  // goal_yellow, goal_blue, ball

// Reads a frame for Sun et al.'s perception: an image of exactly the camera's size, else an
// InputError naming the frame (the perception would fail inside, exit 4).
cv::Mat ReadFrame(const std::string& frame, const cv::Size& expected) {
  const cv::Mat image = cv::imread(frame, cv::IMREAD_COLOR);
  if (image.empty()) throw config::InputError(frame, 0, "image", "cannot be read as an image");
  if (image.cols != expected.width || image.rows != expected.height) {
    throw config::InputError(frame, 0, "image",
                             "must be the camera's size (" + std::to_string(expected.width) + "x" +
                                 std::to_string(expected.height) + "), but it is " +
                                 std::to_string(image.cols) + "x" + std::to_string(image.rows));
  }
  return image;
}

// The files a command writes into its output folder, removed again (and the folder, when the
// command made it) unless Keep() is called: a failed command leaves nothing behind.
class WrittenFiles {
 public:
  explicit WrittenFiles(const std::string& folder) : folder_(folder) {
    std::error_code ec;
    created_ = !fs::exists(folder_, ec);
    fs::create_directories(folder_, ec);
    if (ec) throw config::InputError(folder_, 0, "--out", "cannot create the folder: " + ec.message());
  }
  ~WrittenFiles() {
    if (kept_) return;
    std::error_code ec;
    for (const std::string& f : files_) fs::remove(f, ec);
    if (created_) fs::remove(folder_, ec);  // only when empty: never what was there before
  }
  WrittenFiles(const WrittenFiles&) = delete;
  WrittenFiles& operator=(const WrittenFiles&) = delete;
  // The path of `name` in the folder, recorded as written.
  std::string Add(const std::string& name) {
    files_.push_back((fs::path(folder_) / name).string());
    return files_.back();
  }
  void Keep() { kept_ = true; }

 private:
  std::string folder_;
  bool created_ = false;
  bool kept_ = false;
  std::vector<std::string> files_;
};

std::string Opt(const std::optional<double>& v) {
  if (!v) return "";
  char s[32];
  std::snprintf(s, sizeof s, "%.4f", *v);
  return s;
}

}  // namespace

int RunSun2004View(const Args& args) {
  const ViewArgs a = ParseViewArgs(args);
  const optics::Camera camera = config::LoadCameraFile(a.camera);
  const vision::ColourThresholds colours = vision::ReadColourThresholds(a.colours);
  const vision::Sun2004Perception perception =
      vision::MakeSun2004Perception(camera, a.height, a.ball_radius, colours);
  const vision::CylindricalProjection& p = perception.projection();
  // Every frame is checked before anything is written (a bad second frame used to leave the
  // first one's images behind).
  for (const std::string& frame : a.frames) ReadFrame(frame, p.source_size());
  if (fs::exists(a.out) && !fs::is_directory(a.out)) {
    throw config::InputError(a.out, 0, "--out", "exists and is not a folder");
  }
  WrittenFiles written(a.out);
  std::vector<KRow> rows;
  std::vector<std::string> drawings = {"sun2004-frame", "--scale", std::to_string(a.scale)};
  for (const std::string& frame : a.frames) {
    const cv::Mat image = ReadFrame(frame, p.source_size());
    vision::PerceptionDebug debug;
    const localization::Observations obs = perception.Process(image, 0.0, &debug);
    const std::string stem = fs::path(frame).stem().string();
    if (rows.empty()) {
      // The paper's calibration (centre and rim), without interaction, against the model's.
      const vision::ImageCircle& m = p.circle();
      if (const auto e = vision::EstimateImageCircle(image)) {
        std::printf("image circle of %s: centre (%.2f, %.2f), rim %.2f px (%d of %d rim points "
                    "inliers, rms %.2f px); the camera model's: (%.2f, %.2f), %.2f px\n",
                    stem.c_str(), e->circle.cx, e->circle.cy, e->circle.outer_radius, e->inliers,
                    e->edge_points, e->rms_px, m.cx, m.cy, m.outer_radius);
      } else {
        std::printf("image circle of %s: no rim found\n", stem.c_str());
      }
    }

    // The frame and its panorama as they are, and what the perception found in them; the
    // script draws the two figures from these (NAME_omni.png, NAME_panorama.png).
    const vision::ImageCircle& c = p.circle();
    std::vector<std::string> blobs;
    for (const vision::Blob& b : debug.goal_blobs) {
      blobs.push_back(BlobJson(p, b, b.colour == vision::ColourClass::kGoalBlue ? "blue goal" : "yellow goal"));
    }
    for (const vision::Blob& b : debug.post_bands) blobs.push_back(BlobJson(p, b, ""));
    if (obs.ball && !debug.ball_blobs.empty()) blobs.push_back(BlobJson(p, debug.ball_blobs.front(), "ball"));
    for (const vision::Blob& b : debug.robot_blobs) blobs.push_back(BlobJson(p, b, "robot"));
    const std::string frame_path = written.Add(stem + "_frame.png");
    const std::string pano_raw_path = written.Add(stem + "_panorama_raw.png");
    if (!cv::imwrite(frame_path, image) || !cv::imwrite(pano_raw_path, debug.panorama)) {
      throw std::runtime_error("cannot write into " + a.out);
    }
    const std::string json_path = written.Add(stem + "_detections.json");
    {
      std::ofstream json(json_path);
      json << "{\n  \"frame\": \"" << stem << "_frame.png\",\n  \"panorama\": \"" << stem
           << "_panorama_raw.png\",\n  \"ring\": {\"centre\": [" << Num(c.cx + 0.5) << ", " << Num(c.cy + 0.5)
           << "], \"inner_px\": " << Num(c.inner_radius) << ", \"outer_px\": " << Num(c.outer_radius)
           << "},\n  \"blobs\": [";
      for (std::size_t i = 0; i < blobs.size(); ++i) json << (i ? ",\n    " : "\n    ") << blobs[i];
      json << "]\n}\n";
      if (!json) throw std::runtime_error("cannot write " + json_path);
    }
    written.Add(stem + "_omni.png");  // drawn below, with every frame's, by one run of the script
    written.Add(stem + "_panorama.png");
    drawings.push_back(json_path);

    rows.push_back(vision::CompareK(perception, image, obs, debug));
  }
  const int drawn = RunReportScript(drawings);  // NAME_omni.png, NAME_panorama.png beside each JSON
  if (drawn != kOk) return drawn;                // the script said why; nothing is kept
  const std::string k_csv = written.Add("k.csv");
  std::ofstream csv(k_csv);
  csv << "frame,goal_yellow_panorama,goal_yellow_original,goal_blue_panorama,goal_blue_original,"
         "ball_panorama,ball_original\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    csv << fs::path(a.frames[i]).filename().string();
    for (int k = 0; k < 3; ++k) csv << ',' << Opt(rows[i].panorama[k]) << ',' << Opt(rows[i].original[k]);
    csv << '\n';
  }
  if (!csv) throw std::runtime_error("cannot write k.csv in " + a.out);
  // Spread of K over the frames: its standard deviation over its mean.
  const char* names[3] = {"goal_yellow", "goal_blue", "ball"};
  std::printf("K over %zu frames: mean, coefficient of variation (std / mean)\n", rows.size());
  for (int k = 0; k < 3; ++k) {
    for (int source = 0; source < 2; ++source) {
      double sum = 0.0, sum2 = 0.0;
      int n = 0;
      for (const KRow& r : rows) {
        const std::optional<double>& v = source == 0 ? r.panorama[k] : r.original[k];
        if (!v) continue;
        sum += *v;
        sum2 += *v * *v;
        ++n;
      }
      if (n == 0) continue;
      const double mean = sum / n, var = std::max(0.0, sum2 / n - mean * mean);
      std::printf("  %-12s %-9s n=%-4d mean %.3f  cv %.3f\n", names[k], source == 0 ? "panorama" : "original",
                  n, mean, std::sqrt(var) / mean);
    }
  }
  csv.close();
  // The plot of K per frame, drawn with matplotlib from k.csv (report/omnisim_report.py).
  if (rows.size() > 1) {
    const std::string k_plot = written.Add("k_plot.png");
    const int code = RunReportScript({"sun2004-k", k_csv, "--out", k_plot});
    if (code != kOk) return code;  // the script said why; nothing is kept
  }
  written.Keep();
  std::printf("wrote %s: per frame NAME_omni.png, NAME_panorama.png (matplotlib, from NAME_frame.png, "
              "NAME_panorama_raw.png and NAME_detections.json); k.csv%s\n", a.out.c_str(),
              rows.size() > 1 ? ", k_plot.png" : "");
  return kOk;
}

namespace {

std::vector<double> ParseList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const double v = ParseNumber(item, what);
    if (!(v > 0.0)) throw UsageError{what + " must list distances > 0 m"};
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

int RunSun2004Calibrate(const Args& args) {
  std::string folder, camera_file, colours_file;
  std::vector<double> distances, node_distances;
  double height = 0.60, ball_radius = sim::kFifaSize5Radius;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> const std::string& { return OptionValue(args, &i, what); };
    if (a == "--camera") {
      camera_file = value("a camera file");
    } else if (a == "--colours") {
      colours_file = value("a colour-thresholds file");
    } else if (a == "--distances") {
      distances = ParseList(value("a list"), "--distances");
    } else if (a == "--nodes") {
      node_distances = ParseList(value("a list"), "--nodes");
    } else if (a == "--height") {
      height = ParseNumber(value("metres"), "--height");
      if (!(height > 0.0 && height < 10.0)) throw UsageError{"--height must lie in (0, 10) m"};
    } else if (a == "--ball-radius") {
      ball_radius = ParseNumber(value("metres"), "--ball-radius");
      if (!(ball_radius > 0.0 && ball_radius < 1.0)) throw UsageError{"--ball-radius must lie in (0, 1) m"};
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (folder.empty()) {
      folder = a;
    } else {
      throw UsageError{"expected one frames folder"};
    }
  }
  if (folder.empty() || camera_file.empty() || colours_file.empty() || distances.empty() ||
      node_distances.empty()) {
    throw UsageError{"needs FRAMES_DIR, --camera, --colours, --distances and --nodes"};
  }
  for (double n : node_distances) {
    if (std::find(distances.begin(), distances.end(), n) == distances.end()) {
      throw UsageError{"every --nodes distance must be one of --distances"};
    }
  }
  if (!fs::is_directory(folder)) throw config::InputError(folder, 0, "folder", "is not a folder");
  std::vector<std::string> frames;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".png" && name.find("_ids.png") == std::string::npos) {
      frames.push_back(e.path().string());
    }
  }
  std::sort(frames.begin(), frames.end());
  if (frames.size() < distances.size() || frames.size() % distances.size() != 0) {
    throw config::InputError(folder, 0, "frames",
                             "holds " + std::to_string(frames.size()) + " frames, not a multiple of the " +
                                 std::to_string(distances.size()) + " distances");
  }
  const optics::Camera camera = config::LoadCameraFile(camera_file);
  const vision::Sun2004Perception perception = vision::MakeSun2004Perception(
      camera, height, ball_radius, vision::ReadColourThresholds(colours_file));
  // The ball blob's centroid radius in every frame (frame i: distances[i mod n]).
  std::vector<std::vector<double>> radii(distances.size());
  for (const std::string& frame : frames) ReadFrame(frame, perception.projection().source_size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat image = ReadFrame(frames[i], perception.projection().source_size());
    vision::PerceptionDebug debug;
    perception.Process(image, 0.0, &debug);
    if (debug.ball_blobs.empty()) {
      std::printf("%s: no ball blob (%.2f m)\n", frames[i].c_str(), distances[i % distances.size()]);
      continue;
    }
    radii[i % distances.size()].push_back(perception.projection().RowRadius(debug.ball_blobs.front().centroid_y));
  }
  std::vector<vision::RangeSample> nodes;
  for (std::size_t k = 0; k < distances.size(); ++k) {
    if (std::find(node_distances.begin(), node_distances.end(), distances[k]) == node_distances.end()) continue;
    if (radii[k].empty()) throw config::InputError(folder, 0, "frames", "no ball seen at a node distance");
    double sum = 0.0;
    for (double r : radii[k]) sum += r;
    nodes.push_back({sum / static_cast<double>(radii[k].size()), distances[k]});
  }
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.radius_px < b.radius_px; });
  std::vector<std::pair<std::string, vision::RangeCurve>> curves;
  try {
    curves.emplace_back("Lagrange", vision::RangeCurve::Lagrange(nodes));
    curves.emplace_back("monotone cubic", vision::RangeCurve::MonotoneCubic(nodes));
    curves.emplace_back("camera model", vision::RangeCurve::CameraModel(camera, ball_radius, nodes));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "omnisim sun2004-calibrate: %s\n", e.what());
    return kNoResult;
  }
  std::printf("nodes (mean ball radius over %zu azimuths):", frames.size() / distances.size());
  for (const auto& n : nodes) std::printf(" %.2f m @ %.2f px", n.distance_m, n.radius_px);
  std::printf("\ncamera-model fit: mirror %.4f m above the floor (nominal %.4f)\n\n",
              curves[2].second.sensor_height(), height);
  std::printf("%-8s %-9s", "distance", "radius");
  for (const auto& c : curves) std::printf(" %15s", c.first.c_str());
  std::printf("\n");
  std::vector<double> sum(curves.size(), 0.0), worst(curves.size(), 0.0);
  std::vector<int> count(curves.size(), 0), lost(curves.size(), 0);
  for (std::size_t k = 0; k < distances.size(); ++k) {
    if (std::find(node_distances.begin(), node_distances.end(), distances[k]) != node_distances.end()) continue;
    for (double r : radii[k]) {
      std::printf("%6.2f m %6.2f px", distances[k], r);
      for (std::size_t c = 0; c < curves.size(); ++c) {
        const std::optional<double> d = curves[c].second.Distance(r);
        if (!d) {
          std::printf(" %15s", "outside");
          ++lost[c];
          continue;
        }
        const double e = std::abs(*d - distances[k]);
        std::printf("   %6.3f (%+.3f)", *d, *d - distances[k]);
        sum[c] += e;
        worst[c] = std::max(worst[c], e);
        ++count[c];
      }
      std::printf("\n");
    }
  }
  std::printf("\n%-18s", "error mean / max");
  for (std::size_t c = 0; c < curves.size(); ++c) {
    std::printf("  %s %.3f / %.3f m%s", curves[c].first.c_str(), count[c] ? sum[c] / count[c] : 0.0,
                worst[c], lost[c] ? (" (" + std::to_string(lost[c]) + " outside)").c_str() : "");
  }
  std::printf("\n");
  return kOk;
}

}  // namespace omnisim::cli
