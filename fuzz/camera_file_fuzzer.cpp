// libFuzzer harness: config::LoadCameraFile (a camera file, docs/cameras.md). Corpus: cameras/.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static omnisim::fuzz::TempFile file(".yaml");
  try {
    const omnisim::optics::Camera camera = omnisim::config::LoadCameraFile(file.Write(data, size));
    (void)camera;
  } catch (const omnisim::config::InputError&) {
    // exit 2: bad input, the expected outcome
  }
  return 0;
}
