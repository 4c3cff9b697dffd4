// libFuzzer harness: scene::LoadWorldFile (a world file, docs/scenes.md). Corpus: worlds/.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "omnisim/config/input_error.h"
#include "omnisim/scene/world_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static omnisim::fuzz::TempFile file(".yaml");
  try {
    const omnisim::scene::World world = omnisim::scene::LoadWorldFile(file.Write(data, size));
    (void)world;
  } catch (const omnisim::config::InputError&) {
  }
  return 0;
}
