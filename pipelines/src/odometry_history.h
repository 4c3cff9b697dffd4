// The robot's recent dead-reckoning poses by time, which every pipeline's estimator keeps to
// carry a frame's result from its stamp to now (internal to pipelines/src).
#pragma once

#include <cmath>
#include <deque>
#include <utility>

#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"

namespace omnisim::pipelines::internal {

class OdometryHistory {
 public:
  // Keeps the samples of the last `window` seconds, and the one just before them.
  explicit OdometryHistory(double window) : window_(window) {}

  // A sample at time t (s); samples not later than the last one are ignored.
  void Add(double t, const core::Pose2& odom_T_robot) {
    if (!samples_.empty() && t <= samples_.back().first) return;
    samples_.emplace_back(t, odom_T_robot);
    while (samples_.size() > 2 && samples_[1].first < t - window_) samples_.pop_front();
  }

  // Linear between the samples around t (the yaw by its shortest turn); the nearest end
  // outside them. Needs a sample.
  core::Pose2 At(double t) const {
    if (t <= samples_.front().first) return samples_.front().second;
    for (std::size_t i = 1; i < samples_.size(); ++i) {
      if (samples_[i].first < t) continue;
      const auto& [t0, a] = samples_[i - 1];
      const auto& [t1, b] = samples_[i];
      const double u = (t - t0) / (t1 - t0);
      const double turn = std::remainder(b.yaw - a.yaw, core::kTwoPi);
      return core::Pose2{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y),
                         std::remainder(a.yaw + u * turn, core::kTwoPi)};
    }
    return samples_.back().second;
  }

  // The sample nearest to t (the earlier one on a tie). Needs a sample.
  core::Pose2 Nearest(double t) const {
    const auto* best = &samples_.front();
    for (const auto& sample : samples_) {
      if (std::abs(sample.first - t) < std::abs(best->first - t)) best = &sample;
    }
    return best->second;
  }

  bool empty() const { return samples_.empty(); }

 private:
  double window_;  // s
  std::deque<std::pair<double, core::Pose2>> samples_;
};

}  // namespace omnisim::pipelines::internal
