// A calibration checkerboard as scene primitives: the `checkerboard:` element of world, scene
// and scenario files (docs/scenes.md), and the board `omnisim calibrate-check` renders.
//
// cols x rows squares of `square` metres in the board frame's xy plane, facing +z (the side a
// camera must look at), with a white margin of one square round it. Its (cols - 1) x (rows - 1)
// inner corners, where four squares meet, are at (i square, j square, 0) for i < cols - 1,
// j < rows - 1, row by row (OpenCV's findChessboardCorners order for a board seen upright).
// The black squares are boxes 0.2 mm thin in front of an emissive white board, so that the
// pattern's contrast does not depend on the lighting (thicker ones show their sides at oblique
// views and move the corners: 1 mm is a pixel at 0.2 m).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/scene/world.h"

namespace omnisim::scene {

struct Checkerboard {
  int cols = 9;            // squares along the board's x, >= 3
  int rows = 7;            // squares along its y, >= 3
  double square = 0.035;   // m, a square's side

  // The inner corners in the board frame, row by row.
  std::vector<Eigen::Vector3d> Corners() const;
  // The middle of the inner corners, in the board frame.
  Eigen::Vector3d Centre() const;
};

// The board's primitives at world_T_board: the white board named `name`, the black squares
// `name` + "_squares". None of them collides (a board on a stand is scenery, not an obstacle).
std::vector<Primitive> CheckerboardPrimitives(const Checkerboard& board, const Eigen::Isometry3d& world_T_board,
                                              const std::string& name);

}  // namespace omnisim::scene
