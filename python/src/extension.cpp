// The extension module build/python/omnisim*.so: `import omnisim` (docs/python.md).
#include <pybind11/pybind11.h>

#include "omnisim/pipelines/pipelines.h"
#include "omnisim/python/bindings.h"
#include "omnisim/runner/registry.h"

PYBIND11_MODULE(omnisim, m) {
  // The stages a scenario names: the built-ins, the seed papers' pipelines (as `omnisim run`
  // has them) and `type: python`, which runs in this interpreter.
  omnisim::runner::Registry& registry = omnisim::runner::Registry::Default();
  omnisim::pipelines::AddPipelines(&registry);
  omnisim::python::AddPythonStages(&registry);
  omnisim::python::DefineModule(m);
}
