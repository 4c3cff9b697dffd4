// libFuzzer harness: Gamallo et al.'s beacon map as a run builds it, a world file read by
// scene::LoadWorldFile and its lights turned into a localization::BeaconMap by
// pipelines::BeaconMapFromWorld (pipelines/world_maps.h; the beacon map has no file of its
// own). Corpus: worlds/ (museum_domus.yaml holds the lights and the light table).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "omnisim/config/input_error.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/scene/world_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static omnisim::fuzz::TempFile file(".yaml");
  try {
    const std::string& path = file.Write(data, size);
    const omnisim::scene::World world = omnisim::scene::LoadWorldFile(path);
    const auto map = omnisim::pipelines::BeaconMapFromWorld(world, path);
    (void)map;
  } catch (const omnisim::config::InputError&) {
  }
  return 0;
}
