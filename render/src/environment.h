// Where the renderer rasterises the scene before it builds a camera's image: a set of
// perspective "faces" seen from one viewpoint, side by side in one atlas texture. Central
// omnidirectional cameras use the six faces of a cube; the perspective camera one face, its own
// frustum (rendered directly). Internal to render/; pure geometry, no GL.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/optics/camera.h"

namespace omnisim::render::detail {

// One perspective face. View coordinates q = face_T_sensor * (p_sensor - eye): x right, y up,
// z forward (right x up = -forward, as in OpenGL's camera, so outward faces stay counter-
// clockwise). A direction is imaged at a = x / z in [left, right], b = y / z in [bottom, top],
// which the viewport maps onto atlas texels [x0, x0 + width) x [y0, y0 + height).
struct Face {
  Eigen::Matrix3d face_T_sensor = Eigen::Matrix3d::Identity();
  double left = -1.0, right = 1.0, bottom = -1.0, top = 1.0;
  int x0 = 0, y0 = 0, width = 0, height = 0;
  // Cube: which of the six directions this face looks along (CubeFaceRotation), and the band of
  // up-tangents b = y / z whose directions it holds, [band_lo, band_hi) (-inf and +inf at the
  // cube face's own edges). A cube face is one face, or a stack of bands of its rows, each with
  // its own texel density (MakeBandedCube). -1 for the perspective view.
  int cube_face = -1;
  double band_lo = -1e300, band_hi = 1e300;

  // Atlas position (texel units: texel (i, j) covers [i, i + 1) x [j, j + 1)) of a direction
  // in view coordinates with z > 0.
  Eigen::Vector2d AtlasPoint(const Eigen::Vector3d& q) const;
  Eigen::Vector2d AtlasFromTangent(const Eigen::Vector2d& ab) const;
  // Atlas texels per unit of tangent, along x and y (a diagonal Jacobian).
  Eigen::Vector2d TexelsPerTangent() const;
};

struct Environment {
  std::vector<Face> faces;
  bool cube = true;      // six cube faces (pick by dominant axis) or one perspective face
  int face_size = 0;     // cube: the most texels across any face's core (90 degrees); 0 for
                         // perspective
  int guard = 0;         // cube: extra texels rendered around each face's core
  bool banded = false;   // cube: some cube face is split into bands (faces != the six)
  int atlas_width = 0;
  int atlas_height = 0;

  // The face that holds direction d_sensor, or -1 (perspective: behind or outside the frustum).
  int FaceOf(const Eigen::Vector3d& d_sensor) const;
  std::optional<Eigen::Vector2d> AtlasPoint(const Eigen::Vector3d& d_sensor) const;
};

// The cube's faces: +x, -x, +y, -y, +z, -z (index 2 * axis + (negative ? 1 : 0)), as rows of
// face_T_sensor (right, up, forward).
Eigen::Matrix3d CubeFaceRotation(int face);

// Six 90-degree faces, face i with sizes[i] = (texels across, texels up) in its core (0 x 0: a
// face nobody looks at) and `guard` texels of margin rendered around it (a slightly wider
// frustum); faces 0-2 side by side in the atlas's first row, 3-5 in the second.
Environment MakeCube(const std::array<Eigen::Vector2i, 6>& sizes, int guard);

// One band of a cube face's rows: the directions of cube face `cube_face` whose up-tangent lies
// in [select_lo, select_hi), imaged with `core` texels (across, up) over the tangents
// [-1, 1] x [core_bottom, core_top], plus the guard band around them.
struct FaceBand {
  int cube_face = 0;
  double select_lo = -1e300, select_hi = 1e300;
  double core_bottom = -1.0, core_top = 1.0;
  Eigen::Vector2i core = Eigen::Vector2i::Zero();
};
// The cube as bands (each cube face's bands in order of b, bottom up, covering all of it),
// packed into the atlas in shelves.
Environment MakeBandedCube(const std::vector<FaceBand>& bands, int guard);
// A perspective camera's own frustum (optics::Camera::perspective_frustum) over its image of
// `image` pixels, at `scale` texels per pixel (odd, so a pixel centre is a texel centre).
Environment MakePerspectiveView(const optics::Frustum& frustum, const optics::ImageSize& image,
                                int scale);

}  // namespace omnisim::render::detail
