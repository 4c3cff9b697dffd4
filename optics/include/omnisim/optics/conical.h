// Conical mirror + pinhole (Sun, Cao and Hong 2004): no single viewpoint.
//
//                z (mirror axis)
//     ___________^___________    base (rim) at z = H = base_radius / tan(tau), radius base_radius
//     \          |          /
//      \   tau ->|<-       /     surface: sqrt(x^2 + y^2) = z tan(tau), 0 <= z <= H
//       \        |        /      tau = half_angle, between the axis and the surface
//        \       |       /
//         \______|______/
//                o  apex = sensor origin, pointing down at the camera
//                |
//                o  pinhole at (0, 0, -pinhole_distance), looking along +z
//
// The normal of a cone lies in the plane through the axis and the point, so reflection is a
// planar problem: mirroring the world point across the cone's generator line in that plane and
// joining the mirrored point to the pinhole gives the reflection point in closed form.
// Unproject returns the reflected ray, starting on the mirror surface.
// A cone's tangent plane is the same along a whole generator, so every reflected ray at azimuth
// phi, extended backwards, passes through one point: the pinhole's mirror image C'(phi) in that
// plane (the ray's "virtual pinhole"). These viewpoints lie on a circle around the axis
// (ViewpointCircle); the camera is central per azimuth (docs/rendering.md renders it that way).
// Valid region: mirror points with blind_radius <= radius <= base_radius, imaged inside the
// image; world points on the air side of the cone and off the axis.
#pragma once

#include <cmath>

#include "omnisim/optics/types.h"

namespace omnisim::optics {

// The circle on which a non-central camera's viewpoints lie: in the plane z = centre.z(),
// around the axis through `centre` parallel to the sensor's z axis.
struct ViewpointCircle {
  Vec3 centre;    // sensor frame, metres
  double radius;  // metres
};

class ConicalCamera {
 public:
  struct Params {
    ImageSize image;
    Pinhole pinhole;
    double half_angle = 0.0;        // tau, radians, in (0, pi/2)
    double base_radius = 0.0;       // radius of the mirror's base (its rim), metres
    double pinhole_distance = 0.0;  // apex to pinhole, metres
    double blind_radius = 0.0;      // mirror radius below which nothing is imaged, metres
  };

  static std::optional<ParamError> Validate(const Params& params);
  // Throws std::invalid_argument when Validate(params) fails.
  explicit ConicalCamera(const Params& params);

  std::optional<Vec2> Project(const Vec3& p_sensor) const;
  // Non-central model: the ray starts at the reflection point on the mirror surface.
  std::optional<Ray> Unproject(const Vec2& px) const;

  // Point of the mirror hit by the pinhole ray through px (sensor frame), if any.
  std::optional<Vec3> MirrorPoint(const Vec2& px) const;
  // Unit outward normal of the cone at a point on it (off the axis).
  Vec3 MirrorNormal(const Vec3& p_mirror) const;
  // The virtual pinhole of the ray reflected at mirror point p_mirror (sensor frame, metres,
  // off the axis): the pinhole mirrored in the cone's tangent plane there, C'(phi) for the
  // point's azimuth phi; the reflected ray, extended backwards, passes through it. Sensor frame,
  // metres; it lies on viewpoint_circle().
  Vec3 VirtualPinhole(const Vec3& p_mirror) const;
  // |p_mirror - VirtualPinhole(p_mirror)|, metres: how far the ray reflected at p_mirror starts
  // beyond its viewpoint (equal to the pinhole's distance from p_mirror).
  double VirtualPinholeDistance(const Vec3& p_mirror) const;
  // The circle of the virtual pinholes C'(phi) = (-r' cos phi, -r' sin phi, z') of all
  // azimuths phi: centre (0, 0, z'), z' = -pinhole_distance cos(2 tau), and radius
  // r' = pinhole_distance sin(2 tau); sensor frame, metres.
  ViewpointCircle viewpoint_circle() const;

  double height() const { return params_.base_radius / std::tan(params_.half_angle); }
  Vec3 pinhole_position() const { return {0.0, 0.0, -params_.pinhole_distance}; }
  const Params& params() const { return params_; }
  const ImageSize& image() const { return params_.image; }

 private:
  bool OnMirror(double radius) const;

  Params params_;
};

}  // namespace omnisim::optics
