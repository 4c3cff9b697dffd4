// Scene files: a world, the props and robots added to it, and the cameras that look at it
// (docs/scenes.md).
//
//   world: robocup_msl_2004                   # a world name, or a path to a world file
//   props:   [{sphere: {name: obstacle, position: [1, 0, 0.2], radius: 0.2, colour: red}}]
//   robots:  [{name: robot_1, team: cyan, pose: {position: [-1, 0], yaw_deg: 0}}]
//   ball:    {position: [0, 0]}
//   cameras:
//     - {name: omni, file: cameras/sun2004_conical.yaml, mounted_on: robot_1,
//        pose: {position: [0, 0, 0.60], rpy_deg: [0, 0, 0]}}          # body_T_sensor
//     - {name: overhead, file: cameras/stuttgart_front.yaml,
//        pose: {position: [0, 0, 5], rpy_deg: [180, 0, 0]}}            # world_T_sensor
//
// Loading is strict: every problem throws config::InputError naming file, line, key and rule
// (unknown keys, wrong types, non-finite numbers, an unknown world, a missing camera file, a
// name used twice, a camera mounted on a body that does not exist, ...).
#pragma once

#include <map>
#include <string>

#include <Eigen/Core>

#include "omnisim/optics/sensor.h"
#include "omnisim/scene/robot.h"
#include "omnisim/scene/scene.h"

// The readers below take the reader of the file they read; callers include
// omnisim/config/yaml_reader.h (and link config) to make one.
namespace omnisim::config {
class MapReader;
}  // namespace omnisim::config

namespace omnisim::scene {

// Reads one scene file, its world file and its camera files. The world's bodies (its ball)
// move into Scene::bodies; props join Scene::world.primitives.
Scene LoadSceneFile(const std::string& path);

// Reads the list `key` of scene elements (the syntax of a scene file's `props:`, docs/scenes.md:
// `- box: {...}`, `- cylinder: {...}`, goals, corner posts, lights) from `reader` and appends
// their primitives and landmarks to `world`, with the world's palette. A scenario's `props:`
// use it too. Throws an InputError at the broken element's key.
void ReadProps(config::MapReader& reader, const std::string& key, World* world);

// The camera file a scene or scenario names with `file:` in `reader`: the path itself when
// absolute, else relative to `folder` (the naming file's folder), else to DataRoot(). Throws
// an InputError at `file` that lists every place it looked when none exists.
std::string ResolveCameraFile(config::MapReader& reader, const std::string& file,
                              const std::string& folder);
// A camera's `sensor:` section in a scene or scenario (`sensor: {noise_sigma: 3}`): overrides
// the camera file's sensor model key by key (the IR-filter variant of a camera is the same file
// with `sensor: {ir_filter: true}`). Without the section, `file_sensor` as it is. Throws an
// InputError at the broken key.
optics::SensorModel ReadSensorOverrides(config::MapReader& reader,
                                        const optics::SensorModel& file_sensor);
// The same for any data file named under `key` (a colour-thresholds file, a calibration):
// the error names `key` and says what kind of file (`what`) was looked for.
std::string ResolveDataFile(config::MapReader& reader, const std::string& key,
                            const std::string& file, const std::string& folder,
                            const std::string& what);

// Reads a robot entry's body keys: `kind` (msl, the default, or guide); for msl `team`,
// `footprint`, `height`, `mast_height`, `mirror_radius`, `mirror_height`; for guide `radius`,
// `height`, `mast_height`, and `colour` when a palette is given (nullptr: no colour key).
// The params' names are left as they are. Throws an InputError for a broken rule.
RobotBodyParams ReadRobotBodyParams(
    config::MapReader& reader, const std::map<std::string, Eigen::Vector3f>* palette);

}  // namespace omnisim::scene
