#include "omnisim/localization/stuttgart_ball_flight.h"

#include <algorithm>
#include <cmath>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kJacobianMinSpeed = 0.05;  // m/s

// dx/dt and, with `a`, its Jacobian, in the air or rolling on the floor.
BallState Derivative(const BallFlightModel& m, const BallState& x, bool rolling, BallJacobian* a) {
  const Vec3 v = x.tail<3>();
  const double k = m.DragFactor();
  const double speed = v.norm();
  BallState f;
  f.head<3>() = v;
  f.tail<3>() = -k * speed * v;
  Mat3 dadv = Mat3::Zero();
  if (speed > 0.0) dadv = -k * (speed * Mat3::Identity() + v * v.transpose() / speed);
  if (!rolling) {
    f(5) -= m.gravity;
  } else {
    const double ground_speed = v.head<2>().norm();
    if (ground_speed > 0.0) {
      const double decel = m.rolling_resistance * m.gravity / (1.0 + m.inertia_factor);
      const Eigen::Vector2d u = v.head<2>() / ground_speed;
      f.segment<2>(3) -= decel * u;
      // The turn of unit(v_t) with v_t, its Jacobian bounded near the stop.
      const double lever = std::max(ground_speed, kJacobianMinSpeed);
      dadv.topLeftCorner<2, 2>() -= decel * (Eigen::Matrix2d::Identity() - u * u.transpose()) / lever;
    }
    f(2) = 0.0;
    f(5) = 0.0;
    dadv.row(2).setZero();
    dadv.col(2).setZero();
  }
  if (a) {
    a->setZero();
    a->topRightCorner<3, 3>().setIdentity();
    a->bottomRightCorner<3, 3>() = dadv;
    if (rolling) (*a)(2, 5) = 0.0;
  }
  return f;
}

// One midpoint step of length h; `jacobian` (when given) is left-multiplied by the step's.
BallState MidpointStep(const BallFlightModel& m, const BallState& x, double h, bool rolling,
                       BallJacobian* jacobian) {
  BallJacobian a0, a1;
  const BallState f0 = Derivative(m, x, rolling, jacobian ? &a0 : nullptr);
  const BallState mid = x + 0.5 * h * f0;
  const BallState f1 = Derivative(m, mid, rolling, jacobian ? &a1 : nullptr);
  BallState out = x + h * f1;
  if (jacobian) {
    const BallJacobian eye = BallJacobian::Identity();
    *jacobian = (eye + h * a1 * (eye + 0.5 * h * a0)) * *jacobian;
  }
  if (rolling) {
    out(2) = m.radius;
    out(5) = 0.0;
    if (jacobian) {
      jacobian->row(2).setZero();
      jacobian->row(5).setZero();
    }
    // Rolling resistance stops the ball; it never turns it back.
    if (out.segment<2>(3).dot(x.segment<2>(3)) <= 0.0) {
      out.segment<2>(3).setZero();
      if (jacobian) jacobian->block<2, 6>(3, 0).setZero();
    }
  }
  return out;
}

// A step on the floor; a ball slower than the step's loss of speed stops within it.
BallState RollStep(const BallFlightModel& m, const BallState& x, double h, BallJacobian* jacobian) {
  const double speed = x.segment<2>(3).norm();
  const double decel = m.rolling_resistance * m.gravity / (1.0 + m.inertia_factor) + m.DragFactor() * speed * speed;
  if (speed > decel * h) return MidpointStep(m, x, h, true, jacobian);
  BallState out = x;
  if (speed > 0.0) out.head<2>() += 0.5 * speed / decel * x.segment<2>(3);  // v^2 / (2 a) along v
  out.segment<2>(3).setZero();
  if (jacobian) {
    jacobian->row(2).setZero();
    jacobian->bottomRows<3>().setZero();
  }
  return out;
}

// The time in (0, h] at which the centre, falling, reaches the radius height, from the
// quadratic z + v_z t + a_z t^2 / 2 with the start's acceleration.
double ImpactTime(const BallFlightModel& m, const BallState& x, double h) {
  const double gap = x(2) - m.radius;  // >= 0
  const double vz = x(5);
  const double az = -m.gravity - m.DragFactor() * x.tail<3>().norm() * vz;
  // 0.5 az t^2 + vz t + gap = 0, smallest positive root.
  double t = h;
  if (std::abs(az) > 1e-12) {
    const double disc = vz * vz - 2.0 * az * gap;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (const double root : {(-vz - s) / az, (-vz + s) / az}) {
        if (root >= 0.0) t = std::min(t, root);
      }
    }
  } else if (vz < 0.0) {
    t = std::min(h, gap / -vz);
  }
  return std::clamp(t, 0.0, h);
}

// The bounce at the floor: x is at the radius height moving down. Returns whether the ball now
// rolls; `jacobian` is left-multiplied by the map's.
bool Bounce(const BallFlightModel& m, BallState* x, BallJacobian* jacobian) {
  BallJacobian b = BallJacobian::Identity();
  const double vz = (*x)(5);
  const Eigen::Vector2d vt = x->segment<2>(3);
  const double vt_norm = vt.norm();
  const double friction_loss = m.friction * (1.0 + m.restitution) * std::abs(vz);
  const double roll_loss = m.inertia_factor / (1.0 + m.inertia_factor) * vt_norm;
  if (vt_norm > 0.0) {
    const Eigen::Vector2d u = vt / vt_norm;
    if (friction_loss < roll_loss) {
      x->segment<2>(3) = vt - friction_loss * u;
      b.block<2, 2>(3, 3) = Eigen::Matrix2d::Identity() -
                            friction_loss / vt_norm * (Eigen::Matrix2d::Identity() - u * u.transpose());
      b.block<2, 1>(3, 5) = m.friction * (1.0 + m.restitution) * u;
    } else {
      x->segment<2>(3) = vt / (1.0 + m.inertia_factor);
      b.block<2, 2>(3, 3) = Eigen::Matrix2d::Identity() / (1.0 + m.inertia_factor);
    }
  }
  (*x)(2) = m.radius;
  b.row(2).setZero();
  (*x)(5) = -m.restitution * vz;
  b(5, 5) = -m.restitution;
  const bool rolling = (*x)(5) < m.bounce_min_speed;
  if (rolling) {
    (*x)(5) = 0.0;
    b.row(5).setZero();
  }
  if (jacobian) *jacobian = b * *jacobian;
  return rolling;
}

// One step of at most h from x: in the air it stops at an impact (before the bounce, *impact
// set). Returns the time advanced.
double StepOnce(const BallFlightModel& m, BallState* x, double h, BallJacobian* jacobian, bool* impact) {
  *impact = false;
  if ((*x)(2) == m.radius && (*x)(5) == 0.0) {  // rolling or resting, as a bounce left it
    *x = RollStep(m, *x, h, jacobian);
    return h;
  }
  // Falling at the floor, or slowly just above it (a state from a filter update):
  // the impact is now.
  if ((*x)(5) <= 0.0 && ((*x)(2) <= m.radius || m.OnFloor(*x))) {
    *impact = true;
    return 0.0;
  }
  BallState trial = MidpointStep(m, *x, h, false, nullptr);
  if (trial(2) >= m.radius || trial(5) >= 0.0) {
    *x = MidpointStep(m, *x, h, false, jacobian);
    return h;
  }
  const double t = ImpactTime(m, *x, h);
  *x = MidpointStep(m, *x, t, false, jacobian);
  *impact = true;
  return t;
}

}  // namespace

std::optional<core::ParamError> BallFlightModel::Validate() const {
  using core::ParamError;
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(radius)) return ParamError{"radius", "must be > 0 (m)"};
  if (!positive(mass)) return ParamError{"mass", "must be > 0 (kg)"};
  if (!(inertia_factor > 0.0 && inertia_factor <= 1.0)) return ParamError{"inertia_factor", "must lie in (0, 1]"};
  if (!(drag_coefficient >= 0.0) || !std::isfinite(drag_coefficient)) {
    return ParamError{"drag_coefficient", "must be >= 0"};
  }
  if (!(air_density >= 0.0) || !std::isfinite(air_density)) return ParamError{"air_density", "must be >= 0 (kg/m^3)"};
  if (!positive(gravity)) return ParamError{"gravity", "must be > 0 (m/s^2)"};
  if (!(restitution >= 0.0 && restitution < 1.0)) return ParamError{"restitution", "must lie in [0, 1)"};
  if (!(friction >= 0.0) || !std::isfinite(friction)) return ParamError{"friction", "must be >= 0"};
  if (!(rolling_resistance >= 0.0) || !std::isfinite(rolling_resistance)) {
    return ParamError{"rolling_resistance", "must be >= 0"};
  }
  if (!positive(bounce_min_speed)) return ParamError{"bounce_min_speed", "must be > 0 (m/s)"};
  if (!(max_step > 0.0 && max_step <= 0.05)) return ParamError{"max_step", "must lie in (0, 0.05] (s)"};
  return std::nullopt;
}

double BallFlightModel::DragFactor() const {
  return air_density * drag_coefficient * core::kPi * radius * radius / (2.0 * mass);
}

bool BallFlightModel::OnFloor(const BallState& x) const {
  // The height a bounce_min_speed hop reaches: a slow ball this close to the floor is on it.
  const double tolerance = bounce_min_speed * bounce_min_speed / (2.0 * gravity);
  return x(2) <= radius + tolerance && std::abs(x(5)) < bounce_min_speed;
}

BallState PropagateBall(const BallFlightModel& model, const BallState& x, double dt,
                        BallJacobian* jacobian, bool* bounced) {
  BallState s = x;
  if (jacobian) jacobian->setIdentity();
  if (bounced) *bounced = false;
  if (!(dt > 0.0)) return s;
  double t = 0.0;
  while (t < dt) {
    bool impact = false;
    t += StepOnce(model, &s, std::min(model.max_step, dt - t), jacobian, &impact);
    if (impact) {
      Bounce(model, &s, jacobian);
      if (bounced) *bounced = true;
    }
  }
  return s;
}

std::optional<BallEvent> PredictLanding(const BallFlightModel& model, const BallState& x, double horizon) {
  if (model.OnFloor(x)) return std::nullopt;
  BallState s = x;
  double t = 0.0;
  while (t < horizon) {
    bool impact = false;
    t += StepOnce(model, &s, std::min(model.max_step, horizon - t), nullptr, &impact);
    if (impact) return BallEvent{t, s.head<3>(), s.tail<3>()};
    if (model.OnFloor(s)) return std::nullopt;
  }
  return std::nullopt;
}

std::optional<BallEvent> PredictPlaneCrossing(const BallFlightModel& model, const BallState& x,
                                              double plane_x, double horizon) {
  if (x(0) == plane_x) return BallEvent{0.0, x.head<3>(), x.tail<3>()};
  BallState s = x;
  double t = 0.0;
  while (t < horizon) {
    const BallState before = s;
    bool impact = false;
    const double h = StepOnce(model, &s, std::min(model.max_step, horizon - t), nullptr, &impact);
    if (impact) Bounce(model, &s, nullptr);
    const double a = before(0) - plane_x;
    const double b = s(0) - plane_x;
    if ((a < 0.0) != (b < 0.0) || b == 0.0) {
      const double w = a / (a - b);  // linear within the step
      const BallState at = before + w * (s - before);
      return BallEvent{t + w * h, at.head<3>(), at.tail<3>()};
    }
    t += h;
    if (model.OnFloor(s) && s.segment<2>(3).isZero(0.0)) return std::nullopt;  // stopped
  }
  return std::nullopt;
}

}  // namespace omnisim::localization
