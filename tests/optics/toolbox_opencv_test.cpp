// The toolbox models against the toolboxes' own code: UnifiedCamera against
// cv::omnidir::projectPoints, KannalaBrandtCamera against cv::fisheye::projectPoints, and the
// exact unified form of the hyperbolic mirror against cv::omnidir too.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "camera_params.h"
#include "omnisim/optics/conversion.h"

namespace omnisim::optics::testing {
namespace {

struct Sample {
  std::vector<cv::Vec3d> points;
  std::vector<Vec2> ours;
};

// Points the model sees, 0.1 m to 30 m; only those in front (z > 0) when front_only
// (cv::fisheye takes theta from x / z and y / z).
template <class Model>
Sample VisiblePoints(const Model& camera, int count, bool front_only, std::uint32_t seed) {
  Sample s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> log_distance(std::log(0.1), std::log(30.0));
  for (int tries = 0; static_cast<int>(s.points.size()) < count && tries < 100 * count; ++tries) {
    const Vec3 p = std::exp(log_distance(rng)) * Vec3(n(rng), n(rng), n(rng)).normalized();
    if (front_only && !(p.z() > 1e-3)) continue;
    const auto px = camera.Project(p);
    if (!px) continue;
    s.points.emplace_back(p.x(), p.y(), p.z());
    s.ours.push_back(*px);
  }
  return s;
}

double MaxDifference(const std::vector<cv::Vec2d>& theirs, const std::vector<Vec2>& ours) {
  double max_diff = 0.0;
  for (size_t i = 0; i < ours.size(); ++i) {
    max_diff = std::max(max_diff, std::hypot(theirs[i][0] - ours[i].x(), theirs[i][1] - ours[i].y()));
  }
  return max_diff;
}

void ExpectMatchesOmnidir(const char* name, const UnifiedCamera::Params& p) {
  SCOPED_TRACE(name);
  const UnifiedCamera camera(p);
  const Sample s = VisiblePoints(camera, 5000, false, 3u);
  ASSERT_EQ(s.points.size(), 5000u);
  const cv::Matx33d K(p.pinhole.fx, p.skew, p.pinhole.cx, 0.0, p.pinhole.fy, p.pinhole.cy, 0.0, 0.0, 1.0);
  const cv::Vec4d D(p.k1, p.k2, p.p1, p.p2);
  std::vector<cv::Vec2d> theirs;
  cv::omnidir::projectPoints(s.points, theirs, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, p.xi, D);
  ASSERT_EQ(theirs.size(), s.ours.size());
  const double max_diff = MaxDifference(theirs, s.ours);
  std::printf("[ measure ] %s: max |ours - cv::omnidir::projectPoints| = %.3e px over %zu points\n", name, max_diff,
              s.ours.size());
  EXPECT_LT(max_diff, 1e-9);
}

TEST(UnifiedCamera, MatchesOpenCvOmnidirProjectPoints) {
  ExpectMatchesOmnidir("unified A", UnifiedSetA());
  ExpectMatchesOmnidir("unified B (fy < 0, skew, xi > 1)", UnifiedSetB());
  ExpectMatchesOmnidir("unified C (xi = 0)", UnifiedSetC());
  ExpectMatchesOmnidir("unified of hyperbolic B", UnifiedFromHyperbolic(HyperbolicSetB()).params);
}

void ExpectMatchesFisheye(const char* name, const KannalaBrandtCamera::Params& p) {
  SCOPED_TRACE(name);
  const KannalaBrandtCamera camera(p);
  const Sample s = VisiblePoints(camera, 5000, true, 5u);
  ASSERT_GT(s.points.size(), 1000u);
  const cv::Matx33d K(p.pinhole.fx, 0.0, p.pinhole.cx, 0.0, p.pinhole.fy, p.pinhole.cy, 0.0, 0.0, 1.0);
  const cv::Vec4d D(p.k1, p.k2, p.k3, p.k4);
  std::vector<cv::Vec2d> theirs;
  cv::fisheye::projectPoints(s.points, theirs, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
  ASSERT_EQ(theirs.size(), s.ours.size());
  const double max_diff = MaxDifference(theirs, s.ours);
  std::printf("[ measure ] %s: max |ours - cv::fisheye::projectPoints| = %.3e px over %zu points (z > 0)\n", name,
              max_diff, s.ours.size());
  EXPECT_LT(max_diff, 1e-9);
}

TEST(KannalaBrandtCamera, MatchesOpenCvFisheyeProjectPoints) {
  ExpectMatchesFisheye("kannala_brandt A", KannalaBrandtSetA());
  ExpectMatchesFisheye("kannala_brandt B", KannalaBrandtSetB());
  ExpectMatchesFisheye("kannala_brandt C", KannalaBrandtSetC());
}

}  // namespace
}  // namespace omnisim::optics::testing
