// Reproducible random numbers for the noise models: the core's (omnisim/core/random.h), with
// its one table of a run's random streams.
#pragma once

#include "omnisim/core/random.h"

namespace omnisim::sim {

using core::DeriveSeed;
using core::Rng;
using core::Stream;
using core::StreamId;

}  // namespace omnisim::sim
