// Shared by the runner tests: the test-only perfect estimator, scenario snippets, a reader for
// metrics.json, small file helpers.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "omnisim/runner/registry.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/sim/simulation.h"

namespace omnisim::runner::testing {

std::string SourceDir();
std::string ReadFile(const std::string& path);
// A fresh, empty folder under the test temp folder.
std::string TempFolder(const std::string& name);

// Loads scenario text as if it were the file <temp>/NAME.yaml (cameras resolve via the data
// root, the source tree).
Scenario LoadText(const std::string& text, const std::string& name = "test",
                  const Registry& registry = Registry::Default());

// The truth the test-only estimator reads: every robot's true pose after every physics step,
// recorded through RunOptions::on_step. Only tests do this; the library never passes truth to
// a stage.
class TruthLog {
 public:
  // Must be called with the loaded scenario before the run (names and start poses).
  void Reset(const Scenario& scenario);
  void Record(const sim::SimState& state);
  // True pose of `robot` at time t (the step nearest to t; the start pose before step 1).
  sim::Pose2 At(const std::string& robot, double t) const;

 private:
  std::vector<std::string> names_;
  std::vector<sim::Pose2> start_;
  double dt_ = 0.001;
  std::vector<std::vector<sim::Pose2>> poses_;  // [step - 1][robot]
};

// The built-ins plus localization "perfect", reading `log`:
//   {type: perfect}                the true pose now (no latency, no noise);
//   {type: perfect, mode: frames}  the true pose at the stamp of the latest perception output
//                                  (so the robot's processing_time delays it), the start pose
//                                  until the first output arrives;
//   {type: perfect, noise_m: S}    adds Gaussian noise of S metres to x and y.
// and localization "recording", the odometry estimator that appends every input it receives,
// serialized, to *recorded.
Registry RegistryWithTestEstimators(std::shared_ptr<TruthLog> log,
                                    std::shared_ptr<std::string> recorded = nullptr);

// The built-ins plus localization "tagged" (test only: no truth): {type: tagged, value: V,
// offset_m: D} believes its robot stands D metres along world x from its known start, says so
// at every update as the scored pose "tagged.pose", and reports the metrics tagged.value = V and
// tagged.updates (its update count).
Registry RegistryWithTagged();

// RunOptions whose on_step feeds `log`.
RunOptions OptionsRecording(std::shared_ptr<TruthLog> log, FrameMode mode = FrameMode::kBlank);

// metrics.json as the runner writes it.
struct MetricsFile {
  std::string scenario;
  long long seed = -1;
  std::string belief;
  std::map<std::string, double> metrics;  // null values are NaN
};
// Parses a JSON object {"scenario": S, "seed": N, "belief": B, "metrics": {NAME: NUMBER|null, ...}};
// fails the current test (ADD_FAILURE) and returns what it got on a syntax error.
MetricsFile ParseMetricsJson(const std::string& text);

// metrics.json without its timing.* lines (wall-clock figures, not deterministic).
std::string WithoutTiming(const std::string& metrics_json);

// A copy of scenarios/NAME.yaml without its `expect:` section (so that a shortened run is not
// judged by the full run's thresholds), written to the temp folder. Returns its path.
std::string ShippedWithoutExpect(const std::string& name);

// A malformed scenario and the error it must raise.
struct BadCase {
  std::string name;  // the file is <temp>/PREFIX_NAME.yaml
  std::string text;
  std::string key;   // InputError::key()
  std::string rule;  // a piece of InputError::rule()
};
// Writes each case's text to its file and expects LoadScenarioFile to throw an InputError that
// names that file, a line > 0, the key and the rule (a failure of the current test otherwise).
void ExpectLoadErrors(const std::string& prefix, const std::vector<BadCase>& cases,
                      const Registry& registry = Registry::Default());

// A 160 x 120 hyperbolic camera file (cameras/default_hyperbolic.yaml scaled down), for fast
// rendered tests. Returns its path.
std::string LowResCameraFile();

}  // namespace omnisim::runner::testing
