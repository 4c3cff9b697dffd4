// The omnisim program's file-writing subcommands on bad outputs (issue 19's rows): an --out
// that names an existing folder exits 2 naming the path, and nothing is left behind.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace omnisim::cli {
namespace {

namespace fs = std::filesystem;
using omnisim::testing::RunOmnisim;

// A fresh, empty folder of the test's own.
fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_bad_outputs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Every entry under `dir`, for a message.
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(e.path().lexically_relative(dir).string());
  return names;
}

std::string Source(const std::string& relative) { return std::string(OMNISIM_SOURCE_DIR) + "/" + relative; }

const char kScene[] =
    "world: empty\n"
    "props:\n"
    "  - sphere: {name: s, position: [2, 0, 0], radius: 0.5, colour: red}\n"
    "cameras:\n"
    "  - {name: omni, file: CAMERA, pose: {position: [0, 0, 0]}}\n";

// `--out` (or --ids, --legend, --depth) naming an existing folder: exit 2 naming it, before
// any work, and no `*.partial*` file beside it (it used to be exit 4 with the partial file left).
TEST(BadOutputs, AnOutputFileThatIsAnExistingFolderIsRefusedAndNothingIsLeft) {
  struct Row {
    std::string name;
    std::string args;  // OUT stands for the folder
  };
  std::string scene = kScene;
  scene.replace(scene.find("CAMERA"), 6, Source("cameras/sun2004_conical.yaml"));
  const std::string scene_file = omnisim::testing::WriteTempFile("bad_outputs_scene.yaml", scene);
  const fs::path frames = Fresh("frames_for_learn");
  const std::vector<Row> rows = {
      {"camera", "camera '" + Source("cameras/sun2004_conical.yaml") + "' --out OUT"},
      {"render", "render '" + scene_file + "' --camera omni --out OUT"},
      {"render_ids", "render '" + scene_file + "' --camera omni --out DIR/x.png --ids OUT"},
      {"learn_colours", "learn-colours '" + frames.string() + "' --out OUT"},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE(row.name);
    const fs::path dir = Fresh(row.name);
    const fs::path out = dir / (row.name == "learn_colours" ? "taken.yaml" : "taken.png");
    fs::create_directories(out);
    std::string args = row.args;
    args.replace(args.find("OUT"), 3, "'" + out.string() + "'");
    if (const auto at = args.find("DIR"); at != std::string::npos) args.replace(at, 3, dir.string());
    const auto run = RunOmnisim(args);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find(out.string() + ": "), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("is an existing folder"), std::string::npos) << run.err;
    EXPECT_TRUE(fs::is_directory(out));
    EXPECT_EQ(Entries(dir), std::vector<std::string>{out.filename().string()});
  }
}

}  // namespace
}  // namespace omnisim::cli
