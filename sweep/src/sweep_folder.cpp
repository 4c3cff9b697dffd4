#include "omnisim/sweep/sweep_folder.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "omnisim/config/input_error.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::sweep {
namespace {

namespace fs = std::filesystem;
using config::InputError;

void WritePlain(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) runner::ThrowOutputWriteError(path.string());
}

std::string JobsCsv(const SweepFile& sweep, const std::vector<Job>& jobs) {
  std::string csv = "job,cell,seed";
  for (const Axis& a : sweep.axes) csv += "," + CsvField(a.path);
  csv += "\n";
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    csv += JobName(j) + "," + std::to_string(jobs[j].cell) + "," +
           (jobs[j].seed ? std::to_string(*jobs[j].seed) : std::string());
    for (const std::string& v : jobs[j].values) csv += "," + CsvField(v);
    csv += "\n";
  }
  return csv;
}

std::string JobLabel(const SweepFile& sweep, const Job& job, std::size_t index) {
  std::string label = "job " + JobName(index) + " (";
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    label += sweep.axes[a].path + " = " + (job.values[a].empty() ? std::string("(the base's)") : job.values[a]) + ", ";
  }
  label += job.seed ? "seed " + std::to_string(*job.seed) : std::string("the scenario's seed");
  return label + ")";
}

// Removes a folder it made unless released: nothing half-written is left.
class RemoveUnlessKept {
 public:
  explicit RemoveUnlessKept(fs::path p) : path_(std::move(p)) {}
  ~RemoveUnlessKept() {
    if (path_.empty()) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  void Keep() { path_.clear(); }

 private:
  fs::path path_;
};

}  // namespace

std::optional<std::string> ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string JobName(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%05zu", index);
  return buf;
}

bool JobDone(const std::string& job_dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(job_dir) / "out" / "metrics.json", ec);
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  WritePlain(tmp, text);
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    runner::ThrowOutputWriteError(path);
  }
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string ShellWord(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    std::string("_./=:-+").find(c) != std::string::npos;
    plain = plain && ok;
  }
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

SweepFolder PrepareSweepFolder(const SweepFile& sweep, const std::string& out, const std::string& omnisim) {
  const std::vector<Job> jobs = PlanJobs(sweep);
  std::vector<JobFiles> files;
  files.reserve(jobs.size());
  for (const Job& job : jobs) files.push_back(ResolveJob(sweep, job));
  const std::string jobs_csv = JobsCsv(sweep, jobs);

  std::error_code ec;
  SweepFolder folder;
  folder.dir = fs::absolute(fs::path(out), ec).lexically_normal().string();
  if (!folder.dir.empty() && folder.dir.back() == '/' && folder.dir.size() > 1) folder.dir.pop_back();
  const fs::path dir(folder.dir);
  for (std::size_t j = 0; j < jobs.size(); ++j) folder.job_dirs.push_back((dir / "jobs" / JobName(j)).string());
  std::string jobs_txt;
  for (const std::string& d : folder.job_dirs) jobs_txt += ShellWord(omnisim) + " sweep-job " + ShellWord(d) + "\n";

  const bool exists = fs::exists(dir, ec);
  if (exists && !fs::is_directory(dir, ec)) throw InputError(out, 0, "--out", "is not a folder");
  if (exists && fs::exists(dir / "jobs.txt", ec)) {
    // A resumed sweep: the plan must be this sweep's, file for file.
    const auto differs = [&](const std::string& what) {
      return InputError(out, 0, "--out",
                        "holds another sweep's jobs (" + what +
                            " differs from what this sweep writes); give another --out, or remove the folder");
    };
    if (ReadWholeFile(dir / "jobs.csv") != jobs_csv) throw differs("jobs.csv");
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      const fs::path job(folder.job_dirs[j]);
      if (ReadWholeFile(job / "scenario.yaml") != files[j].scenario) throw differs("jobs/" + JobName(j) + "/scenario.yaml");
      for (const auto& [name, text] : files[j].cameras) {
        if (ReadWholeFile(job / name) != text) throw differs("jobs/" + JobName(j) + "/" + name);
      }
      if (JobDone(folder.job_dirs[j])) ++folder.resumed;
    }
    WriteFileAtomically((dir / "jobs.txt").string(), jobs_txt);
    return folder;
  }
  if (exists && !fs::is_empty(dir, ec)) {
    throw InputError(out, 0, "--out",
                     "is a folder that holds files but no sweep (no jobs.txt); give an absent or empty folder");
  }
  const bool made = !exists;
  if (made && !fs::create_directories(dir, ec)) {
    throw InputError(out, 0, "--out", "cannot create the folder: " + ec.message());
  }
  RemoveUnlessKept remove_made(made ? dir : fs::path());
  const fs::path staging = dir / (".jobs.tmp-" + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  RemoveUnlessKept remove_staging(staging);
  auto worlds = std::make_shared<runner::WorldCache>();  // the jobs share their world file: read once
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const fs::path job = staging / JobName(j);
    fs::create_directories(job, ec);
    if (ec) runner::ThrowOutputWriteError(job.string());
    for (const auto& [name, text] : files[j].cameras) WritePlain(job / name, text);
    WritePlain(job / "scenario.yaml", files[j].scenario);
    try {
      runner::LoadScenarioString(files[j].scenario, (job / "scenario.yaml").string(), runner::ScenarioOverrides{},
                                 worlds.get());
    } catch (const InputError& e) {
      // A key an axis added that the scenario has no place for: the axis names no key.
      for (const Axis& axis : sweep.axes) {
        if (axis.adds && (e.key() == axis.matched || axis.matched.rfind(e.key() + ".", 0) == 0)) {
          throw InputError(sweep.file, axis.line, "axes." + axis.path,
                           "names no key of the scenario " + sweep.scenario + ": " + e.key() + ": " + e.rule());
        }
      }
      const std::string where = fs::path(e.file()).filename().string();
      throw InputError(sweep.file, sweep.axes.empty() ? 0 : sweep.axes.front().line, "axes",
                       JobLabel(sweep, jobs[j], j) + ": the job's " + where + " is refused: " + e.key() +
                           ": " + e.rule());
    }
  }
  fs::rename(staging, dir / "jobs", ec);
  if (ec) runner::ThrowOutputWriteError((dir / "jobs").string());
  remove_staging.Keep();
  const std::optional<std::string> sweep_text = ReadWholeFile(sweep.file);
  WriteFileAtomically((dir / "sweep.yaml").string(), sweep_text.value_or(""));
  WriteFileAtomically((dir / "jobs.csv").string(), jobs_csv);
  WriteFileAtomically((dir / "jobs.txt").string(), jobs_txt);  // last: the plan is complete
  remove_made.Keep();
  folder.worlds = std::move(worlds);
  return folder;
}

}  // namespace omnisim::sweep
