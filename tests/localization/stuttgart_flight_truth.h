// The truth of a ball's flight for the tracker tests: the physics of stuttgart_ball_flight.h
// (gravity, quadratic drag, the Magnus lift, the carpet bounce with the spin it gives, rolling)
// integrated independently, by RK4 with 0.1 ms steps and each impact located within its step.
#pragma once

#include <vector>

#include "omnisim/localization/stuttgart_ball_flight.h"

namespace omnisim::localization::testing {

class FlightTruth {
 public:
  FlightTruth(const BallFlightModel& model, const BallState& start, double duration);

  // The state at t in [0, duration] (the nearest 0.1 ms sample, linearly interpolated).
  BallState At(double t) const;
  const std::vector<BallState>& bounces() const { return bounces_; }  // just before each impact
  const std::vector<double>& bounce_times() const { return bounce_times_; }

 private:
  double step_ = 1e-4;
  std::vector<BallState> samples_;
  std::vector<BallState> bounces_;
  std::vector<double> bounce_times_;
};

}  // namespace omnisim::localization::testing
