// The engines that run a sweep's jobs (docs/sweeps.md). Every engine runs the same commands, the
// lines of DIR/jobs.txt (`omnisim sweep-job DIR/jobs/NNNNN`), so a job's result depends only on
// its folder, whatever ran it. A job whose output is complete is not run again: the same
// command after a kill reruns only the unfinished and failed jobs.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "omnisim/sweep/sweep_folder.h"

namespace omnisim::sweep {

struct EngineOptions {
  std::size_t jobs = 1;  // jobs at once (local, parallel: -j), at least 1
  int retries = 2;       // tries of a failing job after its first
  std::string omnisim;   // the omnisim program the jobs run
  std::string sshloginfile;  // parallel: --sshloginfile (empty: this machine)
  bool progress = true;      // progress on stderr: a bar on a terminal, plain lines otherwise
  // local: when set, a job runs in a forked copy of this process, calling this with its folder
  // (`omnisim sweep-job` without exec'ing the program again: a fresh omnisim spends ~0.2 s
  // loading and relocating its libraries, more than a short job's own time). Else each job
  // execs `omnisim sweep-job`, as the other engines do.
  std::function<int(const std::string& job_dir)> run_job_in_fork;
};

struct FailedJob {
  std::string job_dir;
  int exit_code = 0;       // the last try's; 128 + N for a job killed by signal N
  std::string stderr_tail;  // the last lines of its stderr.txt
};

struct EngineResult {
  std::size_t total = 0, done = 0, skipped = 0;  // skipped: done before this run
  std::vector<FailedJob> failed;
  double wall_s = 0.0;
};

// A pool of `jobs` processes on this machine.
EngineResult RunLocalEngine(const SweepFolder& folder, const EngineOptions& options);
// GNU parallel over DIR/jobs.txt with --joblog DIR/parallel.joblog --resume-failed and
// --retries, on this machine or the --sshloginfile's hosts (which must see DIR and the program
// at the same paths).
EngineResult RunParallelEngine(const SweepFolder& folder, const EngineOptions& options);

// Slurm: writes DIR/slurm.sh, an `sbatch --array` script with one array task per unfinished
// job (the task's index is the job's number), at most `jobs` at once (`%M`), each task trying
// its job 1 + retries times, its output in DIR/slurm/TASK.out. Returns the script's path.
std::string WriteSlurmScript(const SweepFolder& folder, const EngineOptions& options);
// Submits that script with `sbatch --wait` and waits for every task to end (nothing to run: no
// submission). Throws std::runtime_error when sbatch cannot be run.
EngineResult RunSlurmEngine(const SweepFolder& folder, const EngineOptions& options);

// "0-3,7,9-12": the indices as Slurm's --array list (sorted, runs joined).
std::string ArrayRanges(const std::vector<std::size_t>& indices);

// The last `lines` lines of a file ("" when it cannot be read).
std::string FileTail(const std::string& path, std::size_t lines);

}  // namespace omnisim::sweep
