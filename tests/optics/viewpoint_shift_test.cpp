// The one-viewpoint approximation of a misaligned hyperbolic mirror (docs/cameras.md, "A
// misaligned mirror"), measured on the seed cameras that the `_real` profiles misalign.
//
// A misaligned mirror's real ray through a pixel starts on the mirror (MirrorPoint) and leaves
// along the reflected direction (Unproject's direction); the model and the renderer's cube map
// take every ray from F1 instead. For a world point P the renderer's pixel is Project(P) (P's
// direction from F1); the exact pixel is the one whose real ray passes through P, found here by
// Gauss-Newton on the pixel from Project's answer. Their distance is the image error of the
// approximation. The misalignments are 3 sigma of scenarios/stuttgart_static_real.yaml's and
// vstereo_grid_real.yaml's (`mirror_tilt_deg: {sigma: [0.5, 0.5]}`, `mirror_offset_m: {sigma:
// [0.0005, 0.0005, 0.0005]}`): 1.5 degrees and 1.5 mm per axis, all 32 sign combinations.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "omnisim/config/camera_file.h"
#include "omnisim/optics/camera.h"
#include "omnisim/optics/hyperbolic.h"
#include "pixel_solve.h"

namespace omnisim::optics {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kTiltDeg = 1.5;    // 3 x the profiles' 0.5 degrees per axis
constexpr double kOffsetM = 0.0015;  // 3 x the profiles' 0.5 mm per axis

// A camera of the scenarios, mounted with its sensor z up (no rpy) at height_m above the floor
// (the scenario's `pose.position`).
struct Rig {
  const char* name;
  const char* file;
  double height_m;
};
// scenarios/stuttgart_static_real.yaml (omni at 0.80) and vstereo_grid_real.yaml (lower at
// 0.40, upper at 0.70).
const Rig kRigs[] = {{"stuttgart omni", "cameras/stuttgart_omni.yaml", 0.80},
                     {"vstereo lower", "cameras/vertical_stereo_lower.yaml", 0.40},
                     {"vstereo upper", "cameras/vertical_stereo_upper.yaml", 0.70}};

HyperbolicCamera::Params FileParams(const Rig& rig) {
  const Camera camera = config::LoadCameraFile(std::string(OMNISIM_SOURCE_DIR) + "/" + rig.file);
  return std::get<HyperbolicCamera>(camera.model()).params();
}

// The 32 corners of the 3-sigma misalignment box.
std::vector<HyperbolicCamera> Misaligned(const HyperbolicCamera::Params& base) {
  std::vector<HyperbolicCamera> out;
  for (int signs = 0; signs < 32; ++signs) {
    const auto s = [&](int bit) { return (signs >> bit) & 1 ? 1.0 : -1.0; };
    HyperbolicCamera::Params p = base;
    p.mirror_tilt = Vec2(s(0), s(1)) * kTiltDeg * kDeg;
    p.mirror_offset = Vec3(s(2), s(3), s(4)) * kOffsetM;
    out.emplace_back(p);
  }
  return out;
}

// The pixel whose real ray (from its mirror point along its reflected direction) passes through
// p, by Gauss-Newton from `start`: the residual is the reflected direction minus the direction
// from the mirror point to p, across p's direction from F1 (internal::SolvePixel, as Project
// does). nullopt when it leaves the mirror or does not converge to 1e-12 rad.
std::optional<Vec2> ExactPixel(const HyperbolicCamera& camera, const Vec3& p, const Vec2& start) {
  const Vec3 d = p.normalized();
  const Vec3 e1 = (std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(d).normalized();
  const Vec3 e2 = d.cross(e1);
  const auto residual = [&](const Vec2& px) -> std::optional<Vec2> {
    const auto m = camera.MirrorPoint(px);
    const auto ray = camera.Unproject(px);
    if (!m || !ray) return std::nullopt;
    const Vec3 diff = ray->direction - (p - *m).normalized();
    return Vec2(diff.dot(e1), diff.dot(e2));
  };
  const auto px = internal::SolvePixel(residual, start, 30, 1e-10);
  if (!px) return std::nullopt;
  const auto f = residual(*px);
  if (!f || f->norm() > 1e-12) return std::nullopt;
  return px;
}

// Whether the pixel lies within `margin` pixels of a pixel that images nothing (the rim, the
// blind centre, the image's border): where the exact pixel may leave the mirror.
bool NearTheEdge(const HyperbolicCamera& camera, const Vec2& px, double margin) {
  for (int k = 0; k < 16; ++k) {
    const double a = k * 22.5 * kDeg;
    if (!camera.Unproject(px + margin * Vec2(std::cos(a), std::sin(a)))) return true;
  }
  return false;
}

// The largest error over the 32 misalignments for the points that `point_of` gives for each
// pixel of a grid (its direction from F1 unprojected by the misaligned camera); nullopt points are
// skipped. Counts the points compared and those whose exact pixel left the mirror.
struct Worst {
  double px = 0.0;
  double distance_m = 0.0;  // of the worst point from F1
  int compared = 0;
  int left_the_mirror = 0;  // all within 2 px of the edge (asserted)
};

template <typename PointOf>
Worst WorstError(const HyperbolicCamera::Params& base, PointOf point_of) {
  Worst w;
  const int step = 11;
  for (const HyperbolicCamera& camera : Misaligned(base)) {
    for (int v = 1; v < base.image.height; v += step) {
      for (int u = 2; u < base.image.width; u += step) {
        const Vec2 px0(u + 0.3, v + 0.6);
        const auto ray = camera.Unproject(px0);
        if (!ray) continue;
        const std::optional<Vec3> p = point_of(ray->direction);
        if (!p) continue;
        const auto rendered = camera.Project(*p);
        if (!rendered) continue;
        const auto exact = ExactPixel(camera, *p, *rendered);
        if (!exact) {
          ++w.left_the_mirror;
          EXPECT_TRUE(NearTheEdge(camera, *rendered, 2.0)) << "no exact pixel at " << rendered->transpose();
          continue;
        }
        ++w.compared;
        const double e = (*exact - *rendered).norm();
        if (e > w.px) {
          w.px = e;
          w.distance_m = p->norm();
        }
      }
    }
  }
  return w;
}

// The exact pixel really is the real camera's: its mirror point and reflected direction reach p
// (checked once here; WorstError relies on ExactPixel).
TEST(MisalignedHyperbolic, TheExactPixelsRayPassesThroughThePoint) {
  const HyperbolicCamera::Params base = FileParams(kRigs[0]);
  int checked = 0;
  for (const HyperbolicCamera& camera : Misaligned(base)) {
    for (const Vec3& p : {Vec3(1.0, 0.2, -0.8), Vec3(-0.3, 0.5, -0.8), Vec3(0.0, -2.0, 0.0), Vec3(4.0, 3.0, -0.5)}) {
      const auto rendered = camera.Project(p);
      ASSERT_TRUE(rendered.has_value());
      const auto exact = ExactPixel(camera, p, *rendered);
      ASSERT_TRUE(exact.has_value());
      const Vec3 m = *camera.MirrorPoint(*exact);
      const Vec3 r = camera.Unproject(*exact)->direction;
      // The distance of p from the real ray.
      EXPECT_LT(((p - m) - (p - m).dot(r) * r).norm(), 1e-9) << p.transpose();
      // The ray misses F1 by about the misalignment: a millimetre or a few, not zero.
      const double miss = (m - m.dot(r) * r).norm();
      EXPECT_GT(miss, 1e-4);
      EXPECT_LT(miss, 0.01);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4 * 32);
  // Over the whole image of each camera: how far the real rays pass from F1 (the viewpoint
  // error in metres, whatever the distance of what is seen).
  for (const Rig& rig : kRigs) {
    double largest = 0.0;
    for (const HyperbolicCamera& camera : Misaligned(FileParams(rig))) {
      for (int v = 1; v < camera.image().height; v += 11) {
        for (int u = 2; u < camera.image().width; u += 11) {
          const auto m = camera.MirrorPoint(Vec2(u, v));
          if (!m) continue;
          const Vec3 r = camera.Unproject(Vec2(u, v))->direction;
          largest = std::max(largest, (*m - m->dot(r) * r).norm());
        }
      }
    }
    std::printf("%-16s  the real rays pass at most %.2f mm from F1\n", rig.name, largest * 1e3);
    EXPECT_GT(largest, kOffsetM);
    EXPECT_LT(largest, 3.0 * kOffsetM);
  }
  // With the mirror aligned every ray passes through F1: the exact pixel is Project's.
  const HyperbolicCamera aligned(base);
  const Vec3 p(1.0, 0.2, -0.8);
  const auto exact = ExactPixel(aligned, p, *aligned.Project(p));
  ASSERT_TRUE(exact.has_value());
  EXPECT_LT((*exact - *aligned.Project(p)).norm(), 1e-6);
}

// Points at distance D from F1 in every imaged direction (the 1, 2 and 5 m rows of
// docs/cameras.md's table); the bound is the measured largest error plus a stated margin.
TEST(MisalignedHyperbolic, TheOneViewpointApproximationIsUnderFourTenthsOfAPixelBeyondOneMetre) {
  std::printf("camera            D (m)   worst error (px)  compared  left the mirror\n");
  double beyond_one_metre = 0.0;
  for (const Rig& rig : kRigs) {
    const HyperbolicCamera::Params base = FileParams(rig);
    double previous = 1e9;
    double at_one_metre = 0.0;
    for (const double distance : {0.2, 0.5, 1.0, 2.0, 5.0}) {
      const Worst w = WorstError(base, [&](const Vec3& d) -> std::optional<Vec3> { return distance * d; });
      std::printf("%-16s  %5.2f   %8.3f          %7d   %d\n", rig.name, distance, w.px, w.compared,
                  w.left_the_mirror);
      EXPECT_GT(w.compared, 1000) << rig.name;
      EXPECT_LT(w.left_the_mirror, w.compared / 50) << rig.name;
      // The parallax falls with the distance as 1 / D: error x D within 10 % of its value at 1 m.
      EXPECT_LT(w.px, previous) << rig.name << " at " << distance << " m";
      if (distance == 1.0) at_one_metre = w.px;
      if (distance > 1.0) {
        EXPECT_NEAR(w.px * distance, at_one_metre, 0.1 * at_one_metre) << rig.name << " at " << distance << " m";
      }
      previous = w.px;
      if (distance >= 1.0) beyond_one_metre = std::max(beyond_one_metre, w.px);
    }
  }
  EXPECT_GT(beyond_one_metre, 0.01);  // the effect is there, and measured
  EXPECT_LT(beyond_one_metre, 0.4);  // measured 0.342 (stuttgart omni at 1 m), margin 0.06
}

// What the scenarios image nearest: the floor under and around the robot (every imaged
// direction below the horizon, to the floor at the mount's height) and the balls at their
// nearest placements.
TEST(MisalignedHyperbolic, TheFloorAroundTheRobotIsUnderAnEighthOfAPixel) {
  std::printf("camera            what                                worst error (px)  at D (m)\n");
  for (const Rig& rig : kRigs) {
    const HyperbolicCamera::Params base = FileParams(rig);
    const Worst floor = WorstError(base, [&](const Vec3& d) -> std::optional<Vec3> {
      if (!(d.z() < -0.05)) return std::nullopt;  // within 3 degrees of the horizon: far away
      return d * (rig.height_m / -d.z());
    });
    std::printf("%-16s  %-34s  %8.3f          %5.2f\n", rig.name, "the floor", floor.px, floor.distance_m);
    EXPECT_GT(floor.compared, 1000);
    EXPECT_LT(floor.left_the_mirror, floor.compared / 50);
    EXPECT_LT(floor.px, 0.125) << rig.name;  // measured 0.094 (stuttgart omni, 1.09 m)
  }
}

// The worst error over the 32 misalignments and 36 azimuths of a point l metres from the
// camera's axis and z above its viewpoint; nullopt where no azimuth is imaged. A point imaged by
// Project whose real ray leaves the mirror (within 2 px of the rim) is not compared.
std::optional<double> WorstAround(const HyperbolicCamera::Params& base, double l, double z) {
  std::optional<double> worst;
  for (const HyperbolicCamera& camera : Misaligned(base)) {
    for (int k = 0; k < 36; ++k) {
      const double a = k * 10.0 * kDeg;
      const Vec3 p(l * std::cos(a), l * std::sin(a), z);
      const auto rendered = camera.Project(p);
      if (!rendered) continue;
      const auto exact = ExactPixel(camera, p, *rendered);
      if (!exact) {  // the real ray leaves the mirror: the rim's edge, as in WorstError
        EXPECT_TRUE(NearTheEdge(camera, *rendered, 2.0)) << l << ", " << z;
        continue;
      }
      worst = std::max(worst.value_or(0.0), (*exact - *rendered).norm());
    }
  }
  return worst;
}

// The balls' centres where the scenarios place them. stuttgart_static_real: its 14 placements
// around the robot's start (-3, 0), the omni viewpoint 0.80 m up (a ball on the ground has its
// centre at its radius, 0.11 m). vstereo_grid_real: its grid, L 0.2 to 1.8 m by 0.2, Z 0 to
// 0.7 m by 0.1 above the lower viewpoint (0.30 m below the upper's).
TEST(MisalignedHyperbolic, TheScenariosBallsAreImagedWithinTheirMeasuredError) {
  const double placements[14][3] = {
      {-1.176, -0.797, 0.450}, {-1.852, -0.351, 0.550}, {-0.107, -0.754, 0.11}, {-1.142, -0.395, 0.11},
      {-0.046, -0.521, 0.350}, {-1.411, -0.189, 0.11},  {-0.604, -0.142, 0.650}, {-1.002, 0.091, 0.11},
      {-1.610, 0.166, 0.300},  {-0.150, 0.482, 0.11},   {-1.344, 0.382, 0.600}, {-0.825, 0.749, 0.400},
      {-0.506, 1.033, 0.500},  {-0.304, 1.292, 0.11}};
  const HyperbolicCamera::Params omni = FileParams(kRigs[0]);
  double stuttgart = 0.0;
  int imaged = 0;
  for (const auto& b : placements) {
    const auto e = WorstAround(omni, std::hypot(b[0] + 3.0, b[1]), b[2] - kRigs[0].height_m);
    if (!e) continue;
    ++imaged;
    stuttgart = std::max(stuttgart, *e);
  }
  std::printf("stuttgart omni    the 14 placements: worst %.3f px (%d imaged)\n", stuttgart, imaged);
  EXPECT_EQ(imaged, 14);
  EXPECT_GT(stuttgart, 0.05);
  EXPECT_LT(stuttgart, 0.25);  // measured 0.19 (placement 1, 1.23 m), margin 0.06

  // The vertical stereo's grid, its worst node per L row for each camera.
  double worst_lower = 0.0, worst_beyond = 0.0;
  std::printf("vstereo grid  L (m)  lower: worst px (Z m)   upper: worst px (Z m)\n");
  for (int li = 1; li <= 9; ++li) {
    const double l = 0.2 * li;
    double row[2] = {0.0, 0.0}, row_z[2] = {0.0, 0.0};
    for (int zi = 0; zi <= 7; ++zi) {
      const double z = 0.1 * zi;
      for (int cam = 0; cam < 2; ++cam) {
        const double height = cam == 0 ? z : z - (kRigs[2].height_m - kRigs[1].height_m);
        const auto e = WorstAround(FileParams(kRigs[1 + cam]), l, height);
        if (e && *e > row[cam]) {
          row[cam] = *e;
          row_z[cam] = z;
        }
      }
    }
    std::printf("              %4.1f   %6.3f (%.1f)            %6.3f (%.1f)\n", l, row[0], row_z[0], row[1], row_z[1]);
    worst_lower = std::max({worst_lower, row[0], row[1]});
    if (l >= 0.59) worst_beyond = std::max({worst_beyond, row[0], row[1]});
  }
  // The nearest node that both cameras see (Table 1's L = 0.2 m cell, Z = 0).
  const auto nearest_lower = WorstAround(FileParams(kRigs[1]), 0.2, 0.0);
  const auto nearest_upper = WorstAround(FileParams(kRigs[2]), 0.2, -(kRigs[2].height_m - kRigs[1].height_m));
  ASSERT_TRUE(nearest_lower && nearest_upper);
  std::printf("vstereo grid  node (0.2, 0.0): lower %.3f px, upper %.3f px\n", *nearest_lower, *nearest_upper);
  EXPECT_LT(std::max(*nearest_lower, *nearest_upper), 0.3);  // measured 0.231 (lower), margin 0.07
  // Above half a pixel at the grid's nearest rows (docs/cameras.md says so); measured 0.75 px
  // at (L, Z) = (0.2, 0.1) m, margin 0.1.
  EXPECT_GT(worst_lower, 0.5);
  EXPECT_LT(worst_lower, 0.85);
  EXPECT_LT(worst_beyond, 0.45);  // from L = 0.6 m on: measured 0.371 at (0.6, 0.4), margin 0.08
}

}  // namespace
}  // namespace omnisim::optics
