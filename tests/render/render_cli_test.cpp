// omnisim render: the outputs, --verbose, and bad input (exit 2, nothing written).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.h"

namespace omnisim::render {
namespace {

namespace fs = std::filesystem;
using omnisim::testing::RunOmnisim;

std::string Scene(const std::string& name) {
  return "'" + std::string(OMNISIM_SOURCE_DIR) + "/scenes/" + name + "'";
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("omnisim_render_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RenderCli, WritesTheImageIdsLegendAndDepth) {
  const fs::path dir = FreshDir("outputs");
  const auto r = RunOmnisim("render " + Scene("msl_sun2004.yaml") + " --camera omni --time 0.5" +
                            " --out " + (dir / "omni.png").string() +
                            " --ids " + (dir / "ids.png").string() +
                            " --legend " + (dir / "ids.json").string() +
                            " --depth " + (dir / "depth.tiff").string() + " --verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("GL_RENDERER: llvmpipe"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("GL_VERSION: 4.5"), std::string::npos) << r.out;
  const cv::Mat colour = cv::imread((dir / "omni.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(colour.empty());
  EXPECT_EQ(colour.type(), CV_8UC3);
  EXPECT_EQ(colour.size(), cv::Size(320, 240));
  const cv::Mat ids = cv::imread((dir / "ids.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(ids.empty());
  EXPECT_EQ(ids.type(), CV_16UC1);
  const cv::Mat depth = cv::imread((dir / "depth.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(depth.empty());
  EXPECT_EQ(depth.type(), CV_32FC1);
  const std::string legend = ReadText(dir / "ids.json");
  EXPECT_NE(legend.find("\"ball\""), std::string::npos) << legend;
  EXPECT_NE(legend.find("\"none\": 0"), std::string::npos) << legend;
  // The ball is in view and its pixels are about 1 m away (the scene puts it 1 m ahead).
  int ball = -1;
  for (int id = 1; id < 100; ++id) {
    const std::string key = "\"" + std::to_string(id) + "\": \"ball\"";
    if (legend.find(key) != std::string::npos) ball = id;
  }
  ASSERT_GT(ball, 0);
  const cv::Mat mask = ids == ball;
  EXPECT_GT(cv::countNonZero(mask), 20);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, mask);
  EXPECT_GT(lo, 0.5);
  EXPECT_LT(hi, 1.2);
  // No partial files are left behind.
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

TEST(RenderCli, WritesOpenExrDepth) {
  const fs::path dir = FreshDir("exr");
  const auto r = RunOmnisim("render " + Scene("msl_sun2004.yaml") + " --camera omni --out " +
                            (dir / "a.png").string() + " --depth " + (dir / "d.exr").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "d.exr"));
}

TEST(RenderCli, SameArgumentsGiveTheSameBytes) {
  const fs::path dir = FreshDir("determinism");
  for (const char* name : {"a.png", "b.png"}) {
    const auto r = RunOmnisim("render " + Scene("museum_domus.yaml") + " --camera ceiling --out " +
                              (dir / name).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(ReadText(dir / "a.png"), ReadText(dir / "b.png"));
}

// --daylight and --reflections change the museum's IR image (the window band lights up; the
// lamps' images appear in its glass); without them it is the same bytes as before.
TEST(RenderCli, DaylightAndReflectionsSwitchTheMuseumsWindowEffects) {
  const fs::path dir = FreshDir("daylight");
  const std::string base = "render " + Scene("museum_domus.yaml") + " --camera ceiling_ir --out ";
  for (const auto& [name, flags] : std::vector<std::pair<std::string, std::string>>{
           {"off.png", ""}, {"day.png", " --daylight"}, {"both.png", " --daylight --reflections"}}) {
    const auto r = RunOmnisim(base + (dir / name).string() + flags);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_NE(ReadText(dir / "off.png"), ReadText(dir / "day.png"));
  EXPECT_NE(ReadText(dir / "day.png"), ReadText(dir / "both.png"));
}

TEST(RenderCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = FreshDir("bad");
  const std::string out = " --out " + (dir / "x.png").string();
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"render " + Scene("msl_sun2004.yaml") + " --camera nope" + out, "--camera"},
      {"render " + Scene("msl_sun2004.yaml") + " --camera omni --out " + (dir / "x.jpg").string(),
       ".png"},
      {"render " + Scene("msl_sun2004.yaml") + " --camera omni --out /no/such/folder/x.png",
       "does not exist"},
      {"render " + Scene("msl_sun2004.yaml") + " --camera omni --time -1" + out, "--time"},
      {"render " + Scene("msl_sun2004.yaml") + " --camera omni --depth " +
           (dir / "d.png").string() + out,
       "--depth"},
      {"render " + Scene("msl_sun2004.yaml") + out, "--camera"},
      {"render /no/such/scene.yaml --camera omni" + out, "scene.yaml"},
      {"render " + Scene("msl_sun2004.yaml") + " --camera omni --supersampling 9" + out,
       "--supersampling"},
      // The MSL hall has no windows.
      {"render " + Scene("msl_sun2004.yaml") + " --camera omni --daylight" + out, "--daylight"},
      {"render " + Scene("msl_sun2004.yaml") + " --camera omni --reflections" + out, "--reflections"},
  };
  for (const Case& c : cases) {
    const auto r = RunOmnisim(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace omnisim::render
