#include "omnisim/runner/run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "omnisim/render/renderer.h"
#include "omnisim/runner/world_physics.h"
#include "omnisim/scene/scene.h"
#include "omnisim/sim/random.h"

namespace omnisim::runner {

const std::vector<std::string> kEstimateQuantities = {"x", "y", "yaw", "ball_x", "ball_y", "ball_z"};

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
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
  // Renders scene camera `camera` with the bodies at `poses`; fills `truth` when not null.
  virtual cv::Mat Render(std::size_t camera, const std::vector<Eigen::Isometry3d>& poses,
                         std::uint64_t frame, GroundTruthImages* truth) = 0;
  // The id legend of the id images (render::IdLegend::ToJson); "" without a renderer.
  virtual std::string LegendJson() const { return ""; }
};

class RendererFrameSource : public FrameSource {
 public:
  RendererFrameSource(const scene::Scene& scene, const render::RenderOptions& options)
      : renderer_(scene, options) {}
  std::string LegendJson() const override { return renderer_.legend().ToJson(); }
  cv::Mat Render(std::size_t camera, const std::vector<Eigen::Isometry3d>& poses,
                 std::uint64_t frame, GroundTruthImages* truth) override {
    render::OutputSelection selection;
    selection.colour = true;
    selection.ids = truth != nullptr;
    selection.distance = truth != nullptr;
    renderer_.Render(camera, poses, &outputs_, selection, frame);
    if (truth) {
      truth->ids = outputs_.ids.clone();
      truth->distance = outputs_.distance.clone();
    }
    return outputs_.colour.clone();
  }

 private:
  render::Renderer renderer_;
  render::RenderOutputs outputs_;
};

class BlankFrameSource : public FrameSource {
 public:
  cv::Mat Render(std::size_t, const std::vector<Eigen::Isometry3d>&, std::uint64_t,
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
// Statistics.

struct Stats {
  std::vector<double> values;
  void Add(double v) { values.push_back(v); }
  double Mean() const {
    if (values.empty()) return 0.0;
    double sum = 0.0;
    for (double v : values) sum += v;
    return sum / static_cast<double>(values.size());
  }
  double Max() const {
    double m = 0.0;
    for (double v : values) m = std::max(m, v);
    return m;
  }
  // Nearest rank: the smallest value with at least 95 % of the samples at or below it.
  double P95() const {
    if (values.empty()) return 0.0;
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(sorted.size())));
    return sorted[std::max<std::size_t>(rank, 1) - 1];
  }
  void Append(const Stats& other) {
    values.insert(values.end(), other.values.begin(), other.values.end());
  }
};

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

// ---------------------------------------------------------------------------------------------

struct CameraRuntime {
  std::size_t scene_index = 0;
  const CameraMount* mount = nullptr;
  std::shared_ptr<const optics::Camera> model;
  std::uint64_t next_index = 0;
  std::int64_t next_step = 0;
};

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
  Stats position_error, heading_error_deg, cross_track;
  double final_position_error = 0.0, final_heading_error_deg = 0.0;
  double distance = 0.0;
  std::optional<double> done_time;
  // The truth at every step so far (for scoring estimates at their stamps).
  std::vector<sim::Pose2> history;
  std::size_t next_placement = 1;  // placements[0] is the start pose
};

// The errors of an estimator's scored estimates (interfaces.h: ScoredEstimate) of one name.
struct ScoredStats {
  bool pose = false;  // pose entries (else ball entries)
  Stats position_error, heading_error_deg;
};

Eigen::Isometry3d RenderPose(const sim::RobotState& r) {
  // The camera-mount swing tilts the whole (rigid) robot about its base: roll about robot x,
  // then pitch about robot y (R = Ry(pitch) Rx(roll), as in docs/scenes.md).
  Eigen::Isometry3d pose = r.world_T_robot.ToIsometry3();
  pose.rotate(Eigen::AngleAxisd(r.mount_pitch, Eigen::Vector3d::UnitY()));
  pose.rotate(Eigen::AngleAxisd(r.mount_roll, Eigen::Vector3d::UnitX()));
  return pose;
}

}  // namespace

RunResult RunScenario(const Scenario& s, const RunOptions& options) {
  const auto wall_start = Clock::now();
  RunResult result;
  result.scenario = s.name;
  result.seed = s.seed;
  const double dt = s.time_step;

  // --- Physics -----------------------------------------------------------------------------
  sim::SimModel model;
  model.world = s.physics_world;
  model.ball.radius = s.ball.radius;
  model.time_step = dt;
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
  sim::Simulation simulation(model, s.seed);
  if (s.ball.present && s.ball.velocity.squaredNorm() > 0.0) {
    sim::BallState ball = simulation.state().ball;
    ball.world_v_ball = s.ball.velocity;
    simulation.SetBallState(ball);
  }
  if (s.ball.present) {
    for (const sim::Kick& kick : s.ball.kicks) {
      std::string error;
      if (!simulation.ScheduleKick(kick, &error)) throw std::runtime_error("kick: " + error);
    }
  }

  // --- Names -------------------------------------------------------------------------------
  for (const ScenarioRobot& r : s.robots) result.entities.push_back(r.name);
  for (const Occluder& o : s.occluders) result.entities.push_back(o.name);
  const int ball_entity = s.ball.present ? static_cast<int>(result.entities.size()) : -1;
  if (s.ball.present) result.entities.push_back("ball");

  // --- Rendering: the world, every robot's body, the ball, every mounted camera -------------
  scene::Scene scene;
  scene.world = s.world;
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

  std::vector<RobotRuntime> robots(s.robots.size());
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const ScenarioRobot& r = s.robots[i];
    RobotRuntime& rt = robots[i];
    rt.robot = &r;
    rt.sim_index = i;
    rt.context.robot = r.name;
    rt.context.drive = r.spec.drive;
    rt.context.limits = r.spec.limits;
    rt.context.known_world_T_robot_start = r.spec.initial_world_T_robot;
    rt.context.control_period = 1.0 / r.control_rate_hz;
    for (const CameraMount& m : r.cameras) {
      CameraRuntime cam;
      cam.scene_index = scene.cameras.size();
      cam.mount = &m;
      cam.model = std::make_shared<const optics::Camera>(m.camera->camera);
      cam.next_step = StepOf(m.phase_s, dt);
      rt.cameras.push_back(cam);
      rt.context.cameras.push_back(CameraInfo{m.name, cam.model, m.robot_T_sensor, m.rate_hz});
      scene.cameras.push_back(scene::SceneCamera{r.name + "." + m.name, m.file, m.camera->camera,
                                                 m.camera->sensor, r.name, m.robot_T_sensor});
    }
    rt.latency_steps = StepOf(r.processing_time, dt);
    rt.perception = r.perception.make(rt.context);
    rt.estimator = r.localization.make(rt.context);
    rt.controller = r.controller.make(rt.context);
    rt.course = rt.controller->Course();
    result.courses.push_back(rt.course);
    result.estimated_paths.emplace_back();
  }

  std::unique_ptr<FrameSource> frames;
  if (!scene.cameras.empty()) {
    if (options.frame_mode == FrameMode::kRender) {
      render::RenderOptions ro;
      ro.supersampling = s.render.supersampling;
      ro.texels_per_pixel = s.render.texels_per_pixel;
      ro.face_size = s.render.face_size;
      ro.face_bands = s.render.face_bands;
      ro.noise_seed = sim::DeriveSeed(s.seed, 1u << 20);
      frames = std::make_unique<RendererFrameSource>(scene, ro);
    } else {
      frames = std::make_unique<BlankFrameSource>();
    }
  }
  const bool write_frames = s.frames.every > 0 && !options.frames_folder.empty();
  if (write_frames) fs::create_directories(options.frames_folder);

  std::vector<OccluderDriver> occluders;
  for (std::size_t i = 0; i < s.occluders.size(); ++i) {
    const std::string& followed = s.occluders[i].motion.follow;
    occluders.emplace_back(s.occluders[i], sim::DeriveSeed(s.seed, (1u << 16) + i),
                           followed.empty() ? 0 : simulation.FindRobot(followed).value());
  }
  const std::int64_t occluder_period = std::max<std::int64_t>(1, StepOf(0.01, dt));

  // --- The loop ----------------------------------------------------------------------------
  const std::int64_t steps = StepOf(s.duration, dt);
  const std::int64_t output_every = std::max<std::int64_t>(1, StepOf(s.output_interval, dt));
  Stats render_ms, perception_ms;
  double physics_ms = 0.0;
  double ball_max_z = s.ball.position.z(), ball_travel = 0.0;
  int ball_bounces = 0;
  bool ball_falling = false;
  sim::Vec3 ball_last = simulation.state().ball.world_p_ball;
  double next_progress = 0.1;
  std::vector<Eigen::Isometry3d> poses(scene.bodies.size(), Eigen::Isometry3d::Identity());
  const std::size_t n_bots = s.robots.size() + s.occluders.size();
  std::vector<sim::Vec2> before(robots.size());
  std::vector<sim::Vec2> ball_history;
  std::map<std::string, ScoredStats> scored;
  const auto score = [&](const RobotRuntime& rt, const ScoredEstimate& e, std::int64_t now) {
    if (e.world_T_robot.has_value() == e.world_p_ball.has_value()) {
      throw std::logic_error("scored estimate '" + e.name + "' of robot '" + rt.robot->name +
                             "' must hold either a pose or a ball position");
    }
    if (!(std::isfinite(e.stamp) && e.stamp <= static_cast<double>(now) * dt + 1e-9)) {
      throw std::logic_error("scored estimate '" + e.name + "' of robot '" + rt.robot->name +
                             "' has a stamp in the future");
    }
    const std::size_t k = static_cast<std::size_t>(std::max<std::int64_t>(0, StepOf(e.stamp, dt)));
    auto [it, added] = scored.try_emplace(e.name);
    ScoredStats& st = it->second;
    if (added) st.pose = e.world_T_robot.has_value();
    if (st.pose != e.world_T_robot.has_value()) {
      throw std::logic_error("scored estimate '" + e.name + "' mixes poses and ball positions");
    }
    ScoredRow row;
    row.t = e.stamp;
    row.robot = static_cast<int>(&rt - robots.data());
    row.name = e.name;
    if (e.world_T_robot) {
      const sim::Pose2& truth = rt.history[k];
      row.x = e.world_T_robot->x;
      row.y = e.world_T_robot->y;
      row.yaw = e.world_T_robot->yaw;
      row.truth_x = truth.x;
      row.truth_y = truth.y;
      row.truth_yaw = truth.yaw;
      row.position_error = (e.world_T_robot->translation() - truth.translation()).norm();
      row.heading_error = std::abs(sim::WrapAngle(e.world_T_robot->yaw - truth.yaw)) * kRadToDeg;
      st.heading_error_deg.Add(row.heading_error);
    } else if (s.ball.present) {
      row.x = e.world_p_ball->x();
      row.y = e.world_p_ball->y();
      row.truth_x = ball_history[k].x();
      row.truth_y = ball_history[k].y();
      row.position_error = (*e.world_p_ball - ball_history[k]).norm();
    } else {
      return;
    }
    st.position_error.Add(row.position_error);
    result.scored.push_back(std::move(row));
  };

  for (std::int64_t n = 0;; ++n) {
    for (RobotRuntime& rt : robots) {
      const ScenarioRobot& r = *rt.robot;
      if (rt.next_placement < r.placements.size() &&
          StepOf(static_cast<double>(rt.next_placement) * r.placement_period, dt) <= n) {
        simulation.PlaceRobot(rt.sim_index, r.placements[rt.next_placement++]);
      }
    }
    const sim::SimState& state = simulation.state();
    const double t = static_cast<double>(n) * dt;

    // 1. Truth.
    if (n % output_every == 0) {
      for (std::size_t i = 0; i < n_bots; ++i) {
        const sim::RobotState& r = state.robots[i];
        result.truth.push_back(TruthRow{t, static_cast<int>(i), r.world_T_robot.x, r.world_T_robot.y,
                                        0.0, r.mount_roll, r.mount_pitch, r.world_T_robot.yaw});
      }
      if (ball_entity >= 0) {
        const sim::Vec3& b = state.ball.world_p_ball;
        result.truth.push_back(TruthRow{t, ball_entity, b.x(), b.y(), b.z(), 0.0, 0.0, 0.0});
      }
    }
    for (RobotRuntime& rt : robots) rt.history.push_back(state.robots[rt.sim_index].world_T_robot);
    ball_history.push_back(state.ball.world_p_ball.head<2>());
    if (n == steps) break;

    // 2. Camera frames.
    bool poses_ready = false;
    for (RobotRuntime& rt : robots) {
      for (CameraRuntime& cam : rt.cameras) {
        if (cam.next_step > n) continue;
        if (!poses_ready) {
          for (std::size_t i = 0; i < n_bots; ++i) poses[i] = RenderPose(state.robots[i]);
          if (s.ball.present) {
            poses[n_bots] = Eigen::Isometry3d::Identity();
            poses[n_bots].translation() = state.ball.world_p_ball;
          }
          poses_ready = true;
        }
        const bool write = write_frames && cam.next_index % static_cast<std::uint64_t>(s.frames.every) == 0;
        GroundTruthImages truth;
        const auto r0 = Clock::now();
        CameraFrame frame;
        frame.image = frames->Render(cam.scene_index, poses,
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
        render_ms.Add(Ms(r1 - r0));
        perception_ms.Add(Ms(r2 - r1));
        ++result.frames_rendered;
        rt.pending.push_back(Pending{n + rt.latency_steps, std::move(out)});
        if (write && !frame.image.empty()) {
          char stem[64];
          std::snprintf(stem, sizeof stem, "_%06llu", static_cast<unsigned long long>(cam.next_index));
          const std::string base =
              (fs::path(options.frames_folder) / (rt.robot->name + "." + cam.mount->name + stem)).string();
          if (!cv::imwrite(base + ".png", frame.image) ||
              (!truth.ids.empty() && !cv::imwrite(base + "_ids.png", truth.ids))) {
            throw std::runtime_error("cannot write the frame " + base + ".png");
          }
          ++result.frames_written;
        }
        ++cam.next_index;
        cam.next_step = StepOf(cam.mount->phase_s + static_cast<double>(cam.next_index) /
                                                        cam.mount->rate_hz,
                               dt);
      }
    }

    // 3. Control.
    for (std::size_t i = 0; i < robots.size(); ++i) {
      RobotRuntime& rt = robots[i];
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
      for (const ScoredEstimate& e : estimate.scored) score(rt, e, n);
      const sim::Pose2& truth = rs.world_T_robot;
      if (estimate.valid) {
        const double age = t - estimate.stamp;
        const sim::Pose2& e = estimate.world_T_robot;
        const int ri = static_cast<int>(i);
        result.estimates.push_back(EstimateRow{t, ri, 0, e.x, truth.x, e.x - truth.x, age});
        result.estimates.push_back(EstimateRow{t, ri, 1, e.y, truth.y, e.y - truth.y, age});
        result.estimates.push_back(
            EstimateRow{t, ri, 2, e.yaw, truth.yaw, sim::WrapAngle(e.yaw - truth.yaw), age});
        if (estimate.world_p_ball && s.ball.present) {
          const sim::Vec3& b = state.ball.world_p_ball;
          const Eigen::Vector3d& eb = *estimate.world_p_ball;
          for (int k = 0; k < 3; ++k) {
            result.estimates.push_back(EstimateRow{t, ri, 3 + k, eb[k], b[k], eb[k] - b[k], age});
          }
        }
        rt.final_position_error = (e.translation() - truth.translation()).norm();
        rt.final_heading_error_deg = std::abs(sim::WrapAngle(e.yaw - truth.yaw)) * kRadToDeg;
        rt.position_error.Add(rt.final_position_error);
        rt.heading_error_deg.Add(rt.final_heading_error_deg);
        result.estimated_paths[i].push_back(e.translation());
      }
      ControllerInput ci;
      ci.t = t;
      ci.estimate = estimate;
      simulation.SetCommand(rt.sim_index, rt.controller->Command(ci));
      if (!rt.done_time && rt.controller->Done()) rt.done_time = t;
      if (!rt.course.empty()) rt.cross_track.Add(DistanceToPolyline(truth.translation(), rt.course));
      ++rt.next_control_tick;
      rt.next_control_step =
          StepOf(static_cast<double>(rt.next_control_tick) / rt.robot->control_rate_hz, dt);
    }
    if (n % occluder_period == 0) {
      for (std::size_t i = 0; i < occluders.size(); ++i) {
        const std::size_t k = s.robots.size() + i;
        simulation.SetCommand(k, occluders[i].Command(state.robots[k].world_T_robot, state));
      }
    }

    // 4. Physics.
    for (std::size_t i = 0; i < robots.size(); ++i) before[i] = state.robots[i].world_T_robot.translation();
    const auto p0 = Clock::now();
    simulation.Step();
    physics_ms += Ms(Clock::now() - p0);
    const sim::SimState& after = simulation.state();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      robots[i].distance += (after.robots[i].world_T_robot.translation() - before[i]).norm();
    }
    if (s.ball.present) {
      const sim::BallState& b = after.ball;
      ball_max_z = std::max(ball_max_z, b.world_p_ball.z());
      ball_travel += (b.world_p_ball.head<2>() - ball_last.head<2>()).norm();
      ball_last = b.world_p_ball;
      const bool near_floor = b.world_p_ball.z() < s.ball.radius + 0.02;
      if (b.world_v_ball.z() < -0.2) ball_falling = true;
      if (ball_falling && near_floor && b.world_v_ball.z() > 0.0) {
        ++ball_bounces;
        ball_falling = false;
      }
    }
    if (options.on_step) options.on_step(after);
    if (options.progress && after.time >= next_progress) {
      options.progress(after.time, std::chrono::duration<double>(Clock::now() - wall_start).count());
      next_progress += 0.1;
    }
  }

  if (write_frames && s.frames.ids && frames) {
    const std::string legend = frames->LegendJson();
    if (!legend.empty()) {
      const std::string path = (fs::path(options.frames_folder) / "ids.json").string();
      std::FILE* f = std::fopen(path.c_str(), "wb");
      const bool ok = f != nullptr && std::fwrite(legend.data(), 1, legend.size(), f) == legend.size();
      if (f != nullptr && std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
      if (!ok) throw std::runtime_error("cannot write " + path);
    }
  }

  // --- Scores ------------------------------------------------------------------------------
  const sim::SimState& end = simulation.state();
  std::map<std::string, double>& m = result.metrics;
  const auto has = [&](const char* group) {
    return std::find(s.metric_groups.begin(), s.metric_groups.end(), group) != s.metric_groups.end();
  };
  m["run.duration_s"] = s.duration;
  m["run.steps"] = static_cast<double>(steps);
  m["run.frames_rendered"] = result.frames_rendered;
  m["run.physics_resets"] = end.warnings.non_finite_resets;

  auto robot_metrics = [&](const std::string& prefix, const std::vector<const RobotRuntime*>& set) {
    if (set.empty()) return;
    if (has("localization")) {
      Stats pos, head;
      double pos_final = 0.0, head_final = 0.0;
      for (const RobotRuntime* r : set) {
        pos.Append(r->position_error);
        head.Append(r->heading_error_deg);
        pos_final = std::max(pos_final, r->final_position_error);
        head_final = std::max(head_final, r->final_heading_error_deg);
      }
      m[prefix + "localization.position_error_m.mean"] = pos.Mean();
      m[prefix + "localization.position_error_m.p95"] = pos.P95();
      m[prefix + "localization.position_error_m.max"] = pos.Max();
      m[prefix + "localization.position_error_m.final"] = pos_final;
      m[prefix + "localization.heading_error_deg.mean"] = head.Mean();
      m[prefix + "localization.heading_error_deg.p95"] = head.P95();
      m[prefix + "localization.heading_error_deg.max"] = head.Max();
      m[prefix + "localization.heading_error_deg.final"] = head_final;
    }
    if (has("control")) {
      double distance = 0.0, reached = 0.0;
      bool any_course = false;
      Stats cross;
      double goal = 0.0, course_time = 0.0, done = 0.0;
      for (const RobotRuntime* r : set) {
        distance += r->distance;
        reached += r->controller->WaypointsReached();
        if (r->course.empty()) continue;
        any_course = true;
        cross.Append(r->cross_track);
        goal = std::max(goal, (end.robots[r->sim_index].world_T_robot.translation() - r->course.back()).norm());
        course_time = std::max(course_time, r->done_time.value_or(s.duration));
        done += r->done_time ? 1.0 : 0.0;
      }
      m[prefix + "control.distance_m"] = distance;
      m[prefix + "control.waypoints_reached"] = reached;
      if (any_course) {
        m[prefix + "control.goal_error_m"] = goal;
        m[prefix + "control.cross_track_error_m.mean"] = cross.Mean();
        m[prefix + "control.cross_track_error_m.max"] = cross.Max();
        m[prefix + "control.course_time_s"] = course_time;
        m[prefix + "control.courses_done"] = done;
      }
    }
    if (has("odometry")) {
      double pos = 0.0, head = 0.0, slip = 0.0;
      for (const RobotRuntime* r : set) {
        const sim::RobotState& rs = end.robots[r->sim_index];
        const sim::Pose2 odom = r->robot->spec.initial_world_T_robot * rs.odom_T_robot;
        pos = std::max(pos, (odom.translation() - rs.world_T_robot.translation()).norm());
        head = std::max(head, std::abs(sim::WrapAngle(odom.yaw - rs.world_T_robot.yaw)) * kRadToDeg);
        slip += rs.slip_distance;
      }
      m[prefix + "odometry.position_error_m.final"] = pos;
      m[prefix + "odometry.heading_error_deg.final"] = head;
      m[prefix + "odometry.slip_m"] = slip;
    }
  };
  std::vector<const RobotRuntime*> all;
  for (const RobotRuntime& r : robots) all.push_back(&r);
  robot_metrics("", all);
  if (robots.size() > 1) {
    for (const RobotRuntime& r : robots) robot_metrics("robot." + r.robot->name + ".", {&r});
  }
  for (const auto& [name, st] : scored) {
    m[name + ".count"] = static_cast<double>(st.position_error.values.size());
    if (st.position_error.values.empty()) continue;
    m[name + ".position_error_m.mean"] = st.position_error.Mean();
    m[name + ".position_error_m.p95"] = st.position_error.P95();
    m[name + ".position_error_m.max"] = st.position_error.Max();
    if (!st.pose) continue;
    m[name + ".heading_error_deg.mean"] = st.heading_error_deg.Mean();
    m[name + ".heading_error_deg.p95"] = st.heading_error_deg.P95();
    m[name + ".heading_error_deg.max"] = st.heading_error_deg.Max();
  }
  for (const RobotRuntime& r : robots) {
    r.perception->AddMetrics(&m);
    r.estimator->AddMetrics(&m);
    r.controller->AddMetrics(&m);
  }
  if (has("ball") && s.ball.present) {
    m["ball.max_height_m"] = ball_max_z;
    m["ball.travel_m"] = ball_travel;
    m["ball.bounces"] = ball_bounces;
    m["ball.final_speed_mps"] = end.ball.world_v_ball.norm();
  }
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (has("timing")) {
    m["timing.wall_s"] = result.wall_seconds;
    m["timing.realtime_factor"] = s.duration / std::max(result.wall_seconds, 1e-9);
    m["timing.physics_us_per_step"] = 1000.0 * physics_ms / static_cast<double>(std::max<std::int64_t>(steps, 1));
    if (!scene.cameras.empty()) {
      m["timing.render_ms.mean"] = render_ms.Mean();
      m["timing.render_ms.max"] = render_ms.Max();
      m["timing.perception_ms.mean"] = perception_ms.Mean();
    }
  }

  for (const Threshold& th : s.expect) {
    ThresholdResult tr;
    tr.threshold = th;
    const auto it = m.find(th.metric);
    tr.value = it == m.end() ? std::nan("") : it->second;
    tr.passed = it != m.end() && (!th.min || tr.value >= *th.min) && (!th.max || tr.value <= *th.max);
    result.passed = result.passed && tr.passed;
    result.expectations.push_back(tr);
  }
  return result;
}

}  // namespace omnisim::runner
