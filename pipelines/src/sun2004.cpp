#include "omnisim/pipelines/sun2004.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"
#include "omnisim/localization/cases.h"
#include "omnisim/localization/frame_localizer.h"
#include "omnisim/localization/pose_filter.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/ball_tracker.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/perception.h"
#include "omnisim/vision/sun2004_calibration.h"
#include "mirror_landmarks.h"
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

const char* const kKNames[3] = {"goal_yellow", "goal_blue", "ball"};

// What the "sun2004" perception hands its estimator (PerceptionOutput::observations): one
// frame's landmarks read through two sets of range tables. `paper`: the paper's Lagrange
// table fitted on the scenario's calibration frames; `refined`: the refined variants' (the
// believed model at the image scale those frames fit). Without calibration frames both are the
// believed model's tables over its ring.
struct Sun2004Observations {
  localization::Observations paper;
  localization::Observations refined;
};

// ---------------------------------------------------------------------------------------------
// perception "sun2004"

struct PerceptionConfig {
  std::string file;    // the scenario file (for errors at run start)
  std::string camera;  // "" = the robot's only camera
  double ball_radius = sim::kFifaSize5Radius;  // m, the world's ball
  vision::ColourThresholds colours;
  vision::PerceptionOptions options;
  bool compare_original = false;
};

class Sun2004PerceptionStage : public runner::Perception {
 public:
  Sun2004PerceptionStage(const PerceptionConfig& config, const RobotContext& robot)
      : config_(config),
        camera_(PickCamera(config, robot)),
        perception_(Make(config, camera_)),
        ball_radius_(config.ball_radius),
        compare_original_(config.compare_original) {}

  // The scenario's calibration frames of this camera (vision/sun2004_calibration.h): from then
  // on the paper's observations read the Lagrange table over the image circle found in them,
  // the refined ones the believed model at the fitted image scale over the same circle.
  void Calibrate(const std::vector<runner::CalibrationFrame>& frames) override {
    std::vector<vision::CalibrationImage> images;
    for (const runner::CalibrationFrame& f : frames) {
      if (f.frame.camera != camera_.name || f.frame.image.empty()) continue;
      images.push_back({f.frame.image, f.distance_m, f.azimuth_rad, f.check});
    }
    if (images.empty()) return;
    const vision::PerceptionOptions& o = perception_->options();
    try {
      calibration_ = vision::CalibrateSun2004(images, *camera_.model, camera_.robot_T_sensor.translation().z(),
                                              o.sensor_yaw, ball_radius_, config_.colours, o);
      const cv::Size size = images.front().image.size();
      paper_ = std::make_unique<vision::Sun2004Perception>(vision::PaperPerception(*calibration_, size, config_.colours, o));
      perception_ = std::make_unique<vision::Sun2004Perception>(
          vision::RefinedPerception(*calibration_, size, config_.colours, o));
    } catch (const std::invalid_argument& e) {
      throw config::InputError(config_.file, 0, "calibration_frames",
                               "camera '" + camera_.name + "': " + e.what());
    }
  }

  PerceptionOutput Process(const runner::CameraFrame& frame) override {
    PerceptionOutput out;
    out.stamp = frame.stamp;
    out.camera = frame.camera;
    if (frame.camera != camera_.name || frame.image.empty()) return out;  // another camera, or blank
    const auto t0 = Clock::now();
    vision::PerceptionDebug debug;
    Sun2004Observations both;
    localization::Observations obs =
        perception_->Process(frame.image, frame.stamp, compare_original_ || paper_ ? &debug : nullptr);
    // Without calibration frames the paper's observations are the refined ones (the believed
    // model's tables over its ring).
    if (paper_) both.paper = paper_->FromLabels(debug.labels, frame.stamp);
    total_ms_ += Ms(Clock::now() - t0);
    ++frames_;
    if (compare_original_) {
      // An evaluation beside the pipeline (not timed): K here and in the original image.
      const vision::KComparison k = vision::CompareK(*perception_, frame.image, obs, debug);
      for (int c = 0; c < 3; ++c) {
        if (k.panorama[c]) k_panorama_[c].push_back(*k.panorama[c]);
        if (k.original[c]) k_original_[c].push_back(*k.original[c]);
      }
    }
    const double yaw = perception_->options().sensor_yaw;
    auto detect = [&](const std::string& label, double bearing, std::optional<double> range,
                      double height) {
      runner::Detection d;
      d.label = label;
      const double azimuth = bearing - yaw;  // in the sensor frame
      d.sensor_direction = Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0.0);
      d.range = range;
      if (range) {
        // The pixel of the floor contact (the ball's centre) at that bearing and range.
        const Eigen::Vector3d robot_p(*range * std::cos(bearing), *range * std::sin(bearing), height);
        const Eigen::Vector3d sensor_p = camera_.robot_T_sensor.inverse() * robot_p;
        if (const auto px = camera_.model->Project(sensor_p)) d.pixel = *px;
        d.sensor_direction = sensor_p.normalized();
      }
      out.detections.push_back(d);
    };
    for (const localization::GoalObservation& g : obs.goals) {
      detect(std::string("goal_") + localization::GoalColourName(g.colour), g.bearing_centroid,
             g.range_centre, 0.0);
    }
    for (const localization::PostObservation& p : obs.posts) {
      detect(std::string("post_") + (p.side_known ? localization::GoalColourName(p.side) : "unknown"),
             p.bearing, p.range, 0.0);
    }
    if (obs.ball) detect("ball", obs.ball->bearing, obs.ball->range, ball_radius_);
    if (!paper_) both.paper = obs;
    both.refined = std::move(obs);
    out.observations = std::move(both);
    return out;
  }

  void AddMetrics(MetricValues* m) const override {
    (*m)["sun2004.vision.frames"] = frames_;
    (*m)["timing.vision_ms.mean"] = frames_ > 0 ? total_ms_ / frames_ : 0.0;
    if (calibration_) {
      const vision::Sun2004Calibration& c = *calibration_;
      const std::string p = "sun2004.calibration.";
      (*m)[p + "frames"] = c.frames;
      (*m)[p + "markers_found"] = c.markers_found;
      (*m)[p + "nodes"] = static_cast<double>(c.floor_nodes.size());
      (*m)[p + "range_max_m"] = c.floor_nodes.back().distance_m;
      (*m)[p + "circle.cx_px"] = c.circle.cx;
      (*m)[p + "circle.cy_px"] = c.circle.cy;
      (*m)[p + "circle.outer_px"] = c.circle.outer_radius;
      (*m)[p + "circle.inner_px"] = c.circle.inner_radius;
      (*m)[p + "refined.scale"] = c.refined_scale;
      for (const auto& [name, r] : {std::pair<const char*, const vision::CalibrationResidual*>{"paper", &c.paper_residual},
                                    {"refined", &c.refined_residual}}) {
        (*m)[p + name + ".checks"] = r->checks;
        (*m)[p + name + ".checks_outside"] = r->missing;
        if (r->checks == 0) continue;
        (*m)[p + name + ".residual_m.mean"] = r->mean_m;
        (*m)[p + name + ".residual_m.max"] = r->max_m;
      }
    }
    if (!compare_original_) return;
    for (int c = 0; c < 3; ++c) {
      for (const auto& [where, values] : {std::pair<const char*, const std::vector<double>*>{"panorama", &k_panorama_[c]},
                                          {"original", &k_original_[c]}}) {
        const std::string name = std::string("sun2004.k.") + where + "." + kKNames[c];
        (*m)[name + ".count"] = static_cast<double>(values->size());
        if (values->empty()) continue;
        double sum = 0.0, sum2 = 0.0;
        for (double v : *values) {
          sum += v;
          sum2 += v * v;
        }
        const double n = static_cast<double>(values->size()), mean = sum / n;
        (*m)[name + ".mean"] = mean;
        // The spread over the frames, relative: std / mean (the invariance the paper claims).
        (*m)[name + ".cv"] = std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / mean;
      }
    }
  }

 private:
  static runner::CameraInfo PickCamera(const PerceptionConfig& c, const RobotContext& robot) {
    return internal::PickCamera(c.file, "perception", c.camera, robot, "the mirror camera");
  }

  static std::unique_ptr<vision::Sun2004Perception> Make(const PerceptionConfig& c,
                                                         const runner::CameraInfo& camera) {
    return internal::MakeMirrorLandmarkPerception(c.file, "perception.camera", camera, c.ball_radius, c.colours,
                                                  c.options);
  }

  PerceptionConfig config_;
  runner::CameraInfo camera_;
  std::unique_ptr<vision::Sun2004Perception> perception_;  // the refined variants' (and, uncalibrated, the paper's)
  std::unique_ptr<vision::Sun2004Perception> paper_;       // the paper's tables, once calibrated
  std::optional<vision::Sun2004Calibration> calibration_;
  double ball_radius_;
  bool compare_original_;
  int frames_ = 0;
  double total_ms_ = 0.0;
  std::vector<double> k_panorama_[3], k_original_[3];
};

Maker<runner::Perception> PerceptionFactory(config::MapReader& p, const StageSetup& setup) {
  PerceptionConfig c;
  c.file = setup.scenario_file;
  const std::string folder = fs::path(setup.scenario_file).parent_path().string();
  const std::string colours_file =
      scene::ResolveDataFile(p, "colours", p.String("colours"), folder, "colour-thresholds file");
  c.colours = vision::ReadColourThresholds(colours_file);
  c.camera = p.OptionalString("camera").value_or("");
  c.ball_radius = InRange(p, "ball_radius", setup.ball_radius, 0.01, 1.0);
  vision::PerceptionOptions& o = c.options;
  o.min_goal_e = InRange(p, "min_goal_e", o.min_goal_e, 0.0, 100.0);
  o.bottom_offset_rows = InRange(p, "bottom_offset_rows", o.bottom_offset_rows, -5.0, 5.0);
  o.radius_sigma_px = InRange(p, "radius_sigma_px", o.radius_sigma_px, 1e-3, 100.0);
  o.blobs.merge_seam = p.OptionalBool("merge_seam").value_or(o.blobs.merge_seam);
  c.compare_original = p.OptionalBool("compare_original").value_or(false);
  if (const auto error = o.Validate()) {
    throw OptionsError(p, *error, {{"min_goal_e", "min_goal_e"}, {"bottom_offset_rows", "bottom_offset_rows"},
                                   {"radius_sigma_px", "radius_sigma_px"}},
                       "perception options");
  }
  return [c](const RobotContext& robot) { return std::make_unique<Sun2004PerceptionStage>(c, robot); };
}

// ---------------------------------------------------------------------------------------------
// localization "sun2004"

enum class Use { kFused, kFrame, kPaper };

struct LocalizationConfig {
  localization::FieldMap map;
  Use use = Use::kFused;
  bool known_start = false;
  bool forced_cases = false;
  double ball_radius = sim::kFifaSize5Radius;  // m, the world's ball
};

const char* const kCaseNames[] = {"none", "I", "II", "III", "IV"};

class Sun2004Estimator : public runner::Estimator {
 public:
  Sun2004Estimator(const LocalizationConfig& c, const RobotContext& robot)
      : use_(c.use), forced_cases_(c.forced_cases), ball_radius_(c.ball_radius),
        paper_(c.map, FrameOptions(false)),
        frame_(c.map, FrameOptions(true)), filter_(c.map) {
    if (c.known_start) {
      localization::Mat3 cov = localization::Mat3::Zero();
      cov.diagonal() << 0.01, 0.01, 0.001;
      filter_.Initialise(robot.known_world_T_robot_start, cov, 0.0);
    }
  }

  Estimate Update(const EstimatorInput& in) override {
    odometry_.Add(in.t, in.odometry.odom_T_robot);
    Estimate e;
    for (const PerceptionOutput& p : in.perceptions) {
      const auto* both = std::any_cast<Sun2004Observations>(&p.observations);
      Sun2004Observations single;  // a perception with one reading: the same for both
      if (both == nullptr) {
        const auto* one = std::any_cast<localization::Observations>(&p.observations);
        if (one == nullptr) continue;  // another pipeline's or a blank frame's output
        single.paper = single.refined = *one;
        both = &single;
      }
      const localization::Observations* obs = &both->refined;
      const auto t0 = Clock::now();
      const localization::OdometryReading odo{p.stamp, odometry_.At(p.stamp)};
      const localization::CaseEstimate paper = paper_.Step(both->paper, odo);
      const localization::CaseEstimate frame = frame_.Step(*obs, odo);
      const localization::FilterEstimate fused = filter_.Step(*obs, odo);
      ++frames_;
      ++case_counts_[static_cast<int>(frame.which)];
      ++paper_case_counts_[static_cast<int>(paper.which)];
      std::optional<localization::Pose2> chosen;
      if (use_ == Use::kPaper && paper.valid()) chosen = paper.world_T_robot;
      if (use_ == Use::kFrame && frame.valid()) chosen = frame.world_T_robot;
      if (use_ == Use::kFused && fused.initialised) chosen = fused.world_T_robot;
      // The ball as the chosen estimate's observations saw it (the paper's tables for `paper`).
      const localization::Observations& seen = use_ == Use::kPaper ? both->paper : *obs;
      if (chosen && seen.ball) {
        const vision::WorldBall ball = vision::BallInWorld(*seen.ball, *chosen);
        ball_.Update(p.stamp, ball.position, ball.sigma);
      }
      total_ms_ += Ms(Clock::now() - t0);
      for (const auto& [prefix, estimate] : {std::pair<std::string, const localization::CaseEstimate*>{
                                                 "sun2004.", &frame},
                                             {"sun2004.paper.", &paper}}) {
        if (!estimate->valid()) continue;
        const sim::Pose2 pose = estimate->world_T_robot;
        e.scored.push_back({prefix + "frame", p.stamp, pose, std::nullopt});
        e.scored.push_back({prefix + "case_" + kCaseNames[static_cast<int>(estimate->which)],
                            p.stamp, pose, std::nullopt});
      }
      if (fused.initialised) {
        e.scored.push_back({"sun2004.fused", p.stamp, fused.world_T_robot, std::nullopt});
      }
      if (seen.ball && chosen) {
        if (const auto b = ball_.Predict(p.stamp)) {
          e.scored.push_back({"sun2004.ball", p.stamp, std::nullopt, b->position});
        }
      }
      if (forced_cases_) AddForcedCases(*both, p.stamp, &e);
      if (chosen) {
        fix_ = *chosen;
        fix_odometry_ = odo.odom_T_robot;
      }
    }
    e.stamp = in.t;
    if (fix_) {
      // The estimate at the frame's stamp carried to now by the odometry since.
      const localization::Pose2 now =
          *fix_ * localization::Between(fix_odometry_, in.odometry.odom_T_robot);
      e.valid = true;
      e.world_T_robot = now;
      if (const auto b = ball_.Predict(in.t)) {
        // On the floor: its centre one radius up.
        e.world_p_ball = Eigen::Vector3d(b->position.x(), b->position.y(), ball_radius_);
        e.world_v_ball = Eigen::Vector3d(b->velocity.x(), b->velocity.y(), 0.0);
      }
    }
    return e;
  }

  void AddMetrics(MetricValues* m) const override {
    (*m)["sun2004.frames"] = frames_;
    for (int k = 0; k < 5; ++k) {
      (*m)[std::string("sun2004.case_share.") + kCaseNames[k]] =
          frames_ > 0 ? static_cast<double>(case_counts_[k]) / frames_ : 0.0;
      (*m)[std::string("sun2004.paper.case_share.") + kCaseNames[k]] =
          frames_ > 0 ? static_cast<double>(paper_case_counts_[k]) / frames_ : 0.0;
    }
    (*m)["timing.localization_ms.mean"] = frames_ > 0 ? total_ms_ / frames_ : 0.0;
  }

 private:
  // Cases II and III forced on a frame that has more (an evaluation, not the pipeline): each
  // goal seen, alone (Case II) and with the frame's corner posts (Case III), the other goal
  // dropped, solved by both localizers without state.
  void AddForcedCases(const Sun2004Observations& both, double stamp, Estimate* e) const {
    for (const auto& [prefix, localizer, obs] :
         {std::tuple<std::string, const localization::FrameLocalizer*, const localization::Observations*>{
              "sun2004.forced.", &frame_, &both.refined},
          {"sun2004.paper.forced.", &paper_, &both.paper}}) {
      for (const localization::GoalObservation& goal : obs->goals) {
        localization::Observations one;
        one.time = obs->time;
        one.goals = {goal};
        localization::Observations with_posts = one;
        with_posts.posts = obs->posts;
        for (const auto& [name, input, want] :
             {std::tuple<const char*, const localization::Observations*, localization::LocalizationCase>{
                  "case_II", &one, localization::LocalizationCase::kII},
              {"case_III", &with_posts, localization::LocalizationCase::kIII}}) {
          if (want == localization::LocalizationCase::kIII && obs->posts.empty()) continue;
          const std::optional<localization::CaseEstimate> solved = localizer->Solve(*input);
          if (solved && solved->which == want) {
            e->scored.push_back({prefix + name, stamp, solved->world_T_robot, std::nullopt});
          }
        }
      }
    }
  }

  static localization::FrameLocalizerOptions FrameOptions(bool refine) {
    localization::FrameLocalizerOptions o;
    o.refine = refine;
    return o;
  }

  Use use_;
  bool forced_cases_;
  double ball_radius_;
  localization::FrameLocalizer paper_;  // the paper's closed forms
  localization::FrameLocalizer frame_;  // the same cases refined by least squares
  localization::PoseFilter filter_;
  vision::BallTracker ball_;
  // The odometry of the last seconds, read at a frame's stamp (interpolated).
  internal::OdometryHistory odometry_{5.0};  // s
  std::optional<localization::Pose2> fix_;
  localization::Pose2 fix_odometry_;
  int frames_ = 0;
  int case_counts_[5] = {0, 0, 0, 0, 0};
  int paper_case_counts_[5] = {0, 0, 0, 0, 0};
  double total_ms_ = 0.0;
};

Maker<runner::Estimator> LocalizationFactory(config::MapReader& p, const StageSetup& setup) {
  LocalizationConfig c;
  c.map = FieldMapFromWorld(internal::WorldOf(setup), setup.world_file);
  c.ball_radius = setup.ball_radius;
  const std::string use = p.OptionalString("use").value_or("fused");
  if (use == "fused") {
    c.use = Use::kFused;
  } else if (use == "frame") {
    c.use = Use::kFrame;
  } else if (use == "paper") {
    c.use = Use::kPaper;
  } else {
    throw p.Error("use", "must be fused, frame or paper, but it is '" + use + "'");
  }
  const std::string start = p.OptionalString("start").value_or("unknown");
  if (start != "unknown" && start != "known") {
    throw p.Error("start", "must be unknown or known, but it is '" + start + "'");
  }
  c.known_start = start == "known";
  c.forced_cases = p.OptionalBool("forced_cases").value_or(false);
  return [c](const RobotContext& robot) { return std::make_unique<Sun2004Estimator>(c, robot); };
}

}  // namespace

const std::vector<std::string>& Sun2004PerceptionMetrics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"sun2004.vision.frames", "timing.vision_ms.mean"};
    for (const char* c : {"frames", "markers_found", "nodes", "range_max_m", "circle.cx_px", "circle.cy_px",
                          "circle.outer_px", "circle.inner_px", "refined.scale"}) {
      n.push_back(std::string("sun2004.calibration.") + c);
    }
    for (const char* t : {"paper", "refined"}) {
      for (const char* c : {"checks", "checks_outside", "residual_m.mean", "residual_m.max"}) {
        n.push_back(std::string("sun2004.calibration.") + t + "." + c);
      }
    }
    for (const char* where : {"panorama", "original"}) {
      for (const char* landmark : kKNames) {
        for (const char* stat : {"count", "mean", "cv"}) {
          n.push_back(std::string("sun2004.k.") + where + "." + landmark + "." + stat);
        }
      }
    }
    return n;
  }();
  return names;
}

const std::vector<std::string>& Sun2004LocalizationMetrics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"sun2004.frames", "timing.localization_ms.mean"};
    std::vector<std::string> scored = {"sun2004.fused"};
    for (const std::string prefix : {"sun2004.", "sun2004.paper."}) {
      for (const char* c : kCaseNames) n.push_back(prefix + "case_share." + c);
      scored.push_back(prefix + "frame");
      for (const char* c : {"I", "II", "III", "IV"}) scored.push_back(prefix + "case_" + c);
      for (const char* c : {"II", "III"}) scored.push_back(prefix + "forced.case_" + c);
    }
    for (const std::string& s : scored) {
      n.push_back(s + ".count");
      for (const char* q : {"position_error_m", "heading_error_deg"}) {
        for (const char* stat : {"mean", "p95", "max"}) n.push_back(s + "." + q + "." + stat);
      }
    }
    n.push_back("sun2004.ball.count");
    for (const char* stat : {"mean", "p95", "max"}) {
      n.push_back(std::string("sun2004.ball.position_error_m.") + stat);
    }
    return n;
  }();
  return names;
}

void AddSun2004(runner::Registry* registry) {
  registry->AddPerception(
      "sun2004", {"Sun et al. 2004: conical-mirror colour blobs in the cylindrical panorama",
                  PerceptionFactory, Sun2004PerceptionMetrics(), false});
  registry->AddEstimator(
      "sun2004", {"Sun et al. 2004: four-case frame-by-frame localization, EKF and ball tracker",
                  LocalizationFactory, Sun2004LocalizationMetrics(), false});
}

}  // namespace omnisim::pipelines
