#include "omnisim/localization/stuttgart_ball_flight.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "omnisim/core/math.h"

namespace omnisim::localization {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kJacobianMinSpeed = 0.05;  // m/s

// The Magnus acceleration of a ball spinning at omega (world, rad/s) moving at v, as sim/ball.h
// applies it: 1/2 rho A C_L |v|^2 unit(omega x v) / m, C_L = min(slope r |omega| / |v|, max).
Vec3 MagnusAcceleration(const BallFlightModel& m, const Vec3& v, const Vec3& omega) {
  const double speed = v.norm();
  const Vec3 side = omega.cross(v);
  const double side_norm = side.norm();
  if (!(m.magnus_lift_slope > 0.0) || !(speed > 0.0) || !(side_norm > 0.0)) return Vec3::Zero();
  const double lift = std::min(m.magnus_lift_slope * m.radius * omega.norm() / speed, m.magnus_max_lift);
  const double area = core::kPi * m.radius * m.radius;
  return 0.5 * m.air_density * area * lift * speed * speed / m.mass * (side / side_norm);
}

// The spin of a ball rolling without slipping at ground velocity v: omega x (-r z) = -v.
Vec3 RollingSpin(const BallFlightModel& m, const Eigen::Vector2d& v) {
  return Vec3(-v.y(), v.x(), 0.0) / m.radius;
}

// dx/dt and, with `a`, its Jacobian, in the air or rolling on the floor. In the air the spin
// adds the Magnus force; its Jacobian is left out (the spin is a parameter of the model, not
// part of the state, and the lift's change with v within a step is second order).
BallState Derivative(const BallFlightModel& m, const BallState& x, bool rolling, BallJacobian* a,
                     const Vec3& spin) {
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
    f.tail<3>() += MagnusAcceleration(m, v, spin);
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
                       BallJacobian* jacobian, const Vec3& spin) {
  BallJacobian a0, a1;
  const BallState f0 = Derivative(m, x, rolling, jacobian ? &a0 : nullptr, spin);
  const BallState mid = x + 0.5 * h * f0;
  const BallState f1 = Derivative(m, mid, rolling, jacobian ? &a1 : nullptr, spin);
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

// A step on the floor; a ball slower than the step's loss of speed stops within it. The spin
// follows the rolling.
BallState RollStep(const BallFlightModel& m, const BallState& x, double h, BallJacobian* jacobian, Vec3* spin) {
  const double speed = x.segment<2>(3).norm();
  const double decel = m.rolling_resistance * m.gravity / (1.0 + m.inertia_factor) + m.DragFactor() * speed * speed;
  if (speed > decel * h) {
    const BallState out = MidpointStep(m, x, h, true, jacobian, *spin);
    *spin = RollingSpin(m, out.segment<2>(3));
    return out;
  }
  spin->setZero();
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

// The bounce at the floor: x is at the radius height moving down. The contact point slides at
// v_c = v_t + omega x (-r z); friction takes min(mu (1 + e) |v_z|, k_I / (1 + k_I) |v_c|) off
// v_t along -unit(v_c) (at most what stops the sliding) and gives its angular impulse to the
// spin: d omega = (-z x d v) / (k_I r). A ball that already spins as it rolls (after its first
// bounce) loses little. Returns whether the ball now rolls; `jacobian` is left-multiplied by
// the map's (the spin is a parameter).
bool Bounce(const BallFlightModel& m, BallState* x, BallJacobian* jacobian, Vec3* spin) {
  BallJacobian b = BallJacobian::Identity();
  const double vz = (*x)(5);
  const Eigen::Vector2d vt = x->segment<2>(3);
  const Eigen::Vector2d spin_contact(-m.radius * spin->y(), m.radius * spin->x());  // omega x (-r z)
  const Eigen::Vector2d vc = vt + spin_contact;
  const double vc_norm = vc.norm();
  const double k = m.inertia_factor;
  const double friction_loss = m.friction * (1.0 + m.restitution) * std::abs(vz);
  const double roll_loss = k / (1.0 + k) * vc_norm;
  if (vc_norm > 0.0) {
    const Eigen::Vector2d u = vc / vc_norm;
    Eigen::Vector2d dv;
    if (friction_loss < roll_loss) {
      dv = -friction_loss * u;
      b.block<2, 2>(3, 3) = Eigen::Matrix2d::Identity() -
                            friction_loss / vc_norm * (Eigen::Matrix2d::Identity() - u * u.transpose());
      b.block<2, 1>(3, 5) = m.friction * (1.0 + m.restitution) * u;
    } else {
      dv = -k / (1.0 + k) * vc;
      b.block<2, 2>(3, 3) = Eigen::Matrix2d::Identity() / (1.0 + k);
    }
    x->segment<2>(3) = vt + dv;
    *spin += Vec3(dv.y(), -dv.x(), 0.0) / (k * m.radius);
  }
  // What Bullet's contact takes off besides (identified, BallFlightModel::bounce_retention).
  x->segment<2>(3) *= m.bounce_retention;
  b.block<2, 6>(3, 0) *= m.bounce_retention;
  spin->head<2>() *= m.bounce_retention;
  (*x)(2) = m.radius;
  b.row(2).setZero();
  (*x)(5) = -m.restitution * vz;
  b(5, 5) = -m.restitution;
  const bool rolling = (*x)(5) < m.bounce_min_speed;
  if (rolling) {
    (*x)(5) = 0.0;
    b.row(5).setZero();
    *spin = RollingSpin(m, x->segment<2>(3));
  }
  if (jacobian) *jacobian = b * *jacobian;
  return rolling;
}

// A contact with an obstacle after a step: a centre closer than the radius to a box, moving
// into it, is pushed out along the contact normal and its normal velocity reflected. Returns
// whether one happened; `jacobian` is left-multiplied by the velocity map's.
bool Collide(const BallFlightModel& m, BallState* x, BallJacobian* jacobian) {
  bool hit = false;
  for (const BallObstacle& o : m.obstacles) {
    const Eigen::Matrix3d world_R_box = Eigen::AngleAxisd(o.yaw, Vec3::UnitZ()).toRotationMatrix();
    const Vec3 local = world_R_box.transpose() * (x->head<3>() - o.centre);
    const Vec3 closest = local.cwiseMax(-o.half_size).cwiseMin(o.half_size);
    const Vec3 gap = local - closest;
    const double distance = gap.norm();
    if (!(distance < m.radius) || !(distance > 1e-9)) continue;  // apart, or the centre inside
    const Vec3 n = world_R_box * (gap / distance);
    const double vn = x->tail<3>().dot(n);
    if (!(vn < 0.0)) continue;  // already leaving
    x->head<3>() += (m.radius - distance) * n;
    x->tail<3>() -= (1.0 + o.restitution) * vn * n;
    if (jacobian) {
      BallJacobian b = BallJacobian::Identity();
      b.bottomRightCorner<3, 3>() -= (1.0 + o.restitution) * n * n.transpose();
      *jacobian = b * *jacobian;
    }
    hit = true;
  }
  // A rolling ball turned back by a wall stays on the floor; one sent up leaves it.
  if (hit && (*x)(2) <= m.radius && (*x)(5) < 0.0) (*x)(5) = 0.0;
  return hit;
}

// One step of at most h from x: in the air it stops at an impact (before the bounce, *impact
// set). Returns the time advanced.
double StepOnce(const BallFlightModel& m, BallState* x, double h, BallJacobian* jacobian, bool* impact,
                Vec3* spin) {
  *impact = false;
  if ((*x)(2) == m.radius && (*x)(5) == 0.0) {  // rolling or resting, as a bounce left it
    *x = RollStep(m, *x, h, jacobian, spin);
    return h;
  }
  // Falling at the floor, or slowly just above it (a state from a filter update):
  // the impact is now.
  if ((*x)(5) <= 0.0 && ((*x)(2) <= m.radius || m.OnFloor(*x))) {
    *impact = true;
    return 0.0;
  }
  BallState trial = MidpointStep(m, *x, h, false, nullptr, *spin);
  if (trial(2) >= m.radius || trial(5) >= 0.0) {
    *x = MidpointStep(m, *x, h, false, jacobian, *spin);
    return h;
  }
  const double t = ImpactTime(m, *x, h);
  *x = MidpointStep(m, *x, t, false, jacobian, *spin);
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
  if (!(magnus_lift_slope >= 0.0) || !std::isfinite(magnus_lift_slope)) {
    return ParamError{"magnus_lift_slope", "must be >= 0 (0: no Magnus force)"};
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const BallObstacle& o = obstacles[i];
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    if (!o.centre.allFinite() || !std::isfinite(o.yaw)) return ParamError{key, "must be finite"};
    if (!(o.half_size.array() > 0.0).all() || !o.half_size.allFinite()) {
      return ParamError{key + ".half_size", "must be > 0 (m) each"};
    }
    if (!(o.restitution >= 0.0 && o.restitution <= 1.0)) return ParamError{key + ".restitution", "must lie in [0, 1]"};
  }
  if (!(bounce_retention > 0.0 && bounce_retention <= 1.0)) return ParamError{"bounce_retention", "must lie in (0, 1]"};
  if (!(magnus_max_lift >= 0.0) || !std::isfinite(magnus_max_lift)) return ParamError{"magnus_max_lift", "must be >= 0"};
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
                        BallJacobian* jacobian, bool* bounced, Eigen::Vector3d* spin) {
  BallState s = x;
  Vec3 own_spin = Vec3::Zero();
  Vec3* w = spin ? spin : &own_spin;
  if (jacobian) jacobian->setIdentity();
  if (bounced) *bounced = false;
  if (!(dt > 0.0)) return s;
  double t = 0.0;
  while (t < dt) {
    bool impact = false;
    t += StepOnce(model, &s, std::min(model.max_step, dt - t), jacobian, &impact, w);
    if (impact) {
      Bounce(model, &s, jacobian, w);
      if (bounced) *bounced = true;
    }
    if (!model.obstacles.empty() && Collide(model, &s, jacobian) && bounced) *bounced = true;
  }
  return s;
}

std::optional<BallEvent> PredictLanding(const BallFlightModel& model, const BallState& x, double horizon,
                                        const Eigen::Vector3d& spin) {
  if (model.OnFloor(x)) return std::nullopt;
  BallState s = x;
  Vec3 w = spin;
  double t = 0.0;
  while (t < horizon) {
    bool impact = false;
    t += StepOnce(model, &s, std::min(model.max_step, horizon - t), nullptr, &impact, &w);
    if (impact) return BallEvent{t, s.head<3>(), s.tail<3>()};
    if (!model.obstacles.empty()) Collide(model, &s, nullptr);
    if (model.OnFloor(s)) return std::nullopt;
  }
  return std::nullopt;
}

std::optional<BallEvent> PredictPlaneCrossing(const BallFlightModel& model, const BallState& x,
                                              double plane_x, double horizon, const Eigen::Vector3d& spin) {
  if (x(0) == plane_x) return BallEvent{0.0, x.head<3>(), x.tail<3>()};
  BallState s = x;
  Vec3 w = spin;
  double t = 0.0;
  while (t < horizon) {
    const BallState before = s;
    bool impact = false;
    const double h = StepOnce(model, &s, std::min(model.max_step, horizon - t), nullptr, &impact, &w);
    if (impact) Bounce(model, &s, nullptr, &w);
    if (!model.obstacles.empty()) Collide(model, &s, nullptr);
    const double a = before(0) - plane_x;
    const double b = s(0) - plane_x;
    if ((a < 0.0) != (b < 0.0) || b == 0.0) {
      const double wt = a / (a - b);  // linear within the step
      const BallState at = before + wt * (s - before);
      return BallEvent{t + wt * h, at.head<3>(), at.tail<3>()};
    }
    t += h;
    if (model.OnFloor(s) && s.segment<2>(3).isZero(0.0)) return std::nullopt;  // stopped
  }
  return std::nullopt;
}

}  // namespace omnisim::localization
