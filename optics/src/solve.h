// The inverse of an increasing function on a bracket, by safeguarded Newton: shared by the
// radial models' inversions (fisheye, kannala_brandt, scaramuzza). Internal to optics.
#pragma once

#include <cmath>
#include <optional>

namespace omnisim::optics::internal {

// The x in [0, hi] with value(x) = target, for a value() that increases on [0, hi], from the
// first guess `x`: Newton steps with slope(x), a bisection of the bracket kept round the root
// wherever a step would leave it; stops when a step or the bracket is under tolerance(x), or
// after 200 steps.
template <class Value, class Slope, class Tolerance>
double SolveIncreasing(const Value& value, const Slope& slope, double target, double hi, double x,
                       const Tolerance& tolerance) {
  double lo = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double f = value(x) - target;
    if (f == 0.0) return x;
    (f > 0.0 ? hi : lo) = x;
    double next = x - f / slope(x);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - x);
    x = next;
    if (step < tolerance(x) || hi - lo < tolerance(x)) break;
  }
  return x;
}

// Where value() stops increasing strictly on [0, hi], checked at samples + 1 evenly spaced
// points (its slope positive at each, each value above the one before): the first such x, or
// nullopt when it increases throughout. For smooth functions the dense check suffices.
template <class Value, class Slope>
std::optional<double> FirstNonIncreasing(const Value& value, const Slope& slope, double hi, int samples) {
  double previous = 0.0;
  for (int i = 0; i <= samples; ++i) {
    const double x = hi * i / samples;
    const double v = value(x);
    if (!(slope(x) > 0.0) || (i > 0 && !(v > previous))) return x;
    previous = v;
  }
  return std::nullopt;
}

}  // namespace omnisim::optics::internal
