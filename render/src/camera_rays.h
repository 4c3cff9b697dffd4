// Per camera, once: where every pixel's rays look in the environment atlas. Internal.
//
// For each pixel the centre ray (id, distance) and s x s sub-pixel rays (colour) are
// unprojected through the camera model and turned into atlas positions. The viewpoint of the
// environment is the sensor origin for central cameras. For the conical mirror (no single
// viewpoint) every ray at azimuth phi passes through the mirror image C'(phi) of the pinhole in
// the cone's tangent plane; those points lie on a circle (optics::Camera::viewpoint_circle, of
// radius warp_radius = D sin(2 tau) around the axis at height -D cos(2 tau)). The renderer
// moves each world point horizontally away from the axis by warp_radius (the "warp"), which
// takes C'(phi) of the point's azimuth to the circle's centre `eye`: rays from eye in the
// warped world are exactly the mirror's rays.
//
// BuildCameraRays works in three phases: it samples every pixel's ray and its footprint in the
// tangent plane of the face it looks into, chooses the environment (the perspective frustum,
// or the cube with each face, or band of a face, sized for its pixels), and packs the tables.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "environment.h"
#include "omnisim/optics/camera.h"
#include "omnisim/render/renderer.h"

namespace omnisim::render::detail {

struct TexelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1); empty when x1 <= x0
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

struct CameraRays {
  Environment environment;
  Eigen::Vector3d eye_sensor = Eigen::Vector3d::Zero();  // viewpoint of the environment
  double warp_radius = 0.0;   // conical with correction: r' (metres); 0 otherwise
  int width = 0, height = 0;  // camera image, pixels
  int samples = 1;            // s, sub-pixel rays per axis
  // Per pixel (row-major, row 0 = top): atlas x, atlas y of the centre ray, distance offset
  // (metres, subtracted from the environment's distance to measure from the ray's origin), and
  // flags: 0 where the centre has no ray; else 1 + 2 * mask + 2^17 * face, where bit k of mask
  // is set when sub-pixel ray k exists (k = j s + i for the ray at ((i + 0.5) / s - 0.5,
  // (j + 0.5) / s - 0.5) from the centre) and face is the centre ray's face.
  std::vector<float> centre;
  // Per pixel: d(atlas x, atlas y) / d(u, v) at the centre, in the centre ray's face (columns
  // d/du then d/dv). The sub-pixel rays are centre + J * offset, which stays exact to second
  // order and, at a face's edge, lands in the face's guard band rather than the next face.
  std::vector<float> jacobian;
  // Whether some sub-pixel ray's bilinear footprint would reach past its centre ray's face
  // (guard band included): only then does the mapping pass clamp the sub-pixel rays, which
  // otherwise costs it a twentieth of a frame for nothing (docs/rendering.md).
  bool clamp_to_face = false;
  std::vector<TexelRect> face_use;  // per face: the atlas texels any ray looks at (+ margin)
  TexelRect image_use;              // the pixels whose centre has a ray (their bounding box)
  double pixel_angle = 0.0;  // tangent units between neighbouring pixel rays, 5th percentile
  // The lowest and highest elevations (radians above the sensor's xy plane) of any pixel ray.
  double min_elevation = 0.0;
  double max_elevation = 0.0;
};

// Texels across a face (along one axis) that the options ask for, given how far one pixel
// reaches along that axis (tangent units; radians near the face's centre).
int ChooseFaceSize(const RenderOptions& options, double tangent_per_pixel);

CameraRays BuildCameraRays(const optics::Camera& camera, const RenderOptions& options);

}  // namespace omnisim::render::detail
