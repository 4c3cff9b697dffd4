#include "omnisim/runner/registry.h"

namespace omnisim::runner {
namespace {

template <typename Map>
std::vector<std::string> NamesOf(const Map& map) {
  std::vector<std::string> names;
  for (const auto& kv : map) names.push_back(kv.first);
  return names;
}

template <typename Map>
const typename Map::mapped_type* Find(const Map& map, const std::string& name) {
  const auto it = map.find(name);
  return it == map.end() ? nullptr : &it->second;
}

}  // namespace

Registry Registry::WithBuiltins() {
  Registry registry;
  AddBuiltins(&registry);
  return registry;
}

Registry& Registry::Default() {
  static Registry registry = WithBuiltins();
  return registry;
}

void Registry::AddPerception(const std::string& name, RegistryEntry<Perception> entry) {
  perception_[name] = std::move(entry);
}
void Registry::AddEstimator(const std::string& name, RegistryEntry<Estimator> entry) {
  estimators_[name] = std::move(entry);
}
void Registry::AddController(const std::string& name, RegistryEntry<Controller> entry) {
  controllers_[name] = std::move(entry);
}

const RegistryEntry<Perception>* Registry::FindPerception(const std::string& name) const {
  return Find(perception_, name);
}
const RegistryEntry<Estimator>* Registry::FindEstimator(const std::string& name) const {
  return Find(estimators_, name);
}
const RegistryEntry<Controller>* Registry::FindController(const std::string& name) const {
  return Find(controllers_, name);
}

std::vector<std::string> ScoredMetricNames(const std::string& name, ScoredKind kind) {
  std::vector<std::string> out = {name + ".count"};
  if (kind == ScoredKind::kObjects) {
    out.push_back(name + ".detections");
    return out;
  }
  const auto stats = [&](const std::string& quantity) {
    for (const char* stat : {"mean", "p95", "max"}) out.push_back(name + "." + quantity + "." + stat);
  };
  stats("position_error_m");
  if (kind == ScoredKind::kPose) stats("heading_error_deg");
  if (kind == ScoredKind::kBall3d) {
    stats("position_error_3d_m");
    out.push_back(name + ".rms_3d_m");
    for (const char* q : kRobotFrameQuantities) {
      out.push_back(name + ".abs_error." + q);
      out.push_back(name + ".rel_error_pct." + q);
    }
    out.push_back(name + ".rel_error_pct.avg");
  }
  return out;
}

std::vector<std::string> Registry::PerceptionNames() const { return NamesOf(perception_); }
std::vector<std::string> Registry::EstimatorNames() const { return NamesOf(estimators_); }
std::vector<std::string> Registry::ControllerNames() const { return NamesOf(controllers_); }

}  // namespace omnisim::runner
