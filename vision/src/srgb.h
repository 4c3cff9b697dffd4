// The sRGB transfer curve, shared by the detectors that work in linear light (the renderer
// writes sRGB images from linear radiance).
#pragma once

#include <cmath>

namespace omnisim::vision::internal {

// An sRGB value in [0, 1] -> linear light in [0, 1] (IEC 61966-2-1).
inline double SrgbToLinearValue(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

}  // namespace omnisim::vision::internal
