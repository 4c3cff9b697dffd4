// Basic value types shared by every camera model.
//
// Frames and units (docs/cameras.md): right-handed, metres, radians. A point or direction
// carries its frame in its name (p_sensor, world_T_sensor). Pixel coordinates follow OpenCV:
// (0, 0) is the centre of the top-left pixel, u grows to the right, v grows downwards, so an
// image of W x H pixels covers [-0.5, W - 0.5) x [-0.5, H - 0.5).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "omnisim/core/param_error.h"

namespace omnisim::optics {

using Vec2 = Eigen::Vector2d;  // pixel (u, v)
using Vec3 = Eigen::Vector3d;  // point or direction in the sensor frame, metres

// A ray in the sensor frame: the world is seen along origin + t * direction, t > 0.
struct Ray {
  Vec3 origin;     // metres; the single viewpoint, or the mirror point for non-central models
  Vec3 direction;  // unit length

  Vec3 At(double t) const { return origin + t * direction; }
};

struct ImageSize {
  int width = 0;   // pixels
  int height = 0;  // pixels

  // True when the pixel lies on the sensor: [-0.5, width - 0.5) x [-0.5, height - 0.5).
  bool Contains(const Vec2& px) const {
    return px.x() >= -0.5 && px.x() < width - 0.5 && px.y() >= -0.5 && px.y() < height - 0.5;
  }
};

// A broken parameter rule (omnisim/core/param_error.h): `key` is the camera-file path of the
// offending value ("mirror.a", "lens.b"), `rule` says what the value must satisfy, in words.
using core::ParamError;

// The ideal pinhole that looks at a mirror (or is the perspective camera): a direction
// (X, Y, Z) with Z > 0 leaving the pinhole is imaged at u = cx + fx X / Z, v = cy + fy Y / Z.
struct Pinhole {
  double fx = 0.0;  // pixels
  double fy = 0.0;  // pixels
  double cx = 0.0;  // pixels
  double cy = 0.0;  // pixels

  Vec2 Project(const Vec3& d) const { return {cx + fx * d.x() / d.z(), cy + fy * d.y() / d.z()}; }
  // Direction (not normalised, Z = 1) of the ray leaving the pinhole through pixel px.
  Vec3 Direction(const Vec2& px) const { return {(px.x() - cx) / fx, (px.y() - cy) / fy, 1.0}; }
};

// The largest camera image: each side at most kMaxImageSide pixels and at most kMaxImagePixels
// in all (4096 x 4096). Rendering costs about kRenderBytesPerPixel of memory a pixel, at any
// supersampling (measured: 2.6 GB for 4096 x 4096), so a 16384 x 16384 camera would need some
// 40 GB; the camera grid of `omnisim camera` needs less.
inline constexpr int kMaxImageSide = 8192;
inline constexpr long long kMaxImagePixels = 4096LL * 4096LL;
inline constexpr long long kRenderBytesPerPixel = 160;

// Checks shared by every model; `prefix` is the camera-file section ("pinhole", "image").
std::optional<ParamError> ValidateImage(const ImageSize& image);
std::optional<ParamError> ValidatePinhole(const Pinhole& pinhole);

// Unit vector of v, or nullopt when v is zero or not finite.
std::optional<Vec3> Normalized(const Vec3& v);

}  // namespace omnisim::optics
