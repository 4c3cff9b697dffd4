// The omnisim program's file-writing subcommands on bad outputs and bad frames (issue 19's
// rows): an --out that names an existing folder, frames of the wrong size, a missing frame
// after a good one. Each exits 2 naming the path, and nothing is left behind.
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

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

// A black frame of the given size.
std::string Frame(const fs::path& dir, const std::string& name, int width, int height) {
  const std::string path = (dir / name).string();
  EXPECT_TRUE(cv::imwrite(path, cv::Mat(height, width, CV_8UC3, cv::Scalar(0, 0, 0))));
  return path;
}

const std::string kSunArgs = " --camera '" + Source("cameras/sun2004_conical.yaml") + "' --colours '" +
                             Source("colours/sun2004_conical.yaml") + "'";

// sun2004-calibrate on frames of another size than the camera's: exit 2 naming the frame and
// the size (it used to fail inside the perception, exit 4).
TEST(BadOutputs, Sun2004CalibrateOnFramesOfTheWrongSizeNamesTheFrameAndTheSize) {
  const fs::path dir = Fresh("calibrate_wrong_size");
  const std::string frame = Frame(dir, "r.omni_000000.png", 64, 48);
  const auto run = RunOmnisim("sun2004-calibrate '" + dir.string() + "'" + kSunArgs + " --distances 1 --nodes 1");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(frame + ": image: must be the camera's size (320x240), but it is 64x48"), std::string::npos)
      << run.err;
}

// sun2004-view of a good frame and a missing (or wrongly sized) one: exit 2, and nothing is
// written (frame 1's images used to be left in the output folder).
TEST(BadOutputs, Sun2004ViewWritesNothingWhenAFrameIsBad) {
  const fs::path dir = Fresh("view_bad_frame");
  const std::string good = Frame(dir, "good.png", 320, 240);
  const std::string small = Frame(dir, "small.png", 32, 24);
  for (const std::string& second : {(dir / "missing.png").string(), small}) {
    SCOPED_TRACE(second);
    const fs::path out = dir / "view";
    const auto run = RunOmnisim("sun2004-view '" + good + "' '" + second + "'" + kSunArgs + " --out '" + out.string() + "'");
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_NE(run.err.find(second + ": image: "), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out)) << "left behind: " << ::testing::PrintToString(Entries(out));
  }
  // Into a folder that exists: what was there stays, nothing is added.
  const fs::path mine = dir / "mine";
  fs::create_directories(mine);
  Frame(mine, "keep.png", 8, 8);
  EXPECT_EQ(RunOmnisim("sun2004-view '" + good + "' '" + small + "'" + kSunArgs + " --out '" + mine.string() + "'").exit_code, 2);
  EXPECT_EQ(Entries(mine), std::vector<std::string>{"keep.png"});
  // And the good frame alone works.
  const auto ok = RunOmnisim("sun2004-view '" + good + "'" + kSunArgs + " --out '" + (dir / "ok").string() + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "ok" / "good_omni.png"));
}

// A disk that fills up during a run (issue 19's row): a small tmpfs mounted by the test, as
// root. Too small for the run's frames (64k: the run fails while it renders) and for its files
// after the run (620k: the two frames, 596 kB in 4 kB pages, fit; truth.csv, world.json and the
// rest, 52 kB more, do not): exit 5, the message names --out and the OS's reason, and
// nothing is left on the file system, no folder that looks like a run's. Skipped where the
// test cannot mount (not root, no tmpfs in a container).
TEST(BadOutputs, AFullDiskGivesExit5AndLeavesNothing) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a tmpfs";
  for (const char* size : {"64k", "620k"}) {
    const fs::path disk = Fresh(std::string("full_disk_") + size);
    const std::string options = std::string("size=") + size;
    if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      GTEST_SKIP() << "cannot mount a tmpfs at " << disk << ": " << std::strerror(errno);
    }
    const omnisim::testing::CliResult r = RunOmnisim("run '" + Source("scenarios/default.yaml") +
                                                     "' --duration 0.5 --no-progress --out '" +
                                                     (disk / "run").string() + "'");
    const std::vector<std::string> left = Entries(disk);
    ::umount(disk.c_str());
    EXPECT_EQ(r.exit_code, 5) << size << ": " << r.err;
    EXPECT_NE(r.err.find("--out " + (disk / "run").string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_TRUE(left.empty()) << size << ": left " << ::testing::PrintToString(left);
  }
}

}  // namespace
}  // namespace omnisim::cli
