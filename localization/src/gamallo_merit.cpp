#include "omnisim/localization/gamallo_merit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omnisim::localization {

std::optional<core::ParamError> MeritOptions::Validate() const {
  if (!(threshold_px > 0.0) || !std::isfinite(threshold_px)) {
    return core::ParamError{"threshold_px", "must be a finite number > 0 (pixels)"};
  }
  return std::nullopt;
}

bool MeritBetter(const std::optional<double>& a, const std::optional<double>& b) {
  if (!a) return false;
  if (!b) return true;
  return *a < *b;
}

MeritTerms EvaluateMerit(const std::vector<Vec2>& projected, const std::vector<Vec2>& detected,
                         const MeritOptions& options) {
  MeritTerms terms;
  terms.detections = static_cast<int>(detected.size());
  for (const Vec2& d : detected) {
    double nearest = options.threshold_px;
    for (const Vec2& p : projected) nearest = std::min(nearest, (p - d).norm());
    if (nearest < options.threshold_px) {
      terms.eps += nearest;
      ++terms.matched;
    } else {
      terms.eps += options.threshold_px;
    }
  }
  return terms;
}

MeritEvaluator::MeritEvaluator(const BeaconMap& map, const CeilingCameraSetup& setup,
                               const FreeSpace& area, MeritOptions options)
    : map_(map), projector_(setup), options_(options) {
  if (const auto error = map_.Validate()) throw std::invalid_argument("BeaconMap: " + error->Message());
  if (const auto error = area.Validate()) throw std::invalid_argument("FreeSpace: " + error->Message());
  if (const auto error = options_.Validate()) {
    throw std::invalid_argument("MeritOptions: " + error->Message());
  }
  const double h = projector_.lens_height();
  const double reach_per_metre = std::tan(setup.max_zenith);
  std::vector<double> reach(map_.beacons.size(), -1.0);  // m of horizontal reach; < 0: never
  for (std::size_t i = 0; i < map_.beacons.size(); ++i) {
    const Vec3& p = map_.beacons[i].world_p;
    const double dz = p.z() - h;
    if (!(dz > 0.0)) continue;  // at or below the lens: never imaged
    bx_.push_back(static_cast<float>(p.x()));
    by_.push_back(static_cast<float>(p.y()));
    inv_dz_.push_back(static_cast<float>(1.0 / dz));
    inv_dz2_.push_back(static_cast<float>(1.0 / (dz * dz)));
    map_index_.push_back(static_cast<int>(i));
    reach[i] = dz * reach_per_metre;
  }
  // Cells over the free space's rectangle plus a metre (the lens may sit off the robot's centre).
  cell_origin_ = area.min - Vec2(1.0, 1.0);
  // Counted in double and bounded before the conversion to int (a floor at 1e300 m would
  // overflow it: undefined behaviour); a free space too large for 2^20 cells of 1 m gets
  // coarser cells (each still lists every beacon it may see).
  constexpr double kMaxCells = 1 << 20;
  double cells_x = std::ceil((area.max.x() - area.min.x() + 2.0) / cell_size_);
  double cells_y = std::ceil((area.max.y() - area.min.y() + 2.0) / cell_size_);
  if (!(cells_x * cells_y <= kMaxCells)) {
    if (!(std::isfinite(cells_x) && std::isfinite(cells_y))) {
      throw std::invalid_argument("FreeSpace: its rectangle is too large for the merit's grid");
    }
    cell_size_ *= std::ceil(std::sqrt(cells_x * cells_y / kMaxCells));
    cells_x = std::ceil((area.max.x() - area.min.x() + 2.0) / cell_size_);
    cells_y = std::ceil((area.max.y() - area.min.y() + 2.0) / cell_size_);
  }
  cells_x_ = static_cast<int>(cells_x);
  cells_y_ = static_cast<int>(cells_y);
  cells_.resize(static_cast<std::size_t>(cells_x_) * cells_y_);
  for (int cy = 0; cy < cells_y_; ++cy) {
    for (int cx = 0; cx < cells_x_; ++cx) {
      const Vec2 lo = cell_origin_ + cell_size_ * Vec2(cx, cy);
      const Vec2 hi = lo + Vec2(cell_size_, cell_size_);
      std::vector<int>& list = cells_[static_cast<std::size_t>(cy) * cells_x_ + cx];
      for (std::size_t k = 0; k < map_index_.size(); ++k) {
        const Vec3& p = map_.beacons[map_index_[k]].world_p;
        const double qx = std::clamp(p.x(), lo.x(), hi.x()), qy = std::clamp(p.y(), lo.y(), hi.y());
        // Nearest point of the cell to the beacon; 1 cm of slack for the float arithmetic.
        if (std::hypot(p.x() - qx, p.y() - qy) <= reach[map_index_[k]] + 0.01) {
          list.push_back(static_cast<int>(k));
        }
      }
    }
  }
  for (std::size_t k = 0; k < map_index_.size(); ++k) all_beacons_.push_back(static_cast<int>(k));
  for (auto* v : {&pu_, &pv_, &dx_, &dy_, &ku_, &kv_}) v->resize(bx_.size());
}

void MeritEvaluator::SetDetections(const std::vector<Vec2>& detected) {
  count_ = static_cast<int>(detected.size());
  // Padded to a multiple of 8 with points far outside any image, so that the matching loop
  // runs in whole vectors; only the first count_ are detections.
  const std::size_t padded = (detected.size() + 7) / 8 * 8;
  detected_u_.assign(padded, 1e7f);
  detected_v_.assign(padded, 1e7f);
  for (std::size_t j = 0; j < detected.size(); ++j) {
    detected_u_[j] = static_cast<float>(detected[j].x());
    detected_v_[j] = static_cast<float>(detected[j].y());
  }
  best_.resize(padded);
}

const std::vector<int>& MeritEvaluator::CellBeacons(double x, double y) const {
  // Range-checked in double before the conversion: a lens pose far off the grid (or not finite)
  // would overflow an int.
  const double fx = std::floor((x - cell_origin_.x()) / cell_size_);
  const double fy = std::floor((y - cell_origin_.y()) / cell_size_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < cells_x_ && fy < cells_y_)) return all_beacons_;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  return cells_[static_cast<std::size_t>(cy) * cells_x_ + cx];
}

int MeritEvaluator::PrepareLens(double sx, double sy, int* beacon_index) const {
  const float fx = static_cast<float>(sx), fy = static_cast<float>(sy);
  const float max_tau = static_cast<float>(projector_.max_tau());
  const float scale = static_cast<float>(projector_.tau_scale());
  const float* gu = projector_.table_u().data();
  const float* gv = projector_.table_v().data();
  int n = 0;
  for (int k : CellBeacons(sx, sy)) {
    const float dx = bx_[k] - fx, dy = by_[k] - fy;
    const float tau = (dx * dx + dy * dy) * inv_dz2_[k];
    if (!(tau <= max_tau)) continue;
    const float t = tau * scale;
    const int i = static_cast<int>(t);
    const float f = t - static_cast<float>(i);
    dx_[n] = dx;
    dy_[n] = dy;
    ku_[n] = (gu[i] + f * (gu[i + 1] - gu[i])) * inv_dz_[k];
    kv_[n] = (gv[i] + f * (gv[i + 1] - gv[i])) * inv_dz_[k];
    if (beacon_index) beacon_index[n] = k;
    ++n;
  }
  return n;
}

void MeritEvaluator::ProjectPrepared(int n, double cos_yaw, double sin_yaw) const {
  const float c = static_cast<float>(cos_yaw), s = static_cast<float>(sin_yaw);
  const float cu = static_cast<float>(projector_.centre().x());
  const float cv = static_cast<float>(projector_.centre().y());
  for (int i = 0; i < n; ++i) {
    // The world offset turned into the sensor's axes, scaled by the lens's radial table.
    pu_[i] = cu + ku_[i] * (c * dx_[i] + s * dy_[i]);
    pv_[i] = cv + kv_[i] * (-s * dx_[i] + c * dy_[i]);
  }
}

void MeritEvaluator::NearestPrepared(int n, float cap2) const {
  const int count = static_cast<int>(detected_u_.size());  // padded
  float* best = best_.data();
  const float* du = detected_u_.data();
  const float* dv = detected_v_.data();
  for (int j = 0; j < count; ++j) best[j] = cap2;
  // Projected beacon outside, detections inside: an element-wise minimum the compiler vectorizes.
  for (int i = 0; i < n; ++i) {
    const float pu = pu_[i], pv = pv_[i];
    for (int j = 0; j < count; ++j) {
      const float a = du[j] - pu, b = dv[j] - pv;
      const float d2 = a * a + b * b;
      best[j] = d2 < best[j] ? d2 : best[j];
    }
  }
}

MeritTerms MeritEvaluator::TermsFromNearest() const {
  MeritTerms terms;
  terms.detections = detection_count();
  const double threshold = options_.threshold_px;
  const float t2 = static_cast<float>(threshold * threshold);
  for (int j = 0; j < terms.detections; ++j) {
    // Capped at the threshold: a distance equal to it is no match (Algorithm 2's strict '<').
    if (best_[j] < t2) {
      terms.eps += static_cast<double>(std::sqrt(best_[j]));
      ++terms.matched;
    } else {
      terms.eps += threshold;
    }
  }
  return terms;
}

int MeritEvaluator::NearestDistances(const Pose2& world_T_robot, double cap_px, double* out) const {
  const Pose2 sensor = projector_.setup().WorldTSensor(world_T_robot);
  const int n = PrepareLens(sensor.x, sensor.y, nullptr);
  ProjectPrepared(n, std::cos(sensor.yaw), std::sin(sensor.yaw));
  NearestPrepared(n, static_cast<float>(cap_px * cap_px));
  for (int j = 0; j < detection_count(); ++j) out[j] = std::sqrt(static_cast<double>(best_[j]));
  return n;
}

MeritTerms MeritEvaluator::Evaluate(const Pose2& world_T_robot) const {
  const Pose2 sensor = projector_.setup().WorldTSensor(world_T_robot);
  const int n = PrepareLens(sensor.x, sensor.y, nullptr);
  ProjectPrepared(n, std::cos(sensor.yaw), std::sin(sensor.yaw));
  const double t = options_.threshold_px;
  NearestPrepared(n, static_cast<float>(t * t));
  return TermsFromNearest();
}

void MeritEvaluator::EvaluateHeadings(const Vec2& world_p_robot, const double* yaws, int count,
                                      MeritTerms* out) const {
  std::vector<double> c(count), s(count);
  for (int k = 0; k < count; ++k) {
    c[k] = std::cos(yaws[k]);
    s[k] = std::sin(yaws[k]);
  }
  EvaluateHeadings(world_p_robot, c.data(), s.data(), count, out);
}

void MeritEvaluator::EvaluateHeadings(const Vec2& world_p_robot, const double* cos_yaw,
                                      const double* sin_yaw, int count, MeritTerms* out) const {
  const CeilingCameraSetup& setup = projector_.setup();
  if (setup.robot_T_sensor.translation().head<2>().norm() > 1e-12) {
    // The lens moves with the heading: no shared pass.
    for (int k = 0; k < count; ++k) {
      out[k] = Evaluate({world_p_robot.x(), world_p_robot.y(), std::atan2(sin_yaw[k], cos_yaw[k])});
    }
    return;
  }
  // The sensor's heading is the robot's plus the mount's yaw: turn each (cos, sin) by it.
  const Pose2 sensor0 = setup.WorldTSensor({world_p_robot.x(), world_p_robot.y(), 0.0});
  const double c0 = std::cos(sensor0.yaw), s0 = std::sin(sensor0.yaw);
  const int n = PrepareLens(sensor0.x, sensor0.y, nullptr);
  const double t = options_.threshold_px;
  for (int k = 0; k < count; ++k) {
    ProjectPrepared(n, c0 * cos_yaw[k] - s0 * sin_yaw[k], s0 * cos_yaw[k] + c0 * sin_yaw[k]);
    NearestPrepared(n, static_cast<float>(t * t));
    out[k] = TermsFromNearest();
  }
}

std::vector<std::pair<int, int>> MeritEvaluator::Matches(const Pose2& world_T_robot) const {
  std::vector<int> index(bx_.size());
  const Pose2 sensor = projector_.setup().WorldTSensor(world_T_robot);
  const int n = PrepareLens(sensor.x, sensor.y, index.data());
  ProjectPrepared(n, std::cos(sensor.yaw), std::sin(sensor.yaw));
  std::vector<std::pair<int, int>> matches;
  const float t2 = static_cast<float>(options_.threshold_px * options_.threshold_px);
  for (int j = 0; j < detection_count(); ++j) {
    float best = t2;
    int which = -1;
    for (int i = 0; i < n; ++i) {
      const float a = detected_u_[j] - pu_[i], b = detected_v_[j] - pv_[i];
      const float d2 = a * a + b * b;
      if (d2 < best) {
        best = d2;
        which = i;
      }
    }
    if (which >= 0) matches.emplace_back(j, map_index_[index[which]]);
  }
  return matches;
}

}  // namespace omnisim::localization
