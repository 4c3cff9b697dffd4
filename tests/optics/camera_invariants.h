// A reusable checker of the properties every camera model must have, whatever its parameters.
//
//   ExpectCameraInvariants(HyperbolicCamera(HyperbolicSetA()), MakeOptions("hyperbolic A", {"rim"}));
//
// runs, over deterministic pseudo-random samples (std::mt19937 with a fixed seed):
//   a. round trip pixel -> ray -> pixel: every pixel that unprojects gives a finite unit ray,
//      and points on it 1 mm to 20 m beyond its origin (for the hyperbolic mirror: beyond the
//      mirror point) project back to that pixel within 1e-6 px; hidden points on the same line
//      (behind the origin, inside the hyperbolic mirror) are not imaged at that pixel;
//   b. round trip point -> pixel -> ray: every 3D point that projects lies within 1e-9 m of
//      the ray that Unproject gives for its pixel, in front of the ray's origin;
//   c. never NaN: non-finite input, the origin, pixels far outside the image and inputs of
//      extreme magnitude give nullopt or a finite value; central models are scale invariant
//      out to 1e300 m;
//   d. the valid region's boundary: radial walks through the image locate, by bisection, every
//      place where Unproject switches between a ray and nullopt; the last visible pixel's ray
//      must project, and two world points built by the test's own forward formulas just
//      inside and just outside that boundary (relative offset 1e-6 of the mirror radius, of
//      theta, or of the pixel radius) must be projected / rejected. The test's formulas must
//      also place a boundary there (rim, blind radius, max_theta or the image border), so
//      Project, Unproject and the documented geometry all agree on where the region ends;
//   e. mirror models only: the mirror point lies on the surface, the normal is the surface
//      normal, and the law of reflection holds between the pinhole ray and the world ray.
// A failing check reports how many samples failed and the first few of them, once.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/core/math.h"
#include "omnisim/optics/camera.h"

namespace omnisim::optics::testing {

struct InvariantOptions {
  std::string name;                    // shown with every failure and in the summary line
  std::uint32_t seed = 20240611u;      // std::mt19937 seed: the samples are the same every run
  int pixel_samples = 3000;            // check a: pixels uniform over the image
  int point_samples = 8000;            // check b: directions uniform on the sphere
  double point_min_distance_m = 0.05;  // check b: distance log-uniform in [min, max]
  double point_max_distance_m = 20.0;
  int min_unprojected_pixels = 300;    // checks a and b must not pass vacuously
  int min_projected_points = 300;
  int radial_walks = 72;               // check d: radial lines from the principal point
  double walk_step_px = 0.25;
  double boundary_gap_px = 1e-7;       // bisection ends with visible/invisible this close
  double probe_offset = 1e-6;          // relative offset of the probes across a boundary
  // Boundary kinds ("rim", "blind", "image border", "max_theta", "axis") that the walks must
  // cross at least once for this parameter set, so that check d is not vacuous.
  std::vector<std::string> expected_boundaries;

  double reprojection_tol_px = 1e-6;   // a: pixel -> ray -> pixel
  double ray_distance_tol_m = 1e-9;    // b: point to the ray of its pixel
  double unit_tol = 1e-12;             // |direction| - 1
  double probe_pixel_tol_px = 1e-6;    // d: Project vs the test's forward formulas
  double reflection_tol_rad = 1e-9;    // e: angle in - angle out
  double coplanarity_tol = 1e-9;       // e: triple product of unit vectors
  double surface_tol = 1e-12;          // e: surface equation residual
  double normal_tol = 1e-12;           // e: MirrorNormal vs the test's normal
};

// Options with a name and the boundary kinds its walks must cross; the rest default.
inline InvariantOptions MakeOptions(std::string name, std::vector<std::string> boundaries) {
  InvariantOptions o;
  o.name = std::move(name);
  o.expected_boundaries = std::move(boundaries);
  return o;
}

// What the checks measured: the largest errors and how much was exercised.
struct InvariantReport {
  int unprojected_pixels = 0;
  int projected_points = 0;
  double max_reprojection_px = 0.0;
  double max_ray_distance_m = 0.0;
  double max_unit_error = 0.0;
  double max_scale_px = 0.0;
  double max_probe_pixel_px = 0.0;
  double max_reflection_rad = 0.0;
  double max_triple_product = 0.0;
  double max_surface_residual = 0.0;
  double max_normal_error = 0.0;
  int mirror_points = 0;
  std::map<std::string, int> boundaries;  // kind -> how many crossings were checked
};

namespace detail {

inline std::string Str(const Vec2& v) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << v.x() << ", " << v.y() << ")";
  return s.str();
}

inline std::string Str(const Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

inline std::string Str(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// Collects failures per check and reports each check once, with its first few samples.
class FailureLog {
 public:
  explicit FailureLog(std::string name) : name_(std::move(name)) {}
  FailureLog(const FailureLog&) = delete;
  FailureLog& operator=(const FailureLog&) = delete;
  ~FailureLog() {
    for (const auto& [check, entry] : entries_) {
      std::ostringstream s;
      s << "[" << name_ << "] " << check << ": " << entry.count << " failing sample(s)";
      for (const auto& m : entry.first) s << "\n    " << m;
      ADD_FAILURE() << s.str();
    }
  }

  // Records a failure of `check` unless ok; message() is only evaluated on failure.
  void Expect(bool ok, const std::string& check, const std::function<std::string()>& message) {
    if (ok) return;
    Entry& e = entries_[check];
    ++e.count;
    if (e.first.size() < 4) e.first.push_back(message());
  }

 private:
  struct Entry {
    int count = 0;
    std::vector<std::string> first;
  };
  std::string name_;
  std::map<std::string, Entry> entries_;
};

// The test's own image rule: [-0.5, W - 0.5) x [-0.5, H - 0.5), as documented in types.h.
inline bool InsideImage(const ImageSize& image, const Vec2& px) {
  return px.x() >= -0.5 && px.x() < image.width - 0.5 && px.y() >= -0.5 &&
         px.y() < image.height - 0.5;
}

inline Vec3 RandomDirection(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-6) return v.normalized();
  }
}

inline double LogUniform(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

inline Vec2 RandomPixel(std::mt19937& rng, const ImageSize& image) {
  std::uniform_real_distribution<double> u(-0.5, image.width - 0.5);
  std::uniform_real_distribution<double> v(-0.5, image.height - 0.5);
  const double x = u(rng);
  return {x, v(rng)};
}

// Angle between two unit vectors, well conditioned everywhere.
inline double Angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// --- model hooks: where the walks start, where points on a ray are imaged ------------------

inline Vec2 WalkCentre(const PerspectiveCamera& m) {
  return {m.params().pinhole.cx, m.params().pinhole.cy};
}
inline Vec2 WalkCentre(const HyperbolicCamera& m) {
  return {m.params().pinhole.cx, m.params().pinhole.cy};
}
inline Vec2 WalkCentre(const ConicalCamera& m) {
  return {m.params().pinhole.cx, m.params().pinhole.cy};
}
inline Vec2 WalkCentre(const FisheyeCamera& m) { return {m.params().u0, m.params().v0}; }
inline Vec2 WalkCentre(const UnifiedCamera& m) { return {m.params().pinhole.cx, m.params().pinhole.cy}; }
inline Vec2 WalkCentre(const KannalaBrandtCamera& m) {
  return {m.params().pinhole.cx, m.params().pinhole.cy};
}
inline Vec2 WalkCentre(const DoubleSphereCamera& m) {
  return {m.params().pinhole.cx, m.params().pinhole.cy};
}
inline Vec2 WalkCentre(const ScaramuzzaCamera& m) { return {m.params().yc, m.params().xc}; }

// Distance from the ray's origin to the mirror point of pixel px, for the hyperbolic mirror
// (whose rays start at F1, inside the mirror); 0 for the other models.
inline double MirrorDistance(const HyperbolicCamera& m, const Vec2& px) {
  const auto mirror = m.MirrorPoint(px);
  return mirror ? mirror->norm() : 0.0;
}
template <class Model>
double MirrorDistance(const Model&, const Vec2&) {
  return 0.0;
}

// Distances along a ray (from its origin) at which the world is imaged through pixel px:
// 1 mm to 20 m beyond the origin, and for the hyperbolic mirror beyond the mirror point M.
template <class Model>
std::vector<double> RayDistances(const Model& m, const Vec2& px) {
  const double s0 = MirrorDistance(m, px);
  std::vector<double> t = {1e-3, 0.05, 0.2, 1.0, 5.0, 20.0};
  for (double& x : t) x += s0;
  if (s0 > 0.0) t.insert(t.begin(), s0 * (1.0 + 1e-9));
  return t;
}

// Points on the line of the ray through px that the camera cannot see: behind the ray's
// origin and, for the hyperbolic mirror, between F1 and the mirror point (inside the mirror).
template <class Model>
std::vector<double> HiddenRayDistances(const Model& m, const Vec2& px) {
  const double s0 = MirrorDistance(m, px);
  std::vector<double> t = {-5.0, -0.5, -1e-3};
  if (s0 > 0.0) {
    t.push_back(0.5 * s0);
    t.push_back(s0 * (1.0 - 1e-6));
  }
  return t;
}

template <class Model>
constexpr bool kIsCentral = !std::is_same_v<Model, ConicalCamera>;
template <class Model>
constexpr bool kHasMirror =
    std::is_same_v<Model, HyperbolicCamera> || std::is_same_v<Model, ConicalCamera>;

// --- the test's own forward formulas, for the boundary probes ------------------------------

// A world point built from the documented geometry, where the test expects it to be imaged,
// and which of the model's rules would reject it.
struct Analytic {
  Vec3 point;          // sensor frame
  Vec2 pixel;          // where the documented formulas image it
  std::string region;  // "" when inside the model's region, else the rule it breaks
  bool in_image = false;
  bool visible() const { return region.empty() && in_image; }
};

// Hyperbolic: the mirror point at (radius, azimuth) on the upper sheet, imaged from F2; the
// world point lies 1 m beyond it on the line from F1.
inline Analytic MirrorAt(const HyperbolicCamera::Params& p, double radius, double azimuth) {
  const double c = std::sqrt(p.a * p.a + p.b * p.b);
  const Vec3 m(radius * std::cos(azimuth), radius * std::sin(azimuth),
               -c + p.a * std::sqrt(1.0 + radius * radius / (p.b * p.b)));
  const double depth = m.z() + 2.0 * c;
  Analytic out;
  out.pixel = {p.pinhole.cx + p.pinhole.fx * m.x() / depth,
               p.pinhole.cy + p.pinhole.fy * m.y() / depth};
  out.point = m * (1.0 + 1.0 / m.norm());
  out.region = radius > p.rim_radius ? "rim" : radius < p.blind_radius ? "blind" : "";
  out.in_image = InsideImage(p.image, out.pixel);
  return out;
}

// Conical: the mirror point at (radius, azimuth), z = radius / tan(tau); the world point lies
// 1 m along the pinhole ray reflected about the cone's normal, both computed here.
inline Analytic MirrorAt(const ConicalCamera::Params& p, double radius, double azimuth) {
  const double tan_tau = std::tan(p.half_angle);
  const Vec3 m(radius * std::cos(azimuth), radius * std::sin(azimuth), radius / tan_tau);
  const Vec3 pinhole(0.0, 0.0, -p.pinhole_distance);
  // Gradient of sqrt(x^2 + y^2) - z tan(tau): towards the air side.
  const Vec3 n = Vec3(std::cos(azimuth), std::sin(azimuth), -tan_tau).normalized();
  const Vec3 in = (m - pinhole).normalized();
  const Vec3 out_dir = in - 2.0 * in.dot(n) * n;
  const double depth = m.z() + p.pinhole_distance;
  Analytic out;
  out.pixel = {p.pinhole.cx + p.pinhole.fx * m.x() / depth,
               p.pinhole.cy + p.pinhole.fy * m.y() / depth};
  out.point = m + 1.0 * out_dir;
  out.region = !(radius > 0.0)            ? "axis"
               : radius < p.blind_radius  ? "blind"
               : radius > p.base_radius   ? "rim"
                                          : "";
  out.in_image = InsideImage(p.image, out.pixel);
  return out;
}

// Fisheye: the direction (theta, phi) at 3 m, imaged at r = a tan(theta/b) + c sin(theta/d).
inline Analytic FisheyeAt(const FisheyeCamera::Params& p, double theta, double phi) {
  const double r = p.a * std::tan(theta / p.b) + p.c * std::sin(theta / p.d);
  Analytic out;
  out.pixel = {p.u0 + r * std::cos(phi), p.v0 + p.beta * r * std::sin(phi)};
  out.point = 3.0 * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                         std::cos(theta));
  out.region = theta > p.max_theta ? "max_theta" : "";
  out.in_image = InsideImage(p.image, out.pixel);
  return out;
}

// Perspective: the point at depth 3 m on the pinhole ray of pixel px.
inline Analytic PerspectiveAt(const PerspectiveCamera::Params& p, const Vec2& px) {
  Analytic out;
  out.pixel = px;
  out.point = 3.0 * Vec3((px.x() - p.pinhole.cx) / p.pinhole.fx,
                         (px.y() - p.pinhole.cy) / p.pinhole.fy, 1.0);
  out.in_image = InsideImage(p.image, px);
  return out;
}

// The toolbox models: the direction at (theta, phi) from the model's axis, at 3 m, imaged by
// the documented formulas; regions "min_theta" and "max_theta" (the field).
inline std::string FieldRegion(double theta, double min_theta, double max_theta) {
  return theta > max_theta ? "max_theta" : theta < min_theta ? "min_theta" : "";
}

inline Analytic ToolboxAt(const UnifiedCamera::Params& p, double theta, double phi) {
  const Vec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  const double mx = d.x() / (d.z() + p.xi), my = d.y() / (d.z() + p.xi);
  const double r2 = mx * mx + my * my;
  const double radial = 1.0 + p.k1 * r2 + p.k2 * r2 * r2;
  const double xd = mx * radial + 2.0 * p.p1 * mx * my + p.p2 * (r2 + 2.0 * mx * mx);
  const double yd = my * radial + p.p1 * (r2 + 2.0 * my * my) + 2.0 * p.p2 * mx * my;
  Analytic out;
  out.pixel = {p.pinhole.fx * xd + p.skew * yd + p.pinhole.cx, p.pinhole.fy * yd + p.pinhole.cy};
  out.point = 3.0 * d;
  out.region = FieldRegion(theta, p.min_theta, p.max_theta);
  out.in_image = InsideImage(p.image, out.pixel);
  return out;
}

inline Analytic ToolboxAt(const KannalaBrandtCamera::Params& p, double theta, double phi) {
  const double t2 = theta * theta;
  const double r = theta * (1.0 + p.k1 * t2 + p.k2 * t2 * t2 + p.k3 * t2 * t2 * t2 + p.k4 * t2 * t2 * t2 * t2);
  Analytic out;
  out.pixel = {p.pinhole.cx + p.pinhole.fx * r * std::cos(phi), p.pinhole.cy + p.pinhole.fy * r * std::sin(phi)};
  out.point = 3.0 * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  out.region = FieldRegion(theta, p.min_theta, p.max_theta);
  out.in_image = InsideImage(p.image, out.pixel);
  return out;
}

inline Analytic ToolboxAt(const DoubleSphereCamera::Params& p, double theta, double phi) {
  const Vec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  const double d2 = std::sqrt(d.x() * d.x() + d.y() * d.y() + (p.xi + d.z()) * (p.xi + d.z()));
  const double denom = p.alpha * d2 + (1.0 - p.alpha) * (p.xi + d.z());
  Analytic out;
  out.pixel = {p.pinhole.cx + p.pinhole.fx * d.x() / denom, p.pinhole.cy + p.pinhole.fy * d.y() / denom};
  out.point = 3.0 * d;
  out.region = FieldRegion(theta, p.min_theta, p.max_theta);
  out.in_image = InsideImage(p.image, out.pixel);
  return out;
}

// Scaramuzza: theta from -z; the sensor-plane radius solved by the test's own bisection of
// atan2(rho, -f(rho)) = theta.
inline Analytic ToolboxAt(const ScaramuzzaCamera::Params& p, double theta, double phi) {
  const auto angle = [&](double rho) {
    double f = 0.0;
    for (std::size_t i = p.pol.size(); i-- > 0;) f = f * rho + p.pol[i];
    return std::atan2(rho, -f);
  };
  double lo = 0.0, hi = 1.0;
  while (angle(hi) < theta && hi < 1e6) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (angle(mid) < theta ? lo : hi) = mid;
  }
  const double rho = 0.5 * (lo + hi);
  const double x = rho * std::cos(phi), y = rho * std::sin(phi);
  Analytic out;
  out.pixel = {p.e * x + y + p.yc, p.c * x + p.d * y + p.xc};
  out.point = 3.0 * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
  out.region = FieldRegion(theta, p.min_theta, p.max_theta);
  out.in_image = InsideImage(p.image, out.pixel);
  return out;
}

// Two probes on either side of the boundary next to the visible pixel p_vis: the model's
// natural coordinate there (mirror radius, theta, pixel radius) times (1 -+ eps), at the same
// azimuth. nullopt when p_vis gives no geometry to start from.
// The two mirror models: the probes sit at the mirror radius of p_vis's mirror point.
template <class Mirror>
std::optional<std::array<Analytic, 2>> Probes(const Mirror& m, const Vec2& p_vis, const Vec2&,
                                              double eps) {
  const auto mirror = m.MirrorPoint(p_vis);
  if (!mirror) return std::nullopt;
  const double radius = std::hypot(mirror->x(), mirror->y());
  const double azimuth = std::atan2(mirror->y(), mirror->x());
  return std::array<Analytic, 2>{MirrorAt(m.params(), radius * (1.0 - eps), azimuth),
                                 MirrorAt(m.params(), radius * (1.0 + eps), azimuth)};
}

// The toolbox models: the probes sit at theta of p_vis's ray (1 -+ eps), at its azimuth.
template <class Model>
std::optional<std::array<Analytic, 2>> ToolboxProbes(const Model& m, const Vec2& p_vis, double eps) {
  const auto ray = m.Unproject(p_vis);
  if (!ray) return std::nullopt;
  const Vec3& d = ray->direction;
  const double axis_z = std::is_same_v<Model, ScaramuzzaCamera> ? -d.z() : d.z();
  const double theta = std::atan2(std::hypot(d.x(), d.y()), axis_z);
  const double phi = std::atan2(d.y(), d.x());
  return std::array<Analytic, 2>{ToolboxAt(m.params(), theta * (1.0 - eps), phi),
                                 ToolboxAt(m.params(), theta * (1.0 + eps), phi)};
}
inline std::optional<std::array<Analytic, 2>> Probes(const UnifiedCamera& m, const Vec2& p_vis, const Vec2&,
                                                     double eps) {
  return ToolboxProbes(m, p_vis, eps);
}
inline std::optional<std::array<Analytic, 2>> Probes(const KannalaBrandtCamera& m, const Vec2& p_vis,
                                                     const Vec2&, double eps) {
  return ToolboxProbes(m, p_vis, eps);
}
inline std::optional<std::array<Analytic, 2>> Probes(const DoubleSphereCamera& m, const Vec2& p_vis,
                                                     const Vec2&, double eps) {
  return ToolboxProbes(m, p_vis, eps);
}
inline std::optional<std::array<Analytic, 2>> Probes(const ScaramuzzaCamera& m, const Vec2& p_vis,
                                                     const Vec2&, double eps) {
  return ToolboxProbes(m, p_vis, eps);
}

inline std::optional<std::array<Analytic, 2>> Probes(const FisheyeCamera& m, const Vec2& p_vis,
                                                     const Vec2&, double eps) {
  const auto ray = m.Unproject(p_vis);
  if (!ray) return std::nullopt;
  const Vec3& d = ray->direction;
  const double theta = std::atan2(std::hypot(d.x(), d.y()), d.z());
  const double phi = std::atan2(d.y(), d.x());
  return std::array<Analytic, 2>{FisheyeAt(m.params(), theta * (1.0 - eps), phi),
                                 FisheyeAt(m.params(), theta * (1.0 + eps), phi)};
}

inline std::optional<std::array<Analytic, 2>> Probes(const PerspectiveCamera& m,
                                                     const Vec2& p_vis, const Vec2& centre,
                                                     double eps) {
  const Vec2 offset = p_vis - centre;
  return std::array<Analytic, 2>{PerspectiveAt(m.params(), centre + (1.0 - eps) * offset),
                                 PerspectiveAt(m.params(), centre + (1.0 + eps) * offset)};
}

// --- e. mirror geometry ----------------------------------------------------------------------

// Law of reflection at mirror point m: `in` leaves the pinhole, `out` leaves the mirror
// towards the world, n is the test's own unit normal on the air side.
inline void CheckReflection(const Vec3& in, const Vec3& out, const Vec3& n, const Vec2& px,
                            const InvariantOptions& o, FailureLog& log, InvariantReport& rep) {
  log.Expect(in.dot(n) < 0.0 && out.dot(n) > 0.0, "e. rays on the air side of the mirror",
             [&] { return "px " + Str(px) + ": in.n = " + Str(in.dot(n)) +
                          ", out.n = " + Str(out.dot(n)); });
  const double angle_in = Angle(-in, n);
  const double angle_out = Angle(out, n);
  const double diff = std::abs(angle_in - angle_out);
  rep.max_reflection_rad = std::max(rep.max_reflection_rad, diff);
  log.Expect(diff < o.reflection_tol_rad, "e. angle of incidence == angle of reflection", [&] {
    return "px " + Str(px) + ": " + Str(angle_in) + " vs " + Str(angle_out) + " rad";
  });
  const double triple = std::abs(in.dot(out.cross(n)));
  rep.max_triple_product = std::max(rep.max_triple_product, triple);
  log.Expect(triple < o.coplanarity_tol, "e. in, out and normal coplanar",
             [&] { return "px " + Str(px) + ": triple product " + Str(triple); });
}

inline void CheckMirrorGeometry(const HyperbolicCamera& m, const Vec2& px,
                                const InvariantOptions& o, FailureLog& log,
                                InvariantReport& rep) {
  const auto mirror = m.MirrorPoint(px);
  const auto ray = m.Unproject(px);
  log.Expect(mirror.has_value() == ray.has_value(), "e. MirrorPoint agrees with Unproject",
             [&] { return "px " + Str(px); });
  if (!mirror || !ray) return;
  ++rep.mirror_points;
  const auto& p = m.params();
  const double c = std::sqrt(p.a * p.a + p.b * p.b);
  const Vec3& M = *mirror;
  const double radius = std::hypot(M.x(), M.y());
  // On the upper sheet of (z + c)^2 / a^2 - (x^2 + y^2) / b^2 = 1.
  const double residual =
      std::abs((M.z() + c) * (M.z() + c) / (p.a * p.a) - radius * radius / (p.b * p.b) - 1.0);
  rep.max_surface_residual = std::max(rep.max_surface_residual, residual);
  log.Expect(residual < o.surface_tol && M.z() >= p.a - c - 1e-15, "e. M on the mirror surface",
             [&] { return "px " + Str(px) + ": M " + Str(M) + ", residual " + Str(residual); });
  log.Expect(radius >= p.blind_radius && radius <= p.rim_radius, "e. M within blind..rim",
             [&] { return "px " + Str(px) + ": radius " + Str(radius); });
  // M is on the pinhole ray of px; the pinhole is the second focus F2 = (0, 0, -2c).
  const Vec3 f2(0.0, 0.0, -2.0 * c);
  const Vec2 back(p.pinhole.cx + p.pinhole.fx * (M.x() - f2.x()) / (M.z() - f2.z()),
                  p.pinhole.cy + p.pinhole.fy * (M.y() - f2.y()) / (M.z() - f2.z()));
  log.Expect((back - px).norm() < 1e-9 && (m.pinhole_position() - f2).norm() < 1e-15,
             "e. M on the pinhole ray of its pixel",
             [&] { return "px " + Str(px) + " -> M imaged at " + Str(back); });
  // Normal of the graph z(r) = -c + a sqrt(1 + r^2 / b^2): (z' cos phi, z' sin phi, -1).
  const double slope = p.a * radius / (p.b * p.b * std::sqrt(1.0 + radius * radius / (p.b * p.b)));
  const double phi = std::atan2(M.y(), M.x());
  const Vec3 n = Vec3(slope * std::cos(phi), slope * std::sin(phi), -1.0).normalized();
  const double normal_error = (m.MirrorNormal(M) - n).norm();
  rep.max_normal_error = std::max(rep.max_normal_error, normal_error);
  log.Expect(normal_error < o.normal_tol, "e. MirrorNormal is the surface normal",
             [&] { return "px " + Str(px) + ": " + Str(m.MirrorNormal(M)) + " vs " + Str(n); });
  // The world is seen along F1 -> M, beyond M: the outgoing ray is M / |M|.
  const Vec3 in = (M - f2).normalized();
  const Vec3 out = M.normalized();
  log.Expect((ray->direction - out).norm() < 1e-14 && ray->origin.norm() == 0.0,
             "e. Unproject is the ray F1 -> M",
             [&] { return "px " + Str(px) + ": " + Str(ray->direction) + " vs " + Str(out); });
  CheckReflection(in, out, n, px, o, log, rep);
}

inline void CheckMirrorGeometry(const ConicalCamera& m, const Vec2& px, const InvariantOptions& o,
                                FailureLog& log, InvariantReport& rep) {
  const auto mirror = m.MirrorPoint(px);
  const auto ray = m.Unproject(px);
  log.Expect(mirror.has_value() == ray.has_value(), "e. MirrorPoint agrees with Unproject",
             [&] { return "px " + Str(px); });
  if (!mirror || !ray) return;
  ++rep.mirror_points;
  const auto& p = m.params();
  const Vec3& M = *mirror;
  const double radius = std::hypot(M.x(), M.y());
  const double height = p.base_radius / std::tan(p.half_angle);
  // Signed distance to the cone sqrt(x^2 + y^2) = z tan(tau), metres.
  const double residual =
      std::abs(radius * std::cos(p.half_angle) - M.z() * std::sin(p.half_angle));
  rep.max_surface_residual = std::max(rep.max_surface_residual, residual);
  log.Expect(residual < o.surface_tol && M.z() >= 0.0 && M.z() <= height * (1.0 + 1e-12),
             "e. M on the mirror surface",
             [&] { return "px " + Str(px) + ": M " + Str(M) + ", residual " + Str(residual); });
  log.Expect(radius >= p.blind_radius && radius <= p.base_radius && radius > 0.0,
             "e. M within blind..rim", [&] { return "px " + Str(px) + ": radius " + Str(radius); });
  const Vec3 pinhole(0.0, 0.0, -p.pinhole_distance);
  const Vec2 back(p.pinhole.cx + p.pinhole.fx * M.x() / (M.z() + p.pinhole_distance),
                  p.pinhole.cy + p.pinhole.fy * M.y() / (M.z() + p.pinhole_distance));
  log.Expect((back - px).norm() < 1e-9 && (m.pinhole_position() - pinhole).norm() < 1e-15,
             "e. M on the pinhole ray of its pixel",
             [&] { return "px " + Str(px) + " -> M imaged at " + Str(back); });
  // Normal of the graph z(r) = r / tan(tau): (z' cos phi, z' sin phi, -1), z' = 1 / tan(tau).
  const double phi = std::atan2(M.y(), M.x());
  const double slope = 1.0 / std::tan(p.half_angle);
  const Vec3 n = Vec3(slope * std::cos(phi), slope * std::sin(phi), -1.0).normalized();
  const double normal_error = (m.MirrorNormal(M) - n).norm();
  rep.max_normal_error = std::max(rep.max_normal_error, normal_error);
  log.Expect(normal_error < o.normal_tol, "e. MirrorNormal is the surface normal",
             [&] { return "px " + Str(px) + ": " + Str(m.MirrorNormal(M)) + " vs " + Str(n); });
  log.Expect((ray->origin - M).norm() < 1e-15, "e. Unproject's ray starts on the mirror",
             [&] { return "px " + Str(px) + ": origin " + Str(ray->origin) + ", M " + Str(M); });
  CheckReflection((M - pinhole).normalized(), ray->direction, n, px, o, log, rep);
}

template <class Model>
void CheckMirrorGeometry(const Model&, const Vec2&, const InvariantOptions&, FailureLog&,
                         InvariantReport&) {}

// --- the checks ------------------------------------------------------------------------------

// a. pixel -> ray -> pixel, and e. on the same pixels.
template <class Model>
void CheckPixelRoundTrip(const Model& m, const InvariantOptions& o, FailureLog& log,
                         InvariantReport& rep) {
  std::mt19937 rng(o.seed);
  for (int i = 0; i < o.pixel_samples; ++i) {
    const Vec2 px = RandomPixel(rng, m.image());
    CheckMirrorGeometry(m, px, o, log, rep);
    const auto ray = m.Unproject(px);
    if (!ray) continue;
    ++rep.unprojected_pixels;
    const double unit_error = std::abs(ray->direction.norm() - 1.0);
    rep.max_unit_error = std::max(rep.max_unit_error, unit_error);
    log.Expect(ray->origin.allFinite() && ray->direction.allFinite() && unit_error < o.unit_tol,
               "a. ray finite, unit direction", [&] {
                 return "px " + Str(px) + ": origin " + Str(ray->origin) + ", direction " +
                        Str(ray->direction);
               });
    if constexpr (kIsCentral<Model>) {
      log.Expect(ray->origin.norm() == 0.0, "a. central ray starts at the origin",
                 [&] { return "px " + Str(px) + ": origin " + Str(ray->origin); });
    }
    for (const double t : RayDistances(m, px)) {
      const Vec3 point = ray->At(t);
      const auto back = m.Project(point);
      const double err = back ? (*back - px).norm() : std::numeric_limits<double>::infinity();
      if (back) rep.max_reprojection_px = std::max(rep.max_reprojection_px, err);
      log.Expect(err < o.reprojection_tol_px, "a. Project(Unproject(px).At(t)) == px", [&] {
        return "px " + Str(px) + ", t " + Str(t) + " m -> " +
               (back ? Str(*back) : std::string("nullopt"));
      });
    }
    // Hidden points on the same line may be imaged elsewhere (a fisheye sees behind itself)
    // but never at px: at least 1e-3 px away, or not at all.
    for (const double t : HiddenRayDistances(m, px)) {
      const auto back = m.Project(ray->At(t));
      log.Expect(!back || (*back - px).norm() > 1e-3, "a. hidden points on the ray's line are not imaged at px",
                 [&] { return "px " + Str(px) + ", t " + Str(t) + " m -> " + Str(*back); });
    }
  }
  log.Expect(rep.unprojected_pixels >= o.min_unprojected_pixels, "a. enough pixels unproject",
             [&] { return std::to_string(rep.unprojected_pixels) + " pixels"; });
}

// b. point -> pixel -> ray; c. scale invariance of central models on the same points.
template <class Model>
void CheckPointRoundTrip(const Model& m, const InvariantOptions& o, FailureLog& log,
                         InvariantReport& rep) {
  std::mt19937 rng(o.seed + 1u);
  for (int i = 0; i < o.point_samples; ++i) {
    const Vec3 dir = RandomDirection(rng);
    const double distance = LogUniform(rng, o.point_min_distance_m, o.point_max_distance_m);
    const Vec3 point = distance * dir;
    const auto px = m.Project(point);
    if (!px) continue;
    ++rep.projected_points;
    log.Expect(px->allFinite() && InsideImage(m.image(), *px), "b. projected pixel in the image",
               [&] { return "point " + Str(point) + " -> " + Str(*px); });
    const auto ray = m.Unproject(*px);
    log.Expect(ray.has_value(), "b. the pixel of a projected point unprojects",
               [&] { return "point " + Str(point) + " -> " + Str(*px) + " -> nullopt"; });
    if (!ray) continue;
    const Vec3 w = point - ray->origin;
    const double t = w.dot(ray->direction);
    const double dist = (w - t * ray->direction).norm();
    rep.max_ray_distance_m = std::max(rep.max_ray_distance_m, dist);
    const double t_min = MirrorDistance(m, *px);  // beyond the mirror point
    log.Expect(t > t_min * (1.0 - 1e-9) && t > 0.0 && dist < o.ray_distance_tol_m,
               "b. point on the ray of its pixel, beyond its origin and the mirror", [&] {
      return "point " + Str(point) + " -> " + Str(*px) + ": t " + Str(t) + ", distance " +
             Str(dist) + " m";
    });
    if constexpr (kIsCentral<Model>) {
      // A central camera images a direction: scaling a point seen beyond any mirror keeps its
      // pixel, out to the largest magnitudes a double holds without overflow of the input.
      if (distance < 1.0) continue;
      for (const double k : {1e3, 1e30, 1e100, 1e154, 1e155, 1e200, 1e300}) {
        const auto far = m.Project(point * k);
        const double err = far ? (*far - *px).norm() : std::numeric_limits<double>::infinity();
        if (far) rep.max_scale_px = std::max(rep.max_scale_px, err);
        log.Expect(err < o.reprojection_tol_px, "c. Project(k P) == Project(P), k up to 1e300",
                   [&] {
                     return "point " + Str(point) + " -> " + Str(*px) + ", k " + Str(k) + " -> " +
                            (far ? Str(*far) : std::string("nullopt"));
                   });
      }
      if constexpr (!kHasMirror<Model>) {
        for (const double k : {1e-3, 1e-100, 1e-250}) {
          const auto near = m.Project(point * k);
          const double err =
              near ? (*near - *px).norm() : std::numeric_limits<double>::infinity();
          if (near) rep.max_scale_px = std::max(rep.max_scale_px, err);
          log.Expect(err < o.reprojection_tol_px, "c. Project(k P) == Project(P), k down to 1e-250",
                     [&] {
                       return "point " + Str(point) + ", k " + Str(k) + " -> " +
                              (near ? Str(*near) : std::string("nullopt"));
                     });
        }
      }
    }
  }
  log.Expect(rep.projected_points >= o.min_projected_points, "b. enough points project",
             [&] { return std::to_string(rep.projected_points) + " points"; });
}

// c. never NaN, and nullopt where nothing can be imaged.
template <class Model>
void CheckNeverNaN(const Model& m, const InvariantOptions& o, FailureLog& log) {
  const ImageSize& image = m.image();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double big = std::numeric_limits<double>::max();

  auto check_project = [&](const Vec3& p, bool must_be_null, const char* what) {
    const auto px = m.Project(p);
    log.Expect(!px || (px->allFinite() && InsideImage(image, *px)),
               "c. Project returns a finite pixel in the image or nullopt",
               [&] { return std::string(what) + " " + Str(p) + " -> " + Str(*px); });
    log.Expect(!(must_be_null && px), "c. Project rejects it",
               [&] { return std::string(what) + " " + Str(p) + " -> " + Str(*px); });
  };
  auto check_unproject = [&](const Vec2& px, bool must_be_null, const char* what) {
    const auto ray = m.Unproject(px);
    log.Expect(!ray || (ray->origin.allFinite() && ray->direction.allFinite() &&
                        std::abs(ray->direction.norm() - 1.0) < o.unit_tol),
               "c. Unproject returns a finite unit ray or nullopt", [&] {
                 return std::string(what) + " " + Str(px) + " -> " + Str(ray->origin) + " + t " +
                        Str(ray->direction);
               });
    log.Expect(!(must_be_null && ray), "c. Unproject rejects it",
               [&] { return std::string(what) + " " + Str(px) + " -> " + Str(ray->direction); });
  };

  // Non-finite input in every component, next to an ordinary visible point / pixel.
  std::optional<Vec2> visible_px;
  std::mt19937 rng(o.seed + 2u);
  for (int i = 0; i < 100000 && !visible_px; ++i) {
    const Vec2 px = RandomPixel(rng, image);
    if (m.Unproject(px)) visible_px = px;
  }
  log.Expect(visible_px.has_value(), "c. some pixel unprojects", [] { return std::string(); });
  if (!visible_px) return;
  const Vec3 visible_point = m.Unproject(*visible_px)->At(RayDistances(m, *visible_px).back());
  for (const double bad : {nan, inf, -inf}) {
    for (int k = 0; k < 3; ++k) {
      Vec3 p = visible_point;
      p[k] = bad;
      check_project(p, true, "non-finite point");
    }
    check_project(Vec3::Constant(bad), true, "non-finite point");
    for (int k = 0; k < 2; ++k) {
      Vec2 px = *visible_px;
      px[k] = bad;
      check_unproject(px, true, "non-finite pixel");
    }
    check_unproject(Vec2::Constant(bad), true, "non-finite pixel");
  }
  check_project(Vec3::Zero(), true, "the origin");

  // Pixels outside the image, including the excluded far edges W - 0.5 and H - 0.5.
  const double w = image.width;
  const double h = image.height;
  const Vec2 mid = *visible_px;
  for (const Vec2& px :
       {Vec2(-0.5 - 1e-9, mid.y()), Vec2(w - 0.5, mid.y()), Vec2(mid.x(), -0.5 - 1e-9),
        Vec2(mid.x(), h - 0.5), Vec2(-1e6, -1e6), Vec2(w + 1e6, mid.y()), Vec2(mid.x(), -1e9),
        Vec2(1e300, 1e300), Vec2(-1e300, mid.y()), Vec2(big, big), Vec2(-big, -big),
        Vec2(w * 3.0, h * 3.0)}) {
    check_unproject(px, true, "pixel outside the image");
  }

  // Wild but finite inputs: pixels around the image, points of any magnitude and sign.
  std::uniform_real_distribution<double> wide_u(-3.0 * w, 4.0 * w);
  std::uniform_real_distribution<double> wide_v(-3.0 * h, 4.0 * h);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  std::uniform_int_distribution<int> pick(0, 9);
  for (int i = 0; i < 4000; ++i) {
    const double u = wide_u(rng);
    const double v = wide_v(rng);
    const Vec2 px(u, v);
    check_unproject(px, !InsideImage(image, px), "wide pixel");
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const int choice = pick(rng);
      const double magnitude = std::pow(10.0, exponent(rng));
      p[k] = choice == 0 ? 0.0 : choice == 1 ? big : (choice % 2 ? 1.0 : -1.0) * magnitude;
    }
    check_project(p, false, "wild point");
  }
  // Points on the axis, above and below: only finiteness is required here (perspective and
  // fisheye see +z, the hyperbolic mirror sees -z, the conical mirror neither: check d).
  for (const double z : {-20.0, -1.0, -1e-3, 1e-3, 1.0, 20.0}) {
    check_project(Vec3(0.0, 0.0, z), false, "axis point");
  }
}

// d. one boundary crossing: p_vis unprojects, p_inv (within boundary_gap_px) does not.
template <class Model>
void CheckBoundary(const Model& m, const Vec2& centre, const Vec2& p_vis, const Vec2& p_inv,
                   const InvariantOptions& o, FailureLog& log, InvariantReport& rep) {
  const auto ray = m.Unproject(p_vis);
  if (!ray) return;  // cannot happen: the bisection keeps p_vis visible
  // The ray of the last visible pixel is imaged, at that pixel.
  for (const double t : RayDistances(m, p_vis)) {
    const auto back = m.Project(ray->At(t));
    const double err = back ? (*back - p_vis).norm() : std::numeric_limits<double>::infinity();
    log.Expect(err < o.reprojection_tol_px, "d. ray of the last visible pixel is imaged there",
               [&] {
                 return "px " + Str(p_vis) + ", t " + Str(t) + " -> " +
                        (back ? Str(*back) : std::string("nullopt"));
               });
  }
  // The conical mirror's apex: the pixel of the axis itself sees nothing.
  if constexpr (std::is_same_v<Model, ConicalCamera>) {
    if ((p_vis - centre).norm() < 1e-6) {
      ++rep.boundaries["axis"];
      log.Expect(!m.Unproject(centre), "d. the apex pixel does not unproject",
                 [&] { return "centre " + Str(centre); });
      for (const double z : {-1.0, 0.01, 0.5, 3.0}) {
        log.Expect(!m.Project(Vec3(0.0, 0.0, z)), "d. points on the axis are not imaged",
                   [&] { return "z " + Str(z); });
      }
      return;
    }
  }
  const auto probes = Probes(m, p_vis, centre, o.probe_offset);
  log.Expect(probes.has_value(), "d. probes from the last visible pixel",
             [&] { return "px " + Str(p_vis); });
  if (!probes) return;
  const Analytic& lo = (*probes)[0];
  const Analytic& hi = (*probes)[1];
  log.Expect(lo.visible() != hi.visible(),
             "d. Unproject's boundary is a boundary of the documented geometry", [&] {
               return "px " + Str(p_vis) + " / " + Str(p_inv) + ": probes at " + Str(lo.pixel) +
                      " [" + lo.region + (lo.in_image ? "" : " outside") + "] and " +
                      Str(hi.pixel) + " [" + hi.region + (hi.in_image ? "" : " outside") + "]";
             });
  if (lo.visible() == hi.visible()) return;
  const Analytic& inner = lo.visible() ? lo : hi;
  const Analytic& outer = lo.visible() ? hi : lo;
  std::string kind = outer.region;
  if (!outer.in_image) kind = kind.empty() ? "image border" : kind + "+image border";
  ++rep.boundaries[kind];
  // The probe outside lies on the side where the walk found no ray.
  log.Expect((outer.pixel - p_vis).dot(p_inv - p_vis) > 0.0,
             "d. the invisible side agrees with Unproject's", [&] {
               return "px " + Str(p_vis) + ", outer probe " + Str(outer.pixel) + " (" + kind + ")";
             });
  const auto in_px = m.Project(inner.point);
  const double err = in_px ? (*in_px - inner.pixel).norm() : std::numeric_limits<double>::infinity();
  if (in_px) rep.max_probe_pixel_px = std::max(rep.max_probe_pixel_px, err);
  log.Expect(err < o.probe_pixel_tol_px, "d. point just inside the boundary is imaged", [&] {
    return kind + " at px " + Str(p_vis) + ": point " + Str(inner.point) + " expected at " +
           Str(inner.pixel) + ", got " + (in_px ? Str(*in_px) : std::string("nullopt"));
  });
  const auto out_px = m.Project(outer.point);
  log.Expect(!out_px, "d. point just outside the boundary is not imaged", [&] {
    return kind + " at px " + Str(p_vis) + ": point " + Str(outer.point) + " (would be at " +
           Str(outer.pixel) + ") -> " + Str(*out_px);
  });
}

// d. radial walks from the principal point across every boundary.
template <class Model>
void CheckBoundaries(const Model& m, const InvariantOptions& o, FailureLog& log,
                     InvariantReport& rep) {
  const ImageSize& image = m.image();
  const Vec2 centre = WalkCentre(m);
  for (int i = 0; i < o.radial_walks; ++i) {
    const double alpha = 2.0 * core::kPi * (i + 0.37) / o.radial_walks;
    const Vec2 w(std::cos(alpha), std::sin(alpha));
    auto visible = [&](double s) { return m.Unproject(centre + s * w).has_value(); };
    double prev_s = 0.0;
    bool prev_visible = visible(0.0);
    for (int k = 1;; ++k) {
      const double s = k * o.walk_step_px;
      const Vec2 px = centre + s * w;
      const bool vis = visible(s);
      if (vis != prev_visible) {
        double s_vis = prev_visible ? prev_s : s;
        double s_inv = prev_visible ? s : prev_s;
        for (int it = 0; it < 100 && std::abs(s_vis - s_inv) > o.boundary_gap_px; ++it) {
          const double mid = 0.5 * (s_vis + s_inv);
          (visible(mid) ? s_vis : s_inv) = mid;
        }
        CheckBoundary(m, centre, centre + s_vis * w, centre + s_inv * w, o, log, rep);
      }
      if (px.x() < -1.5 || px.x() > image.width + 0.5 || px.y() < -1.5 ||
          px.y() > image.height + 0.5) {
        break;
      }
      prev_s = s;
      prev_visible = vis;
    }
  }
  for (const auto& kind : o.expected_boundaries) {
    log.Expect(rep.boundaries.count(kind) > 0, "d. the walks cross every expected boundary",
               [&] { return "no \"" + kind + "\" boundary was crossed"; });
  }
}

}  // namespace detail

// Runs checks a-e on one camera; returns what was measured (also printed, one line).
template <class Model>
InvariantReport ExpectCameraInvariants(const Model& camera, const InvariantOptions& options) {
  InvariantReport rep;
  {
    detail::FailureLog log(options.name);
    detail::CheckPixelRoundTrip(camera, options, log, rep);
    detail::CheckPointRoundTrip(camera, options, log, rep);
    detail::CheckNeverNaN(camera, options, log);
    detail::CheckBoundaries(camera, options, log, rep);
  }
  std::ostringstream kinds;
  for (const auto& [kind, count] : rep.boundaries) kinds << " " << kind << "=" << count;
  std::printf(
      "[ invariants ] %s: a %d px, max reproj %.2e px, max |d|-1 %.2e; b %d pts, max ray dist "
      "%.2e m; c max scale diff %.2e px; d boundaries%s, max probe diff %.2e px; e %d mirror "
      "pts, max angle diff %.2e rad, triple %.2e, surface %.2e, normal %.2e\n",
      options.name.c_str(), rep.unprojected_pixels, rep.max_reprojection_px, rep.max_unit_error,
      rep.projected_points, rep.max_ray_distance_m, rep.max_scale_px, kinds.str().c_str(),
      rep.max_probe_pixel_px, rep.mirror_points, rep.max_reflection_rad, rep.max_triple_product,
      rep.max_surface_residual, rep.max_normal_error);
  return rep;
}

// The same checks through the Camera value type, dispatched to the wrapped model.
inline InvariantReport ExpectCameraInvariants(const Camera& camera,
                                              const InvariantOptions& options) {
  return std::visit([&](const auto& m) { return ExpectCameraInvariants(m, options); },
                    camera.model());
}

}  // namespace omnisim::optics::testing
