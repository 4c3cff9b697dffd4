#include "omnisim/optics/sensor.h"

#include <cmath>

namespace omnisim::optics {

std::optional<ParamError> SensorModel::Validate(const SensorModel& s) {
  if (!std::isfinite(s.noise_sigma) || s.noise_sigma < 0.0 || s.noise_sigma > 128.0) {
    return ParamError{"sensor.noise_sigma", "must lie in [0, 128] grey levels"};
  }
  if (!std::isfinite(s.blur_sigma) || s.blur_sigma < 0.0 || s.blur_sigma > 20.0) {
    return ParamError{"sensor.blur_sigma", "must lie in [0, 20] pixels"};
  }
  if (!std::isfinite(s.exposure_ev) || std::abs(s.exposure_ev) > 10.0) {
    return ParamError{"sensor.exposure_ev", "must lie in [-10, 10] stops"};
  }
  if (!std::isfinite(s.vignetting) || s.vignetting < 0.0 || s.vignetting > 1.0) {
    return ParamError{"sensor.vignetting", "must lie in [0, 1]"};
  }
  if (s.jpeg_quality < 0 || s.jpeg_quality > 100) {
    return ParamError{"sensor.jpeg_quality", "must lie in [0, 100] (0: no compression)"};
  }
  if (!std::isfinite(s.exposure_s) || s.exposure_s < 0.0 || s.exposure_s > 1.0) {
    return ParamError{"sensor.exposure_s", "must lie in [0, 1] seconds"};
  }
  if (!std::isfinite(s.readout_s) || s.readout_s < 0.0 || s.readout_s > 1.0) {
    return ParamError{"sensor.readout_s", "must lie in [0, 1] seconds"};
  }
  if (!std::isfinite(s.bloom) || s.bloom < 0.0 || s.bloom > 1.0) {
    return ParamError{"sensor.bloom", "must lie in [0, 1] (the share of the light above saturation spread)"};
  }
  if (!std::isfinite(s.bloom_sigma_px) || s.bloom_sigma_px <= 0.0 || s.bloom_sigma_px > 10.0) {
    return ParamError{"sensor.bloom_sigma_px", "must lie in (0, 10] pixels"};
  }
  if (!std::isfinite(s.glare) || s.glare < 0.0 || s.glare > 0.2) {
    return ParamError{"sensor.glare", "must lie in [0, 0.2] (the share of the light above saturation scattered as veiling glare)"};
  }
  if (!std::isfinite(s.glare_sigma_px) || s.glare_sigma_px < 20.0 || s.glare_sigma_px > 1000.0) {
    return ParamError{"sensor.glare_sigma_px", "must lie in [20, 1000] pixels (a wide halo; narrow ones are the bloom)"};
  }
  if (!std::isfinite(s.ae_target_level) || s.ae_target_level < 1.0 || s.ae_target_level > 254.0) {
    return ParamError{"sensor.ae_target_level", "must lie in [1, 254] (an 8-bit level)"};
  }
  if (!std::isfinite(s.ae_speed) || s.ae_speed <= 0.0 || s.ae_speed > 1.0) {
    return ParamError{"sensor.ae_speed", "must lie in (0, 1] (the share of the error corrected per frame)"};
  }
  if (!std::isfinite(s.ae_max_ev) || s.ae_max_ev < 0.0 || s.ae_max_ev > 10.0) {
    return ParamError{"sensor.ae_max_ev", "must lie in [0, 10] stops"};
  }
  if (s.shutter == Shutter::kGlobal && s.readout_s != 0.0) {
    return ParamError{"sensor.readout_s", "must be 0 with a global shutter (every row is read at once)"};
  }
  if (s.shutter != Shutter::kGlobal && s.readout_s == 0.0) {
    return ParamError{"sensor.readout_s",
                      std::string("must be above 0 when the shutter is ") + ShutterName(s.shutter) +
                          " (the time between the first and the last rows' read-out)"};
  }
  return std::nullopt;
}

const char* ShutterName(Shutter s) {
  switch (s) {
    case Shutter::kGlobal: return "global";
    case Shutter::kRolling: return "rolling";
    case Shutter::kInterlaced: return "interlaced";
  }
  return "global";
}

std::optional<Shutter> ShutterFromName(const std::string& name) {
  for (Shutter s : {Shutter::kGlobal, Shutter::kRolling, Shutter::kInterlaced}) {
    if (name == ShutterName(s)) return s;
  }
  return std::nullopt;
}

const char* BayerPatternName(BayerPattern p) {
  switch (p) {
    case BayerPattern::kNone: return "none";
    case BayerPattern::kRggb: return "rggb";
    case BayerPattern::kBggr: return "bggr";
    case BayerPattern::kGrbg: return "grbg";
    case BayerPattern::kGbrg: return "gbrg";
  }
  return "none";
}

std::optional<BayerPattern> BayerPatternFromName(const std::string& name) {
  for (BayerPattern p : {BayerPattern::kNone, BayerPattern::kRggb, BayerPattern::kBggr, BayerPattern::kGrbg,
                         BayerPattern::kGbrg}) {
    if (name == BayerPatternName(p)) return p;
  }
  return std::nullopt;
}

}  // namespace omnisim::optics
