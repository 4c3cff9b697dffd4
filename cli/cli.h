// The omnisim command line: one function per subcommand, each returning the process exit code.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "omnisim/runner/scenario.h"

namespace omnisim::cli {

// Exit codes shared by every subcommand.
enum ExitCode : int {
  kOk = 0,
  kExpectMissed = 1,  // `omnisim run`: the run completed but missed an `expect:` threshold
  kBadInput = 2,  // a malformed file or argument; the message names the file, key and rule
  kNoResult = 3,  // valid input without an answer, e.g. a point the camera does not see
  kInternalError = 4,  // something broke that no input explains (e.g. no OpenGL context)
  kOutputError = 5,  // the output could not be written (a full disk): nothing looks complete
};

using Args = std::vector<std::string>;  // the arguments after the subcommand's name

int RunProject(const Args& args);
int RunUnproject(const Args& args);
int RunCamera(const Args& args);
int RunCalibrateCheck(const Args& args);  // camera_commands.cpp
int RunRender(const Args& args);
int RunRun(const Args& args);   // run_command.cpp
// The same, with the scenario's world taken from `worlds` when it holds its world file (a
// sweep's forked jobs: the plan read it already); nullptr reads the file.
int RunRun(const Args& args, runner::WorldCache* worlds);
int RunList(const Args& args);
int RunLearnColours(const Args& args);  // learn_command.cpp
int RunSun2004View(const Args& args);   // sun2004_view_command.cpp
int RunSun2004Calibrate(const Args& args);  // sun2004_view_command.cpp
int RunStuttgartCalibrate(const Args& args);  // stuttgart_command.cpp
int RunSweep(const Args& args);     // sweep_command.cpp
int RunSweepJob(const Args& args);  // sweep_command.cpp
int RunSweepJob(const Args& args, runner::WorldCache* worlds);  // as RunRun's `worlds`
int RunMerge(const Args& args);     // merge_command.cpp
int RunReport(const Args& args);    // report_command.cpp
// Runs report/omnisim_report.py (under the data root) with `args` in the Python omnisim was
// configured with ($OMNISIM_PYTHON overrides it; else python3 on PATH), and returns its exit
// code (0, 2, 4 or 5; the script prints its own messages). Throws std::runtime_error when no
// Python or no script is there.
int RunReportScript(const std::vector<std::string>& args);

// Thrown for a malformed command line; main prints it with the subcommand's usage, exit 2.
struct UsageError {
  std::string message;
};

// Parses a whole argument as a finite number; throws UsageError naming `what` otherwise.
double ParseNumber(const std::string& text, const std::string& what);
// The value after the option args[*i] (advancing *i to it); throws UsageError "OPTION needs
// WHAT" when there is none.
const std::string& OptionValue(const Args& args, std::size_t* i, const char* what);
// Refuses, as an InputError at `option`, an output file path that names an existing folder or
// anything else that is not a regular file (a device, a FIFO): omnisim writes beside the path
// and renames onto it, which cannot replace a folder and must never touch one. Call it before
// any work, so that nothing is left behind.
void CheckOutputFile(const std::string& path, const std::string& option);
// Runs the subcommand `command` (`run` with `args`), turning what it throws into the message and
// exit code every subcommand uses (a UsageError with `usage`: 2; an InputError: 2; an
// OutputWriteError: 5; any other exception: 4).
int RunWithExitCodes(const std::string& command, const std::function<int(const Args&)>& run, const Args& args,
                     const char* usage);
// True when the arguments ask for help (-h or --help anywhere).
bool WantsHelp(const Args& args);

}  // namespace omnisim::cli
