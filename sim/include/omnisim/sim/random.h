// Reproducible random numbers for the noise models: the core's (omnisim/core/random.h).
#pragma once

#include "omnisim/core/random.h"

namespace omnisim::sim {

using core::DeriveSeed;
using core::Rng;

}  // namespace omnisim::sim
