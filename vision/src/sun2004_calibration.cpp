#include "omnisim/vision/sun2004_calibration.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"
#include "omnisim/vision/calibration.h"

namespace omnisim::vision {

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The table's residual at the held-out distances.
CalibrationResidual Residual(const RangeCurve& curve, const std::vector<RangeSample>& checks) {
  CalibrationResidual r;
  double sum = 0.0;
  for (const RangeSample& c : checks) {
    const std::optional<double> d = curve.Distance(c.radius_px);
    if (!d) {
      ++r.missing;
      continue;
    }
    const double e = std::abs(*d - c.distance_m);
    sum += e;
    r.max_m = std::max(r.max_m, e);
    ++r.checks;
  }
  if (r.checks > 0) r.mean_m = sum / r.checks;
  return r;
}

// The mean radius per distance (distances in increasing order).
std::vector<RangeSample> Nodes(const std::map<double, std::vector<double>>& radii) {
  std::vector<RangeSample> nodes;
  for (const auto& [distance, r] : radii) {
    double sum = 0.0;
    for (double x : r) sum += x;
    nodes.push_back({sum / static_cast<double>(r.size()), distance});
  }
  return nodes;
}

}  // namespace

Sun2004Calibration CalibrateSun2004(const std::vector<CalibrationImage>& images, const optics::Camera& believed,
                                    double sensor_height, double sensor_yaw, double ball_radius,
                                    const ColourThresholds& colours, const PerceptionOptions& perception,
                                    const Sun2004CalibrationOptions& options) {
  Sun2004Calibration c;
  c.frames = static_cast<int>(images.size());
  if (images.empty()) throw std::invalid_argument("the calibration has no frames");
  // 1. The image circle from the images alone.
  std::vector<double> cx, cy, outer;
  for (const CalibrationImage& f : images) {
    const std::optional<CircleEstimate> e = EstimateImageCircle(f.image);
    if (!e) continue;
    cx.push_back(e->circle.cx);
    cy.push_back(e->circle.cy);
    outer.push_back(e->circle.outer_radius);
  }
  c.circle_frames = static_cast<int>(cx.size());
  if (cx.empty()) throw std::invalid_argument("the image circle was found in none of the calibration frames");
  c.circle.cx = Median(cx);
  c.circle.cy = Median(cy);
  c.circle.outer_radius = Median(outer);
  // 2. The paper's panorama over it, its rows one pixel of radius each (the paper's r0 + j,
  // j = 1..H) ending at the rim; the ranges of this perception are not used (only its blobs).
  const cv::Size size = images.front().image.size();
  c.circle.inner_radius = std::max(0.0, c.circle.outer_radius - PaperPanoramaSize(size).height);
  const CylindricalProjection projection =
      CylindricalProjection::FromCircle(c.circle, size, PaperPanoramaSize(size));
  const Sun2004Perception finder(projection, ColourLut(colours), RangeCurve::CameraModelAt(believed, sensor_height, 0.0),
                                 RangeCurve::CameraModelAt(believed, sensor_height, ball_radius), perception);
  // 3. The marker's blob in each frame: the image radius of its bottom, where a landmark's floor
  // contact is read (Sun2004Perception: the bottom row + 1 + bottom_offset_rows).
  std::map<double, std::vector<double>> fit, check;
  for (const CalibrationImage& f : images) {
    PerceptionDebug debug;
    finder.Process(f.image, 0.0, &debug);
    for (const Blob& b : debug.ball_blobs) {
      if (b.k() < perception.ball_min_k || b.area < perception.min_ball_area) continue;
      const double bearing = projection.ColumnAzimuth(std::fmod(b.centroid_x, projection.size().width)) + sensor_yaw;
      if (std::abs(core::WrapAngle(bearing - f.azimuth_rad)) > options.max_azimuth_error_deg * core::kDegToRad) continue;
      ++c.markers_found;
      (f.check ? check : fit)[f.distance_m].push_back(
          projection.RowRadius(b.bottom_row() + 1.0 + perception.bottom_offset_rows));
      break;
    }
  }
  c.floor_nodes = Nodes(fit);
  c.floor_checks = Nodes(check);
  if (c.floor_nodes.size() < 3) {
    throw std::invalid_argument("the marker was found at " + std::to_string(c.floor_nodes.size()) +
                                " of the fit distances; the table needs at least 3");
  }
  // 4. The paper's table.
  c.paper_floor = RangeCurve::Lagrange(c.floor_nodes);
  // 5. The refined variants' tables: the believed model at its mounting height with the image
  // scale the nodes fit, minimising the squared radius errors: sum(m r) / sum(m m) over the
  // nodes' measured radii r and the model's m.
  double mr = 0.0, mm = 0.0;
  for (const RangeSample& n : c.floor_nodes) {
    const std::optional<double> m = ModelRadius(believed, sensor_height, 0.0, n.distance_m);
    if (!m) continue;
    mr += *m * n.radius_px;
    mm += *m * *m;
  }
  if (!(mm > 0.0)) throw std::invalid_argument("the believed model images none of the calibration distances");
  c.refined_scale = mr / mm;
  c.refined_floor = RangeCurve::CameraModelAt(believed, sensor_height, 0.0).ScaledRadius(c.refined_scale);
  c.ball = RangeCurve::CameraModelAt(believed, sensor_height, ball_radius).ScaledRadius(c.refined_scale);
  // 6. Their residuals at the held-out distances.
  c.paper_residual = Residual(*c.paper_floor, c.floor_checks);
  c.refined_residual = Residual(*c.refined_floor, c.floor_checks);
  return c;
}

namespace {

Sun2004Perception WithTables(const Sun2004Calibration& c, cv::Size image, const ColourThresholds& colours,
                             const PerceptionOptions& options, const RangeCurve& floor, const RangeCurve& ball) {
  return Sun2004Perception(CylindricalProjection::FromCircle(c.circle, image, PaperPanoramaSize(image)),
                           ColourLut(colours), floor, ball, options);
}

}  // namespace

Sun2004Perception PaperPerception(const Sun2004Calibration& c, cv::Size image, const ColourThresholds& colours,
                                  const PerceptionOptions& options) {
  return WithTables(c, image, colours, options, *c.paper_floor, *c.ball);
}

Sun2004Perception RefinedPerception(const Sun2004Calibration& c, cv::Size image, const ColourThresholds& colours,
                                    const PerceptionOptions& options) {
  return WithTables(c, image, colours, options, *c.refined_floor, *c.ball);
}

}  // namespace omnisim::vision
