// Gauss-Newton on a pixel: shared by the misaligned hyperbolic mirror's Project (hyperbolic.cpp)
// and the test that measures its one-viewpoint approximation (tests/optics/
// viewpoint_shift_test.cpp, the exact pixel of a point). Internal to optics.
#pragma once

#include <cmath>
#include <optional>

#include <Eigen/LU>

#include "omnisim/optics/types.h"

namespace omnisim::optics::internal {

// The pixel that drives residual(px) (an std::optional<Vec2>, nullopt where it is undefined) to
// zero, by Gauss-Newton from `px` with a central-difference Jacobian (steps of 1e-4 px): at most
// `iterations` steps, stopping after one shorter than `step_tolerance` pixels. nullopt when the
// residual, its Jacobian or a step is undefined on the way; the caller checks the residual at the
// answer (convergence is its to judge).
template <class Residual>
std::optional<Vec2> SolvePixel(const Residual& residual, Vec2 px, int iterations, double step_tolerance) {
  constexpr double kStep = 1e-4;  // pixels, central differences
  for (int iteration = 0; iteration < iterations; ++iteration) {
    const auto f = residual(px);
    if (!f) return std::nullopt;
    Eigen::Matrix2d jacobian;
    for (int axis = 0; axis < 2; ++axis) {
      const Vec2 h = axis == 0 ? Vec2(kStep, 0.0) : Vec2(0.0, kStep);
      const auto fp = residual(px + h), fm = residual(px - h);
      if (!fp || !fm) return std::nullopt;
      jacobian.col(axis) = (*fp - *fm) / (2.0 * kStep);
    }
    if (!(std::abs(jacobian.determinant()) > 0.0)) return std::nullopt;
    const Vec2 step = jacobian.partialPivLu().solve(*f);
    if (!step.allFinite()) return std::nullopt;
    px -= step;
    if (step.norm() < step_tolerance) break;
  }
  return px;
}

}  // namespace omnisim::optics::internal
