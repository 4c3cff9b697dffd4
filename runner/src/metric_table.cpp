#include "metric_table.h"

#include <algorithm>
#include <cmath>

namespace omnisim::runner::metrics {

double Stats::Mean() const {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double Stats::Max() const {
  double m = 0.0;
  for (double v : values) m = std::max(m, v);
  return m;
}

double Stats::P95() const {
  if (values.empty()) return 0.0;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(sorted.size())));
  return sorted[std::max<std::size_t>(rank, 1) - 1];
}

const std::vector<Entry<RobotTotals>>& RobotTable() {
  using T = RobotTotals;
  static const std::vector<Entry<T>> table = {
      {"localization", "localization.position_error_m.mean", When::kAlways,
       [](const T& t) { return t.position_error.Mean(); }},
      {"localization", "localization.position_error_m.p95", When::kAlways,
       [](const T& t) { return t.position_error.P95(); }},
      {"localization", "localization.position_error_m.max", When::kAlways,
       [](const T& t) { return t.position_error.Max(); }},
      {"localization", "localization.position_error_m.final", When::kAlways,
       [](const T& t) { return t.final_position_error; }},
      {"localization", "localization.heading_error_deg.mean", When::kAlways,
       [](const T& t) { return t.heading_error_deg.Mean(); }},
      {"localization", "localization.heading_error_deg.p95", When::kAlways,
       [](const T& t) { return t.heading_error_deg.P95(); }},
      {"localization", "localization.heading_error_deg.max", When::kAlways,
       [](const T& t) { return t.heading_error_deg.Max(); }},
      {"localization", "localization.heading_error_deg.final", When::kAlways,
       [](const T& t) { return t.final_heading_error_deg; }},
      {"control", "control.distance_m", When::kAlways, [](const T& t) { return t.distance; }},
      {"control", "control.waypoints_reached", When::kAlways,
       [](const T& t) { return t.waypoints_reached; }},
      {"control", "control.goal_error_m", When::kCourse, [](const T& t) { return t.goal_error; }},
      {"control", "control.cross_track_error_m.mean", When::kCourse,
       [](const T& t) { return t.cross_track.Mean(); }},
      {"control", "control.cross_track_error_m.max", When::kCourse,
       [](const T& t) { return t.cross_track.Max(); }},
      {"control", "control.course_time_s", When::kCourse, [](const T& t) { return t.course_time; }},
      {"control", "control.courses_done", When::kCourse, [](const T& t) { return t.courses_done; }},
      {"odometry", "odometry.position_error_m.final", When::kAlways,
       [](const T& t) { return t.odometry_position_error; }},
      {"odometry", "odometry.heading_error_deg.final", When::kAlways,
       [](const T& t) { return t.odometry_heading_error_deg; }},
      {"odometry", "odometry.slip_m", When::kAlways, [](const T& t) { return t.slip; }},
  };
  return table;
}

const std::vector<Entry<RunTotals>>& RunTable() {
  using T = RunTotals;
  static const std::vector<Entry<T>> table = {
      {"run", "run.duration_s", When::kAlways, [](const T& t) { return t.duration; }},
      {"run", "run.steps", When::kAlways, [](const T& t) { return t.steps; }},
      {"run", "run.frames_rendered", When::kAlways, [](const T& t) { return t.frames_rendered; }},
      {"run", "run.physics_resets", When::kAlways, [](const T& t) { return t.physics_resets; }},
      {"ball", "ball.max_height_m", When::kBall, [](const T& t) { return t.ball_max_height; }},
      {"ball", "ball.travel_m", When::kBall, [](const T& t) { return t.ball_travel; }},
      {"ball", "ball.bounces", When::kBall, [](const T& t) { return t.ball_bounces; }},
      {"ball", "ball.final_speed_mps", When::kBall, [](const T& t) { return t.ball_final_speed; }},
      {"timing", "timing.wall_s", When::kAlways, [](const T& t) { return t.wall_s; }},
      {"timing", "timing.realtime_factor", When::kAlways,
       [](const T& t) { return t.duration / std::max(t.wall_s, 1e-9); }},
      {"timing", "timing.physics_us_per_step", When::kAlways,
       [](const T& t) { return 1000.0 * t.physics_ms / std::max(t.steps, 1.0); }},
      {"timing", "timing.render_ms.mean", When::kCamera,
       [](const T& t) { return t.render_ms.Mean(); }},
      {"timing", "timing.render_ms.max", When::kCamera,
       [](const T& t) { return t.render_ms.Max(); }},
      {"timing", "timing.perception_ms.mean", When::kCamera,
       [](const T& t) { return t.perception_ms.Mean(); }},
  };
  return table;
}

template <typename Totals>
bool Written(const Entry<Totals>& entry, const std::vector<std::string>& groups, const Conditions& c) {
  const std::string group = entry.group;
  if (group != "run" && std::find(groups.begin(), groups.end(), group) == groups.end()) return false;
  switch (entry.when) {
    case When::kAlways: return true;
    case When::kCourse: return c.course;
    case When::kBall: return c.ball;
    case When::kCamera: return c.camera;
  }
  return false;
}

template bool Written(const Entry<RobotTotals>&, const std::vector<std::string>&, const Conditions&);
template bool Written(const Entry<RunTotals>&, const std::vector<std::string>&, const Conditions&);

}  // namespace omnisim::runner::metrics
