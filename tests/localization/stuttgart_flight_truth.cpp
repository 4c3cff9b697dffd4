#include "stuttgart_flight_truth.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace omnisim::localization::testing {
namespace {

// Gravity, drag and the Magnus lift of a ball spinning at w (sim/ball.h's forces).
BallState Air(const BallFlightModel& m, const BallState& x, const Eigen::Vector3d& w) {
  BallState f;
  const Eigen::Vector3d v = x.tail<3>();
  f.head<3>() = v;
  f.tail<3>() = -m.DragFactor() * v.norm() * v - Eigen::Vector3d(0.0, 0.0, m.gravity);
  const Eigen::Vector3d side = w.cross(v);
  if (side.norm() > 0.0 && v.norm() > 0.0) {
    const double lift = std::min(m.magnus_lift_slope * m.radius * w.norm() / v.norm(), m.magnus_max_lift);
    const double area = 3.14159265358979323846 * m.radius * m.radius;
    f.tail<3>() += 0.5 * m.air_density * area * lift * v.squaredNorm() / m.mass * side.normalized();
  }
  return f;
}

BallState Rk4(const BallFlightModel& m, const BallState& x, double h, const Eigen::Vector3d& w) {
  const BallState k1 = Air(m, x, w);
  const BallState k2 = Air(m, x + 0.5 * h * k1, w);
  const BallState k3 = Air(m, x + 0.5 * h * k2, w);
  const BallState k4 = Air(m, x + h * k3, w);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace

FlightTruth::FlightTruth(const BallFlightModel& m, const BallState& start, double duration) {
  BallState x = start;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  // the spin, rad/s: none at the kick
  bool rolling = false;
  const double k = m.inertia_factor;
  samples_.push_back(x);
  for (double t = 0.0; t < duration; t += step_) {
    if (rolling) {
      Eigen::Vector2d v = x.segment<2>(3);
      const double speed = v.norm();
      if (speed > 0.0) {
        const double decel = m.rolling_resistance * m.gravity / (1.0 + k) + m.DragFactor() * speed * speed;
        const double new_speed = std::max(0.0, speed - decel * step_);
        x.head<2>() += 0.5 * (speed + new_speed) * step_ * v / speed;
        x.segment<2>(3) = v / speed * new_speed;
      }
    } else {
      BallState next = Rk4(m, x, step_, w);
      if (next(2) < m.radius && next(5) < 0.0) {
        // Locate the impact by bisection on the step's length.
        double lo = 0.0, hi = step_;
        for (int i = 0; i < 40; ++i) {
          const double mid = 0.5 * (lo + hi);
          (Rk4(m, x, mid, w)(2) < m.radius ? hi : lo) = mid;
        }
        BallState hit = Rk4(m, x, hi, w);
        bounces_.push_back(hit);
        bounce_times_.push_back(t + hi);
        // The contact point's sliding velocity v + w x (-r z), and the friction impulse
        // against it, whose torque spins the shell: I dw = (-r z) x (m dv).
        const double vz = hit(5);
        const Eigen::Vector3d down(0.0, 0.0, -m.radius);
        const Eigen::Vector3d vt(hit(3), hit(4), 0.0);
        const Eigen::Vector3d slide = vt + w.cross(down);
        const double loss = std::min(m.friction * (1.0 + m.restitution) * -vz, k / (1.0 + k) * slide.norm());
        if (slide.norm() > 0.0) {
          const Eigen::Vector3d dv = -loss * slide.normalized();
          hit.segment<2>(3) += dv.head<2>();
          w += down.cross(dv) / (k * m.radius * m.radius);
        }
        hit.segment<2>(3) *= m.bounce_retention;
        w.head<2>() *= m.bounce_retention;
        hit(2) = m.radius;
        hit(5) = -m.restitution * vz;
        if (hit(5) < m.bounce_min_speed) {
          hit(5) = 0.0;
          rolling = true;
        }
        next = rolling ? hit : Rk4(m, hit, step_ - hi, w);
      }
      x = next;
    }
    samples_.push_back(x);
  }
}

BallState FlightTruth::At(double t) const {
  const double i = std::clamp(t / step_, 0.0, static_cast<double>(samples_.size() - 1));
  const std::size_t i0 = static_cast<std::size_t>(std::floor(i));
  const std::size_t i1 = std::min(i0 + 1, samples_.size() - 1);
  const double w = i - static_cast<double>(i0);
  return (1.0 - w) * samples_[i0] + w * samples_[i1];
}

}  // namespace omnisim::localization::testing
