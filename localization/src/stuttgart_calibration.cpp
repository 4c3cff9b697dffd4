#include "omnisim/localization/stuttgart_calibration.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

using Vec3 = Eigen::Vector3d;

Eigen::Isometry3d Corrected(const Eigen::Isometry3d& robot_T_sensor, double pan, double tilt) {
  Eigen::Isometry3d out = robot_T_sensor;
  out.linear() = Eigen::AngleAxisd(pan, Vec3::UnitZ()).toRotationMatrix() * robot_T_sensor.linear() *
                 Eigen::AngleAxisd(tilt, Vec3::UnitX()).toRotationMatrix();
  return out;
}

// The unit direction from the camera to the sample's omni position, or nullopt at the camera.
std::optional<Vec3> Target(const Eigen::Isometry3d& robot_T_sensor, const PanTiltSample& sample) {
  const Vec3 r = sample.robot_p_ball - robot_T_sensor.translation();
  const double n = r.norm();
  if (!(n > 1e-6) || !sample.sensor_direction.allFinite() || !(sample.sensor_direction.norm() > 0.0)) {
    return std::nullopt;
  }
  return Vec3(r / n);
}

// The two tangent-plane components of the mount's ray about the target direction: the small
// angles Gauss-Newton drives to zero.
Eigen::Vector2d Residual(const Eigen::Isometry3d& mount, const Vec3& target, const Vec3& sensor_direction) {
  const Vec3 q = (mount.linear() * sensor_direction).normalized();
  const Vec3 other = std::abs(target.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = target.cross(other).normalized();
  const Vec3 e2 = target.cross(e1);
  return {e1.dot(q), e2.dot(q)};
}

double RmsAngle(const Eigen::Isometry3d& mount, const std::vector<Vec3>& targets,
                const std::vector<PanTiltSample>& samples) {
  double sum = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Vec3 q = (mount.linear() * samples[i].sensor_direction).normalized();
    const double a = std::atan2(q.cross(targets[i]).norm(), q.dot(targets[i]));
    sum += a * a;
  }
  return std::sqrt(sum / static_cast<double>(samples.size()));
}

}  // namespace

PanTiltSample MakePanTiltSample(const Eigen::Vector3d& robot_p_ball, const Eigen::Vector3d& robot_direction,
                                const Eigen::Isometry3d& robot_T_sensor) {
  return {robot_p_ball, robot_T_sensor.linear().transpose() * robot_direction};
}

std::optional<core::ParamError> PanTiltOptions::Validate() const {
  using core::ParamError;
  if (iterations < 1) return ParamError{"iterations", "must be >= 1"};
  if (!(max_correction_deg > 0.0 && max_correction_deg <= 90.0)) {
    return ParamError{"max_correction_deg", "must lie in (0, 90]"};
  }
  return std::nullopt;
}

std::optional<core::ParamError> RecalibratorOptions::Validate() const {
  using core::ParamError;
  if (std::optional<ParamError> e = pan_tilt.Validate()) return ParamError{"pan_tilt." + e->key, e->rule};
  if (!(knock_threshold_deg > 0.0 && knock_threshold_deg < 45.0)) {
    return ParamError{"knock_threshold_deg", "must lie in (0, 45)"};
  }
  if (knock_samples < 1) return ParamError{"knock_samples", "must be >= 1"};
  if (window < knock_samples) return ParamError{"window", "must be >= knock_samples"};
  return std::nullopt;
}

std::optional<PanTiltCalibration> CalibratePanTilt(const Eigen::Isometry3d& robot_T_sensor,
                                                   const std::vector<PanTiltSample>& samples,
                                                   const PanTiltOptions& options) {
  if (samples.empty()) return std::nullopt;
  std::vector<Vec3> targets;
  targets.reserve(samples.size());
  for (const PanTiltSample& s : samples) {
    const std::optional<Vec3> t = Target(robot_T_sensor, s);
    if (!t || !((robot_T_sensor.linear() * s.sensor_direction).dot(*t) > 0.0)) return std::nullopt;
    targets.push_back(*t);
  }
  const int unknowns = options.estimate_tilt ? 2 : 1;
  Eigen::Vector2d params = Eigen::Vector2d::Zero();  // pan, tilt
  const double step = 1e-7;                          // rad, for the numeric Jacobian
  for (int it = 0; it < options.iterations; ++it) {
    Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
    Eigen::Vector2d jtr = Eigen::Vector2d::Zero();
    const Eigen::Isometry3d mount = Corrected(robot_T_sensor, params(0), params(1));
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Vector2d r = Residual(mount, targets[i], samples[i].sensor_direction);
      Eigen::Matrix2d j;
      for (int p = 0; p < 2; ++p) {
        Eigen::Vector2d moved = params;
        moved(p) += step;
        j.col(p) = (Residual(Corrected(robot_T_sensor, moved(0), moved(1)), targets[i],
                             samples[i].sensor_direction) - r) / step;
      }
      jtj += j.transpose() * j;
      jtr += j.transpose() * r;
    }
    Eigen::Vector2d delta = Eigen::Vector2d::Zero();
    if (unknowns == 2) {
      const Eigen::LDLT<Eigen::Matrix2d> ldlt(jtj);
      if (ldlt.info() != Eigen::Success || !(std::abs(jtj.determinant()) > 1e-18)) return std::nullopt;
      delta = -ldlt.solve(jtr);
    } else {
      if (!(jtj(0, 0) > 1e-18)) return std::nullopt;
      delta(0) = -jtr(0) / jtj(0, 0);
    }
    if (!delta.allFinite()) return std::nullopt;
    params += delta;
    if (delta.norm() < 1e-12) break;
  }
  const double limit = options.max_correction_deg * core::kDegToRad;
  if (!(std::abs(params(0)) <= limit && std::abs(params(1)) <= limit)) return std::nullopt;
  PanTiltCalibration out;
  out.pan = params(0);
  out.tilt = params(1);
  out.robot_T_sensor = Corrected(robot_T_sensor, out.pan, out.tilt);
  out.rms_before = RmsAngle(robot_T_sensor, targets, samples);
  out.rms_residual = RmsAngle(out.robot_T_sensor, targets, samples);
  out.samples = static_cast<int>(samples.size());
  return out;
}

std::optional<RayDisagreement> Disagreement(const Eigen::Isometry3d& robot_T_sensor, const PanTiltSample& sample) {
  const std::optional<Vec3> target = Target(robot_T_sensor, sample);
  if (!target) return std::nullopt;
  const Vec3 q = (robot_T_sensor.linear() * sample.sensor_direction).normalized();
  if (!(q.dot(*target) > 0.0) || !(q.head<2>().norm() > 1e-9) || !(target->head<2>().norm() > 1e-9)) {
    return std::nullopt;
  }
  RayDisagreement d;
  d.angle = std::atan2(q.cross(*target).norm(), q.dot(*target));
  d.bearing = std::remainder(std::atan2(target->y(), target->x()) - std::atan2(q.y(), q.x()), core::kTwoPi);
  return d;
}

PerspectiveRecalibrator::PerspectiveRecalibrator(const Eigen::Isometry3d& robot_T_sensor,
                                                 RecalibratorOptions options)
    : options_(std::move(options)), robot_T_sensor_(robot_T_sensor), base_(robot_T_sensor) {
  if (std::optional<core::ParamError> e = options_.Validate()) throw std::invalid_argument(e->Message());
}

RecalibrationStep PerspectiveRecalibrator::Add(const PanTiltSample& sample) {
  RecalibrationStep step;
  const std::optional<RayDisagreement> d = Disagreement(robot_T_sensor_, sample);
  if (!d) return step;
  step.bearing_error = d->bearing;
  const double threshold = options_.knock_threshold_deg * core::kDegToRad;

  // After a knock, every pair refines the estimate from the pairs since the knock, up to `window`.
  if (!since_knock_.empty() && static_cast<int>(since_knock_.size()) < options_.window &&
      std::abs(d->bearing) <= threshold) {
    since_knock_.push_back(sample);
    step.changed = Recalibrate(std::vector<PanTiltSample>(since_knock_.begin(), since_knock_.end()));
    return step;
  }

  if (std::abs(d->bearing) > threshold) {
    run_.push_back(sample);
  } else {
    run_.clear();
  }
  if (static_cast<int>(run_.size()) >= options_.knock_samples) {
    base_ = robot_T_sensor_;
    since_knock_.assign(run_.begin(), run_.end());
    run_.clear();
    step.knock = true;
    step.changed = Recalibrate(std::vector<PanTiltSample>(since_knock_.begin(), since_knock_.end()));
    if (!step.changed) since_knock_.clear();
  }
  return step;
}

bool PerspectiveRecalibrator::Recalibrate(const std::vector<PanTiltSample>& samples) {
  const std::optional<PanTiltCalibration> c = CalibratePanTilt(base_, samples, options_.pan_tilt);
  if (!c) return false;
  robot_T_sensor_ = c->robot_T_sensor;
  last_ = c;
  ++recalibrations_;
  return true;
}

}  // namespace omnisim::localization
