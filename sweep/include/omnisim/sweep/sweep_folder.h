// A sweep's folder (docs/sweeps.md):
//   DIR/sweep.yaml                  the sweep file, as given
//   DIR/jobs.csv                    job, cell, seed and each axis's value, one row per job
//   DIR/jobs.txt                    one command per line: OMNISIM sweep-job DIR/jobs/NNNNN
//   DIR/jobs/NNNNN/scenario.yaml    the job's resolved scenario (`omnisim run` takes it as it is)
//   DIR/jobs/NNNNN/*.yaml           camera files an axis changed, named by the scenario key
//   DIR/jobs/NNNNN/out/             the run's output, written whole or not at all
//   DIR/jobs/NNNNN/stdout.txt, stderr.txt   what the job's last try printed
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omnisim/runner/scenario.h"
#include "omnisim/sweep/sweep_file.h"

namespace omnisim::sweep {

struct SweepFolder {
  std::string dir;                    // absolute
  std::vector<std::string> job_dirs;  // absolute, in job order
  std::size_t resumed = 0;            // jobs whose output was already there
  // The world files the plan read to check every job's scenario (none when it resumed a
  // folder), as a job would read them now: the local engine's forked jobs take their world from
  // here instead of parsing the file again (a third of a short job's time, docs/sweeps.md).
  std::shared_ptr<runner::WorldCache> worlds = std::make_shared<runner::WorldCache>();
};

// "NNNNN": the job folder's name (5 digits, more when needed).
std::string JobName(std::size_t index);

// Writes the sweep's folder `out` (absent or empty), or, when `out` holds the same sweep's
// plan already (a resumed sweep: every job's files byte for byte those this sweep writes),
// keeps it and its finished jobs. Each job's scenario is loaded with runner::LoadScenarioFile
// first, so a value that breaks a scenario rule is an InputError at the sweep file's axis
// before anything is written. `omnisim` is the program jobs.txt names. Throws InputError (bad
// input, a folder holding something else) or runner::OutputWriteError.
SweepFolder PrepareSweepFolder(const SweepFile& sweep, const std::string& out, const std::string& omnisim);

// True when the job's output is complete (its out/metrics.json, written last, is there).
bool JobDone(const std::string& job_dir);

// Writes `text` to `path` by a temporary file in the same folder and a rename: readers see the
// old file or the whole new one. Throws runner::OutputWriteError.
void WriteFileAtomically(const std::string& path, const std::string& text);

// The whole file, or nullopt when it cannot be opened.
std::optional<std::string> ReadWholeFile(const std::string& path);

// `s` as one CSV field (quoted when it holds a comma, a quote or a line break).
std::string CsvField(const std::string& s);
// A word for a POSIX shell: single-quoted when it holds anything but [A-Za-z0-9_./=:-].
std::string ShellWord(const std::string& s);

}  // namespace omnisim::sweep
