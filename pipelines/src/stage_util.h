// Small helpers the pipelines' stages share (internal to pipelines/src): timing, the loaded
// world, bounded parameters read strictly, options errors at their keys, and the camera a stage
// works on.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/param_error.h"
#include "omnisim/runner/interfaces.h"
#include "omnisim/runner/registry.h"
#include "omnisim/scene/world.h"

namespace omnisim::pipelines::internal {

using Clock = std::chrono::steady_clock;

inline double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

inline std::string Fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// The world a stage is loaded for (the runner always sets it; a program composing its own
// StageSetup must too).
inline const scene::World& WorldOf(const runner::StageSetup& setup) {
  if (!setup.world) throw std::invalid_argument("StageSetup::world is not set (load the world first)");
  return *setup.world;
}

// An optional number in [lo, hi] (`fallback` when absent); the error names the key and range.
inline double InRange(config::MapReader& r, const std::string& key, double fallback, double lo, double hi) {
  const std::optional<double> v = r.OptionalNumber(key);
  if (!v) return fallback;
  if (!(*v >= lo && *v <= hi)) {
    throw r.Error(key, "must lie in [" + Fmt(lo) + ", " + Fmt(hi) + "], but it is " + Fmt(*v));
  }
  return *v;
}

// The same for a whole number.
inline int IntInRange(config::MapReader& r, const std::string& key, int fallback, int lo, int hi) {
  const double v = InRange(r, key, fallback, lo, hi);
  if (v != std::floor(v)) throw r.Error(key, "must be a whole number, but it is " + Fmt(v));
  return static_cast<int>(v);
}

// The names of a stage's two cameras, keys `first_key` and `second_key` (defaults `first` and
// `second`), which must differ (the error is at `second_key`).
inline std::pair<std::string, std::string> ReadCameraPair(config::MapReader& r, const std::string& first_key,
                                                          const std::string& first, const std::string& second_key,
                                                          const std::string& second) {
  std::pair<std::string, std::string> n(r.OptionalString(first_key).value_or(first),
                                        r.OptionalString(second_key).value_or(second));
  if (n.first == n.second) {
    throw r.Error(second_key, "must name another camera than `" + first_key + "` ('" + n.first + "')");
  }
  return n;
}

// An options rule a stage's parameters break, as an InputError of the stage's mapping `p`: at
// the stage's own key when it read that option (`keys`: the option's name -> the stage's key),
// else at `type`, the message naming the options (`what`: "search options") and the option.
inline config::InputError OptionsError(const config::MapReader& p, const core::ParamError& error,
                                       const std::map<std::string, std::string>& keys,
                                       const std::string& what) {
  const auto it = keys.find(error.key);
  if (it != keys.end()) return p.Error(it->second, error.rule);
  return p.Error("type", what + ": " + error.Message());
}

// The robot's camera a stage works on: `name`, or the robot's only camera. `what` names it in
// the error ("the ceiling camera"); the key is robots.ROBOT.STAGE.camera of `file`.
inline runner::CameraInfo PickCamera(const std::string& file, const std::string& stage, const std::string& name,
                                     const runner::RobotContext& robot, const std::string& what) {
  const std::string key = "robots." + robot.robot + "." + stage + ".camera";
  if (name.empty()) {
    if (robot.cameras.size() != 1) {
      throw config::InputError(file, 0, key,
                               "the robot has " + std::to_string(robot.cameras.size()) +
                                   " cameras: name " + what + " with `camera:`");
    }
    return robot.cameras.front();
  }
  for (const runner::CameraInfo& info : robot.cameras) {
    if (info.name == name) return info;
  }
  throw config::InputError(file, 0, key, "the robot has no camera '" + name + "'");
}

// PickCamera for a stage's camera key `key` (`omni`, `lower`, ...) that needs a kind of camera:
// refused at robots.ROBOT.STAGE.KEY unless `accepts(model)`, "camera 'NAME' is a MODEL camera;
// `KEY` must name WANTED".
template <typename Accepts>
runner::CameraInfo PickCameraOfKind(const std::string& file, const std::string& stage, const std::string& key,
                                    const std::string& name, const runner::RobotContext& robot,
                                    const std::string& what, Accepts accepts, const std::string& wanted) {
  const runner::CameraInfo info = PickCamera(file, stage, name, robot, what);
  if (!accepts(*info.model)) {
    throw config::InputError(file, 0, "robots." + robot.robot + "." + stage + "." + key,
                             "camera '" + name + "' is a " + std::string(info.model->model_name()) +
                                 " camera; `" + key + "` must name " + wanted);
  }
  return info;
}

}  // namespace omnisim::pipelines::internal
