// The Python package omnisim (docs/python.md) and the `type: python` stages, over the
// libraries: nothing here computes what a library already does.
//
//   DefineModule       fills `import omnisim` (the extension module build/python/omnisim*.so,
//                      and the same module built into the omnisim program);
//   AddPythonStages    registers perception, localization and controller `python`:
//                        perception: {type: python, module: my_vision, class: BallFinder,
//                                     params: {...}}
//                      the class is built per run as CLASS(context, params) and called like a
//                      C++ stage (runner/interfaces.h: the same structures, no truth).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

#include <pybind11/pybind11.h>

#include "omnisim/runner/registry.h"

namespace omnisim::python {

// A Python stage raised: what() names the stage (robot, kind, module.class), the simulated
// time of the frame or tick, and the Python traceback. The omnisim program exits 4 with it;
// from Python it is omnisim.StageError.
class StageError : public std::runtime_error {
 public:
  explicit StageError(const std::string& message) : std::runtime_error(message) {}
};

void DefineModule(pybind11::module_& m);

// Adds the `python` stages to `registry`. Their factories need a running interpreter: the
// extension module runs in one; the omnisim program passes `start_interpreter`
// (embedded.h), which each factory calls first.
void AddPythonStages(runner::Registry* registry, std::function<void()> start_interpreter = {});

}  // namespace omnisim::python
