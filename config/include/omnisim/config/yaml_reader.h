// Strict reading of YAML input files (camera files, scenes, scenarios).
//
// Every value is read through a MapReader, which knows the file and the key path it is at.
// Reading a key marks it used; Finish() then rejects every key that nobody read, so a typo
// never silently falls back to a default. Wrong types, non-finite numbers, duplicate keys,
// syntax errors and missing files all become an InputError naming file, line, key and rule.
// YAML anchors and aliases are refused outright, before any node is built: nested aliases (a
// "billion laughs") would expand a small file into billions of values.
// yaml-cpp stays inside config: this header names no yaml-cpp type, so its includers neither
// see nor link yaml-cpp.
#pragma once

#include <cstdint>

#include <cstddef>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "omnisim/config/input_error.h"

namespace omnisim::config {

// The largest YAML file MapReader::FromFile reads (bytes): a camera, world, scene or scenario
// file is kilobytes; anything larger is taken for a mistake.
inline constexpr std::uintmax_t kMaxInputFileBytes = 16u * 1024u * 1024u;

class MapReader {
 public:
  // Loads `path` and returns a reader over its top-level mapping.
  static MapReader FromFile(const std::string& path);
  // Parses `text` as if it were the file `file` (used by tests and inline scenes).
  static MapReader FromString(const std::string& text, const std::string& file);

  bool Has(const std::string& key) const;

  // Required values; each throws InputError when absent or of the wrong type.
  double Number(const std::string& key);  // finite floating-point number
  int Integer(const std::string& key);
  std::string String(const std::string& key);
  bool Bool(const std::string& key);
  MapReader Map(const std::string& key);

  // Optional values: nullopt when the key is absent; an InputError when present but wrong.
  std::optional<double> OptionalNumber(const std::string& key);
  std::optional<std::string> OptionalString(const std::string& key);
  std::optional<bool> OptionalBool(const std::string& key);
  std::optional<MapReader> OptionalMap(const std::string& key);

  // Lists (YAML sequences). Element i of list `key` has the key path "key[i]" in errors.
  // True when `key` is present and holds a list.
  bool IsList(const std::string& key) const;
  // True when `key` is present and holds a mapping.
  bool IsMap(const std::string& key) const;
  // A list of mappings (`objects: [{box: {...}}, ...]`); each element must be a mapping.
  std::vector<MapReader> MapList(const std::string& key);
  // A list of exactly `size` finite numbers (`position: [x, y, z]`).
  std::vector<double> NumberList(const std::string& key, std::size_t size);
  // A list of min_size..max_size finite numbers (`position: [x, y]` or `[x, y, z]`).
  std::vector<double> NumberList(const std::string& key, std::size_t min_size,
                                 std::size_t max_size);
  // A list of such lists (`positions: [[x, y], [x, y, z]]`); may be empty. Element i has the
  // key path "key[i]" (and its own line) in errors.
  std::vector<std::vector<double>> NumberLists(const std::string& key, std::size_t min_size,
                                               std::size_t max_size);
  // A list of strings (`bands: [yellow, blue, yellow]`); may be empty.
  std::vector<std::string> StringList(const std::string& key);
  // A list of values of any kind, each as YAML text on one line (`0.6`, `[0, 0, 0.8]`,
  // `{a: 1}`, `"400"` quoted as in the file): values copied into another file as they are (a
  // sweep's axis values). Must not be empty.
  std::vector<std::string> ValueList(const std::string& key);
  // The keys of this mapping, in file order (reading nothing: Finish still checks them).
  std::vector<std::string> Keys() const;

  // Throws an InputError for the first key of this mapping that was never read.
  void Finish() const;

  // An InputError at `key` of this mapping (its line when known), with the given rule.
  InputError Error(const std::string& key, const std::string& rule) const;
  // An InputError at a full key path ("mirror.a"), with the line recorded when it was read.
  InputError ErrorAtPath(const std::string& path, const std::string& rule) const;

  const std::string& file() const;
  const std::string& path() const { return path_; }  // "" at the top level

 private:
  // The yaml-cpp node of this mapping, and what the readers of one file share (its name, the
  // line of every key read so far); both defined in yaml_reader.cpp.
  struct Node;
  struct Source;

  MapReader(Node node, std::shared_ptr<Source> source, std::string path, int line);

  std::string PathOf(const std::string& key) const;
  Node Require(const std::string& key);
  Node Scalar(const std::string& key, const char* what);

  // Copies share the node, as copies of a yaml-cpp node do; each copy has its own used_.
  std::shared_ptr<Node> node_;
  std::shared_ptr<Source> source_;
  std::string path_;
  int line_;
  std::set<std::string> used_;
};

// The scalar at the top-level `key` of the YAML file `path`, read without MapReader's rules (for
// listings that show every file, a broken one too): nullopt when the file holds no mapping or
// `key` is absent or not a scalar. Throws a std::exception with yaml-cpp's message when the file
// cannot be opened or parsed.
std::optional<std::string> PeekTopLevelScalar(const std::string& path, const std::string& key);

}  // namespace omnisim::config
