#include "omnisim/vision/panorama.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "camera_util.h"

namespace omnisim::vision {
namespace {

constexpr int kRowSamples = 8;  // radius table entries per row (kElevation)

using internal::PinholeOf;

// Elevation (rad) of the ray seen at radius s (px) along +u, if any.
std::optional<double> ElevationAt(const optics::Camera& camera, const optics::Pinhole& pinhole,
                                  double s) {
  const auto ray = camera.Unproject(optics::Vec2(pinhole.cx + s, pinhole.cy));
  if (!ray) return std::nullopt;
  const optics::Vec3& d = ray->direction;
  return std::atan2(d.z(), std::hypot(d.x(), d.y()));
}

void CheckRing(double inner, double outer, PanoramaSize size) {
  if (!(inner >= 0.0) || !(outer > inner) || !std::isfinite(outer)) {
    throw std::invalid_argument("CylindricalProjection: needs 0 <= inner_radius < outer_radius");
  }
  if (size.width < 1 || size.height < 1) {
    throw std::invalid_argument("CylindricalProjection: the panorama size must be positive");
  }
}

}  // namespace

PanoramaSize PaperPanoramaSize(cv::Size source) {
  if (source.height == 240) return {360, 104};
  if (source.height == 480) return {360, 210};
  return {360, std::max(1, static_cast<int>(std::lround(104.0 * source.height / 240.0)))};
}

CylindricalProjection CylindricalProjection::FromCircle(const ImageCircle& circle,
                                                        cv::Size source, PanoramaSize size) {
  CheckRing(circle.inner_radius, circle.outer_radius, size);
  if (source.width < 1 || source.height < 1) {
    throw std::invalid_argument("CylindricalProjection: the source size must be positive");
  }
  CylindricalProjection p;
  p.rows_ = Rows::kImageRadius;
  p.size_ = size;
  p.circle_ = circle;
  p.source_ = source;
  p.BuildMaps();
  return p;
}

ImageCircle CylindricalProjection::RingOf(const optics::Camera& camera) {
  const optics::Pinhole* pinhole = PinholeOf(camera);
  if (!pinhole) {
    throw std::invalid_argument("CylindricalProjection: needs a mirror camera (conical, hyperbolic)");
  }
  auto valid = [&](double s) { return ElevationAt(camera, *pinhole, s).has_value(); };
  // Walk out along +u to the first valid radius, then bisect both boundaries.
  const double limit = camera.image().width - 0.5 - pinhole->cx;
  double first = -1.0;
  for (double s = 0.25; s < limit; s += 0.25) {
    if (valid(s)) {
      first = s;
      break;
    }
  }
  if (first < 0.0) throw std::invalid_argument("CylindricalProjection: no ray along +u");
  double lo = first - 0.25, hi = first;  // inner edge in (lo, hi]
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (valid(mid) ? hi : lo) = mid;
  }
  const double inner = hi;
  double last = first;
  while (last + 0.25 < limit && valid(last + 0.25)) last += 0.25;
  lo = last;
  hi = std::min(last + 0.25, limit);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (valid(mid) ? lo : hi) = mid;
  }
  return ImageCircle{pinhole->cx, pinhole->cy, inner, lo};
}

CylindricalProjection CylindricalProjection::FromCamera(const optics::Camera& camera,
                                                        double inner_radius, double outer_radius,
                                                        PanoramaSize size) {
  CheckRing(inner_radius, outer_radius, size);
  const optics::Pinhole* pinhole = PinholeOf(camera);
  if (!pinhole) {
    throw std::invalid_argument("CylindricalProjection: needs a mirror camera (conical, hyperbolic)");
  }
  const auto top = ElevationAt(camera, *pinhole, outer_radius);
  const auto bottom = ElevationAt(camera, *pinhole, inner_radius);
  if (!top || !bottom || !(*top > *bottom)) {
    throw std::invalid_argument(
        "CylindricalProjection: the ring's radii must have rays whose elevation grows outwards");
  }
  CylindricalProjection p;
  p.rows_ = Rows::kElevation;
  p.size_ = size;
  p.circle_ = ImageCircle{pinhole->cx, pinhole->cy, inner_radius, outer_radius};
  p.source_ = cv::Size(camera.image().width, camera.image().height);
  p.pixel_aspect_ = pinhole->fy / pinhole->fx;
  p.elevation_top_ = *top;
  p.elevation_bottom_ = *bottom;
  // Radius of every sampled row coordinate, by bisection on the (monotone) elevation.
  const int samples = size.height * kRowSamples;
  p.row_radius_.resize(static_cast<std::size_t>(samples) + 1);
  for (int k = 0; k <= samples; ++k) {
    const double target = *p.RowElevation(static_cast<double>(k) / kRowSamples);
    double lo = inner_radius, hi = outer_radius;
    for (int i = 0; i < 50; ++i) {
      const double mid = 0.5 * (lo + hi);
      const auto e = ElevationAt(camera, *pinhole, mid);
      (e && *e < target ? lo : hi) = mid;
    }
    p.row_radius_[static_cast<std::size_t>(k)] = 0.5 * (lo + hi);
  }
  p.BuildMaps();
  return p;
}

void CylindricalProjection::BuildMaps() {
  map_x_.create(size_.height, size_.width, CV_32FC1);
  map_y_.create(size_.height, size_.width, CV_32FC1);
  for (int i = 0; i < size_.height; ++i) {
    for (int j = 0; j < size_.width; ++j) {
      const cv::Point2d px = SourcePixel(j + 0.5, i + 0.5);
      map_x_.at<float>(i, j) = static_cast<float>(px.x);
      map_y_.at<float>(i, j) = static_cast<float>(px.y);
    }
  }
  cv::convertMaps(map_x_, map_y_, fixed_map_xy_, fixed_map_frac_, CV_16SC2);
}

void CylindricalProjection::Apply(const cv::Mat& source, cv::Mat* panorama,
                                  int interpolation) const {
  // Fixed-point maps (1/32 px) for bilinear sampling; the float maps otherwise.
  if (interpolation == cv::INTER_LINEAR) {
    cv::remap(source, *panorama, fixed_map_xy_, fixed_map_frac_, interpolation,
              cv::BORDER_CONSTANT, cv::Scalar());
  } else {
    cv::remap(source, *panorama, map_x_, map_y_, interpolation, cv::BORDER_CONSTANT,
              cv::Scalar());
  }
}

double CylindricalProjection::ColumnAzimuth(double column) const {
  return -core::kPi + column * (2.0 * core::kPi / size_.width);
}

double CylindricalProjection::AzimuthColumn(double azimuth) const {
  double c = (azimuth + core::kPi) * size_.width / (2.0 * core::kPi);
  c = std::fmod(c, static_cast<double>(size_.width));
  if (c < 0.0) c += size_.width;
  return c;
}

double CylindricalProjection::RowRadius(double row) const {
  if (rows_ == Rows::kImageRadius) {
    return circle_.outer_radius -
           row * (circle_.outer_radius - circle_.inner_radius) / size_.height;
  }
  const double k = std::clamp(row * kRowSamples, 0.0, static_cast<double>(row_radius_.size() - 1));
  const auto k0 = static_cast<std::size_t>(std::min(std::floor(k), static_cast<double>(row_radius_.size() - 2)));
  const double f = k - static_cast<double>(k0);
  return (1.0 - f) * row_radius_[k0] + f * row_radius_[k0 + 1];
}

std::optional<double> CylindricalProjection::RowElevation(double row) const {
  if (rows_ == Rows::kImageRadius) return std::nullopt;
  return elevation_top_ - row * (elevation_top_ - elevation_bottom_) / size_.height;
}

cv::Point2d CylindricalProjection::SourcePixel(double column, double row) const {
  const double azimuth = ColumnAzimuth(column);
  const double r = RowRadius(row);
  return {circle_.cx + r * std::cos(azimuth), circle_.cy + r * pixel_aspect_ * std::sin(azimuth)};
}

double CylindricalProjection::data_ratio() const {
  return static_cast<double>(size_.width) * size_.height /
         (static_cast<double>(source_.width) * source_.height);
}

}  // namespace omnisim::vision
