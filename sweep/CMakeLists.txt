# sweep: parameter sweeps over scenarios (docs/sweeps.md): sweep files, the jobs' folders, the
# engines that run them (a local process pool, GNU parallel) and the merged tables.
omnisim_library(sweep
  SOURCES
    src/engines.cpp
    src/merge.cpp
    src/sweep_file.cpp
    src/sweep_folder.cpp
  DEPS config runner
  PRIVATE_DEPS core scene)
