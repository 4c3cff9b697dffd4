// Inside config: a yaml-cpp node written back as YAML text, with what the parser recorded kept:
// a quoted scalar stays quoted (so "400" stays a string), a flow mapping or list stays flow.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace omnisim::config::detail {

// The node as a YAML document (block style where the file had it), ending in a newline.
std::string EmitYaml(const YAML::Node& node);
// The node on one line, in flow style (`0.6`, `[0, 0, 0.8]`, `{a: 1}`, `"400"`).
std::string EmitFlowYaml(const YAML::Node& node);

}  // namespace omnisim::config::detail
