// Named implementations of the loop's stages, which a scenario picks by `type:`.
//
//   perception:   {type: none}
//   localization: {type: odometry}
//   controller:   {type: waypoint, waypoints: [...], speed: 1.5}
//
// An entry's factory reads its own parameters from the stage's mapping when the scenario is
// loaded (strictly: the loader calls Finish() on the mapping afterwards, so an unknown key is an
// error) and returns a Maker, which builds a fresh instance for every run. So a scenario with a
// bad parameter fails at load time, before anything runs.
//
// Built in (registered by Registry::Default()):
//   perception "none"       no image processing (frames are still rendered: the cost is real)
//   localization "odometry" dead reckoning from the known start pose and the wheel encoders
//   controller "waypoint"   drives through waypoints on the estimated pose
//   controller "scripted"   time-stamped velocity commands, open loop
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "omnisim/config/yaml_reader.h"
#include "omnisim/runner/interfaces.h"
#include "omnisim/scene/world.h"
#include "omnisim/sim/ball.h"

namespace omnisim::runner {

template <typename Stage>
using Maker = std::function<std::unique_ptr<Stage>(const RobotContext&)>;

// What a factory knows of the scenario it is loaded for: where its files are (to resolve the
// stage's own file parameters, relative to the scenario's folder) and the a-priori knowledge a
// robot's software may have: the world as loaded (its landmarks, lights and obstacles, from
// which a stage builds its map; never parse the world file again) and the ball's size.
struct StageSetup {
  std::string scenario_file;
  std::string world_file;                // the world's file, for messages
  const scene::World* world = nullptr;   // the loaded world; valid while the factory runs
  double ball_radius = sim::kFifaSize5Radius;  // m, the world's ball
};

template <typename Stage>
struct RegistryEntry {
  std::string summary;  // one line, for `omnisim list` and docs
  // Reads the parameters (every key but `type`) from `params` and whatever files they name;
  // throws config::InputError.
  std::function<Maker<Stage>(config::MapReader& params, const StageSetup& setup)> factory;
  // The metric names (full dotted names) an instance adds through AddMetrics.
  std::vector<std::string> metric_names;
  // Controllers: true when Course() is not empty (the control.* tracking metrics apply).
  bool has_course = false;
};

class Registry {
 public:
  // An empty registry.
  Registry() = default;
  // A registry holding the built-in implementations.
  static Registry WithBuiltins();
  // The process-wide registry the CLI and LoadScenario use by default (built-ins, plus what
  // a program or test adds).
  static Registry& Default();

  // Adds or replaces an implementation.
  void AddPerception(const std::string& name, RegistryEntry<Perception> entry);
  void AddEstimator(const std::string& name, RegistryEntry<Estimator> entry);
  void AddController(const std::string& name, RegistryEntry<Controller> entry);

  // nullptr when unknown.
  const RegistryEntry<Perception>* FindPerception(const std::string& name) const;
  const RegistryEntry<Estimator>* FindEstimator(const std::string& name) const;
  const RegistryEntry<Controller>* FindController(const std::string& name) const;

  std::vector<std::string> PerceptionNames() const;
  std::vector<std::string> EstimatorNames() const;
  std::vector<std::string> ControllerNames() const;

 private:
  std::map<std::string, RegistryEntry<Perception>> perception_;
  std::map<std::string, RegistryEntry<Estimator>> estimators_;
  std::map<std::string, RegistryEntry<Controller>> controllers_;
};

// The kinds of scored estimate (interfaces.h: ScoredEstimate) by the field they fill.
enum class ScoredKind {
  kPose,    // world_T_robot
  kBall,    // world_p_ball
  kBall3d,  // world_p_ball_3d
  kObjects,  // world_objects: NAME.count and NAME.detections (the matching: ObjectMetric)
};
// The robot-frame quantities of a 3D ball entry, in the order of the paper's Tables I and II.
inline constexpr const char* kRobotFrameQuantities[] = {"x", "z", "h", "d", "phi"};
// Every metric name the runner may write for the scored estimates named `name` of `kind`
// (interfaces.h lists them), for a registry entry's metric_names.
std::vector<std::string> ScoredMetricNames(const std::string& name, ScoredKind kind);

// The built-in implementations, for tests and for programs that compose their own registry.
void AddBuiltins(Registry* registry);

}  // namespace omnisim::runner
