#include "omnisim/vision/vstereo_calibration.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <stdexcept>
#include <variant>

#include <Eigen/Dense>

#include "omnisim/core/pose2.h"
#include "omnisim/optics/hyperbolic.h"
#include "srgb.h"

namespace omnisim::vision {

namespace {

const optics::HyperbolicCamera& Hyperbolic(const optics::Camera& camera) {
  const auto* h = std::get_if<optics::HyperbolicCamera>(&camera.model());
  if (!h) throw std::invalid_argument("the vertical stereo's calibration is for hyperbolic cameras only");
  return *h;
}

// An 8-bit sRGB value -> linear light, per channel (the renderer mixes a pixel's rays in linear
// light): a table of internal::SrgbToLinearValue, looked up for every sample of the posts' tops.
double LinearOf(std::uint8_t v) {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = internal::SrgbToLinearValue(i / 255.0);
    return t;
  }();
  return table[v];
}

// The image at the sub-pixel position (pixel centres at integers), bilinear, in linear light;
// nullopt outside the image's centres.
std::optional<Eigen::Vector3d> SampleLinear(const cv::Mat& bgr, const Eigen::Vector2d& px) {
  const double fu = std::floor(px.x()), fv = std::floor(px.y());
  const int u = static_cast<int>(fu), v = static_cast<int>(fv);
  if (!(u >= 0 && v >= 0 && u + 1 < bgr.cols && v + 1 < bgr.rows)) return std::nullopt;
  const double a = px.x() - fu, b = px.y() - fv;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const double w[2][2] = {{(1 - a) * (1 - b), a * (1 - b)}, {(1 - a) * b, a * b}};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const cv::Vec3b& c = bgr.at<cv::Vec3b>(v + i, u + j);
      sum += w[i][j] * Eigen::Vector3d(LinearOf(c[0]), LinearOf(c[1]), LinearOf(c[2]));
    }
  }
  return sum;
}

Eigen::Vector3d Direction(double azimuth, double elevation) {
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// values ~ x0 + x1 cos(az) + x2 sin(az) by least squares (3 or more values); nullopt when not finite.
std::optional<Eigen::Vector3d> FitOffsetCosSin(const std::vector<double>& az, const std::vector<double>& values) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(az.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(az.size()));
  for (std::size_t i = 0; i < az.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = 1.0;
    a(r, 1) = std::cos(az[i]);
    a(r, 2) = std::sin(az[i]);
    b(r) = values[i];
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(b);
  if (!x.allFinite()) return std::nullopt;
  return x;
}

}  // namespace

std::optional<core::ParamError> VStereoCalibrationOptions::Validate() const {
  using core::ParamError;
  if (centre_frames < 0 || centre_frames > 1000) return ParamError{"centre_frames", "must be in [0, 1000]"};
  if (azimuth_pairs < 0 || azimuth_pairs > 1000) return ParamError{"azimuth_pairs", "must be in [0, 1000]"};
  if (disc.rays < 16) return ParamError{"disc.rays", "must be at least 16"};
  if (!(disc.inlier_px > 0.0)) return ParamError{"disc.inlier_px", "must be positive"};
  if (!(min_inlier_share > 0.0 && min_inlier_share <= 1.0)) {
    return ParamError{"min_inlier_share", "must lie in (0, 1]"};
  }
  return std::nullopt;
}

optics::Camera WithPrincipalPoint(const optics::Camera& camera, const Eigen::Vector2d& centre) {
  optics::HyperbolicCamera::Params p = Hyperbolic(camera).params();
  p.pinhole.cx = centre.x();
  p.pinhole.cy = centre.y();
  return optics::Camera(optics::HyperbolicCamera(p));
}

double BlindDiscRadiusPx(const optics::Camera& camera) {
  const optics::HyperbolicCamera& h = Hyperbolic(camera);
  const optics::HyperbolicCamera::Params& p = h.params();
  if (!(p.blind_radius > 0.0)) throw std::invalid_argument("the camera has no blind centre to measure");
  // The mirror point at blind_radius: (z + c)^2 / a^2 - r^2 / b^2 = 1, seen from F2 = (0, 0, -2c).
  const double r = p.blind_radius;
  const double z = p.a * std::sqrt(1.0 + r * r / (p.b * p.b)) - h.c();
  return p.pinhole.fy * r / (z + 2.0 * h.c());
}

std::optional<Eigen::Vector2d> MeasureMirrorCentre(const cv::Mat& bgr, const optics::Camera& believed,
                                                   const VStereoCalibrationOptions& options) {
  const optics::HyperbolicCamera::Params& p = Hyperbolic(believed).params();
  const double radius = BlindDiscRadiusPx(believed);
  CentreDiscOptions disc;
  disc.x_scale = p.pinhole.fx / p.pinhole.fy;
  disc.max_radius_px = 1.5 * radius + 2.0;
  disc.fit = options.disc;
  const std::optional<CircleEstimate> e = EstimateCentreDisc(bgr, cv::Point2d(p.pinhole.cx, p.pinhole.cy), disc);
  if (!e || e->inliers < options.min_inlier_share * options.disc.rays ||
      std::abs(e->circle.outer_radius / radius - 1.0) > 0.25) {
    return std::nullopt;
  }
  return Eigen::Vector2d(e->circle.cx, e->circle.cy);
}

MirrorCentreCalibration::MirrorCentreCalibration(const optics::Camera& believed,
                                                 const VStereoCalibrationOptions& options)
    : believed_(believed), camera_(believed), options_(options) {
  const optics::HyperbolicCamera::Params& p = Hyperbolic(believed).params();
  believed_centre_ = centre_ = Eigen::Vector2d(p.pinhole.cx, p.pinhole.cy);
}

bool MirrorCentreCalibration::Add(const cv::Mat& bgr) {
  if (tried_ >= options_.centre_frames) return false;
  ++tried_;
  // Measured about the believed centre every time: the disc is found from there, and a frame's
  // answer does not depend on the frames before it.
  const std::optional<Eigen::Vector2d> c = MeasureMirrorCentre(bgr, believed_, options_);
  if (!c) return false;
  xs_.push_back(c->x());
  ys_.push_back(c->y());
  const Eigen::Vector2d centre(Median(xs_), Median(ys_));
  if (centre == centre_) return false;
  centre_ = centre;
  camera_ = WithPrincipalPoint(believed_, centre_);
  return true;
}

std::optional<AzimuthDifference> PostAzimuthDifference(const VStereoDetections& lower,
                                                       const VStereoDetections& upper) {
  std::vector<double> az, diff;
  for (const VStereoPost& l : lower.posts) {
    if (!l.seen() || !std::isfinite(l.azimuth_rad)) continue;
    const VStereoPost* u = upper.Post(l.colour);
    if (!u || !u->seen() || !std::isfinite(u->azimuth_rad)) continue;
    az.push_back(l.azimuth_rad);
    diff.push_back(core::WrapAngle(u->azimuth_rad - l.azimuth_rad));
  }
  AzimuthDifference d;
  if (az.size() < 2) return std::nullopt;
  if (az.size() == 2) {
    d.offset_rad = std::atan2(std::sin(diff[0]) + std::sin(diff[1]), std::cos(diff[0]) + std::cos(diff[1]));
    return d;
  }
  const std::optional<Eigen::Vector3d> x = FitOffsetCosSin(az, diff);
  if (!x) return std::nullopt;
  d.offset_rad = (*x)(0);
  d.cos_rad = (*x)(1);
  d.sin_rad = (*x)(2);
  return d;
}

Eigen::Vector3d TermMedians::Add(const Eigen::Vector3d& terms) {
  for (int k = 0; k < 3; ++k) seen_[static_cast<std::size_t>(k)].push_back(terms(k));
  return {Median(seen_[0]), Median(seen_[1]), Median(seen_[2])};
}

void RelativeAzimuthCalibration::Add(const VStereoDetections& lower, const VStereoDetections& upper) {
  if (found() >= pairs_) return;
  const std::optional<AzimuthDifference> d = PostAzimuthDifference(lower, upper);
  if (!d) return;
  // The terms are small (degrees): no wrap between them.
  const Eigen::Vector3d m = terms_.Add({d->offset_rad, d->cos_rad, d->sin_rad});
  difference_ = {m(0), m(1), m(2)};
}

VStereoDetections AlignedToLower(VStereoDetections upper, const AzimuthDifference& difference) {
  const auto turn = [&](Eigen::Vector3d& ray, double& azimuth) {
    const double angle = -difference.At(azimuth);
    ray = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) * ray;
    azimuth = core::WrapAngle(azimuth + angle);
  };
  for (VStereoPost& p : upper.posts) {
    if (p.seen()) turn(p.ray, p.azimuth_rad);
  }
  for (VStereoBlob& b : upper.blobs) turn(b.ray, b.azimuth_rad);
  return upper;
}

std::optional<double> MeasurePostTop(const cv::Mat& bgr, const optics::Camera& camera, const VStereoPost& post,
                                     double min_contrast) {
  if (!post.seen() || bgr.type() != CV_8UC3) return std::nullopt;
  const double az = post.azimuth_rad, top = post.elevation_max_rad;
  // The elevation pitch there: a small step in elevation over the pixels it moves.
  const auto p0 = camera.Project(Direction(az, top)), p1 = camera.Project(Direction(az, top + 1e-3));
  if (!p0 || !p1 || !((*p1 - *p0).norm() > 0.0)) return std::nullopt;
  const double pitch = 1e-3 / (*p1 - *p0).norm();
  constexpr int kSteps = 30;  // each side of the highest pixel, 0.1 pitch apart
  const int n = 2 * kSteps + 1;
  std::vector<double> share(static_cast<std::size_t>(n), 0.0);
  const double lines[3] = {-0.4, 0.0, 0.4};
  for (double t : lines) {
    const double a = az + t * post.azimuth_half_width_rad;
    std::vector<Eigen::Vector3d> colour(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const auto px = camera.Project(Direction(a, top + (k - kSteps) * 0.1 * pitch));
      if (!px) return std::nullopt;
      const auto c = SampleLinear(bgr, *px);
      if (!c) return std::nullopt;
      colour[static_cast<std::size_t>(k)] = *c;
    }
    // Inside: 3 to 2 pitches below the highest pixel; outside: 2 to 3 above.
    Eigen::Vector3d inside = Eigen::Vector3d::Zero(), outside = Eigen::Vector3d::Zero();
    for (int k = 0; k <= 10; ++k) {
      inside += colour[static_cast<std::size_t>(k)] / 11.0;
      outside += colour[static_cast<std::size_t>(n - 1 - k)] / 11.0;
    }
    const Eigen::Vector3d contrast = inside - outside;
    if (!(contrast.norm() >= min_contrast)) return std::nullopt;
    for (int k = 0; k < n; ++k) {
      share[static_cast<std::size_t>(k)] +=
          (colour[static_cast<std::size_t>(k)] - outside).dot(contrast) / contrast.squaredNorm() / 3.0;
    }
  }
  for (int k = 0; k + 1 < n; ++k) {
    const double s0 = share[static_cast<std::size_t>(k)], s1 = share[static_cast<std::size_t>(k + 1)];
    if (s0 >= 0.5 && s1 < 0.5) {
      const double f = (s0 - 0.5) / (s0 - s1);
      return top + (k + f - kSteps) * 0.1 * pitch;
    }
  }
  return std::nullopt;
}

double ExpectedPostTop(double horizontal_distance, double height, double radius, double camera_height) {
  const double rise = height - camera_height;
  return std::atan2(rise, rise >= 0.0 ? horizontal_distance - radius : horizontal_distance + radius);
}

std::optional<ElevationError> FitElevationError(const std::vector<PostTopElevation>& tops) {
  std::vector<double> az, diff;
  for (const PostTopElevation& t : tops) {
    if (!std::isfinite(t.azimuth_rad) || !std::isfinite(t.measured_rad) || !std::isfinite(t.expected_rad)) continue;
    az.push_back(t.azimuth_rad);
    diff.push_back(t.measured_rad - t.expected_rad);
  }
  if (az.empty()) return std::nullopt;
  ElevationError e;
  if (az.size() < 3) {
    for (double d : diff) e.offset_rad += d / static_cast<double>(diff.size());
    return e;
  }
  const std::optional<Eigen::Vector3d> x = FitOffsetCosSin(az, diff);
  if (!x) return std::nullopt;
  e.offset_rad = (*x)(0);
  e.cos_rad = (*x)(1);
  e.sin_rad = (*x)(2);
  return e;
}

void ElevationCalibration::Add(const std::vector<PostTopElevation>& tops) {
  if (found() >= pairs_) return;
  const std::optional<ElevationError> e = FitElevationError(tops);
  if (!e) return;
  const Eigen::Vector3d m = terms_.Add({e->offset_rad, e->cos_rad, e->sin_rad});
  error_ = {m(0), m(1), m(2)};
}

VStereoDetections ElevationCorrected(VStereoDetections seen, const ElevationError& error) {
  for (VStereoBlob& b : seen.blobs) {
    const double elevation = std::atan2(b.ray.z(), std::hypot(b.ray.x(), b.ray.y())) - error.At(b.azimuth_rad);
    b.ray = Direction(b.azimuth_rad, elevation);
    b.elevation_rad = elevation;
  }
  return seen;
}

}  // namespace omnisim::vision
