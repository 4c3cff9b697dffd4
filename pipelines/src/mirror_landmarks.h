// Sun et al.'s landmark vision (vision::Sun2004Perception: the goals, the corner posts and the
// ball as colour blobs in the cylindrical panorama) for a robot's mirror camera, shared by the
// "sun2004" perception and by "stuttgart_ball" with `landmarks: true` (the goalkeeper's pose from
// the goals and posts instead of dead reckoning).
#pragma once

#include <memory>
#include <string>

#include "omnisim/runner/interfaces.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/perception.h"

namespace omnisim::pipelines::internal {

// The paper's geometry needs the mirror axis on the robot's vertical axis: a camera off the
// axis (more than 1 mm) or tilted (more than 1 degree) throws config::InputError naming `file`
// and `key` (e.g. "perception.camera"), as does a camera model the panorama cannot take.
std::unique_ptr<vision::Sun2004Perception> MakeMirrorLandmarkPerception(
    const std::string& file, const std::string& key, const runner::CameraInfo& camera, double ball_radius,
    const vision::ColourThresholds& colours, const vision::PerceptionOptions& options);

}  // namespace omnisim::pipelines::internal
