#include "omnisim/localization/stuttgart_tracker.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

namespace omnisim::localization {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kStampEpsilon = 1e-9;  // s

// Two unit vectors perpendicular to the unit d and to each other.
void TangentBasis(const Vec3& d, Vec3* e1, Vec3* e2) {
  const Vec3 other = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  *e1 = d.cross(other).normalized();
  *e2 = d.cross(*e1);
}

}  // namespace

std::optional<core::ParamError> BallTrackerOptions::Validate() const {
  using core::ParamError;
  if (std::optional<ParamError> e = model.Validate()) return ParamError{"model." + e->key, e->rule};
  if (std::optional<ParamError> e = stereo.Validate()) return ParamError{"stereo." + e->key, e->rule};
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(accel_sigma)) return ParamError{"accel_sigma", "must be > 0 (m/s^2/sqrt(s))"};
  if (!(bounce_velocity_sigma >= 0.0) || !std::isfinite(bounce_velocity_sigma)) {
    return ParamError{"bounce_velocity_sigma", "must be >= 0 (m/s)"};
  }
  if (!positive(init_position_sigma)) return ParamError{"init_position_sigma", "must be > 0 (m)"};
  if (!positive(init_ground_sigma)) return ParamError{"init_ground_sigma", "must be > 0 (m)"};
  if (!positive(init_velocity_sigma)) return ParamError{"init_velocity_sigma", "must be > 0 (m/s)"};
  if (!positive(init_fit_velocity_sigma)) return ParamError{"init_fit_velocity_sigma", "must be > 0 (m/s)"};
  if (!(fit_window >= 0.0) || !std::isfinite(fit_window)) return ParamError{"fit_window", "must be >= 0 (s)"};
  if (!(pair_max_dt >= 0.0) || !std::isfinite(pair_max_dt)) return ParamError{"pair_max_dt", "must be >= 0 (s)"};
  if (!positive(gate_chi2)) return ParamError{"gate_chi2", "must be > 0"};
  if (warmup_updates < 0) return ParamError{"warmup_updates", "must be >= 0"};
  if (reset_after < 1) return ParamError{"reset_after", "must be >= 1"};
  if (!(replay_window >= 0.0) || !std::isfinite(replay_window)) return ParamError{"replay_window", "must be >= 0 (s)"};
  if (!positive(lost_after)) return ParamError{"lost_after", "must be > 0 (s)"};
  if (!(std::isfinite(kick_velocity_sigma) && kick_velocity_sigma >= 0.0)) {
    return ParamError{"kick_velocity_sigma", "must be >= 0 (m/s; 0: off)"};
  }
  if (!positive(kick_max_speed)) return ParamError{"kick_max_speed", "must be > 0 (m/s)"};
  if (!positive(kick_max_jump)) return ParamError{"kick_max_jump", "must be > 0 (m)"};
  return std::nullopt;
}

BallTracker::BallTracker(BallTrackerOptions options) : options_(std::move(options)) {
  if (std::optional<core::ParamError> e = options_.Validate()) throw std::invalid_argument(e->Message());
}

void BallTracker::Reset() {
  track_.reset();
  updates_since_start_ = 0;
  rejected_in_a_row_ = {0, 0};
  latest_omni_.reset();
  latest_perspective_.reset();
  fixes_.clear();
  history_.clear();
}

std::optional<BallEstimate> BallTracker::latest() const { return track_; }

void BallTracker::Predict(double t, BallEstimate* estimate) const {
  const double dt = t - estimate->stamp;
  if (!(dt > 0.0)) return;
  BallJacobian f;
  bool bounced = false;
  estimate->state = PropagateBall(options_.model, estimate->state, dt, &f, &bounced, &estimate->spin);
  BallCovariance q = BallCovariance::Zero();
  const double a2 = options_.accel_sigma * options_.accel_sigma;
  for (int i = 0; i < 3; ++i) {
    q(i, i) = a2 * dt * dt * dt / 3.0;
    q(i, i + 3) = q(i + 3, i) = a2 * dt * dt / 2.0;
    q(i + 3, i + 3) = a2 * dt;
  }
  if (bounced) q.bottomRightCorner<3, 3>().diagonal().array() += std::pow(options_.bounce_velocity_sigma, 2);
  if (options_.model.OnFloor(estimate->state)) {  // the floor holds z and v_z
    for (const int i : {2, 5}) {
      q.row(i).setZero();
      q.col(i).setZero();
    }
  }
  estimate->covariance = f * estimate->covariance * f.transpose() + q;
  estimate->stamp = t;
}

std::optional<BallEstimate> BallTracker::StateAt(double t) const {
  if (!track_ || !std::isfinite(t) || t < track_->stamp - kStampEpsilon) return std::nullopt;
  // Lost: no accepted update for lost_after. Process drops such a track when the next ray
  // comes; a ball no camera sees sends none, and its track must not coast on regardless.
  if (t - last_accepted_ > options_.lost_after) return std::nullopt;
  BallEstimate estimate = *track_;
  Predict(t, &estimate);
  return estimate;
}

std::optional<BallEvent> BallTracker::PredictLanding(double horizon) const {
  if (!track_) return std::nullopt;
  return localization::PredictLanding(options_.model, track_->state, horizon, track_->spin);
}

std::optional<BallEvent> BallTracker::PredictPlaneCrossing(double plane_x, double horizon) const {
  if (!track_) return std::nullopt;
  return localization::PredictPlaneCrossing(options_.model, track_->state, plane_x, horizon, track_->spin);
}

bool BallTracker::Update(const BallRay& ray, bool gate) {
  BallEstimate& est = *track_;
  const Vec3 r = est.state.head<3>() - ray.origin;
  const double n = r.norm();
  if (!(n > 1e-6)) return false;
  const Vec3 u = r / n;
  if (!(u.dot(ray.direction) > 0.0)) return false;  // predicted behind the camera
  Vec3 e1, e2;
  TangentBasis(ray.direction, &e1, &e2);

  const std::optional<double> sized = ray.SizeRange(options_.stereo.ball_radius);
  const bool use_range = sized.has_value() && ray.range_rel_sigma.has_value();
  const double range = use_range ? *sized : 0.0;
  const double range_sigma = use_range ? range * *ray.range_rel_sigma : 0.0;
  const int m = use_range ? 3 : 2;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m, 6);
  Eigen::VectorXd y(m);
  Eigen::MatrixXd noise = Eigen::MatrixXd::Zero(m, m);
  const Eigen::Matrix3d project = (Eigen::Matrix3d::Identity() - u * u.transpose()) / n;
  h.block<1, 3>(0, 0) = e1.transpose() * project;
  h.block<1, 3>(1, 0) = e2.transpose() * project;
  y(0) = -e1.dot(u);
  y(1) = -e2.dot(u);
  Eigen::Matrix<double, 3, 2> basis;
  basis << e1, e2;
  noise.topLeftCorner<2, 2>() = basis.transpose() * ray.direction_covariance * basis;
  noise.topLeftCorner<2, 2>().diagonal().array() += 1e-12;  // a floor: never singular
  if (use_range) {
    h.block<1, 3>(2, 0) = u.transpose();
    y(2) = range - n;
    noise(2, 2) = range_sigma * range_sigma + 1e-12;
  }
  const Eigen::MatrixXd s = h * est.covariance * h.transpose() + noise;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(s);
  if (ldlt.info() != Eigen::Success) return false;
  const double d2 = y.dot(ldlt.solve(y));
  if (!std::isfinite(d2) || (gate && d2 > options_.gate_chi2)) return false;
  const Eigen::MatrixXd k = est.covariance * h.transpose() * ldlt.solve(Eigen::MatrixXd::Identity(m, m));
  est.state += k * y;
  const BallCovariance ikh = BallCovariance::Identity() - k * h;
  est.covariance = ikh * est.covariance * ikh.transpose() + k * noise * k.transpose();
  return true;
}

std::optional<Vec3> BallTracker::Fix(const BallRay& ray) const {
  const bool is_omni = ray.camera == StereoCamera::kOmni;
  // The perspective camera's size estimate needs no partner, so no time skew.
  if (!is_omni) {
    if (const std::optional<Vec3> p = EstimatePerspective(ray, options_.stereo)) return p;
  }
  const std::optional<BallRay>& other = is_omni ? latest_perspective_ : latest_omni_;
  if (other && std::abs(other->stamp - ray.stamp) <= options_.pair_max_dt) {
    const BallRay& omni = is_omni ? ray : *other;
    const BallRay& perspective = is_omni ? *other : ray;
    if (const std::optional<Vec3> p = EstimateCombination(omni, perspective, options_.stereo)) return p;
    if (const std::optional<Vec3> p = EstimateTriangulation(omni, perspective, options_.stereo)) return p;
  }
  return std::nullopt;
}

bool BallTracker::TryStart(const BallRay& ray, const std::optional<Vec3>& fix) {
  BallEstimate est;
  est.stamp = ray.stamp;
  double position_sigma = options_.init_position_sigma;
  double velocity_sigma = options_.init_velocity_sigma;
  std::optional<double> replay_from;
  if (fix) {
    est.state.head<3>() = *fix;
    // The velocity from the recent fixes: p_i = p + v (t_i - t) (- g (t_i - t)^2 / 2 in the air),
    // least squares per axis.
    std::vector<TimedFix> recent;  // up to this ray (a replay may hold newer ones)
    for (const TimedFix& f : fixes_) {
      if (f.stamp <= ray.stamp && f.stamp >= ray.stamp - options_.fit_window) recent.push_back(f);
    }
    double mean_height = 0.0;
    for (const TimedFix& f : recent) mean_height += f.world_p.z() / static_cast<double>(recent.size());
    const bool flying = mean_height > options_.model.radius + 0.05;
    if (recent.size() >= 3 && recent.back().stamp - recent.front().stamp >= options_.fit_window / 3.0) {
      Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
      Eigen::Matrix<double, 2, 3> atb = Eigen::Matrix<double, 2, 3>::Zero();
      for (const TimedFix& f : recent) {
        const double dt = f.stamp - ray.stamp;
        Vec3 p = f.world_p;
        if (flying) p.z() += 0.5 * options_.model.gravity * dt * dt;
        const Eigen::Vector2d row(1.0, dt);
        ata += row * row.transpose();
        atb += row * p.transpose();
      }
      const Eigen::Matrix<double, 2, 3> solution = ata.ldlt().solve(atb);
      if (solution.allFinite()) {
        // The fit evaluated at the oldest fix; the rays since are then fused from there.
        const double dt = recent.front().stamp - ray.stamp;
        est.stamp = recent.front().stamp;
        est.state.head<3>() = solution.row(0).transpose() + dt * solution.row(1).transpose();
        est.state.tail<3>() = solution.row(1).transpose();
        if (flying) {
          est.state(2) -= 0.5 * options_.model.gravity * dt * dt;
          est.state(5) -= options_.model.gravity * dt;
        }
        velocity_sigma = options_.init_fit_velocity_sigma;
        replay_from = est.stamp;
      }
    }
  } else {
    if (ray.camera != StereoCamera::kOmni) return false;
    const std::optional<Vec3> ground = EstimateOmni(ray, options_.stereo);
    if (!ground) return false;
    est.state.head<3>() = *ground;
    position_sigma = options_.init_ground_sigma;
  }
  est.covariance.topLeftCorner<3, 3>().diagonal().setConstant(position_sigma * position_sigma);
  est.covariance.bottomRightCorner<3, 3>().diagonal().setConstant(velocity_sigma * velocity_sigma);
  track_ = est;
  updates_since_start_ = 0;
  rejected_in_a_row_ = {0, 0};
  last_accepted_ = ray.stamp;
  ++starts_;
  if (replay_from) {
    // The kept rays from the fit's start to this one (the last in the history), ungated.
    for (const Entry& e : history_) {
      if (e.world_ray.stamp <= *replay_from || e.world_ray.stamp > ray.stamp) continue;
      Predict(e.world_ray.stamp, &*track_);
      if (Update(e.world_ray, false)) ++updates_since_start_;
    }
    Predict(ray.stamp, &*track_);
  }
  return true;
}

int BallTracker::CameraIndex(const BallRay& ray) { return ray.camera == StereoCamera::kOmni ? 0 : 1; }

TrackerUpdate BallTracker::Process(const BallRay& ray) {
  const std::optional<Vec3> fix = Fix(ray);
  if (fix) {  // in stamp order, once per stamp (a replay meets its frames again)
    const auto at = std::upper_bound(fixes_.begin(), fixes_.end(), ray.stamp,
                                     [](double t, const TimedFix& f) { return t < f.stamp; });
    if (at == fixes_.begin() || std::prev(at)->stamp != ray.stamp) fixes_.insert(at, {ray.stamp, *fix});
  }
  while (!fixes_.empty() && fixes_.front().stamp < fixes_.back().stamp - options_.fit_window) fixes_.pop_front();

  TrackerUpdate result = TrackerUpdate::kRejected;
  if (track_ && ray.stamp - last_accepted_ > options_.lost_after) track_.reset();
  if (!track_) {
    result = TryStart(ray, fix) ? TrackerUpdate::kStarted : TrackerUpdate::kRejected;
  } else {
    Predict(ray.stamp, &*track_);
    const bool gate = updates_since_start_ >= options_.warmup_updates;
    bool accepted = Update(ray, gate);
    // Only a fix near the lying ball can be a kick (a frame's worth of flight); one far from it
    // is another ball, or the ball put elsewhere, and goes the way of rejections and a restart.
    const bool near = fix && (*fix - track_->position()).norm() < options_.kick_max_jump;
    if (!accepted && near && options_.kick_velocity_sigma > 0.0 && options_.model.OnFloor(track_->state) &&
        track_->velocity().norm() < options_.kick_max_speed) {
      // A ball lying or rolling slowly that the camera no longer sees there was most likely
      // kicked: its velocity is unknown again (and its position less sure), and this ray is
      // fused ungated instead of waiting for reset_after rejections and a restart.
      BallCovariance& P = track_->covariance;
      P.bottomRightCorner<3, 3>() += Eigen::Matrix3d::Identity() * options_.kick_velocity_sigma * options_.kick_velocity_sigma;
      P.topLeftCorner<3, 3>() += Eigen::Matrix3d::Identity() * options_.init_position_sigma * options_.init_position_sigma;
      track_->spin.setZero();  // a kick from rest, without spin (the model's assumption)
      accepted = Update(ray, false);
      if (accepted) ++kicks_;
    }
    // A fix far from a track that lies or rolls slowly: the ball was put elsewhere (a new shot,
    // a placement) or it is another ball. Waiting for reset_after rejections would serve two
    // frames of the old place; the track restarts at once from this fix alone (the older fixes
    // are of the old place and would spoil the velocity fit).
    const bool moved = fix && !near && options_.model.OnFloor(track_->state) &&
                       track_->velocity().norm() < options_.kick_max_speed;
    if (!accepted && moved && options_.restart_when_moved) {
      fixes_.erase(std::remove_if(fixes_.begin(), fixes_.end(),
                                  [&](const TimedFix& f) { return f.stamp != ray.stamp; }),
                   fixes_.end());
      track_.reset();
      if (TryStart(ray, fix)) {
        (ray.camera == StereoCamera::kOmni ? latest_omni_ : latest_perspective_) = ray;
        return TrackerUpdate::kStarted;
      }
    }
    if (accepted) {
      ++updates_since_start_;
      // Each camera's run of rejections counts alone: the omni camera agreeing with a track it
      // started on a raised ball (assumed on the floor) must not hide the front camera's
      // rejections of it.
      rejected_in_a_row_[CameraIndex(ray)] = 0;
      last_accepted_ = ray.stamp;
      result = TrackerUpdate::kAccepted;
    } else if (++rejected_in_a_row_[CameraIndex(ray)] >= options_.reset_after) {
      track_.reset();
      if (TryStart(ray, fix)) result = TrackerUpdate::kStarted;
    }
  }
  (ray.camera == StereoCamera::kOmni ? latest_omni_ : latest_perspective_) = ray;
  return result;
}

TrackerUpdate BallTracker::Add(const BallRay& robot_ray, const Eigen::Isometry3d& world_T_robot) {
  if (!std::isfinite(robot_ray.stamp) || !robot_ray.direction.allFinite() || !robot_ray.origin.allFinite() ||
      !(robot_ray.direction.norm() > 1e-9) || !robot_ray.direction_covariance.allFinite() ||
      !world_T_robot.matrix().allFinite()) {
    return TrackerUpdate::kRejected;
  }
  BallRay ray = robot_ray.Transformed(world_T_robot);
  ray.direction.normalize();
  const double newest = history_.empty() ? -std::numeric_limits<double>::infinity() : history_.back().world_ray.stamp;
  auto snapshot = [this](const BallRay& r) {
    return Entry{r, track_, updates_since_start_, rejected_in_a_row_, last_accepted_};
  };
  if (ray.stamp >= newest - kStampEpsilon) {
    history_.push_back(snapshot(ray));
    const TrackerUpdate result = Process(ray);
    while (!history_.empty() && history_.front().world_ray.stamp < ray.stamp - options_.replay_window) {
      history_.pop_front();
    }
    return result;
  }
  // Late: insert it where its stamp belongs and replay what came after it.
  const auto at = std::upper_bound(history_.begin(), history_.end(), ray.stamp,
                                   [](double t, const Entry& e) { return t < e.world_ray.stamp; });
  // Too old for the window, or before the track started (that track is kept as it is).
  if (at == history_.begin() || !at->before) return TrackerUpdate::kTooOld;
  track_ = at->before;
  updates_since_start_ = at->updates_before;
  rejected_in_a_row_ = at->rejected_before;
  last_accepted_ = at->last_accepted_before;
  const std::size_t first = static_cast<std::size_t>(at - history_.begin());
  history_.insert(at, snapshot(ray));
  TrackerUpdate result = Process(ray);
  for (std::size_t i = first + 1; i < history_.size(); ++i) {
    Entry& e = history_[i];
    e.before = track_;
    e.updates_before = updates_since_start_;
    e.rejected_before = rejected_in_a_row_;
    e.last_accepted_before = last_accepted_;
    Process(e.world_ray);
  }
  return result;
}

}  // namespace omnisim::localization
