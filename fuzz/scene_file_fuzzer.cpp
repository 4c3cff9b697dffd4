// libFuzzer harness: scene::LoadSceneFile (a scene file with its world and camera files,
// docs/scenes.md). Relative names fall back to the data root, so the shipped worlds and
// cameras resolve from the temporary file. Corpus: scenes/.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "omnisim/config/input_error.h"
#include "omnisim/scene/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static omnisim::fuzz::TempFile file(".yaml");
  try {
    const omnisim::scene::Scene scene = omnisim::scene::LoadSceneFile(file.Write(data, size));
    (void)scene;
  } catch (const omnisim::config::InputError&) {
  }
  return 0;
}
