#include "omnisim/localization/pose_filter.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

// A covariance that is at least `floor` on its diagonal (a case estimate can be overconfident).
Mat3 WithFloor(const Mat3& covariance, const Vec3& floor) {
  Mat3 out = 0.5 * (covariance + covariance.transpose());
  for (int i = 0; i < 3; ++i) out(i, i) = std::max(out(i, i), floor[i]);
  return out;
}

const Vec3 kInitialFloor(0.05 * 0.05, 0.05 * 0.05, std::pow(2.0 * core::kPi / 180.0, 2));

}  // namespace

std::optional<core::ParamError> PoseFilterOptions::Validate() const {
  using core::ParamError;
  const std::pair<const char*, double> variances[] = {
      {"translation_variance_per_metre", translation_variance_per_metre},
      {"rotation_variance_per_radian", rotation_variance_per_radian},
      {"rotation_variance_per_metre", rotation_variance_per_metre},
      {"position_variance_per_second", position_variance_per_second},
      {"yaw_variance_per_second", yaw_variance_per_second}};
  for (const auto& [key, v] : variances) {
    if (!(v >= 0.0) || !std::isfinite(v)) return ParamError{key, "must be finite and >= 0"};
  }
  if (!(gate_sigma > 0.0)) return ParamError{"gate_sigma", "must be > 0"};
  if (reset_after_frames < 1) return ParamError{"reset_after_frames", "must be >= 1"};
  if (!(reset_agreement_m > 0.0)) return ParamError{"reset_agreement_m", "must be > 0"};
  if (iterations < 1) return ParamError{"iterations", "must be >= 1"};
  return std::nullopt;
}

PoseFilter::PoseFilter(FieldMap map, PoseFilterOptions options)
    : options_(options), frame_(std::move(map), options.frame) {
  if (const auto error = options_.Validate()) {
    throw std::invalid_argument("PoseFilterOptions: " + error->Message());
  }
}

void PoseFilter::Initialise(const Pose2& world_T_robot, const Mat3& covariance, double time) {
  estimate_ = FilterEstimate{};
  estimate_.initialised = true;
  estimate_.world_T_robot = world_T_robot;
  estimate_.covariance = covariance;
  estimate_.time = time;
  last_update_time_ = time;
  disagreeing_.clear();
}

void PoseFilter::Predict(const Pose2& motion, double dt) {
  PredictByOdometry(motion,
                    {options_.translation_variance_per_metre, options_.rotation_variance_per_radian,
                     options_.rotation_variance_per_metre},
                    &estimate_.world_T_robot, &estimate_.covariance);
  const double t = std::max(dt, 0.0);
  const Vec3 q_time(options_.position_variance_per_second * t,
                    options_.position_variance_per_second * t, options_.yaw_variance_per_second * t);
  estimate_.covariance += Mat3(q_time.asDiagonal());
}

void PoseFilter::Update(const Observations& observations) {
  const Pose2 prior = estimate_.world_T_robot;
  const Mat3 P = estimate_.covariance;
  const auto measurements =
      MeasurementsOf(observations, frame_.map(), frame_.IdentifyPosts(observations, prior),
                     options_.frame.measurement);
  // Gate each measurement against the prior.
  std::vector<const ScalarMeasurement*> accepted;
  for (const ScalarMeasurement& m : measurements) {
    Eigen::RowVector3d H;
    const auto v = Innovation(m, prior, &H);
    if (!v) continue;
    const double S = (H * P * H.transpose())(0, 0) + m.sigma * m.sigma;
    if ((*v) * (*v) <= options_.gate_sigma * options_.gate_sigma * S) {
      accepted.push_back(&m);
    } else {
      ++estimate_.rejected;
    }
  }
  if (accepted.empty()) return;
  // Iterated EKF: relinearise at the current iterate, always about the same prior.
  const int n = static_cast<int>(accepted.size());
  Vec3 x = prior.vector();
  Eigen::MatrixXd H(n, 3), K;
  for (int iteration = 0; iteration < std::max(1, options_.iterations); ++iteration) {
    const Pose2 xi = Pose2::FromVector(x);
    Eigen::VectorXd r(n);
    Eigen::VectorXd R(n);
    for (int k = 0; k < n; ++k) {
      Eigen::RowVector3d h;
      const auto v = Innovation(*accepted[static_cast<std::size_t>(k)], xi, &h);
      H.row(k) = h;
      r[k] = v ? *v : 0.0;
      R[k] = std::pow(accepted[static_cast<std::size_t>(k)]->sigma, 2);
    }
    Vec3 dx = prior.vector() - x;
    dx.z() = WrapAngle(dx.z());
    const Eigen::MatrixXd S = H * P * H.transpose() + Eigen::MatrixXd(R.asDiagonal());
    K = P * H.transpose() * S.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
    x = prior.vector() + K * (r - H * dx);
    x.z() = WrapAngle(x.z());
  }
  estimate_.world_T_robot = Pose2::FromVector(x);
  const Mat3 I_KH = Mat3::Identity() - K * H;
  estimate_.covariance = I_KH * P * I_KH.transpose();  // Joseph form, with R added below
  Eigen::VectorXd R(n);
  for (int k = 0; k < n; ++k) R[k] = std::pow(accepted[static_cast<std::size_t>(k)]->sigma, 2);
  estimate_.covariance += K * R.asDiagonal() * K.transpose();
  estimate_.accepted = n;
  last_update_time_ = observations.time;
}

bool PoseFilter::ShouldReinitialise(const std::optional<CaseEstimate>& fix) {
  if (!fix) return false;
  Vec3 diff = fix->world_T_robot.vector() - estimate_.world_T_robot.vector();
  diff.z() = WrapAngle(diff.z());
  const Mat3 S = estimate_.covariance + fix->covariance;
  const double mahalanobis2 = diff.dot(S.ldlt().solve(diff));
  const bool disagrees = estimate_.rejected > estimate_.accepted &&
                         mahalanobis2 > 3.0 * options_.gate_sigma * options_.gate_sigma;
  if (!disagrees) {
    disagreeing_.clear();
    return false;
  }
  disagreeing_.push_back(fix->world_T_robot);
  while (static_cast<int>(disagreeing_.size()) > options_.reset_after_frames) {
    disagreeing_.pop_front();
  }
  if (static_cast<int>(disagreeing_.size()) < options_.reset_after_frames) return false;
  for (const Pose2& p : disagreeing_) {
    if (PositionDistance(p, fix->world_T_robot) > options_.reset_agreement_m) return false;
  }
  return true;
}

FilterEstimate PoseFilter::Step(const Observations& observations,
                                const OdometryReading& odometry) {
  estimate_.accepted = 0;
  estimate_.rejected = 0;
  estimate_.reinitialised = false;
  const std::optional<OdometryReading> previous = last_odometry_;
  last_odometry_ = odometry;
  if (estimate_.initialised && previous) {
    const Pose2 motion = Between(previous->odom_T_robot, odometry.odom_T_robot);
    Predict(motion, observations.time - estimate_.time);
    for (Pose2& p : disagreeing_) p = p * motion;
  }
  const std::optional<CaseEstimate> fix = frame_.Solve(observations);
  estimate_.frame_case = fix ? fix->which
                             : (estimate_.initialised ? LocalizationCase::kIV
                                                      : LocalizationCase::kNone);
  if (!estimate_.initialised) {
    if (fix) {
      Initialise(fix->world_T_robot, WithFloor(fix->covariance, kInitialFloor), observations.time);
      estimate_.frame_case = fix->which;
      estimate_.reinitialised = true;
    }
    estimate_.time = observations.time;
    return estimate_;
  }
  Update(observations);
  if (ShouldReinitialise(fix)) {
    const LocalizationCase which = fix->which;
    Initialise(fix->world_T_robot, WithFloor(fix->covariance, kInitialFloor), observations.time);
    estimate_.frame_case = which;
    estimate_.reinitialised = true;
  }
  estimate_.time = observations.time;
  estimate_.time_since_update = observations.time - last_update_time_;
  return estimate_;
}

}  // namespace omnisim::localization
