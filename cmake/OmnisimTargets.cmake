# Helpers that give every omnisim target the same warnings and layout.

function(omnisim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(OMNISIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# omnisim_library(NAME SOURCES ... DEPS ...): a module library with public headers in
# include/omnisim/<module>/.
function(omnisim_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(omnisim::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  if(OMNISIM_BUILD_PYTHON)
    # The Python extension module links these libraries into a shared object.
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  omnisim_warnings(${name})
endfunction()

# omnisim_test(NAME SOURCES ... DEPS ...): one GoogleTest executable, every TEST listed by ctest.
function(omnisim_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OMNISIM_BINARY="$<TARGET_FILE:omnisim>")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  omnisim_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
