// Shared by the pipelines tests: the registry the program uses, paths in the source tree, and
// the shipped scenarios shortened for CI.
#pragma once

#include <string>

#include "omnisim/pipelines/pipelines.h"
#include "omnisim/runner/registry.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::pipelines::testing {

// The built-in stages and every pipeline's, as `omnisim` registers them.
inline runner::Registry FullRegistry() {
  runner::Registry registry = runner::Registry::WithBuiltins();
  AddPipelines(&registry);
  return registry;
}

// A path in the source tree (the data root of the tests).
inline std::string Source(const std::string& path) {
  return std::string(OMNISIM_SOURCE_DIR) + "/" + path;
}

// scenarios/NAME.yaml cut to its first `seconds`, without its `expect:` thresholds (which are
// the full run's); the test states its own.
inline runner::Scenario ShippedShortened(const std::string& name, double seconds) {
  runner::Scenario s = runner::LoadScenarioFile(Source("scenarios/" + name + ".yaml"), FullRegistry());
  runner::SetDuration(&s, seconds, "test");
  s.expect.clear();
  return s;
}

}  // namespace omnisim::pipelines::testing
