# The Python package omnisim (docs/python.md): pybind11 bindings over the libraries, and the
# `type: python` stages a scenario may name.
#   bindings     the classes and functions of `import omnisim`, and the stages (a static
#                library, linked by the extension module and by the omnisim program)
#   omnisim_py   the extension module build/python/omnisim.cpython-*.so
#   python_embed the same module built into the omnisim program, with the interpreter it
#                starts for a scenario's Python stages
omnisim_library(python_bindings
  SOURCES src/bindings.cpp src/convert.cpp src/stages.cpp
  DEPS runner pybind11::pybind11
  PRIVATE_DEPS config scene render sim optics)
set_target_properties(python_bindings PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                 VISIBILITY_INLINES_HIDDEN ON)
# GCC 12 flags pybind11's own Eigen caster (pybind11/eigen/matrix.h: `value = Type(rows, cols)`
# for a fixed-size vector, then filled) as maybe-uninitialized: a false positive in a header.
target_compile_options(python_bindings PRIVATE -Wno-maybe-uninitialized)

pybind11_add_module(omnisim_py MODULE NO_EXTRAS src/extension.cpp)
target_link_libraries(omnisim_py PRIVATE python_bindings pipelines)
set_target_properties(omnisim_py PROPERTIES OUTPUT_NAME omnisim
                                            LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
                                            CXX_VISIBILITY_PRESET hidden
                                            VISIBILITY_INLINES_HIDDEN ON)
omnisim_warnings(omnisim_py)

omnisim_library(python_embed
  SOURCES src/embedded.cpp
  DEPS runner
  PRIVATE_DEPS python_bindings pybind11::embed)
set_target_properties(python_embed PROPERTIES CXX_VISIBILITY_PRESET hidden
                                              VISIBILITY_INLINES_HIDDEN ON)
