// Thin paint far away: a 50 mm line 5 m (8 m) from the default hyperbolic camera is 0.2 px
// (0.1 px) wide in its image. Against an independent reference, the line's exact coverage of
// every pixel (the pixel's area seen through the camera model, optics::Camera::Unproject, 16 x 16
// rays onto the floor), the rendered line must be continuous (every 0.04 rad of azimuth of it,
// 5 to 6 px, carries its share of light) and carry the light its coverage says overall; the line's light is the image
// minus the image of the carpet alone, in linear light, over the paint's contrast. Rasterised as a thin box
// (RenderOptions::paint_filter = false), the line breaks into dashes.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

constexpr double kHalfLength = 3.0, kHalfWidth = 0.025, kTop = 0.002;
constexpr double kMountHeight = 0.7082;  // cameras/default_hyperbolic.yaml on the MSL robots' mast

// Where a ray from the camera (sensor frame = world frame shifted up by the mount) meets the
// plane z = kTop, or nothing.
std::optional<Vec2> FloorHit(const optics::Camera& camera, const Vec2& px) {
  const auto ray = camera.Unproject(px);
  if (!ray || ray->direction.z() >= -1e-9) return std::nullopt;
  const Vec3 o = ray->origin + Vec3(0, 0, kMountHeight);
  const double t = (kTop - o.z()) / ray->direction.z();
  return Vec2(o.x() + t * ray->direction.x(), o.y() + t * ray->direction.y());
}

bool OnLine(const Vec2& p, double line_y) {
  return std::abs(p.x()) <= kHalfLength + kHalfWidth && std::abs(p.y() - line_y) <= kHalfWidth;
}

struct LineStats {
  double total_ratio = 0.0;   // rendered / reference light of the line, |x| <= 2.5 m
  double worst_bin = 1e9;     // the least of the bins' ratios (0.04 rad of azimuth each)
  double best_bin = 0.0;      // the most
  double reference_px = 0.0;  // the reference's coverage summed: the line's area in pixels
};

LineStats MeasureFarLine(double line_y, bool paint_filter) {
  const optics::Camera camera = CameraFromFile("default_hyperbolic.yaml");
  // The MSL world's carpet and white paint; the green channel is measured.
  const Eigen::Vector3f carpet(0.10f, 0.42f, 0.12f), paint(1.0f, 1.0f, 1.0f);
  scene::Scene s;
  s.world.primitives.push_back(Box("carpet", Vec3(0, 0, -0.005), Vec3(20, 20, 0.01), carpet));
  scene::Primitive line = Box("field_line", Vec3(0, line_y, 0.5 * kTop),
                              Vec3(2 * (kHalfLength + kHalfWidth), 2 * kHalfWidth, kTop), paint);
  line.paint = true;
  s.world.primitives.push_back(line);
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  world_T_sensor.translation() = Vec3(0, 0, kMountHeight);
  s.cameras.push_back(StaticCamera(camera, world_T_sensor));
  RenderOptions options;
  options.paint_filter = paint_filter;
  RenderOutputs out, bare;
  Renderer(s, options).Render(0, {}, &out);
  s.world.primitives.pop_back();  // the carpet alone: the line's light is the difference
  Renderer(s, options).Render(0, {}, &bare);

  // Both surfaces are lit by the default light: ambient 0.35, 0.65 along (0.3, 0.2, -1).
  const double lit = 0.35 + 0.65 / std::sqrt(1.13);
  const double carpet_g = carpet.y() * lit, paint_g = paint.y() * lit;
  // Bins of 0.04 rad of azimuth (5 to 6 px along the line at 640 x 480) over |x| <= 2.5 m.
  constexpr double kBinAzimuth = 0.04;
  const double max_azimuth = std::atan2(2.5, line_y);
  const int kBins = static_cast<int>(2.0 * max_azimuth / kBinAzimuth);
  constexpr int kRays = 16;
  std::vector<double> rendered(static_cast<std::size_t>(kBins), 0.0), reference(static_cast<std::size_t>(kBins), 0.0);
  LineStats stats;
  for (int v = 0; v < out.colour.rows; ++v) {
    for (int u = 0; u < out.colour.cols; ++u) {
      const auto centre = FloorHit(camera, Vec2(u, v));
      // Pixels up to about 3 px from the line (a pixel spans 0.004 rad of elevation here,
      // 0.004 line_y^2 / 0.7 m of floor), which holds the light the filters spread.
      if (!centre || std::abs(centre->y() - line_y) > 0.02 * line_y * line_y) continue;
      int inside = 0;
      for (int j = 0; j < kRays; ++j) {
        for (int i = 0; i < kRays; ++i) {
          const Vec2 offset((i + 0.5) / kRays - 0.5, (j + 0.5) / kRays - 0.5);
          const auto hit = FloorHit(camera, Vec2(u, v) + offset);
          inside += hit && OnLine(*hit, line_y);
        }
      }
      const double coverage = double(inside) / (kRays * kRays);
      const double g = SrgbToLinear(out.colour.at<cv::Vec3b>(v, u)[1]);
      const double g0 = SrgbToLinear(bare.colour.at<cv::Vec3b>(v, u)[1]);
      const double excess = (g - g0) / (paint_g - carpet_g);
      const double azimuth = std::atan2(centre->x(), centre->y()) + max_azimuth;
      if (azimuth < 0.0 || azimuth >= kBins * kBinAzimuth) continue;
      const int bin = static_cast<int>(azimuth / kBinAzimuth);
      rendered[static_cast<std::size_t>(bin)] += excess;
      reference[static_cast<std::size_t>(bin)] += coverage;
    }
  }
  double r_sum = 0.0, ref_sum = 0.0;
  for (int b = 0; b < kBins; ++b) {
    r_sum += rendered[static_cast<std::size_t>(b)];
    ref_sum += reference[static_cast<std::size_t>(b)];
    const double ratio = rendered[static_cast<std::size_t>(b)] / reference[static_cast<std::size_t>(b)];
    stats.worst_bin = std::min(stats.worst_bin, ratio);
    stats.best_bin = std::max(stats.best_bin, ratio);
  }
  stats.total_ratio = r_sum / ref_sum;
  stats.reference_px = ref_sum;
  return stats;
}

TEST(RenderPaint, FarThinLinesAreContinuousAndCarryTheirCoverageOfThePixels) {
  for (const double line_y : {5.0, 8.0}) {
    SCOPED_TRACE(line_y);
    const LineStats filtered = MeasureFarLine(line_y, true);
    const LineStats raw = MeasureFarLine(line_y, false);
    // The line is thin: its 5 m cover some tens of pixels' area at 640 x 480 (0.2 px wide at 5 m).
    EXPECT_GT(filtered.reference_px, 5.0);
    EXPECT_LT(filtered.reference_px, 100.0);
    EXPECT_NEAR(filtered.total_ratio, 1.0, 0.15);
    EXPECT_GT(filtered.worst_bin, 0.6) << "best bin " << filtered.best_bin;
    EXPECT_LT(filtered.best_bin, 1.4) << "worst bin " << filtered.worst_bin;
    // Rasterised unfiltered, the same line has gaps (bins with almost no light) or is far too
    // bright: the fault this test pins.
    EXPECT_TRUE(raw.worst_bin < 0.3 || raw.best_bin > 2.0)
        << "raw bins " << raw.worst_bin << " to " << raw.best_bin << ", total " << raw.total_ratio;
    std::printf("line at y = %.0f m: filtered total %.3f, bins %.2f to %.2f; unfiltered total %.3f, "
                "bins %.2f to %.2f; %.1f px of line\n",
                line_y, filtered.total_ratio, filtered.worst_bin, filtered.best_bin, raw.total_ratio,
                raw.worst_bin, raw.best_bin, filtered.reference_px);
  }
}

}  // namespace
}  // namespace omnisim::render
