// What the sensor does to the light after the optics: the `sensor:` section of a camera file.
// Every effect is off at 0 (the default), so an ideal camera needs no `sensor:` section.
// The renderer applies them in this order: exposure, vignetting, blur, noise, 8-bit quantisation,
// then on the 8-bit image the colour-filter array (the mosaic and its demosaicing) and JPEG.
#pragma once

#include <optional>
#include <string>

#include "omnisim/optics/types.h"

namespace omnisim::optics {

// A colour-filter array's 2x2 pattern, its first row first: RGGB has R at (0, 0), G at (0, 1)
// and (1, 0), B at (1, 1). kNone: every pixel records all three colours (a three-chip camera,
// or the renderer's ideal sensor).
enum class BayerPattern { kNone, kRggb, kBggr, kGrbg, kGbrg };
// "none", "rggb", "bggr", "grbg", "gbrg" (the camera file's `bayer:`), and back.
const char* BayerPatternName(BayerPattern p);
std::optional<BayerPattern> BayerPatternFromName(const std::string& name);

struct SensorModel {
  double noise_sigma = 0.0;  // std. dev. of additive Gaussian noise, 8-bit grey levels
  double blur_sigma = 0.0;   // std. dev. of a Gaussian blur (defocus), pixels
  double exposure_ev = 0.0;  // exposure change in stops: radiance x 2^exposure_ev
  double vignetting = 0.0;   // fall-off: radiance x (1 - vignetting (r / r_corner)^2), in [0, 1]
  bool ir_filter = false;    // an IR-pass filter: only emissive surfaces (lights) are bright
  // Each pixel keeps only its filter's colour of the 8-bit image, and the colour image is
  // interpolated back from that mosaic (bilinear demosaicing, OpenCV's cv::demosaicing), as a
  // single-chip camera's does: colour fringes at edges, a 2-pixel pattern's aliasing.
  BayerPattern bayer = BayerPattern::kNone;
  int jpeg_quality = 0;  // JPEG compression of the delivered image at this quality, [1, 100]; 0: none

  static std::optional<ParamError> Validate(const SensorModel& sensor);
};

}  // namespace omnisim::optics
