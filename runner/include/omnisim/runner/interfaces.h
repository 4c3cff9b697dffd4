// The closed loop's stages as interfaces: perception, estimation (localization), control.
//
//   camera frame --Perception--> PerceptionOutput --+
//                                                   +--Estimator--> Estimate --Controller--> Twist2
//   wheel encoders ---------> OdometryReading ------+
//
// The no-truth rule is structural: the types below are everything a stage receives, and none
// of them carries ground truth. A CameraFrame holds the rendered image, its timestamp and the
// camera's name, model and *nominal* calibration (robot_T_sensor as the scenario mounts it,
// without the mount swing the physics adds); the ids and distance images the renderer also
// makes go only to the scorer. An OdometryReading holds what the robot's own encoders and
// motor controller know (sim::RobotState's command_robot, wheel_twist_robot, wheel_angles and
// odom_T_robot), never world_T_robot. tests/runner/no_truth_test.cpp pins the field lists.
//
// Frames and units: world frame z up, metres, seconds, radians (docs/scenarios.md).
#pragma once

#include <any>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "omnisim/optics/camera.h"
#include "omnisim/sim/robot.h"
#include "omnisim/sim/types.h"

namespace omnisim::runner {

// One camera of a robot as its software knows it: name, model and mounting (calibration).
struct CameraInfo {
  std::string name;
  std::shared_ptr<const optics::Camera> model;
  Eigen::Isometry3d robot_T_sensor = Eigen::Isometry3d::Identity();  // nominal mount
  double rate_hz = 0.0;                                              // frames per second
};

// What perception receives: an image and what the robot knows about the camera that took it.
struct CameraFrame {
  double stamp = 0.0;      // s, simulation time the image was taken at
  std::uint64_t index = 0;  // frame number of this camera, from 0
  std::string camera;      // CameraInfo::name
  std::shared_ptr<const optics::Camera> model;
  Eigen::Isometry3d robot_T_sensor = Eigen::Isometry3d::Identity();  // nominal calibration
  cv::Mat image;  // CV_8UC3 BGR (render::RenderOutputs::colour); empty without a renderer
};

// One thing perception found in an image (a landmark, a ball, a line point).
struct Detection {
  std::string label;                             // "ball", "post_1", "field_line", ...
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // where in the image
  Eigen::Vector3d sensor_direction = Eigen::Vector3d::UnitX();  // unit ray, sensor frame
  std::optional<double> range;                   // m along the ray, when measured
  double score = 1.0;                            // confidence in [0, 1]
};

struct PerceptionOutput {
  double stamp = 0.0;  // s, the frame's stamp (not the time the output becomes available)
  std::string camera;
  std::vector<Detection> detections;
  // A pipeline's own, richer result (e.g. Sun et al.'s localization::Observations, with goal
  // edges and blob shapes) for the estimator of the same pipeline, which any_casts it; empty
  // for perception that has nothing beyond `detections`. Derived from the image alone.
  std::any observations;
};

// What the robot's own encoders and motor controller report (sim::RobotState's robot side).
struct OdometryReading {
  double stamp = 0.0;             // s
  sim::Twist2 command_robot;      // last command sent, robot frame
  sim::Twist2 wheel_twist_robot;  // what the wheels drive after the limits, robot frame
  Eigen::VectorXd wheel_angles;   // rad, cumulative encoder angle per wheel
  sim::Pose2 odom_T_robot;        // dead reckoning from the encoders (odometry frame)
};

// Everything an estimator sees at one control tick: the odometry now, and the perception
// outputs that became available since the previous tick (after their processing time), in
// order of availability.
struct EstimatorInput {
  double t = 0.0;  // s, now
  OdometryReading odometry;
  std::vector<PerceptionOutput> perceptions;
};

// An extra estimate an estimator reports to be scored, besides the one the controller uses:
// the paper's frame-by-frame pose next to a filter's, an estimate binned by the case that made
// it, the ball's ground position, the ball's 3D position. The runner scores each entry once,
// against the truth at `stamp` (not at the tick it arrives: processing latency does not count
// as error), into scored.csv and metrics.json. An entry holds exactly one of world_T_robot,
// world_p_ball, world_p_ball_3d, world_objects, and all entries of one name the same one
// (std::logic_error otherwise).
//   pose (world_T_robot):  NAME.position_error_m.{mean,p95,max}, NAME.heading_error_deg.{mean,
//                          p95,max}, NAME.count;
//   ball (world_p_ball):   the horizontal distance to the true ball as NAME.position_error_m.*,
//                          NAME.count;
//   3D ball (world_p_ball_3d): NAME.position_error_m.* (horizontal), NAME.position_error_3d_m.
//                          {mean,p95,max}, NAME.rms_3d_m, NAME.count, and the robot-frame errors
//                          of RFC Stuttgart's Tables I and II, against the estimating robot's
//                          TRUE pose at the stamp. With the ball in that robot frame (x forward,
//                          y left): z = the forward coordinate, x = the lateral one (left > 0),
//                          h = the centre's height above the floor (world z), d = the
//                          horizontal distance from the robot's centre, phi = atan2(y, x) in
//                          degrees. NAME.abs_error.{x,z,h,d,phi}: mean |estimate - truth| (m,
//                          deg; phi's difference wrapped to at most 180 deg).
//                          NAME.rel_error_pct.{x,z,h,d,phi}: mean of 100 |error| / |true value|
//                          over the samples whose true |value| is at least 0.05 m (2 deg for
//                          phi), so that a value near zero does not blow the ratio up; not
//                          written while no sample qualifies. NAME.rel_error_pct.avg: the mean
//                          of the five, written when all five are.
//   objects (world_objects): the obstacles an estimator found in one frame, each a point in the
//                          world frame (an obstacle's measured centre and height). NAME.count
//                          (entries) and NAME.detections (objects reported). Matched to the
//                          truth only where a scenario's `object_metrics:` names the estimate
//                          (scenario.h: ObjectMetric, docs/scenarios.md): per object detected,
//                          missed, hidden, false detections and the matched ones' errors.
//   failure_over_m (pose, ball and 3D ball entries; every entry of a name the same value, else
//                          std::logic_error): also NAME.failure_rate, the share of the entries
//                          whose position error (as NAME.position_error_m) exceeds it.
// Metrics without samples are not written (never NaN). Emit each entry on one tick only (the
// tick its frame's result arrives). Declare the names in the registry entry: ScoredMetricNames
// (registry.h) lists them per kind.
// One obstacle an estimator found (ScoredEstimate::world_objects).
struct ObjectEstimate {
  std::string label;                                  // what it was seen as: "ball", ...
  Eigen::Vector3d world_p = Eigen::Vector3d::Zero();  // m, world frame: centre (x, y), height
};

struct ScoredEstimate {
  std::string name;    // metric prefix, e.g. "sun2004.case_I"
  double stamp = 0.0;  // s, the instant it refers to; no later than the tick's time
  std::optional<sim::Pose2> world_T_robot;
  std::optional<Eigen::Vector2d> world_p_ball;  // m, ground position (x, y)
  std::optional<Eigen::Vector3d> world_p_ball_3d = std::nullopt;  // m, the ball's centre, world
  std::optional<std::vector<ObjectEstimate>> world_objects = std::nullopt;  // a frame's obstacles
  std::optional<double> failure_over_m = std::nullopt;  // m: NAME.failure_rate's line (above)
};

struct Estimate {
  double stamp = 0.0;  // s, the time the estimate refers to
  bool valid = false;  // false: the estimator does not know (the controller should hold still)
  sim::Pose2 world_T_robot;
  std::optional<Eigen::Vector3d> world_p_ball;  // m, when the pipeline estimates the ball
  std::optional<Eigen::Vector3d> world_v_ball;  // m/s
  std::optional<Eigen::Vector3d> world_omega_ball;  // rad/s, the ball's spin, when the pipeline models it
  std::vector<ScoredEstimate> scored;           // new since the previous tick
};

struct ControllerInput {
  double t = 0.0;  // s, now
  Estimate estimate;
};

// Named values an implementation adds to metrics.json, under the names its registry entry
// declares (Registry: `metric_names`).
using MetricValues = std::map<std::string, double>;

// A frame of a scenario's `calibration_frames:` (docs/scenarios.md), rendered before the run
// starts: the robot stands where the scenario puts it for calibrating and the ball lies on the
// floor at a known distance and azimuth from the robot's centre, as a person places it with a
// tape (Sun et al. 2004, Sec. 3.1). The distance and azimuth are the scenario's numbers, not
// the truth's: what the robot's owner knows. `check` marks a placement held out from the fit,
// to judge it.
struct CalibrationFrame {
  CameraFrame frame;          // the rendered image and the camera as the software knows it
  double distance_m = 0.0;    // the ball's centre from the robot's vertical axis, on the floor
  double azimuth_rad = 0.0;   // the ball's direction in the robot frame (counter-clockwise from x)
  bool check = false;         // held out from the fit, to judge it
};

class Perception {
 public:
  virtual ~Perception() = default;
  // The scenario's calibration frames of this robot (all its cameras'), once, before the first
  // Process; not called when the scenario has none.
  virtual void Calibrate(const std::vector<CalibrationFrame>& /*frames*/) {}
  virtual PerceptionOutput Process(const CameraFrame& frame) = 0;
  virtual void AddMetrics(MetricValues* /*metrics*/) const {}
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual Estimate Update(const EstimatorInput& input) = 0;
  virtual void AddMetrics(MetricValues* /*metrics*/) const {}
};

class Controller {
 public:
  virtual ~Controller() = default;
  // The velocity command in the robot frame (held until the next tick).
  virtual sim::Twist2 Command(const ControllerInput& input) = 0;
  // The course the controller follows, start first (for the tracking metrics and the
  // trajectory picture); empty for an open-loop controller.
  virtual std::vector<sim::Vec2> Course() const { return {}; }
  // Waypoints the controller believes it has reached, and whether it believes it is done.
  virtual int WaypointsReached() const { return 0; }
  virtual bool Done() const { return false; }
  virtual void AddMetrics(MetricValues* /*metrics*/) const {}
};

// What an implementation is told about its robot when a run starts: no truth either. The
// known start pose is the scenario's start pose, the robot's given initial pose.
struct RobotContext {
  std::string robot;
  sim::DriveKind drive = sim::DriveKind::kOmni;
  sim::RobotLimits limits;
  sim::Pose2 known_world_T_robot_start;
  std::vector<CameraInfo> cameras;
  double control_period = 0.01;  // s
  // This robot's stream of the scenario seed (sim::Stream::kStage), for the stages' own
  // randomness (particles, RANSAC): the same scenario seed, the same draws. A stage that needs
  // several streams derives them from it (sim::DeriveSeed(seed, k)).
  std::uint64_t seed = 0;
};

}  // namespace omnisim::runner
