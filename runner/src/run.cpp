// RunScenario as MuJoCo keeps a run: a description fixed once built (RunDescription: the step
// counts, the rendered scene) apart from the state the phases change (ScenarioRun: the
// simulation, the stages, the scores so far), each phase of run.h's step a named method.
// metric_table.h lists the runner's metrics, which MetricNames reads too.
#include "omnisim/runner/run.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <iterator>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "grid_scores.h"
#include "object_scores.h"
#include "metric_table.h"
#include "omnisim/core/math.h"
#include "omnisim/render/renderer.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/world_physics.h"
#include "omnisim/scene/pose.h"
#include "omnisim/scene/robot.h"
#include "omnisim/scene/scene.h"
#include "omnisim/scene/world_effects.h"
#include "omnisim/sim/random.h"

namespace omnisim::runner {

const std::vector<std::string> kEstimateQuantities = {"x", "y", "yaw", "ball_x", "ball_y", "ball_z"};

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kRobotFrame = std::size(kRobotFrameQuantities);

constexpr double kBallParkDepth = 100.0;  // m below the floor, where a scenario without a ball keeps it

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::int64_t StepOf(double t, double dt) { return static_cast<std::int64_t>(std::llround(t / dt)); }

// ---------------------------------------------------------------------------------------------
// Frame sources: where camera images come from.

struct GroundTruthImages {
  cv::Mat ids;       // CV_16UC1, for the scorer and frames/ only
  cv::Mat distance;  // CV_32FC1
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Renders scene camera `camera` with the bodies where `poses_at` says (render::Renderer's
  // shutter); fills `truth` when not null.
  virtual cv::Mat Render(std::size_t camera, const render::Renderer::BodyPosesAt& poses_at,
                         std::uint64_t frame, GroundTruthImages* truth) = 0;
  // The id legend of the id images (render::IdLegend::ToJson); "" without a renderer.
  virtual std::string LegendJson() const { return ""; }
  // Renders scene camera `camera` at body_T_sensor from now on (a knocked mount).
  virtual void SetCameraMount(std::size_t /*camera*/, const Eigen::Isometry3d& /*body_T_sensor*/) {}
};

class RendererFrameSource : public FrameSource {
 public:
  RendererFrameSource(const scene::Scene& scene, const render::RenderOptions& options)
      : renderer_(scene, options) {}
  std::string LegendJson() const override { return renderer_.legend().ToJson(); }
  void SetCameraMount(std::size_t camera, const Eigen::Isometry3d& body_T_sensor) override {
    renderer_.SetCameraMount(camera, body_T_sensor);
  }
  cv::Mat Render(std::size_t camera, const render::Renderer::BodyPosesAt& poses_at,
                 std::uint64_t frame, GroundTruthImages* truth) override {
    render::OutputSelection selection;
    selection.colour = true;
    selection.ids = truth != nullptr;
    selection.distance = truth != nullptr;
    renderer_.RenderExposure(camera, poses_at, &outputs_, selection, frame);
    if (truth) {
      truth->ids = outputs_.ids.clone();
      truth->distance = outputs_.distance.clone();
    }
    return outputs_.colour.clone();
  }
  // Each frame is rendered on its own, not a tick's frames as one render::Renderer::RenderBatch:
  // measured in msl_match on the quiet machine, the batch was 17 % slower a frame, its second
  // lane 7 % of that (docs/benchmarks.md, "The match").

 private:
  render::Renderer renderer_;
  render::RenderOutputs outputs_;
};

class BlankFrameSource : public FrameSource {
 public:
  cv::Mat Render(std::size_t, const render::Renderer::BodyPosesAt&, std::uint64_t,
                 GroundTruthImages*) override {
    return {};
  }
};

// ---------------------------------------------------------------------------------------------
// Occluders: scenery that drives on its true pose.

class OccluderDriver {
 public:
  // `followed`: the index of the robot a kFollow occluder follows.
  OccluderDriver(const Occluder& o, std::uint64_t seed, std::size_t followed = 0)
      : motion_(o.motion), drive_(o.spec.drive), rng_(seed), followed_(followed) {
    if (motion_.type == OccluderMotion::Type::kRandomWalk) target_ = RandomTarget();
  }

  sim::Twist2 Command(const sim::Pose2& pose, const sim::SimState& state) {
    if (motion_.type == OccluderMotion::Type::kStatic || stopped_) return {};
    sim::Vec2 goal;
    if (motion_.type == OccluderMotion::Type::kPath) {
      goal = motion_.waypoints[index_];
    } else if (motion_.type == OccluderMotion::Type::kFollow) {
      goal = state.robots[followed_].world_T_robot * motion_.offset;
    } else {
      goal = target_;
    }
    sim::Vec2 to_go = goal - pose.translation();
    if (motion_.type != OccluderMotion::Type::kFollow && to_go.norm() < kReached) {
      if (motion_.type == OccluderMotion::Type::kPath) {
        if (index_ + 1 < motion_.waypoints.size()) {
          ++index_;
        } else if (motion_.loop) {
          index_ = 0;
        } else {
          stopped_ = true;
          return {};
        }
        goal = motion_.waypoints[index_];
      } else {
        target_ = RandomTarget();
        goal = target_;
      }
      to_go = goal - pose.translation();
    }
    const double d = to_go.norm();
    const double v = std::min(motion_.speed, 2.0 * d);
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    sim::Twist2 cmd;
    if (drive_ == sim::DriveKind::kDifferential) {
      const double err = sim::WrapAngle(std::atan2(to_go.y(), to_go.x()) - pose.yaw);
      cmd.vx = v * std::max(0.0, std::cos(err));
      cmd.omega = std::max(-1.5, std::min(1.5, 3.0 * err));
      return cmd;
    }
    const sim::Vec2 w = d > 1e-12 ? sim::Vec2(to_go * (v / d)) : sim::Vec2::Zero();
    cmd.vx = c * w.x() + s * w.y();
    cmd.vy = -s * w.x() + c * w.y();
    return cmd;
  }

 private:
  static constexpr double kReached = 0.15;  // m

  sim::Vec2 RandomTarget() {
    const double u = rng_.Uniform01(), v = rng_.Uniform01();
    return {motion_.area_min.x() + u * (motion_.area_max.x() - motion_.area_min.x()),
            motion_.area_min.y() + v * (motion_.area_max.y() - motion_.area_min.y())};
  }

  OccluderMotion motion_;
  sim::DriveKind drive_;
  sim::Rng rng_;
  std::size_t followed_ = 0;
  std::size_t index_ = 0;
  sim::Vec2 target_ = sim::Vec2::Zero();
  bool stopped_ = false;
};

// ---------------------------------------------------------------------------------------------

double DistanceToPolyline(const sim::Vec2& p, const std::vector<sim::Vec2>& line) {
  if (line.empty()) return 0.0;
  double best = (p - line.front()).norm();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const sim::Vec2 a = line[i - 1], ab = line[i] - line[i - 1];
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::max(0.0, std::min(1.0, (p - a).dot(ab) / len2)) : 0.0;
    best = std::min(best, (p - (a + u * ab)).norm());
  }
  return best;
}

Eigen::Isometry3d RenderPose(const sim::RobotState& r) {
  // The camera-mount swing tilts the whole (rigid) robot about its base: roll about robot x,
  // then pitch about robot y (R = Ry(pitch) Rx(roll), as in docs/scenes.md).
  Eigen::Isometry3d pose = r.world_T_robot.ToIsometry3();
  pose.rotate(Eigen::AngleAxisd(r.mount_pitch, Eigen::Vector3d::UnitY()));
  pose.rotate(Eigen::AngleAxisd(r.mount_roll, Eigen::Vector3d::UnitX()));
  return pose;
}

// ---------------------------------------------------------------------------------------------
// Shots at a goal (scenario.h: ShotSchedule).

// Whether the ball's centre, moving from `a` to `b`, crosses goal `g`'s line into the goal
// between the posts and below the crossbar.
bool EntersGoal(const scene::GoalLandmark& g, const sim::Vec3& a, const sim::Vec3& b) {
  const Eigen::Rotation2Dd goal_R_world(-g.yaw);
  const Eigen::Vector2d la = goal_R_world * (a.head<2>() - g.mouth_centre);
  const Eigen::Vector2d lb = goal_R_world * (b.head<2>() - g.mouth_centre);
  if (!(la.x() < 0.0 && lb.x() >= 0.0)) return false;
  const double f = -la.x() / (lb.x() - la.x());
  const double y = la.y() + f * (lb.y() - la.y()), z = a.z() + f * (b.z() - a.z());
  return std::abs(y) < 0.5 * g.geometry.width && z < g.geometry.height;
}

sim::Kick KickOf(const Shot& shot, double time) {
  sim::Kick kick;
  kick.time = time;
  kick.speed = shot.speed;
  kick.azimuth = shot.azimuth;
  kick.elevation = shot.elevation;
  kick.world_p_ball = shot.from;
  return kick;
}

// Whether `shot` enters the goal within `window` seconds in the scenario's world without its
// robots (the same colliders, ball and step).
bool OnTarget(const Scenario& s, const scene::GoalLandmark& goal, const Shot& shot, double window) {
  sim::SimModel model;
  model.world = s.physics_world;
  model.ball.radius = s.ball.radius;
  model.time_step = s.time_step;
  model.ball_initial_position = shot.from;
  sim::Simulation ball_only(model, s.seed);
  std::string error;
  if (!ball_only.ScheduleKick(KickOf(shot, 0.0), &error)) throw std::runtime_error("shot: " + error);
  sim::Vec3 before = shot.from;
  for (std::int64_t n = 0, steps = StepOf(window, s.time_step); n < steps; ++n) {
    ball_only.Step();
    const sim::Vec3& after = ball_only.state().ball.world_p_ball;
    if (EntersGoal(goal, before, after)) return true;
    before = after;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// The description of a run (MuJoCo's mjModel): fixed once built, read by every phase.

struct RunDescription {
  const Scenario* scenario = nullptr;
  const RunOptions* options = nullptr;
  double dt = 0.001;                 // s, the physics step
  std::int64_t steps = 0;            // physics steps in the run
  std::int64_t output_every = 1;     // steps between truth.csv rows
  std::int64_t occluder_period = 1;  // steps between occluder commands (10 ms)
  std::size_t bots = 0;              // the simulation's robots: the scenario's, then the occluders
  int ball_entity = -1;              // the ball's entity in truth.csv; -1 without a ball
  int marker = -1;                   // the calibration marker's scene body; -1 without calibration frames
  bool write_frames = false;         // Scenario::frames goes to RunOptions::frames_folder
  scene::Scene scene;                // what is rendered: the world, every body, every camera
};

// The physics model of a scenario: its world and bodies; a scenario without a ball parks the
// ball on a collider far below the floor.
sim::SimModel PhysicsModel(const Scenario& s) {
  sim::SimModel model;
  model.world = s.physics_world;
  model.ball.radius = s.ball.radius;
  model.time_step = s.time_step;
  model.ball_initial_position = s.ball.position;
  if (!s.ball.present) {
    sim::StaticCollider park;
    park.name = "runner.ball_park";
    park.shape = sim::BoxShape{sim::Vec3(1.0, 1.0, 1.0)};
    park.world_T_body.translation() = sim::Vec3(0.0, 0.0, -kBallParkDepth - 0.5);
    park.role = sim::ColliderRole::kGround;
    model.world.colliders.push_back(park);
    model.ball_initial_position = sim::Vec3(0.0, 0.0, -kBallParkDepth + s.ball.radius);
  }
  for (const ScenarioRobot& r : s.robots) model.robots.push_back(r.spec);
  for (const Occluder& o : s.occluders) model.robots.push_back(o.spec);
  return model;
}

// The marker of the cameras' `calibration_frames:` (scenario.h CalibrationFrames): an orange
// box (the ball's colour) 0.3 m wide, 0.1 m deep and 0.3 m tall standing on the floor, its body
// origin at the foot of its near face (+x: away from the robot). It is parked below the floor
// except in the calibration frames.
constexpr double kMarkerWidth = 0.3, kMarkerDepth = 0.1, kMarkerHeight = 0.3;
constexpr double kMarkerParkDepth = 10.0;  // m below the floor while the run renders

scene::Body CalibrationMarker() {
  scene::Body body;
  body.name = "calibration_marker";
  scene::Primitive box;
  box.name = body.name;
  box.shape = scene::Shape::kBox;
  box.world_T_body = Eigen::Isometry3d::Identity();
  box.world_T_body.translation() = Eigen::Vector3d(0.5 * kMarkerDepth, 0.0, 0.5 * kMarkerHeight);
  box.size = Eigen::Vector3d(kMarkerDepth, kMarkerWidth, kMarkerHeight);
  box.material.colour = scene::BallColour();
  box.collides = false;
  body.parts.push_back(box);
  return body;
}

bool HasCalibrationFrames(const Scenario& s) {
  for (const ScenarioRobot& r : s.robots) {
    for (const CameraMount& m : r.cameras) {
      if (m.calibration_frames) return true;
    }
  }
  return false;
}

// The scene the renderer draws: the world without its loose bodies, every robot's and
// occluder's body, the ball, and every mounted camera (robot by robot, in mount order).
scene::Scene RenderScene(const Scenario& s) {
  scene::Scene scene;
  scene.world = scene::ApplyWorldEffects(s.world, {s.render.daylight, s.render.reflections});
  scene.world.bodies.clear();
  for (const ScenarioRobot& r : s.robots) scene.bodies.push_back(RobotBodyOf(r.name, r.body));
  for (const Occluder& o : s.occluders) scene.bodies.push_back(RobotBodyOf(o.name, o.body));
  if (s.ball.present) {
    scene::Body ball = scene::MakeBall("ball", s.ball.radius);
    for (const scene::Body& b : s.world.bodies) {
      if (b.name == "ball") ball = b;
    }
    scene.bodies.push_back(ball);
  }
  if (HasCalibrationFrames(s)) scene.bodies.push_back(CalibrationMarker());
  for (const ScenarioRobot& r : s.robots) {
    for (const CameraMount& m : r.cameras) {
      scene.cameras.push_back(scene::SceneCamera{r.name + "." + m.name, m.file, m.camera->camera,
                                                 m.camera->sensor, r.name, m.true_robot_T_sensor});
    }
  }
  return scene;
}

RunDescription Describe(const Scenario& s, const RunOptions& options) {
  RunDescription d;
  d.scenario = &s;
  d.options = &options;
  d.dt = s.time_step;
  d.steps = StepOf(s.duration, d.dt);
  d.output_every = std::max<std::int64_t>(1, StepOf(s.output_interval, d.dt));
  d.occluder_period = std::max<std::int64_t>(1, StepOf(0.01, d.dt));
  d.bots = s.robots.size() + s.occluders.size();
  d.ball_entity = s.ball.present ? static_cast<int>(d.bots) : -1;
  d.write_frames = s.frames.every > 0 && !options.frames_folder.empty();
  d.scene = RenderScene(s);
  if (HasCalibrationFrames(s)) d.marker = static_cast<int>(d.scene.bodies.size()) - 1;
  return d;
}

// ---------------------------------------------------------------------------------------------
// The state of a run (mjData): everything the phases change.

struct CameraRuntime {
  std::size_t scene_index = 0;
  const CameraMount* mount = nullptr;
  std::shared_ptr<const optics::Camera> model;
  std::uint64_t next_index = 0;
  std::int64_t next_step = 0;
  Eigen::Isometry3d true_robot_T_sensor = Eigen::Isometry3d::Identity();  // with the knocks so far
};

// A mount rotated by `rotate_deg` (roll, pitch, yaw about the robot frame's axes) around the
// camera's position.
Eigen::Isometry3d Knocked(const Eigen::Isometry3d& robot_T_sensor, const Eigen::Vector3d& rotate_deg) {
  Eigen::Isometry3d out = robot_T_sensor;
  out.linear() = scene::PoseFromRpyDeg(Eigen::Vector3d::Zero(), rotate_deg).linear() * robot_T_sensor.linear();
  return out;
}

struct Pending {
  std::int64_t available_step = 0;
  PerceptionOutput output;
};

struct RobotRuntime {
  const ScenarioRobot* robot = nullptr;
  std::size_t sim_index = 0;
  RobotContext context;
  std::unique_ptr<Perception> perception;
  std::unique_ptr<Estimator> estimator;
  std::unique_ptr<Controller> controller;
  std::vector<CameraRuntime> cameras;
  std::deque<Pending> pending;
  std::int64_t latency_steps = 0;
  std::int64_t next_control_tick = 0;
  std::int64_t next_control_step = 0;
  std::vector<sim::Vec2> course;
  // Scores.
  metrics::Stats position_error, heading_error_deg, cross_track;
  double final_position_error = 0.0, final_heading_error_deg = 0.0;
  double distance = 0.0;
  std::optional<double> done_time;
  // The truth at every step so far (for scoring estimates at their stamps).
  std::vector<sim::Pose2> history;
  std::size_t next_placement = 1;  // placements[0] is the start pose
};

// The errors of an estimator's scored estimates (interfaces.h: ScoredEstimate) of one name.
struct ScoredStats {
  ScoredKind kind = ScoredKind::kPose;
  int entries = 0, detections = 0;  // objects entries: how many, and the objects they reported
  metrics::Stats position_error, heading_error_deg;
  std::optional<double> failure_over_m;  // the entries' ScoredEstimate::failure_over_m
  int failures = 0;                      // entries whose position error exceeds it
  // 3D ball entries: the 3D error and, per robot-frame quantity (kRobotFrameQuantities), the
  // absolute errors and the relative ones of the samples whose truth is large enough.
  metrics::Stats position_error_3d;
  metrics::Stats abs_error[kRobotFrame], rel_error_pct[kRobotFrame];
};

// Object metrics (object_scores.h): a world primitive lower than this never hides anything
// (the field's lines and discs); it can still be a scored object.
constexpr double kHidingHeight = 0.05;  // m

// A world primitive as a vertical cylinder: its footprint's circumscribed circle and its top.
TruthObject PrimitiveObject(const scene::Primitive& p) {
  TruthObject o;
  o.name = p.name;
  o.xy = p.world_T_body.translation().head<2>();
  o.radius = p.shape == scene::Shape::kBox ? 0.5 * std::hypot(p.size.x(), p.size.y()) : p.size.x();
  o.top = p.world_T_body.translation().z() + HalfHeight(p);
  return o;
}

// A robot or an occluder at `pose`: its footprint's circumscribed circle, its body's height.
TruthObject RobotObject(const std::string& name, const sim::RobotSpec& spec, const sim::Pose2& pose) {
  return TruthObject{name, pose.translation(), CircumscribedRadius(spec), spec.height};
}

// A ball's centre in a robot's frame as RFC Stuttgart's tables give it (interfaces.h): lateral
// x (left), forward z, height h (m), horizontal distance d (m) and bearing phi (deg).
std::array<double, kRobotFrame> RobotFrameQuantities(const sim::Pose2& world_T_robot,
                                                      const Eigen::Vector3d& world_p_ball) {
  const sim::Vec2 p = world_T_robot.Inverse() * sim::Vec2(world_p_ball.head<2>());
  return {p.y(), p.x(), world_p_ball.z(), p.norm(), std::atan2(p.y(), p.x()) * core::kRadToDeg};
}

// Below these true magnitudes a sample does not count towards a relative error (m; deg).
constexpr double kRelativeFloor = 0.05, kRelativeFloorDeg = 2.0;

// The ball's flight so far.
struct BallTrack {
  double max_z = 0.0;   // m
  double travel = 0.0;  // m, horizontal
  int bounces = 0;
  bool falling = false;
  sim::Vec3 last = sim::Vec3::Zero();
};

// One run: the description, built first, then the state, then the loop's phases per step and
// the scores at the end.
class ScenarioRun {
 public:
  ScenarioRun(const Scenario& s, const RunOptions& options)
      : wall_start_(Clock::now()), d_(Describe(s, options)), s_(s), simulation_(PhysicsModel(s), s.seed) {
    result_.scenario = s.name;
    result_.seed = s.seed;
    result_.belief = BeliefName(s.belief);
    BuildBall();
    for (const ScenarioRobot& r : s.robots) result_.entities.push_back(r.name);
    for (const Occluder& o : s.occluders) result_.entities.push_back(o.name);
    if (s.ball.present) result_.entities.push_back("ball");
    BuildRobots();
    BuildFrameSource();
    BuildOccluders();
    for (const GridMetric& g : s.grid_metrics) {
      grids_.emplace_back(g, s.robots[g.robot].cameras[g.camera].robot_T_sensor.translation());
    }
    approach_min_.assign(s.approach_metrics.size(), std::numeric_limits<double>::infinity());
    for (const ObjectMetric& o : s.object_metrics) objects_.emplace_back(o);
    if (!s.object_metrics.empty()) {
      occluder_history_.resize(s.occluders.size());
      for (const scene::Primitive& p : s.world.primitives) {
        const TruthObject o = PrimitiveObject(p);
        if (o.top > kHidingHeight) static_objects_.push_back(o);
      }
    }
    poses_.assign(d_.scene.bodies.size(), Eigen::Isometry3d::Identity());
    placed_step_.assign(d_.scene.bodies.size(), 0);
    before_.resize(robots_.size());
    RenderCalibrationFrames();
  }

  // Step n of run.h's loop (the last, n = steps, records the final truth only); false, doing
  // nothing, once that last one is done.
  bool Step() {
    if (ended_) return false;
    const std::int64_t n = n_;
    const double t = static_cast<double>(n) * d_.dt;
    Place(n);
    KnockMounts(n);
    RecordTruth(n, t);
    RecordPoses(n);
    if (n == d_.steps) {
      ended_ = true;
      return false;
    }
    Cameras(n, t);
    Control(n, t);
    DriveOccluders(n);
    Physics();
    JudgeShots(n);
    Kickers();
    JudgeMatch(n);
    ++n_;
    return true;
  }

  RunResult Run() {
    while (Step()) {
    }
    WriteIdLegend();
    Metrics();
    JudgeExpectations();
    return std::move(result_);
  }

  double time() const { return static_cast<double>(n_) * d_.dt; }
  bool ended() const { return ended_; }
  const sim::SimState& state() const { return simulation_.state(); }
  const RunResult& result_so_far() const { return result_; }

 private:
  // --- Build ---------------------------------------------------------------------------------

  void BuildBall() {
    if (s_.ball.present && s_.ball.velocity.squaredNorm() > 0.0) {
      sim::BallState ball = simulation_.state().ball;
      ball.world_v_ball = s_.ball.velocity;
      simulation_.SetBallState(ball);
    }
    if (s_.ball.present) {
      for (const sim::Kick& kick : s_.ball.kicks) {
        std::string error;
        if (!simulation_.ScheduleKick(kick, &error)) throw std::runtime_error("kick: " + error);
      }
    }
    ball_.max_z = s_.ball.position.z();
    ball_.last = simulation_.state().ball.world_p_ball;
  }

  // Each robot's context (what its stages know), cameras on their schedule, and stages.
  void BuildRobots() {
    robots_.resize(s_.robots.size());
    std::size_t scene_camera = 0;
    for (std::size_t i = 0; i < s_.robots.size(); ++i) {
      const ScenarioRobot& r = s_.robots[i];
      RobotRuntime& rt = robots_[i];
      rt.robot = &r;
      rt.sim_index = i;
      rt.context.robot = r.name;
      rt.context.drive = r.spec.drive;
      rt.context.limits = r.spec.limits;
      rt.context.known_world_T_robot_start = r.spec.initial_world_T_robot;
      rt.context.control_period = 1.0 / r.control_rate_hz;
      rt.context.seed = sim::DeriveSeed(s_.seed, sim::Stream::kStage, i);
      for (const CameraMount& m : r.cameras) {
        CameraRuntime cam;
        cam.scene_index = scene_camera++;
        cam.mount = &m;
        cam.model = m.calibration;  // the software's model (the renderer keeps the file's)
        cam.next_step = StepOf(m.phase_s, d_.dt);
        cam.true_robot_T_sensor = m.true_robot_T_sensor;
        rt.cameras.push_back(cam);
        rt.context.cameras.push_back(CameraInfo{m.name, cam.model, m.robot_T_sensor, m.rate_hz});
      }
      rt.latency_steps = StepOf(r.processing_time, d_.dt);
      rt.perception = r.perception.make(rt.context);
      rt.estimator = r.localization.make(rt.context);
      rt.controller = r.controller.make(rt.context);
      rt.course = rt.controller->Course();
      result_.courses.push_back(rt.course);
      result_.estimated_paths.emplace_back();
    }
  }

  // The cameras' `calibration_frames:` (scenario.h CalibrationFrames), before step 0: every
  // body where it starts, the robot moved to the calibration pose and the marker's near face on
  // the floor at each distance and azimuth, rendered through the physical camera (the truth's model and
  // mount), each frame's noise from the scenario seed (frame numbers of their own, above every
  // run frame's), handed to the robot's perception with the scenario's distance and azimuth.
  void RenderCalibrationFrames() {
    if (!frames_) return;
    for (RobotRuntime& rt : robots_) {
      std::vector<CalibrationFrame> out;
      for (CameraRuntime& cam : rt.cameras) {
        if (!cam.mount->calibration_frames) continue;
        const CalibrationFrames& c = *cam.mount->calibration_frames;
        std::vector<Eigen::Isometry3d> poses(d_.scene.bodies.size(), Eigen::Isometry3d::Identity());
        CurrentPoses(&poses);
        poses[rt.sim_index] = c.world_T_robot.ToIsometry3();
        std::uint64_t k = 0;
        for (const bool check : {false, true}) {
          for (const double distance : check ? c.check_m : c.distances_m) {
            for (const double azimuth_deg : c.azimuths_deg) {
              const double azimuth = azimuth_deg * core::kDegToRad;
              const double world_azimuth = c.world_T_robot.yaw + azimuth;
              Eigen::Isometry3d& marker = poses[static_cast<std::size_t>(d_.marker)];
              marker = Eigen::Isometry3d::Identity();
              marker.translation() = Eigen::Vector3d(c.world_T_robot.x + distance * std::cos(world_azimuth),
                                                     c.world_T_robot.y + distance * std::sin(world_azimuth), 0.0);
              marker.rotate(Eigen::AngleAxisd(world_azimuth, Eigen::Vector3d::UnitZ()));
              const render::Renderer::BodyPosesAt at = [&poses](double, std::vector<Eigen::Isometry3d>* p) { *p = poses; };
              CalibrationFrame f;
              f.frame.image = frames_->Render(cam.scene_index, at,
                                              (std::uint64_t{1} << 63) + (static_cast<std::uint64_t>(cam.scene_index) << 32) + k++,
                                              nullptr);
              f.frame.stamp = 0.0;
              f.frame.index = k - 1;
              f.frame.camera = cam.mount->name;
              f.frame.model = cam.model;
              f.frame.robot_T_sensor = cam.mount->robot_T_sensor;
              f.distance_m = distance;
              f.azimuth_rad = azimuth;
              f.check = check;
              out.push_back(std::move(f));
            }
          }
        }
      }
      if (!out.empty()) rt.perception->Calibrate(out);
    }
  }

  void BuildFrameSource() {
    if (!d_.scene.cameras.empty()) {
      if (d_.options->frame_mode == FrameMode::kRender) {
        render::RenderOptions ro;
        ro.supersampling = s_.render.supersampling;
        ro.texels_per_pixel = s_.render.texels_per_pixel;
        ro.face_size = s_.render.face_size;
        ro.face_bands = s_.render.face_bands;
        ro.motion_samples = s_.render.motion_samples;
        ro.rolling_bands = s_.render.rolling_bands;
        ro.shadows = s_.render.shadows;
        // A camera whose sensor exposes over time needs the bodies' recent poses.
        for (const scene::SceneCamera& c : d_.scene.cameras) {
          shutter_history_steps_ = std::max(
              shutter_history_steps_, static_cast<std::int64_t>(std::ceil(c.sensor.history_s() / d_.dt)) + 1);
        }
        ro.noise_seed = sim::DeriveSeed(s_.seed, sim::Stream::kSensorNoise);
        frames_ = std::make_unique<RendererFrameSource>(d_.scene, ro);
      } else {
        frames_ = std::make_unique<BlankFrameSource>();
      }
    }
    if (d_.write_frames) fs::create_directories(d_.options->frames_folder);
  }

  void BuildOccluders() {
    for (std::size_t i = 0; i < s_.occluders.size(); ++i) {
      const std::string& followed = s_.occluders[i].motion.follow;
      occluders_.emplace_back(s_.occluders[i], sim::DeriveSeed(s_.seed, sim::Stream::kOccluderWalk, i),
                              followed.empty() ? 0 : simulation_.FindRobot(followed).value());
    }
  }

  // --- The phases of step n (run.h gives the order) -----------------------------------------

  // Placements due now move their robots (without their encoders noticing) and the ball (put
  // at rest; a kick due now acts after it). A held ball is put back at rest at its placement
  // at every step.
  void Place(std::int64_t n) {
    const ScenarioBall& b = s_.ball;
    const bool due = next_ball_placement_ < b.placements.size() &&
                     StepOf(static_cast<double>(next_ball_placement_) * b.placement_period, d_.dt) <= n;
    if (due || (b.placement_hold && !b.placements.empty())) {
      if (due) ++next_ball_placement_;
      sim::BallState ball;
      ball.world_p_ball = b.placements[next_ball_placement_ - 1];
      simulation_.SetBallState(ball);
      ball_.last = ball.world_p_ball;
      ball_.max_z = std::max(ball_.max_z, ball.world_p_ball.z());
      ball_.falling = false;
      if (s_.ball.present) placed_step_[d_.bots] = n;
    }
    for (RobotRuntime& rt : robots_) {
      const ScenarioRobot& r = *rt.robot;
      if (rt.next_placement < r.placements.size() &&
          StepOf(static_cast<double>(rt.next_placement) * r.placement_period, d_.dt) <= n) {
        simulation_.PlaceRobot(rt.sim_index, r.placements[rt.next_placement++]);
        placed_step_[rt.sim_index] = n;
      }
    }
  }

  // Mount events due now turn their cameras' true mounts (the renderer's; CameraFrame keeps
  // the nominal one).
  void KnockMounts(std::int64_t n) {
    while (next_event_ < s_.events.size() && StepOf(s_.events[next_event_].t, d_.dt) <= n) {
      const MountEvent& e = s_.events[next_event_++];
      CameraRuntime& cam = robots_[e.robot].cameras[e.camera];
      cam.true_robot_T_sensor = Knocked(cam.true_robot_T_sensor, e.rotate_deg);
      if (frames_) frames_->SetCameraMount(cam.scene_index, cam.true_robot_T_sensor);
    }
  }

  // 1. truth.csv rows every output interval; the truth history for scoring at stamps.
  void RecordTruth(std::int64_t n, double t) {
    const sim::SimState& state = simulation_.state();
    if (n % d_.output_every == 0) {
      for (std::size_t i = 0; i < d_.bots; ++i) {
        const sim::RobotState& r = state.robots[i];
        result_.truth.push_back(TruthRow{t, static_cast<int>(i), r.world_T_robot.x, r.world_T_robot.y,
                                         0.0, r.mount_roll, r.mount_pitch, r.world_T_robot.yaw});
      }
      if (d_.ball_entity >= 0) {
        const sim::Vec3& b = state.ball.world_p_ball;
        result_.truth.push_back(TruthRow{t, d_.ball_entity, b.x(), b.y(), b.z(), 0.0, 0.0, 0.0});
      }
    }
    for (RobotRuntime& rt : robots_) rt.history.push_back(state.robots[rt.sim_index].world_T_robot);
    ball_history_.push_back(state.ball.world_p_ball);
    for (std::size_t i = 0; i < occluder_history_.size(); ++i) {
      occluder_history_[i].push_back(state.robots[s_.robots.size() + i].world_T_robot);
    }
    for (std::size_t i = 0; i < s_.approach_metrics.size(); ++i) {
      const sim::Pose2& robot = state.robots[robots_[s_.approach_metrics[i].robot].sim_index].world_T_robot;
      const double d = (robot.translation() - state.ball.world_p_ball.head<2>()).norm();
      approach_min_[i] = std::min(approach_min_[i], d);
    }
  }

  // The bodies' render poses now (scene order), into `poses`.
  void CurrentPoses(std::vector<Eigen::Isometry3d>* poses) const {
    const sim::SimState& state = simulation_.state();
    for (std::size_t i = 0; i < d_.bots; ++i) (*poses)[i] = RenderPose(state.robots[i]);
    if (s_.ball.present) {
      (*poses)[d_.bots] = Eigen::Isometry3d::Identity();
      (*poses)[d_.bots].translation() = state.ball.world_p_ball;
    }
    if (d_.marker >= 0) {
      (*poses)[static_cast<std::size_t>(d_.marker)] = Eigen::Isometry3d::Identity();
      (*poses)[static_cast<std::size_t>(d_.marker)].translation() = Eigen::Vector3d(0.0, 0.0, -kMarkerParkDepth);
    }
  }

  // 1b. The render poses of the last steps, for a shutter that exposes over time.
  void RecordPoses(std::int64_t n) {
    if (shutter_history_steps_ == 0) return;
    if (static_cast<std::int64_t>(pose_history_.size()) > shutter_history_steps_) {
      std::vector<Eigen::Isometry3d> oldest = std::move(pose_history_.front());
      pose_history_.pop_front();
      pose_history_.push_back(std::move(oldest));
    } else {
      pose_history_.emplace_back(poses_.size(), Eigen::Isometry3d::Identity());
    }
    CurrentPoses(&pose_history_.back());
    history_newest_step_ = n;
  }

  // The bodies `age_s` before step n's time, linearly between the recorded steps (rotations
  // by slerp); never from before a body was last placed (a placement is a jump, not a motion),
  // nor before the run began.
  void PosesAt(double age_s, std::vector<Eigen::Isometry3d>* poses) const {
    if (pose_history_.empty() || age_s <= 0.0) {
      *poses = poses_;
      return;
    }
    const double steps_back = age_s / d_.dt;
    const auto k = static_cast<std::int64_t>(std::floor(steps_back));
    const double frac = steps_back - static_cast<double>(k);
    const auto newest = static_cast<std::int64_t>(pose_history_.size()) - 1;
    for (std::size_t b = 0; b < poses->size(); ++b) {
      const std::int64_t first = std::max<std::int64_t>(0, newest - (history_newest_step_ - placed_step_[b]));
      const std::int64_t i1 = std::max(first, newest - k);
      const std::int64_t i0 = std::max(first, i1 - 1);
      const Eigen::Isometry3d& a = pose_history_[static_cast<std::size_t>(i1)][b];
      const Eigen::Isometry3d& o = pose_history_[static_cast<std::size_t>(i0)][b];
      const double w = i0 == i1 ? 0.0 : frac;
      Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
      p.linear() = Eigen::Quaterniond(a.linear()).slerp(w, Eigen::Quaterniond(o.linear())).toRotationMatrix();
      p.translation() = (1.0 - w) * a.translation() + w * o.translation();
      (*poses)[b] = p;
    }
  }

  // 2. The camera frames due now: rendered, perceived, queued for their processing time.
  void Cameras(std::int64_t n, double t) {
    const Scenario& s = s_;
    bool poses_ready = false;
    const render::Renderer::BodyPosesAt poses_at = [this](double age_s, std::vector<Eigen::Isometry3d>* p) {
      PosesAt(age_s, p);
    };
    for (RobotRuntime& rt : robots_) {
      for (CameraRuntime& cam : rt.cameras) {
        if (cam.next_step > n) continue;
        if (!poses_ready) {
          CurrentPoses(&poses_);
          poses_ready = true;
        }
        const bool write = d_.write_frames && cam.next_index % static_cast<std::uint64_t>(s.frames.every) == 0;
        GroundTruthImages truth;
        const auto r0 = Clock::now();
        CameraFrame frame;
        frame.image = frames_->Render(cam.scene_index, poses_at,
                                      (static_cast<std::uint64_t>(cam.scene_index) << 32) + cam.next_index,
                                      write && s.frames.ids ? &truth : nullptr);
        const auto r1 = Clock::now();
        frame.stamp = t;
        frame.index = cam.next_index;
        frame.camera = cam.mount->name;
        frame.model = cam.model;
        frame.robot_T_sensor = cam.mount->robot_T_sensor;
        PerceptionOutput out = rt.perception->Process(frame);
        const auto r2 = Clock::now();
        if (d_.options->on_frame) d_.options->on_frame(static_cast<std::size_t>(&rt - robots_.data()), frame, out);
        totals_.render_ms.Add(Ms(r1 - r0));
        totals_.perception_ms.Add(Ms(r2 - r1));
        ++result_.frames_rendered;
        rt.pending.push_back(Pending{n + rt.latency_steps, std::move(out)});
        if (write && !frame.image.empty()) WriteFrame(rt, cam, frame.image, truth);
        ++cam.next_index;
        cam.next_step = StepOf(cam.mount->phase_s + static_cast<double>(cam.next_index) /
                                                        cam.mount->rate_hz,
                               d_.dt);
      }
    }
  }

  void WriteFrame(const RobotRuntime& rt, const CameraRuntime& cam, const cv::Mat& image,
                  const GroundTruthImages& truth) {
    char stem[64];
    std::snprintf(stem, sizeof stem, "_%06llu", static_cast<unsigned long long>(cam.next_index));
    const std::string base =
        (fs::path(d_.options->frames_folder) / (rt.robot->name + "." + cam.mount->name + stem)).string();
    errno = 0;
    if (!cv::imwrite(base + ".png", image) ||
        (!truth.ids.empty() && !cv::imwrite(base + "_ids.png", truth.ids))) {
      ThrowOutputWriteError(base + ".png", "the frame");
    }
    ++result_.frames_written;
  }

  // 3. The control ticks due now: estimator (odometry and the perception outputs available),
  // scoring of the estimate, controller, command.
  void Control(std::int64_t n, double t) {
    const sim::SimState& state = simulation_.state();
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      RobotRuntime& rt = robots_[i];
      if (rt.next_control_step > n) continue;
      const sim::RobotState& rs = state.robots[rt.sim_index];
      EstimatorInput in;
      in.t = t;
      in.odometry.stamp = t;
      in.odometry.command_robot = rs.command_robot;
      in.odometry.wheel_twist_robot = rs.wheel_twist_robot;
      in.odometry.wheel_angles = rs.wheel_angles;
      in.odometry.odom_T_robot = rs.odom_T_robot;
      while (!rt.pending.empty() && rt.pending.front().available_step <= n) {
        in.perceptions.push_back(std::move(rt.pending.front().output));
        rt.pending.pop_front();
      }
      const Estimate estimate = rt.estimator->Update(in);
      for (const ScoredEstimate& e : estimate.scored) ScoreAtStamp(rt, e, n);
      const sim::Pose2& truth = rs.world_T_robot;
      if (estimate.valid) ScoreEstimate(i, estimate, t);
      ControllerInput ci;
      ci.t = t;
      ci.estimate = estimate;
      simulation_.SetCommand(rt.sim_index, rt.controller->Command(ci));
      if (!rt.done_time && rt.controller->Done()) rt.done_time = t;
      if (!rt.course.empty()) rt.cross_track.Add(DistanceToPolyline(truth.translation(), rt.course));
      ++rt.next_control_tick;
      rt.next_control_step =
          StepOf(static_cast<double>(rt.next_control_tick) / rt.robot->control_rate_hz, d_.dt);
    }
  }

  // The estimate robot i's controller gets, against the truth now: estimates.csv and the
  // localization scores.
  void ScoreEstimate(std::size_t i, const Estimate& estimate, double t) {
    RobotRuntime& rt = robots_[i];
    const sim::SimState& state = simulation_.state();
    const sim::Pose2& truth = state.robots[rt.sim_index].world_T_robot;
    const double age = t - estimate.stamp;
    const sim::Pose2& e = estimate.world_T_robot;
    const int ri = static_cast<int>(i);
    result_.estimates.push_back(EstimateRow{t, ri, 0, e.x, truth.x, e.x - truth.x, age});
    result_.estimates.push_back(EstimateRow{t, ri, 1, e.y, truth.y, e.y - truth.y, age});
    result_.estimates.push_back(
        EstimateRow{t, ri, 2, e.yaw, truth.yaw, sim::WrapAngle(e.yaw - truth.yaw), age});
    if (estimate.world_p_ball && s_.ball.present) {
      const sim::Vec3& b = state.ball.world_p_ball;
      const Eigen::Vector3d& eb = *estimate.world_p_ball;
      for (int k = 0; k < 3; ++k) {
        result_.estimates.push_back(EstimateRow{t, ri, 3 + k, eb[k], b[k], eb[k] - b[k], age});
      }
    }
    rt.final_position_error = (e.translation() - truth.translation()).norm();
    rt.final_heading_error_deg = std::abs(sim::WrapAngle(e.yaw - truth.yaw)) * core::kRadToDeg;
    rt.position_error.Add(rt.final_position_error);
    rt.heading_error_deg.Add(rt.final_heading_error_deg);
    result_.estimated_paths[i].push_back(e.translation());
  }

  // The truth at step k for an object metric: `names`' objects in order (`scored`), and every
  // object that can hide one (`scene`: the robots, the occluders, the ball and the world's
  // primitives above kHidingHeight).
  void TruthAt(std::size_t k, const std::vector<std::string>& names, std::vector<TruthObject>* scored,
               std::vector<TruthObject>* scene) const {
    for (const RobotRuntime& rt : robots_) scene->push_back(RobotObject(rt.robot->name, rt.robot->spec, rt.history[k]));
    for (std::size_t i = 0; i < s_.occluders.size(); ++i) {
      scene->push_back(RobotObject(s_.occluders[i].name, s_.occluders[i].spec, occluder_history_[i][k]));
    }
    if (s_.ball.present) {
      const sim::Vec3& b = ball_history_[k];
      scene->push_back(TruthObject{"ball", b.head<2>(), s_.ball.radius, b.z() + s_.ball.radius});
    }
    scene->insert(scene->end(), static_objects_.begin(), static_objects_.end());
    for (const std::string& name : names) {
      const auto it = std::find_if(scene->begin(), scene->end(), [&](const TruthObject& o) { return o.name == name; });
      if (it != scene->end()) {
        scored->push_back(*it);
        continue;
      }
      // A scored primitive too low to hide anything.
      for (const scene::Primitive& p : s_.world.primitives) {
        if (p.name == name) {
          scored->push_back(PrimitiveObject(p));
          break;
        }
      }
    }
  }

  // The statistics of scored estimate `e`'s name in `stats`, created with `kind` and its
  // failure threshold; one name never mixes kinds or thresholds.
  static ScoredStats& ScoredStatsFor(std::map<std::string, ScoredStats>* stats, const ScoredEstimate& e,
                                     ScoredKind kind) {
    auto [it, added] = stats->try_emplace(e.name);
    ScoredStats& st = it->second;
    if (added) {
      st.kind = kind;
      st.failure_over_m = e.failure_over_m;
    }
    if (st.kind != kind) {
      throw std::logic_error("scored estimate '" + e.name + "' mixes poses, ball positions, 3D ball positions and objects");
    }
    if (st.failure_over_m != e.failure_over_m) {
      throw std::logic_error("scored estimate '" + e.name + "' mixes failure thresholds (failure_over_m)");
    }
    return st;
  }

  // A scored estimate (interfaces.h) against the truth at its stamp: scored.csv and NAME.*.
  void ScoreAtStamp(const RobotRuntime& rt, const ScoredEstimate& e, std::int64_t now) {
    const int fields = int{e.world_T_robot.has_value()} + int{e.world_p_ball.has_value()} +
                       int{e.world_p_ball_3d.has_value()} + int{e.world_objects.has_value()};
    if (fields != 1) {
      throw std::logic_error("scored estimate '" + e.name + "' of robot '" + rt.robot->name +
                             "' must hold exactly one of a pose, a ball position, a 3D ball position and a set of objects");
    }
    if (!(std::isfinite(e.stamp) && e.stamp <= static_cast<double>(now) * d_.dt + 1e-9)) {
      throw std::logic_error("scored estimate '" + e.name + "' of robot '" + rt.robot->name +
                             "' has a stamp in the future");
    }
    const ScoredKind kind = e.world_T_robot     ? ScoredKind::kPose
                            : e.world_p_ball    ? ScoredKind::kBall
                            : e.world_p_ball_3d ? ScoredKind::kBall3d
                                                : ScoredKind::kObjects;
    const std::size_t k = static_cast<std::size_t>(std::max<std::int64_t>(0, StepOf(e.stamp, d_.dt)));
    const int robot_index = static_cast<int>(&rt - robots_.data());
    // The pooled statistics (NAME.*, every robot's samples) and, in a run with several robots,
    // this robot's own (robot.R.NAME.*).
    std::vector<ScoredStats*> targets = {&ScoredStatsFor(&scored_, e, kind)};
    if (robots_.size() > 1) targets.push_back(&ScoredStatsFor(&robot_scored_[robot_index], e, kind));
    if (e.world_objects) {
      for (ScoredStats* st : targets) {
        ++st->entries;
        st->detections += static_cast<int>(e.world_objects->size());
      }
      for (ObjectScores& o : objects_) {
        if (o.metric().estimate != e.name || &robots_[o.metric().robot] != &rt) continue;
        std::vector<TruthObject> scored, scene;
        TruthAt(k, o.metric().objects, &scored, &scene);
        o.Add(e.stamp, robot_index, rt.history[k], *e.world_objects, scored, scene, &result_.scored);
      }
      return;
    }
    ScoredRow row;
    row.t = e.stamp;
    row.robot = static_cast<int>(&rt - robots_.data());
    row.name = e.name;
    if (e.world_T_robot) {
      const sim::Pose2 truth = ReferencePose(robot_index, k);
      row.x = e.world_T_robot->x;
      row.y = e.world_T_robot->y;
      row.yaw = e.world_T_robot->yaw;
      row.truth_x = truth.x;
      row.truth_y = truth.y;
      row.truth_yaw = truth.yaw;
      row.position_error = (e.world_T_robot->translation() - truth.translation()).norm();
      row.heading_error = std::abs(sim::WrapAngle(e.world_T_robot->yaw - truth.yaw)) * core::kRadToDeg;
      for (ScoredStats* st : targets) st->heading_error_deg.Add(row.heading_error);
    } else if (s_.ball.present) {
      if (InBallSettling(e.stamp)) return;
      const sim::Vec3 truth = ReferenceBall(k, e.stamp);
      const Eigen::Vector2d xy = e.world_p_ball ? *e.world_p_ball : Eigen::Vector2d(e.world_p_ball_3d->head<2>());
      row.x = xy.x();
      row.y = xy.y();
      row.truth_x = truth.x();
      row.truth_y = truth.y();
      row.position_error = (xy - truth.head<2>()).norm();
      if (e.world_p_ball_3d) {
        row.z = e.world_p_ball_3d->z();
        row.truth_z = truth.z();
        for (ScoredStats* st : targets) ScoreRobotFrame(rt.history[k], *e.world_p_ball_3d, truth, st);
        for (GridScores& g : grids_) {
          if (g.grid().estimate == e.name && &robots_[g.grid().robot] == &rt) g.Add(rt.history[k], *e.world_p_ball_3d, truth);
        }
      }
    } else {
      return;
    }
    for (ScoredStats* st : targets) {
      st->position_error.Add(row.position_error);
      if (st->failure_over_m && row.position_error > *st->failure_over_m) ++st->failures;
    }
    result_.scored.push_back(std::move(row));
  }

  // What the scoring compares a pose estimate with: robot `robot`'s true pose at step k or,
  // with `reference:`, that pose as the reference instrument read it (scenario.h Reference).
  sim::Pose2 ReferencePose(int robot, std::size_t k) const {
    sim::Pose2 pose = robots_[static_cast<std::size_t>(robot)].history[k];
    if (!s_.reference || (s_.reference->position_sigma_m == 0.0 && s_.reference->heading_sigma_deg == 0.0)) return pose;
    sim::Rng rng(sim::DeriveSeed(sim::DeriveSeed(s_.seed, sim::Stream::kReference, static_cast<std::uint64_t>(robot)), k));
    pose.x += s_.reference->position_sigma_m * rng.Normal();
    pose.y += s_.reference->position_sigma_m * rng.Normal();
    pose.yaw = sim::WrapAngle(pose.yaw + s_.reference->heading_sigma_deg * core::kDegToRad * rng.Normal());
    return pose;
  }

  // The same for the ball's centre: one reading per ball placement (the placement's number),
  // or per step without placements.
  sim::Vec3 ReferenceBall(std::size_t k, double stamp) const {
    sim::Vec3 ball = ball_history_[k];
    if (!s_.reference || s_.reference->ball_sigma_m == 0.0) return ball;
    const ScenarioBall& b = s_.ball;
    std::uint64_t reading = k;
    if (!b.placements.empty()) {
      const double n = std::floor(stamp / b.placement_period + 1e-9);
      reading = static_cast<std::uint64_t>(std::clamp(n, 0.0, static_cast<double>(b.placements.size() - 1)));
    }
    sim::Rng rng(sim::DeriveSeed(sim::DeriveSeed(s_.seed, sim::Stream::kReference, std::uint64_t{1} << 24), reading));
    for (int axis = 0; axis < 3; ++axis) ball[axis] += s_.reference->ball_sigma_m * rng.Normal();
    return ball;
  }

  // Whether `stamp` lies in the first placement_settle seconds after a ball placement (the
  // first is the run's start: the estimators start there).
  bool InBallSettling(double stamp) const {
    const ScenarioBall& b = s_.ball;
    if (b.placements.empty() || b.placement_settle <= 0.0) return false;
    const double k = std::floor(stamp / b.placement_period + 1e-9);
    if (k < 0.0 || k >= static_cast<double>(b.placements.size())) return false;
    return stamp - k * b.placement_period < b.placement_settle;
  }

  // A 3D ball estimate's 3D error and robot-frame errors (interfaces.h), seen from the
  // estimating robot's true pose `robot`.
  static void ScoreRobotFrame(const sim::Pose2& robot, const Eigen::Vector3d& estimate,
                              const Eigen::Vector3d& truth, ScoredStats* st) {
    st->position_error_3d.Add((estimate - truth).norm());
    const std::array<double, kRobotFrame> e = RobotFrameQuantities(robot, estimate);
    const std::array<double, kRobotFrame> t = RobotFrameQuantities(robot, truth);
    for (std::size_t q = 0; q < kRobotFrame; ++q) {
      const bool angle = q + 1 == kRobotFrame;
      const double error = angle ? std::abs(sim::WrapAngle((e[q] - t[q]) * core::kDegToRad)) * core::kRadToDeg
                                 : std::abs(e[q] - t[q]);
      st->abs_error[q].Add(error);
      if (std::abs(t[q]) >= (angle ? kRelativeFloorDeg : kRelativeFloor)) {
        st->rel_error_pct[q].Add(100.0 * error / std::abs(t[q]));
      }
    }
  }

  // Occluders get their scripted commands every 10 ms, from their true poses.
  void DriveOccluders(std::int64_t n) {
    if (n % d_.occluder_period != 0) return;
    const sim::SimState& state = simulation_.state();
    for (std::size_t i = 0; i < occluders_.size(); ++i) {
      const std::size_t k = s_.robots.size() + i;
      simulation_.SetCommand(k, occluders_[i].Command(state.robots[k].world_T_robot, state));
    }
  }

  // 4. One physics step; the distances driven and the ball's flight.
  void Physics() {
    const sim::SimState& state = simulation_.state();
    for (std::size_t i = 0; i < robots_.size(); ++i) before_[i] = state.robots[i].world_T_robot.translation();
    const auto p0 = Clock::now();
    simulation_.Step();
    totals_.physics_ms += Ms(Clock::now() - p0);
    const sim::SimState& after = simulation_.state();
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      robots_[i].distance += (after.robots[i].world_T_robot.translation() - before_[i]).norm();
    }
    if (s_.ball.present) {
      const sim::BallState& b = after.ball;
      ball_.max_z = std::max(ball_.max_z, b.world_p_ball.z());
      ball_.travel += (b.world_p_ball.head<2>() - ball_.last.head<2>()).norm();
      ball_.last = b.world_p_ball;
      const bool near_floor = b.world_p_ball.z() < s_.ball.radius + 0.02;
      if (b.world_v_ball.z() < -0.2) ball_.falling = true;
      if (ball_.falling && near_floor && b.world_v_ball.z() > 0.0) {
        ++ball_.bounces;
        ball_.falling = false;
      }
    }
    const RunOptions& options = *d_.options;
    if (options.on_step) options.on_step(after);
    if (options.progress && after.time >= next_progress_) {
      options.progress(after.time, std::chrono::duration<double>(Clock::now() - wall_start_).count());
      next_progress_ += 0.1;
    }
  }

  // 5. Shots: the one kicked at step n starts its window; a ball entering the goal scores for
  // the shot whose window it is.
  void JudgeShots(std::int64_t n) {
    if (!s_.ball.shots) return;
    const std::vector<Shot>& shots = s_.ball.shots->shots;
    const sim::Vec3& ball = simulation_.state().ball.world_p_ball;
    if (shot_scored_.size() < shots.size() && StepOf(shots[shot_scored_.size()].t, d_.dt) == n) {
      shot_scored_.push_back(false);
    } else if (!shot_scored_.empty() && !shot_scored_.back() &&
               EntersGoal(s_.world.landmarks.goals[s_.ball.shots->goal], shot_ball_, ball)) {
      shot_scored_.back() = true;
    }
    shot_ball_ = ball;
  }

  // Each robot's automatic kicker (scenario.h: Kicker): the ball at its kicker, on the floor,
  // and the kicker recharged: a kick straight ahead, applied before the next step.
  void Kickers() {
    if (!s_.ball.present) return;
    const sim::SimState& state = simulation_.state();
    const sim::Vec3& ball = state.ball.world_p_ball;
    if (ball.z() > 2.0 * s_.ball.radius) return;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      const ScenarioRobot& r = s_.robots[i];
      if (!r.kicker) continue;
      const sim::Pose2& pose = state.robots[robots_[i].sim_index].world_T_robot;
      const sim::Vec2 at = pose.Inverse() * sim::Vec2(ball.head<2>());
      if ((at - r.spec.robot_p_kicker).norm() > r.kicker->reach) continue;
      if (last_kick_.count(i) && state.time - last_kick_[i] < r.kicker->recharge_s) continue;
      sim::Kick kick;
      kick.time = state.time;
      kick.speed = r.kicker->speed;
      kick.elevation = r.kicker->elevation;
      kick.robot = r.name;
      std::string error;
      if (!simulation_.ScheduleKick(kick, &error)) throw std::runtime_error("kicker: " + error);
      last_kick_[i] = state.time;
      ++match_kicks_;
    }
  }

  // `match:` a ball entering a goal scores for it and is put back `restart_s` later.
  void JudgeMatch(std::int64_t n) {
    if (!s_.match || !s_.ball.present) return;
    const sim::Vec3 ball = simulation_.state().ball.world_p_ball;
    if (restart_step_ < 0) {
      const auto& goals = s_.world.landmarks.goals;
      for (std::size_t g = 0; g < goals.size(); ++g) {
        if (!EntersGoal(goals[g], match_ball_, ball)) continue;
        ++match_goals_[goals[g].name];
        restart_step_ = n + StepOf(s_.match->restart_s, d_.dt);
        break;
      }
      const std::optional<Eigen::Vector2d>& field = s_.match->field;
      if (restart_step_ < 0 && field &&
          (std::abs(ball.x()) > 0.5 * field->x() + s_.ball.radius ||
           std::abs(ball.y()) > 0.5 * field->y() + s_.ball.radius)) {
        ++match_outs_;
        restart_step_ = n + StepOf(s_.match->restart_s, d_.dt);
      }
    } else if (n >= restart_step_) {
      sim::BallState restart;
      restart.world_p_ball = sim::Vec3(s_.match->restart_at.x(), s_.match->restart_at.y(), s_.ball.radius);
      simulation_.SetBallState(restart);
      ball_.last = restart.world_p_ball;
      restart_step_ = -1;
    }
    match_ball_ = simulation_.state().ball.world_p_ball;
  }

  void MatchMetrics() {
    if (!s_.match) return;
    double total = 0.0;
    for (const scene::GoalLandmark& g : s_.world.landmarks.goals) {
      const double goals = match_goals_.count(g.name) ? match_goals_.at(g.name) : 0.0;
      result_.metrics["match.goals." + g.name] = goals;
      total += goals;
    }
    result_.metrics["match.goals_total"] = total;
    result_.metrics["match.kicks"] = static_cast<double>(match_kicks_);
    result_.metrics["match.outs"] = static_cast<double>(match_outs_);
  }

  // --- The end -------------------------------------------------------------------------------

  // shots.csv's rows and each defender's SCORE_AS.* (scenario.h: Defence).
  void ShotMetrics() {
    if (!s_.ball.shots) return;
    const ShotSchedule& schedule = *s_.ball.shots;
    const scene::GoalLandmark& goal = s_.world.landmarks.goals[schedule.goal];
    double on_target = 0.0, saved = 0.0, goals = 0.0;
    for (std::size_t k = 0; k < shot_scored_.size(); ++k) {
      const Shot& shot = schedule.shots[k];
      ShotRow row;
      row.t = shot.t;
      row.from_x = shot.from.x();
      row.from_y = shot.from.y();
      row.aim_y = shot.aim_y;
      row.speed = shot.speed;
      row.elevation_deg = shot.elevation * core::kRadToDeg;
      row.on_target = OnTarget(s_, goal, shot, schedule.every_s);
      row.outcome = shot_scored_[k] ? "goal" : row.on_target ? "saved" : "off_target";
      on_target += row.on_target ? 1.0 : 0.0;
      saved += row.outcome == "saved" ? 1.0 : 0.0;
      goals += shot_scored_[k] ? 1.0 : 0.0;
      result_.shots.push_back(std::move(row));
    }
    for (const RobotRuntime& r : robots_) {
      if (!r.robot->defends) continue;
      const std::string& p = r.robot->defends->score_as;
      result_.metrics[p + ".shots"] = static_cast<double>(shot_scored_.size());
      result_.metrics[p + ".on_target"] = on_target;
      result_.metrics[p + ".saved"] = saved;
      result_.metrics[p + ".goals"] = goals;
      if (on_target > 0.0) result_.metrics[p + ".save_rate"] = saved / on_target;
    }
  }

  void WriteIdLegend() const {
    if (!(d_.write_frames && s_.frames.ids && frames_)) return;
    const std::string legend = frames_->LegendJson();
    if (legend.empty()) return;
    const std::string path = (fs::path(d_.options->frames_folder) / "ids.json").string();
    errno = 0;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    const bool ok = f != nullptr && std::fwrite(legend.data(), 1, legend.size(), f) == legend.size();
    if (f != nullptr && std::fclose(f) != 0) ThrowOutputWriteError(path);
    if (!ok) ThrowOutputWriteError(path);
  }

  // What the run measured of the robots in `set`, pooled.
  metrics::RobotTotals Pool(const std::vector<const RobotRuntime*>& set) const {
    const sim::SimState& end = simulation_.state();
    metrics::RobotTotals t;
    for (const RobotRuntime* r : set) {
      t.position_error.Append(r->position_error);
      t.heading_error_deg.Append(r->heading_error_deg);
      t.final_position_error = std::max(t.final_position_error, r->final_position_error);
      t.final_heading_error_deg = std::max(t.final_heading_error_deg, r->final_heading_error_deg);
      t.distance += r->distance;
      t.waypoints_reached += r->controller->WaypointsReached();
      if (!r->course.empty()) {
        t.cross_track.Append(r->cross_track);
        t.goal_error = std::max(t.goal_error, (end.robots[r->sim_index].world_T_robot.translation() - r->course.back()).norm());
        t.course_time = std::max(t.course_time, r->done_time.value_or(s_.duration));
        t.courses_done += r->done_time ? 1.0 : 0.0;
      }
      const sim::RobotState& rs = end.robots[r->sim_index];
      const sim::Pose2 odom = r->robot->spec.initial_world_T_robot * rs.odom_T_robot;
      t.odometry_position_error = std::max(t.odometry_position_error, (odom.translation() - rs.world_T_robot.translation()).norm());
      t.odometry_heading_error_deg = std::max(t.odometry_heading_error_deg,
                                              std::abs(sim::WrapAngle(odom.yaw - rs.world_T_robot.yaw)) * core::kRadToDeg);
      t.slip += rs.slip_distance;
    }
    return t;
  }

  void AddRobotMetrics(const std::string& prefix, const std::vector<const RobotRuntime*>& set) {
    if (set.empty()) return;
    metrics::Conditions c;
    for (const RobotRuntime* r : set) c.course = c.course || !r->course.empty();
    const metrics::RobotTotals totals = Pool(set);
    for (const auto& entry : metrics::RobotTable()) {
      if (metrics::Written(entry, s_.metric_groups, c)) result_.metrics[prefix + entry.name] = entry.value(totals);
    }
  }

  // `run_group`: the run.* metrics (written first), else the ball's and the timing.
  void AddRunMetrics(bool run_group) {
    metrics::Conditions c;
    c.ball = s_.ball.present;
    c.camera = !d_.scene.cameras.empty();
    for (const auto& entry : metrics::RunTable()) {
      if ((std::string(entry.group) == "run") != run_group) continue;
      if (metrics::Written(entry, s_.metric_groups, c)) result_.metrics[entry.name] = entry.value(totals_);
    }
  }

  // metrics.json: the runner's (metric_table.h), the scored estimates', the stages'.
  void Metrics() {
    const sim::SimState& end = simulation_.state();
    totals_.duration = s_.duration;
    totals_.steps = static_cast<double>(d_.steps);
    totals_.frames_rendered = result_.frames_rendered;
    totals_.physics_resets = end.warnings.non_finite_resets;
    totals_.ball_max_height = ball_.max_z;
    totals_.ball_travel = ball_.travel;
    totals_.ball_bounces = ball_.bounces;
    totals_.ball_final_speed = end.ball.world_v_ball.norm();
    AddRunMetrics(true);

    std::vector<const RobotRuntime*> all;
    for (const RobotRuntime& r : robots_) all.push_back(&r);
    AddRobotMetrics("", all);
    if (robots_.size() > 1) {
      for (const RobotRuntime& r : robots_) AddRobotMetrics("robot." + r.robot->name + ".", {&r});
    }
    std::map<std::string, double>& m = result_.metrics;
    for (const auto& [name, st] : scored_) AddScoredMetrics(name, st);
    for (const auto& [robot, stats] : robot_scored_) {
      for (const auto& [name, st] : stats) AddScoredMetrics(RobotPrefix(robot) + name, st);
    }
    ShotMetrics();
    MatchMetrics();
    for (const GridScores& g : grids_) {
      g.AddMetrics(&m);
      g.AddRows(&result_.grid);
    }
    for (const ObjectScores& o : objects_) o.AddMetrics(&m);
    for (std::size_t i = 0; i < s_.approach_metrics.size(); ++i) {
      const ApproachMetric& a = s_.approach_metrics[i];
      const sim::Pose2& last = simulation_.state().robots[robots_[a.robot].sim_index].world_T_robot;
      m[a.name + ".final_error_m"] = (last.translation() - a.goal).norm();
      if (std::isfinite(approach_min_[i])) {
        m[a.name + ".min_centre_distance_m"] = approach_min_[i];
        m[a.name + ".min_clearance_m"] = approach_min_[i] - s_.ball.radius - a.reach;
      }
    }
    AddStageMetrics();
    result_.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start_).count();
    totals_.wall_s = result_.wall_seconds;
    AddRunMetrics(false);
  }

  std::string RobotPrefix(int robot) const { return "robot." + robots_[static_cast<std::size_t>(robot)].robot->name + "."; }

  // NAME.* of one scored estimate's statistics (interfaces.h lists them by kind).
  void AddScoredMetrics(const std::string& name, const ScoredStats& st) {
    std::map<std::string, double>& m = result_.metrics;
    if (st.kind == ScoredKind::kObjects) {
      m[name + ".count"] = st.entries;
      m[name + ".detections"] = st.detections;
      return;
    }
    m[name + ".count"] = static_cast<double>(st.position_error.values.size());
    if (st.position_error.values.empty()) return;
    m[name + ".position_error_m.mean"] = st.position_error.Mean();
    m[name + ".position_error_m.p95"] = st.position_error.P95();
    m[name + ".position_error_m.max"] = st.position_error.Max();
    if (st.failure_over_m) {
      m[name + ".failure_rate"] = st.failures / static_cast<double>(st.position_error.values.size());
    }
    if (st.kind == ScoredKind::kPose) {
      m[name + ".heading_error_deg.mean"] = st.heading_error_deg.Mean();
      m[name + ".heading_error_deg.p95"] = st.heading_error_deg.P95();
      m[name + ".heading_error_deg.max"] = st.heading_error_deg.Max();
    }
    if (st.kind == ScoredKind::kBall3d) AddBall3dMetrics(name, st);
  }

  // The stages' own metrics (AddMetrics). One robot: as the stages write them. Several robots:
  // each robot's under robot.R.NAME, and NAME itself is the one robot's value where only one
  // robot writes it, or the mean over the robots that write it (docs/scenarios.md, "Metrics of
  // several robots"); never one robot's value standing for all.
  void AddStageMetrics() {
    std::map<std::string, double>& m = result_.metrics;
    if (robots_.size() == 1) {
      const RobotRuntime& r = robots_.front();
      r.perception->AddMetrics(&m);
      r.estimator->AddMetrics(&m);
      r.controller->AddMetrics(&m);
      return;
    }
    std::map<std::string, std::vector<double>> written;  // NAME -> each writing robot's value
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      const RobotRuntime& r = robots_[i];
      MetricValues own;
      r.perception->AddMetrics(&own);
      r.estimator->AddMetrics(&own);
      r.controller->AddMetrics(&own);
      for (const auto& [name, value] : own) {
        m[RobotPrefix(static_cast<int>(i)) + name] = value;
        written[name].push_back(value);
      }
    }
    for (const auto& [name, values] : written) {
      double sum = 0.0;
      for (const double v : values) sum += v;
      m[name] = sum / static_cast<double>(values.size());
    }
  }

  void AddBall3dMetrics(const std::string& name, const ScoredStats& st) {
    std::map<std::string, double>& m = result_.metrics;
    m[name + ".position_error_3d_m.mean"] = st.position_error_3d.Mean();
    m[name + ".position_error_3d_m.p95"] = st.position_error_3d.P95();
    m[name + ".position_error_3d_m.max"] = st.position_error_3d.Max();
    double squares = 0.0;
    for (const double v : st.position_error_3d.values) squares += v * v;
    m[name + ".rms_3d_m"] = std::sqrt(squares / static_cast<double>(st.position_error_3d.values.size()));
    double relative_sum = 0.0;
    bool all_relative = true;
    for (std::size_t q = 0; q < kRobotFrame; ++q) {
      const std::string quantity = kRobotFrameQuantities[q];
      m[name + ".abs_error." + quantity] = st.abs_error[q].Mean();
      if (st.rel_error_pct[q].values.empty()) {
        all_relative = false;
        continue;
      }
      m[name + ".rel_error_pct." + quantity] = st.rel_error_pct[q].Mean();
      relative_sum += st.rel_error_pct[q].Mean();
    }
    if (all_relative) m[name + ".rel_error_pct.avg"] = relative_sum / static_cast<double>(kRobotFrame);
  }

  void JudgeExpectations() {
    const std::map<std::string, double>& m = result_.metrics;
    for (const Threshold& th : s_.expect) {
      ThresholdResult tr;
      tr.threshold = th;
      const auto it = m.find(th.metric);
      tr.value = it == m.end() ? std::nan("") : it->second;
      tr.passed = it != m.end() && (!th.min || tr.value >= *th.min) && (!th.max || tr.value <= *th.max);
      result_.passed = result_.passed && tr.passed;
      result_.expectations.push_back(tr);
    }
  }

  // The description.
  const Clock::time_point wall_start_;
  const RunDescription d_;
  const Scenario& s_;
  // The state.
  sim::Simulation simulation_;
  std::vector<RobotRuntime> robots_;
  std::vector<OccluderDriver> occluders_;
  std::unique_ptr<FrameSource> frames_;       // none without cameras
  std::vector<Eigen::Isometry3d> poses_;      // the bodies' render poses, scene order
  // The shutter's pose history: the render poses of the last shutter_history_steps_ + 1 steps,
  // the newest (step history_newest_step_) last; the step each body was last placed at.
  std::int64_t shutter_history_steps_ = 0;
  std::deque<std::vector<Eigen::Isometry3d>> pose_history_;
  std::int64_t history_newest_step_ = 0;
  std::vector<std::int64_t> placed_step_;
  std::vector<sim::Vec2> before_;             // robot positions before the physics step
  std::vector<sim::Vec3> ball_history_;       // the ball's centre at every step so far
  BallTrack ball_;
  std::size_t next_ball_placement_ = 1;  // placements[0] is the ball's start
  std::size_t next_event_ = 0;           // into s_.events, sorted by time
  std::vector<bool> shot_scored_;        // per shot taken so far: whether it went in
  sim::Vec3 shot_ball_ = sim::Vec3::Zero();  // the ball after the previous step
  std::map<std::size_t, double> last_kick_;  // per robot with a kicker: the time of its last kick
  std::int64_t match_kicks_ = 0;
  std::int64_t match_outs_ = 0;
  std::map<std::string, double> match_goals_;  // `match:` goals per goal name
  std::int64_t restart_step_ = -1;             // `match:` when the scored ball is put back, or -1
  sim::Vec3 match_ball_ = sim::Vec3::Zero();   // `match:` the ball after the previous step
  std::map<std::string, ScoredStats> scored_;
  std::map<int, std::map<std::string, ScoredStats>> robot_scored_;  // several robots: per robot
  std::vector<GridScores> grids_;  // Scenario::grid_metrics, in order
  std::vector<double> approach_min_;  // Scenario::approach_metrics: the closest approach so far, m
  std::vector<ObjectScores> objects_;  // Scenario::object_metrics, in order
  std::vector<std::vector<sim::Pose2>> occluder_history_;  // with object metrics: per occluder, every step
  std::vector<TruthObject> static_objects_;  // with object metrics: the world's primitives that can hide one
  metrics::RunTotals totals_;
  double next_progress_ = 0.1;  // s, simulated time of the next progress call
  std::int64_t n_ = 0;          // the next step
  bool ended_ = false;          // the last step (n = steps) is done
  RunResult result_;
};

}  // namespace

RunResult RunScenario(const Scenario& s, const RunOptions& options) {
  return ScenarioRun(s, options).Run();
}

struct SteppedRun::Impl {
  Impl(const Scenario& s, const RunOptions& o) : scenario(s), options(o), run(scenario, options) {}
  const Scenario scenario;
  const RunOptions options;
  ScenarioRun run;
  bool finished = false;
};

SteppedRun::SteppedRun(const Scenario& scenario, const RunOptions& options)
    : impl_(std::make_unique<Impl>(scenario, options)) {}
SteppedRun::~SteppedRun() = default;

bool SteppedRun::Step() { return !impl_->finished && impl_->run.Step(); }
bool SteppedRun::ended() const { return impl_->finished || impl_->run.ended(); }
double SteppedRun::time() const { return impl_->run.time(); }
const sim::SimState& SteppedRun::state() const { return impl_->run.state(); }
const RunResult& SteppedRun::so_far() const { return impl_->run.result_so_far(); }
const Scenario& SteppedRun::scenario() const { return impl_->scenario; }

RunResult SteppedRun::Finish() {
  if (impl_->finished) throw std::logic_error("SteppedRun::Finish: the run is already finished");
  impl_->finished = true;
  return impl_->run.Run();
}

}  // namespace omnisim::runner
