// The MSL match's scripted players (scenario msl_match; docs/scenarios.md, "A match"):
//
//   controller "msl_player"   role keeper | attacker | defender, the goals it defends and
//                             attacks, its formation place `home`; it acts on its own pose
//                             and ball estimates (any localization that gives both)
#pragma once

#include "omnisim/runner/registry.h"

namespace omnisim::pipelines {

void AddMslMatch(runner::Registry* registry);

}  // namespace omnisim::pipelines
