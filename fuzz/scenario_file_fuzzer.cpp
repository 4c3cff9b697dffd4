// libFuzzer harness: runner::LoadScenarioFile with every pipeline's stages registered, as
// `omnisim run` loads a scenario (its world, scene elements, cameras and stage parameters;
// docs/scenarios.md). Loading only: nothing is simulated or rendered. Corpus: scenarios/.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "omnisim/config/input_error.h"
#include "omnisim/pipelines/pipelines.h"
#include "omnisim/runner/registry.h"
#include "omnisim/runner/scenario.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  omnisim::pipelines::AddPipelines(&omnisim::runner::Registry::Default());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static omnisim::fuzz::TempFile file(".yaml");
  try {
    const omnisim::runner::Scenario scenario =
        omnisim::runner::LoadScenarioFile(file.Write(data, size));
    (void)scenario;
  } catch (const omnisim::config::InputError&) {
  }
  return 0;
}
