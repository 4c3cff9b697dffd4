#include "omnisim/vision/ball_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "ball_share.h"
#include "camera_util.h"
#include "srgb.h"
#include "omnisim/core/math.h"
#include "omnisim/vision/blobs.h"

namespace omnisim::vision {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

struct Circle {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
};

bool Finite(const Circle& c) {
  return std::isfinite(c.centre.x()) && std::isfinite(c.centre.y()) && std::isfinite(c.radius);
}

double Residual(const Circle& c, const Vec2& p) { return (p - c.centre).norm() - c.radius; }

// Where the image shows something: inside the image and not masked out.
class Validity {
 public:
  Validity(const cv::Mat& bgr, const cv::Mat& mask)
      : cols_(bgr.cols), rows_(bgr.rows), mask_(mask.empty() ? nullptr : mask.data),
        step_(mask.empty() ? 0 : mask.step[0]) {}
  bool operator()(int i, int j) const {
    return i >= 0 && j >= 0 && i < rows_ && j < cols_ &&
           (!mask_ || mask_[static_cast<std::size_t>(i) * step_ + static_cast<std::size_t>(j)]);
  }
  // Pixels (i, j), (i, j + 1), (i + 1, j), (i + 1, j + 1) all valid.
  bool Block(int i, int j) const {
    if (i < 0 || j < 0 || i + 1 >= rows_ || j + 1 >= cols_) return false;
    if (!mask_) return true;
    const std::uint8_t* a = mask_ + static_cast<std::size_t>(i) * step_ + static_cast<std::size_t>(j);
    return a[0] && a[1] && a[step_] && a[step_ + 1];
  }

 private:
  int cols_, rows_;
  const std::uint8_t* mask_;
  std::size_t step_;
};

// 8-bit value -> value: the identity, or the sRGB curve's inverse (linear light, 0..255).
using ToLinear = std::array<double, 256>;

ToLinear MakeToLinear(bool srgb) {
  ToLinear t{};
  for (int v = 0; v < 256; ++v) {
    const double c = v / 255.0;
    t[static_cast<std::size_t>(v)] = srgb ? 255.0 * internal::SrgbToLinearValue(c) : static_cast<double>(v);
  }
  return t;
}

// Bilinear colour at (u, v) of the image's values through `to_linear`; nothing when one of the
// four pixels is not valid.
std::optional<Vec3> SampleBgr(const cv::Mat& bgr, const Validity& valid, const ToLinear& to_linear, const Vec2& p) {
  const int j = static_cast<int>(std::floor(p.x())), i = static_cast<int>(std::floor(p.y()));
  if (!valid.Block(i, j)) return std::nullopt;
  const double fu = p.x() - j, fv = p.y() - i;
  const auto* r0 = bgr.ptr<cv::Vec3b>(i) + j;
  const auto* r1 = bgr.ptr<cv::Vec3b>(i + 1) + j;
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    out[k] = (1.0 - fv) * ((1.0 - fu) * to_linear[r0[0][k]] + fu * to_linear[r0[1][k]]) +
             fv * ((1.0 - fu) * to_linear[r1[0][k]] + fu * to_linear[r1[1][k]]);
  }
  return out;
}

// --- Circle fits --------------------------------------------------------------------------------

// Kasa's algebraic fit, x^2 + y^2 + D x + E y + F = 0 in least squares, in coordinates centred
// on the points' mean (conditioning); nothing for fewer than 3 points or collinear ones.
std::optional<Circle> FitKasa(const std::vector<Vec2>& points, const std::vector<int>& use) {
  if (use.size() < 3) return std::nullopt;
  Vec2 mean = Vec2::Zero();
  for (int k : use) mean += points[static_cast<std::size_t>(k)];
  mean /= static_cast<double>(use.size());
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  for (int k : use) {
    const Vec2 q = points[static_cast<std::size_t>(k)] - mean;
    const Vec3 row(q.x(), q.y(), 1.0);
    a += row * row.transpose();
    b -= row * q.squaredNorm();
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
  if (!lu.isInvertible()) return std::nullopt;
  const Vec3 x = lu.solve(b);
  const Vec2 centre(-0.5 * x[0], -0.5 * x[1]);
  const double r2 = centre.squaredNorm() - x[2];
  if (!(r2 > 0.0)) return std::nullopt;
  Circle c{centre + mean, std::sqrt(r2)};
  return Finite(c) ? std::optional<Circle>(c) : std::nullopt;
}

// The circle through three points; nothing when they are (nearly) collinear.
std::optional<Circle> CircleThrough(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-9 * (ab.squaredNorm() + ac.squaredNorm()) || std::abs(d) < 1e-12) return std::nullopt;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Vec2 offset((ac.y() * ab2 - ab.y() * ac2) / d, (ab.x() * ac2 - ac.x() * ab2) / d);
  Circle circle{a + offset, offset.norm()};
  return Finite(circle) ? std::optional<Circle>(circle) : std::nullopt;
}

// Geometric fit: Gauss-Newton on sum (|p - c| - r)^2 from `start`, with step halving so the
// cost never grows; `start` when no step helps.
Circle RefineGeometric(const std::vector<Vec2>& points, const std::vector<int>& use, Circle start) {
  auto cost = [&](const Circle& c) {
    double s = 0.0;
    for (int k : use) s += std::pow(Residual(c, points[static_cast<std::size_t>(k)]), 2);
    return s;
  };
  Circle c = start;
  double current = cost(c);
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Vec3 jte = Vec3::Zero();
    for (int k : use) {
      const Vec2 d = points[static_cast<std::size_t>(k)] - c.centre;
      const double n = d.norm();
      if (n < 1e-12) continue;
      const Vec3 j(-d.x() / n, -d.y() / n, -1.0);
      jtj += j * j.transpose();
      jte += j * (n - c.radius);
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jtj);
    if (!lu.isInvertible()) break;
    Vec3 step = -lu.solve(jte);
    bool improved = false;
    for (int halving = 0; halving < 8 && !improved; ++halving, step *= 0.5) {
      const Circle next{c.centre + step.head<2>(), c.radius + step[2]};
      const double next_cost = cost(next);
      if (Finite(next) && next.radius > 0.0 && next_cost <= current) {
        improved = true;
        c = next;
        current = next_cost;
      }
    }
    if (!improved || step.norm() < 1e-6) break;
  }
  return c;
}

std::vector<int> Inliers(const std::vector<Vec2>& points, const Circle& c, double threshold) {
  std::vector<int> in;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (std::abs(Residual(c, points[k])) < threshold) in.push_back(static_cast<int>(k));
  }
  return in;
}

// The best-supported circle through triplets of points spread along the outline (the points
// are in contour order): spans of a third down to an eighth of the outline, so that some
// triplets lie wholly on the visible arc of an occluded ball. Deterministic.
std::optional<Circle> Consensus(const std::vector<Vec2>& points, double threshold, double min_radius,
                                double max_radius) {
  const int n = static_cast<int>(points.size());
  std::optional<Circle> best;
  std::size_t best_count = 0;
  double best_spread = 0.0;
  const int check_stride = std::max(1, n / 64);  // support counted on at most ~64 points
  for (int divisor : {3, 4, 6, 8}) {
    const int span = n / divisor;
    if (span < 2) continue;
    const int stride = std::max(1, n / 16);
    for (int i = 0; i < n; i += stride) {
      const auto c = CircleThrough(points[static_cast<std::size_t>(i)],
                                   points[static_cast<std::size_t>((i + span) % n)],
                                   points[static_cast<std::size_t>((i + 2 * span) % n)]);
      if (!c || c->radius < 0.5 * min_radius || c->radius > 2.0 * max_radius) continue;
      std::size_t count = 0;
      double spread = 0.0;
      for (int k = 0; k < n; k += check_stride) {
        const double r = std::abs(Residual(*c, points[static_cast<std::size_t>(k)]));
        if (r < threshold) {
          ++count;
          spread += r;
        }
      }
      if (count > best_count || (count == best_count && spread < best_spread)) {
        best = c;
        best_count = count;
        best_spread = spread;
      }
    }
  }
  return best;
}

// Share of the circle's boundary covered by the points: 2 pi less every angular gap between
// neighbouring points wider than the outline's spacing allows (4 px of arc per `spacing`
// outline pixels between points).
double ArcFraction(const std::vector<Vec2>& points, const std::vector<int>& use, const Circle& c, double spacing) {
  if (use.empty()) return 0.0;
  std::vector<double> angles;
  angles.reserve(use.size());
  for (int k : use) {
    const Vec2 d = points[static_cast<std::size_t>(k)] - c.centre;
    angles.push_back(std::atan2(d.y(), d.x()));
  }
  std::sort(angles.begin(), angles.end());
  const double allowed = 4.0 * spacing / std::max(c.radius, 1.0);
  double missing = 0.0;
  for (std::size_t k = 0; k < angles.size(); ++k) {
    const double next = k + 1 < angles.size() ? angles[k + 1] : angles.front() + 2.0 * core::kPi;
    const double gap = next - angles[k];
    if (gap > allowed) missing += gap;
  }
  return std::clamp(1.0 - missing / (2.0 * core::kPi), 0.0, 1.0);
}

// A plane tangent to the viewing sphere (gnomonic projection): a sphere's outline, a cone of
// rays, is a circle in the plane tangent at the cone's axis. Coordinates in `scale` units per
// unit of tangent (the image's pixels near the axis).
struct TangentPlane {
  TangentPlane(const Vec3& a, double s) : axis(a), e1(a.unitOrthogonal()), e2(a.cross(e1)), scale(s) {}
  std::optional<Vec2> ToPlane(const Vec3& r) const {
    const double z = r.dot(axis);
    if (!(z > 1e-6)) return std::nullopt;
    return Vec2(scale * r.dot(e1) / z, scale * r.dot(e2) / z);
  }
  Vec3 ToRay(const Vec2& q) const { return (axis + (q.x() * e1 + q.y() * e2) / scale).normalized(); }

  Vec3 axis, e1, e2;
  double scale;
};

// --- One blob -----------------------------------------------------------------------------------

enum class Outcome { kSeen, kTooSmall, kTooFewPoints, kShortArc, kBadFit };

class BlobFitter {
 public:
  // `camera`: a central camera model of the image, or null (the circle is fitted in the image).
  BlobFitter(const cv::Mat& bgr, const Validity& valid, const BallDetectorOptions& o, const optics::Camera* camera)
      : bgr_(bgr), valid_(valid), o_(o), camera_(camera), to_linear_(MakeToLinear(o.srgb)) {}

  // The outline's boundary pixels (image coordinates, in contour order) of one component
  // mask (CV_8UC1 of the window at `origin`), less those next to an invalid pixel.
  void Outline(const cv::Mat& mask, const cv::Point& origin) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    outline_.clear();
    cut_pixels_ = 0;
    cv::Mat seen = cv::Mat::zeros(mask.size(), CV_8UC1);
    for (const auto& contour : contours) {
      for (const cv::Point& q : contour) {
        const int i = q.y + origin.y, j = q.x + origin.x;
        auto& visited = seen.at<std::uint8_t>(q.y, q.x);
        if (visited) continue;  // a one-pixel-wide part is walked twice
        visited = 1;
        bool cut = false;
        for (int di = -1; di <= 1 && !cut; ++di) {
          for (int dj = -1; dj <= 1 && !cut; ++dj) cut = !valid_(i + di, j + dj);
        }
        if (cut) {
          ++cut_pixels_;
        } else {
          outline_.emplace_back(j, i);
        }
      }
    }
    // Evenly spread along the outline, at most max_edge_points.
    const std::size_t n = outline_.size(), most = static_cast<std::size_t>(o_.max_edge_points);
    spacing_ = 1.0;
    if (n > most) {
      spacing_ = static_cast<double>(n) / static_cast<double>(most);
      std::vector<Vec2> spread;
      spread.reserve(most);
      for (std::size_t k = 0; k < most; ++k) spread.push_back(outline_[k * n / most]);
      outline_ = std::move(spread);
    }
  }

  // Sub-pixel edge points on the lines from `centre` through the outline pixels.
  std::vector<Vec2> EdgePoints(const Vec2& centre, int* cut) const {
    std::vector<Vec2> edges;
    edges.reserve(outline_.size());
    constexpr double kStep = 0.25;
    const int samples_max = static_cast<int>(std::lround(2.0 * o_.profile_half_width_px / kStep));
    std::vector<Vec3> profile(static_cast<std::size_t>(samples_max));
    std::vector<double> a(static_cast<std::size_t>(samples_max));
    for (const Vec2& p : outline_) {
      const Vec2 d = p - centre;
      const double s0 = d.norm();
      if (s0 < 1e-6) continue;
      const Vec2 n = d / s0;
      // The edge lies about half a pixel beyond the boundary pixel's centre.
      const double w = std::min(o_.profile_half_width_px, std::max(1.0, 0.5 * (s0 + 0.5)));
      const double start = s0 + 0.5 - w;
      const auto inside = Sample(centre + start * n);
      const auto outside = Sample(centre + (start + 2.0 * w) * n);
      if (!inside || !outside) {
        ++*cut;
        continue;
      }
      const int samples = static_cast<int>(std::lround(2.0 * w / kStep));
      const double step = 2.0 * w / samples;
      bool ok = true;
      for (int k = 0; k < samples && ok; ++k) {
        const auto c = Sample(centre + (start + (k + 0.5) * step) * n);
        if (c) profile[static_cast<std::size_t>(k)] = *c;
        ok = c.has_value();
      }
      if (!ok) {
        ++*cut;
        continue;
      }
      // The contrast in the image's own 8-bit values (at the nearest pixels).
      if (Contrast2(centre + start * n, centre + (start + 2.0 * w) * n) < o_.min_contrast * o_.min_contrast) continue;
      const internal::BallShare share(*inside, *outside);
      for (int k = 0; k < samples; ++k) a[static_cast<std::size_t>(k)] = share(profile[static_cast<std::size_t>(k)]);
      if (const auto at = EdgeAlong(a, samples, step)) edges.push_back(centre + (start + *at) * n);
    }
    return edges;
  }

  // Where the edge lies along one profile of `samples` shares a (spaced `step`, from the
  // profile's start), or nothing when the profile shows no edge. With edge_window_px 0: the
  // integral of a over the whole profile. Else the integral over edge_window_px either side of
  // the steepest fall of a, between the levels at the window's two ends: the ball's highlight
  // further in and a change of background further out (the goal's back wall meeting its floor
  // just below a far ball, a white line) then move the edge by nothing.
  std::optional<double> EdgeAlong(const std::vector<double>& a, int samples, double step) const {
    if (o_.edge_window_px <= 0.0) {
      double integral = 0.0;
      for (int k = 0; k < samples; ++k) integral += std::clamp(a[static_cast<std::size_t>(k)], 0.0, 1.0);
      return integral * step;
    }
    int steepest = -1;
    double fall = 0.0;
    for (int k = 0; k + 1 < samples; ++k) {
      const double d = a[static_cast<std::size_t>(k)] - a[static_cast<std::size_t>(k + 1)];
      if (d > fall) {
        fall = d;
        steepest = k;
      }
    }
    if (steepest < 0) return std::nullopt;
    const int half = std::max(1, static_cast<int>(std::lround(o_.edge_window_px / step)));
    const int lo = std::max(0, steepest + 1 - half), hi = std::min(samples, steepest + 1 + half);
    const double top = a[static_cast<std::size_t>(lo)], bottom = a[static_cast<std::size_t>(hi - 1)];
    if (!(top - bottom >= kMinEdgeStep)) return std::nullopt;
    double integral = 0.0;
    for (int k = lo; k < hi; ++k) integral += std::clamp((a[static_cast<std::size_t>(k)] - bottom) / (top - bottom), 0.0, 1.0);
    return (lo + integral) * step;
  }

  // The least fall of the ball's share across the edge window for a profile to show an edge.
  static constexpr double kMinEdgeStep = 0.3;

  Outcome Fit(const cv::Mat& mask, const cv::Point& origin, const Blob& blob, BallCandidate* out) {
    if (blob.area < o_.min_pixels || blob.width() < o_.min_thickness_px || blob.height() < o_.min_thickness_px) {
      return Outcome::kTooSmall;
    }
    Outline(mask, origin);
    if (static_cast<int>(outline_.size()) < o_.min_boundary_points) return Outcome::kTooFewPoints;
    // A rough centre for the profiles' directions: Kasa through the pixel centres, or the
    // blob's centroid (image coordinates: the blob's are the window's + 0.5).
    std::vector<int> all(outline_.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
    Vec2 rough(blob.centroid_x - 0.5 + origin.x, blob.centroid_y - 0.5 + origin.y);
    if (const auto kasa = FitKasa(outline_, all); kasa && kasa->radius < 2.0 * o_.max_radius_px) {
      rough = kasa->centre;
    }
    // The edge points, once: a profile found off the normal still crosses the edge where it is.
    int cut_profiles = 0;
    std::vector<Vec2> edges = EdgePoints(rough, &cut_profiles), points;
    std::vector<int> in;
    Circle circle;
    std::optional<TangentPlane> plane;
    // With a camera, twice: tangent at the mean of the edge rays first (the centre of a ball cut
    // by the border has no ray), then at the first fit's cone axis, where the outline is round.
    for (int pass = 0; pass < (camera_ ? 2 : 1); ++pass) {
      if (camera_) {
        plane = plane ? MakeTangentPlane(plane->ToRay(circle.centre), edges) : MakeTangentPlane(std::nullopt, edges);
      }
      points = plane ? ToPlane(*plane, &edges, &cut_profiles) : edges;
      if (static_cast<int>(points.size()) < o_.min_boundary_points) return Outcome::kTooFewPoints;
      const Outcome robust = FitRobust(points, &circle, &in);
      if (robust != Outcome::kSeen) return robust;
    }
    double sum2 = 0.0;
    for (int k : in) sum2 += std::pow(Residual(circle, points[static_cast<std::size_t>(k)]), 2);
    const double rms = std::sqrt(sum2 / static_cast<double>(in.size()));
    if (!(rms <= o_.max_rms_px) || circle.radius < o_.min_radius_px * 0.5 || circle.radius > o_.max_radius_px * 2.0) {
      return Outcome::kBadFit;
    }
    std::size_t outside = 0;
    for (const Vec2& p : points) outside += Residual(circle, p) >= o_.inlier_px ? 1 : 0;
    if (static_cast<double>(outside) > o_.max_outside_share * static_cast<double>(points.size())) {
      return Outcome::kBadFit;
    }
    const double arc = ArcFraction(points, in, circle, spacing_);
    if (arc < o_.min_arc_fraction) return Outcome::kShortArc;
    const auto image_circle = ImageCircle(edges, in);
    if (!image_circle || image_circle->radius < o_.min_radius_px || image_circle->radius > o_.max_radius_px) {
      return Outcome::kBadFit;
    }
    if (plane) {
      // The cone of rays to the sphere's outline: its axis and half-angle.
      const Vec3 axis = plane->ToRay(circle.centre);
      double angle = 0.0;
      int rays = 0;
      for (int k : in) {
        const Vec3 r = plane->ToRay(points[static_cast<std::size_t>(k)]);
        angle += std::acos(std::clamp(r.dot(axis), -1.0, 1.0));
        ++rays;
      }
      angle /= rays;
      if (!(std::isfinite(angle) && angle > 0.0 && axis.allFinite())) return Outcome::kBadFit;
      out->centre_ray = axis;
      out->angular_radius_rad = angle;
    }

    out->centre = image_circle->centre;
    out->radius_px = image_circle->radius;
    out->boundary_points = static_cast<int>(in.size());
    out->dropped_points = static_cast<int>(points.size() - in.size());
    out->cut_points = cut_pixels_ + cut_profiles;
    out->arc_fraction = arc;
    out->rms_px = rms;
    out->pixel_count = blob.area;
    out->occluded = out->dropped_points >= std::max(3, static_cast<int>(0.05 * static_cast<double>(points.size())));
    out->cut = out->cut_points > 0 || CircleLeavesImage(*image_circle);
    return Outcome::kSeen;
  }

 private:
  // Consensus, then Kasa and Gauss-Newton on the inliers while the inliers change.
  Outcome FitRobust(const std::vector<Vec2>& points, Circle* circle, std::vector<int>* in) const {
    const auto start = Consensus(points, o_.inlier_px, o_.min_radius_px * 0.5, o_.max_radius_px * 2.0);
    if (!start) return Outcome::kBadFit;
    *circle = *start;
    *in = Inliers(points, *circle, o_.inlier_px);
    for (int iteration = 0; iteration < 10; ++iteration) {
      const auto kasa = FitKasa(points, *in);
      if (!kasa) return Outcome::kBadFit;
      const Circle refined = RefineGeometric(points, *in, *kasa);
      std::vector<int> next = Inliers(points, refined, o_.inlier_px);
      if (static_cast<int>(next.size()) < o_.min_boundary_points) return Outcome::kTooFewPoints;
      *circle = refined;
      if (next == *in) break;
      *in = std::move(next);
    }
    // Where the outline meets an occluder, pixels mix three colours and the profiles lean
    // outwards: the two kept points on either side of a dropped one (in outline order) go too.
    const int n = static_cast<int>(points.size());
    std::vector<bool> kept(static_cast<std::size_t>(n), false);
    for (int k : *in) kept[static_cast<std::size_t>(k)] = true;
    std::vector<int> trimmed;
    for (int k : *in) {
      bool near_dropped = false;
      for (int d = -2; d <= 2 && !near_dropped; ++d) near_dropped = !kept[static_cast<std::size_t>((k + d + n) % n)];
      if (!near_dropped) trimmed.push_back(k);
    }
    if (trimmed.size() != in->size() && static_cast<int>(trimmed.size()) >= o_.min_boundary_points) {
      if (const auto kasa = FitKasa(points, trimmed)) {
        *circle = RefineGeometric(points, trimmed, *kasa);
        *in = std::move(trimmed);
      }
    }
    return Finite(*circle) ? Outcome::kSeen : Outcome::kBadFit;
  }

  // The least-squares circle through the kept edge points in the image.
  static std::optional<Circle> ImageCircle(const std::vector<Vec2>& edges, const std::vector<int>& in) {
    const auto kasa = FitKasa(edges, in);
    if (!kasa) return std::nullopt;
    const Circle c = RefineGeometric(edges, in, *kasa);
    return Finite(c) ? std::optional<Circle>(c) : std::nullopt;
  }

  std::optional<Vec3> Ray(const Vec2& px) const {
    const auto ray = camera_->Unproject(px);
    return ray ? std::optional<Vec3>(ray->direction) : std::nullopt;
  }

  // The plane tangent to the viewing sphere at `axis` (none: the mean of the edge points'
  // rays), scaled to the image's pixels at the edge points (the geometric mean of the angular
  // pitches along u and v: a mirror's pixels are not square on the sphere).
  std::optional<TangentPlane> MakeTangentPlane(std::optional<Vec3> axis, const std::vector<Vec2>& edges) const {
    Vec3 sum = Vec3::Zero();
    std::optional<double> scale;
    for (const Vec2& e : edges) {
      const auto r = Ray(e);
      if (!r) continue;
      sum += *r;
      if (scale) continue;
      const auto along_u = Ray(e + Vec2(1, 0)), along_v = Ray(e + Vec2(0, 1));
      if (!along_u || !along_v) continue;
      const double pitch = std::sqrt(std::tan(std::acos(std::clamp(along_u->dot(*r), -1.0, 1.0))) *
                                     std::tan(std::acos(std::clamp(along_v->dot(*r), -1.0, 1.0))));
      if (pitch > 1e-9 && std::isfinite(pitch)) scale = 1.0 / pitch;
    }
    if (!axis && sum.norm() > 1e-9) axis = sum.normalized();
    if (!axis || !scale || !axis->allFinite()) return std::nullopt;
    return TangentPlane(*axis, *scale);
  }

  // The edge points' rays in the plane; edge points without a ray are dropped (cut).
  std::vector<Vec2> ToPlane(const TangentPlane& plane, std::vector<Vec2>* edges, int* cut) const {
    std::vector<Vec2> points, kept;
    for (const Vec2& e : *edges) {
      const auto r = Ray(e);
      const auto q = r ? plane.ToPlane(*r) : std::nullopt;
      if (!q) {
        ++*cut;
        continue;
      }
      points.push_back(*q);
      kept.push_back(e);
    }
    *edges = std::move(kept);
    return points;
  }

  std::optional<Vec3> Sample(const Vec2& p) const { return SampleBgr(bgr_, valid_, to_linear_, p); }
  double Contrast2(const Vec2& a, const Vec2& b) const {
    const cv::Vec3b& ca = bgr_.at<cv::Vec3b>(static_cast<int>(std::lround(a.y())), static_cast<int>(std::lround(a.x())));
    const cv::Vec3b& cb = bgr_.at<cv::Vec3b>(static_cast<int>(std::lround(b.y())), static_cast<int>(std::lround(b.x())));
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) sum += std::pow(static_cast<double>(ca[k]) - cb[k], 2);
    return sum;
  }

  bool CircleLeavesImage(const Circle& c) const {
    constexpr int kSamples = 90;
    for (int k = 0; k < kSamples; ++k) {
      const double a = 2.0 * core::kPi * k / kSamples;
      const Vec2 p = c.centre + c.radius * Vec2(std::cos(a), std::sin(a));
      if (!valid_(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())))) return true;
    }
    return false;
  }

  const cv::Mat& bgr_;
  const Validity& valid_;
  const BallDetectorOptions& o_;
  const optics::Camera* camera_;
  const ToLinear to_linear_;
  std::vector<Vec2> outline_;
  double spacing_ = 1.0;  // outline pixels per kept outline point
  int cut_pixels_ = 0;
};

// Points of the seed grid along an image side of `size` pixels: offset + k step < size.
int GridSize(int size, int step) { return (size - step / 2 + step - 1) / step; }

Vec2 BasePoint(const BallImageGeometry& g, const Vec2& centre, double radius) {
  if (g.base == BallImageGeometry::Base::kLowestPoint) return centre + Vec2(0.0, radius);
  const Vec2 towards = g.image_centre - centre;
  const double n = towards.norm();
  return n > 1e-9 ? Vec2(centre + radius * towards / n) : centre;
}

}  // namespace

std::optional<core::ParamError> BallDetectorOptions::Validate() const {
  using core::ParamError;
  if (seed_step_px < 1 || seed_step_px > 16) return ParamError{"seed_step_px", "must lie in [1, 16]"};
  if (min_pixels < 1) return ParamError{"min_pixels", "must be >= 1 pixel"};
  if (min_thickness_px < 1) return ParamError{"min_thickness_px", "must be >= 1 pixel"};
  if (!(min_radius_px > 0.0)) return ParamError{"min_radius_px", "must be > 0"};
  if (!(max_radius_px > min_radius_px && std::isfinite(max_radius_px))) {
    return ParamError{"max_radius_px", "must be finite and > min_radius_px"};
  }
  if (min_boundary_points < 5) return ParamError{"min_boundary_points", "must be >= 5"};
  if (!(min_arc_fraction > 0.0 && min_arc_fraction <= 1.0)) {
    return ParamError{"min_arc_fraction", "must lie in (0, 1]"};
  }
  if (!(max_rms_px > 0.0 && std::isfinite(max_rms_px))) return ParamError{"max_rms_px", "must be finite and > 0"};
  if (!(inlier_px > 0.0 && std::isfinite(inlier_px))) return ParamError{"inlier_px", "must be finite and > 0"};
  if (!(max_outside_share > 0.0 && max_outside_share <= 1.0)) {
    return ParamError{"max_outside_share", "must lie in (0, 1]"};
  }
  if (!(profile_half_width_px >= 1.0 && profile_half_width_px <= 8.0)) {
    return ParamError{"profile_half_width_px", "must lie in [1, 8]"};
  }
  if (!(edge_window_px == 0.0 || (edge_window_px >= 0.5 && edge_window_px <= 8.0))) {
    return ParamError{"edge_window_px", "must be 0 (the whole profile) or lie in [0.5, 8]"};
  }
  if (!(min_contrast >= 0.0 && min_contrast < 442.0)) return ParamError{"min_contrast", "must lie in [0, 442)"};
  if (max_edge_points < min_boundary_points) return ParamError{"max_edge_points", "must be >= min_boundary_points"};
  if (max_candidates < 1) return ParamError{"max_candidates", "must be >= 1"};
  return std::nullopt;
}

BallImageGeometry BallImageGeometry::FromCamera(const optics::Camera& camera) {
  BallImageGeometry g;
  g.camera = camera;
  const optics::ImageSize& size = camera.image();
  g.valid = cv::Mat::zeros(size.height, size.width, CV_8UC1);
  for (int i = 0; i < size.height; ++i) {
    auto* row = g.valid.ptr<std::uint8_t>(i);
    for (int j = 0; j < size.width; ++j) row[j] = camera.Unproject(Vec2(j, i)) ? 255 : 0;
  }
  if (cv::countNonZero(g.valid) == size.width * size.height) g.valid = cv::Mat();  // all valid
  if (const auto* p = std::get_if<optics::PerspectiveCamera>(&camera.model())) {
    g.base = Base::kLowestPoint;
    g.image_centre = Vec2(p->params().pinhole.cx, p->params().pinhole.cy);
  } else if (const auto* f = std::get_if<optics::FisheyeCamera>(&camera.model())) {
    g.base = Base::kTowardsImageCentre;
    g.image_centre = Vec2(f->params().u0, f->params().v0);
  } else {
    // The mirrors and the calibration toolboxes' central models: the optical axis's pixel.
    g.base = Base::kTowardsImageCentre;
    g.image_centre = camera.principal_point();
  }
  return g;
}

BallDetector::BallDetector(BallImageGeometry geometry, BallDetectorOptions options)
    : geometry_(std::move(geometry)), options_(options) {
  if (const auto error = options_.Validate()) throw std::invalid_argument("BallDetectorOptions: " + error->Message());
  if (!geometry_.valid.empty() && geometry_.valid.type() != CV_8UC1) {
    throw std::invalid_argument("BallDetector: the valid mask must be CV_8UC1");
  }
  if (!geometry_.valid.empty()) {
    const int step = options_.seed_step_px, offset = step / 2;
    const cv::Mat& v = geometry_.valid;
    grid_valid_ = cv::Mat::zeros(GridSize(v.rows, step), GridSize(v.cols, step), CV_8UC1);
    for (int r = 0; r < grid_valid_.rows; ++r) {
      for (int c = 0; c < grid_valid_.cols; ++c) {
        grid_valid_.at<std::uint8_t>(r, c) = v.at<std::uint8_t>(offset + r * step, offset + c * step);
      }
    }
  }
}

BallDetections BallDetector::Detect(const cv::Mat& bgr, const ColourLut& colours) const {
  if (bgr.type() != CV_8UC3) throw std::invalid_argument("BallDetector::Detect: the image must be CV_8UC3");
  const cv::Mat& mask = geometry_.valid;
  if (!mask.empty() && mask.size() != bgr.size()) {
    throw std::invalid_argument("BallDetector::Detect: the image is " + std::to_string(bgr.cols) + "x" +
                                std::to_string(bgr.rows) + ", the valid mask " + std::to_string(mask.cols) +
                                "x" + std::to_string(mask.rows));
  }
  const BallDetectorOptions& o = options_;
  const Validity valid(bgr, mask);
  const auto ball = static_cast<std::uint8_t>(ColourClass::kBall);

  // 1. Seeds on the coarse grid: grid point (r, c) is pixel (offset + r step, offset + c step).
  const int step = o.seed_step_px, offset = step / 2;
  const int grid_rows = GridSize(bgr.rows, step), grid_cols = GridSize(bgr.cols, step);
  cv::Mat grid = cv::Mat::zeros(std::max(grid_rows, 1), std::max(grid_cols, 1), CV_8UC1);
  constexpr std::uint8_t kSeed = 255;  // then 1, 2, ...: the seed groups
  std::vector<cv::Point> seed_points;
  for (int r = 0; r < grid_rows; ++r) {
    const int i = offset + r * step;
    const auto* in = bgr.ptr<cv::Vec3b>(i);
    const auto* grid_valid = grid_valid_.empty() ? nullptr : grid_valid_.ptr<std::uint8_t>(r);
    auto* out = grid.ptr<std::uint8_t>(r);
    for (int c = 0; c < grid_cols; ++c) {
      if ((!grid_valid || grid_valid[c]) && colours.Classify(in[offset + c * step]) == ColourClass::kBall) {
        out[c] = kSeed;
        seed_points.emplace_back(c, r);
      }
    }
  }
  // The seed groups: 8-connected on the grid (flood-filled: the cost goes with the seeds),
  // largest first.
  struct SeedGroup {
    std::uint8_t mark = 0;
    int area = 0;
    cv::Rect cells;  // on the grid
  };
  std::vector<SeedGroup> groups;
  for (const cv::Point& p : seed_points) {
    if (grid.at<std::uint8_t>(p) != kSeed || groups.size() + 1 >= kSeed) continue;
    SeedGroup g;
    g.mark = static_cast<std::uint8_t>(groups.size() + 1);
    g.area = cv::floodFill(grid, p, g.mark, &g.cells, 0, 0, 8);
    groups.push_back(g);
  }
  std::stable_sort(groups.begin(), groups.end(), [](const SeedGroup& a, const SeedGroup& b) { return a.area > b.area; });

  BallDetections result;
  const optics::Camera* camera =
      geometry_.camera && geometry_.camera->is_central() ? &*geometry_.camera : nullptr;
  BlobFitter fitter(bgr, valid, o, camera);
  std::set<std::pair<int, int>> done;  // a pixel of every blob fitted already (row, column)
  const int margin = static_cast<int>(std::ceil(o.profile_half_width_px)) + 3;
  constexpr std::uint8_t kFree = 255, kTaken = 128, kDone = 64;  // window marks
  for (std::size_t s = 0; s < groups.size() && static_cast<int>(s) < o.max_candidates; ++s) {
    const cv::Rect& cells = groups[s].cells;
    // The seed group's grid points (image pixels).
    std::vector<cv::Point> points;
    for (int r = cells.y; r < cells.y + cells.height; ++r) {
      for (int c = cells.x; c < cells.x + cells.width; ++c) {
        if (grid.at<std::uint8_t>(r, c) == groups[s].mark) points.emplace_back(offset + c * step, offset + r * step);
      }
    }
    // 2. The window: the group's cells, grown until none of the ball components through its
    // seeds touches its inner edges (a blob that runs on between grid points). Each component
    // is flood-filled (8-connected) from a seed.
    int grow = step + margin;
    cv::Rect window;
    cv::Mat labels;
    std::vector<cv::Rect> parts;
    for (int attempt = 0; attempt < 4; ++attempt, grow *= 2) {
      const int x0 = std::max(0, offset + cells.x * step - grow);
      const int y0 = std::max(0, offset + cells.y * step - grow);
      const int x1 = std::min(bgr.cols, offset + (cells.x + cells.width - 1) * step + grow + 1);
      const int y1 = std::min(bgr.rows, offset + (cells.y + cells.height - 1) * step + grow + 1);
      window = cv::Rect(x0, y0, x1 - x0, y1 - y0);
      colours.Classify(bgr(window), &labels);
      for (int i = 0; i < labels.rows; ++i) {
        auto* row = labels.ptr<std::uint8_t>(i);
        for (int j = 0; j < labels.cols; ++j) row[j] = row[j] == ball && valid(i + y0, j + x0) ? kFree : 0;
      }
      parts.clear();
      bool touches = false;
      for (const cv::Point& p : points) {
        const cv::Point q = p - window.tl();
        if (labels.at<std::uint8_t>(q) != kFree) continue;
        cv::Rect part;
        cv::floodFill(labels, q, kTaken, &part, 0, 0, 8);
        parts.push_back(part);
        touches = touches || (part.x == 0 && x0 > 0) || (part.y == 0 && y0 > 0) ||
                  (part.br().x == window.width && x1 < bgr.cols) || (part.br().y == window.height && y1 < bgr.rows);
      }
      if (!touches) break;
    }
    for (const cv::Rect& part : parts) {
      cv::Mat region = labels(part);
      cv::Mat component_mask = region == kTaken;
      const int area = cv::countNonZero(component_mask);
      region.setTo(kDone, component_mask);  // another seed of the group will not find it again
      // Its first pixel (row by row), to know it again from another seed group.
      std::optional<std::pair<int, int>> first;
      for (int i = 0; i < component_mask.rows && !first; ++i) {
        const auto* row = component_mask.ptr<std::uint8_t>(i);
        for (int j = 0; j < component_mask.cols && !first; ++j) {
          if (row[j]) first = std::make_pair(i + part.y + window.y, j + part.x + window.x);
        }
      }
      if (!first || !done.insert(*first).second) continue;
      Blob blob;  // in the mask's coordinates
      blob.colour = ColourClass::kBall;
      blob.area = area;
      blob.right = part.width;
      blob.bottom = part.height;
      blob.centroid_x = 0.5 * part.width;  // the box's centre: only a fallback
      blob.centroid_y = 0.5 * part.height;
      BallCandidate candidate;
      switch (fitter.Fit(component_mask, window.tl() + part.tl(), blob, &candidate)) {
        case Outcome::kSeen:
          candidate.base = BasePoint(geometry_, candidate.centre, candidate.radius_px);
          result.balls.push_back(candidate);
          break;
        case Outcome::kTooSmall: ++result.too_small; break;
        case Outcome::kTooFewPoints: ++result.too_few_points; break;
        case Outcome::kShortArc: ++result.short_arc; break;
        case Outcome::kBadFit: ++result.bad_fit; break;
      }
    }
  }
  std::stable_sort(result.balls.begin(), result.balls.end(),
                   [](const BallCandidate& a, const BallCandidate& b) { return a.pixel_count > b.pixel_count; });
  return result;
}

}  // namespace omnisim::vision
