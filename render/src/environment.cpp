#include "environment.h"

#include <algorithm>
#include <cmath>

namespace omnisim::render::detail {

Eigen::Vector2d Face::AtlasPoint(const Eigen::Vector3d& q) const {
  return AtlasFromTangent({q.x() / q.z(), q.y() / q.z()});
}

Eigen::Vector2d Face::AtlasFromTangent(const Eigen::Vector2d& ab) const {
  return {x0 + (ab.x() - left) / (right - left) * width,
          y0 + (ab.y() - bottom) / (top - bottom) * height};
}

Eigen::Vector2d Face::TexelsPerTangent() const {
  return {width / (right - left), height / (top - bottom)};
}

int Environment::FaceOf(const Eigen::Vector3d& d) const {
  if (!cube) {
    const Eigen::Vector3d q = faces[0].face_T_sensor * d;
    if (!(q.z() > 0.0)) return -1;
    const double a = q.x() / q.z();
    const double b = q.y() / q.z();
    const Face& f = faces[0];
    return (a >= f.left && a <= f.right && b >= f.bottom && b <= f.top) ? 0 : -1;
  }
  int axis = 0;
  d.cwiseAbs().maxCoeff(&axis);
  if (!(std::abs(d[axis]) > 0.0)) return -1;
  const int cube_face = 2 * axis + (d[axis] > 0.0 ? 0 : 1);
  if (!banded) return cube_face;
  const Eigen::Vector3d q = CubeFaceRotation(cube_face) * d;
  const double b = q.y() / q.z();
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Face& f = faces[i];
    if (f.cube_face == cube_face && b >= f.band_lo && b < f.band_hi) return static_cast<int>(i);
  }
  return -1;
}

std::optional<Eigen::Vector2d> Environment::AtlasPoint(const Eigen::Vector3d& d) const {
  const int face = FaceOf(d);
  if (face < 0) return std::nullopt;
  const Face& f = faces[static_cast<std::size_t>(face)];
  Eigen::Vector2d p = f.AtlasPoint(f.face_T_sensor * d);
  // Round-off at a face's edge must not leave the face.
  p.x() = std::clamp(p.x(), double(f.x0), std::nextafter(double(f.x0 + f.width), 0.0));
  p.y() = std::clamp(p.y(), double(f.y0), std::nextafter(double(f.y0 + f.height), 0.0));
  return p;
}

Eigen::Matrix3d CubeFaceRotation(int face) {
  const int axis = face / 2;
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  forward[axis] = (face % 2 == 0) ? 1.0 : -1.0;
  const Eigen::Vector3d up = axis == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d r;
  r.row(0) = forward.cross(up).transpose();  // right x up = -forward, as OpenGL's camera
  r.row(1) = up.transpose();
  r.row(2) = forward.transpose();
  return r;
}

Environment MakeCube(const std::array<Eigen::Vector2i, 6>& sizes, int guard) {
  Environment env;
  env.cube = true;
  env.guard = guard;
  int row_y = 0;
  for (int row = 0; row < 2; ++row) {
    int x = 0, row_height = 0;
    for (int i = 3 * row; i < 3 * row + 3; ++i) {
      Face f;
      f.cube_face = i;
      f.face_T_sensor = CubeFaceRotation(i);
      const Eigen::Vector2i core = sizes[static_cast<std::size_t>(i)];
      const bool used = core.x() > 0 && core.y() > 0;
      // Tangent of the half-angle with the guard band.
      const double half_x = used ? 1.0 + 2.0 * guard / core.x() : 1.0;
      const double half_y = used ? 1.0 + 2.0 * guard / core.y() : 1.0;
      f.left = -half_x;
      f.right = half_x;
      f.bottom = -half_y;
      f.top = half_y;
      f.width = used ? core.x() + 2 * guard : 0;
      f.height = used ? core.y() + 2 * guard : 0;
      f.x0 = x;
      f.y0 = row_y;
      x += f.width;
      row_height = std::max(row_height, f.height);
      env.face_size = std::max({env.face_size, core.x(), core.y()});
      env.faces.push_back(f);
    }
    env.atlas_width = std::max(env.atlas_width, x);
    row_y += row_height;
  }
  env.atlas_height = row_y;
  return env;
}

Environment MakeBandedCube(const std::vector<FaceBand>& bands, int guard) {
  Environment env;
  env.cube = true;
  env.banded = true;
  env.guard = guard;
  long area = 0;
  int widest = 0;
  for (const FaceBand& band : bands) {
    Face f;
    f.cube_face = band.cube_face;
    f.face_T_sensor = CubeFaceRotation(band.cube_face);
    f.band_lo = band.select_lo;
    f.band_hi = band.select_hi;
    const double half_x = 1.0 + 2.0 * guard / band.core.x();
    const double per_texel_b = (band.core_top - band.core_bottom) / band.core.y();
    f.left = -half_x;
    f.right = half_x;
    f.bottom = band.core_bottom - guard * per_texel_b;
    f.top = band.core_top + guard * per_texel_b;
    f.width = band.core.x() + 2 * guard;
    f.height = band.core.y() + 2 * guard;
    env.face_size = std::max({env.face_size, band.core.x(), band.core.y()});
    area += long(f.width) * f.height;
    widest = std::max(widest, f.width);
    env.faces.push_back(f);
  }
  // Shelves, tallest first, about as wide as the atlas is tall.
  std::vector<std::size_t> order(env.faces.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&env](std::size_t a, std::size_t b) {
    return env.faces[a].height > env.faces[b].height;
  });
  const int shelf_width = std::max(widest, static_cast<int>(std::ceil(std::sqrt(double(area)))));
  int x = 0, y = 0, shelf_height = 0;
  for (const std::size_t i : order) {
    Face& f = env.faces[i];
    if (x > 0 && x + f.width > shelf_width) {
      y += shelf_height;
      x = 0;
      shelf_height = 0;
    }
    f.x0 = x;
    f.y0 = y;
    x += f.width;
    shelf_height = std::max(shelf_height, f.height);
    env.atlas_width = std::max(env.atlas_width, x);
  }
  env.atlas_height = y + shelf_height;
  return env;
}

Environment MakePerspectiveView(const optics::Frustum& frustum, const optics::ImageSize& image,
                                int scale) {
  Environment env;
  env.cube = false;
  Face f;
  // Sensor frame: x right, y down, z forward; the face's up is -y.
  f.face_T_sensor << 1, 0, 0, 0, -1, 0, 0, 0, 1;
  f.left = frustum.x_min;
  f.right = frustum.x_max;
  f.bottom = -frustum.y_max;
  f.top = -frustum.y_min;
  f.width = scale * image.width;
  f.height = scale * image.height;
  env.faces.push_back(f);
  env.atlas_width = f.width;
  env.atlas_height = f.height;
  return env;
}

}  // namespace omnisim::render::detail
