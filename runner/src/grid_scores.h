// The accumulator of one grid metric (scenario.h: GridMetric) during a run.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::runner {

class GridScores {
 public:
  // `robot_p_viewpoint`: the grid camera's position on its robot (its mount).
  GridScores(const GridMetric& grid, const Eigen::Vector3d& robot_p_viewpoint);

  const GridMetric& grid() const { return grid_; }
  // Bins one 3D ball estimate by the true centre around the camera of the robot at its true
  // pose; nothing when no node lies within half a step.
  void Add(const sim::Pose2& world_T_robot, const Eigen::Vector3d& world_p_estimate,
           const Eigen::Vector3d& world_p_truth);
  // The seen cells' NAME.L<L>_Z<Z>.{horizontal,vertical}_error_mm, NAME.mean_horizontal_error_mm
  // (when any cell is seen) and NAME.cells_seen.
  void AddMetrics(std::map<std::string, double>* metrics) const;
  // Every cell, L outer, Z inner.
  void AddRows(std::vector<GridCellRow>* rows) const;

 private:
  struct Cell {
    int count = 0;
    double horizontal_sum = 0.0, vertical_sum = 0.0;  // m
  };
  GridCellRow Row(int i, int j) const;

  GridMetric grid_;
  Eigen::Vector3d robot_p_viewpoint_;
  std::vector<Cell> cells_;  // [i * z nodes + j]
};

}  // namespace omnisim::runner
