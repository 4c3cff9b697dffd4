// The exact hyperbolic -> unified conversion (optics/conversion.h): the same pixel for every
// point, the same field, and the invariants of the converted camera.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "camera_invariants.h"
#include "camera_params.h"
#include "omnisim/optics/conversion.h"

namespace omnisim::optics::testing {
namespace {

void ExpectSameCamera(const char* name, const HyperbolicCamera::Params& params) {
  SCOPED_TRACE(name);
  const HyperbolicCamera hyperbolic(params);
  const UnifiedFromHyperbolicResult conversion = UnifiedFromHyperbolic(params);
  const UnifiedCamera unified(conversion.params);
  EXPECT_LT(conversion.params.pinhole.fy, 0.0);
  std::mt19937 rng(11u);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> log_distance(std::log(0.2), std::log(30.0));
  int both = 0, only_unified_inside_mirror = 0;
  double max_diff = 0.0;
  for (int i = 0; i < 40000; ++i) {
    const Vec3 p = std::exp(log_distance(rng)) * Vec3(n(rng), n(rng), n(rng)).normalized();
    const auto h = hyperbolic.Project(p);
    const auto u = unified.Project(conversion.unified_R_hyperbolic * p);
    if (h && u) {
      ++both;
      max_diff = std::max(max_diff, (*h - *u).norm());
    } else if (u) {
      // Only a point between F1 and the mirror (which the unified model cannot know about).
      const double s = params.b * params.b / (params.a - hyperbolic.c() * p.normalized().z());
      EXPECT_LE(p.norm(), s) << "point " << p.transpose() << " seen only by the unified camera";
      ++only_unified_inside_mirror;
    } else {
      EXPECT_FALSE(h.has_value()) << "point " << p.transpose() << " seen only by the hyperbolic camera";
    }
  }
  std::printf("[ measure ] %s: xi %.9f, fx' %.6f, fy' %.6f, field %.4f..%.4f deg; %d points, max |hyperbolic - "
              "unified| %.2e px\n",
              name, conversion.params.xi, conversion.params.pinhole.fx, conversion.params.pinhole.fy,
              conversion.params.min_theta * 180.0 / core::kPi, conversion.params.max_theta * 180.0 / core::kPi,
              both, max_diff);
  EXPECT_GT(both, 5000);
  EXPECT_LT(max_diff, 1e-9);
  // Every pixel sees the same ray, turned.
  int pixels = 0;
  for (int v = 0; v < params.image.height; v += 7) {
    for (int u = 0; u < params.image.width; u += 7) {
      const auto rh = hyperbolic.Unproject(Vec2(u, v));
      const auto ru = unified.Unproject(Vec2(u, v));
      EXPECT_EQ(rh.has_value(), ru.has_value()) << "pixel " << u << ", " << v;
      if (!rh || !ru) continue;
      ++pixels;
      EXPECT_LT((conversion.unified_R_hyperbolic * rh->direction - ru->direction).norm(), 1e-12);
    }
  }
  EXPECT_GT(pixels, 1000);
}

TEST(UnifiedFromHyperbolic, IsExact) {
  ExpectSameCamera("hyperbolic A", HyperbolicSetA());
  ExpectSameCamera("hyperbolic B", HyperbolicSetB());
  ExpectSameCamera("hyperbolic C", HyperbolicSetC());
}

TEST(UnifiedFromHyperbolic, ConvertedCameraKeepsTheInvariants) {
  ExpectCameraInvariants(UnifiedCamera(UnifiedFromHyperbolic(HyperbolicSetB()).params),
                         MakeOptions("unified of hyperbolic B", {"max_theta", "min_theta"}));
}

}  // namespace
}  // namespace omnisim::optics::testing
