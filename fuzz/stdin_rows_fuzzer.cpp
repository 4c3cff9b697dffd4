// libFuzzer harness: the stdin parsers of `omnisim project CAMERA.yaml -` (rows 'X Y Z') and
// `omnisim unproject CAMERA.yaml -` (rows 'U V'), built twice (project_stdin_fuzzer,
// unproject_stdin_fuzzer; OMNISIM_FUZZ_UNPROJECT picks the command). The input's first byte
// picks one of the shipped cameras (cameras/*.yaml), the rest is the subcommand's stdin; the
// command runs as main runs it (cli/camera_commands.cpp), its stdout sent to /dev/null.
// UsageError and InputError are exit 2; any other exception is a finding. Corpus:
// fuzz/corpus/project/, fuzz/corpus/unproject/ (hand-written rows: no stdin file is shipped).
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "../cli/cli.h"
#include "omnisim/config/input_error.h"

namespace {

const std::vector<std::string> kCameras = {
    "default_hyperbolic",     "gamallo_fisheye",       "stuttgart_front",
    "stuttgart_omni",         "stuttgart_omni_centre_off", "sun2004_conical",
    "vertical_stereo_lower",  "vertical_stereo_upper",
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) dup2(null, STDOUT_FILENO);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string camera =
      std::string(OMNISIM_SOURCE_DIR) + "/cameras/" + kCameras[data[0] % kCameras.size()] + ".yaml";
  std::istringstream input(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  std::streambuf* const saved = std::cin.rdbuf(input.rdbuf());
  std::cin.clear();
  try {
#ifdef OMNISIM_FUZZ_UNPROJECT
    omnisim::cli::RunUnproject({camera, "-"});
#else
    omnisim::cli::RunProject({camera, "-"});
#endif
  } catch (const omnisim::cli::UsageError&) {
  } catch (const omnisim::config::InputError&) {
  }
  std::cin.rdbuf(saved);
  std::cin.clear();
  return 0;
}
