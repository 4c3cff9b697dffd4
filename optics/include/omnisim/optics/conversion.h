// Exact conversions from omnisim's physical models to the calibration toolboxes' models.
//
// The hyperbolic mirror is exactly a unified (Mei) camera (docs/cameras.md): for the unit
// direction d of a point in the hyperbolic sensor frame,
//   u = cx + fx k dx / (xi - dz),  v = cy + fy k dy / (xi - dz),
//   e = c / a,  xi = 2e / (1 + e^2),  k = b^2 / (a^2 + c^2).
// The unified model's frame is OpenCV's (its +z is the optical axis seen at the image centre),
// which here is the hyperbolic frame turned by pi about x: p_unified = (x, -y, -z). That turn
// flips y as well, which fy' = -fy k flips back: the unified camera has a negative fy, the
// mirror image a catadioptric camera sees. The rim and the blind radius become the field:
// max_theta and min_theta are the angles from -z (hyperbolic) of the rim's and the blind
// radius's mirror points, seen from F1. The one thing the unified model cannot say is that a
// point inside the mirror (between F1 and the mirror surface) is not seen.
#pragma once

#include <Eigen/Geometry>

#include "omnisim/optics/hyperbolic.h"
#include "omnisim/optics/unified.h"

namespace omnisim::optics {

struct UnifiedFromHyperbolicResult {
  UnifiedCamera::Params params;
  // The rotation taking hyperbolic sensor-frame coordinates to the unified camera's frame:
  // diag(1, -1, -1), a turn of pi about x. Mount the unified camera at
  // robot_T_sensor * unified_R_hyperbolic.transpose() to see what the hyperbolic camera sees.
  Eigen::Matrix3d unified_R_hyperbolic;
};

UnifiedFromHyperbolicResult UnifiedFromHyperbolic(const HyperbolicCamera::Params& hyperbolic);

}  // namespace omnisim::optics
