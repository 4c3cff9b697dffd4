// MapReader's value semantics behind its opaque node, and PeekTopLevelScalar, the lax read that
// lets a listing show every file, a broken one too.
#include "omnisim/config/yaml_reader.h"

#include <gtest/gtest.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>

#include "omnisim/config/input_error.h"

namespace omnisim::config {
namespace {

namespace fs = std::filesystem;

// Writes `text` to a file of the test's temporary folder and returns its path.
std::string TempYaml(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_yaml_reader_test";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

TEST(MapReader, ACopyKeepsItsOwnRecordOfTheKeysRead) {
  MapReader original = MapReader::FromString("a: 1\nb: 2\n", "copy.yaml");
  MapReader copy = original;
  EXPECT_EQ(copy.Number("a"), 1.0);
  EXPECT_EQ(copy.Number("b"), 2.0);
  EXPECT_NO_THROW(copy.Finish());
  // The original read nothing: its first key is still unknown to it.
  try {
    original.Finish();
    ADD_FAILURE() << "Finish accepted keys nobody read";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "copy.yaml:1: a: unknown key: nothing is read here");
  }
}

// Only regular files of at most kMaxInputFileBytes (issue 19's rows: /dev/zero was read until
// bad_alloc after 31 s, a FIFO without a writer hung).
TEST(MapReader, OnlyARegularFileOfASaneSizeIsRead) {
  const auto rule_of = [](const std::string& path) {
    try {
      MapReader::FromFile(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(rule_of("/dev/zero").find("not a regular file"), std::string::npos) << rule_of("/dev/zero");
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_yaml_reader_test";
  fs::create_directories(dir);
  const std::string fifo = (dir / "a.fifo").string();
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(rule_of(fifo).find("not a regular file"), std::string::npos);  // and does not block
  fs::remove(fifo);
  const std::string big = TempYaml("big.yaml", "a: 1\n# " + std::string(kMaxInputFileBytes, 'x') + "\n");
  EXPECT_NE(rule_of(big).find("over the limit of 16777216 bytes (16 MiB)"), std::string::npos);
  fs::remove(big);
  EXPECT_EQ(MapReader::FromFile(TempYaml("small.yaml", "a: 1\n")).Number("a"), 1.0);
}

// One document per file: an opening `---` (and `...`) is fine, a second document is refused at
// its `---` (it used to be read and ignored).
TEST(MapReader, OneDocumentPerFile) {
  EXPECT_EQ(MapReader::FromString("---\na: 1\n", "one.yaml").Number("a"), 1.0);
  EXPECT_EQ(MapReader::FromString("---\na: 1\n...\n", "one.yaml").Number("a"), 1.0);
  try {
    MapReader::FromString("a: 1\n# a comment\n---\nb: 2\n", "two.yaml");
    ADD_FAILURE() << "a second document was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("a second YAML document starts here"), std::string::npos) << e.what();
  }
}

// A ',' that starts a document (outside [...] or {...}) made yaml-cpp 0.7 report empty
// documents at the same place for ever: omnisim hung (fuzz/camera_file_fuzzer's first
// finding). Now exit 2 at the comma's line.
TEST(MapReader, CommaStartingADocumentIsRefusedNotLooped) {
  for (const auto& [text, line] : std::vector<std::pair<std::string, int>>{
           {",\n", 1}, {"# c\n, z\n", 2}, {"  ,\n", 1}, {"- a\n,\n", 2},
           {"a: 1\n---\n,\n", 3}}) {
    try {
      MapReader::FromString(text, "comma.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << text;
      EXPECT_NE(std::string(e.what()).find("invalid YAML: the ',' here cannot start a value"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(MapReader, NestedReadersOutliveTheReaderTheyCameFrom) {
  std::optional<MapReader> inner;
  {
    MapReader root = MapReader::FromString("outer:\n  x: 5\n", "nested.yaml");
    inner = root.Map("outer");
  }
  EXPECT_EQ(inner->Number("x"), 5.0);
  EXPECT_EQ(inner->file(), "nested.yaml");
  EXPECT_EQ(inner->path(), "outer");
  try {
    inner->Number("y");
    ADD_FAILURE() << "a missing key was read";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "nested.yaml:1: outer.y: missing required key");
  }
}

TEST(PeekTopLevelScalar, ReadsOnlyTopLevelScalars) {
  const std::string path =
      TempYaml("peek.yaml", "description: a short run\nlist: [1, 2]\nmap: {description: x}\n");
  EXPECT_EQ(PeekTopLevelScalar(path, "description"), std::optional<std::string>("a short run"));
  EXPECT_EQ(PeekTopLevelScalar(path, "list"), std::nullopt);
  EXPECT_EQ(PeekTopLevelScalar(path, "map"), std::nullopt);
  EXPECT_EQ(PeekTopLevelScalar(path, "absent"), std::nullopt);
}

TEST(PeekTopLevelScalar, IgnoresWhatMapReaderRejects) {
  // An unknown-key check or a type rule is not its business; a file without a mapping has no
  // top-level keys.
  EXPECT_EQ(PeekTopLevelScalar(TempYaml("list.yaml", "- description\n- b\n"), "description"),
            std::nullopt);
  EXPECT_EQ(PeekTopLevelScalar(TempYaml("number.yaml", "description: 4\n"), "description"),
            std::optional<std::string>("4"));
}

TEST(PeekTopLevelScalar, ThrowsForAFileItCannotReadOrParse) {
  const fs::path missing = fs::path(::testing::TempDir()) / "omnisim_yaml_reader_test_missing";
  EXPECT_THROW(PeekTopLevelScalar(missing.string(), "description"), std::exception);
  EXPECT_THROW(PeekTopLevelScalar(TempYaml("broken.yaml", "description: [1, 2\n"), "description"),
               std::exception);
}

}  // namespace
}  // namespace omnisim::config
