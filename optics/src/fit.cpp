#include "omnisim/optics/fit.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "omnisim/core/math.h"

namespace omnisim::optics {
namespace {

constexpr double kFarMargin = 64.0;  // pixels added round the image when measuring

struct Sample {
  Vec2 px;
  Vec3 dir;  // unit, source frame, seen from the sensor origin
};

bool IsMirror(const Camera& c) {
  return std::holds_alternative<HyperbolicCamera>(c.model()) || std::holds_alternative<ConicalCamera>(c.model());
}

// The viewpoint of the fitted central model in the source's sensor frame: the origin (the
// conical mirror's apex), or for the non-central conical mirror possibly the centre of its
// viewpoint circle (FitToolboxModel tries both and keeps the better).
thread_local bool use_circle_centre = false;
Vec3 Viewpoint(const Camera& source) {
  const auto circle = source.viewpoint_circle();
  return circle && use_circle_centre ? circle->centre : Vec3::Zero();
}

// The directions a pixel's ray gives the fit: its own (central cameras), or those of the points
// 0.5, 2 and 10 m along it seen from the viewpoint.
void Directions(const Camera& source, const Ray& ray, const Vec3& viewpoint, std::vector<Vec3>* out) {
  out->clear();
  if (source.is_central()) {
    out->push_back(ray.direction);
    return;
  }
  for (const double distance : {0.5, 2.0, 10.0}) out->push_back((ray.At(distance) - viewpoint).normalized());
}

std::vector<Sample> MakeSamples(const Camera& source) {
  const ImageSize& image = source.image();
  const double step = std::max(1.0, std::sqrt(static_cast<double>(image.width) * image.height / 8000.0));
  const Vec3 viewpoint = Viewpoint(source);
  std::vector<Sample> samples;
  std::vector<Vec3> dirs;
  for (double v = 0.5 * step; v < image.height - 0.5; v += step) {
    for (double u = 0.5 * step; u < image.width - 0.5; u += step) {
      const auto ray = source.Unproject(Vec2(u, v));
      if (!ray) continue;
      Directions(source, *ray, viewpoint, &dirs);
      for (const Vec3& d : dirs) samples.push_back({Vec2(u, v), d});
    }
  }
  return samples;
}

// The smallest and largest angle from the target's axis (+z, or -z for scaramuzza) of every
// pixel's directions, turned into the target's frame.
std::pair<double, double> FieldOf(const Camera& source, const Eigen::Matrix3d& r, bool minus_z) {
  double lo = core::kPi, hi = 0.0;
  const ImageSize& image = source.image();
  const Vec3 viewpoint = Viewpoint(source);
  std::vector<Vec3> dirs;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const auto ray = source.Unproject(Vec2(u, v));
      if (!ray) continue;
      Directions(source, *ray, viewpoint, &dirs);
      for (const Vec3& dir : dirs) {
        const Vec3 d = r * dir;
        const double theta = std::atan2(std::hypot(d.x(), d.y()), minus_z ? -d.z() : d.z());
        lo = std::min(lo, theta);
        hi = std::max(hi, theta);
      }
    }
  }
  if (hi <= 0.0) throw std::runtime_error("the camera sees nothing: there is nothing to fit");
  const double margin = 0.25 * core::kDegToRad;
  return {lo < 0.5 * core::kDegToRad ? 0.0 : std::max(0.0, lo - margin), std::min(hi + margin, core::kPi - 1e-6)};
}

// Levenberg-Marquardt with a numeric Jacobian; f gives the residuals or nullopt where the
// parameters are invalid.
using Residuals = std::function<std::optional<Eigen::VectorXd>(const Eigen::VectorXd&)>;

Eigen::VectorXd LevenbergMarquardt(const Residuals& f, Eigen::VectorXd x, int iterations = 200) {
  auto r = f(x);
  if (!r) throw std::runtime_error("the fit's starting point is not a valid model");
  double cost = r->squaredNorm();
  double lambda = 1e-3;
  const Eigen::Index n = x.size();
  for (int it = 0; it < iterations; ++it) {
    Eigen::MatrixXd j(r->size(), n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double h = 1e-7 * (std::abs(x[k]) + 1e-3);
      Eigen::VectorXd xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const auto rp = f(xp);
      const auto rm = f(xm);
      if (rp && rm) {
        j.col(k) = (*rp - *rm) / (2.0 * h);
      } else if (rp) {
        j.col(k) = (*rp - *r) / h;
      } else if (rm) {
        j.col(k) = (*r - *rm) / h;
      } else {
        j.col(k).setZero();
      }
    }
    const Eigen::MatrixXd a = j.transpose() * j;
    const Eigen::VectorXd g = j.transpose() * *r;
    bool improved = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd damped = a;
      damped.diagonal() += lambda * a.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd dx = -damped.ldlt().solve(g);
      const Eigen::VectorXd xn = x + dx;
      const auto rn = f(xn);
      if (rn && rn->squaredNorm() < cost) {
        const double gain = cost - rn->squaredNorm();
        x = xn;
        r = rn;
        cost = rn->squaredNorm();
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = true;
        if (gain < 1e-14 * (cost + 1e-30)) return x;
        break;
      }
      lambda *= 4.0;
    }
    if (!improved) break;
  }
  return x;
}

// --- the target models' raw projections (no field or image checks), for the fits --------

std::optional<Vec2> UnifiedRaw(const Eigen::VectorXd& q, const Vec3& d) {
  // q = fx, fy, cx, cy, xi, k1, k2, p1, p2
  const double denom = d.z() + q[4];
  if (!(denom > 1e-9)) return std::nullopt;
  const double mx = d.x() / denom, my = d.y() / denom;
  const double r2 = mx * mx + my * my;
  const double radial = 1.0 + q[5] * r2 + q[6] * r2 * r2;
  const double xd = mx * radial + 2.0 * q[7] * mx * my + q[8] * (r2 + 2.0 * mx * mx);
  const double yd = my * radial + q[7] * (r2 + 2.0 * my * my) + 2.0 * q[8] * mx * my;
  return Vec2(q[0] * xd + q[2], q[1] * yd + q[3]);
}

std::optional<Vec2> KannalaBrandtRaw(const Eigen::VectorXd& q, const Vec3& d) {
  // q = fx, fy, cx, cy, k1, k2, k3, k4
  const double rho = std::hypot(d.x(), d.y());
  const double t = std::atan2(rho, d.z());
  const double t2 = t * t;
  const double td = t * (1.0 + t2 * (q[4] + t2 * (q[5] + t2 * (q[6] + t2 * q[7]))));
  const double c = rho > 0.0 ? d.x() / rho : 1.0, s = rho > 0.0 ? d.y() / rho : 0.0;
  return Vec2(q[2] + q[0] * td * c, q[3] + q[1] * td * s);
}

using Raw = std::optional<Vec2> (*)(const Eigen::VectorXd&, const Vec3&);

Residuals MakeResiduals(const std::vector<Sample>& samples, const Eigen::Matrix3d& r, Raw raw,
                        std::function<bool(const Eigen::VectorXd&)> valid) {
  return [&samples, r, raw, valid](const Eigen::VectorXd& q) -> std::optional<Eigen::VectorXd> {
    if (!valid(q)) return std::nullopt;
    Eigen::VectorXd out(2 * samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const auto px = raw(q, r * samples[i].dir);
      if (!px || !px->allFinite()) return std::nullopt;
      out.segment<2>(2 * i) = *px - samples[i].px;
    }
    return out;
  };
}

// A focal length to start from: the median of |px - centre| / g(theta) over the samples.
double StartFocal(const std::vector<Sample>& samples, const Eigen::Matrix3d& r, const Vec2& centre,
                  const std::function<double(double)>& g) {
  std::vector<double> f;
  for (const Sample& s : samples) {
    const Vec3 d = r * s.dir;
    const double t = std::atan2(std::hypot(d.x(), d.y()), d.z());
    const double gt = g(t);
    const double rad = (s.px - centre).norm();
    if (gt > 1e-3 && rad > 1.0) f.push_back(rad / gt);
  }
  if (f.empty()) return 100.0;
  std::nth_element(f.begin(), f.begin() + f.size() / 2, f.end());
  return f[f.size() / 2];
}

double PolyEval(const std::vector<double>& c, double x) {
  double y = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) y = y * x + *it;
  return y;
}

// The same camera with its image grown by `m` pixels on every side (pixel coordinates shifted
// by m), so that a fitted model's pixels just outside the image are still measured.
Camera Grown(const Camera& camera, double m) {
  return std::visit(
      [m](const auto& model) -> Camera {
        using M = std::decay_t<decltype(model)>;
        auto p = model.params();
        const int grow = static_cast<int>(m);
        p.image.width += 2 * grow;
        p.image.height += 2 * grow;
        if constexpr (std::is_same_v<M, ScaramuzzaCamera>) {
          p.xc += m;
          p.yc += m;
        } else if constexpr (std::is_same_v<M, FisheyeCamera>) {
          p.u0 += m;
          p.v0 += m;
        } else {
          p.pinhole.cx += m;
          p.pinhole.cy += m;
        }
        if constexpr (std::is_same_v<M, ScaramuzzaCamera> || std::is_same_v<M, UnifiedCamera> ||
                      std::is_same_v<M, KannalaBrandtCamera> || std::is_same_v<M, DoubleSphereCamera> ||
                      std::is_same_v<M, FisheyeCamera> || std::is_same_v<M, PerspectiveCamera>) {
          if (M::Validate(p)) return Camera(model);  // cannot grow it: measure as it is
          return Camera(M(p));
        } else {
          return Camera(model);
        }
      },
      camera.model());
}

FitReport Measure(const std::vector<Sample>& samples, const Camera& target, const Eigen::Matrix3d& r) {
  const Camera grown = Grown(target, kFarMargin);
  FitReport rep;
  double sum = 0.0;
  int missed = 0;
  for (const Sample& s : samples) {
    const auto px = grown.Project(r * s.dir);
    if (!px) {
      ++missed;
      continue;
    }
    const double e = (*px - Vec2(kFarMargin, kFarMargin) - s.px).norm();
    sum += e * e;
    rep.max_px = std::max(rep.max_px, e);
    ++rep.samples;
  }
  rep.rms_px = rep.samples > 0 ? std::sqrt(sum / rep.samples) : 0.0;
  if (missed > 0) {
    rep.method += std::to_string(missed) + " sample(s) outside the fitted model's field; ";
    rep.max_px = std::numeric_limits<double>::infinity();
  }
  return rep;
}

std::string Describe(const std::vector<Sample>& samples, const Camera& source) {
  if (source.is_central()) return std::to_string(samples.size()) + " samples of " + std::string(source.model_name()) + " rays";
  const Vec3 v = Viewpoint(source);
  if (v.norm() == 0.0) {
    return std::to_string(samples.size()) + " samples of " + std::string(source.model_name()) +
           " rays at 0.5, 2 and 10 m, seen from the sensor origin (the apex): the fitted camera's viewpoint";
  }
  char text[200];
  std::snprintf(text, sizeof text,
                " rays at 0.5, 2 and 10 m, seen from the centre of its viewpoint circle, (%.6g, %.6g, %.6g) m in its "
                "sensor frame: the fitted camera's viewpoint",
                v.x(), v.y(), v.z());
  return std::to_string(samples.size()) + " samples of " + std::string(source.model_name()) + text;
}

FitResult FitUnified(const Camera& source, const std::vector<Sample>& samples, const Eigen::Matrix3d& r,
                     double min_theta, double max_theta) {
  const Vec2 c = source.principal_point();
  const bool mirror = IsMirror(source);
  const auto valid = [](const Eigen::VectorXd& q) { return q[0] > 0.0 && q[1] != 0.0 && q[4] >= 0.0 && q[4] < 50.0; };
  const Residuals f = MakeResiduals(samples, r, UnifiedRaw, valid);
  Eigen::VectorXd best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const double xi0 : {0.2, 0.8, 1.5}) {
    const double focal = StartFocal(samples, r, c, [xi0](double t) { return std::sin(t) / (std::cos(t) + xi0); });
    Eigen::VectorXd q(9);
    q << focal, mirror ? -focal : focal, c.x(), c.y(), xi0, 0.0, 0.0, 0.0, 0.0;
    if (!f(q)) continue;
    // First without distortion, then with it.
    const Residuals f5 = [&](const Eigen::VectorXd& s) {
      Eigen::VectorXd full = q;
      full.head<5>() = s;
      return f(full);
    };
    q.head<5>() = LevenbergMarquardt(f5, q.head<5>());
    q = LevenbergMarquardt(f, q);
    const auto res = f(q);
    if (res && res->squaredNorm() < best_cost) {
      best_cost = res->squaredNorm();
      best = q;
    }
  }
  if (best.size() == 0) throw std::runtime_error("the unified fit found no valid start");
  UnifiedCamera::Params p;
  p.image = source.image();
  p.pinhole = {best[0], best[1], best[2], best[3]};
  p.xi = best[4];
  p.k1 = best[5];
  p.k2 = best[6];
  p.p1 = best[7];
  p.p2 = best[8];
  p.min_theta = min_theta;
  p.max_theta = std::min(max_theta, UnifiedCamera::ThetaLimit(p.xi) - 1e-4);
  if (UnifiedCamera::Validate(p)) {
    // The fitted distortion folds inside the samples' field: keep the largest field on which it
    // is one-to-one (the samples beyond it are reported as outside the field).
    double lo = p.min_theta + 1e-3, hi = p.max_theta;
    for (int i = 0; i < 50; ++i) {
      p.max_theta = 0.5 * (lo + hi);
      (UnifiedCamera::Validate(p) ? hi : lo) = p.max_theta;
    }
    p.max_theta = lo;
  }
  if (auto e = UnifiedCamera::Validate(p)) throw std::runtime_error("the fitted unified model is invalid: " + e->Message());
  Camera out{UnifiedCamera(p)};
  FitReport rep = Measure(samples, out, r);
  rep.method = rep.method + "unified (xi, fx, fy, cx, cy, k1, k2, p1, p2; s = 0) by Levenberg-Marquardt over " +
               Describe(samples, source);
  return {out, rep};
}

FitResult FitKannalaBrandt(const Camera& source, const std::vector<Sample>& samples, const Eigen::Matrix3d& r,
                           double min_theta, double max_theta) {
  const Vec2 c = source.principal_point();
  const auto valid = [](const Eigen::VectorXd& q) { return q[0] > 0.0 && q[1] > 0.0; };
  const Residuals f = MakeResiduals(samples, r, KannalaBrandtRaw, valid);
  const double focal = StartFocal(samples, r, c, [](double t) { return t; });
  Eigen::VectorXd q(8);
  q << focal, focal, c.x(), c.y(), 0.0, 0.0, 0.0, 0.0;
  q = LevenbergMarquardt(f, q);
  KannalaBrandtCamera::Params p;
  p.image = source.image();
  p.pinhole = {q[0], q[1], q[2], q[3]};
  p.k1 = q[4];
  p.k2 = q[5];
  p.k3 = q[6];
  p.k4 = q[7];
  p.min_theta = min_theta;
  p.max_theta = max_theta;
  if (auto e = KannalaBrandtCamera::Validate(p)) {
    throw std::runtime_error("the fitted kannala_brandt model is invalid: " + e->Message());
  }
  Camera out{KannalaBrandtCamera(p)};
  FitReport rep = Measure(samples, out, r);
  rep.method = rep.method + "kannala_brandt (fx, fy, cx, cy, k1..k4) by Levenberg-Marquardt over " +
               Describe(samples, source);
  return {out, rep};
}

// Least squares of a polynomial in x (scaled by `scale` for conditioning) through (x, y); the
// powers listed (e.g. 0, 2, 3, 4: OCamCalib's forward polynomial has no linear term).
std::vector<double> FitPolynomial(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<int>& powers, double scale) {
  Eigen::MatrixXd a(x.size(), powers.size());
  Eigen::VectorXd b(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t k = 0; k < powers.size(); ++k) a(i, k) = std::pow(x[i] / scale, powers[k]);
    b[i] = y[i];
  }
  const Eigen::VectorXd s = a.colPivHouseholderQr().solve(b);
  std::vector<double> out(static_cast<std::size_t>(powers.back()) + 1, 0.0);
  for (std::size_t k = 0; k < powers.size(); ++k) out[powers[k]] = s[k] / std::pow(scale, powers[k]);
  return out;
}

FitResult FitScaramuzza(const Camera& source, const std::vector<Sample>& samples, const Eigen::Matrix3d& r,
                        double min_theta, double max_theta) {
  ScaramuzzaCamera::Params p;
  p.image = source.image();
  const Vec2 c = source.principal_point();
  p.xc = c.y();
  p.yc = c.x();
  // The rows' scale: the lens's beta, or fy / fx.
  p.c = 1.0;
  if (const auto* fe = std::get_if<FisheyeCamera>(&source.model())) p.c = fe->params().beta;
  std::visit(
      [&p](const auto& m) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(m)>, FisheyeCamera> &&
                      !std::is_same_v<std::decay_t<decltype(m)>, ScaramuzzaCamera>) {
          p.c = std::abs(m.params().pinhole.fy / m.params().pinhole.fx);
        }
      },
      source.model());
  // f(rho) = rho z / sqrt(x^2 + y^2) of each sample, in OCamCalib's frame.
  std::vector<double> rho, f;
  double rho_max = 1.0;
  for (const Sample& s : samples) {
    const Vec3 d = r * s.dir;
    const double norm = std::hypot(d.x(), d.y());
    const double x = (s.px.y() - p.xc) / p.c, y = s.px.x() - p.yc;
    const double rr = std::hypot(x, y);
    if (norm < 1e-9 || rr < 1e-6) continue;
    rho.push_back(rr);
    f.push_back(rr * d.z() / norm);
    rho_max = std::max(rho_max, rr);
  }
  // OCamCalib's usual degree 4 first; a higher one where it does better.
  FitResult best{source, {}};
  double best_rms = std::numeric_limits<double>::infinity();
  for (const int degree : {4, 5, 6}) {
    std::vector<int> powers = {0};
    for (int k = 2; k <= degree; ++k) powers.push_back(k);
    ScaramuzzaCamera::Params q = p;
    q.pol = FitPolynomial(rho, f, powers, rho_max);
    q.min_theta = min_theta;
    q.max_theta = max_theta;
    if (ScaramuzzaCamera::Validate(q)) continue;
    Camera camera{ScaramuzzaCamera(q)};
    FitReport rep = Measure(samples, camera, r);
    if (rep.rms_px < best_rms - 1e-3 && std::isfinite(rep.max_px)) {
      best_rms = rep.rms_px;
      best = {camera, rep};
    }
  }
  if (!std::isfinite(best_rms)) throw std::runtime_error("no scaramuzza polynomial of degree 4 to 6 fits");
  // The inverse polynomial, as OCamCalib's world2cam uses it: rho(t), t = atan(z / norm).
  ScaramuzzaCamera::Params q = std::get<ScaramuzzaCamera>(best.camera.model()).params();
  const ScaramuzzaCamera exact(q);
  std::vector<double> ts, rs;
  for (int i = 0; i <= 400; ++i) {
    const double theta = q.min_theta + (q.max_theta - q.min_theta) * i / 400.0;
    const auto radius = exact.RadiusAt(theta);
    if (!radius) continue;
    ts.push_back(theta - core::kPi / 2.0);  // atan(-cos(theta) / sin(theta))
    rs.push_back(*radius);
  }
  double inv_err = 0.0;
  for (int degree = 4; degree <= 16; ++degree) {
    std::vector<int> powers;
    for (int k = 0; k <= degree; ++k) powers.push_back(k);
    q.invpol = FitPolynomial(ts, rs, powers, 1.0);
    inv_err = 0.0;
    for (std::size_t i = 0; i < ts.size(); ++i) inv_err = std::max(inv_err, std::abs(PolyEval(q.invpol, ts[i]) - rs[i]));
    if (inv_err < 0.01) break;
  }
  Camera out{ScaramuzzaCamera(q)};
  FitReport rep = Measure(samples, out, r);
  char line[160];
  std::snprintf(line, sizeof line, "; inverse polynomial of degree %zu, within %.3g px of the exact inverse",
                q.invpol.size() - 1, inv_err);
  rep.method = rep.method + "scaramuzza (forward polynomial of degree " + std::to_string(q.pol.size() - 1) +
               ", linear least squares about the principal point, c = row scale, d = e = 0) over " +
               Describe(samples, source) + line;
  return {out, rep};
}

}  // namespace

Eigen::Matrix3d FitFrame(const Camera& source, const std::string& model) {
  const bool mirror = IsMirror(source);
  const bool from_ocam = std::holds_alternative<ScaramuzzaCamera>(source.model());
  Eigen::Matrix3d swap_flip;  // OpenCV frame <-> OCamCalib's: (x, y, z) -> (y, x, -z)
  swap_flip << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  if (model == "scaramuzza") {
    if (from_ocam) return Eigen::Matrix3d::Identity();
    if (mirror) {
      Eigen::Matrix3d m;
      m << 0, 1, 0, 1, 0, 0, 0, 0, 1;
      return m;
    }
    return swap_flip;
  }
  if (from_ocam) return swap_flip;
  if (mirror) {
    return model == "unified" ? Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal())
                              : Eigen::Matrix3d(Eigen::Vector3d(1, 1, -1).asDiagonal());
  }
  return Eigen::Matrix3d::Identity();
}

FitResult FitOnce(const Camera& source, const std::string& model);

FitResult FitToolboxModel(const Camera& source, const std::string& model) {
  use_circle_centre = false;
  if (source.is_central()) return FitOnce(source, model);
  std::optional<FitResult> best;
  std::string error;
  for (const bool centre : {false, true}) {
    use_circle_centre = centre;
    try {
      FitResult r = FitOnce(source, model);
      const auto key = [](const FitReport& f) { return std::make_pair(!std::isfinite(f.max_px), f.rms_px); };
      if (!best || key(r.report) < key(best->report)) best = std::move(r);
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  use_circle_centre = false;
  if (!best) throw std::runtime_error(error);
  return *best;
}

FitResult FitOnce(const Camera& source, const std::string& model) {
  const Eigen::Matrix3d r = FitFrame(source, model);
  const std::vector<Sample> samples = MakeSamples(source);
  if (samples.size() < 50) throw std::runtime_error("the camera sees too few pixels to fit a model");
  const auto [min_theta, max_theta] = FieldOf(source, r, model == "scaramuzza");
  if (model == "unified") return FitUnified(source, samples, r, min_theta, max_theta);
  if (model == "kannala_brandt") return FitKannalaBrandt(source, samples, r, min_theta, max_theta);
  if (model == "scaramuzza") return FitScaramuzza(source, samples, r, min_theta, max_theta);
  throw std::invalid_argument("FitToolboxModel: cannot fit '" + model + "'");
}

FitReport MeasureFit(const Camera& source, const Camera& target, const Eigen::Matrix3d& target_R_source) {
  const std::vector<Sample> samples = MakeSamples(source);
  FitReport rep = Measure(samples, target, target_R_source);
  rep.method = rep.method + "measured over " + Describe(samples, source);
  return rep;
}

}  // namespace omnisim::optics
