#include "omnisim/config/yaml_reader.h"

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "yaml_emit.h"

namespace omnisim::config {

struct MapReader::Node {
  YAML::Node value;
};

struct MapReader::Source {
  std::string file;
  std::map<std::string, int> key_lines;  // key path -> 1-based line
};

namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

const char* KindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "a scalar";
    default:
      return "an undefined value";
  }
}

// A quoted ("400") or !!str scalar is a string in YAML, never a number or a flag.
bool IsString(const YAML::Node& value) {
  return value.Tag() == "!" || value.Tag() == "tag:yaml.org,2002:str";
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Rejects duplicate keys anywhere in the document (yaml-cpp keeps both silently), and keys
// that are not plain scalars.
void CheckKeys(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        throw InputError(file, LineOf(kv.first), path, "keys must be plain names");
      }
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) {
        throw InputError(file, LineOf(kv.first), Join(path, key),
                         "duplicate key: it is given more than once in this mapping");
      }
      CheckKeys(kv.second, Join(path, key), file);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckKeys(node[i], path + "[" + std::to_string(i) + "]", file);
    }
  }
}

// Refuses YAML anchors (`&name`) and aliases (`*name`) anywhere in a file, before any node is
// built: a few nested aliases ("billion laughs") expand a kilobyte file into billions of values,
// and no omnisim file needs them. Runs over the parser's events, keeping the key path of the
// node at hand so that the error names file, line and key.
class AnchorRefuser : public YAML::EventHandler {
 public:
  AnchorRefuser(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  // yaml-cpp 0.7 never moves past a ',' at the start of a document (outside [...] or {...}):
  // HandleNextDocument then reports an empty document at the same place for ever, and LoadAll
  // would collect them until memory ran out (found by fuzz/camera_file_fuzzer). A document
  // that starts where the one before it started is that loop.
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_ > 0 && mark.pos == last_start_) {
      const std::size_t at = mark.pos >= 0 ? static_cast<std::size_t>(mark.pos) : text_.size();
      const std::string what = at < text_.size() ? std::string(1, text_[at]) : "end of the file";
      throw InputError(file_, mark.line >= 0 ? mark.line + 1 : 0, "",
                       "invalid YAML: the '" + what +
                           "' here cannot start a value (a ',' belongs inside [...] or {...})");
    }
    last_start_ = mark.pos;
    ++documents_;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { Done(""); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw Refuse(mark, "an alias '" + Word(mark, '*') + "'");
  }
  void OnAnchor(const YAML::Mark& mark, const std::string& name) override {
    throw Refuse(mark, "an anchor '&" + name + "'");
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string& value) override {
    Done(value);
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Open(false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Open(true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Level {
    bool map = false;
    bool at_key = true;  // a mapping: the next node is a key
    std::string key;     // a mapping: the key of the value at hand
    std::size_t index = 0;  // a list: the index of the element at hand
  };

  // The key path of the node the next event starts ("" at the top; a key's own path is its
  // mapping's).
  std::string Path() const {
    std::string path;
    for (const Level& level : levels_) {
      if (level.map) {
        if (!level.at_key) path = Join(path, level.key);
      } else {
        path += "[" + std::to_string(level.index) + "]";
      }
    }
    return path;
  }
  void Open(bool map) {
    levels_.push_back(Level{});
    levels_.back().map = map;
  }
  void Close() {
    levels_.pop_back();
    Done("");
  }
  // A node ended: step its parent on to the next key, value or element.
  void Done(const std::string& scalar) {
    if (levels_.empty()) return;
    Level& level = levels_.back();
    if (!level.map) {
      ++level.index;
    } else if (level.at_key) {
      level.key = scalar;
      level.at_key = false;
    } else {
      level.at_key = true;
    }
  }
  // The `*name` or `&name` at the mark, as the file spells it.
  std::string Word(const YAML::Mark& mark, char sigil) const {
    std::size_t at = mark.pos >= 0 ? static_cast<std::size_t>(mark.pos) : text_.size();
    while (at < text_.size() && text_[at] != sigil && text_[at] != '\n') ++at;
    if (at >= text_.size() || text_[at] != sigil) return std::string(1, sigil);
    std::size_t end = at + 1;
    while (end < text_.size() && !std::isspace(static_cast<unsigned char>(text_[end])) &&
           std::strchr(",[]{}", text_[end]) == nullptr) {
      ++end;
    }
    return text_.substr(at, end - at);
  }
  InputError Refuse(const YAML::Mark& mark, const std::string& what) const {
    return InputError(file_, mark.line >= 0 ? mark.line + 1 : 0, Path(),
                      what + " is not allowed: omnisim input files use no YAML anchors (&name) or "
                             "aliases (*name), since nested aliases expand a small file into billions "
                             "of values; write the value out in full");
  }

  const std::string& text_;
  const std::string& file_;
  std::vector<Level> levels_;
  int documents_ = 0;   // documents started so far
  int last_start_ = -1;  // the position of the last document's first token
};

void RefuseAnchorsAndAliases(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  AnchorRefuser refuser(text, file);
  while (parser.HandleNextDocument(refuser)) {
  }
}

}  // namespace

MapReader::MapReader(Node node, std::shared_ptr<Source> source, std::string path, int line)
    : node_(std::make_shared<Node>(std::move(node))),
      source_(std::move(source)),
      path_(std::move(path)),
      line_(line) {
  for (const auto& kv : node_->value) {
    source_->key_lines[PathOf(kv.first.Scalar())] = LineOf(kv.first);
  }
}

MapReader MapReader::FromString(const std::string& text, const std::string& file) {
  YAML::Node root;
  std::vector<YAML::Node> documents;
  try {
    RefuseAnchorsAndAliases(text, file);
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                     "invalid YAML: " + e.msg);
  }
  if (!documents.empty()) root = documents.front();
  if (documents.size() > 1) {
    // Name the `---` that starts the second document (its node's line, else the last `---`
    // before it).
    int line = LineOf(documents[1]);
    std::istringstream lines(text);
    std::string l;
    int at = 0, marker = 0, markers = 0;
    while (std::getline(lines, l)) {
      ++at;
      if (l.rfind("---", 0) != 0) continue;
      ++markers;
      // The first `---` may open the first document; the one that opens the second is the
      // last one at or before the second document's node.
      if (line == 0 || at <= line) marker = at;
    }
    if (marker > 0 && markers > 0) line = marker;
    throw InputError(file, line, "",
                     "a second YAML document starts here: a file holds one document (remove this `---` and "
                     "what follows it, or merge it into the first)");
  }
  if (!root.IsMap()) {
    throw InputError(file, root.IsNull() ? 0 : LineOf(root), "",
                     std::string("the file must hold a mapping of keys, but it holds ") +
                         KindName(root));
  }
  CheckKeys(root, "", file);
  auto source = std::make_shared<Source>();
  source->file = file;
  return MapReader(Node{root}, source, "", 1);
}

MapReader MapReader::FromFile(const std::string& path) {
  // A folder opens like a file on Linux and reads as empty: say what it is.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, 0, "", "cannot open the file: it is a folder");
  }
  // Only a regular file of a sane size: /dev/zero would be read until memory ran out, a FIFO
  // with no writer would block for ever.
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw InputError(path, 0, "", "cannot read it: not a regular file (a device, a FIFO or a socket)");
  }
  if (!ec && std::filesystem::is_regular_file(status)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxInputFileBytes) {
      throw InputError(path, 0, "", "the file is " + std::to_string(size) + " bytes, over the limit of " +
                                        std::to_string(kMaxInputFileBytes) + " bytes (16 MiB) for an input file");
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path, 0, "", std::string("cannot open the file: ") + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read the file");
  return FromString(text.str(), path);
}

std::string MapReader::PathOf(const std::string& key) const { return Join(path_, key); }

const std::string& MapReader::file() const { return source_->file; }

bool MapReader::Has(const std::string& key) const {
  const YAML::Node& node = node_->value;
  return static_cast<bool>(node[key]);
}

InputError MapReader::Error(const std::string& key, const std::string& rule) const {
  return ErrorAtPath(PathOf(key), rule);
}

InputError MapReader::ErrorAtPath(const std::string& path, const std::string& rule) const {
  // The key's own line when it was in the file, else the nearest enclosing section's.
  for (std::string p = path;; ) {
    const auto it = source_->key_lines.find(p);
    if (it != source_->key_lines.end()) return InputError(source_->file, it->second, path, rule);
    const auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p.resize(dot);
  }
  return InputError(source_->file, line_, path, rule);
}

MapReader::Node MapReader::Require(const std::string& key) {
  used_.insert(key);
  const YAML::Node value = node_->value[key];
  // At the line of the section that lacks it (its key's line), like every other error.
  if (!value) throw Error(key, "missing required key");
  return Node{value};
}

MapReader::Node MapReader::Scalar(const std::string& key, const char* what) {
  const YAML::Node value = Require(key).value;
  if (!value.IsScalar()) {
    throw Error(key, std::string("must be ") + what + ", but it is " + KindName(value));
  }
  return Node{value};
}

double MapReader::Number(const std::string& key) {
  const YAML::Node value = Scalar(key, "a number").value;
  if (IsString(value)) {
    throw Error(key, "must be a number, but it is a quoted string '" + value.Scalar() + "'");
  }
  double number = 0.0;
  if (!YAML::convert<double>::decode(value, number)) {
    throw Error(key, "must be a number, but it is '" + value.Scalar() + "'");
  }
  if (!std::isfinite(number)) {
    throw Error(key, "must be a finite number, but it is '" + value.Scalar() + "'");
  }
  return number;
}

int MapReader::Integer(const std::string& key) {
  const YAML::Node value = Scalar(key, "an integer").value;
  if (IsString(value)) {
    throw Error(key, "must be an integer, but it is a quoted string '" + value.Scalar() + "'");
  }
  long long number = 0;
  if (!YAML::convert<long long>::decode(value, number) || number < INT_MIN || number > INT_MAX) {
    throw Error(key, "must be an integer, but it is '" + value.Scalar() + "'");
  }
  return static_cast<int>(number);
}

std::string MapReader::String(const std::string& key) {
  return Scalar(key, "a string").value.Scalar();
}

bool MapReader::Bool(const std::string& key) {
  const YAML::Node value = Scalar(key, "true or false").value;
  if (IsString(value)) {
    throw Error(key, "must be true or false, but it is a quoted string '" + value.Scalar() + "'");
  }
  bool flag = false;
  if (!YAML::convert<bool>::decode(value, flag)) {
    throw Error(key, "must be true or false, but it is '" + value.Scalar() + "'");
  }
  return flag;
}

MapReader MapReader::Map(const std::string& key) {
  const YAML::Node value = Require(key).value;
  if (!value.IsMap()) {
    throw Error(key, std::string("must be a mapping of keys, but it is ") + KindName(value));
  }
  return MapReader(Node{value}, source_, PathOf(key), LineOf(value));
}

std::optional<double> MapReader::OptionalNumber(const std::string& key) {
  used_.insert(key);
  if (!Has(key)) return std::nullopt;
  return Number(key);
}

std::optional<std::string> MapReader::OptionalString(const std::string& key) {
  used_.insert(key);
  if (!Has(key)) return std::nullopt;
  return String(key);
}

std::optional<bool> MapReader::OptionalBool(const std::string& key) {
  used_.insert(key);
  if (!Has(key)) return std::nullopt;
  return Bool(key);
}

std::optional<MapReader> MapReader::OptionalMap(const std::string& key) {
  used_.insert(key);
  if (!Has(key)) return std::nullopt;
  return Map(key);
}

void MapReader::Finish() const {
  const YAML::Node& node = node_->value;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (used_.count(key)) continue;
    std::string known;
    for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
    throw InputError(source_->file, LineOf(kv.first), PathOf(key),
                     "unknown key" + (known.empty() ? std::string(": nothing is read here")
                                                    : " (known keys here: " + known + ")"));
  }
}


// ---------------------------------------------------------------------------------------------
// Lists

namespace {

// The rule a list element breaks when it is not a finite number, or "" when it is one.
std::string NumberProblem(const YAML::Node& value, double* number) {
  if (!value.IsScalar()) return std::string("must be a number, but it is ") + KindName(value);
  if (IsString(value)) return "must be a number, but it is a quoted string '" + value.Scalar() + "'";
  if (!YAML::convert<double>::decode(value, *number)) {
    return "must be a number, but it is '" + value.Scalar() + "'";
  }
  if (!std::isfinite(*number)) return "must be a finite number, but it is '" + value.Scalar() + "'";
  return "";
}

}  // namespace

bool MapReader::IsList(const std::string& key) const {
  const YAML::Node& node = node_->value;
  const YAML::Node value = node[key];
  return value && value.IsSequence();
}

bool MapReader::IsMap(const std::string& key) const {
  const YAML::Node& node = node_->value;
  const YAML::Node value = node[key];
  return value && value.IsMap();
}

std::vector<MapReader> MapReader::MapList(const std::string& key) {
  const YAML::Node value = Require(key).value;
  if (!value.IsSequence()) {
    throw Error(key, std::string("must be a list, but it is ") + KindName(value));
  }
  std::vector<MapReader> elements;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const YAML::Node element = value[i];
    const std::string path = PathOf(key) + "[" + std::to_string(i) + "]";
    if (!element.IsMap()) {
      throw InputError(source_->file, LineOf(element), path,
                       std::string("must be a mapping of keys, but it is ") + KindName(element));
    }
    source_->key_lines[path] = LineOf(element);
    elements.push_back(MapReader(Node{element}, source_, path, LineOf(element)));
  }
  return elements;
}

std::vector<double> MapReader::NumberList(const std::string& key, std::size_t size) {
  return NumberList(key, size, size);
}

namespace {

// The numbers of the list `value` at key path `path` (min_size..max_size of them).
std::vector<double> NumbersOf(const YAML::Node& value, const std::string& file, const std::string& path,
                              int line, std::size_t min_size, std::size_t max_size) {
  const std::string wanted =
      min_size == max_size
          ? "a list of " + std::to_string(min_size) + " numbers"
          : "a list of " + std::to_string(min_size) + " to " + std::to_string(max_size) +
                " numbers";
  if (!value.IsSequence()) {
    throw InputError(file, line, path, "must be " + wanted + ", but it is " + KindName(value));
  }
  if (value.size() < min_size || value.size() > max_size) {
    throw InputError(file, line, path, "must be " + wanted + ", but it has " + std::to_string(value.size()));
  }
  std::vector<double> numbers(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string problem = NumberProblem(value[i], &numbers[i]);
    if (!problem.empty()) {
      throw InputError(file, LineOf(value[i]), path + "[" + std::to_string(i) + "]", problem);
    }
  }
  return numbers;
}

}  // namespace

std::vector<double> MapReader::NumberList(const std::string& key, std::size_t min_size,
                                          std::size_t max_size) {
  const YAML::Node value = Require(key).value;
  return NumbersOf(value, source_->file, PathOf(key), Error(key, "").line(), min_size, max_size);
}

std::vector<std::vector<double>> MapReader::NumberLists(const std::string& key, std::size_t min_size,
                                                        std::size_t max_size) {
  const YAML::Node value = Require(key).value;
  if (!value.IsSequence()) {
    throw Error(key, std::string("must be a list of lists of numbers, but it is ") + KindName(value));
  }
  std::vector<std::vector<double>> lists;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string path = PathOf(key) + "[" + std::to_string(i) + "]";
    source_->key_lines[path] = LineOf(value[i]);
    lists.push_back(NumbersOf(value[i], source_->file, path, LineOf(value[i]), min_size, max_size));
  }
  return lists;
}

std::vector<std::string> MapReader::StringList(const std::string& key) {
  const YAML::Node value = Require(key).value;
  if (!value.IsSequence()) {
    throw Error(key, std::string("must be a list of names, but it is ") + KindName(value));
  }
  std::vector<std::string> strings;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].IsScalar()) {
      throw InputError(source_->file, LineOf(value[i]),
                       PathOf(key) + "[" + std::to_string(i) + "]",
                       std::string("must be a name, but it is ") + KindName(value[i]));
    }
    strings.push_back(value[i].Scalar());
  }
  return strings;
}

std::vector<std::string> MapReader::ValueList(const std::string& key) {
  const YAML::Node value = Require(key).value;
  if (!value.IsSequence()) {
    throw Error(key, std::string("must be a list of values, but it is ") + KindName(value));
  }
  if (value.size() == 0) throw Error(key, "must list at least one value");
  std::vector<std::string> values;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (value[i].IsNull()) {
      throw InputError(source_->file, LineOf(value[i]), PathOf(key) + "[" + std::to_string(i) + "]",
                       "must be a value, but it is nothing (null)");
    }
    values.push_back(detail::EmitFlowYaml(value[i]));
  }
  return values;
}

std::vector<std::string> MapReader::Keys() const {
  std::vector<std::string> keys;
  const YAML::Node& node = node_->value;
  for (const auto& kv : node) keys.push_back(kv.first.Scalar());
  return keys;
}

std::optional<std::string> PeekTopLevelScalar(const std::string& path, const std::string& key) {
  const YAML::Node root = YAML::LoadFile(path);
  if (root.IsMap() && root[key] && root[key].IsScalar()) return root[key].Scalar();
  return std::nullopt;
}

}  // namespace omnisim::config
