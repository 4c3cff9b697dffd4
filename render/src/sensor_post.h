// The sensor effects that act on the 8-bit image after the GPU passes (optics/sensor.h): the
// colour-filter array (mosaic, then bilinear demosaicing) and JPEG compression. Deterministic:
// the same image and sensor give the same bytes (OpenCV's demosaicing and libjpeg's encoder and
// decoder have no randomness).
#pragma once

#include <opencv2/core.hpp>

#include "omnisim/optics/sensor.h"

namespace omnisim::render {

// True when `sensor` has an effect here (a Bayer pattern or a JPEG quality).
bool HasPostEffects(const optics::SensorModel& sensor);
// Applies them to the CV_8UC3 BGR image in place.
void ApplyPostEffects(const optics::SensorModel& sensor, cv::Mat* bgr);

}  // namespace omnisim::render
