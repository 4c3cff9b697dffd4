#include "omnisim/runner/outputs.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "omnisim/config/input_error.h"

namespace omnisim::runner {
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
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// The files a run writes; a folder holding only these is a previous run's output.
const std::set<std::string>& RunFileNames() {
  static const std::set<std::string> names = {"truth.csv", "estimates.csv", "scored.csv", "metrics.json",
                                              "trajectory.png", "shots.csv", "grid.csv", "frames"};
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
                    std::to_string(result.seed) + ",\n  \"metrics\": {";
  bool first = true;
  for (const auto& [key, value] : result.metrics) {
    out += first ? "\n" : ",\n";
    first = false;
    out += "    \"" + key + "\": " + (std::isfinite(value) ? Num("%.9g", value) : "null");
  }
  out += first ? "}\n}\n" : "\n  }\n}\n";
  return out;
}

OutputFolder::OutputFolder(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.empty()) throw config::InputError(dir, 0, "--out", "an empty folder name");
  dir_ = p.string();
  std::error_code ec;
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) {
      throw config::InputError(dir_, 0, "--out", "exists and is not a folder");
    }
    for (const auto& entry : fs::directory_iterator(p, ec)) {
      const std::string name = entry.path().filename().string();
      if (!RunFileNames().count(name)) {
        throw config::InputError(dir_, 0, "--out",
                                 "is neither empty nor a previous run's output (it holds '" +
                                     name + "'): pick another folder or empty it");
      }
    }
  }
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw config::InputError(dir_, 0, "--out", "cannot create its parent folder: " + ec.message());
  static int counter = 0;
  const fs::path staging = parent / ("." + p.filename().string() + ".tmp-" +
                                     std::to_string(::getpid()) + "-" + std::to_string(counter++));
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
  const fs::path p(dir_);
  std::error_code ec;
  if (fs::exists(p, ec)) {
    const fs::path old = fs::path(staging_).string() + ".old";
    fs::rename(p, old);
    fs::rename(staging_, p);
    fs::remove_all(old, ec);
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

void WriteRunFiles(const Scenario& scenario, const RunResult& result, const std::string& folder) {
  const fs::path dir(folder);
  WriteFile(dir / "scored.csv", ScoredCsv(scenario, result));
  WriteFile(dir / "truth.csv", TruthCsv(result));
  WriteFile(dir / "estimates.csv", EstimatesCsv(scenario, result));
  WriteFile(dir / "metrics.json", MetricsJson(result));
  if (scenario.ball.shots) WriteFile(dir / "shots.csv", ShotsCsv(result));
  if (!scenario.grid_metrics.empty()) WriteFile(dir / "grid.csv", GridCsv(result));
  WriteTrajectoryPng(scenario, result, (dir / "trajectory.png").string());
}

}  // namespace omnisim::runner
