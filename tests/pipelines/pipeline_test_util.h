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

// The start of Jiaolong's robot entry as the shipped sun2004 scenarios give it (its name, team
// and body), at the indent of an item of `robots:`; the caller adds its pose, cameras and stages.
inline std::string JiaolongBody() {
  return R"(
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
)";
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
