#include "omnisim/pipelines/stuttgart.h"

#include <algorithm>
#include <any>
#include <array>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"
#include "omnisim/localization/observation.h"
#include "omnisim/localization/pose_filter.h"
#include "omnisim/localization/stuttgart.h"
#include "omnisim/localization/stuttgart_ball_flight.h"
#include "omnisim/localization/stuttgart_calibration.h"
#include "omnisim/localization/stuttgart_tracker.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/ball_detector.h"
#include "omnisim/vision/calibration.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/scene/goal_geometry.h"
#include "omnisim/scene/world.h"
#include "omnisim/sim/ball.h"
#include "omnisim/sim/world.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/perception.h"
#include "drive_to.h"
#include "mirror_landmarks.h"
#include "odometry_history.h"
#include "stage_util.h"

namespace omnisim::pipelines {

namespace {

namespace fs = std::filesystem;
using internal::Clock;
using internal::InRange;
using internal::IntInRange;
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

// What perception "stuttgart_ball" hands its estimator (PerceptionOutput::observations).
struct StuttgartBallSeen {
  bool omni = false;                          // the omni camera's frame (else the front one's)
  std::optional<vision::BallCandidate> ball;  // the best candidate; nullopt: not seen
  // With `landmarks: true`, on the omni camera's frames: Sun et al.'s goals and corner posts.
  std::optional<localization::Observations> landmarks;
};

// The scored estimates, in the order of the paper's tables, then ours.
enum Method { kOmni = 0, kPerspective, kTriangulation, kCombination, kTracker, kMethodCount };
const char* const kMethodNames[kMethodCount] = {"omni", "perspective", "triangulation",
                                                "combination", "tracker"};
// The name prefixes a scenario may choose (the registry declares every metric beforehand).
const char* const kPrefixes[] = {"stuttgart", "stuttgart.kick", "stuttgart.keeper",
                                 "stuttgart.decalibrated"};

// The two cameras' names, `omni` and `front` keys of either stage.
// `front: none`: an omni camera alone (the MSL match's robots; only the omni-only method and
// the tracker on omni rays then have frames).
struct RigNames {
  std::string omni = "omni", front = "front";
  bool has_front() const { return front != "none"; }
};

RigNames ReadRigNames(config::MapReader& p) {
  RigNames n;
  std::tie(n.omni, n.front) = internal::ReadCameraPair(p, "omni", n.omni, "front", n.front);
  return n;
}

// The robot's camera `name`, which must be of the kind the stage needs.
runner::CameraInfo RigCamera(const std::string& file, const std::string& stage, const std::string& key,
                             const std::string& name, const RobotContext& robot, bool mirror) {
  const auto kind = [mirror](const optics::Camera& camera) {
    const std::string model(camera.model_name());
    return mirror == (model == "hyperbolic" || model == "conical" || model == "fisheye");
  };
  return internal::PickCameraOfKind(file, stage, key, name, robot, mirror ? "the omni camera" : "the front camera",
                                    kind, mirror ? "a mirror or fisheye camera" : "a perspective camera");
}

// ---------------------------------------------------------------------------------------------
// perception "stuttgart_ball"

struct PerceptionConfig {
  std::string file;
  RigNames names;
  vision::ColourThresholds colours;
  vision::BallDetectorOptions options;
  int mirror_centre_frames = 0;  // 0: the camera file's principal point
  bool landmarks = false;        // also Sun et al.'s goals and posts in the omni image
  double ball_radius = sim::kFifaSize5Radius;  // m, the world's ball
};

// A hyperbolic camera's principal point (its rim's centre in the image); nullopt for other models.
std::optional<Eigen::Vector2d> PrincipalPoint(const optics::Camera& camera) {
  const auto* hyperbolic = std::get_if<optics::HyperbolicCamera>(&camera.model());
  if (!hyperbolic) return std::nullopt;
  return Eigen::Vector2d(hyperbolic->params().pinhole.cx, hyperbolic->params().pinhole.cy);
}

// The mirror camera with its principal point (the image of the mirror axis, the rim's centre)
// moved to `centre`.
optics::Camera WithPrincipalPoint(const optics::Camera& camera, const Eigen::Vector2d& centre) {
  const auto* hyperbolic = std::get_if<optics::HyperbolicCamera>(&camera.model());
  if (!hyperbolic) throw std::invalid_argument("the mirror centre is estimated for hyperbolic cameras only");
  optics::HyperbolicCamera::Params p = hyperbolic->params();
  p.pinhole.cx = centre.x();
  p.pinhole.cy = centre.y();
  return optics::Camera(optics::HyperbolicCamera(p));
}

class BallPerceptionStage : public runner::Perception {
 public:
  BallPerceptionStage(const PerceptionConfig& c, const RobotContext& robot)
      : names_(c.names), lut_(c.colours), options_(c.options), mirror_centre_frames_(c.mirror_centre_frames) {
    const runner::CameraInfo omni = RigCamera(c.file, "perception", "omni", c.names.omni, robot, true);
    if (mirror_centre_frames_ > 0 && omni.model->model_name() != "hyperbolic") {
      throw config::InputError(c.file, 0, "robots." + robot.robot + ".perception.mirror_centre_frames",
                               "the mirror centre is estimated for a hyperbolic omni camera, but '" + omni.name +
                                   "' is " + std::string(omni.model->model_name()));
    }
    omni_model_ = *omni.model;
    believed_centre_ = PrincipalPoint(*omni_model_).value_or(Eigen::Vector2d::Zero());
    detectors_[0] = std::make_unique<vision::BallDetector>(vision::BallImageGeometry::FromCamera(*omni_model_),
                                                           c.options);
    if (c.names.has_front()) {
      const runner::CameraInfo front = RigCamera(c.file, "perception", "front", c.names.front, robot, false);
      detectors_[1] = std::make_unique<vision::BallDetector>(vision::BallImageGeometry::FromCamera(*front.model),
                                                             c.options);
    }
    if (c.landmarks) {
      landmarks_ = internal::MakeMirrorLandmarkPerception(c.file, "robots." + robot.robot + ".perception.landmarks",
                                                          omni, c.ball_radius, c.colours, vision::PerceptionOptions{});
    }
  }

  PerceptionOutput Process(const runner::CameraFrame& frame) override {
    PerceptionOutput out;
    out.stamp = frame.stamp;
    out.camera = frame.camera;
    const int which = frame.camera == names_.omni ? 0 : names_.has_front() && frame.camera == names_.front ? 1 : -1;
    if (which < 0 || frame.image.empty()) return out;  // another camera, or blank
    if (which == 0 && static_cast<int>(centres_.size()) < mirror_centre_frames_) EstimateMirrorCentre(frame.image);
    const auto t0 = Clock::now();
    const vision::BallDetections found = detectors_[which]->Detect(frame.image, lut_);
    total_ms_ += Ms(Clock::now() - t0);
    ++frames_[which];
    StuttgartBallSeen seen;
    seen.omni = which == 0;
    if (!found.balls.empty()) {
      ++seen_[which];
      seen.ball = found.balls.front();
      runner::Detection d;
      d.label = "ball";
      d.pixel = seen.ball->centre;
      if (const auto ray = frame.model->Unproject(seen.ball->centre)) d.sensor_direction = ray->direction;
      out.detections.push_back(d);
    }
    if (which == 0 && landmarks_) {
      const auto t1 = Clock::now();
      seen.landmarks = landmarks_->Process(frame.image, frame.stamp, nullptr);
      landmark_ms_ += Ms(Clock::now() - t1);
      ++landmark_frames_;
    }
    out.observations = seen;
    return out;
  }

  void AddMetrics(MetricValues* m) const override {
    const char* const which[2] = {"omni", "front"};
    for (int k = 0; k < 2; ++k) {
      (*m)[std::string("stuttgart.vision.frames.") + which[k]] = frames_[k];
      (*m)[std::string("stuttgart.vision.seen_share.") + which[k]] =
          frames_[k] > 0 ? static_cast<double>(seen_[k]) / frames_[k] : 0.0;
    }
    const int frames = frames_[0] + frames_[1];
    (*m)["stuttgart.vision.time_ms.mean"] = frames > 0 ? total_ms_ / frames : 0.0;
    if (landmarks_) {
      (*m)["stuttgart.vision.landmarks_ms.mean"] = landmark_frames_ > 0 ? landmark_ms_ / landmark_frames_ : 0.0;
    }
    if (mirror_centre_frames_ > 0) {
      (*m)["stuttgart.vision.mirror_centre_frames"] = static_cast<double>(centres_.size());
      if (!centres_.empty()) {
        const Eigen::Vector2d shift = PrincipalPoint(*omni_model_).value_or(believed_centre_) - believed_centre_;
        (*m)["stuttgart.vision.mirror_centre_shift_px.x"] = shift.x();
        (*m)["stuttgart.vision.mirror_centre_shift_px.y"] = shift.y();
      }
    }
  }

 private:
  // Beyond the paper: the mirror's centre in the image from the rim (the bright mirror against
  // the dark housing, vision::EstimateImageCircle) of the first frames; the median of the
  // estimates so far replaces the camera file's principal point for the omni detector.
  void EstimateMirrorCentre(const cv::Mat& image) {
    const std::optional<vision::CircleEstimate> c = vision::EstimateImageCircle(image);
    if (!c || c->inliers < 100) {
      centres_.push_back(std::nullopt);
      return;
    }
    centres_.push_back(Eigen::Vector2d(c->circle.cx, c->circle.cy));
    std::vector<double> xs, ys;
    for (const auto& e : centres_) {
      if (!e) continue;
      xs.push_back(e->x());
      ys.push_back(e->y());
    }
    auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    omni_model_ = WithPrincipalPoint(*omni_model_, Eigen::Vector2d(median(xs), median(ys)));
    detectors_[0] = std::make_unique<vision::BallDetector>(vision::BallImageGeometry::FromCamera(*omni_model_),
                                                           options_);
  }

  RigNames names_;
  vision::ColourLut lut_;
  vision::BallDetectorOptions options_;
  int mirror_centre_frames_;
  std::optional<optics::Camera> omni_model_;  // the omni camera as the detector uses it
  Eigen::Vector2d believed_centre_ = Eigen::Vector2d::Zero();
  std::vector<std::optional<Eigen::Vector2d>> centres_;
  std::array<std::unique_ptr<vision::BallDetector>, 2> detectors_;
  std::array<int, 2> frames_{0, 0}, seen_{0, 0};
  double total_ms_ = 0.0;
  std::unique_ptr<vision::Sun2004Perception> landmarks_;
  int landmark_frames_ = 0;
  double landmark_ms_ = 0.0;
};

Maker<runner::Perception> PerceptionFactory(config::MapReader& p, const StageSetup& setup) {
  PerceptionConfig c;
  c.file = setup.scenario_file;
  const std::string folder = fs::path(setup.scenario_file).parent_path().string();
  const std::string colours_file =
      scene::ResolveDataFile(p, "colours", p.String("colours"), folder, "colour-thresholds file");
  c.colours = vision::ReadColourThresholds(colours_file);
  if (!c.colours.Find(vision::ColourClass::kBall)) {
    throw p.Error("colours", "'" + colours_file + "' has no `ball` class");
  }
  c.names = ReadRigNames(p);
  vision::BallDetectorOptions& o = c.options;
  o.seed_step_px = IntInRange(p, "seed_step_px", o.seed_step_px, 1, 16);
  o.min_arc_fraction = InRange(p, "min_arc_fraction", o.min_arc_fraction, 0.0, 1.0);
  o.max_rms_px = InRange(p, "max_rms_px", o.max_rms_px, 0.0, 100.0);
  // At least the fit's 5 points, at most the outline's subsample (max_edge_points).
  o.min_boundary_points = IntInRange(p, "min_boundary_points", o.min_boundary_points, 5, o.max_edge_points);
  o.edge_window_px = InRange(p, "edge_window_px", o.edge_window_px, 0.0, 8.0);
  c.mirror_centre_frames = IntInRange(p, "mirror_centre_frames", 0, 0, 100);
  c.landmarks = p.OptionalBool("landmarks").value_or(false);
  c.ball_radius = setup.ball_radius;
  if (c.landmarks) {
    for (const vision::ColourClass k : {vision::ColourClass::kGoalBlue, vision::ColourClass::kGoalYellow}) {
      if (!c.colours.Find(k)) {
        throw p.Error("landmarks", "needs the goals' colours, but '" + colours_file + "' has no `" +
                                       std::string(vision::ColourClassName(k)) + "` class");
      }
    }
  }
  if (const auto error = o.Validate()) {
    throw OptionsError(p, *error,
                       {{"seed_step_px", "seed_step_px"}, {"min_arc_fraction", "min_arc_fraction"},
                        {"max_rms_px", "max_rms_px"}, {"min_boundary_points", "min_boundary_points"},
                        {"edge_window_px", "edge_window_px"}},
                       "ball detector options");
  }
  return [c](const RobotContext& robot) { return std::make_unique<BallPerceptionStage>(c, robot); };
}

// ---------------------------------------------------------------------------------------------
// localization "stuttgart"

struct LocalizationConfig {
  std::string file;
  std::string prefix = "stuttgart";
  Method use = kTracker;
  RigNames names;
  double pair_max_age = 0.05;      // s
  double velocity_window = 0.15;   // s
  double still_speed = 0.1;        // m/s
  bool recalibrate = false;
  double ball_radius = localization::kStuttgartBallRadius;
  localization::BallRayOptions ray;
  localization::BallTrackerOptions tracker;
  // pose: landmarks: Sun et al.'s EKF on the goals and posts the perception's `landmarks` finds,
  // from the known start; else (odometry) dead reckoning from it.
  std::optional<localization::FieldMap> landmark_map;
};

// One method's recent estimates (world frame), for the velocity the controller gets.
class EstimateTrail {
 public:
  void Add(double t, const Eigen::Vector3d& p, double window) {
    trail_.emplace_back(t, p);
    while (trail_.size() > 2 && trail_.front().first < t - window) trail_.pop_front();
  }
  bool empty() const { return trail_.empty(); }
  const std::pair<double, Eigen::Vector3d>& latest() const { return trail_.back(); }
  // The mean velocity over the trail (zero for a single estimate).
  Eigen::Vector3d Velocity() const {
    if (trail_.size() < 2) return Eigen::Vector3d::Zero();
    const double dt = trail_.back().first - trail_.front().first;
    if (!(dt > 1e-6)) return Eigen::Vector3d::Zero();
    return (trail_.back().second - trail_.front().second) / dt;
  }

 private:
  std::deque<std::pair<double, Eigen::Vector3d>> trail_;
};

class StuttgartEstimator : public runner::Estimator {
 public:
  StuttgartEstimator(const LocalizationConfig& c, const RobotContext& robot)
      : c_(c), start_(robot.known_world_T_robot_start), tracker_(c.tracker) {
    const runner::CameraInfo omni = RigCamera(c.file, "localization", "omni", c.names.omni, robot, true);
    cameras_[0] = {omni.model, omni.robot_T_sensor, localization::StereoCamera::kOmni};
    if (c.names.has_front()) {
      const runner::CameraInfo front = RigCamera(c.file, "localization", "front", c.names.front, robot, false);
      cameras_[1] = {front.model, front.robot_T_sensor, localization::StereoCamera::kPerspective};
      if (c.recalibrate) {
        recalibrator_ = std::make_unique<localization::PerspectiveRecalibrator>(front.robot_T_sensor);
      }
    }
    stereo_.ball_radius = c.ball_radius;
    if (c.landmark_map) {
      filter_.emplace(*c.landmark_map);
      localization::Mat3 cov = localization::Mat3::Zero();
      cov.diagonal() << 0.01, 0.01, 0.001;  // the known start, as Sun et al.'s `start: known`
      filter_->Initialise(start_, cov, 0.0);
    }
  }

  Estimate Update(const EstimatorInput& in) override {
    if (odometry_.empty()) odometry_start_ = in.odometry.odom_T_robot;
    odometry_.Add(in.t, in.odometry.odom_T_robot);
    Estimate e;
    for (const PerceptionOutput& p : in.perceptions) {
      const auto* seen = std::any_cast<StuttgartBallSeen>(&p.observations);
      if (seen == nullptr) continue;  // another pipeline's or a blank frame's output
      const auto t0 = Clock::now();
      if (filter_ && seen->landmarks) Localize(*seen->landmarks, p.stamp, &e);
      Frame(*seen, p.stamp, &e);
      total_ms_ += Ms(Clock::now() - t0);
    }
    e.stamp = in.t;
    e.valid = true;
    e.world_T_robot = PoseAt(in.odometry.odom_T_robot);
    Controlled(in.t, &e);
    return e;
  }

  void AddMetrics(MetricValues* m) const override {
    (*m)["stuttgart.frames.omni"] = frames_[0];
    (*m)["stuttgart.frames.front"] = frames_[1];
    (*m)["stuttgart.tracker.starts"] = tracker_.starts();
    (*m)["stuttgart.tracker.kicks"] = tracker_.kicks();
    const int frames = frames_[0] + frames_[1];
    (*m)["timing.localization_ms.mean"] = frames > 0 ? total_ms_ / frames : 0.0;
    if (recalibrator_) {
      (*m)["stuttgart.calibration.recalibrations"] = recalibrator_->recalibrations();
      if (const auto last = recalibrator_->last()) {
        (*m)["stuttgart.calibration.pan_deg"] = last->pan * core::kRadToDeg;
        (*m)["stuttgart.calibration.tilt_deg"] = last->tilt * core::kRadToDeg;
      }
      if (first_knock_) (*m)["stuttgart.calibration.first_knock_s"] = *first_knock_;
    }
  }

 private:
  // The pose: the latest landmark fix (pose: landmarks) or else the known start, carried by the
  // odometry since.
  core::Pose2 PoseAt(const core::Pose2& odom_T_robot) const {
    if (fix_) return fix_->first * core::Between(fix_->second, odom_T_robot);
    return start_ * core::Between(odometry_start_, odom_T_robot);
  }

  // One omni frame's goals and posts into the pose filter; the fix is scored as PREFIX.pose.
  void Localize(const localization::Observations& landmarks, double stamp, Estimate* e) {
    const core::Pose2 odom = odometry_.At(stamp);
    const localization::FilterEstimate fused = filter_->Step(landmarks, localization::OdometryReading{stamp, odom});
    if (!fused.initialised) return;
    fix_ = std::make_pair(fused.world_T_robot, odom);
    fix_covariance_ = fused.covariance;
    e->scored.push_back({c_.prefix + ".pose", stamp, fused.world_T_robot, std::nullopt});
  }

  void Score(Method m, double stamp, const Eigen::Vector3d& world_p, Estimate* e) {
    ScoredEstimate s;
    s.name = c_.prefix + "." + kMethodNames[m];
    s.stamp = stamp;
    s.world_p_ball_3d = world_p;
    e->scored.push_back(s);
    trails_[m].Add(stamp, world_p, c_.velocity_window);
  }

  // One camera frame's result.
  void Frame(const StuttgartBallSeen& seen, double stamp, Estimate* e) {
    const int k = seen.omni ? 0 : 1;
    ++frames_[k];
    if (!seen.ball) return;
    localization::BallDetection detection;
    detection.centre_px = seen.ball->centre;
    detection.radius_px = seen.ball->radius_px;
    detection.base_px = seen.ball->base;
    detection.sensor_cone_axis = seen.ball->centre_ray;
    detection.cone_half_angle = seen.ball->angular_radius_rad;
    // The omni camera's few pixels of ball give the tracker no size range (Sec. I, Fig. 1).
    localization::BallRayOptions ray_options = c_.ray;
    ray_options.size_range = !seen.omni;
    const std::optional<localization::BallRay> ray = localization::MakeBallRay(detection, cameras_[k], stamp, ray_options);
    if (!ray) return;
    const Eigen::Isometry3d world_T_robot = PoseAt(odometry_.At(stamp)).ToIsometry3();
    const Eigen::Isometry3d robot_T_world = world_T_robot.inverse();
    auto score_robot = [&](Method m, const std::optional<Eigen::Vector3d>& robot_p) {
      if (robot_p) Score(m, stamp, world_T_robot * *robot_p, e);
    };
    if (seen.omni) {
      score_robot(kOmni, localization::EstimateOmni(*ray, stereo_));
    } else {
      score_robot(kPerspective, localization::EstimatePerspective(*ray, stereo_));
    }
    // The other camera's latest ray, moved into this frame's robot frame (the paper pairs each
    // frame with the other camera's latest; the robot may have moved in between).
    const std::optional<localization::BallRay>& other_world = latest_world_[1 - k];
    if (other_world && stamp - other_world->stamp <= c_.pair_max_age) {
      const localization::BallRay other = other_world->Transformed(robot_T_world);
      const localization::BallRay& omni = seen.omni ? *ray : other;
      const localization::BallRay& front = seen.omni ? other : *ray;
      score_robot(kTriangulation, localization::EstimateTriangulation(omni, front, stereo_));
      score_robot(kCombination, localization::EstimateCombination(omni, front, stereo_));
      if (recalibrator_ && seen.omni) Recalibrate(omni, stamp);
    }
    latest_world_[k] = ray->Transformed(world_T_robot);
    latest_sensor_direction_[k] = SensorDirection(k, *seen.ball);
    tracker_.Add(WithPoseUncertainty(*ray, robot_T_world), world_T_robot);
    if (tracker_.tracking()) {
      if (const auto b = tracker_.latest()) Score(kTracker, b->stamp, b->position(), e);
    }
  }

  // The tracker fuses rays in the world frame: with the pose from landmarks (whose fix has a
  // covariance; dead reckoning from the known start has none), the pose's uncertainty is the
  // ray's too. The heading's variance turns the direction about the vertical; the position's
  // moves it sideways by sigma / range, at the size range or else the track's distance (no
  // range known: the heading alone). Robot frame (robot_T_world: the ray's stamp), rad^2, added
  // to direction_covariance.
  localization::BallRay WithPoseUncertainty(localization::BallRay ray, const Eigen::Isometry3d& robot_T_world) const {
    if (!fix_) return ray;
    const Eigen::Vector3d turn = Eigen::Vector3d::UnitZ().cross(ray.direction);
    ray.direction_covariance += fix_covariance_(2, 2) * turn * turn.transpose();
    std::optional<double> range = ray.SizeRange(c_.ball_radius);
    if (!range && tracker_.tracking()) {
      if (const auto b = tracker_.latest()) {
        range = (robot_T_world * b->position() - ray.origin).norm();
      }
    }
    if (range && *range > c_.ball_radius) {
      // The fix's position covariance is in the world frame: into the robot's.
      const Eigen::Matrix2d robot_R_world = Eigen::Rotation2Dd(-fix_->first.yaw).toRotationMatrix();
      Eigen::Matrix3d position = Eigen::Matrix3d::Zero();
      position.topLeftCorner<2, 2>() = robot_R_world * fix_covariance_.topLeftCorner<2, 2>() * robot_R_world.transpose();
      const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - ray.direction * ray.direction.transpose();
      ray.direction_covariance += across * position * across.transpose() / (*range * *range);
    }
    return ray;
  }

  std::optional<Eigen::Vector3d> SensorDirection(int k, const vision::BallCandidate& ball) const {
    if (ball.centre_ray) return ball.centre_ray;
    if (const auto ray = cameras_[k].camera->Unproject(ball.centre)) return ray->direction;
    return std::nullopt;
  }

  // Beyond the paper: while the tracked ball lies still on the floor, each omni frame paired
  // with the front camera's latest is a pan/tilt sample; a knock re-estimates the front mount.
  void Recalibrate(const localization::BallRay& omni, double stamp) {
    const auto b = tracker_.latest();
    if (!b || !latest_sensor_direction_[1]) return;
    // Still by the omni camera's own ground estimates (the reference the front camera is
    // calibrated against), not by the tracker's velocity: right after a knock the tracker fuses
    // the knocked camera's rays too, and the two cameras' disagreement jitters its velocity.
    // On the floor by the tracker, which sees a raised ball (the omni estimate assumes the floor).
    const EstimateTrail& omni_trail = trails_[kOmni];
    const bool still = !omni_trail.empty() && omni_trail.Velocity().norm() < c_.still_speed &&
                       b->position().z() < c_.ball_radius + 0.05;
    if (!still) return;
    const std::optional<Eigen::Vector3d> ground = localization::EstimateOmni(omni, stereo_);
    if (!ground) return;
    const localization::RecalibrationStep step =
        recalibrator_->Add(localization::PanTiltSample{*ground, *latest_sensor_direction_[1]});
    if (step.knock && !first_knock_) first_knock_ = stamp;
    if (step.changed) cameras_[1].robot_T_sensor = recalibrator_->robot_T_sensor();
  }

  // The estimate the controller gets: the `use` method's ball now.
  void Controlled(double t, Estimate* e) const {
    if (c_.use == kTracker) {
      if (const auto b = tracker_.StateAt(t)) {
        e->world_p_ball = b->position();
        e->world_v_ball = b->velocity();
        e->world_omega_ball = b->spin;
      }
      return;
    }
    const EstimateTrail& trail = trails_[c_.use];
    if (trail.empty() || t - trail.latest().first > 0.5) return;  // stale: the ball is lost
    const Eigen::Vector3d v = trail.Velocity();
    e->world_p_ball = trail.latest().second + (t - trail.latest().first) * v;
    e->world_v_ball = v;
  }

  LocalizationConfig c_;
  core::Pose2 start_;
  core::Pose2 odometry_start_;
  internal::OdometryHistory odometry_{5.0};  // s
  std::array<localization::MountedCamera, 2> cameras_;
  localization::StereoOptions stereo_;
  localization::BallTracker tracker_;
  std::unique_ptr<localization::PerspectiveRecalibrator> recalibrator_;
  std::array<std::optional<localization::BallRay>, 2> latest_world_;
  std::array<std::optional<Eigen::Vector3d>, 2> latest_sensor_direction_;
  std::array<EstimateTrail, kMethodCount> trails_;
  std::optional<double> first_knock_;
  std::array<int, 2> frames_{0, 0};
  double total_ms_ = 0.0;
  std::optional<localization::PoseFilter> filter_;
  std::optional<std::pair<core::Pose2, core::Pose2>> fix_;  // (world_T_robot, odom_T_robot) at the fix
  Eigen::Matrix3d fix_covariance_ = Eigen::Matrix3d::Zero();  // the fix's (x, y, yaw), m^2 and rad^2
};

// The goals of the world as the tracker's obstacles (the field map the robot knows a priori):
// every post, crossbar and wall box of scene::GoalBoxes, with the restitution the physics gives
// goal boxes (sim::PostMaterial; a scenario's `materials:` override is not seen here).
std::vector<localization::BallObstacle> GoalObstacles(const scene::World& world) {
  std::vector<localization::BallObstacle> out;
  for (const scene::GoalLandmark& g : world.landmarks.goals) {
    const Eigen::Rotation2Dd world_R_goal(g.yaw);
    for (const scene::GoalBox& box : scene::GoalBoxes(g.geometry)) {
      const Eigen::Vector3d centre = 0.5 * (box.lo + box.hi);
      localization::BallObstacle o;
      o.centre << g.mouth_centre + world_R_goal * centre.head<2>(), centre.z();
      o.half_size = 0.5 * (box.hi - box.lo);
      o.yaw = g.yaw;
      o.restitution = sim::kPostBallRestitution;
      out.push_back(o);
    }
  }
  return out;
}

std::string Joined(const char* const* names, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + std::string(names[i]);
  return s;
}

Maker<runner::Estimator> LocalizationFactory(config::MapReader& p, const StageSetup& setup) {
  LocalizationConfig c;
  c.file = setup.scenario_file;
  c.ball_radius = setup.ball_radius;
  c.prefix = p.OptionalString("name_prefix").value_or(c.prefix);
  if (std::find(std::begin(kPrefixes), std::end(kPrefixes), c.prefix) == std::end(kPrefixes)) {
    throw p.Error("name_prefix", "must be one of " + Joined(kPrefixes, std::size(kPrefixes)) +
                                     " (the registry declares their metrics), but it is '" + c.prefix + "'");
  }
  const std::string use = p.OptionalString("use").value_or("tracker");
  const auto* it = std::find(std::begin(kMethodNames), std::end(kMethodNames), use);
  if (it == std::end(kMethodNames)) {
    throw p.Error("use", "must be one of " + Joined(kMethodNames, kMethodCount) + ", but it is '" + use + "'");
  }
  c.use = static_cast<Method>(it - std::begin(kMethodNames));
  c.names = ReadRigNames(p);
  c.pair_max_age = InRange(p, "pair_max_age", c.pair_max_age, 0.0, 1.0);
  c.velocity_window = InRange(p, "velocity_window", c.velocity_window, 0.01, 2.0);
  c.still_speed = InRange(p, "still_speed", c.still_speed, 0.0, 5.0);
  c.recalibrate = p.OptionalBool("recalibrate").value_or(false);
  if (c.recalibrate && !c.names.has_front()) {
    throw p.Error("recalibrate", "needs the front camera, but `front` is none");
  }
  const std::string pose = p.OptionalString("pose").value_or("odometry");
  if (pose != "odometry" && pose != "landmarks") {
    throw p.Error("pose", "must be odometry or landmarks, but it is '" + pose + "'");
  }
  if (pose == "landmarks") c.landmark_map = FieldMapFromWorld(internal::WorldOf(setup), setup.world_file);
  if (p.OptionalBool("goal_obstacles").value_or(true)) c.tracker.model.obstacles = GoalObstacles(internal::WorldOf(setup));
  c.ray.pixel_sigma = InRange(p, "pixel_sigma", c.ray.pixel_sigma, 1e-3, 50.0);
  c.ray.radius_sigma_px = InRange(p, "radius_sigma_px", c.ray.radius_sigma_px, 1e-3, 50.0);
  c.tracker.model.radius = c.ball_radius;
  c.tracker.stereo.ball_radius = c.ball_radius;
  if (const auto error = c.ray.Validate()) {
    throw OptionsError(p, *error, {{"pixel_sigma", "pixel_sigma"}, {"radius_sigma_px", "radius_sigma_px"}}, "ray options");
  }
  if (const auto error = c.tracker.Validate()) throw OptionsError(p, *error, {}, "tracker options");
  return [c](const RobotContext& robot) { return std::make_unique<StuttgartEstimator>(c, robot); };
}

// ---------------------------------------------------------------------------------------------
// Controllers

localization::BallState StateOf(const Estimate& e) {
  localization::BallState x;
  x << *e.world_p_ball, e.world_v_ball.value_or(Eigen::Vector3d::Zero());
  return x;
}

// The spin the estimator's model carries (zero when it models none).
Eigen::Vector3d SpinOf(const Estimate& e) { return e.world_omega_ball.value_or(Eigen::Vector3d::Zero()); }

struct KeeperConfig {
  Eigen::Vector2d mouth = Eigen::Vector2d::Zero();  // m, the goal mouth's centre
  double out_x = 1.0;       // +1: the field lies towards +x from the goal line, -1: towards -x
  double half_width = 1.0;  // m
  double line_offset = 0.4;
  double gain = 6.0;
  double reach = 0.2;
  double min_approach_speed = 0.5;
  localization::BallFlightModel model;
};

class KeeperController : public runner::Controller {
 public:
  KeeperController(const KeeperConfig& c, const RobotContext& robot) : c_(c), limits_(robot.limits) {}

  sim::Twist2 Command(const runner::ControllerInput& in) override {
    const Estimate& e = in.estimate;
    if (!e.valid) return {};
    const double line_x = c_.mouth.x() + c_.out_x * c_.line_offset;
    double y = c_.mouth.y();
    if (e.world_p_ball) {
      const localization::BallState x = StateOf(e);
      const double approach = -c_.out_x * x(3);  // m/s towards the goal line
      std::optional<localization::BallEvent> crossing;
      if (approach > c_.min_approach_speed) {
        crossing = localization::PredictPlaneCrossing(c_.model, x, line_x, 3.0, SpinOf(e));
      }
      if (crossing) {
        y = crossing->position.y();
      } else {
        // Between the ball and the goal's centre, on the keeper's line.
        const Eigen::Vector2d b = x.head<2>();
        const double u = (line_x - c_.mouth.x()) / (b.x() - c_.mouth.x());
        if (std::isfinite(u) && u > 0.0 && u < 1.0) y = c_.mouth.y() + u * (b.y() - c_.mouth.y());
      }
    }
    const double limit = c_.half_width + c_.reach;
    y = std::clamp(y, c_.mouth.y() - limit, c_.mouth.y() + limit);
    const double facing = c_.out_x > 0 ? 0.0 : core::kPi;
    return internal::DriveTo(e.world_T_robot, Eigen::Vector2d(line_x, y), facing, c_.gain, 4.0, limits_);
  }

 private:
  KeeperConfig c_;
  sim::RobotLimits limits_;
};

Maker<runner::Controller> KeeperFactory(config::MapReader& p, const StageSetup& setup) {
  KeeperConfig c;
  const std::string goal = p.String("goal");
  const scene::World& world = internal::WorldOf(setup);
  const scene::GoalLandmark* found = nullptr;
  for (const scene::GoalLandmark& g : world.landmarks.goals) {
    if (g.name == goal) found = &g;
  }
  if (!found) throw p.Error("goal", "the world " + setup.world_file + " has no goal '" + goal + "'");
  // The keeper's line is a plane x = const: the goal must face along the world's x axis.
  const double cx = std::cos(found->yaw);
  if (std::abs(std::abs(cx) - 1.0) > 1e-6) {
    throw p.Error("goal", "goal '" + goal + "' must face along the world's x axis (yaw 0 or 180 degrees)");
  }
  c.mouth = found->mouth_centre;
  c.out_x = -cx;  // the goal's yaw points into the goal, the field lies the other way
  c.half_width = 0.5 * found->geometry.width;
  c.model.radius = setup.ball_radius;
  c.line_offset = InRange(p, "line_offset", c.line_offset, 0.0, 3.0);
  c.gain = InRange(p, "gain", c.gain, 0.1, 50.0);
  c.reach = InRange(p, "reach", c.reach, 0.0, 2.0);
  c.min_approach_speed = InRange(p, "min_approach_speed", c.min_approach_speed, 0.0, 20.0);
  return [c](const RobotContext& robot) { return std::make_unique<KeeperController>(c, robot); };
}

struct InterceptConfig {
  double standoff = 0.45;
  double still_speed = 0.3;  // m/s: a ball slower than this on the floor is waited for
  double gain = 3.0;
  double heading_gain = 4.0;
  localization::BallFlightModel model;
};

class InterceptController : public runner::Controller {
 public:
  InterceptController(const InterceptConfig& c, const RobotContext& robot) : c_(c), limits_(robot.limits) {}

  sim::Twist2 Command(const runner::ControllerInput& in) override {
    const Estimate& e = in.estimate;
    if (!e.valid || !e.world_p_ball) return {};
    const localization::BallState x = StateOf(e);
    const Eigen::Vector2d me = e.world_T_robot.translation();
    Eigen::Vector2d ball = x.head<2>();
    const std::optional<localization::BallEvent> landing = localization::PredictLanding(c_.model, x, 5.0, SpinOf(e));
    if (landing) ball = landing->position.head<2>();
    const Eigen::Vector2d to_ball = ball - me;
    const double yaw = to_ball.norm() > 1e-3 ? std::atan2(to_ball.y(), to_ball.x()) : e.world_T_robot.yaw;
    // A ball lying still is watched, not approached: the robot waits for the kick.
    const bool still = !landing && x.tail<3>().norm() < c_.still_speed;
    const Eigen::Vector2d target =
        !still && to_ball.norm() > c_.standoff ? ball - c_.standoff * to_ball.normalized() : me;
    return internal::DriveTo(e.world_T_robot, target, yaw, c_.gain, c_.heading_gain, limits_);
  }

 private:
  InterceptConfig c_;
  sim::RobotLimits limits_;
};

Maker<runner::Controller> InterceptFactory(config::MapReader& p, const StageSetup& setup) {
  InterceptConfig c;
  c.model.radius = setup.ball_radius;
  c.standoff = InRange(p, "standoff", c.standoff, 0.0, 5.0);
  c.gain = InRange(p, "gain", c.gain, 0.1, 50.0);
  c.heading_gain = InRange(p, "heading_gain", c.heading_gain, 0.0, 50.0);
  c.still_speed = InRange(p, "still_speed", c.still_speed, 0.0, 10.0);
  return [c](const RobotContext& robot) { return std::make_unique<InterceptController>(c, robot); };
}

// The collector of CalibrateFrontCamera: pairs of a still ball's omni ground position and the
// front camera's centre ray (sensor frame).
class CalibrationCollector : public runner::Estimator {
 public:
  CalibrationCollector(const RobotContext& robot, const std::string& file,
                       std::shared_ptr<std::vector<localization::PanTiltSample>> samples)
      : samples_(std::move(samples)) {
    const runner::CameraInfo omni = RigCamera(file, "localization", "omni", "omni", robot, true);
    const runner::CameraInfo front = RigCamera(file, "localization", "front", "front", robot, false);
    omni_ = {omni.model, omni.robot_T_sensor, localization::StereoCamera::kOmni};
    front_ = {front.model, front.robot_T_sensor, localization::StereoCamera::kPerspective};
  }

  Estimate Update(const EstimatorInput& in) override {
    for (const PerceptionOutput& p : in.perceptions) {
      const auto* seen = std::any_cast<StuttgartBallSeen>(&p.observations);
      if (seen == nullptr) continue;
      if (!seen->ball) {
        (seen->omni ? last_ground_ : last_front_).reset();
        continue;
      }
      if (seen->omni) {
        Omni(*seen->ball, p.stamp);
      } else {
        Front(*seen->ball, p.stamp);
      }
    }
    Estimate e;
    e.stamp = in.t;
    return e;
  }

 private:
  void Front(const vision::BallCandidate& ball, double stamp) {
    std::optional<Eigen::Vector3d> direction = ball.centre_ray;
    if (!direction) {
      if (const auto ray = front_.camera->Unproject(ball.centre)) direction = ray->direction;
    }
    if (!direction) return;
    front_still_ = last_front_ && std::acos(std::clamp(last_front_->dot(*direction), -1.0, 1.0)) <
                                      0.3 * core::kDegToRad;
    last_front_ = direction;
    front_stamp_ = stamp;
  }

  void Omni(const vision::BallCandidate& ball, double stamp) {
    localization::BallDetection d;
    d.centre_px = ball.centre;
    d.radius_px = ball.radius_px;
    d.sensor_cone_axis = ball.centre_ray;
    d.cone_half_angle = ball.angular_radius_rad;
    const auto ray = localization::MakeBallRay(d, omni_, stamp);
    const std::optional<Eigen::Vector3d> ground = ray ? localization::EstimateOmni(*ray) : std::nullopt;
    const bool still = ground && last_ground_ && (*ground - *last_ground_).norm() < 0.02;
    last_ground_ = ground;
    if (still && front_still_ && last_front_ && stamp - front_stamp_ <= 0.05) {
      samples_->push_back(localization::PanTiltSample{*ground, *last_front_});
    }
  }

  std::shared_ptr<std::vector<localization::PanTiltSample>> samples_;
  localization::MountedCamera omni_, front_;
  std::optional<Eigen::Vector3d> last_ground_, last_front_;
  bool front_still_ = false;
  double front_stamp_ = 0.0;
};

}  // namespace

FrontCameraCalibration CalibrateFrontCamera(const runner::Scenario& scenario, const std::string& robot,
                                            const runner::RunOptions& options) {
  runner::Scenario s = scenario;
  runner::ScenarioRobot* r = nullptr;
  for (runner::ScenarioRobot& candidate : s.robots) {
    if (candidate.name == robot) r = &candidate;
  }
  if (!r) throw config::InputError(s.file, 0, "robots", "no robot '" + robot + "' to calibrate");
  if (r->perception.type != "stuttgart_ball") {
    throw config::InputError(s.file, 0, "robots." + robot + ".perception",
                             "must be stuttgart_ball (the ball in both cameras), but it is '" + r->perception.type + "'");
  }
  FrontCameraCalibration out;
  out.robot = robot;
  out.camera = "front";
  const runner::CameraMount* front = nullptr;
  for (const runner::CameraMount& m : r->cameras) {
    if (m.name == out.camera) front = &m;
  }
  if (!front) throw config::InputError(s.file, 0, "robots." + robot + ".cameras", "no camera 'front'");
  out.nominal = front->robot_T_sensor;
  auto samples = std::make_shared<std::vector<localization::PanTiltSample>>();
  const std::string file = s.file;
  r->localization.type = "stuttgart_calibration";
  r->localization.make = [samples, file](const RobotContext& context) {
    return std::make_unique<CalibrationCollector>(context, file, samples);
  };
  r->localization_metrics.clear();
  s.expect.clear();
  runner::RunScenario(s, options);
  out.samples = static_cast<int>(samples->size());
  if (samples->empty()) {
    throw std::runtime_error(s.file + ": no still ball was seen by both cameras of '" + robot +
                             "' (the ball must lie still on the ground in the front camera's view)");
  }
  const std::optional<localization::PanTiltCalibration> c = localization::CalibratePanTilt(out.nominal, *samples);
  if (!c) throw std::runtime_error(s.file + ": the pan/tilt solution was refused (beyond 20 degrees)");
  out.calibrated = c->robot_T_sensor;
  out.pan_deg = c->pan * core::kRadToDeg;
  out.tilt_deg = c->tilt * core::kRadToDeg;
  out.rms_before_deg = c->rms_before * core::kRadToDeg;
  out.rms_after_deg = c->rms_residual * core::kRadToDeg;
  return out;
}

const std::vector<std::string>& StuttgartPerceptionMetrics() {
  static const std::vector<std::string> names = {
      "stuttgart.vision.frames.omni", "stuttgart.vision.frames.front", "stuttgart.vision.seen_share.omni",
      "stuttgart.vision.seen_share.front", "stuttgart.vision.time_ms.mean",
      "stuttgart.vision.mirror_centre_frames", "stuttgart.vision.mirror_centre_shift_px.x",
      "stuttgart.vision.mirror_centre_shift_px.y", "stuttgart.vision.landmarks_ms.mean"};
  return names;
}

std::vector<std::string> StuttgartLocalizationMetrics(const std::string& prefix) {
  std::vector<std::string> n;
  for (const char* m : kMethodNames) {
    for (std::string& s : runner::ScoredMetricNames(prefix + "." + m, runner::ScoredKind::kBall3d)) {
      n.push_back(std::move(s));
    }
  }
  for (std::string& s : runner::ScoredMetricNames(prefix + ".pose", runner::ScoredKind::kPose)) {
    n.push_back(std::move(s));
  }
  return n;
}

namespace {

std::vector<std::string> AllLocalizationMetrics() {
  std::vector<std::string> n = {"stuttgart.frames.omni",
                                "stuttgart.frames.front",
                                "stuttgart.tracker.starts",
                                "stuttgart.tracker.kicks",
                                "stuttgart.calibration.recalibrations",
                                "stuttgart.calibration.pan_deg",
                                "stuttgart.calibration.tilt_deg",
                                "stuttgart.calibration.first_knock_s",
                                "timing.localization_ms.mean"};
  for (const char* prefix : kPrefixes) {
    for (std::string& s : StuttgartLocalizationMetrics(prefix)) n.push_back(std::move(s));
  }
  return n;
}

}  // namespace

void AddStuttgart(runner::Registry* registry) {
  registry->AddPerception(
      "stuttgart_ball", {"RFC Stuttgart: the ball in the omni and the front camera, a sub-pixel circle fit",
                         PerceptionFactory, StuttgartPerceptionMetrics(), false});
  registry->AddEstimator(
      "stuttgart", {"RFC Stuttgart: the paper's four stereo methods and a ballistic tracker, in 3D",
                    LocalizationFactory, AllLocalizationMetrics(), false});
  registry->AddController(
      "stuttgart_keeper", {"a goalkeeper on its goal's line, intercepting the estimated ball's path",
                           KeeperFactory, {}, false});
  registry->AddController(
      "ball_intercept", {"drives to where the estimated ball lands, or up to the ball, facing it",
                         InterceptFactory, {}, false});
}

}  // namespace omnisim::pipelines
