// The omnisim program's side of the Python stages: the module `omnisim` is built into it (so a
// stage's `import omnisim` gets the very types the runner hands it), and an interpreter starts
// the first time a scenario names a `type: python` stage.
#pragma once

#include "omnisim/runner/registry.h"

namespace omnisim::python {

// Registers the `python` stages (bindings.h: AddPythonStages) for a program that is not itself
// running in Python; the interpreter starts when the first one is loaded and ends at exit.
void AddEmbeddedPythonStages(runner::Registry* registry);

}  // namespace omnisim::python
