// Scenarios: a world, robots with their cameras and software, a ball with its kicks, occluder
// robots, what to score and the thresholds to pass (docs/scenarios.md gives the file format).
//
//   name: default
//   description: one line for `omnisim list`
//   world: robocup_msl_2004
//   duration: 15
//   seed: 1
//   robots:
//     - name: rfc_1
//       team: magenta
//       start: {position: [-4, -2], yaw_deg: 0}
//       cameras: [{name: omni, file: cameras/stuttgart_omni.yaml, rate_hz: 30,
//                  pose: {position: [0, 0, 0.80]}}]
//       localization: {type: odometry}
//       controller: {type: waypoint, waypoints: [{position: [0, -2]}, {position: [0, 2]}]}
//   ball: {position: [0, 0], kicks: [{t: 2, speed: 8, azimuth_deg: 0, elevation_deg: 35}]}
//   expect: {localization.position_error_m.max: {max: 0.5}}
//
// Loading is strict (like camera, world and scene files): every problem throws
// config::InputError naming file, line, key and rule, before anything runs.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/config/camera_file.h"
#include "omnisim/runner/camera_truth.h"
#include "omnisim/runner/registry.h"
#include "omnisim/scene/robot.h"
#include "omnisim/scene/world.h"
#include "omnisim/sim/ball.h"
#include "omnisim/sim/kick.h"
#include "omnisim/sim/robot.h"
#include "omnisim/sim/world.h"

namespace omnisim::runner {

// A camera's `calibration_frames:` (docs/scenarios.md, "Calibration frames"): before the run
// the runner renders the camera with its robot standing at `world_T_robot` and the ball on the
// floor at each distance (from the robot's vertical axis) and azimuth (robot frame), and hands
// the frames to the robot's perception (Perception::Calibrate). `check_m` are further
// distances rendered the same way, held out from the fit to judge it.
struct CalibrationFrames {
  sim::Pose2 world_T_robot;
  std::vector<double> distances_m;
  std::vector<double> check_m;
  std::vector<double> azimuths_deg;
};

struct CameraMount {
  std::string name;  // unique within its robot; the scene camera is "ROBOT.NAME"
  std::string file;  // the resolved camera file: what the renderer uses
  std::shared_ptr<const config::CameraFile> camera;
  // `calibration:` the camera file whose model the robot's software is given (CameraInfo::
  // model, CameraFrame::model): a decalibrated camera (a mirror centre a few pixels off). The
  // same model kind and image size as `file`; by default `file` itself.
  std::string calibration_file;
  std::shared_ptr<const optics::Camera> calibration;
  Eigen::Isometry3d robot_T_sensor = Eigen::Isometry3d::Identity();  // nominal: the software's
  // `truth:` (camera_truth.h) the errors of the physical camera against `file`, as applied:
  // `camera` then holds the perturbed model the renderer uses, and true_robot_T_sensor the
  // physical mount. Only the runner and the renderer read them; no stage-facing type
  // (interfaces.h, registry.h StageSetup) holds a CameraMount.
  std::optional<CameraTruth> truth;
  Eigen::Isometry3d true_robot_T_sensor = Eigen::Isometry3d::Identity();
  double rate_hz = 30.0;  // frames per second, > 0
  double phase_s = 0.0;   // s, time of the first frame, in [0, 1 / rate_hz)
  std::optional<CalibrationFrames> calibration_frames;
};

using RobotKind = scene::RobotKind;
// The robot's body: what is rendered (scene/robot.h) and what the physics collides with.
using RobotBody = scene::RobotBodyParams;

template <typename T>
struct StageChoice {
  std::string type;  // the registry name
  Maker<T> make;
};

// A robot's `defends: {goal: NAME, score_as: PREFIX}`: the runner classifies every shot at that
// goal (goal, saved, off_target) and writes PREFIX.{shots,on_target,saved,goals,save_rate}.
inline constexpr const char* kDefenceMetrics[] = {"shots", "on_target", "saved", "goals", "save_rate"};
struct Defence {
  std::size_t goal = 0;  // index into scene::World::landmarks.goals
  std::string score_as;
};

// `kicker:` a robot's automatic kicker, as MSL robots have: a ball sensor at the kicker fires it
// when the ball lies there (its centre within `reach` of RobotSpec::robot_p_kicker, on the
// floor) and the kicker has recharged. Hardware, not software: it reads the physics, and the
// robot's software only aims by turning the robot. docs/scenarios.md, "A match".
struct Kicker {
  double speed = 8.0;       // m/s
  double elevation = 0.0;   // rad
  double reach = 0.12;      // m
  double recharge_s = 1.0;  // s
};

struct ScenarioRobot {
  std::string name;
  RobotBody body;
  sim::RobotSpec spec;  // physics: drive, footprint, limits, odometry, mount swing, start
  std::vector<CameraMount> cameras;
  double control_rate_hz = 100.0;  // estimator and controller ticks per second
  double processing_time = 0.0;    // s, from a frame's stamp to its perception output
  StageChoice<Perception> perception;
  StageChoice<Estimator> localization;
  StageChoice<Controller> controller;
  std::vector<std::string> perception_metrics, localization_metrics, controller_metrics;
  bool controller_has_course = false;
  // `placements:` a teleport schedule (sweeps over poses): the robot stands at placements[k]
  // from t = k * placement_period on (placements[0] is its start), at rest. The encoders do
  // not see the jumps, so to the robot's software each one is a kidnapping. Empty: none.
  std::vector<sim::Pose2> placements;
  double placement_period = 0.0;  // s
  std::optional<Defence> defends;  // a goalkeeper: its shots are scored (needs ball.shots)
  std::optional<Kicker> kicker;
};

// `match:` a game: a ball that enters a goal scores (match.goals.GOAL) and, `restart_s` later,
// is put back at rest on `restart_at`; with `field: [length, width]` (centred on the origin) a
// ball wholly over a touch or goal line elsewhere is out (match.outs) and put back the same way.
// match.kicks counts the robots' kicks.
inline constexpr const char* kMatchMetrics[] = {"match.kicks", "match.goals_total", "match.outs"};
struct Match {
  double restart_s = 1.0;  // s
  Eigen::Vector2d restart_at = Eigen::Vector2d::Zero();  // m
  std::optional<Eigen::Vector2d> field;  // m, length (x) and width (y)
};

// How an occluder robot moves. Occluders are scenery: they drive on their true pose.
struct OccluderMotion {
  enum class Type { kStatic, kPath, kRandomWalk, kFollow };
  Type type = Type::kStatic;
  std::vector<sim::Vec2> waypoints;  // kPath, m
  bool loop = true;                  // kPath: start again from the first waypoint
  double speed = 1.0;                // m/s
  sim::Vec2 area_min = sim::Vec2::Zero(), area_max = sim::Vec2::Zero();  // kRandomWalk, m
  // kFollow: stays at `offset` (m, in the followed robot's frame: x ahead, y left) from the
  // robot or occluder `follow` (a marking opponent, an escort), driving on both true poses.
  std::string follow;
  sim::Vec2 offset = sim::Vec2::Zero();
};

struct Occluder {
  std::string name;
  RobotBody body;
  sim::RobotSpec spec;
  OccluderMotion motion;
};

// One shot of `ball: {shots: ...}`: at t the ball is put at rest at `from` and kicked at once
// towards the aim point on the goal line.
struct Shot {
  double t = 0.0;                                    // s
  Eigen::Vector3d from = Eigen::Vector3d::Zero();    // m, the ball's centre before the kick
  double aim_y = 0.0;  // m, the aim point on the goal line, goal frame (y towards the left post)
  double speed = 0.0;      // m/s
  double azimuth = 0.0;    // rad, world frame
  double elevation = 0.0;  // rad
  bool chip = false;       // drawn from chip_elevation_deg (else flat_elevation_deg)
};

// `ball: {shots: {...}}` (docs/scenarios.md): seeded shots at one of the world's goals, drawn
// when the scenario is loaded (core::Stream::kShots of the seed). Each shot is also a kick of
// ScenarioBall::kicks.
struct ShotSchedule {
  std::size_t goal = 0;  // index into scene::World::landmarks.goals
  double every_s = 4.0;  // s between shots; a shot's outcome is judged until the next one
  std::vector<Shot> shots;
};

struct ScenarioBall {
  bool present = true;  // false: no ball in the world file nor the scenario
  Eigen::Vector3d position = Eigen::Vector3d(0.0, 0.0, sim::kFifaSize5Radius);  // m, centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();                          // m/s at t = 0
  double radius = sim::kFifaSize5Radius;                                       // m (the world's ball)
  std::vector<sim::Kick> kicks;
  // `placements:` the ball is put at rest (no velocity, no spin) at placements[k] at
  // t = k * placement_period (placements[0] is `position`); kicks act on top. Empty: none.
  std::vector<Eigen::Vector3d> placements;  // m, centres
  double placement_period = 0.0;            // s
  // `settle_s`: ball estimates (2D and 3D scored entries) stamped less than this after a
  // placement (the first at the run's start included) are not scored: a frame paired with the other camera's from before the jump, or
  // a filter still converging, measures the teleport, not a ball lying still. 0: all scored.
  double placement_settle = 0.0;            // s
  // `hold: true`: the ball is held still at each placement for its whole dwell (a ball hung in
  // the air without a stand, Table 1 of the vertical stereo paper): the runner puts it back at
  // rest at the placement before every physics step, so the truth and every rendered frame see
  // it exactly there. No kicks then (they would be undone).
  bool placement_hold = false;
  std::optional<ShotSchedule> shots;
};

// One axis of a grid, `[from, to, step]` (m): the nodes from, from + step, ..., up to `to`.
struct GridAxis {
  double from = 0.0, to = 0.0, step = 1.0;  // m; step > 0, to >= from
  int Count() const;                         // the nodes, >= 1
  double Node(int i) const;                  // m, node i in [0, Count())
  long long Millimetres(int i) const;        // node i rounded to whole millimetres (its name)
  // The node within half a step of v (m); nullopt beyond the first and last nodes.
  std::optional<int> Nearest(double v) const;
};

// A point's place around a camera's axis: the vertical through the camera's viewpoint (its
// mount position; a mount's tilt is ignored), with the robot at world_T_robot.
struct AroundCamera {
  double l = 0.0;        // m, horizontal distance from the axis
  double z = 0.0;        // m, height above the viewpoint
  double azimuth = 0.0;  // rad, robot frame, counter-clockwise from the robot's x, (-pi, pi]
};
AroundCamera AroundCameraAxis(const sim::Pose2& world_T_robot, const Eigen::Vector3d& robot_p_viewpoint,
                              const Eigen::Vector3d& world_p);
// The world point at (l, z, azimuth) around that axis (the inverse of AroundCameraAxis).
Eigen::Vector3d FromCameraAxis(const sim::Pose2& world_T_robot, const Eigen::Vector3d& robot_p_viewpoint,
                               const AroundCamera& around);

// `grid_metrics:` a 3D ball estimate's errors binned over a vertical grid around a camera's
// axis (the vertical stereo paper's Table 1; docs/scenarios.md). Every scored entry named
// `estimate` of robot `robot` (ScoredEstimate::world_p_ball_3d, after the ball's settle_s) goes
// to the node nearest the TRUE ball centre's (L, Z) around camera `camera` of the robot at its
// TRUE pose at the stamp, when one lies within half a step on both axes.
struct GridMetric {
  std::string name;        // metric prefix, a dotted name
  std::string estimate;    // the scored estimate's name
  std::size_t robot = 0;   // index into Scenario::robots
  std::size_t camera = 0;  // index into that robot's cameras
  GridAxis l, z;           // m
};
// `approach_metrics:` how a robot truly ends up and how close it truly comes to the ball on the
// way (the vertical stereo paper's obstacle-avoiding drive; docs/scenarios.md): from the truth
// at every physics step, NAME.final_error_m (the robot's final distance from `goal`),
// NAME.min_centre_distance_m (the smallest horizontal distance between the robot's centre and
// the ball's) and NAME.min_clearance_m (that minus the ball's radius and the body's
// circumscribed radius `reach`: a lower bound of the gap between the body and the ball).
struct ApproachMetric {
  std::string name;       // metric prefix, a dotted name
  std::size_t robot = 0;  // index into Scenario::robots
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // m, world frame
  double reach = 0.0;     // m, the body's circumscribed radius
};
std::vector<std::string> ApproachMetricNames(const ApproachMetric& approach);

// `object_metrics:` the obstacles an objects estimate (interfaces.h: ScoredEstimate::
// world_objects) finds, matched one to one to the truth at each entry's stamp (docs/scenarios.md):
// nearest first, an estimate matching an object within its circumscribed radius plus `gate`
// (horizontal distance between the estimate and the object's centre). An object is expected
// while its centre lies within [min_range, max_range] of the robot's true centre and no nearer
// object at least as tall hides its whole bearing interval (else it counts as hidden); an
// estimate that matches no object is false. NAME.<object>.{expected, detected, hidden,
// detection_rate, position_error_m.mean}, NAME.{frames, estimates, expected, detected, missed,
// hidden, false, detection_rate, false_per_frame, position_error_m.{mean, p95, max}}.
struct ObjectMetric {
  std::string name;       // metric prefix, a dotted name
  std::string estimate;   // the objects estimate's name
  std::size_t robot = 0;  // index into Scenario::robots: the estimating robot
  // The scored objects: "ball", another robot, an occluder or a prop (a world primitive) by name.
  std::vector<std::string> objects;
  double gate = 0.3;       // m
  double min_range = 0.0;  // m
  double max_range = 3.0;  // m
};
std::vector<std::string> ObjectMetricNames(const ObjectMetric& metric);

// "NAME.L<L mm>_Z<Z mm>": the metric prefix of cell (i, j) (node i of l, node j of z).
std::string GridCellPrefix(const GridMetric& grid, int i, int j);
// Every name the grid may write: per cell .horizontal_error_mm and .vertical_error_mm, and
// NAME.mean_horizontal_error_mm, NAME.cells_seen.
std::vector<std::string> GridMetricNames(const GridMetric& grid);

// `events:` a camera's true mount knocked at time t: from then on the renderer sees it rotated
// by R = Rz(yaw) Ry(pitch) Rx(roll) (about the robot frame's axes, around the camera's
// position) on top of what it was; the nominal robot_T_sensor the software gets stays.
struct MountEvent {
  double t = 0.0;          // s, in [0, duration)
  std::size_t robot = 0;   // index into Scenario::robots
  std::size_t camera = 0;  // index into its cameras
  Eigen::Vector3d rotate_deg = Eigen::Vector3d::Zero();  // roll, pitch, yaw (deg)
};

struct Threshold {
  std::string metric;
  std::optional<double> min, max;  // the value must be >= min and <= max
};

struct FramesOutput {
  int every = 0;     // write every N-th frame of each camera to DIR/frames/; 0 = none
  bool ids = false;  // also the 16-bit id image (ground truth) next to each colour image
};

struct RenderSettings {
  int supersampling = 2;          // render::RenderOptions
  double texels_per_pixel = 1.0;
  int face_size = 0;
  int face_bands = 3;
  int motion_samples = 4;  // the shutter's time slices per exposure (render/shutter.h)
  int rolling_bands = 8;
  bool shadows = false;  // the moving bodies' shadows on the floor
  // The world's daylight through its windows and the reflections of its emitters in their glass
  // (scene/world_effects.h; the world must have illumination.daylight / reflections).
  bool daylight = false;
  bool reflections = false;
};

// `lights_off:` lights of the world (its emitting primitives) switched off for the whole run:
// they keep their place and shape but neither emit nor shine (a broken or dark lamp).
struct LightsOff {
  std::vector<std::string> names;  // the lights switched off (after the random draw)
};

// `survey:` the map the robots' software is given is a survey of the world, with errors
// (docs/scenarios.md, "Surveyed maps"): every goal's mouth centre, corner post and light is
// moved by N(0, sigma_m) in x and y, each light's height by N(0, height_sigma_m), and all of
// them scaled about the origin by `scale` (the field measured long or short), drawn from the
// seed's stream kSurvey. The renderer and the physics keep the world.
struct Survey {
  double sigma_m = 0.0;         // m, >= 0
  double height_sigma_m = 0.0;  // m, >= 0
  double scale = 1.0;           // as applied (fixed, or 1 + N(0, S))
};

// `reference:` the instrument the scored errors are measured against (docs/scenarios.md,
// "The reference"): a paper's figure is its method's error against its own ground truth (a
// laser localizer, a tape), which has errors of its own. Without it every scored estimate is
// compared with the truth. With it, with the truth plus seeded errors: a robot's pose by
// N(0, position_sigma_m) in x and y and N(0, heading_sigma_deg) in heading, drawn once per
// robot and physics step (every estimate of one instant meets one reading); the ball by
// N(0, ball_sigma_m) in x, y and z, drawn once per ball placement (a ball put down is measured
// once) or, without placements, per step. Streams kReference (core/random.h).
struct Reference {
  double position_sigma_m = 0.0;   // m, >= 0
  double heading_sigma_deg = 0.0;  // degrees, >= 0
  double ball_sigma_m = 0.0;       // m, >= 0
};

// `belief:` what the robot's software is given (docs/scenarios.md, "Truth and belief").
//   kCalibrated  each camera's `file` (or `calibration:`) and nominal mount, and with
//                `survey:` the surveyed map: a camera's `truth:` errors stay unknown to it;
//   kExact       the camera as rendered (`file` with its `truth:` errors applied, the true
//                mount) and the world as rendered: the runner hands the truth's parameters
//                over as the belief. The stages' types do not change (interfaces.h).
enum class Belief { kCalibrated, kExact };
const char* BeliefName(Belief belief);  // "calibrated", "exact"

struct Scenario {
  std::string file;  // the scenario file
  std::string name;
  std::string description;
  std::string world_file;
  scene::World world;
  // What the stages' factories are given (StageSetup::world): `world`, or with `survey:` its
  // surveyed copy (the landmarks moved; primitives, walls and illumination as in `world`).
  scene::World software_world;
  std::optional<Survey> survey;
  std::optional<Reference> reference;  // the scoring's ground-truth instrument; none: the truth
  double duration = 10.0;  // s
  std::uint64_t seed = 1;
  Belief belief = Belief::kCalibrated;
  double time_step = 0.001;        // s
  double output_interval = 0.01;   // s between truth.csv rows
  std::map<std::string, sim::Material> material_overrides;  // physics.materials, by object name
  sim::WorldDescription physics_world;  // the colliders built from the world file
  std::vector<ScenarioRobot> robots;
  std::vector<Occluder> occluders;
  ScenarioBall ball;
  std::vector<std::string> metric_groups;  // localization, control, odometry, ball, timing
  std::vector<Threshold> expect;
  FramesOutput frames;
  RenderSettings render;
  LightsOff lights_off;
  std::vector<MountEvent> events;  // by time (file order among equal times)
  std::vector<GridMetric> grid_metrics;
  std::vector<ApproachMetric> approach_metrics;
  std::vector<ObjectMetric> object_metrics;
  std::optional<Match> match;
};

// What the command line sets over the file (`omnisim run --seed`). Applied while loading, before
// anything is drawn: random placements and `lights_off` come from the seed, so a seed set after
// loading would not reproduce the run that metrics.json records.
struct ScenarioOverrides {
  std::optional<std::uint64_t> seed;  // replaces the file's `seed:`
};

// Reads and checks a scenario file (and its world and camera files). `registry` resolves the
// stage types.
Scenario LoadScenarioFile(const std::string& path, const Registry& registry = Registry::Default());
Scenario LoadScenarioFile(const std::string& path, const ScenarioOverrides& overrides,
                          const Registry& registry = Registry::Default());
// The same for text given in memory, as if it were the file `file`.
Scenario LoadScenarioString(const std::string& text, const std::string& file,
                            const Registry& registry = Registry::Default());
Scenario LoadScenarioString(const std::string& text, const std::string& file,
                            const ScenarioOverrides& overrides,
                            const Registry& registry = Registry::Default());
// Worlds loaded already, by world file (scene::FindWorldFile's result). A load given one takes
// its world from it (a copy: `props:` are added to the copy), or reads the file and adds it: a
// sweep's plan, which loads every job's scenario, reads their world file once. The cache is not
// checked against the file: it is for one pass over files that do not change meanwhile.
using WorldCache = std::map<std::string, scene::World>;
Scenario LoadScenarioString(const std::string& text, const std::string& file,
                            const ScenarioOverrides& overrides, WorldCache* worlds,
                            const Registry& registry = Registry::Default());
Scenario LoadScenarioFile(const std::string& path, const ScenarioOverrides& overrides,
                          WorldCache* worlds, const Registry& registry = Registry::Default());

// Sets the duration (and checks every kick still lies inside it), e.g. for --duration.
// Throws config::InputError naming `what` when out of range.
void SetDuration(Scenario* scenario, double duration, const std::string& what);

// The metric groups and their names (docs/scenarios.md).
const std::vector<std::string>& MetricGroups();
// Every metric name a run of `scenario` produces, sorted.
std::vector<std::string> MetricNames(const Scenario& scenario);

// <data root>/scenarios (scene::DataRoot()).
std::string ScenariosFolder();
// A bare name ("default") is ScenariosFolder()/NAME.yaml; a value with a '/' or ending in
// ".yaml" is a path. nullopt when no such file exists.
std::optional<std::string> FindScenarioFile(const std::string& name_or_path);

struct ScenarioListing {
  std::string name;         // file stem
  std::string file;
  std::string description;  // the `description:` line, or why it could not be read
};
// Every ScenariosFolder()/*.yaml, sorted by name (reads only each file's description).
std::vector<ScenarioListing> ListScenarios();
// FindScenarioFile's file, or a config::InputError that lists the known names.
std::string RequireScenarioFile(const std::string& name_or_path);

}  // namespace omnisim::runner
