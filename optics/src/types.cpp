#include "omnisim/optics/types.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace omnisim::optics {

namespace {

// "2.5 GiB", "40 GiB": a byte count for a message.
std::string GiB(long long bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GiB", static_cast<double>(bytes) / (1024.0 * 1024.0 * 1024.0));
  return text;
}

}  // namespace

std::optional<ParamError> ValidateImage(const ImageSize& image) {
  const std::string sides = "must be an integer in [1, " + std::to_string(kMaxImageSide) + "]";
  if (image.width <= 0 || image.width > kMaxImageSide) return ParamError{"image.width", sides};
  if (image.height <= 0 || image.height > kMaxImageSide) return ParamError{"image.height", sides};
  const long long pixels = static_cast<long long>(image.width) * image.height;
  if (pixels > kMaxImagePixels) {
    return ParamError{"image", std::to_string(image.width) + "x" + std::to_string(image.height) + " is " +
                                   std::to_string(pixels) + " pixels, over the limit of " +
                                   std::to_string(kMaxImagePixels) + " (4096x4096): rendering it would need about " +
                                   GiB(pixels * kRenderBytesPerPixel) + " of memory (" +
                                   std::to_string(kRenderBytesPerPixel) + " bytes a pixel), the limit " +
                                   GiB(kMaxImagePixels * kRenderBytesPerPixel)};
  }
  return std::nullopt;
}

std::optional<ParamError> ValidatePinhole(const Pinhole& pinhole) {
  if (!std::isfinite(pinhole.fx) || pinhole.fx <= 0.0) {
    return ParamError{"pinhole.fx", "must be a finite number > 0 (pixels)"};
  }
  if (!std::isfinite(pinhole.fy) || pinhole.fy <= 0.0) {
    return ParamError{"pinhole.fy", "must be a finite number > 0 (pixels)"};
  }
  if (!std::isfinite(pinhole.cx)) return ParamError{"pinhole.cx", "must be a finite number"};
  if (!std::isfinite(pinhole.cy)) return ParamError{"pinhole.cy", "must be a finite number"};
  return std::nullopt;
}

std::optional<Vec3> Normalized(const Vec3& v) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return std::nullopt;
  return v / n;
}

}  // namespace omnisim::optics
