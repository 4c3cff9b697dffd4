// YamlDocument: key paths through mappings, named and indexed list elements and dotted keys;
// replacing a value and writing the file back; MapReader::ValueList.
#include "omnisim/config/yaml_document.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"

namespace omnisim::config {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "omnisim_yaml_document";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const char* kText =
    "# a comment\n"
    "name: \"400\"\n"
    "robots:\n"
    "  - name: r1\n"
    "    start: {position: [-2.5, -1.0], yaw_deg: 0}\n"
    "  - {name: r2, team: cyan}\n"
    "expect:\n"
    "  localization.position_error_m.max: {max: 0.5}\n";

TEST(YamlDocument, KeyPathsNameKeysListElementsAndDottedKeys) {
  const YamlDocument doc = YamlDocument::FromFile(Write("a.yaml", kText));
  PathMatch m = doc.Match(SplitKeyPath("robots.r1.start.position.1"));
  EXPECT_EQ(m.consumed, 5u);
  EXPECT_EQ(m.matched, "robots[0].start.position[1]");
  EXPECT_TRUE(m.scalar);
  EXPECT_EQ(m.value, "-1.0");
  m = doc.Match(SplitKeyPath("robots.1.team"));
  EXPECT_EQ(m.matched, "robots[1].team");
  EXPECT_EQ(m.value, "cyan");
  m = doc.Match(SplitKeyPath("expect.localization.position_error_m.max.max"));
  EXPECT_EQ(m.consumed, 5u);
  EXPECT_EQ(m.matched, "expect.localization.position_error_m.max.max");
  EXPECT_EQ(m.value, "0.5");
  m = doc.Match(SplitKeyPath("robots.r3.team"));
  EXPECT_EQ(m.consumed, 1u);
  EXPECT_EQ(m.problem, "robots is a list of 2 with no element named 'r3' (names: r1, r2; or an index from 0 to 1)");
  m = doc.Match(SplitKeyPath("robots.r1.stop"));
  EXPECT_EQ(m.problem, "robots[0] has no key 'stop' (keys: name, start)");
  m = doc.Match(SplitKeyPath("name.x"));
  EXPECT_EQ(m.consumed, 1u);
  EXPECT_TRUE(m.scalar);
  EXPECT_EQ(m.key, "name");
}

TEST(YamlDocument, AReplacedValueIsWrittenBackWithTheRestAsItWas) {
  const YamlDocument doc = YamlDocument::FromFile(Write("b.yaml", kText));
  YamlDocument copy = doc;
  copy.Replace(SplitKeyPath("robots.r1.start.position.1"), "0.7");
  copy.Replace(SplitKeyPath("robots.r2"), "{name: r2, team: magenta}");
  copy.SetTopLevel("seed", "3");
  EXPECT_EQ(copy.Emit(),
            "name: \"400\"\n"
            "robots:\n"
            "  - name: r1\n"
            "    start: {position: [-2.5, 0.7], yaw_deg: 0}\n"
            "  - {name: r2, team: magenta}\n"
            "expect:\n"
            "  localization.position_error_m.max: {max: 0.5}\n"
            "seed: 3\n");
  EXPECT_EQ(doc.Match(SplitKeyPath("robots.r1.start.position.1")).value, "-1.0") << "the copy is deep";
  EXPECT_THROW(copy.Replace(SplitKeyPath("robots.r9"), "1"), std::invalid_argument);
  // What it writes reads back through MapReader.
  MapReader back = MapReader::FromString(copy.Emit(), "back.yaml");
  EXPECT_EQ(back.String("name"), "400");
  EXPECT_EQ(back.Integer("seed"), 3);
}

TEST(YamlDocument, AKeyAMappingLacksIsAddedWithTheRestOfThePath) {
  YamlDocument doc = YamlDocument::FromFile(Write("e.yaml", kText));
  EXPECT_TRUE(doc.Match(SplitKeyPath("robots.r2.sensor.noise_sigma")).mapping);
  doc.Replace(SplitKeyPath("robots.r2.sensor.noise_sigma"), "2.5");
  EXPECT_NE(doc.Emit().find("  - {name: r2, team: cyan, sensor: {noise_sigma: 2.5}}\n"), std::string::npos) << doc.Emit();
  // Not past a single value, nor into a list.
  EXPECT_THROW(doc.Replace(SplitKeyPath("name.x"), "1"), std::invalid_argument);
  EXPECT_THROW(doc.Replace(SplitKeyPath("robots.r3"), "1"), std::invalid_argument);
}

TEST(YamlDocument, FromFileKeepsMapReadersRules) {
  EXPECT_THROW(YamlDocument::FromFile(Write("c.yaml", "a: 1\na: 2\n")), InputError);
  EXPECT_THROW(YamlDocument::FromFile(Write("d.yaml", "a: &x 1\nb: *x\n")), InputError);
}

TEST(MapReader, ValueListGivesEachValueAsYamlText) {
  MapReader r = MapReader::FromString("v: [0.6, \"400\", [0, 0, 0.8], {a: 1}, name]\ne: []\nn: [1, ~]\n", "v.yaml");
  EXPECT_EQ(r.ValueList("v"), (std::vector<std::string>{"0.6", "\"400\"", "[0, 0, 0.8]", "{a: 1}", "name"}));
  EXPECT_THROW(r.ValueList("e"), InputError);
  try {
    r.ValueList("n");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "n[1]");
  }
}

}  // namespace
}  // namespace omnisim::config
