// The ball: a FIFA size 5 football in Bullet, plus the air forces Bullet does not model.
//
// Every step the simulation applies, at the ball's centre (world frame, SI units),
//   drag    F_d = -1/2 rho Cd A |v| v                          (A = pi r^2)
//   Magnus  F_m =  1/2 rho A C_L |v|^2 unit(omega x v),  C_L = min(lift_slope * S, max_lift),
//           S = r |omega| / |v| (the spin ratio)
// and Bullet's own linear and angular damping are zero, so these are the only air effects.
// Contact with the floor, goals and robots is Bullet's; the surfaces carry the coefficients
// (world.h, Material).
//
// Constants and where they come from (docs/physics.md has the reasoning):
//   radius 0.11 m, mass 0.43 kg    FIFA Laws of the Game, law 2: circumference 68-70 cm,
//                                  410-450 g at the start of the match.
//   inertia_factor 2/3             a thin spherical shell, I = 2/3 m r^2 (a football is a
//                                  pressurised shell; the bladder and panels are thin).
//   drag_coefficient 0.25          the supercritical value for a football above ~12 m/s
//                                  (Goff & Carre 2009; Asai et al. 2007); the issue asks
//                                  for about 0.25. Below the drag crisis it is nearer 0.4-0.5;
//                                  this model keeps one constant Cd.
//   magnus_lift_slope 1.0,
//   magnus_max_lift 0.35           C_L grows about like S for a football and levels off near
//                                  0.3-0.4 (Goff & Carre 2010, "Soccer ball lift coefficients
//                                  via trajectory analysis").
#pragma once

#include <optional>
#include <string>

#include "omnisim/core/param_error.h"

namespace omnisim::sim {

inline constexpr double kFifaSize5Radius = 0.11;  // m
inline constexpr double kFifaSize5Mass = 0.43;    // kg
inline constexpr double kThinShellInertiaFactor = 2.0 / 3.0;
inline constexpr double kBallDragCoefficient = 0.25;
inline constexpr double kBallMagnusLiftSlope = 1.0;
inline constexpr double kBallMagnusMaxLift = 0.35;

struct BallSpec {
  double radius = kFifaSize5Radius;                 // m
  double mass = kFifaSize5Mass;                     // kg
  double inertia_factor = kThinShellInertiaFactor;  // k in I = k m r^2
  double drag_coefficient = kBallDragCoefficient;   // Cd, dimensionless
  double magnus_lift_slope = kBallMagnusLiftSlope;  // dC_L/dS; 0 switches the Magnus force off
  double magnus_max_lift = kBallMagnusMaxLift;      // cap on C_L

  // The first broken rule (key "radius", "mass", ...), or nothing.
  std::optional<core::ParamError> Validate() const;
};

}  // namespace omnisim::sim
