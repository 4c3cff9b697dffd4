// `omnisim merge DIR` (docs/sweeps.md): a sweep's results as two tables.
//   DIR/sweep.csv    one row per job: job, cell, seed, each axis's value, status (ok, or missing
//                    when the job has no output), then every metric any job wrote (sorted; the
//                    value as metrics.json writes it, empty when that job has none)
//   DIR/summary.csv  one row per cell and metric, the seeds pooled: cell, each axis's value,
//                    metric, count, mean, std, ci95_low, ci95_high, min, max
#pragma once

#include <cstddef>
#include <string>

namespace omnisim::sweep {

struct MergeOptions {
  // Leave out the wall-clock metrics (IsWallClockMetric), the only ones that differ between two
  // runs of the same job: the merged files are then the same bytes whoever ran the jobs.
  bool no_wall_clock = false;
};

struct MergeResult {
  std::size_t jobs = 0, with_output = 0, cells = 0, metrics = 0;
};

// Reads DIR/jobs.csv and every DIR/jobs/NNNNN/out/metrics.json and writes the two files (each
// whole or not at all). Throws config::InputError when DIR is no sweep folder or a metrics.json
// is malformed, runner::OutputWriteError when a file cannot be written.
MergeResult MergeSweep(const std::string& dir, const MergeOptions& options);

// `timing.*` and the stages' wall-clock times (`*time_ms*`, `*landmarks_ms*`; docs/scenarios.md,
// Determinism).
bool IsWallClockMetric(const std::string& name);

// The 0.975 quantile of Student's t distribution with `df` >= 1 degrees of freedom: the
// half-width of a 95 % confidence interval of a mean is this times s / sqrt(n), df = n - 1.
double StudentT975(int df);

}  // namespace omnisim::sweep
