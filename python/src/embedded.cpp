// The module `omnisim` built into the omnisim program, and the interpreter its Python stages
// run in.
#include "omnisim/python/embedded.h"

#include <memory>

#include <pybind11/embed.h>

#include "omnisim/python/bindings.h"

PYBIND11_EMBEDDED_MODULE(omnisim, m) { omnisim::python::DefineModule(m); }

namespace omnisim::python {
namespace {

// Started by the first Python stage a scenario names; finalized at exit, after every scenario
// (and so every Python object they hold) is gone.
void StartInterpreter() {
  static std::unique_ptr<pybind11::scoped_interpreter> interpreter;
  if (!interpreter && !Py_IsInitialized()) interpreter = std::make_unique<pybind11::scoped_interpreter>();
}

}  // namespace

void AddEmbeddedPythonStages(runner::Registry* registry) { AddPythonStages(registry, &StartInterpreter); }

}  // namespace omnisim::python
