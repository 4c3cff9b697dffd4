#include "omnisim/core/math.h"
#include "meshes.h"

#include <cmath>

namespace omnisim::render::detail {
namespace {

class Builder {
 public:
  explicit Builder(MeshLibrary* library) : lib_(library) {}

  void Begin(const MeshKey& key) {
    key_ = key;
    range_.first_index = static_cast<std::uint32_t>(lib_->indices.size());
    range_.base_vertex = static_cast<std::int32_t>(lib_->vertices.size());
    base_ = lib_->vertices.size();
  }
  std::uint32_t Add(double x, double y, double z, double nx, double ny, double nz) {
    lib_->vertices.push_back({{float(x), float(y), float(z)}, {float(nx), float(ny), float(nz)}});
    return static_cast<std::uint32_t>(lib_->vertices.size() - 1 - base_);
  }
  void Triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    lib_->indices.insert(lib_->indices.end(), {a, b, c});
  }
  void End() {
    range_.index_count = static_cast<std::uint32_t>(lib_->indices.size()) - range_.first_index;
    lib_->ranges[key_] = range_;
  }

 private:
  MeshLibrary* lib_;
  MeshKey key_;
  MeshRange range_;
  std::size_t base_ = 0;
};

void Grid(Builder& b, int nu, int nv) {
  b.Begin({MeshKind::kGrid, nu, nv});
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) b.Add(double(i) / nu, double(j) / nv, 0, 0, 0, 1);
  }
  const auto at = [nu](int i, int j) { return static_cast<std::uint32_t>(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      b.Triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      b.Triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  b.End();
}

void Cylinder(Builder& b, int n) {
  b.Begin({MeshKind::kCylinder, n, 0});
  for (int k = 0; k <= n; ++k) {
    const double a = core::kTwoPi * k / n;
    const double c = std::cos(a), s = std::sin(a);
    b.Add(c, s, -0.5, c, s, 0);
    b.Add(c, s, 0.5, c, s, 0);
  }
  for (int k = 0; k < n; ++k) {
    const auto b0 = static_cast<std::uint32_t>(2 * k), t0 = b0 + 1, b1 = b0 + 2, t1 = b0 + 3;
    b.Triangle(b0, b1, t1);
    b.Triangle(b0, t1, t0);
  }
  const std::uint32_t top = b.Add(0, 0, 0.5, 0, 0, 1);
  const std::uint32_t bottom = b.Add(0, 0, -0.5, 0, 0, -1);
  std::vector<std::uint32_t> top_rim, bottom_rim;
  for (int k = 0; k <= n; ++k) {
    const double a = core::kTwoPi * k / n;
    top_rim.push_back(b.Add(std::cos(a), std::sin(a), 0.5, 0, 0, 1));
    bottom_rim.push_back(b.Add(std::cos(a), std::sin(a), -0.5, 0, 0, -1));
  }
  for (int k = 0; k < n; ++k) {
    b.Triangle(top, top_rim[k], top_rim[k + 1]);
    b.Triangle(bottom, bottom_rim[k + 1], bottom_rim[k]);
  }
  b.End();
}

void Disc(Builder& b, int n) {
  b.Begin({MeshKind::kDisc, n, 0});
  const std::uint32_t centre = b.Add(0, 0, 0, 0, 0, 1);
  for (int k = 0; k <= n; ++k) {
    const double a = core::kTwoPi * k / n;
    b.Add(std::cos(a), std::sin(a), 0, 0, 0, 1);
  }
  for (int k = 0; k < n; ++k) {
    b.Triangle(centre, static_cast<std::uint32_t>(k + 1), static_cast<std::uint32_t>(k + 2));
  }
  b.End();
}

void Annulus(Builder& b, int n) {
  b.Begin({MeshKind::kAnnulus, n, 0});
  for (int k = 0; k <= n; ++k) {
    const double a = core::kTwoPi * k / n;
    b.Add(std::cos(a), std::sin(a), 0, 0, 0, 1);  // outer
    b.Add(std::cos(a), std::sin(a), 1, 0, 0, 1);  // inner (scaled in the vertex shader)
  }
  for (int k = 0; k < n; ++k) {
    const auto o0 = static_cast<std::uint32_t>(2 * k), i0 = o0 + 1, o1 = o0 + 2, i1 = o0 + 3;
    b.Triangle(o0, o1, i1);
    b.Triangle(o0, i1, i0);
  }
  b.End();
}

void Quad(Builder& b) {
  b.Begin({MeshKind::kQuad, 0, 0});
  b.Add(-1, -1, 0, 0, 0, 1);
  b.Add(1, -1, 0, 0, 0, 1);
  b.Add(1, 1, 0, 0, 0, 1);
  b.Add(-1, 1, 0, 0, 0, 1);
  b.Triangle(0, 1, 2);
  b.Triangle(0, 2, 3);
  b.End();
}

}  // namespace

MeshLibrary BuildMeshLibrary() {
  MeshLibrary library;
  Builder b(&library);
  for (int nu = 1; nu <= kMaxGrid; nu *= 2) {
    for (int nv = 1; nv <= kMaxGrid; nv *= 2) Grid(b, nu, nv);
  }
  for (int n = kMinSegments; n <= kMaxSegments; n *= 2) {
    Cylinder(b, n);
    Disc(b, n);
    Annulus(b, n);
  }
  Quad(b);
  return library;
}

}  // namespace omnisim::render::detail
