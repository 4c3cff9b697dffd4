// The seed papers' pipelines as named runner stages (docs/scenarios.md lists them):
//
//   perception "sun2004"     Sun, Cao and Hong (2004): conical-mirror colour blobs in the
//                            cylindrical panorama (pipelines/sun2004.h)
//   localization "sun2004"   its four-case frame-by-frame localization, an EKF over odometry
//                            and landmarks, and the ball tracker
//   perception "gamallo_lights", localization "gamallo_global", "gamallo_mcl"
//                            Gamallo et al.: ceiling lights in an upward fisheye, the merit
//                            function's particle search, and a Monte Carlo filter
//                            (pipelines/gamallo.h)
//   perception "stuttgart_ball", localization "stuttgart", controllers "stuttgart_keeper",
//   "ball_intercept"         RFC Stuttgart: the ball in an omni and a front perspective camera,
//                            the paper's four stereo methods and a ballistic tracker, and the
//                            controllers that act on the ball's estimate (pipelines/stuttgart.h)
//   controller "msl_player"  the MSL match's scripted players (pipelines/msl_match.h)
#pragma once

#include "omnisim/runner/registry.h"

namespace omnisim::pipelines {

// Adds every pipeline's stages to `registry`.
void AddPipelines(runner::Registry* registry);

}  // namespace omnisim::pipelines
