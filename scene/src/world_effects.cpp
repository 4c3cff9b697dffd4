#include "omnisim/scene/world_effects.h"

#include <algorithm>
#include <cmath>

namespace omnisim::scene {

namespace {

// The luminance of a linear RGB colour (Rec. 709 weights).
double Luma(const Eigen::Vector3f& c) { return 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(); }

bool IsAxisAlignedBox(const Primitive& p) {
  return p.shape == Shape::kBox && (p.world_T_body.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-9;
}

// An axis-aligned box as its lower and upper corners, and back.
struct Extent {
  Eigen::Vector3d lo, hi;
};
Extent ExtentOf(const Primitive& p) {
  const Eigen::Vector3d c = p.world_T_body.translation();
  return {c - 0.5 * p.size, c + 0.5 * p.size};
}
Primitive BoxFrom(const Primitive& like, const Extent& e) {
  Primitive p = like;
  p.world_T_body = Eigen::Isometry3d::Identity();
  p.world_T_body.translation() = 0.5 * (e.lo + e.hi);
  p.size = e.hi - e.lo;
  return p;
}

// The box `b` without the slab of `hole` across its axis a: up to four boxes around the hole's
// rectangle (its two tangent axes t1, t2), each through b's whole depth along a.
std::vector<Primitive> CutAround(const Primitive& b, const Extent& hole, int a) {
  const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
  const Extent e = ExtentOf(b);
  std::vector<Primitive> out;
  auto add = [&](Extent piece) {
    if ((piece.hi - piece.lo).minCoeff() > 1e-9) out.push_back(BoxFrom(b, piece));
  };
  const double h1lo = std::max(e.lo[t1], hole.lo[t1]), h1hi = std::min(e.hi[t1], hole.hi[t1]);
  Extent left = e, right = e, below = e, above = e;
  left.hi[t1] = h1lo;
  right.lo[t1] = h1hi;
  below.lo[t1] = above.lo[t1] = h1lo;
  below.hi[t1] = above.hi[t1] = h1hi;
  below.hi[t2] = std::max(e.lo[t2], hole.lo[t2]);
  above.lo[t2] = std::min(e.hi[t2], hole.hi[t2]);
  for (const Extent& piece : {left, right, below, above}) add(piece);
  return out;
}

}  // namespace

Primitive MirrorPrimitive(const Primitive& p, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - 2.0 * normal * normal.transpose();
  Primitive q = p;
  const Eigen::Vector3d c = p.world_T_body.translation();
  q.world_T_body.translation() = c - 2.0 * (c - point).dot(normal) * normal;
  // M R flips handedness; M R diag(-1, 1, 1) is a rotation whose z axis is M (R z).
  q.world_T_body.linear() = m * p.world_T_body.linear() * Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
  return q;
}

World ApplyWorldEffects(const World& world, const WorldEffects& effects) {
  World out = world;
  const Illumination& light = world.illumination;
  const bool daylight = effects.daylight && !light.daylight_windows.empty();
  auto is_window = [&](const std::string& name) {
    return daylight && std::find(light.daylight_windows.begin(), light.daylight_windows.end(), name) !=
                           light.daylight_windows.end();
  };
  if (daylight) {
    for (Primitive& p : out.primitives) {
      if (is_window(p.name)) p.material.emission = light.daylight_emission;
    }
  }
  if (!effects.reflections) return out;
  for (const GlassReflection& glass : world.reflections) {
    // The glazing's boxes (each its own mirror) and the emitters it may mirror.
    std::vector<Primitive> kept, images, backdrops;  // backdrops[i]: panes[i]'s
    std::vector<std::pair<Extent, int>> holes;  // each pane's rectangle and its thin axis
    std::vector<const Primitive*> panes;
    for (const Primitive& p : out.primitives) {
      if (p.name == glass.object && IsAxisAlignedBox(p)) panes.push_back(&p);
    }
    for (const Primitive* pane : panes) {
      const Extent e = ExtentOf(*pane);
      int a = 0;
      pane->size.minCoeff(&a);
      // The inner side: where most of the emitters' light comes from (their emission summed).
      double inner = 0.0;
      for (const Primitive& p : world.primitives) {
        if (p.material.emission <= 0.0f || p.name == glass.object) continue;
        const double c = p.world_T_body.translation()[a];
        inner += p.material.emission * (c > e.hi[a] ? 1.0 : c < e.lo[a] ? -1.0 : 0.0);
      }
      const double side = inner >= 0.0 ? 1.0 : -1.0;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      normal[a] = side;
      Eigen::Vector3d point = 0.5 * (e.lo + e.hi);
      point[a] = side > 0.0 ? e.hi[a] : e.lo[a];
      double farthest = 0.0;
      for (const Primitive& p : world.primitives) {
        if (p.material.emission <= 0.0f || p.name == glass.object || is_window(p.name)) continue;
        const double d = (p.world_T_body.translation() - point).dot(normal);
        if (d <= 0.0) continue;
        Primitive image = MirrorPrimitive(p, point, normal);
        image.name = "reflection";
        image.collides = false;
        // Seen through the glass: the backdrop's light (G's colour lit as G, plus the daylight)
        // and the reflectance's share of the emitter's, of the emitter's luminance.
        image.material.colour = pane->material.colour;
        image.material.variation = 0.0f;
        image.material.specular = 0.0f;
        const double luma_ratio = Luma(p.material.colour) / std::max(Luma(pane->material.colour), 1e-3);
        image.material.emission = static_cast<float>(glass.reflectance * p.material.emission * luma_ratio +
                                                     (is_window(pane->name) ? light.daylight_emission : 0.0f));
        images.push_back(image);
        farthest = std::max(farthest, d + (p.size.maxCoeff()));
      }
      // The backdrop: G beyond the farthest image, widened by four times its distance on each
      // side so the opening shows it from anywhere within that distance of the glass.
      const double behind = farthest + 1.0;
      Extent b = e;
      for (int k = 0; k < 3; ++k) {
        if (k == a) continue;
        b.lo[k] -= 4.0 * behind;
        b.hi[k] += 4.0 * behind;
      }
      b.lo[a] = point[a] - side * behind - 0.01;
      b.hi[a] = point[a] - side * behind + 0.01;
      if (b.lo[a] > b.hi[a]) std::swap(b.lo[a], b.hi[a]);
      Primitive backdrop = BoxFrom(*pane, b);
      backdrop.collides = false;
      backdrops.push_back(backdrop);
      Extent hole = e;
      hole.lo[a] = std::min(point[a], point[a] - side * 1.0);
      hole.hi[a] = std::max(point[a], point[a] - side * 1.0);
      holes.push_back({hole, a});
    }
    std::size_t pane = 0;
    for (const Primitive& p : out.primitives) {
      if (p.name == glass.object && IsAxisAlignedBox(p)) {
        kept.push_back(backdrops[pane++]);  // the glass opens onto its backdrop, in its place
        continue;
      }
      std::vector<Primitive> pieces{p};
      if (IsAxisAlignedBox(p)) {
        for (const auto& [hole, a] : holes) {
          std::vector<Primitive> next;
          for (const Primitive& piece : pieces) {
            const Extent e = ExtentOf(piece);
            const bool overlaps = (e.lo.array() < hole.hi.array() - 1e-9).all() &&
                                  (e.hi.array() > hole.lo.array() + 1e-9).all();
            if (!overlaps) {
              next.push_back(piece);
              continue;
            }
            for (Primitive& cut : CutAround(piece, hole, a)) next.push_back(cut);
          }
          pieces = next;
        }
      }
      kept.insert(kept.end(), pieces.begin(), pieces.end());
    }
    kept.insert(kept.end(), images.begin(), images.end());
    out.primitives = kept;
  }
  return out;
}

}  // namespace omnisim::scene
