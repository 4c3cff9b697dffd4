#include "camera_rays.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace omnisim::render::detail {
namespace {

// Texels rendered around each face's 90 degrees: the sub-pixel rays of a face's edge pixels
// (half a pixel beyond it) and their bilinear footprints; the map pass clamps to the face.
constexpr int kGuardTexels = 4;
constexpr int kUseMargin = 2;  // texels around the looked-up ones that the renderer also draws
constexpr double kClampMargin = 0.01;  // texels: see CameraRays::clamp_to_face

}  // namespace

int ChooseFaceSize(const RenderOptions& options, double tangent_per_pixel) {
  if (options.face_size > 0) return options.face_size;
  // A face spans 2 units of tangent.
  const double n = 2.0 * options.texels_per_pixel / std::max(tangent_per_pixel, 1e-5);
  const int size = static_cast<int>(std::ceil(n / 8.0)) * 8;
  return std::clamp(size, 16, 4096);
}

namespace {

// The cube face of a direction: its dominant axis (faces 2 * axis + (negative ? 1 : 0)).
int CubeFace(const Eigen::Vector3d& d) {
  int axis = 0;
  d.cwiseAbs().maxCoeff(&axis);
  return 2 * axis + (d[axis] > 0.0 ? 0 : 1);
}

double Percentile5(std::vector<double>* values) {
  if (values->empty()) return 0.0;
  auto nth = values->begin() + static_cast<std::ptrdiff_t>(values->size() / 20);
  std::nth_element(values->begin(), nth, values->end());
  return *nth;
}

// One pixel's look into a cube face, for choosing the face's bands: its up-tangent b and its
// reach (tangent units per pixel) along the face's two axes.
struct BandSample {
  double b, reach_a, reach_b;
};

// Texels of a band of tangents [lo, hi] along b (times 2 along a) at its pixels' finest 5 %.
Eigen::Vector2i BandCore(const RenderOptions& options, std::vector<BandSample>::const_iterator first,
                         std::vector<BandSample>::const_iterator last, double lo, double hi) {
  std::vector<double> a, b;
  for (auto it = first; it != last; ++it) {
    a.push_back(it->reach_a);
    b.push_back(it->reach_b);
  }
  // ChooseFaceSize sizes the 2 units of tangent of a whole face.
  const int across = ChooseFaceSize(options, Percentile5(&a));
  const double per_tangent = ChooseFaceSize(options, Percentile5(&b)) / 2.0;
  const int up = std::max(8, static_cast<int>(std::ceil((hi - lo) * per_tangent / 8.0)) * 8);
  return {across, up};
}

// A cube face's rows as up to options.face_bands bands, each as fine as its own pixels need:
// a mirror or lens images the elevations of one face at very different densities (the
// hyperbolic mirror's side faces need four times the texels per degree near the rim that they
// need 45 degrees below the horizon), and one density for the whole face renders most of it
// far finer than it is looked at. The split is chosen among boundaries at eighths of the
// pixels (sorted by b) to minimise the texels rendered (the rows the pixels use, guard bands
// included, and a tile's worth per band for its draws), and kept only where it saves at least
// a tenth of them; otherwise the face is one band (the plain cube face).
std::vector<FaceBand> ChooseBands(int cube_face, std::vector<BandSample>* samples,
                                  const RenderOptions& options, int guard) {
  std::sort(samples->begin(), samples->end(),
            [](const BandSample& x, const BandSample& y) { return x.b < y.b; });
  const auto whole = [&]() {
    FaceBand band;
    band.cube_face = cube_face;
    std::vector<double> a, b;
    for (const BandSample& p : *samples) {
      a.push_back(p.reach_a);
      b.push_back(p.reach_b);
    }
    band.core = {ChooseFaceSize(options, Percentile5(&a)), ChooseFaceSize(options, Percentile5(&b))};
    return std::vector<FaceBand>{band};
  };
  constexpr int kParts = 8;
  constexpr double kBandOverhead = 64.0 * 64.0;  // texels: one llvmpipe tile
  const std::size_t n = samples->size();
  if (options.face_bands <= 1 || options.face_size > 0 || n < 64 * kParts) return whole();
  // Boundary k (0..kParts) at sample index k n / kParts; the tangent between its neighbours.
  std::array<std::size_t, kParts + 1> index;
  std::array<double, kParts + 1> at;
  for (int k = 0; k <= kParts; ++k) {
    index[k] = n * static_cast<std::size_t>(k) / kParts;
    if (k == 0) {
      at[k] = (*samples)[0].b;
    } else if (k == kParts) {
      at[k] = (*samples)[n - 1].b;
    } else {
      at[k] = 0.5 * ((*samples)[index[k] - 1].b + (*samples)[index[k]].b);
    }
  }
  // Cost and size of a band over parts [i, j).
  std::array<std::array<Eigen::Vector2i, kParts + 1>, kParts + 1> core{};
  std::array<std::array<double, kParts + 1>, kParts + 1> cost{};
  for (int i = 0; i < kParts; ++i) {
    for (int j = i + 1; j <= kParts; ++j) {
      core[i][j] = BandCore(options, samples->begin() + static_cast<std::ptrdiff_t>(index[i]),
                            samples->begin() + static_cast<std::ptrdiff_t>(index[j]), at[i], at[j]);
      cost[i][j] = double(core[i][j].x() + 2 * guard) * (core[i][j].y() + 2 * guard) + kBandOverhead;
    }
  }
  // The best split into at most face_bands bands (dynamic programming over the boundaries).
  const int max_bands = std::min(options.face_bands, kParts);
  std::vector<std::array<double, kParts + 1>> best(static_cast<std::size_t>(max_bands) + 1);
  std::vector<std::array<int, kParts + 1>> from(static_cast<std::size_t>(max_bands) + 1);
  for (auto& row : best) row.fill(1e300);
  best[0][0] = 0.0;
  for (int m = 1; m <= max_bands; ++m) {
    for (int j = 1; j <= kParts; ++j) {
      for (int i = 0; i < j; ++i) {
        const double c = best[m - 1][i] + cost[i][j];
        if (c < best[m][j]) {
          best[m][j] = c;
          from[m][j] = i;
        }
      }
    }
  }
  int bands = 1;
  for (int m = 2; m <= max_bands; ++m) {
    if (best[m][kParts] < best[bands][kParts]) bands = m;
  }
  if (bands == 1 || best[bands][kParts] > 0.9 * cost[0][kParts]) return whole();
  std::vector<int> cuts = {kParts};
  for (int m = bands, j = kParts; m > 0; --m) {
    j = from[m][j];
    cuts.insert(cuts.begin(), j);
  }
  std::vector<FaceBand> result;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const int i = cuts[k], j = cuts[k + 1];
    FaceBand band;
    band.cube_face = cube_face;
    band.core_bottom = at[i];
    band.core_top = at[j];
    band.select_lo = k == 0 ? -1e300 : at[i];
    band.select_hi = k + 2 == cuts.size() ? 1e300 : at[j];
    band.core = core[i][j];
    result.push_back(band);
  }
  return result;
}

// Per pixel centre: its ray, its face, and where it and its neighbourhood look in that face's
// tangent plane (a = x / z, b = y / z): the position and d(a, b) / d(u, v).
struct PixelLook {
  optics::Ray ray;
  int face = -1;  // -1: no ray, or (perspective) outside the frustum
  Eigen::Vector2d tangent;
  Eigen::Matrix2d jacobian;  // tangent units per pixel
};

// What the pixels' rays need of the environment, before its faces are sized.
struct PixelSampling {
  std::vector<PixelLook> looks;  // row-major, row 0 = top
  // Per face: the pixel pitch along the face's two axes (tangent units), and the pixels'
  // looks for its bands.
  std::vector<std::vector<double>> extent_a, extent_b;
  std::vector<std::vector<BandSample>> band_samples;
  // The finer pixel pitch (tangent units) of each pixel with a right and a lower neighbour.
  std::vector<double> spacing;
};

// Phase 1: every pixel centre's ray and its footprint in the tangent plane of its face, the
// faces oriented (their sizes come later) as the perspective frustum or the cube.
PixelSampling SamplePixels(const optics::Camera& camera,
                           const std::optional<optics::Frustum>& frustum) {
  const int w = camera.image().width;
  const int h = camera.image().height;
  const Environment probe = frustum ? MakePerspectiveView(*frustum, camera.image(), 1)
                                    : Environment{};
  const auto rotation = [&](int face) {
    return frustum ? probe.faces[0].face_T_sensor : CubeFaceRotation(face);
  };
  const std::size_t face_count = frustum ? 1 : 6;
  const auto tangent_in = [&](int face, const Eigen::Vector2d& px) -> std::optional<Eigen::Vector2d> {
    const auto ray = camera.Unproject(px);
    if (!ray) return std::nullopt;
    const Eigen::Vector3d q = rotation(face) * ray->direction;
    if (!(q.z() > 0.0)) return std::nullopt;
    return Eigen::Vector2d(q.x() / q.z(), q.y() / q.z());
  };
  constexpr double kStep = 0.25;  // pixels, for the central differences
  PixelSampling sampling;
  sampling.looks.resize(static_cast<std::size_t>(w) * h);
  sampling.extent_a.resize(face_count);
  sampling.extent_b.resize(face_count);
  sampling.band_samples.resize(face_count);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto ray = camera.Unproject({double(u), double(v)});
      if (!ray) continue;
      PixelLook& look = sampling.looks[std::size_t(v) * w + u];
      look.ray = *ray;
      look.face = frustum ? probe.FaceOf(ray->direction) : CubeFace(ray->direction);
      if (look.face < 0) continue;
      const Eigen::Vector2d centre(u, v);
      const Eigen::Vector3d q = rotation(look.face) * ray->direction;
      look.tangent = Eigen::Vector2d(q.x() / q.z(), q.y() / q.z());
      look.jacobian.setZero();
      for (int axis = 0; axis < 2; ++axis) {
        const Eigen::Vector2d step = axis == 0 ? Eigen::Vector2d(kStep, 0) : Eigen::Vector2d(0, kStep);
        const auto plus = tangent_in(look.face, centre + step);
        const auto minus = tangent_in(look.face, centre - step);
        if (plus && minus) {
          look.jacobian.col(axis) = (*plus - *minus) / (2.0 * kStep);
        } else if (plus) {
          look.jacobian.col(axis) = (*plus - look.tangent) / kStep;
        } else if (minus) {
          look.jacobian.col(axis) = (look.tangent - *minus) / kStep;
        }
      }
      // The pixel pitch along the face's two axes, in tangent units (for a pixel grid at any
      // angle to the face's axes, the row norms of the Jacobian).
      const Eigen::Vector2d reach = look.jacobian.rowwise().norm();
      const std::size_t f = static_cast<std::size_t>(look.face);
      sampling.extent_a[f].push_back(reach.x());
      sampling.extent_b[f].push_back(reach.y());
      sampling.band_samples[f].push_back({look.tangent.y(), reach.x(), reach.y()});
      if (u + 1 < w && v + 1 < h) {
        sampling.spacing.push_back(
            std::min(look.jacobian.col(0).norm(), look.jacobian.col(1).norm()));
      }
    }
  }
  return sampling;
}

// Phase 2: the environment, its faces sized for the pixels that look into them: the perspective
// camera's frustum at s | 1 texels per pixel; otherwise the cube, each face as fine as its
// finest 5 % of pixels need along each of its axes, its rows split into bands where that pays.
Environment ChooseEnvironment(const optics::Camera& camera,
                              const std::optional<optics::Frustum>& frustum,
                              const RenderOptions& options, PixelSampling* sampling) {
  if (frustum) return MakePerspectiveView(*frustum, camera.image(), options.supersampling | 1);
  std::array<Eigen::Vector2i, 6> sizes;
  for (std::size_t f = 0; f < 6; ++f) {
    if (sampling->extent_a[f].empty()) {
      sizes[f] = Eigen::Vector2i::Zero();
      continue;
    }
    sizes[f] = Eigen::Vector2i(ChooseFaceSize(options, Percentile5(&sampling->extent_a[f])),
                               ChooseFaceSize(options, Percentile5(&sampling->extent_b[f])));
  }
  // Central cameras only: the conical mirror's warped world is subdivided for whole faces
  // (pieces.cpp), and Sun et al.'s near-field ball lives in the rows a band would coarsen.
  RenderOptions band_options = options;
  if (!camera.is_central()) band_options.face_bands = 1;
  std::vector<FaceBand> bands;
  bool split = false;
  for (std::size_t f = 0; f < 6; ++f) {
    if (sampling->band_samples[f].empty()) continue;
    const std::vector<FaceBand> face_bands =
        ChooseBands(static_cast<int>(f), &sampling->band_samples[f], band_options, kGuardTexels);
    split = split || face_bands.size() > 1;
    bands.insert(bands.end(), face_bands.begin(), face_bands.end());
  }
  if (!split) return MakeCube(sizes, kGuardTexels);
  Environment env = MakeBandedCube(bands, kGuardTexels);
  // Each pixel's face is now its band (the same orientation, so its tangent and Jacobian stay).
  for (PixelLook& look : sampling->looks) {
    if (look.face >= 0) look.face = env.FaceOf(look.ray.direction);
  }
  return env;
}

// Phase 3: the ray tables (CameraRays::centre, jacobian, clamp_to_face) from the pixels' looks
// into rays->environment, and the atlas texels and pixels they use (face_use, image_use).
// `warp`: the conical mirror rendered from its viewpoint circle's centre, whose distances start
// at each ray's viewpoint.
void PackRayTables(const optics::Camera& camera, const std::vector<PixelLook>& looks, bool warp,
                   CameraRays* rays) {
  const int w = rays->width;
  const int h = rays->height;
  const int s = rays->samples;
  const Environment& env = rays->environment;
  std::vector<Eigen::Vector2d> lo(env.faces.size(), Eigen::Vector2d::Constant(1e30));
  std::vector<Eigen::Vector2d> hi(env.faces.size(), Eigen::Vector2d::Constant(-1e30));
  const auto mark = [&](int face, const Eigen::Vector2d& p) {
    lo[face] = lo[face].cwiseMin(p);
    hi[face] = hi[face].cwiseMax(p);
  };

  rays->centre.assign(std::size_t(w) * h * 4, 0.0f);
  rays->jacobian.assign(std::size_t(w) * h * 4, 0.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = std::size_t(v) * w + u;
      const PixelLook& look = looks[i];
      if (look.face < 0) continue;
      const Face& face = env.faces[static_cast<std::size_t>(look.face)];
      Eigen::Vector2d p = face.AtlasFromTangent(look.tangent);
      // Round-off at a face's edge must not leave the face.
      p.x() = std::clamp(p.x(), face.x0 + 0.0, std::nextafter(face.x0 + double(face.width), 0.0));
      p.y() = std::clamp(p.y(), face.y0 + 0.0, std::nextafter(face.y0 + double(face.height), 0.0));
      const Eigen::Matrix2d jac = face.TexelsPerTangent().asDiagonal() * look.jacobian;
      mark(look.face, p);
      // What the mapping pass computes, from the tables as uploaded (floats); the margin
      // covers its single-precision arithmetic (under 1e-3 texels at these sizes).
      const Eigen::Vector2d p_table = p.cast<float>().cast<double>();
      const Eigen::Matrix2d jac_table = jac.cast<float>().cast<double>();
      const Eigen::Vector2d cell_lo(face.x0 + 0.5 + kClampMargin, face.y0 + 0.5 + kClampMargin);
      const Eigen::Vector2d cell_hi(face.x0 + face.width - 0.5 - kClampMargin,
                                    face.y0 + face.height - 0.5 - kClampMargin);
      int mask = 0;
      for (int sj = 0; sj < s; ++sj) {
        for (int si = 0; si < s; ++si) {
          const Eigen::Vector2d offset((si + 0.5) / s - 0.5, (sj + 0.5) / s - 0.5);
          if (!camera.Unproject(Eigen::Vector2d(u, v) + offset)) continue;
          mask |= 1 << (sj * s + si);
          mark(look.face, p + jac * offset);
          const Eigen::Vector2d a = p_table + jac_table * offset;
          if ((a.array() < cell_lo.array()).any() || (a.array() > cell_hi.array()).any()) {
            rays->clamp_to_face = true;
          }
        }
      }
      // Where the ray's environment distance starts: for the conical mirror the stored distance
      // is |P - C'|, from the ray's viewpoint C', and the ray from the mirror point M measures
      // |P - M| = |P - C'| - |M - C'|.
      const double distance_offset = warp ? camera.ViewpointDistance(look.ray) : 0.0;
      rays->centre[4 * i + 0] = static_cast<float>(p.x());
      rays->centre[4 * i + 1] = static_cast<float>(p.y());
      rays->centre[4 * i + 2] = static_cast<float>(distance_offset);
      rays->centre[4 * i + 3] = static_cast<float>(1 + 2 * mask + (look.face << 17));
      rays->jacobian[4 * i + 0] = static_cast<float>(jac(0, 0));
      rays->jacobian[4 * i + 1] = static_cast<float>(jac(1, 0));
      rays->jacobian[4 * i + 2] = static_cast<float>(jac(0, 1));
      rays->jacobian[4 * i + 3] = static_cast<float>(jac(1, 1));
    }
  }

  rays->image_use = {w, h, 0, 0};
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (looks[std::size_t(v) * w + u].face < 0) continue;
      rays->image_use = {std::min(rays->image_use.x0, u), std::min(rays->image_use.y0, v),
                         std::max(rays->image_use.x1, u + 1), std::max(rays->image_use.y1, v + 1)};
    }
  }

  rays->face_use.resize(env.faces.size());
  for (std::size_t f = 0; f < env.faces.size(); ++f) {
    if (lo[f].x() > hi[f].x()) continue;
    const Face& face = env.faces[f];
    TexelRect& r = rays->face_use[f];
    r.x0 = std::max(face.x0, static_cast<int>(std::floor(lo[f].x())) - kUseMargin);
    r.y0 = std::max(face.y0, static_cast<int>(std::floor(lo[f].y())) - kUseMargin);
    r.x1 = std::min(face.x0 + face.width, static_cast<int>(std::floor(hi[f].x())) + 1 + kUseMargin);
    r.y1 = std::min(face.y0 + face.height, static_cast<int>(std::floor(hi[f].y())) + 1 + kUseMargin);
  }
}

}  // namespace

CameraRays BuildCameraRays(const optics::Camera& camera, const RenderOptions& options) {
  CameraRays rays;
  rays.width = camera.image().width;
  rays.height = camera.image().height;
  rays.samples = options.supersampling;

  // The conical mirror's viewpoints lie on a circle; rendered from its centre (the warp).
  const std::optional<optics::ViewpointCircle> circle = camera.viewpoint_circle();
  const bool warp = circle.has_value() && options.conical_correction;
  if (warp) {
    rays.eye_sensor = circle->centre;
    rays.warp_radius = circle->radius;
  }
  const std::optional<optics::Frustum> frustum = camera.perspective_frustum();

  PixelSampling sampling = SamplePixels(camera, frustum);
  rays.pixel_angle = Percentile5(&sampling.spacing);
  rays.min_elevation = 10.0;
  rays.max_elevation = -10.0;
  for (const PixelLook& look : sampling.looks) {
    if (look.face < 0) continue;
    const double elevation = std::asin(std::clamp(look.ray.direction.z(), -1.0, 1.0));
    rays.min_elevation = std::min(rays.min_elevation, elevation);
    rays.max_elevation = std::max(rays.max_elevation, elevation);
  }
  rays.environment = ChooseEnvironment(camera, frustum, options, &sampling);
  PackRayTables(camera, sampling.looks, warp, &rays);
  return rays;
}

}  // namespace omnisim::render::detail
