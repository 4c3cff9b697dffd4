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

// --- the calibration toolboxes' central models ------------------------------------------------
// Each is bounded by its field (min_theta..max_theta from its axis) and the image.

namespace omnisim::optics::testing {

// A catadioptric calibration as cv::omnidir gives one: xi = 0.9, mild distortion, a ring from
// 10 to 115 degrees (the camera's own reflection in the middle), rim about 228 px inside VGA.
inline UnifiedCamera::Params UnifiedSetA() {
  UnifiedCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {120.0, 120.0, 319.5, 239.5};
  p.xi = 0.9;
  p.k1 = -0.05;
  p.k2 = 0.01;
  p.p1 = 0.001;
  p.p2 = -0.0005;
  p.min_theta = 10.0 * core::kDegToRad;
  p.max_theta = 115.0 * core::kDegToRad;
  return p;
}

// xi > 1, a mirror image (fy < 0), skew, off-centre: field to 120 degrees, cut by the top and
// bottom of the image.
inline UnifiedCamera::Params UnifiedSetB() {
  UnifiedCamera::Params p;
  p.image = {800, 600};
  p.pinhole = {300.0, -280.0, 402.3, 297.8};
  p.skew = 2.0;
  p.xi = 1.3;
  p.k1 = 0.02;
  p.p1 = -0.002;
  p.max_theta = 120.0 * core::kDegToRad;
  return p;
}

// xi = 0: a pinhole with strong barrel distortion to 50 degrees.
inline UnifiedCamera::Params UnifiedSetC() {
  UnifiedCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {250.0, 250.0, 320.0, 240.0};
  p.k1 = -0.2;
  p.k2 = 0.03;
  p.max_theta = 50.0 * core::kDegToRad;
  return p;
}

// cv::fisheye-like: 100-degree half field, circle of about 237 px inside VGA.
inline KannalaBrandtCamera::Params KannalaBrandtSetA() {
  KannalaBrandtCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {130.0, 130.0, 319.5, 239.5};
  p.k1 = 0.02;
  p.k2 = -0.005;
  p.k3 = 0.001;
  p.max_theta = 100.0 * core::kDegToRad;
  return p;
}

// fx != fy, off-centre, a blind cone of 5 degrees, the field cut by the image.
inline KannalaBrandtCamera::Params KannalaBrandtSetB() {
  KannalaBrandtCamera::Params p;
  p.image = {800, 600};
  p.pinhole = {300.0, 280.0, 420.3, 290.1};
  p.k1 = -0.01;
  p.k2 = 0.002;
  p.min_theta = 5.0 * core::kDegToRad;
  p.max_theta = 80.0 * core::kDegToRad;
  return p;
}

// A 340-degree field (max_theta 170 degrees), equidistant, cut at the top and bottom.
inline KannalaBrandtCamera::Params KannalaBrandtSetC() {
  KannalaBrandtCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {90.0, 90.0, 320.0, 240.0};
  p.max_theta = 170.0 * core::kDegToRad;
  return p;
}

// Usenko et al.'s typical fisheye: xi = -0.2, alpha = 0.6 (limit 122 degrees), to 100 degrees.
inline DoubleSphereCamera::Params DoubleSphereSetA() {
  DoubleSphereCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {110.0, 110.0, 319.5, 239.5};
  p.xi = -0.2;
  p.alpha = 0.6;
  p.max_theta = 100.0 * core::kDegToRad;
  return p;
}

// alpha < 0.5, xi = 0.5 (limit 135.8 degrees): a ring from 8 to 125 degrees, fx != fy.
inline DoubleSphereCamera::Params DoubleSphereSetB() {
  DoubleSphereCamera::Params p;
  p.image = {800, 600};
  p.pinhole = {70.0, 65.0, 405.2, 290.4};
  p.xi = 0.5;
  p.alpha = 0.3;
  p.min_theta = 8.0 * core::kDegToRad;
  p.max_theta = 125.0 * core::kDegToRad;
  return p;
}

// xi = alpha = 0, a pinhole: the image cuts the 60-degree field everywhere.
inline DoubleSphereCamera::Params DoubleSphereSetC() {
  DoubleSphereCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {200.0, 200.0, 320.0, 240.0};
  p.max_theta = 60.0 * core::kDegToRad;
  return p;
}

// OCamCalib's own example calibration (a catadioptric camera, 1024 x 768; the toolbox's
// calib_results.txt): the ring from 20 to 110 degrees from -z.
inline ScaramuzzaCamera::Params ScaramuzzaSetA() {
  ScaramuzzaCamera::Params p;
  p.image = {1024, 768};
  p.pol = {-1.176206e+02, 0.0, 4.130387e-03, -1.115314e-05, 3.180154e-08};
  p.xc = 383.879135;
  p.yc = 511.740036;
  p.c = 1.000243;
  p.d = 0.000087;
  p.e = -0.000027;
  p.min_theta = 20.0 * core::kDegToRad;
  p.max_theta = 110.0 * core::kDegToRad;
  return p;
}

// A fisheye-like polynomial with a noticeable affine part, to 85 degrees, cut top and bottom.
inline ScaramuzzaCamera::Params ScaramuzzaSetB() {
  ScaramuzzaCamera::Params p;
  p.image = {640, 480};
  p.pol = {-180.0, 0.0, 2.0e-3};
  p.xc = 241.3;
  p.yc = 318.7;
  p.c = 1.001;
  p.d = 0.002;
  p.e = -0.001;
  p.max_theta = 85.0 * core::kDegToRad;
  return p;
}

// A cubic term, an odd image, to 50 degrees.
inline ScaramuzzaCamera::Params ScaramuzzaSetC() {
  ScaramuzzaCamera::Params p;
  p.image = {500, 400};
  p.pol = {-250.0, 0.0, 1.0e-3, 1.0e-6};
  p.xc = 199.5;
  p.yc = 251.0;
  p.max_theta = 50.0 * core::kDegToRad;
  return p;
}

}  // namespace omnisim::optics::testing
