#include "runner_test_util.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/pipelines/pipelines.h"
#include "omnisim/runner/builtins.h"
#include "omnisim/sim/random.h"

namespace {
// The shipped scenarios name the seed papers' stages: register them as the program does.
[[maybe_unused]] const bool kPipelinesRegistered = [] {
  omnisim::pipelines::AddPipelines(&omnisim::runner::Registry::Default());
  return true;
}();
}  // namespace

namespace omnisim::runner::testing {
namespace {

namespace fs = std::filesystem;

class PerfectEstimator : public Estimator {
 public:
  PerfectEstimator(std::shared_ptr<TruthLog> log, const RobotContext& robot, bool frames,
                   double noise_m)
      : log_(std::move(log)),
        robot_(robot.robot),
        frames_(frames),
        noise_m_(noise_m),
        rng_(sim::DeriveSeed(99, robot.robot.size())) {}

  Estimate Update(const EstimatorInput& input) override {
    if (frames_) {
      for (const PerceptionOutput& p : input.perceptions) latest_ = std::max(latest_, p.stamp);
    } else {
      latest_ = input.t;
    }
    Estimate e;
    e.valid = true;
    e.stamp = latest_;
    e.world_T_robot = log_->At(robot_, latest_);
    if (noise_m_ > 0.0) {
      e.world_T_robot.x += noise_m_ * rng_.Normal();
      e.world_T_robot.y += noise_m_ * rng_.Normal();
    }
    return e;
  }

 private:
  std::shared_ptr<TruthLog> log_;
  std::string robot_;
  bool frames_;
  double noise_m_;
  sim::Rng rng_;
  double latest_ = 0.0;
};

class RecordingEstimator : public Estimator {
 public:
  RecordingEstimator(std::shared_ptr<std::string> out, const RobotContext& robot)
      : out_(std::move(out)), odometry_(robot.known_world_T_robot_start) {}

  Estimate Update(const EstimatorInput& in) override {
    char buf[128];
    auto add = [&](double v) {
      std::snprintf(buf, sizeof buf, "%.17g ", v);
      *out_ += buf;
    };
    add(in.t);
    const OdometryReading& o = in.odometry;
    for (double v : {o.stamp, o.command_robot.vx, o.command_robot.vy, o.command_robot.omega,
                     o.wheel_twist_robot.vx, o.wheel_twist_robot.vy, o.wheel_twist_robot.omega,
                     o.odom_T_robot.x, o.odom_T_robot.y, o.odom_T_robot.yaw}) {
      add(v);
    }
    for (Eigen::Index i = 0; i < o.wheel_angles.size(); ++i) add(o.wheel_angles[i]);
    for (const PerceptionOutput& p : in.perceptions) {
      add(p.stamp);
      *out_ += p.camera + " " + std::to_string(p.detections.size()) + " ";
    }
    *out_ += "\n";
    return odometry_.Update(in);
  }

 private:
  std::shared_ptr<std::string> out_;
  OdometryEstimator odometry_;
};

// A minimal reader for the JSON the runner writes.
class Json {
 public:
  explicit Json(const std::string& text) : s_(text) {}
  bool ok() const { return ok_; }

  MetricsFile Parse() {
    MetricsFile f;
    Expect('{');
    while (ok_) {
      const std::string key = String();
      Expect(':');
      if (key == "scenario") {
        f.scenario = String();
      } else if (key == "seed") {
        f.seed = static_cast<long long>(Number());
      } else if (key == "belief") {
        f.belief = String();
      } else if (key == "metrics") {
        Expect('{');
        if (Peek() == '}') {
          ++i_;
        } else {
          while (ok_) {
            const std::string name = String();
            Expect(':');
            f.metrics[name] = Number();
            if (Peek() == ',') {
              ++i_;
              continue;
            }
            Expect('}');
            break;
          }
        }
      } else {
        Fail("unexpected key " + key);
      }
      if (Peek() == ',') {
        ++i_;
        continue;
      }
      Expect('}');
      break;
    }
    Skip();
    if (i_ != s_.size()) Fail("text after the object");
    return f;
  }

 private:
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  char Peek() {
    Skip();
    return i_ < s_.size() ? s_[i_] : '\0';
  }
  void Fail(const std::string& why) {
    if (ok_) ADD_FAILURE() << "metrics.json: " << why << " at offset " << i_;
    ok_ = false;
  }
  void Expect(char c) {
    if (Peek() != c) {
      Fail(std::string("expected '") + c + "'");
      return;
    }
    ++i_;
  }
  std::string String() {
    Expect('"');
    std::string out;
    while (ok_ && i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') ++i_;
      out += s_[i_++];
    }
    Expect('"');
    return out;
  }
  double Number() {
    Skip();
    if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
      return std::nan("");
    }
    const char* start = s_.c_str() + i_;
    char* end = nullptr;
    const double v = std::strtod(start, &end);
    if (end == start) Fail("expected a number");
    i_ += static_cast<std::size_t>(end - start);
    return v;
  }

  const std::string& s_;
  std::size_t i_ = 0;
  bool ok_ = true;
};

// Believes the robot stands `offset_m` ahead (world x) of its known start, and says so as the
// scored pose "tagged.pose" at every update; reports `value` and its update count.
class TaggedEstimator : public Estimator {
 public:
  TaggedEstimator(const RobotContext& robot, double value, double offset)
      : start_(robot.known_world_T_robot_start), value_(value), offset_(offset) {}

  Estimate Update(const EstimatorInput& in) override {
    ++updates_;
    Estimate e;
    e.stamp = in.t;
    e.valid = true;
    e.world_T_robot = start_;
    e.world_T_robot.x += offset_;
    ScoredEstimate scored;
    scored.name = "tagged.pose";
    scored.stamp = in.t;
    scored.world_T_robot = e.world_T_robot;
    e.scored.push_back(scored);
    return e;
  }
  void AddMetrics(MetricValues* m) const override {
    (*m)["tagged.value"] = value_;
    (*m)["tagged.updates"] = updates_;
  }

 private:
  sim::Pose2 start_;
  double value_, offset_;
  int updates_ = 0;
};

}  // namespace

std::string SourceDir() { return OMNISIM_SOURCE_DIR; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string TempFolder(const std::string& name) {
  static int counter = 0;
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_runner" /
                       (name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

Scenario LoadText(const std::string& text, const std::string& name, const Registry& registry) {
  const std::string file = (fs::path(::testing::TempDir()) / "omnisim_runner" / (name + ".yaml")).string();
  return LoadScenarioString(text, file, registry);
}

void TruthLog::Reset(const Scenario& scenario) {
  names_.clear();
  start_.clear();
  for (const ScenarioRobot& r : scenario.robots) {
    names_.push_back(r.name);
    start_.push_back(r.spec.initial_world_T_robot);
  }
  dt_ = scenario.time_step;
  poses_.clear();
}

void TruthLog::Record(const sim::SimState& state) {
  std::vector<sim::Pose2> row;
  for (std::size_t i = 0; i < names_.size(); ++i) row.push_back(state.robots[i].world_T_robot);
  poses_.push_back(row);
}

sim::Pose2 TruthLog::At(const std::string& robot, double t) const {
  std::size_t k = 0;
  while (k < names_.size() && names_[k] != robot) ++k;
  if (k == names_.size()) {
    ADD_FAILURE() << "TruthLog: unknown robot " << robot;
    return {};
  }
  const long long step = std::llround(t / dt_);
  if (step <= 0 || poses_.empty()) return start_[k];
  const std::size_t i = std::min(poses_.size(), static_cast<std::size_t>(step)) - 1;
  return poses_[i][k];
}

Registry RegistryWithTestEstimators(std::shared_ptr<TruthLog> log,
                                    std::shared_ptr<std::string> recorded) {
  Registry registry = Registry::WithBuiltins();
  registry.AddEstimator(
      "perfect",
      {"test only: the true pose (from the TruthLog)",
       [log](config::MapReader& p, const StageSetup&) -> Maker<Estimator> {
         const std::string mode = p.OptionalString("mode").value_or("live");
         if (mode != "live" && mode != "frames") throw p.Error("mode", "must be live or frames");
         const double noise = p.OptionalNumber("noise_m").value_or(0.0);
         return [log, mode, noise](const RobotContext& robot) {
           return std::make_unique<PerfectEstimator>(log, robot, mode == "frames", noise);
         };
       },
       {},
       false});
  if (recorded) {
    registry.AddEstimator("recording",
                          {"test only: odometry, recording its inputs",
                           [recorded](config::MapReader&, const StageSetup&) -> Maker<Estimator> {
                             return [recorded](const RobotContext& robot) {
                               return std::make_unique<RecordingEstimator>(recorded, robot);
                             };
                           },
                           {},
                           false});
  }
  return registry;
}

Registry RegistryWithTagged() {
  Registry registry = Registry::WithBuiltins();
  std::vector<std::string> names = {"tagged.value", "tagged.updates"};
  for (std::string& n : ScoredMetricNames("tagged.pose", ScoredKind::kPose)) names.push_back(std::move(n));
  registry.AddEstimator("tagged", {"test only: a fixed offset and a fixed value",
                                   [](config::MapReader& p, const StageSetup&) -> Maker<Estimator> {
                                     const double value = p.Number("value");
                                     const double offset = p.Number("offset_m");
                                     return [value, offset](const RobotContext& robot) {
                                       return std::make_unique<TaggedEstimator>(robot, value, offset);
                                     };
                                   },
                                   names, false});
  return registry;
}

RunOptions OptionsRecording(std::shared_ptr<TruthLog> log, FrameMode mode) {
  RunOptions options;
  options.frame_mode = mode;
  options.on_step = [log](const sim::SimState& state) { log->Record(state); };
  return options;
}

MetricsFile ParseMetricsJson(const std::string& text) {
  Json json(text);
  return json.Parse();
}

std::string WithoutTiming(const std::string& metrics_json) {
  std::istringstream in(metrics_json);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.find("\"timing.") != std::string::npos) continue;
    out += line + "\n";
  }
  return out;
}

std::string ShippedWithoutExpect(const std::string& name) {
  std::string text = ReadFile(SourceDir() + "/scenarios/" + name + ".yaml");
  const std::size_t at = text.find("\nexpect:");
  EXPECT_NE(at, std::string::npos) << name << " has no expect: section";
  if (at != std::string::npos) {
    std::size_t end = text.find("\n", at + 1);
    while (end != std::string::npos && end + 1 < text.size() && text[end + 1] == ' ') {
      end = text.find("\n", end + 1);
    }
    text.erase(at, end == std::string::npos ? std::string::npos : end - at);
  }
  // One file per process: ctest runs tests in parallel processes.
  return omnisim::testing::WriteTempFile(name + "_no_expect_" + std::to_string(::getpid()) + ".yaml", text);
}

void ExpectLoadErrors(const std::string& prefix, const std::vector<BadCase>& cases, const Registry& registry) {
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = omnisim::testing::WriteTempFile(prefix + "_" + c.name + ".yaml", c.text);
    try {
      LoadScenarioFile(file, registry);
      ADD_FAILURE() << "loaded without an error";
    } catch (const config::InputError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(e.rule().find(c.rule), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
}

std::string LowResCameraFile() {
  // Written under a name of this process and renamed into place: test programs run in parallel
  // (ctest -j) share the file, and a reader must never see it half-written (it read an empty
  // file once: "the file must hold a mapping").
  const std::string staged = omnisim::testing::WriteTempFile(
      "runner_lowres_hyperbolic.yaml." + std::to_string(::getpid()) + ".tmp",
      "model: hyperbolic\n"
      "image: {width: 160, height: 120}\n"
      "pinhole: {fx: 157.5, fy: 157.5, cx: 79.5, cy: 59.5}\n"
      "mirror: {a: 0.028, b: 0.023, rim_radius: 0.030, blind_radius: 0.0018}\n");
  const fs::path path = fs::path(staged).parent_path() / "runner_lowres_hyperbolic.yaml";
  fs::rename(staged, path);
  return path.string();
}

}  // namespace omnisim::runner::testing
