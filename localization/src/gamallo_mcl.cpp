#include "omnisim/localization/gamallo_mcl.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

// Standard normal from two 53-bit uniforms (Box-Muller): the same numbers on every library.
double Gaussian(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * core::kPi * u2);
}

double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

std::optional<core::ParamError> MclOptions::Validate() const {
  using core::ParamError;
  auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (particles < 10) return ParamError{"particles", "must be >= 10"};
  if (!positive(sigma_px)) return ParamError{"sigma_px", "must be > 0 (pixels)"};
  if (!(outlier_share > 0.0 && outlier_share < 1.0)) return ParamError{"outlier_share", "must lie in (0, 1)"};
  if (!(likelihood_exponent > 0.0 && likelihood_exponent <= 1.0)) {
    return ParamError{"likelihood_exponent", "must lie in (0, 1]"};
  }
  const std::pair<const char*, double> variances[] = {
      {"translation_variance_per_metre", translation_variance_per_metre},
      {"rotation_variance_per_radian", rotation_variance_per_radian},
      {"rotation_variance_per_metre", rotation_variance_per_metre}};
  for (const auto& [key, v] : variances) {
    if (!non_negative(v)) return ParamError{key, "must be finite and >= 0"};
  }
  const std::pair<const char*, double> sigmas[] = {{"min_position_sigma", min_position_sigma},
                                                   {"min_heading_sigma_deg", min_heading_sigma_deg}};
  for (const auto& [key, v] : sigmas) {
    if (!positive(v)) return ParamError{key, "must be > 0"};
  }
  if (!(resample_ess_share > 0.0 && resample_ess_share <= 1.0)) {
    return ParamError{"resample_ess_share", "must lie in (0, 1]"};
  }
  if (!(reset_share >= 0.0 && reset_share < 1.0)) return ParamError{"reset_share", "must lie in [0, 1)"};
  const std::pair<const char*, double> init[] = {{"init_position_sigma", init_position_sigma},
                                                 {"init_heading_sigma_deg", init_heading_sigma_deg}};
  for (const auto& [key, v] : init) {
    if (!positive(v)) return ParamError{key, "must be > 0"};
  }
  if (!(estimate_radius_m > 0.0)) return ParamError{"estimate_radius_m", "must be > 0"};
  if (!(estimate_radius_deg > 0.0 && estimate_radius_deg <= 180.0)) {
    return ParamError{"estimate_radius_deg", "must lie in (0, 180]"};
  }
  return std::nullopt;
}

GamalloMcl::GamalloMcl(const BeaconMap& map, const CeilingCameraSetup& setup, const FreeSpace& area,
                       MeritOptions merit, MclOptions options, std::uint64_t seed)
    : evaluator_(map, setup, area, merit), area_(area), options_(options), rng_(seed) {
  if (const auto error = options_.Validate()) throw std::invalid_argument("MclOptions: " + error->Message());
  const double zenith = setup.max_zenith;
  const auto edge = setup.camera->Project(Vec3(std::sin(zenith), 0.0, std::cos(zenith)));
  const double radius = edge ? (*edge - evaluator_.projector().centre()).norm() : 1.0;
  const double area_px = core::kPi * radius * radius;
  const double s2 = options_.sigma_px * options_.sigma_px;
  log_outlier_ = std::log(options_.outlier_share / area_px);
  log_inlier_ = std::log((1.0 - options_.outlier_share) / (2.0 * core::kPi * s2));
}

double GamalloMcl::LogLikelihood(const std::vector<Vec2>& detected, const Pose2& world_T_robot) {
  evaluator_.SetDetections(detected);
  return LogLikelihoodOfDetections(world_T_robot);
}

double GamalloMcl::LogLikelihoodOfDetections(const Pose2& world_T_robot) {
  const int count = evaluator_.detection_count();
  scratch_.resize(count);
  const double cap = 6.0 * options_.sigma_px;
  evaluator_.NearestDistances(world_T_robot, cap, scratch_.data());
  const double inv_2s2 = 0.5 / (options_.sigma_px * options_.sigma_px);
  double sum = 0.0;
  for (int j = 0; j < count; ++j) {
    const double inlier = log_inlier_ - scratch_[j] * scratch_[j] * inv_2s2;
    const double hi = std::max(inlier, log_outlier_), lo = std::min(inlier, log_outlier_);
    sum += hi + std::log1p(std::exp(lo - hi));
  }
  return sum;
}

Pose2 GamalloMcl::DrawAround(const Pose2& centre, double sigma_m, double sigma_rad) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    const Pose2 pose{centre.x + sigma_m * Gaussian(rng_), centre.y + sigma_m * Gaussian(rng_),
                     WrapAngle(centre.yaw + sigma_rad * Gaussian(rng_))};
    if (area_.Contains(pose.translation())) return pose;
  }
  return centre;
}

void GamalloMcl::InitialiseFrom(const SearchResult& search) {
  particles_.clear();
  const int n = options_.particles;
  const int sources = static_cast<int>(search.particles.size());
  for (int i = 0; i < n; ++i) {
    const Pose2& centre = search.particles[i % sources].world_T_robot;
    particles_.push_back({DrawAround(centre, options_.init_position_sigma,
                                     options_.init_heading_sigma_deg * core::kDegToRad),
                          0.0});
  }
  estimate_.initialised = true;
}

void GamalloMcl::Predict(const Pose2& motion) {
  if (!estimate_.initialised) return;
  const double d = std::hypot(motion.x, motion.y);
  const double sigma_xy = std::sqrt(options_.translation_variance_per_metre * d +
                                    options_.min_position_sigma * options_.min_position_sigma);
  const double min_yaw = options_.min_heading_sigma_deg * core::kDegToRad;
  const double sigma_yaw = std::sqrt(options_.rotation_variance_per_radian * std::abs(motion.yaw) +
                                     options_.rotation_variance_per_metre * d + min_yaw * min_yaw);
  for (Particle& p : particles_) {
    const Pose2 noisy{motion.x + sigma_xy * Gaussian(rng_), motion.y + sigma_xy * Gaussian(rng_),
                      motion.yaw + sigma_yaw * Gaussian(rng_)};
    p.world_T_robot = p.world_T_robot * noisy;
  }
}

MclEstimate GamalloMcl::Update(const std::vector<Vec2>& detected, const SearchResult& search) {
  const bool have_search = search.found() && !search.particles.empty();
  if (!estimate_.initialised) {
    if (!have_search) return estimate_;
    InitialiseFrom(search);
  } else if (have_search && options_.reset_share > 0.0) {
    // Sensor resetting: the lightest particles are drawn again around the search's set.
    const int n = static_cast<int>(particles_.size());
    const int reset = static_cast<int>(std::floor(options_.reset_share * n));
    double max_log = -INFINITY;
    for (const Particle& p : particles_) max_log = std::max(max_log, p.log_weight);
    double mean_weight = 0.0;
    for (const Particle& p : particles_) mean_weight += std::exp(p.log_weight - max_log);
    const double log_mean = max_log + std::log(mean_weight / n);
    std::stable_sort(particles_.begin(), particles_.end(),
                     [](const Particle& a, const Particle& b) { return a.log_weight > b.log_weight; });
    const int sources = static_cast<int>(search.particles.size());
    for (int k = 0; k < reset; ++k) {
      const Pose2& centre = search.particles[k % sources].world_T_robot;
      particles_[n - 1 - k] = {DrawAround(centre, options_.init_position_sigma,
                                          options_.init_heading_sigma_deg * core::kDegToRad),
                               log_mean};
    }
  }
  evaluator_.SetDetections(detected);
  if (!detected.empty()) {
    for (Particle& p : particles_) {
      p.log_weight += options_.likelihood_exponent * LogLikelihoodOfDetections(p.world_T_robot);
    }
  }
  double max_log = -INFINITY;
  for (const Particle& p : particles_) max_log = std::max(max_log, p.log_weight);
  double sum = 0.0, sum2 = 0.0;
  for (Particle& p : particles_) {
    p.log_weight -= max_log;
    const double w = std::exp(p.log_weight);
    sum += w;
    sum2 += w * w;
  }
  const double ess = sum * sum / sum2;
  estimate_.resampled = ess < options_.resample_ess_share * static_cast<double>(particles_.size());
  ComputeEstimate();
  if (estimate_.resampled) Resample();
  ++estimate_.updates;
  return estimate_;
}

void GamalloMcl::Resample() {
  const int n = static_cast<int>(particles_.size());
  std::vector<double> cumulative(n);
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    total += std::exp(particles_[i].log_weight);
    cumulative[i] = total;
  }
  std::vector<Particle> next;
  next.reserve(n);
  const double step = total / n;
  double u = Uniform(rng_) * step;
  int i = 0;
  for (int k = 0; k < n; ++k) {
    while (i < n - 1 && cumulative[i] < u) ++i;
    next.push_back({particles_[i].world_T_robot, 0.0});
    u += step;
  }
  particles_ = std::move(next);
}

void GamalloMcl::ComputeEstimate() {
  std::map<std::tuple<int, int, int>, double> bins;
  for (const Particle& p : particles_) {
    const auto key = std::make_tuple(static_cast<int>(std::floor(p.world_T_robot.x)),
                                     static_cast<int>(std::floor(p.world_T_robot.y)),
                                     static_cast<int>(std::floor((p.world_T_robot.yaw + core::kPi) / (30.0 * core::kDegToRad))));
    bins[key] += std::exp(p.log_weight);
  }
  const auto heaviest = std::max_element(bins.begin(), bins.end(),
                                         [](const auto& a, const auto& b) { return a.second < b.second; });
  auto mean_of = [&](auto&& keep) {
    double w = 0.0, x = 0.0, y = 0.0, s = 0.0, c = 0.0;
    for (const Particle& p : particles_) {
      if (!keep(p)) continue;
      const double wi = std::exp(p.log_weight);
      w += wi;
      x += wi * p.world_T_robot.x;
      y += wi * p.world_T_robot.y;
      s += wi * std::sin(p.world_T_robot.yaw);
      c += wi * std::cos(p.world_T_robot.yaw);
    }
    return std::make_pair(Pose2{x / w, y / w, WrapAngle(std::atan2(s, c))}, w);
  };
  const Pose2 bin_mean = mean_of([&](const Particle& p) {
    return std::make_tuple(static_cast<int>(std::floor(p.world_T_robot.x)),
                           static_cast<int>(std::floor(p.world_T_robot.y)),
                           static_cast<int>(std::floor((p.world_T_robot.yaw + core::kPi) / (30.0 * core::kDegToRad)))) ==
           heaviest->first;
  }).first;
  auto near = [&](const Particle& p) {
    return PositionDistance(p.world_T_robot, bin_mean) <= options_.estimate_radius_m &&
           HeadingDistance(p.world_T_robot, bin_mean) <= options_.estimate_radius_deg * core::kDegToRad;
  };
  const auto [mode, mode_weight] = mean_of(near);
  double total = 0.0, spread = 0.0;
  for (const Particle& p : particles_) {
    const double w = std::exp(p.log_weight);
    total += w;
    if (near(p)) spread += w * (p.world_T_robot.translation() - mode.translation()).squaredNorm();
  }
  estimate_.world_T_robot = mode;
  estimate_.mode_share = mode_weight / total;
  estimate_.spread_m = std::sqrt(spread / mode_weight);
}

}  // namespace omnisim::localization
