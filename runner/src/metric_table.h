// The runner's own metrics as one table: each name with its group, when it is written and how
// it is computed. RunScenario (run.cpp) writes the values from it, MetricNames
// (scenario_file.cpp) lists the names from it, so the two cannot drift apart. The stages'
// metrics are not here: their registry entries declare them (registry.h: metric_names).
#pragma once

#include <string>
#include <vector>

namespace omnisim::runner::metrics {

// Samples of one quantity over a run.
struct Stats {
  std::vector<double> values;
  void Add(double v) { values.push_back(v); }
  void Append(const Stats& other) { values.insert(values.end(), other.values.begin(), other.values.end()); }
  double Mean() const;  // 0 without samples
  double Max() const;   // 0 without samples (the values are errors and distances, >= 0)
  // Nearest rank: the smallest value with at least 95 % of the samples at or below it.
  double P95() const;
};

// What a run measured of a set of robots (all of them pooled, or one).
struct RobotTotals {
  Stats position_error, heading_error_deg;  // m, deg: every valid estimate against the truth
  double final_position_error = 0.0;        // m: the largest final error of the set
  double final_heading_error_deg = 0.0;     // deg: likewise
  double distance = 0.0;                    // m driven, summed
  double waypoints_reached = 0.0;           // summed
  Stats cross_track;                        // m from the course, robots with a course
  double goal_error = 0.0;                  // m from the course's last point at the end, largest
  double course_time = 0.0;                 // s until done (the duration when never), largest
  double courses_done = 0.0;                // robots done
  double odometry_position_error = 0.0;     // m, dead reckoning against the truth at the end, largest
  double odometry_heading_error_deg = 0.0;  // deg, likewise
  double slip = 0.0;                        // m of wheel slip, summed
};

// What a run measured of itself, the ball and the time it took.
struct RunTotals {
  double duration = 0.0;  // s simulated
  double steps = 0.0;
  double frames_rendered = 0.0;
  double physics_resets = 0.0;  // sim::SimWarnings::non_finite_resets
  double ball_max_height = 0.0, ball_travel = 0.0, ball_bounces = 0.0, ball_final_speed = 0.0;
  double wall_s = 0.0;
  double physics_ms = 0.0;  // wall ms in the physics steps, all together
  Stats render_ms, perception_ms;  // wall ms per frame
};

// When a metric of a wanted group is written.
enum class When {
  kAlways,
  kCourse,  // robot metrics: some robot of the set follows a course (Controller::Course)
  kBall,    // the scenario has a ball
  kCamera,  // some robot has a camera
};

// What decides the conditions: for a run, what it has; for MetricNames, what the scenario declares.
struct Conditions {
  bool course = false, ball = false, camera = false;
};

template <typename Totals>
struct Entry {
  const char* group;  // a MetricGroups() group; "run" is always written
  const char* name;
  When when;
  double (*value)(const Totals&);
};

// Written as NAME for all robots together, and as robot.ROBOT.NAME per robot when a scenario
// has more than one.
const std::vector<Entry<RobotTotals>>& RobotTable();
const std::vector<Entry<RunTotals>>& RunTable();

// Whether `entry` is written with these groups (Scenario::metric_groups) and conditions.
template <typename Totals>
bool Written(const Entry<Totals>& entry, const std::vector<std::string>& groups, const Conditions& c);

}  // namespace omnisim::runner::metrics
