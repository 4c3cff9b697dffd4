// What the sensor does to the light after the optics: the `sensor:` section of a camera file.
// Every effect is off at 0 (the default), so an ideal camera needs no `sensor:` section.
// The renderer applies them in this order: the shutter (motion blur over the exposure time, and
// the rows' read-out times), exposure, vignetting, blur, noise, 8-bit quantisation, then on the
// 8-bit image the colour-filter array (the mosaic and its demosaicing) and JPEG.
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

// When the rows of an image are exposed (docs/rendering.md, "The shutter"). A frame stamped t:
//   kGlobal      every row is exposed over [t - exposure_s, t];
//   kRolling     row r of h over [t_r - exposure_s, t_r], t_r = t - readout_s (1 - r / (h - 1)):
//                the top row first, the bottom row ends at the stamp (a CMOS rolling shutter);
//   kInterlaced  two fields: the even rows (0, 2, ...) end readout_s before the stamp, the odd
//                rows at it (an interlaced CCD: readout_s is the field period, 0.02 s for PAL).
enum class Shutter { kGlobal, kRolling, kInterlaced };
// "global", "rolling", "interlaced" (the camera file's `shutter:`), and back.
const char* ShutterName(Shutter s);
std::optional<Shutter> ShutterFromName(const std::string& name);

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
  // Motion blur: each row integrates the light over this exposure time (seconds, [0, 1]) before
  // its read-out; 0: an instantaneous exposure at the row's read-out time.
  double exposure_s = 0.0;
  Shutter shutter = Shutter::kGlobal;
  // kRolling: from the top row's read-out to the bottom row's; kInterlaced: from the even
  // field's to the odd field's. Seconds, (0, 1]; must be 0 for kGlobal.
  double readout_s = 0.0;

  // True when the image depends on where the bodies were before the stamp: a rendered frame
  // then needs the bodies' poses over [t - history_s(), t].
  bool temporal() const { return exposure_s > 0.0 || shutter != Shutter::kGlobal; }
  double history_s() const { return exposure_s + readout_s; }

  // Auto-exposure: after each frame the camera meters the mean brightness of its image (linear
  // light, over the pixels that have a ray) and moves its exposure towards ae_target_level (the
  // 8-bit level the mean should have, [1, 254]; 118 is 18 % grey) by ae_speed of the error in
  // stops per frame ((0, 1]), within +-ae_max_ev stops ([0, 10]) of exposure_ev. Brightening is
  // gain: the noise grows with it (noise_sigma x 2^ev above 0); darkening is a shorter exposure.
  // Bloom: light above the sensor's saturation (linear radiance 1) scatters in the lens and
  // the sensor into a halo; `bloom` of the excess ([0, 1]; 0: none) is spread by a Gaussian of
  // bloom_sigma_px ((0, 10] px) and added, so lamps saturate and glow beyond their outline.
  double bloom = 0.0;
  double bloom_sigma_px = 4.0;
  // Veiling glare: the lens's stray light. `glare` of the light above saturation ([0, 0.2];
  // 0: none) is scattered by the lens's surfaces and barrel into a wide, low halo, a normalised
  // Gaussian of glare_sigma_px ([20, 1000] px) across the image, that lifts the dark pixels
  // around and between bright sources in proportion to their light above saturation.
  double glare = 0.0;
  double glare_sigma_px = 120.0;

  bool auto_exposure = false;
  double ae_target_level = 118.0;
  double ae_speed = 0.5;
  double ae_max_ev = 4.0;

  static std::optional<ParamError> Validate(const SensorModel& sensor);
};

}  // namespace omnisim::optics
