// The files of a run (docs/scenarios.md): truth.csv, estimates.csv, metrics.json,
// scored.csv, world.json, shots.csv for a scenario with shots, grid.csv for one with grid
// metrics and optionally frames/, written atomically.
#pragma once

#include <stdexcept>
#include <string>

#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::runner {

// A file of the run's output could not be written: the disk is full, the folder's permissions
// changed, the file system went away. what(): "cannot write PATH: REASON (N bytes free there)".
// Not bad input and not a bug: `omnisim run` exits 5 and leaves nothing that looks complete.
class OutputWriteError : public std::runtime_error {
 public:
  explicit OutputWriteError(const std::string& message) : std::runtime_error(message) {}
};
// Throws OutputWriteError for `path` (`what` names the file: "the frame", ""), with the OS's
// reason when errno holds one and the bytes free on the path's file system.
[[noreturn]] void ThrowOutputWriteError(const std::string& path, const std::string& what = "");

inline constexpr const char* kTruthHeader = "t,entity,x,y,z,roll,pitch,yaw";
inline constexpr const char* kEstimatesHeader = "t,robot,quantity,estimate,truth,error,age";
inline constexpr const char* kScoredHeader =
    "t,robot,name,x,y,yaw,truth_x,truth_y,truth_yaw,position_error,heading_error_deg,z,truth_z";

inline constexpr const char* kShotsHeader = "t,from_x,from_y,aim_y,speed,elevation_deg,on_target,outcome";
inline constexpr const char* kGridHeader = "name,L_mm,Z_mm,count,horizontal_error_mm,vertical_error_mm";

std::string TruthCsv(const RunResult& result);
// The shots taken (run.h: ShotRow), in order; on_target is 0 or 1.
std::string ShotsCsv(const RunResult& result);
// Every cell of every grid metric (run.h: GridCellRow); the errors empty where count is 0.
std::string GridCsv(const RunResult& result);
std::string EstimatesCsv(const Scenario& scenario, const RunResult& result);
// The scored estimates (interfaces.h: ScoredEstimate), in the order they were scored.
std::string ScoredCsv(const Scenario& scenario, const RunResult& result);
// {"scenario": NAME, "seed": N, "metrics": {...}}, names sorted, one per line.
std::string MetricsJson(const RunResult& result);
// camera_truth.yaml: every `truth:` camera's applied errors (written when a camera has one).
std::string CameraTruthYaml(const Scenario& scenario);
// survey.csv: every landmark the stages' map holds, true and surveyed (written with `survey:`).
std::string SurveyCsv(const Scenario& scenario);
// world.json: what the report's map is drawn from (docs/scenarios.md, "Outputs"): the world's
// primitives below 2 m seen from above (each a convex polygon, or a ring for a flat annulus,
// with its colour, kind and top), the goals, corner posts and lights, the entities of truth.csv
// with their kind and each robot's course. Coordinates in m to 0.1 mm: the same bytes for the
// same scenario.
std::string WorldJson(const Scenario& scenario, const RunResult& result);
// (No trajectory.png: `omnisim report` draws the map and the paths from world.json and the CSVs
// with matplotlib; docs/reports.md.)

// An output folder that appears whole or not at all. The constructor checks `dir`: it must be
// absent, an empty folder, or a previous run's output (only the files above, as plain files,
// and frames/ holding only frame files: never a user's file or folder, which the replacement
// would delete). It creates a temporary sibling folder (inside an empty `dir`, which is kept:
// `--out .`); Commit() moves it into place (replacing a previous run's output, of which it
// deletes only the run's files). Without Commit() the destructor removes the temporary folder.
// Throws config::InputError (file = dir) when `dir` cannot be used.
class OutputFolder {
 public:
  explicit OutputFolder(const std::string& dir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& staging() const { return staging_; }  // write here
  const std::string& final_path() const { return dir_; }
  void Commit();

 private:
  std::string dir_;       // as given, for messages
  std::string absolute_;  // where the renames go
  std::string staging_;
  bool into_empty_ = false;  // dir_ exists and is empty: move the files into it
  bool committed_ = false;
};

// Writes truth.csv, estimates.csv, scored.csv, metrics.json, world.json, (when the
// scenario has shots) shots.csv and (when it has grid metrics) grid.csv into `folder`.
void WriteRunFiles(const Scenario& scenario, const RunResult& result, const std::string& folder);

// A run with its files in `out`, as `omnisim run --out` makes it: the folder is checked first
// (OutputFolder), the frames go to its staging folder while the run goes on (`options`'
// frames_folder is set), and the files appear whole after the run or not at all (an exception,
// the run's or the writing's, leaves nothing behind).
RunResult RunToFolder(const Scenario& scenario, const std::string& out, RunOptions options = {});

}  // namespace omnisim::runner
