// omnisim sweep / sweep-job: parameter sweeps over a scenario (docs/sweeps.md).
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <thread>

#include "cli.h"
#include "omnisim/config/input_error.h"
#include "omnisim/sweep/engines.h"
#include "omnisim/sweep/sweep_file.h"
#include "omnisim/sweep/sweep_folder.h"

namespace omnisim::cli {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string file, out, engine = "local", sshloginfile;
  std::size_t jobs = 0;  // 0: the machine's cores
  std::size_t max_array_size = 0;  // slurm: 0 = scontrol show config's MaxArraySize
  int retries = 2;
  bool progress = true;
  bool submit = false;  // slurm: sbatch and wait
};

std::size_t WholeNumber(const std::string& text, const std::string& option, double min, double max) {
  const double x = ParseNumber(text, option);
  if (x != std::floor(x) || x < min || x > max) {
    throw UsageError{option + " must be a whole number in [" + std::to_string(static_cast<long>(min)) + ", " +
                     std::to_string(static_cast<long>(max)) + "], but it is '" + text + "'"};
  }
  return static_cast<std::size_t>(x);
}

SweepArgs ParseSweepArgs(const Args& args) {
  SweepArgs s;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> const std::string& { return OptionValue(args, &i, what); };
    if (a == "--out") {
      s.out = value("a folder");
    } else if (a == "--engine") {
      s.engine = value("local, parallel or slurm");
      if (s.engine != "local" && s.engine != "parallel" && s.engine != "slurm") {
        throw UsageError{"--engine must be local, parallel or slurm, but it is '" + s.engine + "'"};
      }
    } else if (a == "--submit") {
      s.submit = true;
    } else if (a == "--jobs") {
      s.jobs = WholeNumber(value("a number"), "--jobs", 1, 4096);
    } else if (a == "--max-array-size") {
      s.max_array_size = WholeNumber(value("a number"), "--max-array-size", 1, 1e8);
    } else if (a == "--retries") {
      s.retries = static_cast<int>(WholeNumber(value("a number"), "--retries", 0, 100));
    } else if (a == "--sshloginfile") {
      s.sshloginfile = value("a file");
    } else if (a == "--no-progress") {
      s.progress = false;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (s.file.empty()) {
      s.file = a;
    } else {
      throw UsageError{"expected one sweep file, but got '" + s.file + "' and '" + a + "'"};
    }
  }
  if (s.file.empty()) throw UsageError{"expected a sweep file"};
  if (s.out.empty()) throw UsageError{"--out DIR is required: the sweep's folder"};
  if (!s.sshloginfile.empty() && s.engine != "parallel") throw UsageError{"--sshloginfile needs --engine parallel"};
  if (s.submit && s.engine != "slurm") throw UsageError{"--submit needs --engine slurm"};
  if (s.max_array_size > 0 && s.engine != "slurm") throw UsageError{"--max-array-size needs --engine slurm"};
  if (s.jobs == 0) s.jobs = std::max(1u, std::thread::hardware_concurrency());
  return s;
}

std::string ThisProgram() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the omnisim program (/proc/self/exe): " + ec.message());
  return self.string();
}

}  // namespace

int RunSweep(const Args& args) {
  const SweepArgs a = ParseSweepArgs(args);
  const sweep::SweepFile file = sweep::LoadSweepFile(a.file);
  const sweep::SweepFolder folder = sweep::PrepareSweepFolder(file, a.out, ThisProgram());
  std::printf("sweep %s: %zu jobs in %s/jobs (%zu done before), engine %s, %zu at once\n", a.file.c_str(),
              folder.job_dirs.size(), folder.dir.c_str(), folder.resumed, a.engine.c_str(), a.jobs);
  std::fflush(stdout);
  sweep::EngineOptions options;
  options.jobs = a.jobs;
  options.retries = a.retries;
  options.omnisim = ThisProgram();
  options.sshloginfile = a.sshloginfile;
  options.progress = a.progress;
  options.max_array_size = a.max_array_size;
  // A forked job takes its world from the plan's reading of the world file (the same bytes as
  // its own reading: the parallel and Slurm engines' jobs read it themselves).
  options.run_job_in_fork = [worlds = folder.worlds](const std::string& job_dir) {
    return RunWithExitCodes(
        "sweep-job", [&](const Args& job_args) { return RunSweepJob(job_args, worlds.get()); }, {job_dir}, "");
  };
  if (a.engine == "slurm" && !a.submit) {
    const std::vector<sweep::SlurmPart> parts = sweep::WriteSlurmScripts(folder, options);
    if (parts.size() == 1) {
      std::printf("wrote %s (one array task per unfinished job, at most %zu at once): submit it with\n"
                  "  sbatch %s\n",
                  parts[0].script.c_str(), a.jobs, parts[0].script.c_str());
    } else {
      std::printf("wrote %zu array scripts (the cluster's MaxArraySize is %zu; one task per unfinished job, at most "
                  "%zu at once in each): submit them one after the other with\n",
                  parts.size(), sweep::SlurmMaxArraySize(options), a.jobs);
      for (const sweep::SlurmPart& p : parts) std::printf("  sbatch --wait %s\n", p.script.c_str());
    }
    std::printf("or run this command again with --submit to submit and wait; then omnisim merge %s\n",
                folder.dir.c_str());
    return kOk;
  }
  const sweep::EngineResult result = a.engine == "parallel" ? sweep::RunParallelEngine(folder, options)
                                     : a.engine == "slurm"  ? sweep::RunSlurmEngine(folder, options)
                                                            : sweep::RunLocalEngine(folder, options);
  for (const sweep::FailedJob& f : result.failed) {
    std::fprintf(stderr, "omnisim sweep: job %s failed (exit %d) after %d tries; its stderr.txt ends:\n%s",
                 f.job_dir.c_str(), f.exit_code, a.retries + 1,
                 f.stderr_tail.empty() ? "  (empty)\n" : f.stderr_tail.c_str());
  }
  std::printf("sweep %s: %zu of %zu jobs done (%zu before this run), %zu failed, %.1f s\n", folder.dir.c_str(),
              result.done, result.total, result.skipped, result.failed.size(), result.wall_s);
  if (!result.failed.empty()) {
    std::printf("the same command again reruns the %zu failed jobs; omnisim merge %s tabulates the rest\n",
                result.failed.size(), folder.dir.c_str());
    return kNoResult;
  }
  return kOk;
}

int RunSweepJob(const Args& args) { return RunSweepJob(args, nullptr); }

int RunSweepJob(const Args& args, runner::WorldCache* worlds) {
  if (args.size() != 1) throw UsageError{"expected one job folder"};
  const fs::path job(args[0]);
  const fs::path scenario = job / "scenario.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(scenario, ec)) {
    throw config::InputError(scenario.string(), 0, "", "no such job: the folder has no scenario.yaml");
  }
  if (sweep::JobDone(job.string())) {
    std::printf("%s: done already\n", job.string().c_str());
    return kOk;
  }
  // A try killed by a signal leaves its hidden staging folder (runner::OutputFolder) behind.
  for (const auto& entry : fs::directory_iterator(job, ec)) {
    if (entry.path().filename().string().rfind(".out.tmp-", 0) == 0) fs::remove_all(entry.path(), ec);
  }
  std::fflush(stdout);
  std::fflush(stderr);
  for (const auto& [name, fd] : {std::pair<const char*, int>{"stdout.txt", 1}, {"stderr.txt", 2}}) {
    const int f = ::open((job / name).c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (f < 0 || ::dup2(f, fd) < 0) {
      throw config::InputError((job / name).string(), 0, "", "cannot write the job's log");
    }
    ::close(f);
  }
  // The run's own code (2 bad input, 4 internal, 5 output) is the job's; an `expect:` threshold
  // missed is a result like any other.
  const int code = RunRun({scenario.string(), "--out", (job / "out").string(), "--no-progress"}, worlds);
  return code == kExpectMissed ? kOk : code;
}

}  // namespace omnisim::cli
