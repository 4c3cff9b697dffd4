// Grid metrics (scenario.h: GridMetric): the axes, the place of a point around a camera's axis,
// the cells' names and their scores.
#include "grid_scores.h"

#include <cmath>

#include "omnisim/core/pose2.h"

namespace omnisim::runner {

int GridAxis::Count() const { return static_cast<int>(std::floor((to - from) / step + 1e-9)) + 1; }

double GridAxis::Node(int i) const { return from + static_cast<double>(i) * step; }

long long GridAxis::Millimetres(int i) const { return std::llround(1000.0 * Node(i)); }

std::optional<int> GridAxis::Nearest(double v) const {
  const double k = std::round((v - from) / step);
  if (!(k >= 0.0 && k < static_cast<double>(Count()))) return std::nullopt;
  return static_cast<int>(k);
}

AroundCamera AroundCameraAxis(const sim::Pose2& world_T_robot, const Eigen::Vector3d& robot_p_viewpoint,
                              const Eigen::Vector3d& world_p) {
  const Eigen::Vector3d robot_p = world_T_robot.ToIsometry3().inverse() * world_p;
  const Eigen::Vector3d from_viewpoint = robot_p - robot_p_viewpoint;
  AroundCamera a;
  a.l = from_viewpoint.head<2>().norm();
  a.z = from_viewpoint.z();
  a.azimuth = core::WrapAngle(std::atan2(from_viewpoint.y(), from_viewpoint.x()));
  return a;
}

Eigen::Vector3d FromCameraAxis(const sim::Pose2& world_T_robot, const Eigen::Vector3d& robot_p_viewpoint,
                               const AroundCamera& around) {
  const Eigen::Vector3d robot_p =
      robot_p_viewpoint + Eigen::Vector3d(around.l * std::cos(around.azimuth), around.l * std::sin(around.azimuth), around.z);
  return world_T_robot.ToIsometry3() * robot_p;
}

std::string GridCellPrefix(const GridMetric& grid, int i, int j) {
  return grid.name + ".L" + std::to_string(grid.l.Millimetres(i)) + "_Z" + std::to_string(grid.z.Millimetres(j));
}

std::vector<std::string> GridMetricNames(const GridMetric& grid) {
  std::vector<std::string> names;
  for (int i = 0; i < grid.l.Count(); ++i) {
    for (int j = 0; j < grid.z.Count(); ++j) {
      const std::string cell = GridCellPrefix(grid, i, j);
      names.push_back(cell + ".horizontal_error_mm");
      names.push_back(cell + ".vertical_error_mm");
    }
  }
  names.push_back(grid.name + ".mean_horizontal_error_mm");
  names.push_back(grid.name + ".cells_seen");
  return names;
}

GridScores::GridScores(const GridMetric& grid, const Eigen::Vector3d& robot_p_viewpoint)
    : grid_(grid), robot_p_viewpoint_(robot_p_viewpoint), cells_(static_cast<std::size_t>(grid.l.Count() * grid.z.Count())) {}

void GridScores::Add(const sim::Pose2& world_T_robot, const Eigen::Vector3d& world_p_estimate,
                     const Eigen::Vector3d& world_p_truth) {
  const AroundCamera truth = AroundCameraAxis(world_T_robot, robot_p_viewpoint_, world_p_truth);
  const std::optional<int> i = grid_.l.Nearest(truth.l), j = grid_.z.Nearest(truth.z);
  if (!i || !j) return;
  Cell& cell = cells_[static_cast<std::size_t>(*i * grid_.z.Count() + *j)];
  ++cell.count;
  cell.horizontal_sum += (world_p_estimate.head<2>() - world_p_truth.head<2>()).norm();
  cell.vertical_sum += world_p_estimate.z() - world_p_truth.z();
}

GridCellRow GridScores::Row(int i, int j) const {
  const Cell& c = cells_[static_cast<std::size_t>(i * grid_.z.Count() + j)];
  GridCellRow row;
  row.name = grid_.name;
  row.l_mm = grid_.l.Millimetres(i);
  row.z_mm = grid_.z.Millimetres(j);
  row.count = c.count;
  if (c.count > 0) {
    row.horizontal_error_mm = 1000.0 * c.horizontal_sum / c.count;
    row.vertical_error_mm = 1000.0 * c.vertical_sum / c.count;
  }
  return row;
}

void GridScores::AddMetrics(std::map<std::string, double>* metrics) const {
  std::map<std::string, double>& m = *metrics;
  int seen = 0;
  double horizontal_sum = 0.0;
  for (int i = 0; i < grid_.l.Count(); ++i) {
    for (int j = 0; j < grid_.z.Count(); ++j) {
      const GridCellRow row = Row(i, j);
      if (row.count == 0) continue;
      const std::string cell = GridCellPrefix(grid_, i, j);
      m[cell + ".horizontal_error_mm"] = *row.horizontal_error_mm;
      m[cell + ".vertical_error_mm"] = *row.vertical_error_mm;
      ++seen;
      horizontal_sum += *row.horizontal_error_mm;
    }
  }
  if (seen > 0) m[grid_.name + ".mean_horizontal_error_mm"] = horizontal_sum / seen;
  m[grid_.name + ".cells_seen"] = seen;
}

void GridScores::AddRows(std::vector<GridCellRow>* rows) const {
  for (int i = 0; i < grid_.l.Count(); ++i) {
    for (int j = 0; j < grid_.z.Count(); ++j) rows->push_back(Row(i, j));
  }
}

}  // namespace omnisim::runner
