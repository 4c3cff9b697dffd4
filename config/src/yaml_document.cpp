#include "omnisim/config/yaml_document.h"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "omnisim/config/yaml_reader.h"
#include "yaml_emit.h"

namespace omnisim::config {

namespace detail {
namespace {

// A quoted ("400") or !!str scalar: a string, which must be written quoted again.
bool IsQuoted(const YAML::Node& node) {
  return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
}

void EmitNode(YAML::Emitter& out, const YAML::Node& node, bool flow) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      if (IsQuoted(node)) {
        out << YAML::DoubleQuoted << node.Scalar();
      } else {
        out << node.Scalar();
      }
      return;
    case YAML::NodeType::Sequence: {
      const bool f = flow || node.Style() == YAML::EmitterStyle::Flow;
      out << (f ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
      for (const YAML::Node& item : node) EmitNode(out, item, f);
      out << YAML::EndSeq;
      return;
    }
    case YAML::NodeType::Map: {
      const bool f = flow || node.Style() == YAML::EmitterStyle::Flow;
      out << (f ? YAML::Flow : YAML::Block) << YAML::BeginMap;
      for (const auto& kv : node) {
        out << YAML::Key;
        EmitNode(out, kv.first, f);
        out << YAML::Value;
        EmitNode(out, kv.second, f);
      }
      out << YAML::EndMap;
      return;
    }
    default:
      out << YAML::Null;
      return;
  }
}

}  // namespace

std::string EmitYaml(const YAML::Node& node) {
  YAML::Emitter out;
  EmitNode(out, node, false);
  return std::string(out.c_str()) + "\n";
}

std::string EmitFlowYaml(const YAML::Node& node) {
  YAML::Emitter out;
  EmitNode(out, node, true);
  return out.c_str();
}

}  // namespace detail

namespace {

bool IsIndex(const std::string& s) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

std::string Joined(const std::vector<std::string>& segments, std::size_t from, std::size_t to) {
  std::string key;
  for (std::size_t i = from; i < to; ++i) key += (i > from ? "." : "") + segments[i];
  return key;
}

std::string Listing(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// One step of a walk: the child of `node` that segments[at...] name, how many segments it took,
// and how to reach it again (a key or an index). Empty `problem` on success.
struct Step {
  YAML::Node child;
  std::size_t taken = 0;
  std::string key;  // mapping key, or "" for a list element
  std::size_t index = 0;
  std::string problem;
};

Step Child(const YAML::Node& node, const std::vector<std::string>& segments, std::size_t at,
           const std::string& where) {
  Step step;
  const std::string here = where.empty() ? "the file" : where;
  if (node.IsMap()) {
    // The shortest key first: `a.b` is the key `a`'s `b` unless `a` is no key here.
    for (std::size_t to = at + 1; to <= segments.size(); ++to) {
      const std::string key = Joined(segments, at, to);
      for (const auto& kv : node) {
        if (kv.first.Scalar() == key) {
          step.child = kv.second;
          step.taken = to - at;
          step.key = key;
          return step;
        }
      }
    }
    std::vector<std::string> keys;
    for (const auto& kv : node) keys.push_back(kv.first.Scalar());
    step.problem = here + " has no key '" + segments[at] + "' (keys: " + Listing(keys) + ")";
    return step;
  }
  if (node.IsSequence()) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node element = node[i];
      if (element.IsMap() && element["name"] && element["name"].IsScalar()) {
        names.push_back(element["name"].Scalar());
        if (element["name"].Scalar() == segments[at]) {
          step.child = element;
          step.taken = 1;
          step.index = i;
          return step;
        }
      }
    }
    if (IsIndex(segments[at]) && std::stoul(segments[at]) < node.size()) {
      step.index = std::stoul(segments[at]);
      step.child = node[step.index];
      step.taken = 1;
      return step;
    }
    step.problem = here + " is a list of " + std::to_string(node.size()) + " with no element named '" +
                   segments[at] + "' (names: " + Listing(names) + "; or an index from 0 to " +
                   std::to_string(node.size() == 0 ? 0 : node.size() - 1) + ")";
    return step;
  }
  step.problem = here + " holds a single value, not a mapping or a list";
  return step;
}

}  // namespace

std::vector<std::string> SplitKeyPath(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : path) {
    if (c == '.') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  return parts;
}

struct YamlDocument::Impl {
  YAML::Node root;
};

YamlDocument::YamlDocument(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YamlDocument::~YamlDocument() = default;

YamlDocument::YamlDocument(const YamlDocument& other)
    : impl_(std::make_unique<Impl>(Impl{YAML::Clone(other.impl_->root)})) {}

YamlDocument& YamlDocument::operator=(const YamlDocument& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(Impl{YAML::Clone(other.impl_->root)});
  return *this;
}

YamlDocument YamlDocument::FromFile(const std::string& path) {
  MapReader::FromFile(path);  // the rules, with their errors; the tree is read again below
  try {
    return YamlDocument(std::make_unique<Impl>(Impl{YAML::LoadFile(path)}));
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "invalid YAML: " + e.msg);
  }
}

PathMatch YamlDocument::Match(const std::vector<std::string>& segments) const {
  PathMatch match;
  YAML::Node node = impl_->root;
  while (match.consumed < segments.size()) {
    const Step step = Child(node, segments, match.consumed, match.matched);
    if (!step.problem.empty()) {
      match.problem = step.problem;
      break;
    }
    if (step.key.empty()) {
      match.matched += "[" + std::to_string(step.index) + "]";
    } else {
      match.matched += (match.matched.empty() ? "" : ".") + step.key;
    }
    match.key = step.key;
    match.consumed += step.taken;
    node.reset(step.child);  // rebinds the handle (operator= would overwrite the node)
  }
  match.scalar = node.IsScalar();
  match.mapping = node.IsMap();
  if (match.scalar) match.value = node.Scalar();
  return match;
}

void YamlDocument::Replace(const std::vector<std::string>& segments, const std::string& yaml) {
  YAML::Node value;
  try {
    value = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("the value '" + yaml + "' is not YAML: " + e.msg);
  }
  YAML::Node node = impl_->root;
  std::size_t at = 0;
  while (at < segments.size()) {
    const Step step = Child(node, segments, at, "");
    if (!step.problem.empty() && node.IsMap()) {
      // A key the mapping lacks: added, with mappings for the rest of the path.
      for (std::size_t i = segments.size(); i-- > at + 1;) {
        YAML::Node wrapped(YAML::NodeType::Map);
        wrapped[segments[i]] = value;
        value.reset(wrapped);
      }
      node[segments[at]] = value;
      return;
    }
    if (!step.problem.empty()) throw std::invalid_argument(step.problem);
    at += step.taken;
    if (at == segments.size()) {
      if (step.key.empty()) {
        node[step.index] = value;
      } else {
        node[step.key] = value;
      }
      return;
    }
    node.reset(step.child);  // rebinds the handle (operator= would overwrite the node)
  }
  throw std::invalid_argument("an empty key path names no value");
}

void YamlDocument::SetTopLevel(const std::string& key, const std::string& yaml) {
  impl_->root[key] = YAML::Load(yaml);
}

namespace {

void Rewrite(YAML::Node node, const std::set<std::string>& keys,
             const std::function<std::optional<std::string>(const std::string&)>& rewrite) {
  if (node.IsMap()) {
    for (auto kv : node) {
      if (kv.second.IsScalar() && keys.count(kv.first.Scalar())) {
        if (const std::optional<std::string> value = rewrite(kv.second.Scalar())) {
          kv.second = YAML::Node(*value);
        }
      } else {
        Rewrite(kv.second, keys, rewrite);
      }
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) Rewrite(node[i], keys, rewrite);
  }
}

}  // namespace

void YamlDocument::RewriteValuesOf(
    const std::set<std::string>& keys,
    const std::function<std::optional<std::string>(const std::string&)>& rewrite) {
  Rewrite(impl_->root, keys, rewrite);
}

std::string YamlDocument::Emit() const { return detail::EmitYaml(impl_->root); }

}  // namespace omnisim::config
