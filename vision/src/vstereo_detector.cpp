#include "omnisim/vision/vstereo_detector.h"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "ball_share.h"
#include "camera_util.h"
#include "srgb.h"
#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"

namespace omnisim::vision {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

double Azimuth(const Vec3& d) { return std::atan2(d.y(), d.x()); }
double Elevation(const Vec3& d) { return std::atan2(d.z(), std::hypot(d.x(), d.y())); }

// 8-bit sRGB value -> linear light (0..1).
const std::array<float, 256>& SrgbToLinear() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) {
      const double c = v / 255.0;
      t[static_cast<std::size_t>(v)] = static_cast<float>(internal::SrgbToLinearValue(c));
    }
    return t;
  }();
  return table;
}

Eigen::Vector3f Linear(const cv::Vec3b& bgr) {
  const auto& t = SrgbToLinear();
  return {t[bgr[0]], t[bgr[1]], t[bgr[2]]};
}

// The angle between the rays at px - step / 2 and px + step / 2, and their difference vector;
// nothing when either has no ray.
std::optional<Vec3> RayDifference(const optics::Camera& camera, const Vec2& px, const Vec2& step) {
  const auto a = camera.Unproject(px - 0.5 * step), b = camera.Unproject(px + 0.5 * step);
  if (a && b) return b->direction - a->direction;
  const auto c = camera.Unproject(px);
  if (c && b) return 2.0 * (b->direction - c->direction);
  if (c && a) return 2.0 * (c->direction - a->direction);
  return std::nullopt;
}

// Angular pitch (rad per px) of the image at px along the unit image direction `along`.
double PitchAlong(const optics::Camera& camera, const Vec2& px, const Vec2& along) {
  const auto d = RayDifference(camera, px, along);
  return d ? d->norm() : 0.0;
}

// The classes `which` of `colours` alone, each box changed by `edit` (see the options).
template <typename Edit>
ColourThresholds EditedClasses(const ColourThresholds& colours, const std::vector<ColourClass>& which, Edit edit) {
  ColourThresholds out;
  out.description = colours.description;
  for (ColourClass c : which) {
    const HlsBox* box = colours.Find(c);
    if (!box) continue;
    HlsBox edited = *box;
    edit(&edited);
    out.classes.emplace_back(c, edited);
  }
  return out;
}

// The post classes widened towards grey; the obstacle classes darkened (a body in shade).
ColourThresholds WidenedPostClasses(const ColourThresholds& colours, const VStereoDetectorOptions& o) {
  return EditedClasses(colours, o.post_classes, [&o](HlsBox* box) {
    box->saturation_min *= o.post_saturation_scale;
    box->lightness_min = std::max(0.0, box->lightness_min - o.post_lightness_margin);
    box->lightness_max = std::min(1.0, box->lightness_max + o.post_lightness_margin);
  });
}
ColourThresholds DarkenedObstacleClasses(const ColourThresholds& colours, const VStereoDetectorOptions& o) {
  return EditedClasses(colours, o.obstacle_classes, [&o](HlsBox* box) {
    box->lightness_min = std::min(box->lightness_min, o.obstacle_lightness_min);
  });
}

// Visits the pixels whose rays lie within ring_angle of `axis`, from a box round its image that
// holds them (a pixel spans at least pitch / 1.25 along u or v): visit(v, u, ray, angle, sector),
// the sector one of `sectors` equal ones about the axis in the tangent basis (e1, e2). False
// (the cone cannot be measured) when the box leaves the image or a pixel without a ray lies
// within ring_angle (the rim or the blind centre is near: the cone is cut).
template <typename Visit>
bool VisitCone(const optics::Camera& camera, const cv::Mat& rays, const cv::Mat& valid, const cv::Size& size,
               const Vec3& axis, const Vec3& e1, const Vec3& e2, double ring_angle, double pitch, int sectors,
               Visit visit) {
  const auto centre = camera.Project(axis);
  if (!centre) return false;
  const int half = static_cast<int>(std::ceil(1.25 * ring_angle / pitch)) + 1;
  const int u0 = static_cast<int>(std::lround(centre->x())) - half, v0 = static_cast<int>(std::lround(centre->y())) - half;
  if (u0 < 0 || v0 < 0 || u0 + 2 * half >= size.width || v0 + 2 * half >= size.height) return false;
  for (int v = v0; v <= v0 + 2 * half; ++v) {
    for (int u = u0; u <= u0 + 2 * half; ++u) {
      const cv::Vec3f& r = rays.at<cv::Vec3f>(v, u);
      const Vec3 d(r[0], r[1], r[2]);
      const double angle = std::acos(std::clamp(d.dot(axis), -1.0, 1.0));
      if (!valid.at<std::uint8_t>(v, u)) {
        if (d.isZero() || angle < ring_angle) return false;
        continue;
      }
      if (angle >= ring_angle) continue;
      const double theta = std::atan2(d.dot(e2), d.dot(e1)) + core::kPi;
      visit(v, u, d, angle, std::min(sectors - 1, static_cast<int>(theta / core::kTwoPi * sectors)));
    }
  }
  return true;
}

// The centre of a class's HLS box (the hue arc's middle) in linear light, (b, g, r).
Vec3 LearnedLinearColour(const HlsBox& box) {
  double width = std::fmod(box.hue_max_deg - box.hue_min_deg, 360.0);
  if (width < 0.0) width += 360.0;
  if (box.any_hue()) width = 360.0;
  double hue = std::fmod(box.hue_min_deg + 0.5 * width, 360.0);
  const cv::Mat hls(1, 1, CV_32FC3,
                    cv::Scalar(hue, 0.5 * (box.lightness_min + box.lightness_max),
                               0.5 * (box.saturation_min + box.saturation_max)));
  cv::Mat bgr;
  cv::cvtColor(hls, bgr, cv::COLOR_HLS2BGR);
  const cv::Vec3f c = bgr.at<cv::Vec3f>(0, 0);
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    const double v = std::clamp(static_cast<double>(c[k]), 0.0, 1.0);
    out[k] = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  }
  return out;
}

}  // namespace

std::optional<core::ParamError> BallMomentOptions::Validate() const {
  using core::ParamError;
  if (iterations < 1 || iterations > 10) return ParamError{"iterations", "must be in [1, 10]"};
  if (!(core_px >= 0.0)) return ParamError{"core_px", "must be >= 0"};
  if (!(band_px > 0.0)) return ParamError{"band_px", "must be positive"};
  if (!(ring_px > 0.0)) return ParamError{"ring_px", "must be positive"};
  if (min_sector_pixels < 1) return ParamError{"min_sector_pixels", "must be >= 1"};
  if (sectors < 8 || sectors > 64) return ParamError{"sectors", "must be in [8, 64]"};
  if (min_sectors < 4 || min_sectors > sectors) return ParamError{"min_sectors", "must be in [4, sectors]"};
  if (!(outlier_px > 0.0)) return ParamError{"outlier_px", "must be positive"};
  if (!(max_step_px > 0.0)) return ParamError{"max_step_px", "must be positive"};
  return std::nullopt;
}

std::optional<core::ParamError> BallModelOptions::Validate() const {
  using core::ParamError;
  if (!(max_radius_px > 0.0)) return ParamError{"max_radius_px", "must be positive"};
  if (!(blur_px >= 0.0 && blur_px <= 10.0)) return ParamError{"blur_px", "must lie in [0, 10]"};
  if (subsamples < 1 || subsamples > 8) return ParamError{"subsamples", "must be in [1, 8]"};
  if (!(window_px > 0.0)) return ParamError{"window_px", "must be positive"};
  if (!(ring_px > 0.0)) return ParamError{"ring_px", "must be positive"};
  if (sectors < 4 || sectors > 64) return ParamError{"sectors", "must be in [4, 64]"};
  if (min_sector_pixels < 1) return ParamError{"min_sector_pixels", "must be >= 1"};
  if (!(huber > 0.0)) return ParamError{"huber", "must be positive"};
  if (iterations < 1 || iterations > 50) return ParamError{"iterations", "must be in [1, 50]"};
  if (!(max_step_px > 0.0)) return ParamError{"max_step_px", "must be positive"};
  if (!(dark_fraction >= 0.0 && dark_fraction < 1.0)) return ParamError{"dark_fraction", "must lie in [0, 1)"};
  if (!(seed_saturation_scale > 0.0 && seed_saturation_scale <= 1.0)) {
    return ParamError{"seed_saturation_scale", "must lie in (0, 1]"};
  }
  if (seed_min_pixels < 1) return ParamError{"seed_min_pixels", "must be >= 1"};
  if (!(seed_min_radius_px > 0.0)) return ParamError{"seed_min_radius_px", "must be positive"};
  if (!(seed_min_peak >= 0.0 && seed_min_peak <= 1.0)) return ParamError{"seed_min_peak", "must lie in [0, 1]"};
  if (!(seed_min_explained >= 0.0 && seed_min_explained <= 1.0)) {
    return ParamError{"seed_min_explained", "must lie in [0, 1]"};
  }
  return std::nullopt;
}

const char* VisibilityName(Visibility v) {
  switch (v) {
    case Visibility::kSeen: return "seen";
    case Visibility::kNotFound: return "not_found";
    case Visibility::kCutByRim: return "cut_by_rim";
    case Visibility::kCutByBlindCentre: return "cut_by_blind_centre";
    case Visibility::kBlockedSector: return "blocked_sector";
  }
  return "unknown";
}

std::vector<ColourClass> VStereoDetectorOptions::FieldPostClasses() {
  std::vector<ColourClass> classes;
  for (ColourClass c : {ColourClass::kPostRed, ColourClass::kPostGreen, ColourClass::kGoalBlue,
                        ColourClass::kGoalYellow}) {
    classes.push_back(c);
  }
  return classes;
}

BallDetectorOptions VStereoDetectorOptions::SmallBallOptions() {
  BallDetectorOptions o;
  o.seed_step_px = 2;
  o.min_pixels = 6;
  o.min_thickness_px = 2;
  o.min_radius_px = 1.2;
  o.max_radius_px = 60.0;
  o.min_boundary_points = 6;
  o.min_contrast = 25.0;
  o.min_arc_fraction = 0.5;
  o.profile_half_width_px = 2.0;
  // The whole profile's integral: the windowed edge (the default since 2026-12-23, measured on
  // the RFC Stuttgart front camera's balls of 6 px and more) is not measured on these balls of
  // 2 to 12 px, whose moments refine the circle anyway (BallMomentOptions).
  o.edge_window_px = 0.0;
  o.max_rms_px = 0.8;
  o.inlier_px = 0.8;
  o.max_outside_share = 0.2;
  return o;
}

std::optional<core::ParamError> VStereoDetectorOptions::Validate() const {
  using core::ParamError;
  if (post_classes.empty()) return ParamError{"post_classes", "must name at least one class"};
  for (std::size_t k = 0; k < post_classes.size(); ++k) {
    if (post_classes[k] == ColourClass::kNone || post_classes[k] == ColourClass::kBall) {
      return ParamError{"post_classes", "a post class is a real class other than the ball"};
    }
    for (std::size_t m = 0; m < k; ++m) {
      if (post_classes[m] == post_classes[k]) return ParamError{"post_classes", "a class is listed twice"};
    }
  }
  if (!(post_min_elevation_deg >= -90.0 && post_min_elevation_deg < 90.0)) {
    return ParamError{"post_min_elevation_deg", "must lie in [-90, 90)"};
  }
  if (min_post_pixels < 1) return ParamError{"min_post_pixels", "must be at least 1"};
  if (!(post_saturation_scale > 0.0 && post_saturation_scale <= 1.0)) {
    return ParamError{"post_saturation_scale", "must lie in (0, 1]"};
  }
  if (!(post_lightness_margin >= 0.0 && post_lightness_margin <= 1.0)) {
    return ParamError{"post_lightness_margin", "must lie in [0, 1]"};
  }
  if (!(edge_sigma_px > 0.0)) return ParamError{"edge_sigma_px", "must be positive"};
  if (!(min_sigma_px > 0.0)) return ParamError{"min_sigma_px", "must be positive"};
  if (!(sector_margin_deg >= 0.0)) return ParamError{"sector_margin_deg", "must be >= 0"};
  for (const AzimuthSector& s : blocked_sectors) {
    if (!std::isfinite(s.from_rad) || !std::isfinite(s.to_rad)) {
      return ParamError{"blocked_sectors", "azimuths must be finite"};
    }
  }
  for (std::size_t k = 0; k < obstacle_classes.size(); ++k) {
    const ColourClass c = obstacle_classes[k];
    if (c == ColourClass::kNone || c == ColourClass::kBall) {
      return ParamError{"obstacle_classes", "an obstacle class is a real class other than the ball"};
    }
    if (std::find(post_classes.begin(), post_classes.end(), c) != post_classes.end()) {
      return ParamError{"obstacle_classes", "a post class cannot be an obstacle class"};
    }
    for (std::size_t m = 0; m < k; ++m) {
      if (obstacle_classes[m] == c) return ParamError{"obstacle_classes", "a class is listed twice"};
    }
  }
  if (min_obstacle_pixels < 1) return ParamError{"min_obstacle_pixels", "must be at least 1"};
  if (!(obstacle_lightness_min >= 0.0 && obstacle_lightness_min <= 1.0)) {
    return ParamError{"obstacle_lightness_min", "must lie in [0, 1]"};
  }
  if (!(obstacle_split_deg > 0.0)) return ParamError{"obstacle_split_deg", "must be positive"};
  if (!(obstacle_split_bin_deg > 0.0 && obstacle_split_bin_deg <= 30.0)) {
    return ParamError{"obstacle_split_bin_deg", "must lie in (0, 30]"};
  }
  if (self_body && !(self_body->size.x() > 0.0 && self_body->size.y() > 0.0 && self_body->height > 0.0 &&
                     self_body->robot_T_sensor.matrix().allFinite())) {
    return ParamError{"self_body", "needs a positive size and height and a finite mount"};
  }
  if (!(obstacle_min_elevation_deg >= -90.0 && obstacle_min_elevation_deg < 90.0)) {
    return ParamError{"obstacle_min_elevation_deg", "must lie in [-90, 90)"};
  }
  if (!(obstacle_max_elevation_deg > obstacle_min_elevation_deg && obstacle_max_elevation_deg <= 90.0)) {
    return ParamError{"obstacle_max_elevation_deg", "must lie in (obstacle_min_elevation_deg, 90]"};
  }
  if (auto e = ball.Validate()) return ParamError{"ball." + e->key, e->rule};
  if (auto e = ball_moments.Validate()) return ParamError{"ball_moments." + e->key, e->rule};
  if (auto e = ball_model.Validate()) return ParamError{"ball_model." + e->key, e->rule};
  return std::nullopt;
}

std::optional<core::ParamError> RadialMatchOptions::Validate() const {
  using core::ParamError;
  if (!(azimuth_sigmas > 0.0)) return ParamError{"azimuth_sigmas", "must be positive"};
  if (!(min_azimuth_tolerance_deg > 0.0)) return ParamError{"min_azimuth_tolerance_deg", "must be positive"};
  if (!(max_azimuth_tolerance_deg >= min_azimuth_tolerance_deg)) {
    return ParamError{"max_azimuth_tolerance_deg", "must be >= min_azimuth_tolerance_deg"};
  }
  if (!(size_tolerance > 0.0)) return ParamError{"size_tolerance", "must be positive"};
  return std::nullopt;
}

const VStereoPost* VStereoDetections::Post(ColourClass colour) const {
  for (const VStereoPost& p : posts) {
    if (p.colour == colour) return &p;
  }
  return nullptr;
}

VStereoDetector::VStereoDetector(const optics::Camera& camera, const ColourThresholds& colours,
                                 VStereoDetectorOptions options)
    : camera_(camera), options_(std::move(options)), lut_(colours),
      post_lut_(WidenedPostClasses(colours, options_)),
      obstacle_lut_(DarkenedObstacleClasses(colours, options_)),
      seed_lut_(EditedClasses(colours, {ColourClass::kBall}, [this](HlsBox* box) {
        box->saturation_min *= options_.ball_model.seed_saturation_scale;
      })) {
  if (const auto error = options_.Validate()) {
    throw std::invalid_argument("VStereoDetectorOptions: " + error->Message());
  }
  const optics::Pinhole* pinhole = internal::PinholeOf(camera_);
  if (!camera_.is_central() || !pinhole) {
    throw std::invalid_argument("VStereoDetector: needs a central mirror camera (hyperbolic)");
  }
  principal_point_ = Vec2(pinhole->cx, pinhole->cy);
  const int w = camera_.image().width, h = camera_.image().height;
  valid_ = cv::Mat::zeros(h, w, CV_8UC1);
  rays_ = cv::Mat::zeros(h, w, CV_32FC3);
  weight_ = cv::Mat::zeros(h, w, CV_32FC1);
  ray_du_ = cv::Mat::zeros(h, w, CV_32FC3);
  ray_dv_ = cv::Mat::zeros(h, w, CV_32FC3);
  post_zone_ = cv::Mat::zeros(h, w, CV_8UC1);
  const double min_elevation = options_.post_min_elevation_deg * core::kDegToRad;
  double lowest = core::kHalfPi, highest = -core::kHalfPi;
  for (int i = 0; i < h; ++i) {
    for (int j = 0; j < w; ++j) {
      const Vec2 px(j, i);
      const auto ray = camera_.Unproject(px);
      if (!ray) continue;
      const Vec3& d = ray->direction;
      valid_.at<std::uint8_t>(i, j) = 255;
      rays_.at<cv::Vec3f>(i, j) = cv::Vec3f(static_cast<float>(d.x()), static_cast<float>(d.y()),
                                            static_cast<float>(d.z()));
      const auto du = RayDifference(camera_, px, Vec2(1, 0)), dv = RayDifference(camera_, px, Vec2(0, 1));
      weight_.at<float>(i, j) = du && dv ? static_cast<float>(du->cross(*dv).norm()) : 0.0f;
      if (du && dv) {
        ray_du_.at<cv::Vec3f>(i, j) = cv::Vec3f(static_cast<float>(du->x()), static_cast<float>(du->y()), static_cast<float>(du->z()));
        ray_dv_.at<cv::Vec3f>(i, j) = cv::Vec3f(static_cast<float>(dv->x()), static_cast<float>(dv->y()), static_cast<float>(dv->z()));
      }
      const double elevation = Elevation(d);
      lowest = std::min(lowest, elevation);
      highest = std::max(highest, elevation);
      if (elevation > min_elevation) post_zone_.at<std::uint8_t>(i, j) = 255;
    }
  }
  mid_elevation_ = 0.5 * (lowest + highest);
  self_ = cv::Mat::zeros(h, w, CV_8UC1);
  if (options_.self_body) {
    const SelfBody& body = *options_.self_body;
    const Vec3 lo(-0.5 * body.size.x(), -0.5 * body.size.y(), 0.0), hi(0.5 * body.size.x(), 0.5 * body.size.y(), body.height);
    const Vec3 origin = body.robot_T_sensor.translation();
    for (int i = 0; i < h; ++i) {
      for (int j = 0; j < w; ++j) {
        if (!valid_.at<std::uint8_t>(i, j)) continue;
        const cv::Vec3f& r = rays_.at<cv::Vec3f>(i, j);
        const Vec3 d = body.robot_T_sensor.linear() * Vec3(r[0], r[1], r[2]);
        // Slabs: the ray from the sensor meets the box for some t > 0.
        double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
        bool hit = true;
        for (int a = 0; a < 3 && hit; ++a) {
          if (std::abs(d[a]) < 1e-12) {
            hit = origin[a] >= lo[a] && origin[a] <= hi[a];
            continue;
          }
          double ta = (lo[a] - origin[a]) / d[a], tb = (hi[a] - origin[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          hit = t0 <= t1;
        }
        if (hit) self_.at<std::uint8_t>(i, j) = 255;
      }
    }
  }
  ball_.emplace(BallImageGeometry::FromCamera(camera_), options_.ball);
  if (const HlsBox* box = colours.Find(ColourClass::kBall)) ball_colour_ = LearnedLinearColour(*box);
}

bool VStereoDetector::Blocked(double azimuth, double half_width) const {
  const double reach = half_width + options_.sector_margin_deg * core::kDegToRad;
  for (const AzimuthSector& s : options_.blocked_sectors) {
    double width = std::fmod(s.to_rad - s.from_rad, core::kTwoPi);
    if (width < 0.0) width += core::kTwoPi;
    double offset = std::fmod(azimuth - s.from_rad, core::kTwoPi);
    if (offset < 0.0) offset += core::kTwoPi;
    if (offset <= width) return true;
    if (std::abs(core::WrapAngle(azimuth - s.from_rad)) <= reach ||
        std::abs(core::WrapAngle(azimuth - s.to_rad)) <= reach) {
      return true;
    }
  }
  return false;
}

VStereoPost VStereoDetector::MeasurePost(ColourClass colour, const cv::Mat& bgr,
                                         const cv::Mat& labels) const {
  VStereoPost post;
  post.colour = colour;
  // The class pixels where a post may be seen, the largest 8-connected component of them.
  cv::Mat mask = (labels == static_cast<int>(colour)) & post_zone_;
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, components, stats, centroids, 8, CV_32S);
  int best = 0, best_area = 0;
  for (int k = 1; k < n; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area > best_area) {
      best = k;
      best_area = area;
    }
  }
  if (best == 0 || best_area < options_.min_post_pixels) return post;

  // A window round the blob with room for two rings of background.
  const int pad = 3;
  const int x0 = std::max(0, stats.at<int>(best, cv::CC_STAT_LEFT) - pad);
  const int y0 = std::max(0, stats.at<int>(best, cv::CC_STAT_TOP) - pad);
  const int x1 = std::min(bgr.cols, stats.at<int>(best, cv::CC_STAT_LEFT) + stats.at<int>(best, cv::CC_STAT_WIDTH) + pad);
  const int y1 = std::min(bgr.rows, stats.at<int>(best, cv::CC_STAT_TOP) + stats.at<int>(best, cv::CC_STAT_HEIGHT) + pad);
  const cv::Rect roi(x0, y0, x1 - x0, y1 - y0);
  const cv::Mat blob = components(roi) == best;
  const cv::Mat zone = post_zone_(roi);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::Mat core_mask, near, far;
  cv::erode(blob, core_mask, kernel, {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::dilate(blob, near, kernel);
  cv::dilate(blob, far, kernel, {-1, -1}, 2);
  const cv::Mat ring = far & ~near & zone;  // background: one to two pixels off the blob
  const cv::Mat edge = near & ~core_mask & zone;  // pixels whose share alpha is measured

  auto mean_colour = [&](const cv::Mat& m) -> std::optional<Eigen::Vector3f> {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    int count = 0;
    for (int i = 0; i < m.rows; ++i) {
      for (int j = 0; j < m.cols; ++j) {
        if (!m.at<std::uint8_t>(i, j)) continue;
        sum += Linear(bgr.at<cv::Vec3b>(y0 + i, x0 + j));
        ++count;
      }
    }
    if (count == 0) return std::nullopt;
    return Eigen::Vector3f(sum / static_cast<float>(count));
  };
  const int core_count = cv::countNonZero(core_mask);
  const auto inside = mean_colour(core_count >= 2 ? core_mask : blob);
  const auto outside = mean_colour(ring);
  const Eigen::Vector3f contrast =
      inside && outside ? Eigen::Vector3f(*inside - *outside) : Eigen::Vector3f::Zero();
  const bool unmix = contrast.squaredNorm() > 1e-6f;

  Vec3 sum = Vec3::Zero();
  double elevation_min = core::kHalfPi, elevation_max = -core::kHalfPi;
  for (int i = 0; i < roi.height; ++i) {
    for (int j = 0; j < roi.width; ++j) {
      const bool in_blob = blob.at<std::uint8_t>(i, j) != 0;
      double alpha = 0.0;
      if (core_mask.at<std::uint8_t>(i, j)) {
        alpha = 1.0;
      } else if (edge.at<std::uint8_t>(i, j)) {
        if (unmix) {
          const Eigen::Vector3f x = Linear(bgr.at<cv::Vec3b>(y0 + i, x0 + j)) - *outside;
          alpha = std::clamp(static_cast<double>(x.dot(contrast) / contrast.squaredNorm()), 0.0, 1.0);
        } else {
          alpha = in_blob ? 1.0 : 0.0;
        }
      }
      if (alpha <= 0.0) continue;
      const cv::Vec3f& r = rays_.at<cv::Vec3f>(y0 + i, x0 + j);
      const Vec3 d(r[0], r[1], r[2]);
      sum += alpha * static_cast<double>(weight_.at<float>(y0 + i, x0 + j)) * d;
      if (in_blob) {
        const double e = Elevation(d);
        elevation_min = std::min(elevation_min, e);
        elevation_max = std::max(elevation_max, e);
      }
    }
  }
  const double horizontal = std::hypot(sum.x(), sum.y());
  if (!(horizontal > 0.0) || !std::isfinite(horizontal)) return post;
  const double azimuth = std::atan2(sum.y(), sum.x());
  double half_width = 0.0;
  for (int i = 0; i < roi.height; ++i) {
    for (int j = 0; j < roi.width; ++j) {
      if (!blob.at<std::uint8_t>(i, j)) continue;
      const cv::Vec3f& r = rays_.at<cv::Vec3f>(y0 + i, x0 + j);
      half_width = std::max(half_width, std::abs(core::WrapAngle(std::atan2(r[1], r[0]) - azimuth)));
    }
  }
  const double elevation = std::atan2(sum.z(), horizontal);
  const Vec3 ray(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                 std::sin(elevation));
  post.pixel_count = best_area;
  post.elevation_min_rad = elevation_min;
  post.elevation_max_rad = elevation_max;
  post.azimuth_half_width_rad = half_width;
  if (Blocked(azimuth, half_width)) {
    post.visibility = Visibility::kBlockedSector;
    return post;
  }
  // Sigma: the edge error over the rows the post spans, in the azimuth pitch at its centre.
  const auto centre = camera_.Project(ray);
  double pitch_azimuth = 0.0, pitch_elevation = 0.0;
  if (centre) {
    const Vec2 radial = (*centre - principal_point_).normalized();
    const Vec2 tangential(-radial.y(), radial.x());
    pitch_azimuth = PitchAlong(camera_, *centre, tangential) / std::max(1e-9, std::cos(elevation));
    pitch_elevation = PitchAlong(camera_, *centre, radial);
  }
  if (!(pitch_azimuth > 0.0) || !(pitch_elevation > 0.0)) return post;
  const double rows = 1.0 + (elevation_max - elevation_min) / pitch_elevation;
  post.visibility = Visibility::kSeen;
  post.azimuth_rad = azimuth;
  post.ray = ray;
  post.sigma_rad = pitch_azimuth * std::max(options_.min_sigma_px, options_.edge_sigma_px / std::sqrt(rows));
  return post;
}

std::optional<std::pair<Eigen::Vector3d, double>> VStereoDetector::RefineBall(const cv::Mat& bgr, Vec3 axis,
                                                                              double radius, double pitch) const {
  const BallMomentOptions& o = options_.ball_moments;
  if (!o.enabled) return std::nullopt;
  const int sectors = o.sectors;
  const Vec3 start_axis = axis;
  const double start_radius = radius;
  for (int iteration = 0; iteration < o.iterations; ++iteration) {
    const double core_angle = std::max(0.0, radius - o.core_px * pitch), band_angle = radius + o.band_px * pitch;
    const double ring_angle = band_angle + o.ring_px * pitch;
    // The tangent basis at the axis; sector k spans the angles [k, k + 1) 2 pi / sectors about it.
    const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    std::vector<Eigen::Vector3f> ring_sum(static_cast<std::size_t>(sectors), Eigen::Vector3f::Zero());
    std::vector<int> ring_count(static_cast<std::size_t>(sectors), 0);
    struct Sample {
      Vec3 ray;
      double weight;
      int sector;
      bool core;
      Eigen::Vector3f colour;
    };
    std::vector<Sample> disc;  // the core's pixels
    std::vector<Sample> band;
    Eigen::Vector3d ball = Eigen::Vector3d::Zero();
    double best_sine = -1.0;
    std::vector<Eigen::Vector3f> inside;
    const bool whole = VisitCone(camera_, rays_, valid_, bgr.size(), axis, e1, e2, ring_angle, pitch, sectors,
                                 [&](int v, int u, const Vec3& d, double angle, int sector) {
      const Eigen::Vector3f colour = Linear(bgr.at<cv::Vec3b>(v, u));
      const double weight = static_cast<double>(weight_.at<float>(v, u));
      if (angle < core_angle) {
        inside.push_back(colour);
        disc.push_back({d, weight, sector, true, colour});
      } else if (angle >= band_angle) {
        ring_sum[static_cast<std::size_t>(sector)] += colour;
        ++ring_count[static_cast<std::size_t>(sector)];
      } else {
        band.push_back({d, weight, sector, false, colour});
      }
    });
    if (!whole) return std::nullopt;
    Eigen::Vector3f ring_all = Eigen::Vector3f::Zero();
    int ring_total = 0;
    for (int k = 0; k < sectors; ++k) {
      ring_all += ring_sum[static_cast<std::size_t>(k)];
      ring_total += ring_count[static_cast<std::size_t>(k)];
    }
    if (ring_total == 0 || band.empty()) return std::nullopt;
    // The ball's colour: of the pixels inside (the core, else the band's inner half), the one
    // whose colour stands furthest in direction from the background's, so that the split is
    // best conditioned (a specular highlight, near the background's grey, is not the ball's).
    const Eigen::Vector3f background_all = ring_all / static_cast<float>(ring_total);
    if (inside.empty()) {
      for (const Sample& q : band) inside.push_back(q.colour);
    }
    for (const Eigen::Vector3f& c : inside) {
      const double n = static_cast<double>(c.norm() * background_all.norm());
      const double sine = n > 0.0 ? static_cast<double>(c.cross(background_all).norm()) / n : -1.0;
      if (sine > best_sine) {
        best_sine = sine;
        ball = c.cast<double>();
      }
    }
    // Per sector: the ball's share of the band's solid angle gives the outline's angle there
    // (the cap's wedge between core_angle and r has the share (cos core - cos r) /
    // (cos core - cos band) of the band's).
    std::vector<double> share_sum(static_cast<std::size_t>(sectors), 0.0), weight_sum(static_cast<std::size_t>(sectors), 0.0);
    std::vector<internal::BallShare> models;
    for (int k = 0; k < sectors; ++k) {
      const int n = ring_count[static_cast<std::size_t>(k)];
      const Eigen::Vector3f background =
          n >= o.min_sector_pixels ? Eigen::Vector3f(ring_sum[static_cast<std::size_t>(k)] / static_cast<float>(n)) : background_all;
      models.emplace_back(ball, background.cast<double>());
    }
    for (const Sample& q : band) {
      const auto k = static_cast<std::size_t>(q.sector);
      share_sum[k] += q.weight * models[k](q.colour.cast<double>());
      weight_sum[k] += q.weight;
    }
    // The outline's angle r_k per sector, then r_k = radius + dx cos t_k + dy sin t_k in least
    // squares (the cone's offset in the tangent plane), dropping sectors off by more than
    // outlier_px (a stand, a post, another ball in the band) while they leave.
    std::vector<double> outline(static_cast<std::size_t>(sectors), 0.0), bearing(static_cast<std::size_t>(sectors), 0.0);
    std::vector<bool> use(static_cast<std::size_t>(sectors), false);
    const double c_core = std::cos(core_angle), c_band = std::cos(band_angle);
    for (int k = 0; k < sectors; ++k) {
      const auto i = static_cast<std::size_t>(k);
      bearing[i] = (k + 0.5) * core::kTwoPi / sectors - core::kPi;
      if (!(weight_sum[i] > 0.0)) continue;
      const double f = share_sum[i] / weight_sum[i];
      outline[i] = std::acos(std::clamp(c_core - f * (c_core - c_band), -1.0, 1.0));
      use[i] = true;
    }
    Eigen::Vector3d fit = Eigen::Vector3d::Zero();  // radius, dx, dy
    for (int pass = 0; pass < 5; ++pass) {
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      int used = 0;
      for (int k = 0; k < sectors; ++k) {
        const auto i = static_cast<std::size_t>(k);
        if (!use[i]) continue;
        const Eigen::Vector3d a(1.0, std::cos(bearing[i]), std::sin(bearing[i]));
        ata += a * a.transpose();
        atb += a * outline[i];
        ++used;
      }
      if (used < o.min_sectors) return std::nullopt;
      const Eigen::Vector3d next = ata.ldlt().solve(atb);
      if (!next.allFinite()) return std::nullopt;
      fit = next;
      bool dropped = false;
      for (int k = 0; k < sectors; ++k) {
        const auto i = static_cast<std::size_t>(k);
        if (!use[i]) continue;
        const double residual = outline[i] - (fit[0] + fit[1] * std::cos(bearing[i]) + fit[2] * std::sin(bearing[i]));
        if (std::abs(residual) > o.outlier_px * pitch) {
          use[i] = false;
          dropped = true;
        }
      }
      if (!dropped) break;
    }
    // The axis: the direction of sum a * solid angle * ray over the core and the band of the
    // kept sectors whose opposite sector is kept too (what is left stays point-symmetric about
    // the cone's axis, so its centroid is the axis).
    Vec3 sum = Vec3::Zero();
    auto kept = [&](int k) {
      return use[static_cast<std::size_t>(k)] && use[static_cast<std::size_t>((k + sectors / 2) % sectors)];
    };
    for (const std::vector<Sample>* part : {&disc, &band}) {
      for (const Sample& q : *part) {
        if (!kept(q.sector)) continue;
        const double alpha = q.core ? 1.0 : models[static_cast<std::size_t>(q.sector)](q.colour.cast<double>());
        sum += alpha * q.weight * q.ray;
      }
    }
    const Vec3 moved = sum.normalized();
    if (!moved.allFinite() || !(fit[0] > 0.0)) return std::nullopt;
    // Further than max_step_px from the ball detector's circle: something else in the window
    // (a post, an occluder), not the ball's silhouette.
    if (std::acos(std::clamp(moved.dot(start_axis), -1.0, 1.0)) > o.max_step_px * pitch ||
        std::abs(fit[0] - start_radius) > o.max_step_px * pitch) {
      return std::nullopt;
    }
    axis = moved;
    radius = fit[0];
  }
  return std::make_pair(axis, radius);
}

std::optional<VStereoDetector::ModelFit> VStereoDetector::FitBallModel(const cv::Mat& bgr, const Vec3& start_axis,
                                                                       double start_radius, double pitch) const {
  const BallModelOptions& o = options_.ball_model;
  if (!o.enabled || !(ball_colour_.squaredNorm() > 0.0) || !(start_radius > 0.0) || !(pitch > 0.0)) return std::nullopt;
  const double window_angle = start_radius + o.window_px * pitch, ring_angle = window_angle + o.ring_px * pitch;
  const int sectors = o.sectors;
  const Vec3 s1 = start_axis.unitOrthogonal(), s2 = start_axis.cross(s1);
  struct Pixel {
    Vec3 ray, du, dv;
    int sector;
    Eigen::Vector3d colour;
    double share = 0.0;
  };
  std::vector<Pixel> window;
  std::vector<Eigen::Vector3d> ring_sum(static_cast<std::size_t>(sectors), Eigen::Vector3d::Zero());
  std::vector<int> ring_count(static_cast<std::size_t>(sectors), 0);
  bool derivatives = true;
  const bool whole = VisitCone(camera_, rays_, valid_, bgr.size(), start_axis, s1, s2, ring_angle, pitch, sectors,
                               [&](int v, int u, const Vec3& d, double angle, int sector) {
    const Eigen::Vector3d colour = Linear(bgr.at<cv::Vec3b>(v, u)).cast<double>();
    if (angle >= window_angle) {
      ring_sum[static_cast<std::size_t>(sector)] += colour;
      ++ring_count[static_cast<std::size_t>(sector)];
      return;
    }
    const cv::Vec3f& a = ray_du_.at<cv::Vec3f>(v, u);
    const cv::Vec3f& b = ray_dv_.at<cv::Vec3f>(v, u);
    if (a == cv::Vec3f() || b == cv::Vec3f()) derivatives = false;
    window.push_back({d, Vec3(a[0], a[1], a[2]), Vec3(b[0], b[1], b[2]), sector, colour});
  });
  if (!whole || !derivatives) return std::nullopt;
  Eigen::Vector3d ring_all = Eigen::Vector3d::Zero();
  int ring_total = 0;
  for (int k = 0; k < sectors; ++k) {
    ring_all += ring_sum[static_cast<std::size_t>(k)];
    ring_total += ring_count[static_cast<std::size_t>(k)];
  }
  if (ring_total == 0 || window.size() < 4) return std::nullopt;
  // Each pixel's measured share: the two-colour mixture of the learned ball colour and its
  // sector's background.
  std::vector<internal::BallShare> models;
  for (int k = 0; k < sectors; ++k) {
    const int n = ring_count[static_cast<std::size_t>(k)];
    const Eigen::Vector3d background =
        n >= o.min_sector_pixels ? Eigen::Vector3d(ring_sum[static_cast<std::size_t>(k)] / n) : Eigen::Vector3d(ring_all / ring_total);
    models.emplace_back(ball_colour_, background);
  }
  std::vector<char> counts(window.size(), 1);
  for (std::size_t i = 0; i < window.size(); ++i) {
    Pixel& p = window[i];
    const internal::BallShare& split = models[static_cast<std::size_t>(p.sector)];
    p.share = split(p.colour);
    // Ball only by the background light it lacks (BallModelOptions::dark_fraction): left out.
    if (split.decomposes() && p.share > 0.1 && split.Brightness(p.colour) < o.dark_fraction * p.share) counts[i] = 0;
  }

  // The model's share per pixel and its derivatives along (e1, e2, r) at the cone (axis, radius).
  const int n = o.subsamples;
  const double inv_sqrt2 = 1.0 / std::sqrt(2.0), inv_sqrt2pi = 1.0 / std::sqrt(2.0 * core::kPi);
  const auto evaluate = [&](const Vec3& axis, double radius, std::vector<double>* m, std::vector<Eigen::Vector3d>* jac) {
    const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    m->assign(window.size(), 0.0);
    if (jac) jac->assign(window.size(), Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < window.size(); ++i) {
      const Pixel& p = window[i];
      // The angle's gradient per pixel at the pixel's centre: the blur's sigma in angle.
      const double x1 = p.ray.dot(e1), x2 = p.ray.dot(e2), rho = std::sqrt(x1 * x1 + x2 * x2);
      double g = 0.0;
      if (rho > 1e-12) {
        const Vec3 out_dir = (x1 * e1 + x2 * e2) / rho;
        g = std::hypot(out_dir.dot(p.du), out_dir.dot(p.dv));
      } else {
        g = std::sqrt(std::max(p.du.squaredNorm(), p.dv.squaredNorm()));
      }
      const double sigma = std::max(o.blur_px * g, 1e-3 * pitch);
      // A pixel whose whole area lies more than four blur sigmas inside or outside the outline
      // is all ball or all background (no sub-pixel points, no gradient).
      const double reach = 0.75 * std::sqrt(p.du.squaredNorm() + p.dv.squaredNorm()) + 4.0 * sigma;
      const double centre_angle = std::atan2(rho, p.ray.dot(axis));
      if (std::abs(radius - centre_angle) > reach) {
        (*m)[i] = radius > centre_angle ? 1.0 : 0.0;
        continue;
      }
      double sum = 0.0;
      Eigen::Vector3d dsum = Eigen::Vector3d::Zero();
      for (int a = 0; a < n; ++a) {
        const double s = (a + 0.5) / n - 0.5;
        for (int b = 0; b < n; ++b) {
          const double t = (b + 0.5) / n - 0.5;
          const Vec3 q = (p.ray + s * p.du + t * p.dv).normalized();
          const double q1 = q.dot(e1), q2 = q.dot(e2), qr = std::sqrt(q1 * q1 + q2 * q2);
          const double angle = std::atan2(qr, q.dot(axis));
          // The blurred disc at this point: across the outline's curvature the blur sees less of
          // the disc than of a half-plane, Phi((r - angle) / sigma - sigma / (2 r)) to first order.
          const double z = (radius - angle) / sigma - 0.5 * sigma / radius;
          sum += 0.5 * std::erfc(-z * inv_sqrt2);
          if (jac) {
            const double density = inv_sqrt2pi * std::exp(-0.5 * z * z) / sigma;
            // d angle / d(axis moved by dx e1) = -q1 / qr.
            if (qr > 1e-12) {
              dsum[0] += density * q1 / qr;
              dsum[1] += density * q2 / qr;
            }
            dsum[2] += density * (1.0 + 0.5 * sigma * sigma / (radius * radius));
          }
        }
      }
      (*m)[i] = sum / (n * n);
      if (jac) (*jac)[i] = dsum / (n * n);
    }
  };
  // Where the background is dark (a sector whose split is the projection on the ball's colour,
  // internal::BallShare), a pixel's share is its coverage times the ball's own brightness there,
  // and a ball lit from one side darkens across its disc: with `shading`, that brightness is
  // fitted with the cone as b0 + b1 x1 + b2 x2 over the pixel's offset (x1, x2) from the start
  // axis in start radii, so that a shaded limb is not read as an outline. Elsewhere the split
  // already leaves the brightness free per pixel (brightness 1 in the model).
  std::vector<Eigen::Vector3d> regressor(window.size(), Eigen::Vector3d::Zero());
  bool shading = false;
  for (std::size_t i = 0; i < window.size(); ++i) {
    if (models[static_cast<std::size_t>(window[i].sector)].decomposes()) continue;
    regressor[i] = Eigen::Vector3d(1.0, window[i].ray.dot(s1) / start_radius, window[i].ray.dot(s2) / start_radius);
    shading = o.shading;
  }
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  // The prediction and its derivatives along (e1, e2, r, b0, b1, b2) from the coverage m.
  const auto predict = [&](const std::vector<double>& m, const std::vector<Eigen::Vector3d>& jac,
                           const Eigen::Vector3d& b, std::vector<double>* pred, std::vector<Vec6>* j6) {
    pred->assign(m.size(), 0.0);
    j6->assign(m.size(), Vec6::Zero());
    for (std::size_t i = 0; i < m.size(); ++i) {
      const bool dark = shading && regressor[i][0] > 0.0;
      const double brightness = dark ? b.dot(regressor[i]) : 1.0;
      (*pred)[i] = m[i] * brightness;
      (*j6)[i].head<3>() = brightness * jac[i];
      if (dark) (*j6)[i].tail<3>() = m[i] * regressor[i];
    }
  };
  const auto cost_of = [&](const std::vector<double>& m, std::vector<double>* w) {
    double cost = 0.0;
    if (w) w->assign(m.size(), 1.0);
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (!counts[i]) {
        if (w) (*w)[i] = 0.0;
        continue;
      }
      const double r = std::abs(window[i].share - m[i]);
      // Huber: quadratic within o.huber, linear beyond.
      cost += r <= o.huber ? 0.5 * r * r : o.huber * (r - 0.5 * o.huber);
      if (w && r > o.huber) (*w)[i] = o.huber / r;
    }
    return cost;
  };
  Vec3 axis = start_axis;
  double radius = start_radius;
  Eigen::Vector3d shade(1.0, 0.0, 0.0);
  std::vector<double> cover, m, w;
  std::vector<Eigen::Vector3d> jac;
  std::vector<Vec6> j6;
  evaluate(axis, radius, &cover, &jac);
  predict(cover, jac, shade, &m, &j6);
  double cost = cost_of(m, &w);
  double lambda = 1e-3;
  bool converged = false;
  for (int iteration = 0; iteration < o.iterations; ++iteration) {
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Vec6 jtr = Vec6::Zero();
    for (std::size_t i = 0; i < window.size(); ++i) {
      jtj += w[i] * j6[i] * j6[i].transpose();
      jtr += w[i] * j6[i] * (window[i].share - m[i]);
    }
    const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::Matrix<double, 6, 6> a = jtj;
      for (int k = 0; k < 6; ++k) a(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      if (!shading) {
        for (int k = 3; k < 6; ++k) a(k, k) = 1.0;  // no dark background: the brightness stays 1
      }
      const Vec6 step = a.ldlt().solve(jtr);
      if (!step.allFinite()) return std::nullopt;
      const Vec3 next_axis = (axis + step[0] * e1 + step[1] * e2).normalized();
      const double next_radius = radius + step[2];
      const Eigen::Vector3d next_shade = shade + step.tail<3>();
      if (!(next_radius > 0.0)) {
        lambda *= 10.0;
        continue;
      }
      std::vector<double> next_cover, next_m, next_w;
      std::vector<Eigen::Vector3d> next_jac;
      std::vector<Vec6> next_j6;
      evaluate(next_axis, next_radius, &next_cover, &next_jac);
      predict(next_cover, next_jac, next_shade, &next_m, &next_j6);
      const double next_cost = cost_of(next_m, &next_w);
      if (next_cost <= cost) {
        improved = true;
        axis = next_axis;
        radius = next_radius;
        shade = next_shade;
        m = std::move(next_m);
        w = std::move(next_w);
        j6 = std::move(next_j6);
        cost = next_cost;
        lambda = std::max(1e-6, 0.3 * lambda);
        if (step.head<3>().norm() < 1e-3 * pitch && step.tail<3>().norm() < 1e-3) converged = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) converged = true;  // no step lowers the cost: at its minimum
    if (converged) break;
  }
  if (!converged || !axis.allFinite()) return std::nullopt;
  if (std::acos(std::clamp(axis.dot(start_axis), -1.0, 1.0)) > o.max_step_px * pitch ||
      std::abs(radius - start_radius) > o.max_step_px * pitch) {
    return std::nullopt;
  }
  ModelFit out;
  out.axis = axis;
  out.radius = radius;
  double mean = 0.0, total = 0.0, residual = 0.0;
  int counted = 0;
  for (std::size_t i = 0; i < window.size(); ++i) {
    if (!counts[i]) continue;
    mean += window[i].share;
    ++counted;
  }
  mean /= static_cast<double>(std::max(counted, 1));
  for (std::size_t i = 0; i < window.size(); ++i) {
    out.peak = std::max(out.peak, m[i]);
    if (!counts[i]) continue;
    total += (window[i].share - mean) * (window[i].share - mean);
    residual += (window[i].share - m[i]) * (window[i].share - m[i]);
  }
  out.explained = total > 0.0 ? 1.0 - residual / total : 0.0;
  return out;
}

void VStereoDetector::SeedFarBalls(const cv::Mat& bgr, std::vector<VStereoBlob>* blobs) const {
  const BallModelOptions& o = options_.ball_model;
  if (!o.enabled || !(o.seed_saturation_scale < 1.0)) return;
  cv::Mat labels;
  seed_lut_.Classify(bgr, &labels);
  const cv::Mat mask = (labels == static_cast<int>(ColourClass::kBall)) & valid_ & ~self_;
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, components, stats, centroids, 8, CV_32S);
  for (int k = 1; k < n; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area < o.seed_min_pixels) continue;
    const int x0 = stats.at<int>(k, cv::CC_STAT_LEFT), y0 = stats.at<int>(k, cv::CC_STAT_TOP);
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    // A ball's pixels are compact: no wider or taller than their disc's diameter and a pixel
    // or so of the blur (a post's edge, a line, is longer).
    if (std::max(w, h) > 2.0 * std::sqrt(area / core::kPi) + 3.0) continue;
    Vec3 sum = Vec3::Zero();
    double solid = 0.0;
    for (int i = y0; i < y0 + h; ++i) {
      for (int j = x0; j < x0 + w; ++j) {
        if (components.at<int>(i, j) != k) continue;
        const cv::Vec3f& r = rays_.at<cv::Vec3f>(i, j);
        const double weight = weight_.at<float>(i, j);
        sum += weight * Vec3(r[0], r[1], r[2]);
        solid += weight;
      }
    }
    if (!(sum.norm() > 0.0) || !(solid > 0.0)) continue;
    const Vec3 ray = sum.normalized();
    const auto px = camera_.Project(ray);
    if (!px) continue;
    const double pitch_u = PitchAlong(camera_, *px, Vec2(1, 0)), pitch_v = PitchAlong(camera_, *px, Vec2(0, 1));
    const double pitch = pitch_u > 0.0 && pitch_v > 0.0 ? std::sqrt(pitch_u * pitch_v) : 0.0;
    if (!(pitch > 0.0)) continue;
    const double radius = std::sqrt(solid / core::kPi);
    if (radius > o.max_radius_px * pitch) continue;  // a large blob: the ball detector's
    // Not a ball found already (the detector's, or an earlier seed's).
    bool known = false;
    for (const VStereoBlob& b : *blobs) {
      if (b.colour != ColourClass::kBall) continue;
      if (std::acos(std::clamp(b.ray.dot(ray), -1.0, 1.0)) < b.angular_radius_rad + radius + 2.0 * pitch) known = true;
    }
    if (known) continue;
    // Two fits: the seed's centroid and radius are rough (its pixels are the ball's most
    // saturated ones); the second starts where the first ended.
    auto fit = FitBallModel(bgr, ray, radius, pitch);
    if (fit) fit = FitBallModel(bgr, fit->axis, fit->radius, pitch);
    if (!fit || fit->radius < o.seed_min_radius_px * pitch || fit->peak < o.seed_min_peak ||
        fit->explained < o.seed_min_explained) {
      continue;
    }
    VStereoBlob blob;
    blob.colour = ColourClass::kBall;
    blob.ray = fit->axis;
    blob.azimuth_rad = Azimuth(blob.ray);
    blob.elevation_rad = Elevation(blob.ray);
    blob.angular_radius_rad = fit->radius;
    blob.pixel_count = area;
    const auto centre = camera_.Project(blob.ray);
    blob.centre_px = centre ? *centre : *px;
    blob.radial_px = (blob.centre_px - principal_point_).norm();
    blob.pitch_rad = pitch;
    // As for the ball detector's circle, with the outline's length in pixels for its edge points.
    const double outline_points = std::max(1.0, core::kTwoPi * fit->radius / pitch);
    blob.sigma_rad = pitch * std::max(options_.min_sigma_px, options_.edge_sigma_px * std::sqrt(2.0 / outline_points));
    const double s = std::sin(blob.angular_radius_rad), c = std::cos(blob.elevation_rad);
    if (Blocked(blob.azimuth_rad, s < c ? std::asin(s / c) : core::kPi)) blob.visibility = Visibility::kBlockedSector;
    blobs->push_back(blob);
  }

}

VStereoDetections VStereoDetector::Detect(const cv::Mat& bgr) const {
  if (bgr.type() != CV_8UC3 || bgr.cols != camera_.image().width || bgr.rows != camera_.image().height) {
    throw std::invalid_argument("VStereoDetector::Detect: needs a CV_8UC3 image of the camera's size");
  }
  VStereoDetections out;
  cv::Mat post_labels;
  post_lut_.Classify(bgr, &post_labels);
  for (ColourClass c : options_.post_classes) out.posts.push_back(MeasurePost(c, bgr, post_labels));

  out.ball_fit = ball_->Detect(bgr, lut_);
  for (const BallCandidate& candidate : out.ball_fit.balls) {
    if (!candidate.centre_ray) continue;  // a central camera always gives one
    VStereoBlob blob;
    blob.colour = ColourClass::kBall;
    blob.ray = candidate.centre_ray->normalized();
    blob.azimuth_rad = Azimuth(blob.ray);
    blob.elevation_rad = Elevation(blob.ray);
    blob.angular_radius_rad = candidate.angular_radius_rad;
    blob.pixel_count = candidate.pixel_count;
    const auto centre = camera_.Project(blob.ray);
    blob.centre_px = centre ? *centre : candidate.centre;
    blob.radial_px = (blob.centre_px - principal_point_).norm();
    const double pitch_u = PitchAlong(camera_, blob.centre_px, Vec2(1, 0));
    const double pitch_v = PitchAlong(camera_, blob.centre_px, Vec2(0, 1));
    blob.pitch_rad = pitch_u > 0.0 && pitch_v > 0.0 ? std::sqrt(pitch_u * pitch_v) : std::max(pitch_u, pitch_v);
    if (!(blob.pitch_rad > 0.0)) continue;  // no rays round the centre: nothing to measure
    blob.sigma_rad = blob.pitch_rad *
                     std::max(options_.min_sigma_px,
                              options_.edge_sigma_px * std::sqrt(2.0 / std::max(1, candidate.boundary_points)));
    // The cone from the silhouette's moments on the viewing sphere (RefineBall), where the
    // ball's whole outline is in view.
    const auto set_cone = [&](const Vec3& axis, double radius) {
      blob.ray = axis;
      blob.angular_radius_rad = radius;
      blob.azimuth_rad = Azimuth(blob.ray);
      blob.elevation_rad = Elevation(blob.ray);
      if (const auto px = camera_.Project(blob.ray)) blob.centre_px = *px;
      blob.radial_px = (blob.centre_px - principal_point_).norm();
    };
    if (const auto refined = RefineBall(bgr, blob.ray, blob.angular_radius_rad, blob.pitch_rad)) {
      set_cone(refined->first, refined->second);
    }
    // The ball's cone fitted by the camera model to its pixels' colour share.
    if (blob.angular_radius_rad <= options_.ball_model.max_radius_px * blob.pitch_rad) {
      if (const auto fitted = FitBallModel(bgr, blob.ray, blob.angular_radius_rad, blob.pitch_rad)) {
        set_cone(fitted->axis, fitted->radius);
      }
    }
    // The ball's azimuth extent: the cone's half-angle seen from the axis at its elevation
    // (all azimuths when the cone holds the axis).
    const double s = std::sin(blob.angular_radius_rad), c = std::cos(blob.elevation_rad);
    const double half_width = s < c ? std::asin(s / c) : core::kPi;
    if (Blocked(blob.azimuth_rad, half_width)) {
      blob.visibility = Visibility::kBlockedSector;
    } else if (candidate.cut) {
      blob.visibility = blob.elevation_rad > mid_elevation_ ? Visibility::kCutByRim : Visibility::kCutByBlindCentre;
    }
    out.blobs.push_back(blob);
  }
  SeedFarBalls(bgr, &out.blobs);
  if (!options_.obstacle_classes.empty()) {
    cv::Mat labels;
    obstacle_lut_.Classify(bgr, &labels);
    for (ColourClass c : options_.obstacle_classes) MeasureObstacles(c, labels, &out.blobs);
  }
  return out;
}

void VStereoDetector::MeasureObstacles(ColourClass colour, const cv::Mat& labels, std::vector<VStereoBlob>* out) const {
  const double min_elevation = options_.obstacle_min_elevation_deg * core::kDegToRad;
  const double max_elevation = options_.obstacle_max_elevation_deg * core::kDegToRad;
  cv::Mat mask = cv::Mat::zeros(labels.size(), CV_8UC1);
  for (int i = 0; i < labels.rows; ++i) {
    for (int j = 0; j < labels.cols; ++j) {
      if (labels.at<std::uint8_t>(i, j) != static_cast<std::uint8_t>(colour) || !valid_.at<std::uint8_t>(i, j) ||
          self_.at<std::uint8_t>(i, j)) {
        continue;
      }
      const cv::Vec3f& r = rays_.at<cv::Vec3f>(i, j);
      const double e = Elevation(Vec3(r[0], r[1], r[2]));
      if (e > min_elevation && e < max_elevation) mask.at<std::uint8_t>(i, j) = 255;
    }
  }
  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, components, stats, centroids, 8, CV_32S);
  struct Pixel {
    double azimuth, elevation, weight;
    int i, j;
  };
  // A lowest pixel next to one without a ray, below the elevation floor or on the own body: the
  // foot itself may lie beyond (the rim, the blind centre, the robot's own body).
  const auto at_edge = [&](int i, int j) {
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= labels.rows || jj >= labels.cols || !valid_.at<std::uint8_t>(ii, jj) ||
            self_.at<std::uint8_t>(ii, jj)) {
          return true;
        }
        const cv::Vec3f& q = rays_.at<cv::Vec3f>(ii, jj);
        if (Elevation(Vec3(q[0], q[1], q[2])) <= min_elevation) return true;
      }
    }
    return false;
  };
  // One obstacle from pixels of one body.
  const auto report = [&](const std::vector<Pixel>& pixels) {
    if (static_cast<int>(pixels.size()) < options_.min_obstacle_pixels) return;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const Pixel& q : pixels) sum += q.weight * Eigen::Vector2d(std::cos(q.azimuth), std::sin(q.azimuth));
    if (!(sum.norm() > 0.0)) return;
    const double azimuth = std::atan2(sum.y(), sum.x());
    // The half-width from the spread of the pixels' azimuths about the mean (solid-angle
    // weighted): a uniform band of half-width h has the variance h^2 / 3. The largest deviation
    // would overstate it: pixels near the image's centre span several degrees of azimuth each.
    double spread = 0.0, weights = 0.0;
    const Pixel* lowest = &pixels.front();
    for (const Pixel& q : pixels) {
      const double deviation = core::WrapAngle(q.azimuth - azimuth);
      spread += q.weight * deviation * deviation;
      weights += q.weight;
      if (q.elevation < lowest->elevation) lowest = &q;
    }
    const double foot = lowest->elevation;
    // Something standing on the floor has its lowest point below the camera's horizon.
    if (!(foot < 0.0)) return;
    VStereoBlob blob;
    blob.colour = colour;
    blob.azimuth_rad = azimuth;
    blob.elevation_rad = foot;
    blob.ray = Vec3(std::cos(foot) * std::cos(azimuth), std::cos(foot) * std::sin(azimuth), std::sin(foot));
    blob.pixel_count = static_cast<int>(pixels.size());
    const Vec2 foot_px(lowest->j, lowest->i);
    const double pitch_u = PitchAlong(camera_, foot_px, Vec2(1, 0));
    const double pitch_v = PitchAlong(camera_, foot_px, Vec2(0, 1));
    blob.pitch_rad = pitch_u > 0.0 && pitch_v > 0.0 ? std::sqrt(pitch_u * pitch_v) : std::max(pitch_u, pitch_v);
    if (!(blob.pitch_rad > 0.0)) return;
    // The lowest pixel's centre is half a pixel inside the blob's edge; its sigma a pixel.
    blob.sigma_rad = blob.pitch_rad * std::max(options_.min_sigma_px, options_.edge_sigma_px);
    blob.azimuth_half_width_rad = weights > 0.0 ? std::sqrt(3.0 * spread / weights) : 0.0;
    const auto px = camera_.Project(blob.ray);
    blob.centre_px = px ? *px : foot_px;
    blob.radial_px = (blob.centre_px - principal_point_).norm();
    if (Blocked(azimuth, blob.azimuth_half_width_rad)) {
      blob.visibility = Visibility::kBlockedSector;
    } else if (at_edge(lowest->i, lowest->j)) {
      blob.visibility = foot > mid_elevation_ ? Visibility::kCutByRim : Visibility::kCutByBlindCentre;
    }
    out->push_back(blob);
  };
  const double bin = options_.obstacle_split_bin_deg * core::kDegToRad;
  const double step = options_.obstacle_split_deg * core::kDegToRad;
  for (int k = 1; k < n; ++k) {
    if (stats.at<int>(k, cv::CC_STAT_AREA) < options_.min_obstacle_pixels) continue;
    const int x0 = stats.at<int>(k, cv::CC_STAT_LEFT), y0 = stats.at<int>(k, cv::CC_STAT_TOP);
    const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    std::vector<Pixel> pixels;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int i = y0; i < y0 + h; ++i) {
      for (int j = x0; j < x0 + w; ++j) {
        if (components.at<int>(i, j) != k) continue;
        const cv::Vec3f& r = rays_.at<cv::Vec3f>(i, j);
        const Vec3 d(r[0], r[1], r[2]);
        const Pixel q{Azimuth(d), Elevation(d), static_cast<double>(weight_.at<float>(i, j)), i, j};
        sum += q.weight * Eigen::Vector2d(std::cos(q.azimuth), std::sin(q.azimuth));
        pixels.push_back(q);
      }
    }
    if (!(sum.norm() > 0.0)) continue;
    // One blob can be several bodies at different ranges side by side in the image (a robot
    // beside a nearer person): along the azimuth the blob's lowest elevation steps where one
    // body's foot gives way to the other's. Split there, and across empty azimuth bins.
    const double mean = std::atan2(sum.y(), sum.x());
    double lo = 0.0, hi = 0.0;
    for (const Pixel& q : pixels) {
      const double dev = core::WrapAngle(q.azimuth - mean);
      lo = std::min(lo, dev);
      hi = std::max(hi, dev);
    }
    const int bins = std::max(1, static_cast<int>(std::ceil((hi - lo) / bin)) + 1);
    const auto bin_of = [&](const Pixel& q) {
      return static_cast<std::size_t>(
          std::clamp(static_cast<int>((core::WrapAngle(q.azimuth - mean) - lo) / bin), 0, bins - 1));
    };
    std::vector<double> lowest(static_cast<std::size_t>(bins), core::kHalfPi);
    std::vector<int> count(static_cast<std::size_t>(bins), 0);
    for (const Pixel& q : pixels) {
      const std::size_t b = bin_of(q);
      lowest[b] = std::min(lowest[b], q.elevation);
      ++count[b];
    }
    std::vector<int> segment(static_cast<std::size_t>(bins), -1);
    int segments = 0;
    for (std::size_t b = 0; b < lowest.size(); ++b) {
      if (count[b] == 0) continue;
      const bool joins = b > 0 && count[b - 1] > 0 && std::abs(lowest[b] - lowest[b - 1]) <= step;
      segment[b] = joins ? segment[b - 1] : segments++;
    }
    std::vector<std::vector<Pixel>> parts(static_cast<std::size_t>(segments));
    for (const Pixel& q : pixels) parts[static_cast<std::size_t>(segment[bin_of(q)])].push_back(q);
    for (const std::vector<Pixel>& part : parts) report(part);
  }
}

std::vector<RadialMatch> MatchRadial(const VStereoDetections& lower, const VStereoDetections& upper,
                                     const RadialMatchOptions& options) {
  if (const auto error = options.Validate()) throw std::invalid_argument("RadialMatchOptions: " + error->Message());
  // Candidate pairs with their cost (the azimuth difference over its tolerance).
  std::vector<std::tuple<double, int, int>> candidates;
  for (std::size_t i = 0; i < lower.blobs.size(); ++i) {
    const VStereoBlob& a = lower.blobs[i];
    if (!a.seen()) continue;
    for (std::size_t j = 0; j < upper.blobs.size(); ++j) {
      const VStereoBlob& b = upper.blobs[j];
      if (!b.seen() || b.colour != a.colour) continue;
      const double tolerance =
          std::clamp(options.azimuth_sigmas * std::hypot(a.sigma_rad, b.sigma_rad),
                     options.min_azimuth_tolerance_deg * core::kDegToRad,
                     options.max_azimuth_tolerance_deg * core::kDegToRad);
      const double difference = std::abs(core::WrapAngle(b.azimuth_rad - a.azimuth_rad));
      if (difference > tolerance) continue;
      if (!(b.elevation_rad < a.elevation_rad)) continue;  // the upper camera looks down on it
      if (a.angular_radius_rad > 0.0 && b.angular_radius_rad > 0.0) {
        const double measured = std::sin(a.angular_radius_rad) / std::sin(b.angular_radius_rad);
        const double predicted = std::cos(a.elevation_rad) / std::cos(b.elevation_rad);
        if (std::abs(measured / predicted - 1.0) > options.size_tolerance) continue;
      }
      candidates.emplace_back(difference / tolerance, static_cast<int>(i), static_cast<int>(j));
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> lower_used(lower.blobs.size(), false), upper_used(upper.blobs.size(), false);
  std::vector<RadialMatch> matches;
  for (const auto& [cost, i, j] : candidates) {
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    if (lower_used[ui] || upper_used[uj]) continue;
    lower_used[ui] = upper_used[uj] = true;
    const VStereoBlob& a = lower.blobs[ui];
    const VStereoBlob& b = upper.blobs[uj];
    RadialMatch m;
    m.colour = a.colour;
    m.lower = i;
    m.upper = j;
    m.lower_ray = a.ray;
    m.upper_ray = b.ray;
    m.lower_sigma_rad = a.sigma_rad;
    m.upper_sigma_rad = b.sigma_rad;
    m.lower_radial_px = a.radial_px;
    m.upper_radial_px = b.radial_px;
    m.lower_elevation_rad = a.elevation_rad;
    m.upper_elevation_rad = b.elevation_rad;
    m.azimuth_difference_rad = core::WrapAngle(b.azimuth_rad - a.azimuth_rad);
    const double sa = std::max(a.sigma_rad, 1e-9), sb = std::max(b.sigma_rad, 1e-9);
    const double wa = 1.0 / (sa * sa), wb = 1.0 / (sb * sb);
    m.azimuth_rad = core::WrapAngle(a.azimuth_rad + wb / (wa + wb) * m.azimuth_difference_rad);
    matches.push_back(m);
  }
  std::sort(matches.begin(), matches.end(), [](const RadialMatch& x, const RadialMatch& y) { return x.lower < y.lower; });
  return matches;
}

}  // namespace omnisim::vision
