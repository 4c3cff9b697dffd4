#include "omnisim/pipelines/gamallo.h"

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"
#include "omnisim/core/param_error.h"
#include "omnisim/localization/gamallo_mcl.h"
#include "omnisim/localization/gamallo_search.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/runner/world_physics.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/vision/ceiling_lights.h"
#include "odometry_history.h"
#include "stage_util.h"

namespace omnisim::pipelines {

namespace {

namespace loc = localization;
using internal::Clock;
using internal::InRange;
using internal::IntInRange;
using internal::OptionsError;
using internal::Ms;
using runner::Estimate;
using runner::EstimatorInput;
using runner::Maker;
using runner::MetricValues;
using runner::PerceptionOutput;
using runner::RobotContext;
using runner::StageSetup;

runner::CameraInfo PickCamera(const std::string& file, const std::string& stage, const std::string& name,
                              const RobotContext& robot) {
  return internal::PickCamera(file, stage, name, robot, "the ceiling camera");
}

// ---------------------------------------------------------------------------------------------
// perception "gamallo_lights"

struct LightsConfig {
  std::string file;
  std::string camera;
  vision::CeilingLightOptions options;
};

class GamalloLightsStage : public runner::Perception {
 public:
  GamalloLightsStage(const LightsConfig& c, const RobotContext& robot)
      : camera_(PickCamera(c.file, "perception", c.camera, robot)), detector_(camera_.model, c.options) {}

  PerceptionOutput Process(const runner::CameraFrame& frame) override {
    PerceptionOutput out;
    out.stamp = frame.stamp;
    out.camera = frame.camera;
    if (frame.camera != camera_.name || frame.image.empty()) return out;
    const auto t0 = Clock::now();
    const vision::CeilingLightDetections found = detector_.Detect(frame.image);
    time_ms_ += Ms(Clock::now() - t0);
    ++frames_;
    GamalloLights lights;
    lights.near_horizon = static_cast<int>(found.near_horizon.size());
    for (const vision::CeilingLight& light : found.lights) {
      lights.pixels.push_back(light.pixel);
      runner::Detection d;
      d.label = "light";
      d.pixel = light.pixel;
      d.sensor_direction = light.sensor_direction.value_or(Eigen::Vector3d::UnitZ());
      d.score = std::min(1.0, light.peak / 255.0);
      out.detections.push_back(d);
    }
    light_count_ += static_cast<double>(lights.pixels.size());
    out.observations = std::move(lights);
    return out;
  }

  void AddMetrics(MetricValues* m) const override {
    (*m)["gamallo.vision.frames"] = frames_;
    (*m)["gamallo.vision.lights.mean"] = frames_ > 0 ? light_count_ / frames_ : 0.0;
    (*m)["gamallo.vision.time_ms.mean"] = frames_ > 0 ? time_ms_ / frames_ : 0.0;
  }

 private:
  runner::CameraInfo camera_;
  vision::CeilingLightDetector detector_;
  int frames_ = 0;
  double light_count_ = 0.0;
  double time_ms_ = 0.0;
};

Maker<runner::Perception> LightsFactory(config::MapReader& p, const StageSetup& setup) {
  LightsConfig c;
  c.file = setup.scenario_file;
  c.camera = p.OptionalString("camera").value_or("");
  vision::CeilingLightOptions& o = c.options;
  o.threshold = InRange(p, "threshold", o.threshold, 0.0, 254.0);
  o.min_area = IntInRange(p, "min_area", o.min_area, 1, 1000000);
  o.max_area = IntInRange(p, "max_area", o.max_area, 1, 1000000);
  o.max_zenith_deg = InRange(p, "max_zenith_deg", o.max_zenith_deg, 1.0, 179.0);
  if (const auto error = o.Validate()) {
    throw OptionsError(p, *error, {{"threshold", "threshold"}, {"min_area", "min_area"}, {"max_area", "max_area"},
                                   {"max_zenith_deg", "max_zenith_deg"}},
                       "gamallo_lights options");
  }
  return [c](const RobotContext& robot) { return std::make_unique<GamalloLightsStage>(c, robot); };
}

// ---------------------------------------------------------------------------------------------
// The free space of a world: its ground's rectangle minus its low obstacles.

constexpr double kObstacleBelow = 2.0;  // m: obstacles whose bottom is lower block the robot

}  // namespace

loc::FreeSpace GamalloFreeSpace(const scene::World& world, double clearance) {
  loc::FreeSpace area;
  bool any_ground = false;
  for (const scene::Primitive& p : world.primitives) {
    if (!p.collides) continue;
    const Eigen::Vector3d c = p.world_T_body.translation();
    const Eigen::Matrix3d r = p.world_T_body.linear();
    // Half extents of the footprint (world x, y) and the vertical span.
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    if (p.shape == scene::Shape::kBox) {
      half = r.cwiseAbs() * (0.5 * p.size);
    } else {
      const double radius = p.size.x();
      const double h = p.shape == scene::Shape::kCylinder ? 0.5 * p.size.z()
                                                          : p.shape == scene::Shape::kSphere ? radius : 0.0;
      half = Eigen::Vector3d(radius, radius, h);
    }
    const double top = c.z() + half.z(), bottom = c.z() - half.z();
    if (top <= runner::kGroundTop) {
      const loc::Vec2 lo = c.head<2>() - half.head<2>(), hi = c.head<2>() + half.head<2>();
      area.min = any_ground ? area.min.cwiseMin(lo) : lo;
      area.max = any_ground ? area.max.cwiseMax(hi) : hi;
      any_ground = true;
      continue;
    }
    if (bottom >= kObstacleBelow) continue;  // a ceiling, a mezzanine: above the robot
    const Eigen::Vector3d x_axis = r * Eigen::Vector3d::UnitX();
    if (p.shape == scene::Shape::kBox && std::abs(x_axis.z()) < 1e-9 &&
        std::abs((r * Eigen::Vector3d::UnitZ()).z() - 1.0) < 1e-9) {
      area.boxes.push_back({c.head<2>(),
                            loc::Vec2(0.5 * p.size.x() + clearance, 0.5 * p.size.y() + clearance),
                            std::atan2(x_axis.y(), x_axis.x())});
    } else if (p.shape == scene::Shape::kBox) {
      area.boxes.push_back({c.head<2>(), half.head<2>() + loc::Vec2(clearance, clearance), 0.0});
    } else {
      area.discs.push_back({c.head<2>(), half.x() + clearance});
    }
  }
  if (any_ground) {
    area.min += loc::Vec2(clearance, clearance);
    area.max -= loc::Vec2(clearance, clearance);
  }
  return area;
}

namespace {

// ---------------------------------------------------------------------------------------------
// localization "gamallo_global" and "gamallo_mcl"

struct GamalloConfig {
  std::string file;
  std::string camera;
  loc::BeaconMap map;
  loc::FreeSpace area;
  double max_zenith = 72.0 * core::kDegToRad;
  loc::MeritOptions merit;
  loc::SearchOptions search;
  bool paper_baseline = false;  // also run the paper's search as published, scored as gamallo.paper
  loc::MclOptions mcl;
  bool use_mcl = false;
};

// A pose estimate more than this from the truth is a failure (docs/results/gamallo.md: the
// failed searches are metres off, the found ones centimetres): NAME.failure_rate, the share of
// the scored images whose position error exceeds it.
constexpr double kFailureOverM = 1.0;  // m

runner::ScoredEstimate Scored(const char* name, double stamp, const loc::Pose2& world_T_robot) {
  runner::ScoredEstimate s{name, stamp, world_T_robot, std::nullopt};
  s.failure_over_m = kFailureOverM;
  return s;
}

class GamalloEstimator : public runner::Estimator {
 public:
  GamalloEstimator(const GamalloConfig& c, const RobotContext& robot)
      : use_mcl_(c.use_mcl), seed_(robot.seed), search_(Make(c, c.search, robot)) {
    if (c.paper_baseline) paper_ = Make(c, loc::SearchOptions{}, robot);
    if (use_mcl_) {
      mcl_.emplace(c.map, search_->evaluator().projector().setup(), c.area, c.merit, c.mcl, robot.seed);
    }
  }

  Estimate Update(const EstimatorInput& in) override {
    odometry_.Add(in.t, in.odometry.odom_T_robot);
    Estimate e;
    for (const PerceptionOutput& p : in.perceptions) {
      const auto* lights = std::any_cast<GamalloLights>(&p.observations);
      if (lights == nullptr) continue;  // another pipeline's or a blank frame's output
      const loc::Pose2 odom_at_frame = odometry_.Nearest(p.stamp);
      const auto t0 = Clock::now();
      const loc::SearchResult result = search_->Search(lights->pixels, seed_ * 1000003u + images_);
      global_ms_ += Ms(Clock::now() - t0);
      ++images_;
      evaluations_ += result.evaluations;
      if (result.symmetric) ++symmetric_;
      if (result.found()) {
        e.scored.push_back(Scored("gamallo.global", p.stamp, result.best.world_T_robot));
        if (!use_mcl_) Fix(result.best.world_T_robot, odom_at_frame);
      }
      if (paper_) {
        const auto t2 = Clock::now();
        const loc::SearchResult paper = paper_->Search(lights->pixels, seed_ * 1000003u + images_);
        paper_ms_ += Ms(Clock::now() - t2);
        if (paper.symmetric) ++paper_symmetric_;
        if (paper.found()) {
          e.scored.push_back(Scored("gamallo.paper", p.stamp, paper.best.world_T_robot));
        }
      }
      if (mcl_) {
        const auto t1 = Clock::now();
        if (mcl_odometry_) mcl_->Predict(loc::Between(*mcl_odometry_, odom_at_frame));
        mcl_odometry_ = odom_at_frame;
        const loc::MclEstimate estimate = mcl_->Update(lights->pixels, result);
        if (estimate.initialised) {
          // The filter's mode, polished on this image like the search's best (refine).
          const loc::Pose2 pose = search_->Polish(estimate.world_T_robot).world_T_robot;
          e.scored.push_back(Scored("gamallo.mcl", p.stamp, pose));
          Fix(pose, odom_at_frame);
        }
        mcl_ms_ += Ms(Clock::now() - t1);
      }
    }
    e.stamp = in.t;
    if (fix_) {
      // The estimate at the frame's stamp, carried to now by the odometry since.
      e.valid = true;
      e.world_T_robot = *fix_ * loc::Between(fix_odometry_, in.odometry.odom_T_robot);
    }
    return e;
  }

  void AddMetrics(MetricValues* m) const override {
    const double n = images_ > 0 ? images_ : 1;
    (*m)["gamallo.global.images"] = images_;
    (*m)["gamallo.global.time_ms.mean"] = global_ms_ / n;
    (*m)["gamallo.global.symmetric_share"] = symmetric_ / n;
    (*m)["gamallo.global.evaluations.mean"] = evaluations_ / n;
    if (use_mcl_) (*m)["gamallo.mcl.time_ms.mean"] = mcl_ms_ / n;
    if (paper_) {
      (*m)["gamallo.paper.time_ms.mean"] = paper_ms_ / n;
      (*m)["gamallo.paper.symmetric_share"] = paper_symmetric_ / n;
    }
  }

 private:
  static std::unique_ptr<loc::GamalloSearch> Make(const GamalloConfig& c, const loc::SearchOptions& options,
                                                   const RobotContext& robot) {
    const runner::CameraInfo camera = PickCamera(c.file, "localization", c.camera, robot);
    loc::CeilingCameraSetup setup;
    setup.camera = camera.model;
    setup.robot_T_sensor = camera.robot_T_sensor;
    setup.max_zenith = c.max_zenith;
    try {
      return std::make_unique<loc::GamalloSearch>(c.map, setup, c.area, c.merit, options);
    } catch (const std::invalid_argument& error) {
      throw config::InputError(c.file, 0, "robots." + robot.robot + ".localization",
                               "camera '" + camera.name + "': " + error.what());
    }
  }

  void Fix(const loc::Pose2& world_T_robot, const loc::Pose2& odom_T_robot) {
    fix_ = world_T_robot;
    fix_odometry_ = odom_T_robot;
  }

  bool use_mcl_;
  std::uint64_t seed_;
  std::unique_ptr<loc::GamalloSearch> search_;
  std::unique_ptr<loc::GamalloSearch> paper_;  // the paper's search as published, or none
  std::optional<loc::GamalloMcl> mcl_;
  // The last seconds of odometry, read at a frame's stamp by the nearest sample (the control
  // ticks are 10 ms apart: a few millimetres at the guide's speed).
  internal::OdometryHistory odometry_{10.0};  // s
  std::optional<loc::Pose2> mcl_odometry_;
  std::optional<loc::Pose2> fix_;
  loc::Pose2 fix_odometry_;
  int images_ = 0;
  int symmetric_ = 0;
  double evaluations_ = 0.0;
  double global_ms_ = 0.0;
  double mcl_ms_ = 0.0;
  double paper_ms_ = 0.0;
  int paper_symmetric_ = 0;
};

Maker<runner::Estimator> GamalloFactory(config::MapReader& p, const StageSetup& setup, bool use_mcl) {
  GamalloConfig c;
  c.file = setup.scenario_file;
  c.use_mcl = use_mcl;
  if (p.Has("beacons")) {
    throw p.Error("beacons", "is no longer read: the beacon map is the world's lights (its "
                             "light and light_table elements); remove the key");
  }
  c.map = BeaconMapFromWorld(internal::WorldOf(setup), setup.world_file);
  c.camera = p.OptionalString("camera").value_or("");
  const double clearance = InRange(p, "clearance", 0.35, 0.0, 5.0);
  c.area = GamalloFreeSpace(internal::WorldOf(setup), clearance);
  if (const std::optional<core::ParamError> error = c.area.Validate()) {
    throw p.Error("clearance",
                  "the world '" + setup.world_file + "' leaves no free space: " + error->Message());
  }
  c.max_zenith = InRange(p, "max_zenith_deg", 72.0, 1.0, 89.0) * core::kDegToRad;
  c.merit.threshold_px = InRange(p, "threshold_px", c.merit.threshold_px, 0.1, 1000.0);
  loc::SearchOptions& s = c.search;
  s.grid_step = InRange(p, "grid_step", s.grid_step, 0.1, 100.0);
  s.grid_heading_step_deg = InRange(p, "grid_heading_step_deg", s.grid_heading_step_deg, 1.0, 360.0);
  s.particles = IntInRange(p, "particles", s.particles, 1, 100000);
  s.iterations = IntInRange(p, "iterations", s.iterations, 0, 100);
  s.position_noise = InRange(p, "position_noise", s.position_noise, 0.0, 10.0);
  s.heading_noise_deg = InRange(p, "heading_noise_deg", s.heading_noise_deg, 0.0, 180.0);
  s.refine = p.OptionalBool("refine").value_or(s.refine);
  s.refine_tilt = p.OptionalBool("refine_tilt").value_or(s.refine_tilt);
  s.tilt_prior_deg = InRange(p, "tilt_prior_deg", s.tilt_prior_deg, 0.01, 10.0);
  s.seed_detections = IntInRange(p, "seed_detections", s.seed_detections, 0, 100);
  c.paper_baseline = p.OptionalBool("paper_baseline").value_or(false);
  if (const std::optional<core::ParamError> error = s.Validate()) {
    // Each option the stage reads has the option's name as its key.
    static const std::map<std::string, std::string> read = [] {
      std::map<std::string, std::string> keys;
      for (const char* k : {"grid_step", "grid_heading_step_deg", "particles", "iterations", "position_noise",
                            "heading_noise_deg", "tilt_prior_deg", "seed_detections"}) {
        keys[k] = k;
      }
      return keys;
    }();
    throw OptionsError(p, *error, read, "search options");
  }
  if (use_mcl) {
    loc::MclOptions& m = c.mcl;
    m.particles = IntInRange(p, "mcl_particles", m.particles, 10, 1000000);
    m.sigma_px = InRange(p, "sigma_px", m.sigma_px, 0.01, 100.0);
    m.outlier_share = InRange(p, "outlier_share", m.outlier_share, 1e-6, 0.999);
    m.likelihood_exponent = InRange(p, "likelihood_exponent", m.likelihood_exponent, 1e-3, 1.0);
    m.reset_share = InRange(p, "reset_share", m.reset_share, 0.0, 0.99);
    if (const std::optional<core::ParamError> error = m.Validate()) {
      static const std::map<std::string, std::string> read = {
          {"particles", "mcl_particles"}, {"sigma_px", "sigma_px"}, {"outlier_share", "outlier_share"},
          {"likelihood_exponent", "likelihood_exponent"}, {"reset_share", "reset_share"}};
      throw OptionsError(p, *error, read, "mcl options");
    }
  }
  return [c](const RobotContext& robot) { return std::make_unique<GamalloEstimator>(c, robot); };
}

void AddScored(std::vector<std::string>* names, const std::string& prefix) {
  names->push_back(prefix + ".count");
  names->push_back(prefix + ".failure_rate");
  for (const char* q : {"position_error_m", "heading_error_deg"}) {
    for (const char* stat : {"mean", "p95", "max"}) names->push_back(prefix + "." + q + "." + stat);
  }
}

}  // namespace

const std::vector<std::string>& GamalloPerceptionMetrics() {
  static const std::vector<std::string> names = {"gamallo.vision.frames", "gamallo.vision.lights.mean",
                                                 "gamallo.vision.time_ms.mean"};
  return names;
}

const std::vector<std::string>& GamalloGlobalMetrics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"gamallo.global.images", "gamallo.global.time_ms.mean",
                                  "gamallo.global.symmetric_share", "gamallo.global.evaluations.mean",
                                  "gamallo.paper.time_ms.mean", "gamallo.paper.symmetric_share"};
    AddScored(&n, "gamallo.global");
    AddScored(&n, "gamallo.paper");
    return n;
  }();
  return names;
}

const std::vector<std::string>& GamalloMclMetrics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = GamalloGlobalMetrics();
    n.push_back("gamallo.mcl.time_ms.mean");
    AddScored(&n, "gamallo.mcl");
    return n;
  }();
  return names;
}

void AddGamallo(runner::Registry* registry) {
  registry->AddPerception("gamallo_lights",
                          {"Gamallo et al.: ceiling lights in the upward fisheye (threshold, "
                           "components, sub-pixel centroids, horizon rule)",
                           LightsFactory, GamalloPerceptionMetrics(), false});
  registry->AddEstimator(
      "gamallo_global",
      {"Gamallo et al.: the merit function's particle search from scratch on every image",
       [](config::MapReader& p, const StageSetup& s) { return GamalloFactory(p, s, false); },
       GamalloGlobalMetrics(), false});
  registry->AddEstimator(
      "gamallo_mcl",
      {"beyond Gamallo et al.: Monte Carlo localization on the lights with odometry, beside the "
       "paper's search",
       [](config::MapReader& p, const StageSetup& s) { return GamalloFactory(p, s, true); },
       GamalloMclMetrics(), false});
}

}  // namespace omnisim::pipelines
