// The engines that run a sweep's jobs (docs/sweeps.md). Every engine runs the same commands, the
// lines of DIR/jobs.txt (`omnisim sweep-job DIR/jobs/NNNNN`), so a job's result depends only on
// its folder, whatever ran it. A job whose output is complete is not run again: the same
// command after a kill reruns only the unfinished and failed jobs.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omnisim/sweep/sweep_folder.h"

namespace omnisim::sweep {

struct EngineOptions {
  std::size_t jobs = 1;  // jobs at once (local, parallel: -j), at least 1
  int retries = 2;       // tries of a failing job after its first
  std::string omnisim;   // the omnisim program the jobs run
  std::string sshloginfile;  // parallel: --sshloginfile (empty: this machine)
  // slurm: the cluster's MaxArraySize (--max-array-size); 0: `scontrol show config`'s, else
  // Slurm's default, kSlurmDefaultMaxArraySize.
  std::size_t max_array_size = 0;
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

// Slurm's MaxArraySize when slurm.conf does not set it: array indices 0 to 1000.
inline constexpr std::size_t kSlurmDefaultMaxArraySize = 1001;

// One `sbatch --array` submission: the jobs offset + index for each index (all below the
// cluster's MaxArraySize), and its script.
struct SlurmPart {
  std::size_t offset = 0;            // a multiple of MaxArraySize
  std::vector<std::size_t> indices;  // the array's task indices, sorted
  std::string script;                // DIR/slurm.sh, or DIR/slurm_NNN.sh when split
};

// The unfinished jobs split by MaxArraySize: jobs [k M, (k + 1) M) go to part k as indices
// 0 .. M - 1 (a part with no unfinished job is left out).
std::vector<SlurmPart> SlurmParts(const std::vector<std::size_t>& jobs, std::size_t max_array_size);
// MaxArraySize from the text of `scontrol show config` ("MaxArraySize = 1001"), if it is there.
std::optional<std::size_t> MaxArraySizeOf(const std::string& config);
// `scontrol show config`'s MaxArraySize; none when scontrol is missing, fails or takes 10 s.
std::optional<std::size_t> ScontrolMaxArraySize();
// options.max_array_size, else scontrol's, else kSlurmDefaultMaxArraySize.
std::size_t SlurmMaxArraySize(const EngineOptions& options);

// Slurm: writes the `sbatch --array` scripts of the unfinished jobs, one per part (above):
// DIR/slurm.sh when one array holds them, else DIR/slurm_001.sh, slurm_002.sh, ...; the
// previous run's scripts are removed first. Each task runs job offset + $SLURM_ARRAY_TASK_ID,
// at most `jobs` tasks of an array at once (`%M`), trying its job 1 + retries times, its output
// in DIR/slurm/INDEX.out (split: DIR/slurm/OFFSET+INDEX.out). With nothing left to run, one
// DIR/slurm.sh of array 0 (whose task finds its job done).
std::vector<SlurmPart> WriteSlurmScripts(const SweepFolder& folder, const EngineOptions& options);
// Submits the scripts one after the other with `sbatch --wait`, each waited for, so the %M
// throttle holds for the whole sweep (nothing to run: no submission). Throws
// std::runtime_error when sbatch cannot be run.
EngineResult RunSlurmEngine(const SweepFolder& folder, const EngineOptions& options);

// "0-3,7,9-12": the indices as Slurm's --array list (sorted, runs joined).
std::string ArrayRanges(const std::vector<std::size_t>& indices);

// The last `lines` lines of a file ("" when it cannot be read).
std::string FileTail(const std::string& path, std::size_t lines);

}  // namespace omnisim::sweep
