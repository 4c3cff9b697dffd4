// Camera files: one camera per YAML file (docs/cameras.md gives the format).
//
//   model: hyperbolic            # hyperbolic | conical | fisheye | perspective, or a toolbox's
//                                # unified | kannala_brandt | double_sphere | scaramuzza
//   image: {width: 640, height: 480}
//   pinhole: {fx: 400, fy: 400, cx: 319.5, cy: 239.5}   # hyperbolic, conical, perspective
//   mirror: {a: 0.028, b: 0.023, rim_radius: 0.030}      # hyperbolic / conical
//   lens: {a: 230, b: 2, c: 0, d: 1, u0: 319.5, v0: 239.5, beta: 1.0, max_theta_deg: 92.5}
//   unified: {xi: 0.9, s: 0, k1: 0, k2: 0, p1: 0, p2: 0, min_theta_deg: 0, max_theta_deg: 115}
//   kannala_brandt: {k1: 0, k2: 0, k3: 0, k4: 0, min_theta_deg: 0, max_theta_deg: 95}
//   double_sphere: {xi: -0.2, alpha: 0.6, min_theta_deg: 0, max_theta_deg: 100}
//                                          # with pinhole: {fx, fy, cx, cy}
//   scaramuzza: {pol: [-117.6, 0, 4.1e-3], invpol: [...], xc: 383.9, yc: 511.7, c: 1, d: 0, e: 0,
//                min_theta_deg: 0, max_theta_deg: 110}    # xc: row, yc: column (OCamCalib's)
//   sensor: {noise_sigma: 2, blur_sigma: 0.5, exposure_ev: 0, vignetting: 0.2, ir_filter: false,
//            bayer: none, jpeg_quality: 0}
//                                          # optional, any model; every effect off at 0
//
// Loading validates everything and throws config::InputError (file, line, key, rule) on the
// first problem: unknown or missing keys, wrong types, non-finite numbers, and parameters of a
// camera that cannot exist (the model's Validate rules).
#pragma once

#include <string>

#include "omnisim/config/yaml_reader.h"
#include "omnisim/optics/camera.h"
#include "omnisim/optics/sensor.h"

namespace omnisim::config {

// Everything a camera file says: the geometry, and what the sensor does to the light.
struct CameraFile {
  optics::Camera camera;
  optics::SensorModel sensor;
};

CameraFile ReadCameraFile(const std::string& path);
// The geometry alone (the `sensor:` section is still read and checked).
optics::Camera LoadCameraFile(const std::string& path);

// The keys of a `sensor:` mapping that are present, over `sensor` (absent ones keep its
// values); consumes and finishes `section`. The rules (SensorModel::Validate) are the caller's
// to check, so that it names the key where its file has it.
void ReadSensorKeys(MapReader& section, optics::SensorModel* sensor);

// Reads a camera from an already opened mapping (a camera file's top level, or a camera
// embedded in a scene); consumes and checks every key of it.
CameraFile ReadCamera(MapReader& reader);

}  // namespace omnisim::config
