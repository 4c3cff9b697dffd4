// A YAML input file as an editable tree: for files that are written from other files with a few
// values replaced (a sweep's job scenarios, docs/sweeps.md). Reading stays MapReader's job: a
// document is loaded only after MapReader accepted the file, and what it writes is read back
// through MapReader by whoever uses it. yaml-cpp stays inside config: no yaml-cpp type here.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace omnisim::config {

// Where a key path (`robots.r1.cameras.omni.pose.position.2`) leads in a document. Segments
// are matched in turn: in a mapping, the key of that name (a key with dots in it, such as
// `truth.params`' `mirror.a` or `expect:`'s metric names, takes as many segments as it has
// parts); in a list, the element whose `name:` is the segment, else the element with that
// index (0-based).
struct PathMatch {
  std::size_t consumed = 0;  // segments matched
  std::string matched;       // the matched key path, list elements as [i]: robots[0].cameras[1].file
  std::string key;           // the last mapping key matched ("" at the top or a list element)
  // When consumed == segments.size(): the value there. When fewer: the value where it stopped.
  bool scalar = false;  // that value is a scalar (its text in `value`)
  bool mapping = false;  // that value is a mapping
  std::string value;
  // When consumed < segments.size() and the value there is a mapping or a list: why the next
  // segment names nothing there ("has no key 'x' (keys: a, b)").
  std::string problem;
};

// Splits a key path at its dots ("a.b.2" -> a, b, 2).
std::vector<std::string> SplitKeyPath(const std::string& path);

class YamlDocument {
 public:
  // Reads `path` with MapReader's rules (a mapping, one document, no anchors, no duplicate
  // keys); throws InputError as MapReader::FromFile does.
  static YamlDocument FromFile(const std::string& path);

  // Copies are deep: editing one leaves the other as it was.
  YamlDocument(const YamlDocument& other);
  YamlDocument& operator=(const YamlDocument& other);
  ~YamlDocument();

  PathMatch Match(const std::vector<std::string>& segments) const;
  // Replaces the value that Match(segments) fully matches by `yaml`, one value as YAML text.
  // When the match stops at a mapping, adds the missing key there (and mappings for the rest of
  // the path: `sensor.noise_sigma` on a camera without `sensor:` adds `sensor: {noise_sigma:
  // ...}`). Throws std::invalid_argument when the path stops elsewhere or `yaml` does not parse.
  void Replace(const std::vector<std::string>& segments, const std::string& yaml);
  // Sets the top-level key `key` to `yaml`, adding it (last) when absent.
  void SetTopLevel(const std::string& key, const std::string& yaml);
  // Calls `rewrite(value)` for every string scalar that is the value of a mapping key in `keys`,
  // anywhere in the document, and replaces it by what it returns (nothing: left as it is).
  void RewriteValuesOf(const std::set<std::string>& keys,
                       const std::function<std::optional<std::string>(const std::string&)>& rewrite);
  // The document as YAML text (comments are not kept; quoted scalars and flow style are).
  std::string Emit() const;

 private:
  struct Impl;
  explicit YamlDocument(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnisim::config
