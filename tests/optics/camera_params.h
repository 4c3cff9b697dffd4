// Parameter sets shared by the optics tests: three per model, chosen so that between them the
// invariant checks cross every kind of valid-region boundary (mirror rim, blind radius, lens
// circle max_theta, image border, the conical apex) with fx != fy, off-centre principal points
// and different image sizes.
#pragma once

#include <cmath>

#include "omnisim/core/math.h"
#include "omnisim/optics/camera.h"

namespace omnisim::optics::testing {

// --- perspective ---------------------------------------------------------------------------

// VGA, square pixels, centred.
inline PerspectiveCamera::Params PerspectiveSetA() {
  PerspectiveCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {525.0, 525.0, 319.5, 239.5};
  return p;
}

// 720p, fx != fy, principal point off centre.
inline PerspectiveCamera::Params PerspectiveSetB() {
  PerspectiveCamera::Params p;
  p.image = {1280, 720};
  p.pinhole = {900.0, 870.0, 700.3, 330.8};
  return p;
}

// Tiny odd-sized image, principal point near a corner, strongly non-square pixels.
inline PerspectiveCamera::Params PerspectiveSetC() {
  PerspectiveCamera::Params p;
  p.image = {97, 61};
  p.pinhole = {40.0, 55.0, 10.2, 50.1};
  return p;
}

// --- hyperbolic ----------------------------------------------------------------------------

// A small commercial-size mirror (a = 28.1 mm, b = 23.4 mm), rim fully inside a VGA image,
// no blind zone. Rim at 0.3647 rad tangent -> about 219 px.
inline HyperbolicCamera::Params HyperbolicSetA() {
  HyperbolicCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {600.0, 600.0, 319.5, 239.5};
  p.a = 0.0281;
  p.b = 0.0234;
  p.rim_radius = 0.03;
  p.blind_radius = 0.0;
  return p;
}

// Larger mirror, fx != fy, off-centre principal point, blind zone of 8 mm (the camera hole).
// Rim ellipse about 258 x 240 px, inside the 800 x 600 image.
inline HyperbolicCamera::Params HyperbolicSetB() {
  HyperbolicCamera::Params p;
  p.image = {800, 600};
  p.pinhole = {700.0, 650.0, 410.3, 290.7};
  p.a = 0.04;
  p.b = 0.03;
  p.rim_radius = 0.045;
  p.blind_radius = 0.008;
  return p;
}

// Wide mirror (rim tangent 0.6673 -> about 227 px) in a letterbox 480 x 240 image: the rim
// is seen at the left and right, the top and bottom of the image cut it.
inline HyperbolicCamera::Params HyperbolicSetC() {
  HyperbolicCamera::Params p;
  p.image = {480, 240};
  p.pinhole = {340.0, 340.0, 230.0, 115.0};
  p.a = 0.02;
  p.b = 0.03;
  p.rim_radius = 0.05;
  p.blind_radius = 0.005;
  return p;
}

// --- conical -------------------------------------------------------------------------------

// tau = 60 deg, no blind zone (the apex itself is the only hole), rim about 162 px.
inline ConicalCamera::Params ConicalSetA() {
  ConicalCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {500.0, 500.0, 319.5, 239.5};
  p.half_angle = 60.0 * core::kDegToRad;
  p.base_radius = 0.04;
  p.pinhole_distance = 0.1;
  p.blind_radius = 0.0;
  return p;
}

// tau = 65 deg, fx != fy, off-centre, blind radius 10 mm; rim about 300 x 281 px.
inline ConicalCamera::Params ConicalSetB() {
  ConicalCamera::Params p;
  p.image = {800, 600};
  p.pinhole = {620.0, 580.0, 405.2, 288.9};
  p.half_angle = 65.0 * core::kDegToRad;
  p.base_radius = 0.05;
  p.pinhole_distance = 0.08;
  p.blind_radius = 0.01;
  return p;
}

// tau = 70 deg, rim (about 148 px) cut by the top and bottom of a 320 x 240 image.
inline ConicalCamera::Params ConicalSetC() {
  ConicalCamera::Params p;
  p.image = {320, 240};
  p.pinhole = {300.0, 300.0, 170.0, 110.0};
  p.half_angle = 70.0 * core::kDegToRad;
  p.base_radius = 0.03;
  p.pinhole_distance = 0.05;
  p.blind_radius = 0.004;
  return p;
}

// --- fisheye -------------------------------------------------------------------------------

// Gamallo et al.'s 185-degree lens: r = 230 tan(theta / 2), max_theta = 92.5 deg; the lens
// circle (240.2 px) just overflows the top and bottom of the VGA image.
inline FisheyeCamera::Params FisheyeSetA() {
  FisheyeCamera::Params p;
  p.image = {640, 480};
  p.a = 230.0;
  p.b = 2.0;
  p.c = 0.0;
  p.d = 1.0;
  p.u0 = 320.0;
  p.v0 = 240.0;
  p.beta = 1.0;
  p.max_theta = 92.5 * core::kDegToRad;
  return p;
}

// c != 0, beta != 1, a 280-degree field of view: r = 150 tan(theta / 3) + 40 sin(theta / 3).
inline FisheyeCamera::Params FisheyeSetB() {
  FisheyeCamera::Params p;
  p.image = {512, 400};
  p.a = 150.0;
  p.b = 3.0;
  p.c = 40.0;
  p.d = 3.0;
  p.u0 = 250.5;
  p.v0 = 190.25;
  p.beta = 1.25;
  p.max_theta = 140.0 * core::kDegToRad;
  return p;
}

// Negative c (still monotonic), beta < 1, lens circle entirely inside the image.
inline FisheyeCamera::Params FisheyeSetC() {
  FisheyeCamera::Params p;
  p.image = {800, 800};
  p.a = 300.0;
  p.b = 2.5;
  p.c = -60.0;
  p.d = 1.5;
  p.u0 = 410.0;
  p.v0 = 395.0;
  p.beta = 0.9;
  p.max_theta = 100.0 * core::kDegToRad;
  return p;
}

}  // namespace omnisim::optics::testing
