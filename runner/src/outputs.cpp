#include "omnisim/runner/outputs.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <vector>

#include "omnisim/config/input_error.h"

namespace omnisim::runner {

void ThrowOutputWriteError(const std::string& path, const std::string& what) {
  const int error = errno;
  std::string message = "cannot write " + (what.empty() ? "" : what + " ") + path;
  if (error != 0) message += std::string(": ") + std::strerror(error);
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const std::filesystem::space_info space = std::filesystem::space(folder.empty() ? std::filesystem::path(".") : folder, ec);
  if (!ec) message += " (" + std::to_string(space.available) + " bytes free there)";
  throw OutputWriteError(message);
}


namespace {

namespace fs = std::filesystem;

// Never cut: a value too long for the buffer is formatted again at the length snprintf asks for
// (a %.6f of 1e62 has 70 characters; it used to be cut at 63).
std::string Num(const char* format, double v) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, format, v);
  if (n < 0) return "nan";
  if (static_cast<std::size_t>(n) < sizeof buf) return buf;
  std::string out(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(out.data(), out.size(), format, v);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

// "%.6f", without the sign of a value that rounds to zero ("-0.000000").
std::string Fixed(double v) {
  if (std::abs(v) < 5e-7) v = 0.0;
  return Num("%.6f", v);
}

void WriteFile(const fs::path& path, const std::string& text) {
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) ThrowOutputWriteError(path.string());
}

// The files a run writes; a folder holding only these is a previous run's output (trajectory.png:
// an older omnisim's, which drew one).
const std::set<std::string>& RunFileNames() {
  static const std::set<std::string> names = {"truth.csv", "estimates.csv", "scored.csv", "metrics.json",
                                              "trajectory.png", "shots.csv", "grid.csv", "frames",
                                              "camera_truth.yaml", "survey.csv", "world.json"};
  return names;
}

}  // namespace

std::string TruthCsv(const RunResult& result) {
  std::string out = std::string(kTruthHeader) + "\n";
  out.reserve(result.truth.size() * 64);
  for (const TruthRow& r : result.truth) {
    out += Num("%.9g", r.t);
    out += ',';
    out += result.entities[static_cast<std::size_t>(r.entity)];
    for (double v : {r.x, r.y, r.z, r.roll, r.pitch, r.yaw}) {
      out += ',';
      out += Fixed(v);
    }
    out += '\n';
  }
  return out;
}

std::string ShotsCsv(const RunResult& result) {
  std::string out = std::string(kShotsHeader) + "\n";
  for (const ShotRow& r : result.shots) {
    out += Num("%.9g", r.t);
    for (double v : {r.from_x, r.from_y, r.aim_y, r.speed, r.elevation_deg}) {
      out += ',';
      out += Fixed(v);
    }
    out += r.on_target ? ",1," : ",0,";
    out += r.outcome;
    out += '\n';
  }
  return out;
}

std::string GridCsv(const RunResult& result) {
  std::string out = std::string(kGridHeader) + "\n";
  for (const GridCellRow& r : result.grid) {
    out += r.name + ',' + std::to_string(r.l_mm) + ',' + std::to_string(r.z_mm) + ',' + std::to_string(r.count);
    for (const std::optional<double>& v : {r.horizontal_error_mm, r.vertical_error_mm}) {
      out += ',';
      if (v) out += Fixed(*v);
    }
    out += '\n';
  }
  return out;
}

std::string EstimatesCsv(const Scenario& scenario, const RunResult& result) {
  std::string out = std::string(kEstimatesHeader) + "\n";
  out.reserve(result.estimates.size() * 64);
  for (const EstimateRow& r : result.estimates) {
    out += Num("%.9g", r.t);
    out += ',';
    out += scenario.robots[static_cast<std::size_t>(r.robot)].name;
    out += ',';
    out += kEstimateQuantities[static_cast<std::size_t>(r.quantity)];
    for (double v : {r.estimate, r.truth, r.error}) {
      out += ',';
      out += Fixed(v);
    }
    out += ',';
    out += Num("%.9g", r.age);
    out += '\n';
  }
  return out;
}

std::string MetricsJson(const RunResult& result) {
  std::string name;
  for (const char ch : result.scenario) {
    if (ch == '"' || ch == '\\') name += '\\';
    name += ch;
  }
  std::string out = "{\n  \"scenario\": \"" + name + "\",\n  \"seed\": " +
                    std::to_string(result.seed) + ",\n  \"belief\": \"" + result.belief + "\",\n  \"metrics\": {";
  bool first = true;
  for (const auto& [key, value] : result.metrics) {
    out += first ? "\n" : ",\n";
    first = false;
    out += "    \"" + key + "\": " + (std::isfinite(value) ? Num("%.9g", value) : "null");
  }
  out += first ? "}\n}\n" : "\n  }\n}\n";
  return out;
}

namespace {

// Whether `name` is a file a run writes into frames/: ROBOT.CAMERA_NNNNNN.png, its
// ROBOT.CAMERA_NNNNNN_ids.png, and ids.json (docs/scenarios.md, "Frames").
bool IsFrameFileName(const std::string& name) {
  if (name == "ids.json") return true;
  const auto is_name_char = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  };
  std::string stem;
  if (name.size() > 8 && name.compare(name.size() - 8, 8, "_ids.png") == 0) {
    stem = name.substr(0, name.size() - 8);
  } else if (name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0) {
    stem = name.substr(0, name.size() - 4);
  } else {
    return false;
  }
  // ROBOT.CAMERA_ then at least six digits.
  const std::size_t underscore = stem.rfind('_');
  if (underscore == std::string::npos || stem.size() - underscore - 1 < 6) return false;
  for (std::size_t i = underscore + 1; i < stem.size(); ++i) {
    if (stem[i] < '0' || stem[i] > '9') return false;
  }
  const std::size_t dot = stem.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 >= underscore) return false;
  for (std::size_t i = 0; i < underscore; ++i) {
    if (i != dot && !is_name_char(stem[i])) return false;
  }
  return true;
}

bool IsPlainFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(p, ec));
}

// The first entry of an existing folder `p` that a run does not write, relative to `p` ("" when
// every entry is a run's own: the files above as plain files, frames/ as a plain folder of frame
// files).
std::string ForeignEntry(const fs::path& p) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(p, ec)) {
    const std::string name = entry.path().filename().string();
    if (!RunFileNames().count(name)) return name;
    if (name != "frames") {
      if (!IsPlainFile(entry.path())) return name + " (not a plain file)";
      continue;
    }
    if (!fs::is_directory(fs::symlink_status(entry.path(), ec))) return name + " (not a plain folder)";
    for (const auto& frame : fs::directory_iterator(entry.path(), ec)) {
      const std::string frame_name = frame.path().filename().string();
      if (!IsFrameFileName(frame_name) || !IsPlainFile(frame.path())) return name + "/" + frame_name;
    }
  }
  return "";
}

// Removes from `p` what a run writes, and `p` itself when that empties it; anything else (put
// there during the run) stays.
void RemoveRunFiles(const fs::path& p) {
  std::error_code ec;
  const fs::path frames = p / "frames";
  if (fs::is_directory(fs::symlink_status(frames, ec))) {
    std::vector<fs::path> files;
    for (const auto& frame : fs::directory_iterator(frames, ec)) {
      if (IsFrameFileName(frame.path().filename().string()) && IsPlainFile(frame.path())) files.push_back(frame.path());
    }
    for (const fs::path& f : files) fs::remove(f, ec);
    fs::remove(frames, ec);  // only when empty
  }
  for (const std::string& name : RunFileNames()) {
    if (name != "frames" && IsPlainFile(p / name)) fs::remove(p / name, ec);
  }
  fs::remove(p, ec);  // only when empty
}

// Whether the process's current folder is `p` or lies inside it.
bool HoldsCurrentFolder(const fs::path& p) {
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec) return false;
  const fs::path relative = cwd.lexically_relative(p);
  return !relative.empty() && *relative.begin() != "..";
}

}  // namespace

OutputFolder::OutputFolder(const std::string& dir) {
  fs::path shown = fs::path(dir).lexically_normal();
  if (shown.filename().empty()) shown = shown.parent_path();
  if (shown.empty()) throw config::InputError(dir, 0, "--out", "an empty folder name");
  dir_ = shown.string();
  // Staging and renames work on the absolute path: `--out .` has no sibling to stage in.
  std::error_code ec;
  fs::path p = fs::absolute(shown, ec).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  absolute_ = p.string();
  bool empty = false;
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) {
      throw config::InputError(dir_, 0, "--out", "exists and is not a folder");
    }
    empty = fs::is_empty(p, ec);
    // What the run replaces must be all omnisim's own: never delete a user's file or folder.
    const std::string foreign = ForeignEntry(p);
    if (!foreign.empty()) {
      throw config::InputError(dir_, 0, "--out",
                               "is neither empty nor a previous run's output (it holds '" + foreign +
                                   "', which a run never writes): pick another folder or empty it");
    }
    if (!empty && HoldsCurrentFolder(p)) {
      throw config::InputError(dir_, 0, "--out",
                               "holds a previous run's output and the current folder: a run replaces "
                               "that folder whole; run from elsewhere or pick another folder");
    }
  }
  static int counter = 0;
  const std::string stem = ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  fs::path staging;
  if (empty) {
    // An empty folder (`--out .` among them) is kept, and the run's files are moved into it.
    into_empty_ = true;
    staging = p / ("." + std::string("omnisim") + stem);
  } else {
    const fs::path parent = p.parent_path();
    fs::create_directories(parent, ec);
    if (ec) throw config::InputError(dir_, 0, "--out", "cannot create its parent folder: " + ec.message());
    staging = parent / ("." + p.filename().string() + stem);
  }
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec) throw config::InputError(dir_, 0, "--out", "cannot create a folder next to it: " + ec.message());
  staging_ = staging.string();
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputFolder::Commit() {
  const fs::path p(absolute_);
  std::error_code ec;
  if (into_empty_) {
    std::vector<fs::path> entries;
    for (const auto& entry : fs::directory_iterator(staging_)) entries.push_back(entry.path());
    // metrics.json last: a folder that has it is complete.
    std::stable_partition(entries.begin(), entries.end(),
                          [](const fs::path& e) { return e.filename() != "metrics.json"; });
    for (const fs::path& e : entries) fs::rename(e, p / e.filename());
    fs::remove(staging_, ec);
  } else if (fs::exists(p, ec)) {
    const fs::path old = fs::path(staging_).string() + ".old";
    fs::rename(p, old);
    fs::rename(staging_, p);
    RemoveRunFiles(old);
  } else {
    fs::rename(staging_, p);
  }
  committed_ = true;
}

std::string ScoredCsv(const Scenario& scenario, const RunResult& result) {
  std::string out = std::string(kScoredHeader) + "\n";
  out.reserve(result.scored.size() * 96);
  for (const ScoredRow& r : result.scored) {
    out += Num("%.9g", r.t);
    out += ',';
    out += scenario.robots[static_cast<std::size_t>(r.robot)].name;
    out += ',';
    out += r.name;
    for (double v : {r.x, r.y, r.yaw, r.truth_x, r.truth_y, r.truth_yaw, r.position_error,
                     r.heading_error}) {
      out += ',';
      out += Fixed(v);
    }
    for (const std::optional<double>& v : {r.z, r.truth_z}) {
      out += ',';
      if (v) out += Fixed(*v);
    }
    out += '\n';
  }
  return out;
}

std::string CameraTruthYaml(const Scenario& scenario) {
  std::string out =
      "# The physical cameras of this run against what each robot's software believed: the errors\n"
      "# of every camera with a `truth:` block, as applied (drawn ones resolved from the seed).\n"
      "format: omnisim_camera_truth\n"
      "seed: " + std::to_string(scenario.seed) + "\n"
      "cameras:\n";
  const auto list = [](const auto& v) {
    std::string s = "[";
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num("%.9g", v[i]);
    return s + "]";
  };
  for (const ScenarioRobot& r : scenario.robots) {
    for (const CameraMount& m : r.cameras) {
      if (!m.truth) continue;
      const CameraTruth& t = *m.truth;
      // With `belief: exact` the software was handed this camera as rendered, errors and all.
      out += "  - robot: " + r.name + "\n    camera: " + m.name + "\n    belief: " +
             (scenario.belief == Belief::kExact ? std::string("exact") : m.calibration_file) + "\n";
      out += "    centre_px: " + list(t.centre_px) + "\n";
      out += "    focal_scale: " + Num("%.9g", t.focal_scale) + "\n";
      out += "    params: {";
      for (std::size_t i = 0; i < t.params.size(); ++i) {
        out += (i ? ", " : "") + t.params[i].first + ": " + Num("%.9g", t.params[i].second);
      }
      out += "}\n";
      out += "    mount: {position_m: " + list(t.mount_position_m) + ", rotate_deg: " + list(t.mount_rotate_deg) + "}\n";
      if (!t.mirror_tilt_deg.isZero(0.0) || !t.mirror_offset_m.isZero(0.0)) {
        out += "    mirror_tilt_deg: " + list(t.mirror_tilt_deg) + "\n";
        out += "    mirror_offset_m: " + list(t.mirror_offset_m) + "\n";
      }
    }
  }
  return out;
}

std::string SurveyCsv(const Scenario& scenario) {
  std::string out = "kind,name,true_x,true_y,true_z,survey_x,survey_y,survey_z\n";
  const scene::Landmarks& t = scenario.world.landmarks;
  const scene::Landmarks& m = scenario.software_world.landmarks;
  const auto row = [&out](const char* kind, const std::string& name, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    out += std::string(kind) + "," + name;
    for (double v : {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()}) out += "," + Fixed(v);
    out += "\n";
  };
  for (std::size_t i = 0; i < t.goals.size() && i < m.goals.size(); ++i) {
    row("goal", t.goals[i].name, {t.goals[i].mouth_centre.x(), t.goals[i].mouth_centre.y(), 0.0},
        {m.goals[i].mouth_centre.x(), m.goals[i].mouth_centre.y(), 0.0});
  }
  for (std::size_t i = 0; i < t.corner_posts.size() && i < m.corner_posts.size(); ++i) {
    row("corner_post", t.corner_posts[i].name, {t.corner_posts[i].position.x(), t.corner_posts[i].position.y(), t.corner_posts[i].z},
        {m.corner_posts[i].position.x(), m.corner_posts[i].position.y(), m.corner_posts[i].z});
  }
  for (std::size_t i = 0; i < t.lights.size() && i < m.lights.size(); ++i) {
    row("light", t.lights[i].name, t.lights[i].position, m.lights[i].position);
  }
  // The walls and obstacles the survey moved: their centres.
  const std::vector<scene::Primitive>& tp = scenario.world.primitives;
  const std::vector<scene::Primitive>& mp = scenario.software_world.primitives;
  for (std::size_t i = 0; i < tp.size() && i < mp.size(); ++i) {
    if (!tp[i].collides) continue;
    row("obstacle", tp[i].name, tp[i].world_T_body.translation(), mp[i].world_T_body.translation());
  }
  return out;
}

void WriteRunFiles(const Scenario& scenario, const RunResult& result, const std::string& folder) {
  const fs::path dir(folder);
  WriteFile(dir / "scored.csv", ScoredCsv(scenario, result));
  WriteFile(dir / "truth.csv", TruthCsv(result));
  WriteFile(dir / "estimates.csv", EstimatesCsv(scenario, result));
  WriteFile(dir / "metrics.json", MetricsJson(result));
  if (scenario.ball.shots) WriteFile(dir / "shots.csv", ShotsCsv(result));
  if (!scenario.grid_metrics.empty()) WriteFile(dir / "grid.csv", GridCsv(result));
  bool any_truth = false;
  for (const ScenarioRobot& r : scenario.robots) {
    for (const CameraMount& m : r.cameras) any_truth = any_truth || m.truth.has_value();
  }
  if (any_truth) WriteFile(dir / "camera_truth.yaml", CameraTruthYaml(scenario));
  if (scenario.survey) WriteFile(dir / "survey.csv", SurveyCsv(scenario));
  WriteFile(dir / "world.json", WorldJson(scenario, result));
}

RunResult RunToFolder(const Scenario& scenario, const std::string& out, RunOptions options) {
  OutputFolder folder(out);
  options.frames_folder = (fs::path(folder.staging()) / "frames").string();
  RunResult result = RunScenario(scenario, options);
  WriteRunFiles(scenario, result, folder.staging());
  folder.Commit();
  return result;
}

}  // namespace omnisim::runner
