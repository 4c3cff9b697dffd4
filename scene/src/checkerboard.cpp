#include "omnisim/scene/checkerboard.h"

namespace omnisim::scene {

std::vector<Eigen::Vector3d> Checkerboard::Corners() const {
  std::vector<Eigen::Vector3d> c;
  for (int j = 0; j < rows - 1; ++j) {
    for (int i = 0; i < cols - 1; ++i) c.emplace_back(i * square, j * square, 0.0);
  }
  return c;
}

Eigen::Vector3d Checkerboard::Centre() const {
  return {0.5 * (cols - 2) * square, 0.5 * (rows - 2) * square, 0.0};
}

std::vector<Primitive> CheckerboardPrimitives(const Checkerboard& b, const Eigen::Isometry3d& world_T_board,
                                              const std::string& name) {
  std::vector<Primitive> out;
  const auto place = [&](const Eigen::Vector3d& centre_board) {
    Eigen::Isometry3d t = world_T_board;
    t.translate(centre_board);
    return t;
  };
  Primitive white;
  white.name = name;
  white.shape = Shape::kBox;
  white.world_T_body = place(b.Centre() + Eigen::Vector3d(0, 0, -0.0017));
  white.size = {(b.cols + 2) * b.square, (b.rows + 2) * b.square, 0.003};
  white.material.colour = {1.0f, 1.0f, 1.0f};
  white.material.emission = 1.0f;
  white.collides = false;
  out.push_back(white);
  for (int a = 0; a < b.cols; ++a) {
    for (int c = 0; c < b.rows; ++c) {
      if ((a + c) % 2 != 0) continue;
      Primitive black;
      black.name = name + "_squares";
      black.shape = Shape::kBox;
      black.world_T_body = place(Eigen::Vector3d((a - 0.5) * b.square, (c - 0.5) * b.square, -0.0001));
      black.size = {b.square, b.square, 0.0002};
      black.material.colour = {0.01f, 0.01f, 0.01f};
      black.collides = false;
      out.push_back(black);
    }
  }
  return out;
}

}  // namespace omnisim::scene
