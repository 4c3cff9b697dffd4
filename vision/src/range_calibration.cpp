#include "omnisim/vision/range_calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "camera_util.h"

namespace omnisim::vision {
namespace {

void SortAndCheck(std::vector<RangeSample>& nodes, std::size_t minimum) {
  if (nodes.size() < minimum) {
    throw std::invalid_argument("RangeCurve: needs at least " + std::to_string(minimum) + " nodes");
  }
  std::sort(nodes.begin(), nodes.end(),
            [](const RangeSample& a, const RangeSample& b) { return a.radius_px < b.radius_px; });
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!std::isfinite(nodes[i].radius_px) || !std::isfinite(nodes[i].distance_m)) {
      throw std::invalid_argument("RangeCurve: nodes must be finite");
    }
    if (i > 0 && !(nodes[i].radius_px > nodes[i - 1].radius_px)) {
      throw std::invalid_argument("RangeCurve: two nodes at the same radius");
    }
    if (i > 0 && !(nodes[i].distance_m > nodes[i - 1].distance_m)) {
      throw std::invalid_argument("RangeCurve: distances must increase with the radius");
    }
  }
}

// Fritsch-Carlson / Fritsch-Butland slopes of a monotone piecewise cubic (MATLAB's pchip
// interior rule; one-sided ends).
std::vector<double> PchipSlopes(const std::vector<RangeSample>& n) {
  const std::size_t k = n.size();
  std::vector<double> h(k - 1), delta(k - 1), m(k, 0.0);
  for (std::size_t i = 0; i + 1 < k; ++i) {
    h[i] = n[i + 1].radius_px - n[i].radius_px;
    delta[i] = (n[i + 1].distance_m - n[i].distance_m) / h[i];
  }
  m[0] = delta[0];
  m[k - 1] = delta[k - 2];
  for (std::size_t i = 1; i + 1 < k; ++i) {
    if (delta[i - 1] * delta[i] <= 0.0) continue;
    const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
    m[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
  }
  return m;
}

double Hermite(const std::vector<RangeSample>& n, const std::vector<double>& m, double x) {
  if (x <= n.front().radius_px) return n.front().distance_m + m.front() * (x - n.front().radius_px);
  if (x >= n.back().radius_px) return n.back().distance_m + m.back() * (x - n.back().radius_px);
  const auto it = std::upper_bound(n.begin(), n.end(), x, [](double v, const RangeSample& s) {
    return v < s.radius_px;
  });
  const std::size_t i = static_cast<std::size_t>(it - n.begin()) - 1;
  const double h = n[i + 1].radius_px - n[i].radius_px;
  const double t = (x - n[i].radius_px) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * n[i].distance_m + (t3 - 2 * t2 + t) * h * m[i] +
         (-2 * t3 + 3 * t2) * n[i + 1].distance_m + (t3 - t2) * h * m[i + 1];
}

}  // namespace

double LagrangeInterpolate(const std::vector<RangeSample>& nodes, double radius_px) {
  double sum = 0.0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    double basis = 1.0;
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      if (j != i) {
        basis *= (radius_px - nodes[j].radius_px) / (nodes[i].radius_px - nodes[j].radius_px);
      }
    }
    sum += basis * nodes[i].distance_m;
  }
  return sum;
}

std::optional<double> ModelDistance(const optics::Camera& camera, double sensor_height,
                                    double point_height, double radius_px) {
  const optics::Pinhole* pinhole = internal::PinholeOf(camera);
  if (!pinhole) return std::nullopt;
  const auto ray = camera.Unproject(optics::Vec2(pinhole->cx + radius_px, pinhole->cy));
  if (!ray) return std::nullopt;
  const double target_z = point_height - sensor_height;  // in the sensor frame
  if (std::abs(ray->direction.z()) < 1e-12) return std::nullopt;
  const double t = (target_z - ray->origin.z()) / ray->direction.z();
  if (!(t > 0.0)) return std::nullopt;
  const optics::Vec3 p = ray->At(t);
  return std::hypot(p.x(), p.y());
}

std::optional<double> ModelRadius(const optics::Camera& camera, double sensor_height,
                                  double point_height, double distance) {
  const optics::Pinhole* pinhole = internal::PinholeOf(camera);
  if (!pinhole) return std::nullopt;
  const auto px = camera.Project(optics::Vec3(distance, 0.0, point_height - sensor_height));
  if (!px) return std::nullopt;
  return std::hypot(px->x() - pinhole->cx, px->y() - pinhole->cy);
}

RangeCurve RangeCurve::Lagrange(std::vector<RangeSample> nodes) {
  SortAndCheck(nodes, 3);
  RangeCurve c;
  c.method_ = Method::kLagrange;
  c.nodes_ = std::move(nodes);
  c.min_radius_ = c.nodes_.front().radius_px;
  c.max_radius_ = c.nodes_.back().radius_px;
  return c;
}

RangeCurve RangeCurve::MonotoneCubic(std::vector<RangeSample> nodes) {
  SortAndCheck(nodes, 2);
  RangeCurve c;
  c.method_ = Method::kMonotoneCubic;
  c.nodes_ = std::move(nodes);
  c.slopes_ = PchipSlopes(c.nodes_);
  c.min_radius_ = c.nodes_.front().radius_px;
  c.max_radius_ = c.nodes_.back().radius_px;
  return c;
}

RangeCurve RangeCurve::CameraModelAt(const optics::Camera& camera, double sensor_height,
                                     double point_height) {
  const optics::Pinhole* pinhole = internal::PinholeOf(camera);
  if (!pinhole) throw std::invalid_argument("RangeCurve: needs a mirror camera");
  // A dense table of the model, 1/4 px apart, over the radii whose rays reach the height and
  // whose distances increase.
  std::vector<RangeSample> table;
  const double limit = camera.image().width - 0.5 - pinhole->cx;
  for (double r = 0.25; r < limit; r += 0.25) {
    const auto d = ModelDistance(camera, sensor_height, point_height, r);
    if (!d) {
      if (!table.empty()) break;
      continue;
    }
    if (!table.empty() && !(*d > table.back().distance_m)) break;
    table.push_back({r, *d});
  }
  if (table.size() < 2) {
    throw std::invalid_argument("RangeCurve: the camera sees no point at that height");
  }
  RangeCurve c;
  c.method_ = Method::kCameraModel;
  c.nodes_ = std::move(table);
  c.slopes_ = PchipSlopes(c.nodes_);
  c.sensor_height_ = sensor_height;
  c.min_radius_ = c.nodes_.front().radius_px;
  c.max_radius_ = c.nodes_.back().radius_px;
  c.extrapolation_px = 0.0;
  return c;
}

RangeCurve RangeCurve::CameraModel(const optics::Camera& camera, double point_height,
                                   std::vector<RangeSample> nodes) {
  if (nodes.empty()) throw std::invalid_argument("RangeCurve: needs at least 1 node");
  // Relative squared error of the model at height h; invalid heights cost a lot.
  auto cost = [&](double h) {
    double sum = 0.0;
    for (const RangeSample& n : nodes) {
      const auto d = ModelDistance(camera, h, point_height, n.radius_px);
      const double e = d ? (*d - n.distance_m) / n.distance_m : 10.0;
      sum += e * e;
    }
    return sum;
  };
  const double lo_limit = point_height + 0.01, hi_limit = point_height + 5.0;
  double best_h = lo_limit, best = cost(lo_limit);
  for (double h = lo_limit; h <= hi_limit; h += 0.005) {
    const double v = cost(h);
    if (v < best) {
      best = v;
      best_h = h;
    }
  }
  // Golden section around the best grid point.
  double a = std::max(lo_limit, best_h - 0.005), b = std::min(hi_limit, best_h + 0.005);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = cost(x1), f2 = cost(x2);
  for (int i = 0; i < 60; ++i) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = cost(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = cost(x2);
    }
  }
  RangeCurve c = CameraModelAt(camera, 0.5 * (a + b), point_height);
  std::sort(nodes.begin(), nodes.end(),
            [](const RangeSample& x, const RangeSample& y) { return x.radius_px < y.radius_px; });
  c.fit_nodes_ = std::move(nodes);
  return c;
}

RangeCurve RangeCurve::ScaledRadius(double scale) const {
  if (method_ == Method::kLagrange || !(scale > 0.0)) {
    throw std::invalid_argument("RangeCurve::ScaledRadius: needs a scale > 0 and a curve that is not Lagrange");
  }
  RangeCurve c = *this;
  for (RangeSample& n : c.nodes_) n.radius_px *= scale;
  for (RangeSample& n : c.fit_nodes_) n.radius_px *= scale;
  for (double& slope : c.slopes_) slope /= scale;
  c.min_radius_ *= scale;
  c.max_radius_ *= scale;
  return c;
}

double RangeCurve::Evaluate(double radius_px) const {
  switch (method_) {
    case Method::kLagrange: return LagrangeInterpolate(nodes_, radius_px);
    case Method::kMonotoneCubic:
    case Method::kCameraModel: return Hermite(nodes_, slopes_, radius_px);
  }
  return 0.0;
}

std::optional<double> RangeCurve::Distance(double radius_px) const {
  if (!(radius_px >= min_radius_ - extrapolation_px && radius_px <= max_radius_ + extrapolation_px)) {
    return std::nullopt;
  }
  return Evaluate(radius_px);
}

double RangeCurve::Slope(double radius_px) const {
  const double h = 0.05;
  const double lo = std::max(radius_px - h, min_radius_ - extrapolation_px);
  const double hi = std::min(radius_px + h, max_radius_ + extrapolation_px);
  if (!(hi > lo)) return 0.0;
  return (Evaluate(hi) - Evaluate(lo)) / (hi - lo);
}

}  // namespace omnisim::vision
