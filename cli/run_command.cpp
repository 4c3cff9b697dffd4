// omnisim run / list: scenarios from the command line (docs/scenarios.md).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "cli.h"
#include "omnisim/config/input_error.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::cli {
namespace {

namespace fs = std::filesystem;


struct RunArgs {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  bool progress = true;
};

RunArgs ParseRunArgs(const Args& args) {
  RunArgs r;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> const std::string& { return OptionValue(args, &i, what); };
    if (a == "--out") {
      r.out = value("a folder");
    } else if (a == "--seed") {
      const std::string& text = value("a number");
      const double seed = ParseNumber(text, "--seed");
      if (seed < 0 || seed != std::floor(seed) || seed > 2147483647.0) {
        throw UsageError{"--seed must be a whole number in [0, 2147483647], but it is '" + text + "'"};
      }
      r.seed = static_cast<std::uint64_t>(seed);
    } else if (a == "--duration") {
      r.duration = ParseNumber(value("seconds"), "--duration");
    } else if (a == "--no-progress") {
      r.progress = false;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (r.scenario.empty()) {
      r.scenario = a;
    } else {
      throw UsageError{"expected one scenario, but got '" + r.scenario + "' and '" + a + "'"};
    }
  }
  if (r.scenario.empty()) throw UsageError{"expected a scenario (a file or a name)"};
  return r;
}

// A progress bar on stderr, only when it is a terminal and the run has already taken 2 s.
class Progress {
 public:
  Progress(double duration, bool enabled) : duration_(duration), enabled_(enabled && ::isatty(2)) {}
  void Update(double sim_seconds, double wall_seconds) {
    if (!enabled_ || wall_seconds < 2.0 || wall_seconds - last_ < 0.2) return;
    last_ = wall_seconds;
    shown_ = true;
    const double f = std::min(1.0, sim_seconds / duration_);
    const int filled = static_cast<int>(f * 30.0);
    std::fprintf(stderr, "\r[%.*s%*s] %3.0f%%  t = %.1f / %.1f s  %.2fx real time ", filled,
                 "##############################", 30 - filled, "", 100.0 * f, sim_seconds,
                 duration_, sim_seconds / wall_seconds);
    std::fflush(stderr);
  }
  // Clears the bar (before anything else is printed).
  void Finish() {
    if (shown_) std::fprintf(stderr, "\r%*s\r", 79, "");
    shown_ = false;
    enabled_ = false;
  }
  ~Progress() { Finish(); }

 private:
  double duration_;
  bool enabled_;
  bool shown_ = false;
  double last_ = 0.0;
};

void PrintSummary(const runner::Scenario& scenario, const runner::RunResult& result,
                  const std::string& out) {
  std::printf("scenario %s (seed %llu): %g s simulated in %.2f s (%.2fx real time), %d frames rendered\n",
              scenario.name.c_str(), static_cast<unsigned long long>(scenario.seed), scenario.duration,
              result.wall_seconds, scenario.duration / std::max(result.wall_seconds, 1e-9),
              result.frames_rendered);
  std::printf("\n  %-44s %14s\n", "metric", "value");
  for (const auto& [name, value] : result.metrics) {
    if (name.rfind("robot.", 0) == 0) continue;  // per-robot copies: see metrics.json
    std::printf("  %-44s %14.6g\n", name.c_str(), value);
  }
  if (!result.expectations.empty()) {
    std::printf("\n  %-44s %14s  %s\n", "expect", "value", "result");
    for (const runner::ThresholdResult& t : result.expectations) {
      std::string rule = t.threshold.metric;
      char buf[96];
      if (t.threshold.min) {
        std::snprintf(buf, sizeof buf, " >= %g", *t.threshold.min);
        rule += buf;
      }
      if (t.threshold.max) {
        std::snprintf(buf, sizeof buf, " <= %g", *t.threshold.max);
        rule += buf;
      }
      std::printf("  %-44s %14.6g  %s\n", rule.c_str(), t.value, t.passed ? "ok" : "MISSED");
    }
  }
  std::printf("\nwrote %s: truth.csv, estimates.csv, scored.csv, metrics.json, world.json", out.c_str());
  if (result.frames_written > 0) std::printf(", frames/ (%d images)", result.frames_written);
  std::printf("\n");
}

}  // namespace

int RunRun(const Args& args) { return RunRun(args, nullptr); }

int RunRun(const Args& args, runner::WorldCache* worlds) {
  const RunArgs a = ParseRunArgs(args);
  const std::string file = runner::RequireScenarioFile(a.scenario);
  runner::ScenarioOverrides overrides;
  overrides.seed = a.seed;
  runner::Scenario scenario = runner::LoadScenarioFile(file, overrides, worlds);
  if (a.duration) runner::SetDuration(&scenario, *a.duration, "--duration");
  const std::string out = a.out.empty() ? (fs::path("out") / scenario.name).string() : a.out;

  runner::RunOptions options;
  Progress progress(scenario.duration, a.progress);
  options.progress = [&progress](double sim_s, double wall_s) { progress.Update(sim_s, wall_s); };
  runner::RunResult result;
  try {
    result = runner::RunToFolder(scenario, out, options);
    progress.Finish();
  } catch (const runner::OutputWriteError& e) {
    // The file named is in the staging folder, which RunToFolder has removed.
    throw runner::OutputWriteError("--out " + out + ": " + e.what());
  }
  PrintSummary(scenario, result, out);
  if (!result.passed) {
    for (const runner::ThresholdResult& t : result.expectations) {
      if (!t.passed) {
        std::fprintf(stderr, "omnisim run: %s: expectation missed: %s = %g\n", file.c_str(),
                     t.threshold.metric.c_str(), t.value);
      }
    }
    return kExpectMissed;
  }
  return kOk;
}

int RunList(const Args& args) {
  if (!args.empty()) throw UsageError{"takes no arguments"};
  const std::vector<runner::ScenarioListing> list = runner::ListScenarios();
  std::size_t width = 8;
  for (const auto& s : list) width = std::max(width, s.name.size());
  for (const auto& s : list) {
    std::printf("%-*s  %s\n", static_cast<int>(width), s.name.c_str(), s.description.c_str());
  }
  return kOk;
}

}  // namespace omnisim::cli
