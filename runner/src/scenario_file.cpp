// Reading scenario files (docs/scenarios.md). Every rule below throws config::InputError with
// the file, line, key and rule.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <variant>

#include "metric_table.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"
#include "omnisim/core/param_error.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/runner/world_physics.h"
#include "omnisim/scene/pose.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/scene/world_file.h"
#include "omnisim/sim/random.h"

#include "ground.h"

namespace omnisim::runner {
namespace {

namespace fs = std::filesystem;
using config::MapReader;

constexpr double kMaxDuration = 3600.0;  // s
constexpr double kMinTimeStep = 1e-5;    // s
constexpr double kShotClearance = 0.3;   // m, a shot's start from the world's obstacles

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

bool IsName(const std::string& name) {
  if (name.empty()) return false;
  for (const char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

// Names joined by single dots: "stuttgart.keeper.tracker".
bool IsMetricPrefix(const std::string& prefix) {
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = prefix.find('.', start);
    if (!IsName(prefix.substr(start, dot == std::string::npos ? std::string::npos : dot - start))) return false;
    if (dot == std::string::npos) return true;
    start = dot + 1;
  }
}

}  // namespace

const char* BeliefName(Belief belief) { return belief == Belief::kExact ? "exact" : "calibrated"; }

namespace {

std::string ReadName(MapReader& r, const std::string& key = "name") {
  const std::string name = r.String(key);
  if (!IsName(name)) {
    throw r.Error(key, "must be a name of letters, digits, '_' and '-', but it is '" + name + "'");
  }
  return name;
}

// Number rules: the value must satisfy lo < v <= hi (open_lo) or lo <= v <= hi.
double Check(MapReader& r, const std::string& key, double v, double lo, double hi, bool open_lo) {
  const bool ok = (open_lo ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    throw r.Error(key, std::string("must lie in ") + (open_lo ? "(" : "[") + Fmt(lo) + ", " +
                           Fmt(hi) + "], but it is " + Fmt(v));
  }
  return v;
}
double Required(MapReader& r, const std::string& key, double lo, double hi, bool open_lo) {
  return Check(r, key, r.Number(key), lo, hi, open_lo);
}
double Optional(MapReader& r, const std::string& key, double fallback, double lo, double hi,
                bool open_lo) {
  const std::optional<double> v = r.OptionalNumber(key);
  return v ? Check(r, key, *v, lo, hi, open_lo) : fallback;
}

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// `key: NAME`, a robot of the scenario (read so far): its index.
std::size_t FindRobot(MapReader& r, const std::string& key, const Scenario& s) {
  const std::string robot = r.String(key);
  std::vector<std::string> robots;
  for (const ScenarioRobot& other : s.robots) robots.push_back(other.name);
  const auto it = std::find(robots.begin(), robots.end(), robot);
  if (it == robots.end()) throw r.Error(key, "unknown robot '" + robot + "' (robots: " + Join(robots) + ")");
  return static_cast<std::size_t>(it - robots.begin());
}

// `key: NAME`, a camera of robot `robot`: its index among the robot's cameras.
std::size_t FindCamera(MapReader& r, const std::string& key, const ScenarioRobot& robot) {
  const std::string camera = r.String(key);
  std::vector<std::string> cameras;
  for (const CameraMount& m : robot.cameras) cameras.push_back(m.name);
  const auto it = std::find(cameras.begin(), cameras.end(), camera);
  if (it == cameras.end()) {
    throw r.Error(key, "robot '" + robot.name + "' has no camera '" + camera + "' (cameras: " + Join(cameras) + ")");
  }
  return static_cast<std::size_t>(it - cameras.begin());
}

// `key: [from, to, step]` (m) with lowest <= from <= to, step > 0 and at most kMaxGridNodes nodes.
constexpr int kMaxGridNodes = 1000;
GridAxis ReadGridAxis(MapReader& r, const std::string& key, std::optional<double> lowest) {
  const std::vector<double> v = r.NumberList(key, 3);
  GridAxis axis{v[0], v[1], v[2]};
  if (!(axis.step > 0.0)) throw r.Error(key, "the step (third number) must be > 0, but it is " + Fmt(axis.step));
  if (lowest && !(axis.from >= *lowest)) {
    throw r.Error(key, "from (first number) must be >= " + Fmt(*lowest) + ", but it is " + Fmt(axis.from));
  }
  if (!(axis.to >= axis.from)) throw r.Error(key, "must be [from, to, step] with from <= to, but to is " + Fmt(axis.to));
  if ((axis.to - axis.from) / axis.step >= kMaxGridNodes) {
    throw r.Error(key, "more than " + std::to_string(kMaxGridNodes) + " nodes");
  }
  return axis;
}

// `start: {position: [x, y], yaw_deg: Y}`.
sim::Pose2 ReadStart(MapReader& r) {
  MapReader s = r.Map("start");
  const std::vector<double> xy = s.NumberList("position", 2);
  const double yaw = s.OptionalNumber("yaw_deg").value_or(0.0);
  s.Finish();
  return sim::Pose2{xy[0], xy[1], sim::WrapAngle(yaw * core::kDegToRad)};
}

void ReadOdometry(MapReader& r, sim::OdometryConfig* odometry) {
  std::optional<MapReader> o = r.OptionalMap("odometry");
  if (!o) return;
  sim::OdometryNoise& n = odometry->noise;
  const double big = 1.0;
  n.translation_variance_per_metre =
      Optional(*o, "translation_variance_per_metre", n.translation_variance_per_metre, 0.0, big, false);
  n.translation_variance_per_radian =
      Optional(*o, "translation_variance_per_radian", n.translation_variance_per_radian, 0.0, big, false);
  n.rotation_variance_per_radian =
      Optional(*o, "rotation_variance_per_radian", n.rotation_variance_per_radian, 0.0, big, false);
  n.rotation_variance_per_metre =
      Optional(*o, "rotation_variance_per_metre", n.rotation_variance_per_metre, 0.0, big, false);
  odometry->wheel_radius_scale =
      Optional(*o, "wheel_radius_scale", odometry->wheel_radius_scale, 0.5, 2.0, false);
  if (o->Has("encoder_ticks_per_revolution")) {
    const int ticks = o->Integer("encoder_ticks_per_revolution");
    if (ticks < 0) {
      throw o->Error("encoder_ticks_per_revolution", "must be >= 0 (0 = ideal encoders), but it is " +
                                                         std::to_string(ticks));
    }
    odometry->encoder_ticks_per_revolution = ticks;
  }
  o->Finish();
}

void ReadLimits(MapReader& r, sim::RobotLimits* limits) {
  std::optional<MapReader> l = r.OptionalMap("limits");
  if (!l) return;
  limits->max_speed = Optional(*l, "max_speed", limits->max_speed, 0.0, 10.0, true);
  limits->max_acceleration = Optional(*l, "max_acceleration", limits->max_acceleration, 0.0, 50.0, true);
  limits->max_omega = Optional(*l, "max_omega", limits->max_omega, 0.0, 50.0, true);
  limits->max_angular_acceleration =
      Optional(*l, "max_angular_acceleration", limits->max_angular_acceleration, 0.0, 500.0, true);
  l->Finish();
}

void ReadMountSwing(MapReader& r, sim::MountSwingSpec* swing) {
  std::optional<MapReader> m = r.OptionalMap("mount_swing");
  if (!m) return;
  swing->roll_stddev = Optional(*m, "roll_deg", swing->roll_stddev / core::kDegToRad, 0.0, 10.0, false) * core::kDegToRad;
  swing->pitch_stddev = Optional(*m, "pitch_deg", swing->pitch_stddev / core::kDegToRad, 0.0, 10.0, false) * core::kDegToRad;
  swing->correlation_length =
      Optional(*m, "correlation_length", swing->correlation_length, 0.0, 100.0, true);
  m->Finish();
}

// A mount's `pose: {position: [x, y, z], rpy_deg: [r, p, y]}` (scene/pose.h's convention).
Eigen::Isometry3d ReadMountPose(MapReader& pose) {
  const std::vector<double> position = pose.NumberList("position", 3);
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (pose.Has("rpy_deg")) {
    const std::vector<double> v = pose.NumberList("rpy_deg", 3);
    rpy = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  pose.Finish();
  return scene::PoseFromRpyDeg(Eigen::Vector3d(position[0], position[1], position[2]), rpy);
}

// `reference: {position_sigma_m, heading_sigma_deg, ball_sigma_m}` (scenario.h Reference).
void ReadReference(MapReader& root, Scenario* s) {
  std::optional<MapReader> r = root.OptionalMap("reference");
  if (!r) return;
  Reference reference;
  reference.position_sigma_m = Optional(*r, "position_sigma_m", 0.0, 0.0, 1.0, false);
  reference.heading_sigma_deg = Optional(*r, "heading_sigma_deg", 0.0, 0.0, 10.0, false);
  reference.ball_sigma_m = Optional(*r, "ball_sigma_m", 0.0, 0.0, 1.0, false);
  r->Finish();
  s->reference = reference;
}

// `survey: {sigma_m, height_sigma_m, scale}` (scenario.h Survey): the stages' map, a copy of
// the world whose landmarks, walls and obstacles are moved by the survey's errors, drawn in file
// order (goals, corner posts, lights: x then y, then a light's z; then the colliding primitives:
// x, y) after the scale.
void ReadSurvey(MapReader& root, Scenario* s) {
  s->software_world = s->world;
  std::optional<MapReader> r = root.OptionalMap("survey");
  if (!r) return;
  sim::Rng rng(sim::DeriveSeed(s->seed, sim::Stream::kSurvey));
  Survey survey;
  survey.sigma_m = Optional(*r, "sigma_m", 0.0, 0.0, 10.0, false);
  survey.height_sigma_m = Optional(*r, "height_sigma_m", 0.0, 0.0, 10.0, false);
  if (r->Has("scale")) {
    survey.scale = (r->IsMap("scale") ? 1.0 : 0.0) + ReadFixedOrDrawn(*r, "scale", rng);
    if (!(survey.scale > 0.9 && survey.scale < 1.1)) {
      throw r->Error("scale", "must lie in (0.9, 1.1), but it is " + Fmt(survey.scale));
    }
  }
  r->Finish();
  const auto move = [&](Eigen::Vector2d* p) {
    *p *= survey.scale;
    const double dx = survey.sigma_m * rng.Normal();
    const double dy = survey.sigma_m * rng.Normal();
    *p += Eigen::Vector2d(dx, dy);
  };
  scene::Landmarks& m = s->software_world.landmarks;
  for (scene::GoalLandmark& g : m.goals) move(&g.mouth_centre);
  for (scene::CornerPostLandmark& p : m.corner_posts) move(&p.position);
  for (scene::LightLandmark& l : m.lights) {
    Eigen::Vector2d xy = l.position.head<2>();
    move(&xy);
    l.position.head<2>() = xy;
    l.position.z() += survey.height_sigma_m * rng.Normal();
  }
  // Then the walls and obstacles (every colliding primitive, the ground's rectangle included, in
  // file order): the maps built from the world's structure, such as Gamallo's free space, are
  // built from the survey too. Their footprint is scaled with the map and their centre moved.
  for (scene::Primitive& p : s->software_world.primitives) {
    if (!p.collides) continue;
    Eigen::Vector2d xy = p.world_T_body.translation().head<2>();
    move(&xy);
    p.world_T_body.translation().head<2>() = xy;
    p.size.x() *= survey.scale;  // a box's x extent; a sphere's or cylinder's radius
    if (p.shape == scene::Shape::kBox) p.size.y() *= survey.scale;
  }
  s->survey = survey;
}

// `robot_index`, `camera_index`: whose stream of `seed` a `truth:` block draws from.
// `calibration_frames: {pose: {position: [x, y], yaw_deg: Y}, distances_m: [...], check_m:
// [...], azimuths_deg: [...]}` (scenario.h CalibrationFrames).
CalibrationFrames ReadCalibrationFrames(MapReader& r) {
  CalibrationFrames f;
  MapReader pose = r.Map("pose");
  const std::vector<double> xy = pose.NumberList("position", 2);
  const double yaw = pose.OptionalNumber("yaw_deg").value_or(0.0);
  pose.Finish();
  f.world_T_robot = sim::Pose2{xy[0], xy[1], sim::WrapAngle(yaw * core::kDegToRad)};
  const auto distances = [&](const std::string& key, std::size_t min_size) {
    std::vector<double> v = r.NumberList(key, min_size, 64);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(v[i] > 0.0 && v[i] <= 20.0)) {
        throw r.Error(key, "every distance must lie in (0, 20] m, but item " + std::to_string(i + 1) + " is " + Fmt(v[i]));
      }
      if (i > 0 && !(v[i] > v[i - 1])) throw r.Error(key, "the distances must increase");
    }
    return v;
  };
  f.distances_m = distances("distances_m", 3);
  if (r.Has("check_m")) f.check_m = distances("check_m", 1);
  for (double c : f.check_m) {
    if (std::find(f.distances_m.begin(), f.distances_m.end(), c) != f.distances_m.end()) {
      throw r.Error("check_m", "must not repeat a distance of distances_m (" + Fmt(c) + ")");
    }
  }
  f.azimuths_deg = r.Has("azimuths_deg") ? r.NumberList("azimuths_deg", 1, 36) : std::vector<double>{0.0};
  for (double a : f.azimuths_deg) {
    if (!(a >= -180.0 && a < 360.0)) throw r.Error("azimuths_deg", "every azimuth must lie in [-180, 360), but one is " + Fmt(a));
  }
  r.Finish();
  return f;
}

CameraMount ReadCameraMount(MapReader& c, const fs::path& folder, double time_step, std::uint64_t seed,
                            std::size_t robot_index, std::size_t camera_index, Belief belief) {
  CameraMount mount;
  mount.name = ReadName(c);
  mount.file = scene::ResolveCameraFile(c, c.String("file"), folder.string());
  if (c.Has("pose") == c.Has("pose_file")) {
    throw c.Error(c.Has("pose") ? "pose_file" : "pose", "give the camera's `pose` or a `pose_file`, exactly one");
  }
  if (c.Has("pose")) {
    MapReader pose = c.Map("pose");
    mount.robot_T_sensor = ReadMountPose(pose);
  } else {
    // A camera-pose file (omnisim stuttgart-calibrate writes them): format, camera, pose.
    const std::string pose_file =
        scene::ResolveDataFile(c, "pose_file", c.String("pose_file"), folder.string(), "camera-pose file");
    MapReader f = MapReader::FromFile(pose_file);
    if (f.String("format") != "omnisim_camera_pose") {
      throw f.Error("format", "must be omnisim_camera_pose");
    }
    f.OptionalString("robot");
    const std::string camera = f.String("camera");
    if (camera != mount.name) {
      throw f.Error("camera", "the file is for camera '" + camera + "', not '" + mount.name + "'");
    }
    MapReader pose = f.Map("pose");
    mount.robot_T_sensor = ReadMountPose(pose);
    f.Finish();
  }
  mount.rate_hz = Optional(c, "rate_hz", 30.0, 0.0, 1.0 / time_step, true);
  mount.phase_s = c.OptionalNumber("phase_s").value_or(0.0);
  if (!(mount.phase_s >= 0.0 && mount.phase_s < 1.0 / mount.rate_hz)) {
    throw c.Error("phase_s", "must lie in [0, 1 / rate_hz) = [0, " + Fmt(1.0 / mount.rate_hz) +
                                 "), but it is " + Fmt(mount.phase_s));
  }
  config::CameraFile camera = config::ReadCameraFile(mount.file);
  camera.sensor = scene::ReadSensorOverrides(c, camera.sensor);
  mount.calibration_file = mount.file;
  mount.calibration = std::make_shared<const optics::Camera>(camera.camera);
  if (c.Has("calibration")) {
    mount.calibration_file = scene::ResolveDataFile(c, "calibration", c.String("calibration"), folder.string(), "camera file");
    const optics::Camera software = config::LoadCameraFile(mount.calibration_file);
    if (software.model_name() != camera.camera.model_name()) {
      throw c.Error("calibration", "must be a " + std::string(camera.camera.model_name()) + " camera like '" + mount.file +
                                       "', but it is " + std::string(software.model_name()));
    }
    const optics::ImageSize &a = software.image(), &b = camera.camera.image();
    if (a.width != b.width || a.height != b.height) {
      throw c.Error("calibration", "must have the image size of '" + mount.file + "' (" + std::to_string(b.width) + " x " +
                                       std::to_string(b.height) + "), but it has " + std::to_string(a.width) + " x " +
                                       std::to_string(a.height));
    }
    mount.calibration = std::make_shared<const optics::Camera>(software);
  }
  mount.true_robot_T_sensor = mount.robot_T_sensor;
  if (std::optional<MapReader> t = c.OptionalMap("truth")) {
    if (camera_index >= 256) throw c.Error("truth", "a robot with a `truth:` camera may have at most 256 cameras");
    sim::Rng rng(sim::DeriveSeed(seed, sim::Stream::kCameraTruth, 256 * robot_index + camera_index));
    mount.truth = ReadCameraTruth(*t, camera.camera, rng);
    camera.camera = TrueCamera(camera.camera, *mount.truth);
    mount.true_robot_T_sensor = TrueMount(mount.robot_T_sensor, *mount.truth);
  }
  if (belief == Belief::kExact) {
    // The runner hands the software the camera as rendered: the truth's model and mount.
    if (c.Has("calibration")) {
      throw c.Error("calibration", "must not be given with belief: exact (the software gets the camera as rendered)");
    }
    mount.calibration = std::make_shared<const optics::Camera>(camera.camera);
    mount.robot_T_sensor = mount.true_robot_T_sensor;
  }
  if (std::optional<MapReader> f = c.OptionalMap("calibration_frames")) mount.calibration_frames = ReadCalibrationFrames(*f);
  c.Finish();
  mount.camera = std::make_shared<const config::CameraFile>(std::move(camera));
  return mount;
}

// `key: {type: NAME, ...params}`; the factory reads the parameters. Without the key, the
// default type with no parameters.
template <typename T>
StageChoice<T> ReadStage(MapReader& r, const std::string& key, const std::string& fallback,
                         const RegistryEntry<T>* (Registry::*find)(const std::string&) const,
                         std::vector<std::string> (Registry::*names)() const,
                         const Registry& registry, const Scenario& scenario,
                         std::vector<std::string>* metric_names, bool* has_course) {
  std::optional<MapReader> section = r.OptionalMap(key);
  if (!section && fallback.empty()) throw r.Error(key, "missing required key");
  MapReader params = section ? *section : MapReader::FromString("{}", r.file());
  const std::string type = section ? params.String("type") : fallback;
  const RegistryEntry<T>* entry = (registry.*find)(type);
  if (!entry) {
    throw (section ? params.Error("type", "unknown " + key + " '" + type + "' (known: " +
                                              Join((registry.*names)()) + ")")
                   : r.Error(key, "the default " + key + " '" + type + "' is not registered"));
  }
  StageChoice<T> choice;
  choice.type = type;
  StageSetup setup;
  setup.scenario_file = r.file();
  setup.world_file = scenario.world_file;
  setup.world = &scenario.software_world;
  setup.ball_radius = scenario.ball.radius;
  choice.make = entry->factory(params, setup);
  params.Finish();
  *metric_names = entry->metric_names;
  if (has_course) *has_course = entry->has_course;
  return choice;
}

OccluderMotion ReadMotion(MapReader& r, const std::set<std::string>& robots, const Ground& ground) {
  OccluderMotion m;
  std::optional<MapReader> section = r.OptionalMap("motion");
  if (!section) return m;
  MapReader& s = *section;
  const std::string type = s.String("type");
  if (type == "static") {
    m.type = OccluderMotion::Type::kStatic;
  } else if (type == "path") {
    m.type = OccluderMotion::Type::kPath;
    std::vector<MapReader> list = s.MapList("waypoints");
    if (list.empty()) throw s.Error("waypoints", "must list at least one waypoint");
    for (MapReader& w : list) {
      const std::vector<double> xy = w.NumberList("position", 2);
      w.Finish();
      m.waypoints.emplace_back(xy[0], xy[1]);
      const std::string problem = ground.Problem(m.waypoints.back(), "the waypoint");
      if (!problem.empty()) throw w.Error("position", problem);
    }
    m.loop = s.OptionalBool("loop").value_or(true);
    m.speed = Optional(s, "speed", m.speed, 0.0, 10.0, true);
  } else if (type == "random_walk") {
    m.type = OccluderMotion::Type::kRandomWalk;
    MapReader area = s.Map("area");
    const std::vector<double> lo = area.NumberList("min", 2);
    const std::vector<double> hi = area.NumberList("max", 2);
    area.Finish();
    if (!(hi[0] > lo[0] && hi[1] > lo[1])) {
      throw s.Error("area", "max must be greater than min in x and y");
    }
    m.area_min = sim::Vec2(lo[0], lo[1]);
    m.area_max = sim::Vec2(hi[0], hi[1]);
    const std::string problem = ground.BoxProblem(m.area_min, m.area_max, "the random walk's area");
    if (!problem.empty()) throw s.Error("area", problem);
    m.speed = Optional(s, "speed", m.speed, 0.0, 10.0, true);
  } else if (type == "follow") {
    m.type = OccluderMotion::Type::kFollow;
    m.follow = s.String("robot");
    if (!robots.count(m.follow)) {
      throw s.Error("robot", "'" + m.follow + "' is not a robot or an earlier occluder (known: " +
                                 Join(std::vector<std::string>(robots.begin(), robots.end())) + ")");
    }
    const std::vector<double> offset = s.NumberList("offset", 2);
    m.offset = sim::Vec2(offset[0], offset[1]);
    if (m.offset.norm() < 0.3) throw s.Error("offset", "must keep at least 0.3 m from the robot");
    m.speed = Optional(s, "speed", m.speed, 0.0, 10.0, true);
  } else {
    throw s.Error("type", "must be static, path, random_walk or follow, but it is '" + type + "'");
  }
  s.Finish();
  return m;
}

sim::Kick ReadKick(MapReader& k, double duration, const std::set<std::string>& robots,
                   double ball_radius) {
  sim::Kick kick;
  kick.time = k.Number("t");
  if (!(kick.time >= 0.0 && kick.time < duration)) {
    throw k.Error("t", "must lie in [0, duration) = [0, " + Fmt(duration) + "), but it is " +
                           Fmt(kick.time));
  }
  kick.speed = Required(k, "speed", 0.0, 50.0, false);
  kick.azimuth = k.OptionalNumber("azimuth_deg").value_or(0.0) * core::kDegToRad;
  kick.elevation = Optional(k, "elevation_deg", 0.0, -90.0, 90.0, false) * core::kDegToRad;
  if (k.Has("spin")) {
    const std::vector<double> w = k.NumberList("spin", 3);
    kick.kick_omega_ball = sim::Vec3(w[0], w[1], w[2]);
  }
  if (k.IsList("from")) {
    const std::vector<double> p = k.NumberList("from", 2, 3);
    if (p.size() == 3 && p[2] < ball_radius) {
      throw k.Error("from", "the ball's centre must be at least its radius (" + Fmt(ball_radius) +
                                " m) above the floor, but z is " + Fmt(p[2]));
    }
    kick.world_p_ball = sim::Vec3(p[0], p[1], p.size() == 3 ? p[2] : ball_radius);
  } else if (k.Has("from")) {
    const std::string from = k.String("from");
    if (!robots.count(from)) {
      std::vector<std::string> known(robots.begin(), robots.end());
      throw k.Error("from", "unknown robot '" + from + "' (robots: " + Join(known) +
                                "; or give a point [x, y])");
    }
    kick.robot = from;
  }
  k.Finish();
  return kick;
}

// Whether (x, y) lies over collider `c` (a box or a cylinder, seen from above; any point over a
// half space), at least `margin` inside its edge.
bool Over(const sim::StaticCollider& c, const sim::Vec2& p, double margin) {
  const Eigen::Vector3d local = c.world_T_body.inverse() * Eigen::Vector3d(p.x(), p.y(), c.world_T_body.translation().z());
  if (const auto* box = std::get_if<sim::BoxShape>(&c.shape)) {
    return std::abs(local.x()) <= 0.5 * box->size.x() - margin && std::abs(local.y()) <= 0.5 * box->size.y() - margin;
  }
  if (const auto* cylinder = std::get_if<sim::CylinderShape>(&c.shape)) return local.head<2>().norm() <= cylinder->radius - margin;
  return std::holds_alternative<sim::HalfSpaceShape>(c.shape);
}

// Whether (x, y) lies over one of the world's ground colliders (the carpet, the hall floor).
bool OverGround(const sim::WorldDescription& world, const sim::Vec2& p) {
  for (const sim::StaticCollider& c : world.colliders) {
    if (c.role == sim::ColliderRole::kGround && Over(c, p, 0.0)) return true;
  }
  return false;
}

// A ball centre `[x, y]` (resting on the floor: z = radius) or `[x, y, z]` (z >= radius) at
// list item `key` (a key or a path such as "positions[2]"), over the world's ground.
// `what`: the point's description, to open the rule with ("" for none).
Eigen::Vector3d CheckBallPoint(MapReader& r, const std::string& key, const std::vector<double>& p,
                               double radius, const sim::WorldDescription* world, const std::string& what = "") {
  if (p.size() == 3 && p[2] < radius) {
    throw r.Error(key, what + "the ball's centre must be at least its radius (" + Fmt(radius) +
                           " m) above the floor");
  }
  if (world && !OverGround(*world, sim::Vec2(p[0], p[1]))) {
    throw r.Error(key, what + "(" + Fmt(p[0]) + ", " + Fmt(p[1]) + ") is not over the world's ground");
  }
  return Eigen::Vector3d(p[0], p[1], p.size() == 3 ? p[2] : radius);
}

Eigen::Vector3d ReadBallPoint(MapReader& r, const std::string& key, double radius) {
  return CheckBallPoint(r, key, r.NumberList(key, 2, 3), radius, nullptr);
}

// A held ball must not overlap a robot's or an occluder's body (its footprint up to its height)
// at the start: held in place, it would push the body a step at a time.
void CheckHeldBallClear(MapReader& p, const std::string& key, std::size_t k, const Scenario& s) {
  const Eigen::Vector3d& c = s.ball.placements[k];
  const double radius = s.ball.radius;
  std::vector<std::pair<std::string, const sim::RobotSpec*>> bodies;
  for (const ScenarioRobot& r : s.robots) bodies.emplace_back(r.name, &r.spec);
  for (const Occluder& o : s.occluders) bodies.emplace_back(o.name, &o.spec);
  for (const auto& [name, spec] : bodies) {
    if (c.z() - radius >= spec->height) continue;
    const sim::Vec2 local = spec->initial_world_T_robot.Inverse() * sim::Vec2(c.head<2>());
    double gap = 0.0;
    if (const auto* circle = std::get_if<sim::CircleFootprint>(&spec->footprint)) {
      gap = local.norm() - circle->radius;
    } else {
      const auto& rectangle = std::get<sim::RectangleFootprint>(spec->footprint);
      gap = std::hypot(std::max(0.0, std::abs(local.x()) - 0.5 * rectangle.length),
                       std::max(0.0, std::abs(local.y()) - 0.5 * rectangle.width));
    }
    if (gap < radius) {
      throw p.Error(key, "the held ball's placement " + std::to_string(k) + " (" + Fmt(c.x()) + ", " + Fmt(c.y()) + ", " +
                             Fmt(c.z()) + ") overlaps '" + name + "' at its start");
    }
  }
}

// `grid: {L: [from, to, step], Z: [...], azimuths_deg: [...], robot: NAME, camera: NAME}`: ball
// centres around the camera's axis of the robot at its start pose, L outer, then Z, then the
// azimuths (robot frame).
void ReadBallGrid(MapReader& p, const Scenario& s, std::vector<Eigen::Vector3d>* out) {
  MapReader g = p.Map("grid");
  const GridAxis l = ReadGridAxis(g, "L", 0.0);
  const GridAxis z = ReadGridAxis(g, "Z", std::nullopt);
  const std::vector<double> azimuths = g.NumberList("azimuths_deg", 1, 360);
  const std::size_t robot = FindRobot(g, "robot", s);
  const ScenarioRobot& r = s.robots[robot];
  if (!r.placements.empty()) {
    throw g.Error("robot", "robot '" + r.name + "' has placements: the grid stands around a robot that stays at its start");
  }
  const Eigen::Vector3d viewpoint = r.cameras[FindCamera(g, "camera", r)].robot_T_sensor.translation();
  g.Finish();
  if (static_cast<double>(l.Count()) * z.Count() * static_cast<double>(azimuths.size()) > 1e6) {
    throw p.Error("grid", "more than 10^6 positions");
  }
  const sim::Pose2& start = r.spec.initial_world_T_robot;
  for (int i = 0; i < l.Count(); ++i) {
    for (int j = 0; j < z.Count(); ++j) {
      for (const double azimuth : azimuths) {
        const Eigen::Vector3d p_world = FromCameraAxis(start, viewpoint, {l.Node(i), z.Node(j), azimuth * core::kDegToRad});
        const std::string what = "the point at L " + Fmt(l.Node(i)) + ", Z " + Fmt(z.Node(j)) + ", azimuth " + Fmt(azimuth) + " deg: ";
        out->push_back(CheckBallPoint(p, "grid", {p_world.x(), p_world.y(), p_world.z()}, s.ball.radius, &s.physics_world, what));
      }
    }
  }
}

// `placements: {every_s: T, positions: [[x, y], [x, y, z], ...] | grid: {...}, settle_s: S,
// hold: B}` (docs/scenarios.md).
void ReadBallPlacements(MapReader& r, Scenario* s) {
  ScenarioBall& ball = s->ball;
  MapReader p = r.Map("placements");
  ball.placement_period = Required(p, "every_s", 0.0, kMaxDuration, true);
  ball.placement_settle = p.OptionalNumber("settle_s").value_or(0.0);
  if (!(ball.placement_settle >= 0.0 && ball.placement_settle < ball.placement_period)) {
    throw p.Error("settle_s", "must lie in [0, every_s) = [0, " + Fmt(ball.placement_period) + "), but it is " +
                                  Fmt(ball.placement_settle));
  }
  ball.placement_hold = p.OptionalBool("hold").value_or(false);
  if (p.Has("positions") == p.Has("grid")) {
    throw r.Error("placements", "give exactly one of 'positions' and 'grid'");
  }
  const std::string key = p.Has("positions") ? "positions" : "grid";
  if (p.Has("positions")) {
    const std::vector<std::vector<double>> list = p.NumberLists("positions", 2, 3);
    if (list.empty()) throw p.Error("positions", "must list at least one position");
    for (std::size_t k = 0; k < list.size(); ++k) {
      ball.placements.push_back(CheckBallPoint(p, "positions[" + std::to_string(k) + "]", list[k],
                                               ball.radius, &s->physics_world));
    }
  } else {
    ReadBallGrid(p, *s, &ball.placements);
  }
  if (ball.placement_hold) {
    for (std::size_t k = 0; k < ball.placements.size(); ++k) CheckHeldBallClear(p, key, k, *s);
  }
  const double needed = static_cast<double>(ball.placements.size()) * ball.placement_period;
  if (needed > s->duration + ball.placement_period + 1e-9) {
    throw p.Error(key, std::to_string(ball.placements.size()) + " positions every " +
                           Fmt(ball.placement_period) + " s need a duration of at least " +
                           Fmt(needed - ball.placement_period) + " s, but it is " + Fmt(s->duration));
  }
  p.Finish();
  ball.position = ball.placements.front();
}

// `key: [lo, hi]` with bound <= lo <= hi <= top (lo > bound when open_lo), else `fallback`.
std::array<double, 2> ReadRange(MapReader& r, const std::string& key, std::array<double, 2> fallback,
                                double bound, double top, bool open_lo) {
  if (!r.Has(key)) return fallback;
  const std::vector<double> v = r.NumberList(key, 2);
  Check(r, key, v[0], bound, top, open_lo);
  Check(r, key, v[1], bound, top, open_lo);
  if (v[0] > v[1]) throw r.Error(key, "must be [low, high] with low <= high, but it is [" + Fmt(v[0]) + ", " + Fmt(v[1]) + "]");
  return {v[0], v[1]};
}

// The index of goal `name` among the world's goal landmarks.
std::size_t FindGoal(MapReader& r, const std::string& key, const scene::World& world) {
  const std::string name = r.String(key);
  std::vector<std::string> known;
  for (std::size_t i = 0; i < world.landmarks.goals.size(); ++i) {
    if (world.landmarks.goals[i].name == name) return i;
    known.push_back(world.landmarks.goals[i].name);
  }
  throw r.Error(key, "'" + name + "' is not a goal of world '" + world.name + "' (goals: " + Join(known) + ")");
}

// `shots: {count: N, goal: NAME, ...}` (docs/scenarios.md): drawn here from the seed's
// Stream::kShots, each also a kick.
void ReadShots(MapReader& r, Scenario* s) {
  ScenarioBall& ball = s->ball;
  MapReader m = r.Map("shots");
  ShotSchedule schedule;
  const int count = m.Integer("count");
  if (count < 1 || count > 100000) throw m.Error("count", "must lie in [1, 100000], but it is " + std::to_string(count));
  schedule.goal = FindGoal(m, "goal", s->world);
  schedule.every_s = Optional(m, "every_s", 4.0, 0.0, kMaxDuration, true);
  const double first = Optional(m, "first_s", 0.5, 0.0, kMaxDuration, false);
  const double last = first + static_cast<double>(count - 1) * schedule.every_s;
  if (!(last < s->duration)) {
    throw m.Error("count", std::to_string(count) + " shots from " + Fmt(first) + " s every " + Fmt(schedule.every_s) +
                               " s end at " + Fmt(last) + " s, not inside the duration (" + Fmt(s->duration) + " s)");
  }
  const std::array<double, 2> distance = ReadRange(m, "distance", {3.0, 8.0}, 0.0, 100.0, true);
  const std::array<double, 2> speed = ReadRange(m, "speed", {6.0, 11.0}, 0.0, 50.0, true);
  const double chip_share = Optional(m, "chip_share", 0.5, 0.0, 1.0, false);
  const std::array<double, 2> chip = ReadRange(m, "chip_elevation_deg", {20.0, 40.0}, -90.0, 90.0, false);
  const std::array<double, 2> flat = ReadRange(m, "flat_elevation_deg", {0.0, 4.0}, -90.0, 90.0, false);
  const double margin = Optional(m, "aim_margin", 0.3, 0.0, 10.0, false);
  const double spread = Optional(m, "spread_deg", 60.0, 0.0, 89.0, false) * core::kDegToRad;
  m.Finish();

  const scene::GoalLandmark& goal = s->world.landmarks.goals[schedule.goal];
  const Eigen::Vector2d out_of_goal(-std::cos(goal.yaw), -std::sin(goal.yaw));
  const Eigen::Vector2d to_left_post(-std::sin(goal.yaw), std::cos(goal.yaw));
  // The field: the ground collider just in front of the goal's mouth (the carpet).
  const sim::StaticCollider* field = nullptr;
  for (const sim::StaticCollider& c : s->physics_world.colliders) {
    if (!field && c.role == sim::ColliderRole::kGround && Over(c, goal.mouth_centre + 0.1 * out_of_goal, 0.0)) field = &c;
  }
  if (!field) throw m.Error("goal", "no ground lies in front of goal '" + goal.name + "' to shoot from");
  const auto clear = [&](const sim::Vec2& p) {
    if (!Over(*field, p, ball.radius)) return false;
    for (const sim::StaticCollider& c : s->physics_world.colliders) {
      if (ObstacleDistance(c, p, 2.0 * ball.radius) < kShotClearance) return false;
    }
    return true;
  };
  sim::Rng rng(sim::DeriveSeed(s->seed, sim::Stream::kShots));
  const auto between = [&rng](const std::array<double, 2>& range) {
    return range[0] + (range[1] - range[0]) * rng.Uniform01();
  };
  for (int k = 0; k < count; ++k) {
    Shot shot;
    shot.t = first + static_cast<double>(k) * schedule.every_s;
    bool placed = false;
    for (int draw = 0; draw < 1000 && !placed; ++draw) {
      const double r_from = between(distance);
      const double angle = spread * (2.0 * rng.Uniform01() - 1.0);
      const Eigen::Vector2d dir = Eigen::Rotation2Dd(angle) * out_of_goal;
      const sim::Vec2 p = goal.mouth_centre + r_from * dir;
      if (clear(p)) {
        shot.from = Eigen::Vector3d(p.x(), p.y(), ball.radius);
        placed = true;
      }
    }
    if (!placed) {
      throw m.Error("distance", "no point at this distance from '" + goal.name + "' within " +
                                    Fmt(spread * core::kRadToDeg) + " deg of its axis lies on the field in front of it, " +
                                    Fmt(kShotClearance) + " m from obstacles, in 1000 draws");
    }
    shot.aim_y = (0.5 * goal.geometry.width + margin) * (2.0 * rng.Uniform01() - 1.0);
    const Eigen::Vector2d aim = goal.mouth_centre + shot.aim_y * to_left_post;
    shot.azimuth = std::atan2(aim.y() - shot.from.y(), aim.x() - shot.from.x());
    shot.speed = between(speed);
    shot.chip = rng.Uniform01() < chip_share;
    shot.elevation = between(shot.chip ? chip : flat) * core::kDegToRad;
    sim::Kick kick;
    kick.time = shot.t;
    kick.speed = shot.speed;
    kick.azimuth = shot.azimuth;
    kick.elevation = shot.elevation;
    kick.world_p_ball = shot.from;
    ball.kicks.push_back(kick);
    schedule.shots.push_back(shot);
  }
  ball.shots = std::move(schedule);
}

// `ball: {radius: R}`, the size of the ball of a world without one (the vertical stereo paper's
// 75 mm obstacle ball), read before the robots: their kickers and stages depend on it.
void ReadBallRadius(MapReader& root, Scenario* s) {
  std::optional<MapReader> b = root.OptionalMap("ball");
  if (!b || !b->Has("radius")) return;
  for (const scene::Body& body : s->world.bodies) {
    if (body.name == "ball" && !body.parts.empty()) {
      throw b->Error("radius", "world '" + s->world.name + "' brings its own ball (radius " + Fmt(body.parts.front().size.x()) +
                                   " m); a scenario sizes only the ball of a world without one");
    }
  }
  s->ball.radius = Required(*b, "radius", 0.0, 0.5, true);
}

void ReadBall(MapReader& root, Scenario* s, const std::set<std::string>& robots) {
  ScenarioBall& ball = s->ball;
  // The world's ball, if it has one.
  ball.present = false;
  for (const scene::Body& b : s->world.bodies) {
    if (b.name == "ball" && !b.parts.empty()) {
      ball.present = true;
      ball.position = b.world_T_body.translation();
      ball.radius = b.parts.front().size.x();
    }
  }
  std::optional<MapReader> section = root.OptionalMap("ball");
  if (!section) return;
  MapReader& r = *section;
  if (!ball.present) {
    ball.present = true;
    ball.radius = r.Has("radius") ? s->ball.radius : scene::kMslBallRadius;  // ReadBallRadius checked it
    r.OptionalNumber("radius");
    ball.position = Eigen::Vector3d(0.0, 0.0, ball.radius);
  }
  if (r.Has("position")) {
    if (r.Has("placements")) {
      throw r.Error("position", "a ball with placements starts at its first placement: drop 'position'");
    }
    ball.position = ReadBallPoint(r, "position", ball.radius);
  }
  if (r.Has("placements")) ReadBallPlacements(r, s);
  if (r.Has("shots")) {
    if (r.Has("placements")) throw r.Error("shots", "give placements or shots, not both");
    ReadShots(r, s);
  }
  if (r.Has("velocity")) {
    const std::vector<double> v = r.NumberList("velocity", 3);
    ball.velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (r.Has("kicks")) {
    for (MapReader& k : r.MapList("kicks")) {
      ball.kicks.push_back(ReadKick(k, s->duration, robots, ball.radius));
    }
  }
  if (ball.placement_hold) {
    for (const char* key : {"kicks", "velocity"}) {
      if (r.Has(key)) throw r.Error(key, "a held ball (placements: {hold: true}) cannot move: drop '" + std::string(key) + "' or the hold");
    }
  }
  r.Finish();
}

void ReadPhysics(MapReader& root, Scenario* s) {
  std::optional<MapReader> section = root.OptionalMap("physics");
  if (!section) return;
  MapReader& p = *section;
  // At least 10 us: a smaller step is no physics Bullet resolves, and 1e-300 asked for more steps
  // than memory holds.
  s->time_step = Optional(p, "time_step", s->time_step, kMinTimeStep, 0.01, false);
  s->output_interval = Optional(p, "output_interval", s->output_interval, 0.0, 10.0, true);
  const double ratio = s->output_interval / s->time_step;
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6) {
    throw p.Error("output_interval", "must be a whole multiple of time_step (" +
                                         Fmt(s->time_step) + " s), but it is " +
                                         Fmt(s->output_interval));
  }
  if (std::optional<MapReader> materials = p.OptionalMap("materials")) {
    std::set<std::string> colliding;
    for (const scene::Primitive& prim : s->world.primitives) {
      if (prim.collides) colliding.insert(prim.name);
    }
    for (const std::string& name : materials->Keys()) {
      if (!colliding.count(name)) {
        throw materials->Error(name, "not the name of a colliding object of world '" +
                                         s->world.name + "' (" +
                                         Join({colliding.begin(), colliding.end()}) + ")");
      }
      MapReader m = materials->Map(name);
      sim::Material material;
      material.restitution = Required(m, "restitution", 0.0, 1.0, false);
      material.friction = Required(m, "friction", 0.0, 10.0, false);
      material.rolling_resistance = Optional(m, "rolling_resistance", 0.0, 0.0, 10.0, false);
      m.Finish();
      s->material_overrides[name] = material;
    }
    materials->Finish();
  }
  p.Finish();
}

// `lights_off: {names: [light_E1, ...]}` or `{count: N}` or `{share: S}` (drawn with the
// scenario's seed among the world's lights, the primitives that emit). Switches them off in
// s->world: no emission, the dull grey of an unlit lamp.
void ReadLightsOff(MapReader& root, Scenario* s) {
  std::optional<MapReader> section = root.OptionalMap("lights_off");
  if (!section) return;
  MapReader& l = *section;
  std::vector<std::string> lights;
  for (const scene::Primitive& p : s->world.primitives) {
    if (p.material.emission > 0.0f && std::find(lights.begin(), lights.end(), p.name) == lights.end()) {
      lights.push_back(p.name);
    }
  }
  const int kinds = static_cast<int>(l.Has("names")) + static_cast<int>(l.Has("count")) +
                    static_cast<int>(l.Has("share"));
  if (kinds != 1) throw root.Error("lights_off", "give exactly one of 'names', 'count' and 'share'");
  std::vector<std::string>& off = s->lights_off.names;
  if (l.Has("names")) {
    for (const std::string& name : l.StringList("names")) {
      if (std::find(lights.begin(), lights.end(), name) == lights.end()) {
        throw l.Error("names", "'" + name + "' is not a light of world '" + s->world_file +
                                   "' (its lights: " + Join(lights) + ")");
      }
      if (std::find(off.begin(), off.end(), name) == off.end()) off.push_back(name);
    }
  } else {
    int count = 0;
    if (l.Has("count")) {
      count = l.Integer("count");
      if (count < 0 || count > static_cast<int>(lights.size())) {
        throw l.Error("count", "must lie in [0, " + std::to_string(lights.size()) +
                                   "] (the world's lights), but it is " + std::to_string(count));
      }
    } else {
      const double share = Required(l, "share", 0.0, 1.0, false);
      count = static_cast<int>(std::lround(share * static_cast<double>(lights.size())));
    }
    // A seeded partial shuffle: the same seed, the same dark lamps.
    sim::Rng rng(sim::DeriveSeed(s->seed, sim::Stream::kLightsOff));
    std::vector<std::string> pool = lights;
    for (int k = 0; k < count; ++k) {
      const std::size_t left = pool.size() - static_cast<std::size_t>(k);
      const std::size_t pick = static_cast<std::size_t>(k) +
                               std::min(left - 1, static_cast<std::size_t>(rng.Uniform01() * static_cast<double>(left)));
      std::swap(pool[static_cast<std::size_t>(k)], pool[pick]);
      off.push_back(pool[static_cast<std::size_t>(k)]);
    }
  }
  l.Finish();
  for (scene::Primitive& p : s->world.primitives) {
    if (std::find(off.begin(), off.end(), p.name) == off.end()) continue;
    p.material.emission = 0.0f;
    p.material.colour = Eigen::Vector3f(0.30f, 0.30f, 0.30f);
  }
}

void ReadRender(MapReader& root, Scenario* s) {
  std::optional<MapReader> section = root.OptionalMap("render");
  if (!section) return;
  MapReader& r = *section;
  if (r.Has("supersampling")) {
    const int ss = r.Integer("supersampling");
    if (ss < 1 || ss > 4) {
      throw r.Error("supersampling", "must be 1, 2, 3 or 4, but it is " + std::to_string(ss));
    }
    s->render.supersampling = ss;
  }
  s->render.texels_per_pixel =
      Optional(r, "texels_per_pixel", s->render.texels_per_pixel, 0.25, 8.0, false);
  if (r.Has("face_size")) {
    const int fs = r.Integer("face_size");
    if (fs != 0 && (fs < 16 || fs > 4096)) {
      throw r.Error("face_size", "must be 0 (from texels_per_pixel) or in [16, 4096], but it is " +
                                     std::to_string(fs));
    }
    s->render.face_size = fs;
  }
  if (r.Has("face_bands")) {
    const int bands = r.Integer("face_bands");
    if (bands < 1 || bands > 8) {
      throw r.Error("face_bands", "must be in [1, 8] (1: whole cube faces), but it is " +
                                      std::to_string(bands));
    }
    s->render.face_bands = bands;
  }
  if (r.Has("motion_samples")) {
    const int k = r.Integer("motion_samples");
    if (k < 1 || k > 16) {
      throw r.Error("motion_samples", "must be in [1, 16] (time slices per exposure), but it is " +
                                          std::to_string(k));
    }
    s->render.motion_samples = k;
  }
  if (r.Has("rolling_bands")) {
    const int b = r.Integer("rolling_bands");
    if (b < 2 || b > 64) {
      throw r.Error("rolling_bands", "must be in [2, 64] (bands of rows of a rolling shutter), but it is " +
                                         std::to_string(b));
    }
    s->render.rolling_bands = b;
  }
  s->render.shadows = r.OptionalBool("shadows").value_or(s->render.shadows);
  s->render.daylight = r.OptionalBool("daylight").value_or(s->render.daylight);
  if (s->render.daylight && s->world.illumination.daylight_windows.empty()) {
    throw r.Error("daylight", "the world '" + s->world.name + "' has no illumination.daylight (its windows and the daylight's emission)");
  }
  s->render.reflections = r.OptionalBool("reflections").value_or(s->render.reflections);
  if (s->render.reflections && s->world.reflections.empty()) {
    throw r.Error("reflections", "the world '" + s->world.name + "' has no reflections: (the glass that mirrors its lamps)");
  }
  r.Finish();
}

// `placements: {every_s: T, poses: [...] | grid: {...} | random: {...}}` (docs/scenarios.md).
void ReadPlacements(MapReader& r, const Scenario& s, std::size_t robot_index, ScenarioRobot* robot) {
  MapReader p = r.Map("placements");
  robot->placement_period = Required(p, "every_s", 0.0, kMaxDuration, true);
  if (robot->placement_period < s.time_step) {
    throw p.Error("every_s", "must be at least the physics time step (" + Fmt(s.time_step) +
                                 " s), but it is " + Fmt(robot->placement_period));
  }
  const int kinds = static_cast<int>(p.Has("poses")) + static_cast<int>(p.Has("grid")) +
                    static_cast<int>(p.Has("random"));
  if (kinds != 1) {
    throw r.Error("placements", "give exactly one of 'poses', 'grid' and 'random'");
  }
  std::vector<sim::Pose2>& out = robot->placements;
  if (p.Has("poses")) {
    for (MapReader& q : p.MapList("poses")) {
      const std::vector<double> xy = q.NumberList("position", 2);
      const double yaw = q.OptionalNumber("yaw_deg").value_or(0.0);
      q.Finish();
      out.push_back(sim::Pose2{xy[0], xy[1], sim::WrapAngle(yaw * core::kDegToRad)});
    }
    if (out.empty()) throw p.Error("poses", "must list at least one pose");
  } else if (p.Has("grid")) {
    MapReader g = p.Map("grid");
    const std::vector<double> lo = g.NumberList("min", 2), hi = g.NumberList("max", 2);
    const double step = Required(g, "step", 0.0, 100.0, true);
    const std::vector<double> yaws = g.Has("yaw_deg") ? g.NumberList("yaw_deg", 1, 360) : std::vector<double>{0.0};
    g.Finish();
    if (!(lo[0] <= hi[0] && lo[1] <= hi[1])) throw p.Error("grid", "min must not exceed max");
    if (yaws.empty()) throw p.Error("grid", "yaw_deg must list at least one heading");
    // Counted in double and bounded before the conversion to int (a grid from -1e300 to 1e300
    // overflowed it: undefined behaviour).
    const double columns = std::floor((hi[0] - lo[0]) / step + 1e-9) + 1.0;
    const double rows = std::floor((hi[1] - lo[1]) / step + 1e-9) + 1.0;
    if (!(columns * rows * static_cast<double>(yaws.size()) <= 1e6)) {
      throw p.Error("grid", "more than 10^6 poses (" + Fmt(columns) + " x " + Fmt(rows) + " x " +
                                std::to_string(yaws.size()) + " headings)");
    }
    const int nx = static_cast<int>(columns), ny = static_cast<int>(rows);
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        for (double yaw : yaws) {
          out.push_back(sim::Pose2{lo[0] + i * step, lo[1] + j * step, sim::WrapAngle(yaw * core::kDegToRad)});
        }
      }
    }
  } else {
    MapReader q = p.Map("random");
    const int count = q.Integer("count");
    const std::vector<double> lo = q.NumberList("min", 2), hi = q.NumberList("max", 2);
    const std::optional<double> clearance = q.OptionalNumber("clearance");
    if (clearance && !(*clearance >= 0.0 && *clearance <= 10.0)) {
      throw q.Error("clearance", "must lie in [0, 10] m, but it is " + Fmt(*clearance));
    }
    q.Finish();
    if (count < 1 || count > 1000000) {
      throw p.Error("random", "count must lie in [1, 1000000], but it is " + std::to_string(count));
    }
    if (!(lo[0] <= hi[0] && lo[1] <= hi[1])) throw p.Error("random", "min must not exceed max");
    // With a clearance: poses whose body (its circumscribed circle) comes closer than that to
    // an obstacle of the world are drawn again.
    std::vector<sim::StaticCollider> obstacles;
    double reach = 0.0, height = 0.0;
    if (clearance) {
      obstacles = PhysicsWorld(s.world).colliders;
      const sim::RobotSpec spec = RobotSpecOf(robot->name, robot->body, sim::Pose2{}, s.ball.radius);
      reach = CircumscribedRadius(spec) + *clearance;
      height = spec.height;
    }
    const auto free = [&](double x, double y) {
      for (const sim::StaticCollider& c : obstacles) {
        if (ObstacleDistance(c, sim::Vec2(x, y), height) < reach) return false;
      }
      return true;
    };
    // Its own stream of the scenario seed: the same seed, the same poses.
    sim::Rng rng(sim::DeriveSeed(s.seed, sim::Stream::kPlacements, robot_index));
    const long long max_draws = 1000LL * count;
    long long draws = 0;
    while (static_cast<int>(out.size()) < count) {
      if (++draws > max_draws) {
        throw q.Error("clearance", "only " + std::to_string(out.size()) + " of " + std::to_string(count) +
                                       " poses in 1000 draws each keep " + Fmt(*clearance) +
                                       " m from the world's obstacles: widen the area or lower it");
      }
      const double x = lo[0] + (hi[0] - lo[0]) * rng.Uniform01();
      const double y = lo[1] + (hi[1] - lo[1]) * rng.Uniform01();
      const double yaw = sim::WrapAngle(2.0 * core::kPi * rng.Uniform01() - core::kPi);
      if (free(x, y)) out.push_back(sim::Pose2{x, y, yaw});
    }
  }
  p.Finish();
  const double needed = static_cast<double>(out.size() - 1) * robot->placement_period;
  if (needed >= s.duration) {
    throw r.Error("placements", std::to_string(out.size()) + " poses every " +
                                    Fmt(robot->placement_period) + " s need a duration above " +
                                    Fmt(needed) + " s, but it is " + Fmt(s.duration));
  }
}

double InscribedRadius(const sim::Footprint& f);  // below

// Issue 19: a body's start on the world's floor and not inside one of its obstacles (walls,
// goals, pillars: a footprint's inscribed circle overlapping one); a robot with placements: each
// placement on the floor. The rules name the body, and the key's line.
void CheckPlaces(MapReader& r, const std::string& name, const sim::RobotSpec& spec,
                 const std::vector<sim::Pose2>& placements, const Ground& ground) {
  if (placements.empty()) {
    const sim::Vec2 p = spec.initial_world_T_robot.translation();
    const std::string key = r.path() + ".start.position";
    if (const std::string problem = ground.Problem(p, "the start of '" + name + "'"); !problem.empty()) {
      throw r.ErrorAtPath(key, problem);
    }
    if (const std::string obstacle = ground.ObstacleAt(p, InscribedRadius(spec.footprint), spec.height);
        !obstacle.empty()) {
      throw r.ErrorAtPath(key, "'" + name + "' stands inside the world object '" + obstacle + "' at its start (" +
                                   Fmt(p.x()) + ", " + Fmt(p.y()) + "): its footprint overlaps it");
    }
    return;
  }
  for (std::size_t i = 0; i < placements.size(); ++i) {
    const std::string problem =
        ground.Problem(placements[i].translation(), "placement " + std::to_string(i) + " of '" + name + "'");
    if (!problem.empty()) throw r.Error("placements", problem);
  }
}

ScenarioRobot ReadRobot(MapReader& r, const Scenario& s, const fs::path& folder,
                        const Registry& registry, std::size_t index) {
  ScenarioRobot robot;
  robot.name = ReadName(r);
  robot.body = scene::ReadRobotBodyParams(r, nullptr);
  if (r.Has("placements")) {
    if (r.Has("start")) {
      throw r.Error("start", "a robot with placements starts at its first placement: drop 'start'");
    }
    ReadPlacements(r, s, index, &robot);
  }
  const sim::Pose2 start = robot.placements.empty() ? ReadStart(r) : robot.placements.front();
  robot.spec = RobotSpecOf(robot.name, robot.body, start, s.ball.radius);
  CheckPlaces(r, robot.name, robot.spec, robot.placements, Ground(s.world));
  ReadOdometry(r, &robot.spec.odometry);
  ReadLimits(r, &robot.spec.limits);
  ReadMountSwing(r, &robot.spec.mount_swing);
  // The physics model must accept what was read (the rules above should imply it); its keys are
  // this entry's.
  if (const std::optional<core::ParamError> error = robot.spec.Validate()) {
    throw r.Error(error->key, error->rule);
  }
  robot.control_rate_hz = Optional(r, "control_rate_hz", robot.control_rate_hz, 0.0,
                                   1.0 / s.time_step, true);
  robot.processing_time = Optional(r, "processing_time", 0.0, 0.0, 10.0, false);
  if (r.Has("cameras")) {
    for (MapReader& c : r.MapList("cameras")) {
      CameraMount mount = ReadCameraMount(c, folder, s.time_step, s.seed, index, robot.cameras.size(), s.belief);
      for (const CameraMount& other : robot.cameras) {
        if (other.name == mount.name) {
          throw c.Error("name", "camera '" + mount.name + "' is used twice on robot '" +
                                    robot.name + "'");
        }
      }
      robot.cameras.push_back(std::move(mount));
    }
  }
  if (std::optional<MapReader> d = r.OptionalMap("defends")) {
    Defence defence;
    defence.goal = FindGoal(*d, "goal", s.world);
    defence.score_as = d->String("score_as");
    if (!IsMetricPrefix(defence.score_as)) {
      throw d->Error("score_as", "must be a dotted name of letters, digits, '_' and '-' (stuttgart.keeper.tracker), but it is '" +
                                     defence.score_as + "'");
    }
    d->Finish();
    robot.defends = defence;
  }
  if (std::optional<MapReader> k = r.OptionalMap("kicker")) {
    Kicker kicker;
    kicker.speed = Optional(*k, "speed", kicker.speed, 0.0, 20.0, true);
    kicker.elevation = Optional(*k, "elevation_deg", 0.0, 0.0, 60.0, false) * core::kDegToRad;
    kicker.reach = Optional(*k, "reach", kicker.reach, 0.0, 1.0, true);
    kicker.recharge_s = Optional(*k, "recharge_s", kicker.recharge_s, 0.0, 60.0, true);
    k->Finish();
    robot.kicker = kicker;
  }
  robot.perception = ReadStage<Perception>(r, "perception", "none", &Registry::FindPerception,
                                           &Registry::PerceptionNames, registry, s,
                                           &robot.perception_metrics, nullptr);
  robot.localization = ReadStage<Estimator>(r, "localization", "odometry", &Registry::FindEstimator,
                                            &Registry::EstimatorNames, registry, s,
                                            &robot.localization_metrics, nullptr);
  robot.controller = ReadStage<Controller>(r, "controller", "", &Registry::FindController,
                                           &Registry::ControllerNames, registry, s,
                                           &robot.controller_metrics, &robot.controller_has_course);
  r.Finish();
  return robot;
}

Occluder ReadOccluder(MapReader& r, const Scenario& s, const std::set<std::string>& robots) {
  Occluder o;
  o.name = ReadName(r);
  o.body = scene::ReadRobotBodyParams(r, nullptr);
  const sim::Pose2 start = ReadStart(r);
  o.spec = RobotSpecOf(o.name, o.body, start, s.ball.radius);
  const Ground ground(s.world);
  CheckPlaces(r, o.name, o.spec, {}, ground);
  ReadLimits(r, &o.spec.limits);
  o.motion = ReadMotion(r, robots, ground);
  r.Finish();
  return o;
}

// Checks that a robot's name is new and not a world object's.
void CheckRobotName(MapReader& r, const std::string& name, const std::set<std::string>& taken,
                    const std::set<std::string>& objects) {
  if (name == "ball") throw r.Error("name", "'ball' is the ball's name; pick another");
  if (taken.count(name)) {
    throw r.Error("name", "'" + name + "' is used twice: every robot needs its own name");
  }
  if (objects.count(name)) {
    throw r.Error("name", "'" + name + "' is already the name of a world object");
  }
}

// The radius of the largest circle inside a footprint (m).
double InscribedRadius(const sim::Footprint& f) {
  if (const auto* c = std::get_if<sim::CircleFootprint>(&f)) return c->radius;
  const auto& r = std::get<sim::RectangleFootprint>(f);
  return 0.5 * std::min(r.length, r.width);
}

struct Placed {
  std::string name;
  sim::Vec2 position;
  double radius;
};

// Robots that certainly overlap at the start (their inscribed circles do) are an error: the
// physics would push them apart at t = 0.
void CheckNoOverlap(MapReader& r, const std::string& name, const sim::RobotSpec& spec,
                    std::vector<Placed>* placed) {
  const Placed p{name, spec.initial_world_T_robot.translation(), InscribedRadius(spec.footprint)};
  for (const Placed& other : *placed) {
    const double d = (other.position - p.position).norm();
    if (d < other.radius + p.radius) {
      throw r.Error("start", "'" + name + "' overlaps '" + other.name + "' at the start (" + Fmt(d) +
                                 " m apart, at least " + Fmt(other.radius + p.radius) + " m needed)");
    }
  }
  placed->push_back(p);
}

// `events: [{t: T, robot: NAME, camera: NAME, rotate_deg: [r, p, y]}, ...]`.
void ReadEvents(MapReader& root, Scenario* s) {
  if (!root.Has("events")) return;
  for (MapReader& e : root.MapList("events")) {
    MountEvent event;
    event.t = e.Number("t");
    if (!(event.t >= 0.0 && event.t < s->duration)) {
      throw e.Error("t", "must lie in [0, duration) = [0, " + Fmt(s->duration) + "), but it is " + Fmt(event.t));
    }
    event.robot = FindRobot(e, "robot", *s);
    event.camera = FindCamera(e, "camera", s->robots[event.robot]);
    const std::vector<double> rpy = e.NumberList("rotate_deg", 3);
    for (const double a : rpy) Check(e, "rotate_deg", a, -180.0, 180.0, false);
    event.rotate_deg = Eigen::Vector3d(rpy[0], rpy[1], rpy[2]);
    e.Finish();
    s->events.push_back(event);
  }
  std::stable_sort(s->events.begin(), s->events.end(),
                   [](const MountEvent& a, const MountEvent& b) { return a.t < b.t; });
}

// The scored estimates of a kind that `robot`'s stages declare: the prefixes of their declared
// metric names that end in `suffix` (ScoredMetricNames: ".position_error_3d_m.mean" for 3D
// ball estimates, ".detections" for objects estimates).
std::vector<std::string> EstimatesOf(const ScenarioRobot& robot, const std::string& suffix) {
  std::vector<std::string> out;
  for (const auto* list : {&robot.perception_metrics, &robot.localization_metrics, &robot.controller_metrics}) {
    for (const std::string& m : *list) {
      if (m.size() <= suffix.size() || m.compare(m.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
      out.push_back(m.substr(0, m.size() - suffix.size()));
    }
  }
  return out;
}

// `grid_metrics: [{name: N, estimate: E, robot: R, camera: C, L: [from, to, step], Z: [...]}]`
// (scenario.h: GridMetric). The estimate must be one of R's stages' 3D ball estimates (their
// registry entries declare ScoredMetricNames(E, kBall3d)).
void ReadGridMetrics(MapReader& root, Scenario* s) {
  if (!root.Has("grid_metrics")) return;
  std::set<std::string> names;
  for (MapReader& g : root.MapList("grid_metrics")) {
    GridMetric grid;
    grid.name = g.String("name");
    if (!IsMetricPrefix(grid.name)) {
      throw g.Error("name", "must be a dotted name of letters, digits, '_' and '-' (vstereo.grid), but it is '" + grid.name + "'");
    }
    if (!names.insert(grid.name).second) throw g.Error("name", "'" + grid.name + "' is used by another grid metric");
    grid.robot = FindRobot(g, "robot", *s);
    const ScenarioRobot& robot = s->robots[grid.robot];
    grid.camera = FindCamera(g, "camera", robot);
    grid.estimate = g.String("estimate");
    const std::vector<std::string> known = EstimatesOf(robot, ".position_error_3d_m.mean");
    if (std::find(known.begin(), known.end(), grid.estimate) == known.end()) {
      throw g.Error("estimate", "robot '" + robot.name + "' reports no 3D ball estimate '" + grid.estimate +
                                    "' (its stages' 3D ball estimates: " + Join(known) + ")");
    }
    grid.l = ReadGridAxis(g, "L", 0.0);
    grid.z = ReadGridAxis(g, "Z", std::nullopt);
    if (static_cast<double>(grid.l.Count()) * grid.z.Count() > 10000.0) throw g.Error("Z", "more than 10^4 cells");
    g.Finish();
    s->grid_metrics.push_back(std::move(grid));
  }
}

// `approach_metrics: [{name: N, robot: R, goal: [x, y]}]` (scenario.h: ApproachMetric); the
// scenario must have a ball.
void ReadApproachMetrics(MapReader& root, Scenario* s) {
  if (!root.Has("approach_metrics")) return;
  std::set<std::string> names;
  for (MapReader& a : root.MapList("approach_metrics")) {
    ApproachMetric approach;
    approach.name = a.String("name");
    if (!IsMetricPrefix(approach.name)) {
      throw a.Error("name", "must be a dotted name of letters, digits, '_' and '-' (vstereo.drive), but it is '" +
                                approach.name + "'");
    }
    if (!names.insert(approach.name).second) {
      throw a.Error("name", "'" + approach.name + "' is used by another approach metric");
    }
    if (!s->ball.present) throw a.Error("name", "needs a ball (the obstacle whose approach it measures): add `ball:`");
    approach.robot = FindRobot(a, "robot", *s);
    const std::vector<double> goal = a.NumberList("goal", 2);
    approach.goal = Eigen::Vector2d(goal[0], goal[1]);
    const ScenarioRobot& robot = s->robots[approach.robot];
    approach.reach = CircumscribedRadius(RobotSpecOf(robot.name, robot.body, sim::Pose2{}, s->ball.radius));
    a.Finish();
    s->approach_metrics.push_back(std::move(approach));
  }
}

// `object_metrics: [{name: N, estimate: E, robot: R, objects: [O...], gate: G, range: [a, b]}]`
// (scenario.h: ObjectMetric). E must be one of R's stages' objects estimates (their registry
// entries declare ScoredMetricNames(E, kObjects)); each O is "ball", another robot, an
// occluder or a world primitive (a prop) by name, once.
void ReadObjectMetrics(MapReader& root, Scenario* s) {
  if (!root.Has("object_metrics")) return;
  std::set<std::string> names;
  for (MapReader& o : root.MapList("object_metrics")) {
    ObjectMetric metric;
    metric.name = o.String("name");
    if (!IsMetricPrefix(metric.name)) {
      throw o.Error("name", "must be a dotted name of letters, digits, '_' and '-' (vstereo.objects), but it is '" +
                                metric.name + "'");
    }
    if (!names.insert(metric.name).second) throw o.Error("name", "'" + metric.name + "' is used by another object metric");
    metric.robot = FindRobot(o, "robot", *s);
    const ScenarioRobot& robot = s->robots[metric.robot];
    metric.estimate = o.String("estimate");
    const std::vector<std::string> known = EstimatesOf(robot, ".detections");
    if (std::find(known.begin(), known.end(), metric.estimate) == known.end()) {
      throw o.Error("estimate", "robot '" + robot.name + "' reports no objects estimate '" + metric.estimate +
                                    "' (its stages' objects estimates: " + Join(known) + ")");
    }
    std::set<std::string> scored;
    for (const std::string& object : o.StringList("objects")) {
      bool exists = object == "ball" ? s->ball.present : false;
      for (const ScenarioRobot& r : s->robots) exists = exists || (r.name == object && r.name != robot.name);
      for (const Occluder& c : s->occluders) exists = exists || c.name == object;
      for (const scene::Primitive& p : s->world.primitives) exists = exists || p.name == object;
      if (!exists) {
        throw o.Error("objects", "'" + object + "' is not the ball, another robot, an occluder or a prop of this scenario");
      }
      if (!IsMetricPrefix(object)) throw o.Error("objects", "'" + object + "' cannot be part of a metric name");
      if (!scored.insert(object).second) throw o.Error("objects", "'" + object + "' is named twice");
      metric.objects.push_back(object);
    }
    if (metric.objects.empty()) throw o.Error("objects", "must name at least one object");
    if (o.Has("gate")) metric.gate = Required(o, "gate", 0.0, 10.0, true);
    if (o.Has("range")) {
      const std::vector<double> range = o.NumberList("range", 2);
      if (!(range[0] >= 0.0 && range[1] > range[0] && range[1] <= 100.0)) {
        throw o.Error("range", "must be [min, max] with 0 <= min < max <= 100 (m)");
      }
      metric.min_range = range[0];
      metric.max_range = range[1];
    }
    o.Finish();
    s->object_metrics.push_back(std::move(metric));
  }
}

// A robot's `defends:` needs shots at its goal, and a name of its own for its metrics.
void CheckDefences(MapReader& root, const Scenario& s) {
  std::set<std::string> prefixes;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const std::optional<Defence>& d = s.robots[i].defends;
    if (!d) continue;
    const std::string at = "robots[" + std::to_string(i) + "].defends";
    if (!s.ball.shots) throw root.ErrorAtPath(at, "needs shots at its goal (ball: {shots: ...})");
    if (s.ball.shots->goal != d->goal) {
      throw root.ErrorAtPath(at + ".goal", "the shots go at '" + s.world.landmarks.goals[s.ball.shots->goal].name +
                                               "', not at '" + s.world.landmarks.goals[d->goal].name + "'");
    }
    if (!prefixes.insert(d->score_as).second) {
      throw root.ErrorAtPath(at + ".score_as", "'" + d->score_as + "' is used by another robot");
    }
  }
}

Scenario Load(MapReader& root, const ScenarioOverrides& overrides, const Registry& registry,
              WorldCache* worlds = nullptr) {
  Scenario s;
  s.file = root.file();
  const fs::path folder = fs::path(s.file).parent_path();
  s.name = root.Has("name") ? ReadName(root) : fs::path(s.file).stem().string();
  s.description = root.OptionalString("description").value_or("");

  const std::string world_name = root.String("world");
  const std::optional<std::string> world_file = scene::FindWorldFile(world_name, folder.string());
  if (!world_file) {
    throw root.Error("world", "unknown world '" + world_name + "': not a world name (" +
                                  Join(scene::WorldNames()) + ") nor an existing world file");
  }
  s.world_file = *world_file;
  if (worlds == nullptr) {
    s.world = scene::LoadWorldFile(*world_file);
  } else {
    auto cached = worlds->find(*world_file);
    if (cached == worlds->end()) cached = worlds->emplace(*world_file, scene::LoadWorldFile(*world_file)).first;
    s.world = cached->second;
  }
  scene::ReadProps(root, "props", &s.world);

  s.duration = Required(root, "duration", 0.0, kMaxDuration, true);
  if (root.Has("seed")) {
    const int seed = root.Integer("seed");
    if (seed < 0) throw root.Error("seed", "must be >= 0, but it is " + std::to_string(seed));
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (overrides.seed) s.seed = *overrides.seed;  // before the draws below (lights, placements)
  ReadPhysics(root, &s);
  if (s.duration < s.time_step) {
    throw root.Error("duration", "must be at least one physics time step (" + Fmt(s.time_step) + " s), but it is " +
                                     Fmt(s.duration));
  }
  ReadRender(root, &s);
  if (std::optional<MapReader> m = root.OptionalMap("match")) {
    Match match;
    match.restart_s = Optional(*m, "restart_s", match.restart_s, 0.0, 60.0, false);
    if (m->Has("restart_at")) {
      const std::vector<double> at = m->NumberList("restart_at", 2);
      for (const double v : at) {
        if (!(std::abs(v) <= 100.0)) throw m->Error("restart_at", "every coordinate must lie in [-100, 100] m");
      }
      match.restart_at = Eigen::Vector2d(at[0], at[1]);
    }
    if (m->Has("field")) {
      const std::vector<double> field = m->NumberList("field", 2);
      for (const double v : field) {
        if (!(v > 0.0 && v <= 200.0)) throw m->Error("field", "length and width must lie in (0, 200] m");
      }
      match.field = Eigen::Vector2d(field[0], field[1]);
    }
    m->Finish();
    s.match = match;
  }
  ReadLightsOff(root, &s);
  if (const std::optional<std::string> belief = root.OptionalString("belief")) {
    if (*belief == "exact") {
      s.belief = Belief::kExact;
    } else if (*belief != "calibrated") {
      throw root.Error("belief", "must be calibrated or exact, but it is '" + *belief + "'");
    }
  }
  ReadSurvey(root, &s);
  ReadReference(root, &s);
  if (s.belief == Belief::kExact) s.software_world = s.world;  // the survey drawn, not handed over

  std::set<std::string> objects;
  for (const scene::Primitive& p : s.world.primitives) objects.insert(p.name);
  // The ball's radius first: the robots' kickers depend on it.
  for (const scene::Body& b : s.world.bodies) {
    if (b.name == "ball" && !b.parts.empty()) s.ball.radius = b.parts.front().size.x();
  }
  ReadBallRadius(root, &s);
  std::set<std::string> names;
  std::vector<Placed> placed;
  if (root.Has("robots")) {
    for (MapReader& r : root.MapList("robots")) {
      ScenarioRobot robot = ReadRobot(r, s, folder, registry, s.robots.size());
      CheckRobotName(r, robot.name, names, objects);
      CheckNoOverlap(r, robot.name, robot.spec, &placed);
      names.insert(robot.name);
      s.robots.push_back(std::move(robot));
    }
  }
  if (root.Has("occluders")) {
    for (MapReader& r : root.MapList("occluders")) {
      Occluder o = ReadOccluder(r, s, names);
      CheckRobotName(r, o.name, names, objects);
      CheckNoOverlap(r, o.name, o.spec, &placed);
      names.insert(o.name);
      s.occluders.push_back(std::move(o));
    }
  }
  s.physics_world = PhysicsWorld(s.world, s.material_overrides);
  ReadBall(root, &s, names);
  CheckDefences(root, s);
  ReadEvents(root, &s);
  ReadGridMetrics(root, &s);
  ReadApproachMetrics(root, &s);
  ReadObjectMetrics(root, &s);

  if (root.Has("metrics")) {
    const std::vector<std::string> groups = root.StringList("metrics");
    for (const std::string& g : groups) {
      if (std::find(MetricGroups().begin(), MetricGroups().end(), g) == MetricGroups().end()) {
        throw root.Error("metrics", "unknown metric group '" + g + "' (groups: " +
                                        Join(MetricGroups()) + ")");
      }
      if (std::find(s.metric_groups.begin(), s.metric_groups.end(), g) == s.metric_groups.end()) {
        s.metric_groups.push_back(g);
      }
    }
  } else {
    s.metric_groups = MetricGroups();
  }

  if (std::optional<MapReader> frames = root.OptionalMap("frames")) {
    s.frames.every = frames->Integer("every");
    if (s.frames.every < 1) {
      throw frames->Error("every", "must be >= 1 (every N-th frame), but it is " +
                                       std::to_string(s.frames.every));
    }
    s.frames.ids = frames->OptionalBool("ids").value_or(false);
    frames->Finish();
  }

  if (std::optional<MapReader> expect = root.OptionalMap("expect")) {
    const std::vector<std::string> known = MetricNames(s);
    for (const std::string& metric : expect->Keys()) {
      if (!std::binary_search(known.begin(), known.end(), metric)) {
        throw expect->Error(metric, "unknown metric: this scenario produces " + Join(known));
      }
      MapReader t = expect->Map(metric);
      Threshold threshold;
      threshold.metric = metric;
      threshold.min = t.OptionalNumber("min");
      threshold.max = t.OptionalNumber("max");
      t.Finish();
      if (!threshold.min && !threshold.max) {
        throw expect->Error(metric, "give min, max or both");
      }
      if (threshold.min && threshold.max && *threshold.min > *threshold.max) {
        throw expect->Error(metric, "min (" + Fmt(*threshold.min) + ") is above max (" +
                                        Fmt(*threshold.max) + ")");
      }
      s.expect.push_back(threshold);
    }
    expect->Finish();
  }
  root.Finish();
  return s;
}

}  // namespace

std::vector<std::string> ApproachMetricNames(const ApproachMetric& approach) {
  return {approach.name + ".final_error_m", approach.name + ".min_centre_distance_m",
          approach.name + ".min_clearance_m"};
}

std::vector<std::string> ObjectMetricNames(const ObjectMetric& metric) {
  std::vector<std::string> out;
  for (const std::string& o : metric.objects) {
    for (const char* q : {"expected", "detected", "hidden", "detection_rate", "position_error_m.mean"}) {
      out.push_back(metric.name + "." + o + "." + q);
    }
  }
  for (const char* q : {"frames", "estimates", "expected", "detected", "missed", "hidden", "false", "detection_rate",
                        "false_per_frame", "position_error_m.mean", "position_error_m.p95", "position_error_m.max"}) {
    out.push_back(metric.name + "." + q);
  }
  return out;
}


const std::vector<std::string>& MetricGroups() {
  static const std::vector<std::string> groups = {"localization", "control", "odometry", "ball",
                                                  "timing"};
  return groups;
}

std::vector<std::string> MetricNames(const Scenario& s) {
  std::vector<std::string> names;
  metrics::Conditions run;
  run.ball = s.ball.present;
  for (const ScenarioRobot& r : s.robots) run.camera = run.camera || !r.cameras.empty();
  for (const auto& entry : metrics::RunTable()) {
    if (metrics::Written(entry, s.metric_groups, run)) names.push_back(entry.name);
  }
  const auto add_robot_metrics = [&](const std::string& prefix, bool course) {
    metrics::Conditions c;
    c.course = course;
    for (const auto& entry : metrics::RobotTable()) {
      if (metrics::Written(entry, s.metric_groups, c)) names.push_back(prefix + entry.name);
    }
  };
  bool any_course = false;
  for (const ScenarioRobot& r : s.robots) any_course = any_course || r.controller_has_course;
  if (!s.robots.empty()) add_robot_metrics("", any_course);
  if (s.robots.size() > 1) {
    for (const ScenarioRobot& r : s.robots) add_robot_metrics("robot." + r.name + ".", r.controller_has_course);
  }
  for (const ScenarioRobot& r : s.robots) {
    for (const auto* list : {&r.perception_metrics, &r.localization_metrics, &r.controller_metrics}) {
      for (const std::string& m : *list) {
        names.push_back(m);
        if (s.robots.size() > 1) names.push_back("robot." + r.name + "." + m);  // each robot's own
      }
    }
    if (r.defends) {
      for (const char* q : kDefenceMetrics) names.push_back(r.defends->score_as + "." + q);
    }
  }
  if (s.match) {
    for (const char* m : kMatchMetrics) names.push_back(m);
    for (const scene::GoalLandmark& g : s.world.landmarks.goals) names.push_back("match.goals." + g.name);
  }
  for (const GridMetric& g : s.grid_metrics) {
    for (const std::string& m : GridMetricNames(g)) names.push_back(m);
  }
  for (const ApproachMetric& a : s.approach_metrics) {
    for (const std::string& m : ApproachMetricNames(a)) names.push_back(m);
  }
  for (const ObjectMetric& o : s.object_metrics) {
    for (const std::string& m : ObjectMetricNames(o)) names.push_back(m);
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

Scenario LoadScenarioFile(const std::string& path, const Registry& registry) {
  return LoadScenarioFile(path, ScenarioOverrides{}, registry);
}

Scenario LoadScenarioFile(const std::string& path, const ScenarioOverrides& overrides,
                          const Registry& registry) {
  MapReader root = MapReader::FromFile(path);
  return Load(root, overrides, registry);
}

Scenario LoadScenarioFile(const std::string& path, const ScenarioOverrides& overrides,
                          WorldCache* worlds, const Registry& registry) {
  MapReader root = MapReader::FromFile(path);
  return Load(root, overrides, registry, worlds);
}

Scenario LoadScenarioString(const std::string& text, const std::string& file,
                            const Registry& registry) {
  return LoadScenarioString(text, file, ScenarioOverrides{}, registry);
}

Scenario LoadScenarioString(const std::string& text, const std::string& file,
                            const ScenarioOverrides& overrides, const Registry& registry) {
  MapReader root = MapReader::FromString(text, file);
  return Load(root, overrides, registry);
}

Scenario LoadScenarioString(const std::string& text, const std::string& file,
                            const ScenarioOverrides& overrides, WorldCache* worlds,
                            const Registry& registry) {
  MapReader root = MapReader::FromString(text, file);
  return Load(root, overrides, registry, worlds);
}

void SetDuration(Scenario* scenario, double duration, const std::string& what) {
  if (!(std::isfinite(duration) && duration > 0.0 && duration <= kMaxDuration)) {
    throw config::InputError(what, 0, "duration",
                             "must lie in (0, " + Fmt(kMaxDuration) + "] s, but it is " +
                                 Fmt(duration));
  }
  if (duration < scenario->time_step) {
    throw config::InputError(what, 0, "duration",
                             "must be at least one physics time step (" + Fmt(scenario->time_step) +
                                 " s), but it is " + Fmt(duration));
  }
  scenario->duration = duration;
}

std::string ScenariosFolder() { return (fs::path(scene::DataRoot()) / "scenarios").string(); }

std::optional<std::string> FindScenarioFile(const std::string& name_or_path) {
  if (name_or_path.empty()) return std::nullopt;
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       fs::path(name_or_path).extension() == ".yaml";
  const fs::path p = is_path ? fs::path(name_or_path)
                             : fs::path(ScenariosFolder()) / (name_or_path + ".yaml");
  if (IsFile(p)) return p.string();
  return std::nullopt;
}

std::vector<ScenarioListing> ListScenarios() {
  std::vector<ScenarioListing> list;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(ScenariosFolder(), ec)) {
    if (entry.path().extension() != ".yaml") continue;
    ScenarioListing item;
    item.name = entry.path().stem().string();
    item.file = entry.path().string();
    try {
      item.description =
          config::PeekTopLevelScalar(item.file, "description").value_or("(no description)");
    } catch (const std::exception& e) {
      item.description = std::string("(unreadable: ") + e.what() + ")";
    }
    list.push_back(item);
  }
  std::sort(list.begin(), list.end(),
            [](const ScenarioListing& a, const ScenarioListing& b) { return a.name < b.name; });
  return list;
}

std::string RequireScenarioFile(const std::string& name_or_path) {
  if (std::optional<std::string> file = FindScenarioFile(name_or_path)) return *file;
  std::string known;
  for (const ScenarioListing& s : ListScenarios()) known += (known.empty() ? "" : ", ") + s.name;
  throw config::InputError(name_or_path, 0, "",
                   "no such scenario: not a file, nor a name in " + ScenariosFolder() + " (" +
                       (known.empty() ? "none" : known) + ")");
}

}  // namespace omnisim::runner
