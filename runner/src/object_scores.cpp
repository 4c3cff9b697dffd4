#include "object_scores.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "metric_table.h"
#include "omnisim/core/math.h"

namespace omnisim::runner {

namespace {

// The bearing interval (centre, half-width) under which `o` is seen from `viewpoint`; false
// when the viewpoint lies inside it.
bool Interval(const Eigen::Vector2d& viewpoint, const TruthObject& o, double* bearing, double* half, double* distance) {
  const Eigen::Vector2d d = o.xy - viewpoint;
  *distance = d.norm();
  if (*distance <= o.radius) return false;
  *bearing = std::atan2(d.y(), d.x());
  *half = std::asin(o.radius / *distance);
  return true;
}

}  // namespace

bool HiddenBy(const Eigen::Vector2d& viewpoint, const TruthObject& object, const std::vector<TruthObject>& others) {
  double b = 0.0, h = 0.0, d = 0.0;
  if (!Interval(viewpoint, object, &b, &h, &d)) return false;
  for (const TruthObject& q : others) {
    if (q.name == object.name || q.top < object.top) continue;
    double bq = 0.0, hq = 0.0, dq = 0.0;
    if (!Interval(viewpoint, q, &bq, &hq, &dq) || dq >= d) continue;
    if (std::abs(core::WrapAngle(b - bq)) + h <= hq) return true;
  }
  return false;
}

ObjectScores::ObjectScores(const ObjectMetric& metric) : metric_(metric), objects_(metric.objects.size()) {}

void ObjectScores::Add(double stamp, int robot_index, const sim::Pose2& robot, const std::vector<ObjectEstimate>& estimates,
                       const std::vector<TruthObject>& scored, const std::vector<TruthObject>& scene,
                       std::vector<ScoredRow>* rows) {
  ++frames_;
  estimates_ += static_cast<int>(estimates.size());
  const Eigen::Vector2d viewpoint = robot.translation();
  // Every pair within its object's gate, nearest first; then one to one.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    for (std::size_t j = 0; j < scored.size(); ++j) {
      const double h = (estimates[i].world_p.head<2>() - scored[j].xy).norm();
      if (h <= scored[j].radius + metric_.gate) pairs.emplace_back(h, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> estimate_used(estimates.size(), false), object_used(scored.size(), false);
  for (const auto& [h, i, j] : pairs) {
    if (estimate_used[i] || object_used[j]) continue;
    estimate_used[i] = object_used[j] = true;
    objects_[j].errors.push_back(h);
    ScoredRow row;
    row.t = stamp;
    row.robot = robot_index;
    row.name = metric_.name + "." + scored[j].name;
    row.x = estimates[i].world_p.x();
    row.y = estimates[i].world_p.y();
    row.truth_x = scored[j].xy.x();
    row.truth_y = scored[j].xy.y();
    row.position_error = h;
    rows->push_back(std::move(row));
  }
  false_ += static_cast<int>(std::count(estimate_used.begin(), estimate_used.end(), false));
  for (std::size_t j = 0; j < scored.size(); ++j) {
    const double d = (scored[j].xy - viewpoint).norm();
    if (d < metric_.min_range || d > metric_.max_range) continue;
    if (HiddenBy(viewpoint, scored[j], scene)) {
      ++objects_[j].hidden;
      continue;
    }
    ++objects_[j].expected;
    if (object_used[j]) ++objects_[j].detected;
  }
}

void ObjectScores::AddMetrics(std::map<std::string, double>* metrics) const {
  std::map<std::string, double>& m = *metrics;
  const std::string& n = metric_.name;
  int expected = 0, detected = 0, hidden = 0;
  metrics::Stats all;
  for (std::size_t j = 0; j < objects_.size(); ++j) {
    const PerObject& o = objects_[j];
    const std::string p = n + "." + metric_.objects[j];
    expected += o.expected;
    detected += o.detected;
    hidden += o.hidden;
    m[p + ".expected"] = o.expected;
    m[p + ".detected"] = o.detected;
    m[p + ".hidden"] = o.hidden;
    if (o.expected > 0) m[p + ".detection_rate"] = static_cast<double>(o.detected) / o.expected;
    metrics::Stats s;
    for (double e : o.errors) {
      s.Add(e);
      all.Add(e);
    }
    if (!s.values.empty()) m[p + ".position_error_m.mean"] = s.Mean();
  }
  m[n + ".frames"] = frames_;
  m[n + ".estimates"] = estimates_;
  m[n + ".expected"] = expected;
  m[n + ".detected"] = detected;
  m[n + ".missed"] = expected - detected;
  m[n + ".hidden"] = hidden;
  m[n + ".false"] = false_;
  if (expected > 0) m[n + ".detection_rate"] = static_cast<double>(detected) / expected;
  if (frames_ > 0) m[n + ".false_per_frame"] = static_cast<double>(false_) / frames_;
  if (!all.values.empty()) {
    m[n + ".position_error_m.mean"] = all.Mean();
    m[n + ".position_error_m.p95"] = all.P95();
    m[n + ".position_error_m.max"] = all.Max();
  }
}

}  // namespace omnisim::runner
