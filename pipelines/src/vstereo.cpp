#include "omnisim/pipelines/vstereo.h"

#include <algorithm>
#include <any>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"
#include "omnisim/localization/vstereo.h"
#include "omnisim/localization/vstereo_pose.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/vstereo_calibration.h"
#include "omnisim/vision/vstereo_detector.h"
#include "ball_size_check.h"
#include "odometry_history.h"
#include "stage_util.h"

namespace omnisim::pipelines {

namespace {

namespace fs = std::filesystem;
using internal::Clock;
using internal::InRange;
using internal::Ms;
using internal::OptionsError;
using runner::Estimate;
using runner::EstimatorInput;
using runner::Maker;
using runner::MetricValues;
using runner::PerceptionOutput;
using runner::RobotContext;
using runner::ScoredEstimate;
using runner::StageSetup;

// What perception "vstereo" hands its estimator (PerceptionOutput::observations).
struct VStereoSeen {
  bool lower = true;  // the lower camera's frame (else the upper one's)
  vision::VStereoDetections detections;
  // Each post's top edge as this camera images it (vision::MeasurePostTop; NaN where not
  // measured), one per detections.posts, for the elevations' calibration in the loop.
  std::vector<double> post_tops_rad;
};

// The two cameras' names, `lower` and `upper` keys of either stage.
struct RigNames {
  std::string lower = "lower", upper = "upper";
};

RigNames ReadRigNames(config::MapReader& p) {
  RigNames n;
  std::tie(n.lower, n.upper) = internal::ReadCameraPair(p, "lower", n.lower, "upper", n.upper);
  return n;
}

// The robot's camera `name`, which must be a hyperbolic (central mirror) camera.
runner::CameraInfo HyperbolicCamera(const std::string& file, const std::string& stage, const std::string& key,
                                    const std::string& name, const RobotContext& robot) {
  const auto hyperbolic = [](const optics::Camera& camera) {
    return std::get_if<optics::HyperbolicCamera>(&camera.model()) != nullptr;
  };
  return internal::PickCameraOfKind(file, stage, key, name, robot, "the " + key + " camera", hyperbolic,
                                    "a hyperbolic camera");
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }
bool Finite(const core::Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }

// ---------------------------------------------------------------------------------------------
// perception "vstereo"

struct PerceptionConfig {
  std::string file;
  RigNames names;
  vision::ColourThresholds colours;
  vision::VStereoDetectorOptions lower;  // with the blocked sectors
  vision::VStereoDetectorOptions upper;
  std::optional<Eigen::Vector2d> self_size;  // m: `self_body`, with self_height
  double self_height = 0.0;                  // m
  // `centre_frames`: each camera's principal point from its first frames' mirror centre
  // (vision::MirrorCentreCalibration); 0: the camera files'.
  vision::VStereoCalibrationOptions calibration;
};

class VStereoPerceptionStage : public runner::Perception {
 public:
  VStereoPerceptionStage(const PerceptionConfig& c, const RobotContext& robot) : names_(c.names) {
    const runner::CameraInfo lower = HyperbolicCamera(c.file, "perception", "lower", c.names.lower, robot);
    const runner::CameraInfo upper = HyperbolicCamera(c.file, "perception", "upper", c.names.upper, robot);
    vision::VStereoDetectorOptions lower_options = c.lower, upper_options = c.upper;
    if (c.self_size) {
      lower_options.self_body = vision::SelfBody{*c.self_size, c.self_height, lower.robot_T_sensor};
      upper_options.self_body = vision::SelfBody{*c.self_size, c.self_height, upper.robot_T_sensor};
    }
    colours_ = c.colours;
    options_ = {lower_options, upper_options};
    detectors_[0] = std::make_unique<vision::VStereoDetector>(*lower.model, c.colours, lower_options);
    detectors_[1] = std::make_unique<vision::VStereoDetector>(*upper.model, c.colours, upper_options);
    if (c.calibration.centre_frames > 0) {
      centres_[0].emplace(*lower.model, c.calibration);
      centres_[1].emplace(*upper.model, c.calibration);
    }
  }

  PerceptionOutput Process(const runner::CameraFrame& frame) override {
    PerceptionOutput out;
    out.stamp = frame.stamp;
    out.camera = frame.camera;
    const int which = frame.camera == names_.lower ? 0 : frame.camera == names_.upper ? 1 : -1;
    if (which < 0 || frame.image.empty()) return out;  // another camera, or blank
    const auto t0 = Clock::now();
    // The calibration in the loop: this frame's mirror centre, before it is detected.
    if (centres_[which] && centres_[which]->Add(frame.image)) {
      detectors_[which] = std::make_unique<vision::VStereoDetector>(centres_[which]->camera(), colours_,
                                                                    options_[which]);
    }
    VStereoSeen seen;
    seen.lower = which == 0;
    seen.detections = detectors_[which]->Detect(frame.image);
    for (const vision::VStereoPost& post : seen.detections.posts) {
      const std::optional<double> top = vision::MeasurePostTop(frame.image, detectors_[which]->camera(), post);
      seen.post_tops_rad.push_back(top.value_or(std::numeric_limits<double>::quiet_NaN()));
    }
    total_ms_ += Ms(Clock::now() - t0);
    ++frames_[which];
    for (const vision::VStereoBlob& b : seen.detections.blobs) {
      if (!b.seen()) continue;
      if (b.colour == vision::ColourClass::kBall) ++balls_[which];
      runner::Detection d;
      d.label = vision::ColourClassName(b.colour);
      d.pixel = b.centre_px;
      d.sensor_direction = b.ray;
      out.detections.push_back(d);
    }
    for (const vision::VStereoPost& post : seen.detections.posts) {
      if (!post.seen()) continue;
      ++posts_[which];
      runner::Detection d;
      d.label = vision::ColourClassName(post.colour);
      d.sensor_direction = post.ray;
      if (const auto px = detectors_[which]->camera().Project(post.ray)) d.pixel = *px;
      out.detections.push_back(d);
    }
    out.observations = std::move(seen);
    return out;
  }

  void AddMetrics(MetricValues* m) const override {
    const char* const which[2] = {"lower", "upper"};
    for (int k = 0; k < 2; ++k) {
      const double n = frames_[k];
      (*m)[std::string("vstereo.vision.frames.") + which[k]] = n;
      if (frames_[k] == 0) continue;
      (*m)[std::string("vstereo.vision.balls_seen.") + which[k]] = balls_[k] / n;
      (*m)[std::string("vstereo.vision.posts_seen.") + which[k]] = posts_[k] / n;
    }
    const int frames = frames_[0] + frames_[1];
    if (frames > 0) (*m)["vstereo.vision.time_ms.mean"] = total_ms_ / frames;
    for (int k = 0; k < 2; ++k) {
      if (!centres_[k]) continue;
      const std::string prefix = "vstereo.calibration.centre_";
      (*m)[prefix + "frames." + which[k]] = centres_[k]->found();
      (*m)[prefix + "shift_px." + which[k] + ".x"] = centres_[k]->shift().x();
      (*m)[prefix + "shift_px." + which[k] + ".y"] = centres_[k]->shift().y();
    }
  }

 private:
  RigNames names_;
  vision::ColourThresholds colours_;
  std::array<vision::VStereoDetectorOptions, 2> options_;
  std::array<std::optional<vision::MirrorCentreCalibration>, 2> centres_;
  std::array<std::unique_ptr<vision::VStereoDetector>, 2> detectors_;
  std::array<int, 2> frames_{0, 0}, balls_{0, 0}, posts_{0, 0};
  double total_ms_ = 0.0;
};

Maker<runner::Perception> PerceptionFactory(config::MapReader& p, const StageSetup& setup) {
  PerceptionConfig c;
  c.file = setup.scenario_file;
  const std::string folder = fs::path(setup.scenario_file).parent_path().string();
  const std::string colours_file =
      scene::ResolveDataFile(p, "colours", p.String("colours"), folder, "colour-thresholds file");
  c.colours = vision::ReadColourThresholds(colours_file);
  for (const vision::ColourClass k : vision::VStereoDetectorOptions::FieldPostClasses()) {
    if (!c.colours.Find(k)) {
      throw p.Error("colours", "'" + colours_file + "' has no `" + std::string(vision::ColourClassName(k)) +
                                   "` class (a post of the field)");
    }
  }
  if (!c.colours.Find(vision::ColourClass::kBall)) {
    throw p.Error("colours", "'" + colours_file + "' has no `ball` class");
  }
  c.names = ReadRigNames(p);
  // The detector's default (on): the ball's cone re-measured from its outline's colour share,
  // less biased by the shaded underside (vision/vstereo_detector.h).
  const bool moments = p.OptionalBool("ball_moments").value_or(c.lower.ball_moments.enabled);
  c.lower.ball_moments.enabled = moments;
  c.upper.ball_moments.enabled = moments;
  // The detector's default (on): the small ball's cone fitted by the camera model to its pixels'
  // colour share, and far balls seeded from pixels below the class's saturation
  // (vision::BallModelOptions); its blur is the cameras' sensor blur (their design, in pixels).
  const bool model = p.OptionalBool("ball_model").value_or(c.lower.ball_model.enabled);
  c.lower.ball_model.enabled = model;
  c.upper.ball_model.enabled = model;
  const double blur = InRange(p, "ball_model_blur_px", c.lower.ball_model.blur_px, 0.0, 10.0);
  c.lower.ball_model.blur_px = blur;
  c.upper.ball_model.blur_px = blur;
  c.lower.sector_margin_deg = InRange(p, "sector_margin_deg", c.lower.sector_margin_deg, 0.0, 30.0);
  if (p.Has("pillar_sectors")) {
    const std::vector<std::vector<double>> sectors = p.NumberLists("pillar_sectors", 2, 2);
    for (std::size_t i = 0; i < sectors.size(); ++i) {
      const std::string key = "pillar_sectors[" + std::to_string(i) + "]";
      for (const double deg : sectors[i]) {
        if (!(deg >= -180.0 && deg <= 180.0)) {
          throw p.ErrorAtPath(p.path().empty() ? key : p.path() + "." + key,
                              "each end must lie in [-180, 180] degrees, but one is " + internal::Fmt(deg));
        }
      }
      if (sectors[i][0] == sectors[i][1]) {
        throw p.ErrorAtPath(p.path().empty() ? key : p.path() + "." + key,
                            "a sector's two ends must differ (FROM counter-clockwise to TO, degrees)");
      }
      c.lower.blocked_sectors.push_back({sectors[i][0] * core::kDegToRad, sectors[i][1] * core::kDegToRad});
    }
  }
  // Obstacles beyond the ball: blobs of these classes (e.g. [robot]: the dark bodies), each camera
  // above its own elevation floor (the robot's own body lies below it: [lower, upper] degrees).
  if (p.Has("obstacles")) {
    for (const std::string& name : p.StringList("obstacles")) {
      const auto k = vision::ColourClassFromName(name);
      if (!k || *k == vision::ColourClass::kBall) {
        throw p.Error("obstacles", "'" + name + "' is not a colour class other than the ball");
      }
      if (!c.colours.Find(*k)) throw p.Error("obstacles", "'" + colours_file + "' has no `" + name + "` class");
      c.lower.obstacle_classes.push_back(*k);
      c.upper.obstacle_classes.push_back(*k);
    }
  }
  // The robot's own body (its design, not the truth): `self_body: {size: [x, y], height: h}`;
  // the pixels that see it are never obstacles (the cameras' mounts come with the robot).
  if (p.Has("self_body")) {
    config::MapReader b = p.Map("self_body");
    const std::vector<double> size = b.NumberList("size", 2);
    c.self_size = Eigen::Vector2d(size[0], size[1]);
    c.self_height = b.Number("height");
    if (!(size[0] > 0.0 && size[1] > 0.0 && size[0] < 10.0 && size[1] < 10.0)) {
      throw b.Error("size", "must be two lengths in (0, 10) m");
    }
    if (!(c.self_height > 0.0 && c.self_height < 10.0)) throw b.Error("height", "must lie in (0, 10) m");
    b.Finish();
  }
  c.calibration.centre_frames = internal::IntInRange(p, "centre_frames", 0, 0, 1000);
  if (p.Has("obstacle_min_elevation_deg")) {
    const std::vector<double> e = p.NumberList("obstacle_min_elevation_deg", 2);
    c.lower.obstacle_min_elevation_deg = e[0];
    c.upper.obstacle_min_elevation_deg = e[1];
  }
  for (const vision::VStereoDetectorOptions* o : {&c.lower, &c.upper}) {
    if (const auto error = o->Validate()) {
      throw OptionsError(p, *error,
                         {{"sector_margin_deg", "sector_margin_deg"},
                          {"obstacle_classes", "obstacles"},
                          {"obstacle_min_elevation_deg", "obstacle_min_elevation_deg"}},
                         "detector options");
    }
  }
  return [c](const RobotContext& robot) { return std::make_unique<VStereoPerceptionStage>(c, robot); };
}

// ---------------------------------------------------------------------------------------------
// localization "vstereo"

// Eq. (1)'s refusals, as metric suffixes (localization::StereoRefusal, kNone left out).
constexpr std::array<std::pair<localization::StereoRefusal, const char*>, 7> kRefusals = {{
    {localization::StereoRefusal::kNotFinite, "not_finite"},
    {localization::StereoRefusal::kOnAxis, "on_axis"},
    {localization::StereoRefusal::kAzimuthMismatch, "azimuth_mismatch"},
    {localization::StereoRefusal::kParallel, "parallel"},
    {localization::StereoRefusal::kDiverging, "diverging"},
    {localization::StereoRefusal::kTooFar, "too_far"},
    {localization::StereoRefusal::kOutsideCommonView, "outside_common_view"},
}};

struct LocalizationConfig {
  std::string file;
  RigNames names;
  localization::PostRectangle field{2.010, 1.000};
  double pair_tolerance = 0.005;  // s
  bool obstacles_on_fused = true;  // else dead reckoning from the known start
  localization::PaperEq2Options paper;
  localization::BearingPoseOptions lsq;
  localization::BearingFilterOptions filter;
  double lsq_max_sigma = 0.1;         // m
  double on_band = 0.1;               // m
  double near_band = 0.45;            // m
  double bearing_sigma_floor = 0.002;  // rad
  double object_radius = 0.075;       // m, the world's ball
  // A ball match whose two circle fits disagree with the triangulated point by more than this
  // (|ln q|, q the ball radius the lower camera's angular radius and distance give over the
  // upper camera's) is refused: one of the two fits is wrong (vstereo.refused.ball_size).
  // 0.2: on vstereo_grid's 578 matches the two 0.2 m mismatches stand at 0.25 and 0.27, every
  // other match at most 0.13 (median 0.02).
  double max_ball_size_mismatch = 0.2;
  // The upper camera's azimuth against the lower's from the posts both see, in the first
  // `azimuth_pairs` frame pairs (vision::RelativeAzimuthCalibration); 0: none.
  int azimuth_pairs = 0;
  // Each camera's elevation error from the posts' tops in the first `elevation_pairs` frame
  // pairs whose least-squares pose converged (vision::ElevationCalibration); 0: none. The
  // posts' surveyed height and radius (`post_height`, `post_radius`: the field's posts).
  int elevation_pairs = 0;
  double post_height = 1.0;   // m
  double post_radius = 0.05;  // m
};

// One camera's mount, as the rig sees it: the height of its focus, the xy of its axis, its yaw.
struct RigMount {
  Eigen::Vector2d axis_xy = Eigen::Vector2d::Zero();
  double height = 0.0;
  Eigen::Matrix3d robot_R_sensor = Eigen::Matrix3d::Identity();
};

RigMount MountOf(const std::string& file, const std::string& key, const RobotContext& robot,
                 const runner::CameraInfo& info) {
  RigMount m;
  m.axis_xy = info.robot_T_sensor.translation().head<2>();
  m.height = info.robot_T_sensor.translation().z();
  m.robot_R_sensor = info.robot_T_sensor.rotation();
  // The rig's common axis is vertical: each sensor's z axis must be the robot's.
  if ((m.robot_R_sensor.col(2) - Eigen::Vector3d::UnitZ()).norm() > 1e-6) {
    throw config::InputError(file, 0, "robots." + robot.robot + ".localization." + key,
                             "camera '" + info.name + "' must look along the robot's vertical (its mount may turn "
                             "about z only: the two cameras share one vertical axis)");
  }
  return m;
}

class VStereoEstimator : public runner::Estimator {
 public:
  VStereoEstimator(const LocalizationConfig& c, const RobotContext& robot)
      : c_(c),
        start_(robot.known_world_T_robot_start),
        filter_(c.filter),
        azimuth_(c.azimuth_pairs),
        elevation_{vision::ElevationCalibration(c.elevation_pairs), vision::ElevationCalibration(c.elevation_pairs)} {
    const runner::CameraInfo lower = HyperbolicCamera(c.file, "localization", "lower", c.names.lower, robot);
    const runner::CameraInfo upper = HyperbolicCamera(c.file, "localization", "upper", c.names.upper, robot);
    mounts_[0] = MountOf(c.file, "lower", robot, lower);
    mounts_[1] = MountOf(c.file, "upper", robot, upper);
    if ((mounts_[0].axis_xy - mounts_[1].axis_xy).norm() > 1e-3 || !(mounts_[1].height > mounts_[0].height)) {
      throw config::InputError(c.file, 0, "robots." + robot.robot + ".localization.upper",
                               "camera '" + upper.name + "' must be mounted on the lower camera's vertical axis "
                               "(within 1 mm) and above it");
    }
    rig_.bz_lower = mounts_[0].height;
    rig_.bz_upper = mounts_[1].height;
    const auto lower_band =
        localization::HyperbolicElevationBand(std::get<optics::HyperbolicCamera>(lower.model->model()));
    const auto upper_band =
        localization::HyperbolicElevationBand(std::get<optics::HyperbolicCamera>(upper.model->model()));
    if (!lower_band || !upper_band) {
      throw config::InputError(c.file, 0, "robots." + robot.robot + ".localization",
                               "a camera's image clips its mirror ring: no band of elevations describes its view");
    }
    stereo_.common_view = localization::CommonView{*lower_band, *upper_band};
    stereo_.object_radius = c.object_radius;
    localization::Mat3 cov = localization::Mat3::Zero();
    cov.diagonal() << 0.01 * 0.01, 0.01 * 0.01, std::pow(1.0 * core::kDegToRad, 2);  // the known start
    filter_.Initialise(start_, cov);
  }

  Estimate Update(const EstimatorInput& in) override {
    if (odometry_.empty()) odometry_start_ = in.odometry.odom_T_robot;
    odometry_.Add(in.t, in.odometry.odom_T_robot);
    Estimate e;
    for (const PerceptionOutput& p : in.perceptions) {
      const auto* seen = std::any_cast<VStereoSeen>(&p.observations);
      if (seen == nullptr) continue;  // another pipeline's or a blank frame's output
      Frame(*seen, p.stamp, &e);
    }
    e.stamp = in.t;
    const core::Pose2 now = fused_at_ ? fused_at_->first * core::Between(fused_at_->second, in.odometry.odom_T_robot)
                                      : DeadReckoning(in.odometry.odom_T_robot);
    e.valid = Finite(now);
    if (e.valid) {
      e.world_T_robot = now;
    } else {
      ++nan_count_;
    }
    e.world_p_ball = obstacle_;
    return e;
  }

  void AddMetrics(MetricValues* m) const override {
    (*m)["vstereo.frame_pairs"] = pairs_;
    (*m)["vstereo.unpaired_frames"] = unpaired_;
    (*m)["vstereo.matches"] = matches_;
    (*m)["vstereo.obstacles"] = obstacles_;
    (*m)["vstereo.other_obstacles"] = other_obstacles_;
    for (std::size_t k = 0; k < kRefusals.size(); ++k) {
      (*m)[std::string("vstereo.refused.") + kRefusals[k].second] = refused_[k];
    }
    (*m)["vstereo.refused.ball_size"] = refused_ball_size_;
    (*m)["vstereo.paper.four_posts"] = four_posts_;
    if (four_posts_ > 0) (*m)["vstereo.paper.singular_share"] = static_cast<double>(singular_) / four_posts_;
    if (lsq_fixes_ > 0) (*m)["vstereo.lsq.prior_share"] = static_cast<double>(lsq_prior_) / lsq_fixes_;
    (*m)["vstereo.fused.bearings_rejected"] = bearings_rejected_;
    (*m)["vstereo.nan_count"] = nan_count_;
    if (pairs_ > 0) (*m)["vstereo.time_ms.mean"] = total_ms_ / pairs_;
    if (c_.azimuth_pairs > 0) {
      (*m)["vstereo.calibration.azimuth_pairs"] = azimuth_.found();
      (*m)["vstereo.calibration.relative_azimuth_deg"] = azimuth_.difference().offset_rad * core::kRadToDeg;
      (*m)["vstereo.calibration.relative_azimuth_cos_deg"] = azimuth_.difference().cos_rad * core::kRadToDeg;
      (*m)["vstereo.calibration.relative_azimuth_sin_deg"] = azimuth_.difference().sin_rad * core::kRadToDeg;
    }
    if (c_.elevation_pairs > 0) {
      const char* const which[2] = {"lower", "upper"};
      for (int k = 0; k < 2; ++k) {
        const vision::ElevationError& error = elevation_[k].error();
        const std::string prefix = "vstereo.calibration.elevation";
        (*m)[prefix + "_pairs." + which[k]] = elevation_[k].found();
        (*m)[prefix + "_deg." + which[k]] = error.offset_rad * core::kRadToDeg;
        (*m)[prefix + "_cos_deg." + which[k]] = error.cos_rad * core::kRadToDeg;
        (*m)[prefix + "_sin_deg." + which[k]] = error.sin_rad * core::kRadToDeg;
      }
    }
  }

 private:
  core::Pose2 DeadReckoning(const core::Pose2& odom_T_robot) const {
    return start_ * core::Between(odometry_start_, odom_T_robot);
  }

  // Holds a frame until its partner of the same stamp arrives (either may come first).
  void Frame(const VStereoSeen& seen, double stamp, Estimate* e) {
    const int k = seen.lower ? 0 : 1;
    auto& other = pending_[1 - k];
    if (other && std::abs(other->first - stamp) <= c_.pair_tolerance) {
      const auto t0 = Clock::now();
      const VStereoSeen& lower = seen.lower ? seen : other->second;
      const VStereoSeen& upper = seen.lower ? other->second : seen;
      Pair(lower, upper, stamp, e);
      total_ms_ += Ms(Clock::now() - t0);
      other.reset();
      return;
    }
    if (other) {  // too old to pair with anything from now on
      ++unpaired_;
      other.reset();
    }
    if (pending_[k]) ++unpaired_;
    pending_[k] = std::make_pair(stamp, seen);
  }

  void Score(const std::string& name, double stamp, const core::Pose2& pose, Estimate* e) {
    if (!Finite(pose)) {
      ++nan_count_;
      return;
    }
    ScoredEstimate s;
    s.name = name;
    s.stamp = stamp;
    s.world_T_robot = pose;
    e->scored.push_back(s);
  }

  // The calibration in the loop of the elevations: each camera's posts' tops against where the
  // pose puts them (their horizontal distance from the rig's axis, the surveyed height and
  // radius, the camera's believed height).
  void CalibrateElevations(const VStereoSeen& lower, const VStereoSeen& upper, const core::Pose2& world_T_robot) {
    const std::vector<vision::ColourClass> classes = vision::VStereoDetectorOptions::FieldPostClasses();
    const std::array<localization::Vec2, 4> posts = c_.field.Posts();
    const core::Pose2 robot_T_world = world_T_robot.Inverse();
    for (int k = 0; k < 2; ++k) {
      const VStereoSeen& seen = k == 0 ? lower : upper;
      std::vector<vision::PostTopElevation> tops;
      for (std::size_t j = 0; j < seen.detections.posts.size() && j < seen.post_tops_rad.size(); ++j) {
        const vision::VStereoPost& post = seen.detections.posts[j];
        const auto i = static_cast<std::size_t>(std::find(classes.begin(), classes.end(), post.colour) - classes.begin());
        if (!post.seen() || i >= posts.size() || !std::isfinite(seen.post_tops_rad[j])) continue;
        const double distance = (robot_T_world * posts[i] - mounts_[k].axis_xy).norm();
        tops.push_back({post.azimuth_rad, seen.post_tops_rad[j],
                        vision::ExpectedPostTop(distance, c_.post_height, c_.post_radius, mounts_[k].height)});
      }
      elevation_[k].Add(tops);
    }
  }

  void Pair(const VStereoSeen& lower_frame, const VStereoSeen& upper_frame, double stamp, Estimate* e) {
    const vision::VStereoDetections& lower_seen = lower_frame.detections;
    const vision::VStereoDetections& upper_seen = upper_frame.detections;
    ++pairs_;
    // The calibration in the loop: the upper camera put onto the lower camera's azimuths by the
    // posts both see (this pair's included while it is measured).
    std::optional<vision::VStereoDetections> turned;
    if (c_.azimuth_pairs > 0) {
      azimuth_.Add(lower_seen, upper_seen);
      turned = vision::AlignedToLower(upper_seen, azimuth_.difference());
    }
    const vision::VStereoDetections& upper_posts = turned ? *turned : upper_seen;
    const core::Pose2 odom = odometry_.At(stamp);
    if (last_pair_odom_) filter_.Predict(core::Between(*last_pair_odom_, odom));
    last_pair_odom_ = odom;
    const core::Pose2 predicted = filter_.world_T_robot();
    const localization::Mat3 predicted_cov = filter_.covariance();
    const std::optional<core::Pose2> pose = Localize(lower_seen, upper_posts, stamp, predicted, predicted_cov, e);
    // The elevations' calibration in the loop, on this pair's pose from the posts' bearings, and
    // each camera's balls and obstacles corrected by it (the upper camera's before it is turned
    // onto the lower's azimuths, at the azimuths it was fitted at).
    std::optional<vision::VStereoDetections> lowered[2];
    if (c_.elevation_pairs > 0) {
      if (pose) CalibrateElevations(lower_frame, upper_frame, *pose);
      lowered[0] = vision::ElevationCorrected(lower_seen, elevation_[0].error());
      lowered[1] = vision::ElevationCorrected(upper_seen, elevation_[1].error());
      if (c_.azimuth_pairs > 0) lowered[1] = vision::AlignedToLower(*lowered[1], azimuth_.difference());
    }
    const vision::VStereoDetections& lower = lowered[0] ? *lowered[0] : lower_seen;
    const vision::VStereoDetections& upper = lowered[1] ? *lowered[1] : upper_posts;
    const core::Pose2 fused = filter_.world_T_robot();
    if (Finite(fused)) {
      fused_at_ = std::make_pair(fused, odom);
      Score("vstereo.fused", stamp, fused, e);
    } else {
      ++nan_count_;
    }
    Score("vstereo.odometry", stamp, DeadReckoning(odom), e);
    const core::Pose2 frame_pose = c_.obstacles_on_fused && fused_at_ ? fused_at_->first : DeadReckoning(odom);
    Obstacles(lower, upper, stamp, frame_pose, e);
  }

  // The four posts' robot-frame bearings, each from the lower camera, the upper one or both.
  std::vector<std::optional<std::pair<double, double>>> Bearings(const vision::VStereoDetections& lower,
                                                                const vision::VStereoDetections& upper) const {
    const std::vector<vision::ColourClass> classes = vision::VStereoDetectorOptions::FieldPostClasses();
    std::vector<std::optional<std::pair<double, double>>> out(classes.size());
    for (std::size_t i = 0; i < classes.size(); ++i) {
      double sum_w = 0.0;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (int k = 0; k < 2; ++k) {
        const vision::VStereoPost* post = (k == 0 ? lower : upper).Post(classes[i]);
        if (!post || !post->seen() || !std::isfinite(post->azimuth_rad) || !std::isfinite(post->sigma_rad)) continue;
        const Eigen::Vector3d d = mounts_[k].robot_R_sensor * localization::DirectionOf(post->azimuth_rad, 0.0);
        const double sigma = std::max(post->sigma_rad, c_.bearing_sigma_floor);
        const double w = 1.0 / (sigma * sigma);
        sum += w * d.head<2>();
        sum_w += w;
      }
      if (sum_w > 0.0 && sum.norm() > 0.0) {
        out[i] = std::make_pair(std::atan2(sum.y(), sum.x()), 1.0 / std::sqrt(sum_w));
      }
    }
    return out;
  }

  // The pair's pose fixes; returns the least-squares pose from the bearings alone, where it
  // converged, is observable and within lsq_max_sigma (not the one with the prediction's prior).
  std::optional<core::Pose2> Localize(const vision::VStereoDetections& lower, const vision::VStereoDetections& upper,
                                      double stamp, const core::Pose2& predicted,
                                      const localization::Mat3& predicted_cov, Estimate* e) {
    const auto bearings = Bearings(lower, upper);
    const std::array<localization::Vec2, 4> posts = c_.field.Posts();
    std::vector<localization::PostBearing> seen;
    double sigma_sum = 0.0;
    for (std::size_t i = 0; i < bearings.size() && i < posts.size(); ++i) {
      if (!bearings[i]) continue;
      seen.push_back({posts[i], bearings[i]->first});
      sigma_sum += bearings[i]->second;
    }
    if (seen.empty()) return std::nullopt;
    const double sigma = sigma_sum / static_cast<double>(seen.size());
    // Eq. (2), with all four.
    if (seen.size() == 4) {
      ++four_posts_;
      const localization::FourPostBearings four{seen[0].bearing, seen[1].bearing, seen[2].bearing, seen[3].bearing};
      localization::PaperEq2Options options = c_.paper;
      options.bearing_sigma = sigma;
      const localization::PaperFix fix = localization::SolvePaperEq2(c_.field, four, options);
      if (fix.singular || !fix.world_T_robot) {
        ++singular_;
      } else {
        Score("vstereo.paper", stamp, *fix.world_T_robot, e);
      }
    }
    // The least-squares pose, with the prediction as its prior where the bearings alone do not
    // fix it (the danger circle).
    localization::BearingPoseOptions options = c_.lsq;
    options.bearing_sigma = sigma;
    std::optional<localization::BearingPoseFix> lsq;
    if (seen.size() >= 3) lsq = localization::SolveBearingPose(seen, options);
    const bool weak = !lsq || !lsq->converged || !lsq->observable || lsq->position_sigma_max > c_.lsq_max_sigma;
    const std::optional<core::Pose2> from_bearings =
        weak || !Finite(lsq->world_T_robot) ? std::nullopt : std::optional<core::Pose2>(lsq->world_T_robot);
    if (weak && Finite(predicted) && predicted_cov.allFinite()) {
      const std::optional<localization::BearingPoseFix> with_prior =
          localization::SolveBearingPose(seen, options, localization::PosePrior{predicted, predicted_cov});
      if (with_prior && with_prior->converged) {
        lsq = with_prior;
        ++lsq_prior_;
      }
    }
    if (lsq && lsq->converged) {
      ++lsq_fixes_;
      Score("vstereo.lsq", stamp, lsq->world_T_robot, e);
      const double off = std::abs(predicted.translation().norm() - c_.field.SingularRadius());
      const char* band = off <= c_.on_band ? "vstereo.lsq.on_circle"
                         : off <= c_.near_band ? "vstereo.lsq.near_circle"
                                               : "vstereo.lsq.off_circle";
      Score(band, stamp, lsq->world_T_robot, e);
    }
    // The filter takes the bearings themselves (their sigma is the detector's).
    const localization::FilterUpdateCount count = filter_.UpdateBearings(seen);
    bearings_rejected_ += count.rejected;
    return from_bearings;
  }

  // Both cameras see one sphere: at the triangulated point (robot frame, on the lower camera's
  // axis), each camera's angular radius and distance give the ball's radius, and the two must
  // agree. A blob without an angular radius (none fitted) is not checked.
  bool BallSizesAgree(const vision::VStereoBlob& lower, const vision::VStereoBlob& upper,
                      const Eigen::Vector3d& p_robot) const {
    const std::optional<double> mismatch =
        internal::BallSizeMismatch(lower.angular_radius_rad, Eigen::Vector3d(0, 0, rig_.bz_lower),
                                   upper.angular_radius_rad, Eigen::Vector3d(0, 0, rig_.bz_upper), p_robot);
    return !mismatch || *mismatch <= c_.max_ball_size_mismatch;
  }

  void Obstacles(const vision::VStereoDetections& lower, const vision::VStereoDetections& upper, double stamp,
                 const core::Pose2& world_T_robot, Estimate* e) {
    const std::vector<vision::RadialMatch> matches = vision::MatchRadial(lower, upper);
    matches_ += static_cast<int>(matches.size());
    const Eigen::Isometry3d world_T_robot3 = world_T_robot.ToIsometry3();
    std::optional<Eigen::Vector3d> nearest;
    // Every frame pair's obstacles as one objects entry, an empty one included (what it did
    // not find counts as missed where a scenario's object_metrics scores it).
    ScoredEstimate all;
    all.name = "vstereo.objects";
    all.stamp = stamp;
    all.world_objects.emplace();
    for (const vision::RadialMatch& m : matches) {
      localization::CoaxialStereoOptions options = stereo_;
      options.lower.elevation_sigma = options.lower.azimuth_sigma = std::max(m.lower_sigma_rad, 1e-4);
      options.upper.elevation_sigma = options.upper.azimuth_sigma = std::max(m.upper_sigma_rad, 1e-4);
      localization::StereoRefusal why = localization::StereoRefusal::kNone;
      const Eigen::Vector3d e_lower = mounts_[0].robot_R_sensor * m.lower_ray;
      const Eigen::Vector3d e_upper = mounts_[1].robot_R_sensor * m.upper_ray;
      const std::optional<localization::StereoPoint> point =
          localization::TriangulateCoaxial(rig_, e_lower, e_upper, options, &why);
      if (!point) {
        for (std::size_t k = 0; k < kRefusals.size(); ++k) {
          if (kRefusals[k].first == why) ++refused_[k];
        }
        continue;
      }
      Eigen::Vector3d p_robot = point->p_robot;
      const bool ball = m.colour == vision::ColourClass::kBall;
      if (ball && !BallSizesAgree(lower.blobs[static_cast<std::size_t>(m.lower)],
                                  upper.blobs[static_cast<std::size_t>(m.upper)], p_robot)) {
        ++refused_ball_size_;
        continue;
      }
      if (!ball) {
        // An obstacle's foot, where its near side meets the floor (from the lower camera's axis):
        // its centre lies a radius further along the azimuth, the radius r from the half-width
        // a of its azimuth extent, r = (d + r) sin a (a vertical cylinder of the foot's range d).
        const double a = lower.blobs[static_cast<std::size_t>(m.lower)].azimuth_half_width_rad;
        const double d = p_robot.head<2>().norm();
        if (d > 0.0 && a > 0.0 && a < 0.5 * core::kPi) {
          const double r = d * std::sin(a) / (1.0 - std::sin(a));
          p_robot.head<2>() *= (d + r) / d;
        }
      }
      p_robot.head<2>() += mounts_[0].axis_xy;
      const Eigen::Vector3d world_p = world_T_robot3 * p_robot;
      if (!Finite(world_p)) {
        ++nan_count_;
        continue;
      }
      all.world_objects->push_back(runner::ObjectEstimate{vision::ColourClassName(m.colour), world_p});
      if (!ball) {
        ++other_obstacles_;
        continue;
      }
      ++obstacles_;
      ScoredEstimate s;
      s.name = "vstereo.obstacle";
      s.stamp = stamp;
      s.world_p_ball_3d = world_p;
      e->scored.push_back(s);
      if (!nearest || p_robot.head<2>().norm() < (world_T_robot3.inverse() * *nearest).head<2>().norm()) {
        nearest = world_p;
      }
    }
    e->scored.push_back(std::move(all));
    if (nearest) obstacle_ = nearest;
  }

  LocalizationConfig c_;
  core::Pose2 start_;
  core::Pose2 odometry_start_;
  internal::OdometryHistory odometry_{5.0};  // s
  std::array<RigMount, 2> mounts_;
  localization::VerticalRig rig_;
  localization::CoaxialStereoOptions stereo_;
  localization::BearingPoseFilter filter_;
  vision::RelativeAzimuthCalibration azimuth_;
  std::array<vision::ElevationCalibration, 2> elevation_;  // lower, upper
  std::optional<core::Pose2> last_pair_odom_;
  std::optional<std::pair<core::Pose2, core::Pose2>> fused_at_;  // (world_T_robot, odom_T_robot)
  std::array<std::optional<std::pair<double, VStereoSeen>>, 2> pending_;
  std::optional<Eigen::Vector3d> obstacle_;
  int pairs_ = 0, unpaired_ = 0, matches_ = 0, obstacles_ = 0, other_obstacles_ = 0;
  std::array<int, kRefusals.size()> refused_{};
  int refused_ball_size_ = 0;
  int four_posts_ = 0, singular_ = 0, lsq_fixes_ = 0, lsq_prior_ = 0, bearings_rejected_ = 0;
  int nan_count_ = 0;
  double total_ms_ = 0.0;
};

Maker<runner::Estimator> LocalizationFactory(config::MapReader& p, const StageSetup& setup) {
  LocalizationConfig c;
  c.file = setup.scenario_file;
  c.object_radius = setup.ball_radius;
  c.names = ReadRigNames(p);
  c.field.half_length = InRange(p, "half_length", c.field.half_length, 0.1, 50.0);
  c.field.half_width = InRange(p, "half_width", c.field.half_width, 0.1, 50.0);
  c.pair_tolerance = InRange(p, "pair_tolerance", c.pair_tolerance, 0.0, 0.05);
  const std::string pose = p.OptionalString("obstacle_pose").value_or("fused");
  if (pose != "fused" && pose != "odometry") {
    throw p.Error("obstacle_pose", "must be fused or odometry, but it is '" + pose + "'");
  }
  c.obstacles_on_fused = pose == "fused";
  const std::string rule = p.OptionalString("sign_rule").value_or("paper");
  if (rule != "paper" && rule != "predicted") {
    throw p.Error("sign_rule", "must be paper or predicted, but it is '" + rule + "'");
  }
  c.paper.sign_rule = rule == "paper" ? localization::SignRule::kPaper : localization::SignRule::kPredicted;
  c.paper.max_conditioning = InRange(p, "max_conditioning", c.paper.max_conditioning, 0.1, 1e6);
  c.lsq_max_sigma = InRange(p, "lsq_max_sigma", c.lsq_max_sigma, 1e-3, 10.0);
  c.on_band = InRange(p, "on_band", c.on_band, 0.0, 5.0);
  c.near_band = InRange(p, "near_band", c.near_band, 0.0, 5.0);
  if (c.near_band < c.on_band) {
    throw p.Error("near_band", "must be at least on_band (" + internal::Fmt(c.on_band) + " m)");
  }
  c.bearing_sigma_floor = InRange(p, "bearing_sigma_floor", c.bearing_sigma_floor, 1e-5, 0.1);
  c.max_ball_size_mismatch = InRange(p, "max_ball_size_mismatch", c.max_ball_size_mismatch, 0.01, 10.0);
  c.azimuth_pairs = internal::IntInRange(p, "azimuth_pairs", c.azimuth_pairs, 0, 1000);
  c.elevation_pairs = internal::IntInRange(p, "elevation_pairs", c.elevation_pairs, 0, 1000);
  c.post_height = InRange(p, "post_height", c.post_height, 0.01, 50.0);
  c.post_radius = InRange(p, "post_radius", c.post_radius, 0.0, 1.0);
  c.filter.bearing_sigma = InRange(p, "filter_bearing_sigma", c.filter.bearing_sigma, 1e-5, 0.5);
  if (const auto error = c.field.Validate()) {
    throw OptionsError(p, *error, {{"half_length", "half_length"}, {"half_width", "half_width"}}, "post rectangle");
  }
  if (const auto error = c.paper.Validate()) {
    throw OptionsError(p, *error, {{"max_conditioning", "max_conditioning"}}, "eq. (2) options");
  }
  if (const auto error = c.filter.Validate()) {
    throw OptionsError(p, *error, {{"bearing_sigma", "filter_bearing_sigma"}}, "filter options");
  }
  return [c](const RobotContext& robot) { return std::make_unique<VStereoEstimator>(c, robot); };
}

// ---------------------------------------------------------------------------------------------
// controller "vstereo_avoid"

struct AvoidConfig {
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double clearance = 0.5;  // m, centre to centre
  double speed = 0.3;      // m/s
  double gain = 1.5;       // 1/s
  double tolerance = 0.02;  // m
};

// Rotates a 2D vector by `angle` (rad).
Eigen::Vector2d Rotated(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The direction to head in from `me` to `goal` keeping `clearance` from `obstacle` (unit).
Eigen::Vector2d AvoidingDirection(const Eigen::Vector2d& me, const Eigen::Vector2d& goal,
                                  const std::optional<Eigen::Vector2d>& obstacle, double clearance) {
  const Eigen::Vector2d to_goal = goal - me;
  const Eigen::Vector2d straight = to_goal.normalized();
  if (!obstacle) return straight;
  const Eigen::Vector2d to_obstacle = *obstacle - me;
  const double d = to_obstacle.norm();
  if (d < 1e-6) return straight;
  const Eigen::Vector2d u = to_obstacle / d;
  if (d <= clearance) {
    // Inside the circle: out along the normal, turned towards the goal's side.
    const Eigen::Vector2d away = -u;
    const Eigen::Vector2d tangent(-u.y(), u.x());
    const double side = tangent.dot(straight) >= 0.0 ? 1.0 : -1.0;
    return (away + side * tangent).normalized();
  }
  // The straight way is clear when the obstacle is behind, beyond the goal, or off to the side.
  const double along = u.dot(straight) * d;
  const double across = std::abs(u.x() * straight.y() - u.y() * straight.x()) * d;
  if (along <= 0.0 || along >= to_goal.norm() + clearance || across >= clearance) return straight;
  const double half = std::asin(std::min(1.0, clearance / d));
  const Eigen::Vector2d left = Rotated(u, half), right = Rotated(u, -half);
  return left.dot(straight) >= right.dot(straight) ? left : right;
}

class AvoidController : public runner::Controller {
 public:
  AvoidController(const AvoidConfig& c, const RobotContext& robot)
      : c_(c), limits_(robot.limits), start_(robot.known_world_T_robot_start) {}

  sim::Twist2 Command(const runner::ControllerInput& in) override {
    const Estimate& e = in.estimate;
    if (!e.valid) return {};
    if (e.world_p_ball) obstacle_ = e.world_p_ball->head<2>();
    const Eigen::Vector2d me = e.world_T_robot.translation();
    const double left = (c_.goal - me).norm();
    if (left < c_.tolerance) done_ = true;
    if (done_ && left < 2.0 * c_.tolerance) return {};
    const Eigen::Vector2d dir = AvoidingDirection(me, c_.goal, obstacle_, c_.clearance);
    const double speed = std::min({c_.speed, c_.gain * left, limits_.max_speed});
    const Eigen::Vector2d v = speed * dir;
    const double c = std::cos(e.world_T_robot.yaw), s = std::sin(e.world_T_robot.yaw);
    sim::Twist2 cmd;
    cmd.vx = c * v.x() + s * v.y();
    cmd.vy = -s * v.x() + c * v.y();
    cmd.omega = std::clamp(3.0 * core::WrapAngle(start_.yaw - e.world_T_robot.yaw), -limits_.max_omega,
                           limits_.max_omega);
    return cmd;
  }

  std::vector<sim::Vec2> Course() const override { return {start_.translation(), c_.goal}; }
  int WaypointsReached() const override { return done_ ? 1 : 0; }
  bool Done() const override { return done_; }

 private:
  AvoidConfig c_;
  sim::RobotLimits limits_;
  core::Pose2 start_;
  std::optional<Eigen::Vector2d> obstacle_;
  bool done_ = false;
};

Maker<runner::Controller> AvoidFactory(config::MapReader& p, const StageSetup& /*setup*/) {
  AvoidConfig c;
  const std::vector<double> goal = p.NumberList("goal", 2);
  c.goal = Eigen::Vector2d(goal[0], goal[1]);
  c.clearance = InRange(p, "clearance", c.clearance, 0.0, 5.0);
  c.speed = InRange(p, "speed", c.speed, 0.01, 5.0);
  c.gain = InRange(p, "gain", c.gain, 0.01, 50.0);
  c.tolerance = InRange(p, "tolerance", c.tolerance, 0.001, 1.0);
  return [c](const RobotContext& robot) { return std::make_unique<AvoidController>(c, robot); };
}

}  // namespace

const std::vector<std::string>& VStereoPerceptionMetrics() {
  static const std::vector<std::string> names = {
      "vstereo.vision.frames.lower",      "vstereo.vision.frames.upper",      "vstereo.vision.balls_seen.lower",
      "vstereo.vision.balls_seen.upper",  "vstereo.vision.posts_seen.lower",  "vstereo.vision.posts_seen.upper",
      "vstereo.vision.time_ms.mean",
      "vstereo.calibration.centre_frames.lower", "vstereo.calibration.centre_frames.upper",
      "vstereo.calibration.centre_shift_px.lower.x", "vstereo.calibration.centre_shift_px.lower.y",
      "vstereo.calibration.centre_shift_px.upper.x", "vstereo.calibration.centre_shift_px.upper.y"};
  return names;
}

const std::vector<std::string>& VStereoLocalizationMetrics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"vstereo.frame_pairs",       "vstereo.unpaired_frames",
                                  "vstereo.matches",           "vstereo.obstacles",
                                  "vstereo.other_obstacles",
                                  "vstereo.paper.four_posts",  "vstereo.paper.singular_share",
                                  "vstereo.lsq.prior_share",   "vstereo.fused.bearings_rejected",
                                  "vstereo.nan_count",         "vstereo.time_ms.mean",
                                  "vstereo.calibration.azimuth_pairs", "vstereo.calibration.relative_azimuth_deg",
                                  "vstereo.calibration.relative_azimuth_cos_deg",
                                  "vstereo.calibration.relative_azimuth_sin_deg"};
    for (const char* k : {"lower", "upper"}) {
      for (const char* term : {"_pairs.", "_deg.", "_cos_deg.", "_sin_deg."}) {
        n.push_back(std::string("vstereo.calibration.elevation") + term + k);
      }
    }
    for (const auto& r : kRefusals) n.push_back(std::string("vstereo.refused.") + r.second);
    for (const char* pose : {"vstereo.paper", "vstereo.lsq", "vstereo.fused", "vstereo.odometry", "vstereo.lsq.on_circle",
                             "vstereo.lsq.near_circle", "vstereo.lsq.off_circle"}) {
      for (std::string& s : runner::ScoredMetricNames(pose, runner::ScoredKind::kPose)) n.push_back(std::move(s));
    }
    for (std::string& s : runner::ScoredMetricNames("vstereo.obstacle", runner::ScoredKind::kBall3d)) {
      n.push_back(std::move(s));
    }
    for (std::string& s : runner::ScoredMetricNames("vstereo.objects", runner::ScoredKind::kObjects)) {
      n.push_back(std::move(s));
    }
    return n;
  }();
  return names;
}

void AddVStereo(runner::Registry* registry) {
  registry->AddPerception(
      "vstereo", {"vertical omni stereo: posts and balls in the lower and upper hyperbolic images, from pixels",
                  PerceptionFactory, VStereoPerceptionMetrics(), false});
  registry->AddEstimator(
      "vstereo", {"vertical omni stereo: radial matching, eq. (1) obstacles, eq. (2), least-squares and filtered "
                  "pose from the four posts",
                  LocalizationFactory, VStereoLocalizationMetrics(), false});
  registry->AddController(
      "vstereo_avoid", {"drives to a goal on the estimated pose, around the nearest triangulated obstacle",
                        AvoidFactory, {}, true});
}

}  // namespace omnisim::pipelines
