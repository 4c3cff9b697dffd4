// The accumulator of one object metric (scenario.h: ObjectMetric) during a run: the objects an
// estimate found, matched to the truth one to one, with the missed and the false ones counted.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omnisim/runner/interfaces.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::runner {

// A thing of the world at one instant, as the matcher sees it: a vertical cylinder.
struct TruthObject {
  std::string name;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // m, world frame: its centre
  double radius = 0.0;  // m: its footprint's circumscribed radius
  double top = 0.0;     // m: its highest point above the floor
};

// Whether `object` is hidden, seen from `viewpoint` (world x, y), by one of `others`: a nearer
// object at least as tall whose bearing interval [bearing -+ asin(r / d)] covers the object's
// whole interval. An object the viewpoint lies inside is never hidden, and hides nothing.
bool HiddenBy(const Eigen::Vector2d& viewpoint, const TruthObject& object,
              const std::vector<TruthObject>& others);

class ObjectScores {
 public:
  explicit ObjectScores(const ObjectMetric& metric);

  const ObjectMetric& metric() const { return metric_; }
  // One entry of the estimate: `estimates` seen from the estimating robot's true pose `robot`
  // at `stamp`; `scored`: the metric's objects at that stamp, in ObjectMetric::objects' order;
  // `scene`: every object that can hide one (the scored ones among them). Each matched
  // detection becomes a row NAME.<object> of scored.csv.
  void Add(double stamp, int robot_index, const sim::Pose2& robot, const std::vector<ObjectEstimate>& estimates,
           const std::vector<TruthObject>& scored, const std::vector<TruthObject>& scene,
           std::vector<ScoredRow>* rows);
  // ObjectMetricNames' values (the rates and errors only when they have samples).
  void AddMetrics(std::map<std::string, double>* metrics) const;

 private:
  struct PerObject {
    int expected = 0, detected = 0, hidden = 0;
    std::vector<double> errors;  // m, of its matched detections
  };
  ObjectMetric metric_;
  std::vector<PerObject> objects_;
  int frames_ = 0, estimates_ = 0, false_ = 0;
};

}  // namespace omnisim::runner
