// libFuzzer harness: vision::ReadColourThresholds (a colour thresholds file, colours/README.md).
// Corpus: colours/.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "omnisim/config/input_error.h"
#include "omnisim/vision/colour.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static omnisim::fuzz::TempFile file(".yaml");
  try {
    const auto thresholds = omnisim::vision::ReadColourThresholds(file.Write(data, size));
    (void)thresholds;
  } catch (const omnisim::config::InputError&) {
  }
  return 0;
}
