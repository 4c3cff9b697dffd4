// What the vertical stereo paper's Table 1 needs of the runner: a ball held still in the air
// (`placements: {hold: true}`), ball placements on a grid around a robot's camera axis
// (`placements: {grid: ...}`), and `grid_metrics:`, a 3D ball estimate's errors binned by the
// true ball's place around that axis, with grid.csv.
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ball_probe.h"
#include "omnisim/core/math.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

using testing::BallLog;
using testing::Blank;
using testing::RecordingBall;

// Robot r1 at (0.5, -0.5) facing +y, its camera `lower` 0.40 m up on its axis, frames at 0.05,
// 0.15, ... s. The ball held at 2 x 3 x 2 grid points around that axis (L 0.4 and 0.8 m, Z 0, 0.1
// and 0.2 m, azimuths 0 and 90 deg), 0.2 s each; the first frame after each placement lies in
// the settle time, so one frame per placement is scored.
const char* kGridScenario = R"(
world: robocup_msl_2004
duration: 2.4
seed: 1
robots:
  - name: r1
    team: cyan
    start: {position: [0.5, -0.5], yaw_deg: 90}
    cameras:
      - {name: lower, file: cameras/vertical_stereo_lower.yaml, pose: {position: [0, 0, 0.40]}, rate_hz: 10, phase_s: 0.05}
    localization: {type: grid_probe}
    controller: {type: scripted, commands: [{t: 0}]}
ball:
  placements:
    every_s: 0.2
    settle_s: 0.1
    hold: true
    grid: {L: [0.4, 0.8, 0.4], Z: [0.0, 0.2, 0.1], azimuths_deg: [0, 90], robot: r1, camera: lower}
grid_metrics:
  - {name: probe.grid, estimate: probe.scaled, robot: r1, camera: lower, L: [0.4, 1.2, 0.4], Z: [0.0, 0.2, 0.1]}
expect:
  probe.grid.L400_Z100.horizontal_error_mm: {max: 100}
  probe.grid.cells_seen: {min: 6}
)";

const Eigen::Vector3d kViewpoint(0.5, -0.5, 0.40);  // r1's camera, world frame

// Test-only estimator: the true ball centre at each frame's stamp (from the log), its horizontal
// offset from the camera's axis scaled by 1.05 and its height above the viewpoint by 1.1: errors
// of 50 mm per metre of L horizontally and +100 mm per metre of Z vertically, as "probe.scaled".
class GridProbe : public Estimator {
 public:
  explicit GridProbe(std::shared_ptr<const BallLog> log) : log_(std::move(log)) {}
  Estimate Update(const EstimatorInput& input) override {
    Estimate e;
    e.stamp = input.t;
    for (const PerceptionOutput& p : input.perceptions) {
      const Eigen::Vector3d truth = log_->At(p.stamp), d = truth - kViewpoint;
      ScoredEstimate scaled{"probe.scaled", p.stamp, std::nullopt, std::nullopt};
      scaled.world_p_ball_3d = kViewpoint + Eigen::Vector3d(1.05 * d.x(), 1.05 * d.y(), 1.1 * d.z());
      e.scored.push_back(scaled);
    }
    return e;
  }

 private:
  std::shared_ptr<const BallLog> log_;
};

Registry GridRegistry(std::shared_ptr<const BallLog> log) {
  Registry registry = testing::ProbeRegistry(log, Eigen::Vector3d::Zero());
  registry.AddEstimator("grid_probe", {"test only",
                                       [log](config::MapReader&, const StageSetup&) -> Maker<Estimator> {
                                         return [log](const RobotContext&) { return std::make_unique<GridProbe>(log); };
                                       },
                                       ScoredMetricNames("probe.scaled", ScoredKind::kBall3d), false});
  return registry;
}

TEST(GridAxis, NodesNamesAndTheNearestNodeWithinHalfAStep) {
  const GridAxis l{0.2, 1.8, 0.2};
  EXPECT_EQ(l.Count(), 9);
  EXPECT_DOUBLE_EQ(l.Node(8), 0.2 + 8 * 0.2);
  EXPECT_EQ(l.Millimetres(0), 200);
  EXPECT_EQ(l.Millimetres(8), 1800);
  EXPECT_EQ(l.Nearest(0.29).value(), 0);
  EXPECT_EQ(l.Nearest(0.31).value(), 1);
  EXPECT_EQ(l.Nearest(1.89).value(), 8);
  EXPECT_FALSE(l.Nearest(0.09).has_value());
  EXPECT_FALSE(l.Nearest(1.91).has_value());
  const GridAxis z{-0.1, 0.7, 0.1};
  EXPECT_EQ(z.Count(), 9);
  EXPECT_EQ(z.Millimetres(0), -100);
  EXPECT_EQ(z.Millimetres(1), 0);
  GridMetric grid;
  grid.name = "vstereo.grid";
  grid.l = l;
  grid.z = z;
  EXPECT_EQ(GridCellPrefix(grid, 0, 1), "vstereo.grid.L200_Z0");
  EXPECT_EQ(GridCellPrefix(grid, 8, 0), "vstereo.grid.L1800_Z-100");
  EXPECT_EQ(GridMetricNames(grid).size(), 9u * 9u * 2u + 2u);
}

TEST(AroundCameraAxis, LengthHeightAndAzimuthInTheRobotFrame) {
  // The robot at (1, 2) facing +y; its camera 0.1 m ahead of its centre, 0.4 m up.
  const sim::Pose2 world_T_robot{1.0, 2.0, 0.5 * core::kPi};
  const Eigen::Vector3d robot_p_viewpoint(0.1, 0.0, 0.4);
  // 1 m ahead of the camera (world +y), 0.2 m above it.
  const AroundCamera ahead = AroundCameraAxis(world_T_robot, robot_p_viewpoint, Eigen::Vector3d(1.0, 3.1, 0.6));
  EXPECT_NEAR(ahead.l, 1.0, 1e-12);
  EXPECT_NEAR(ahead.z, 0.2, 1e-12);
  EXPECT_NEAR(ahead.azimuth, 0.0, 1e-12);
  // 0.5 m to the robot's left (world -x), at the floor.
  const Eigen::Vector3d left = FromCameraAxis(world_T_robot, robot_p_viewpoint, {0.5, -0.4, 0.5 * core::kPi});
  EXPECT_NEAR((left - Eigen::Vector3d(0.5, 2.1, 0.0)).norm(), 0.0, 1e-12);
  const AroundCamera back = AroundCameraAxis(world_T_robot, robot_p_viewpoint, left);
  EXPECT_NEAR(back.l, 0.5, 1e-12);
  EXPECT_NEAR(back.z, -0.4, 1e-12);
  EXPECT_NEAR(back.azimuth, 0.5 * core::kPi, 1e-12);
}

TEST(HeldBall, HangsStillAtEachPlacementAndOnlyThere) {
  const Scenario s = testing::LoadText(R"(
world: robocup_msl_2004
duration: 1.0
ball:
  placements: {every_s: 0.5, hold: true, positions: [[1, 0, 0.6], [-1, 1, 1.2]]}
)",
                                       "held");
  ASSERT_TRUE(s.ball.placement_hold);
  const RunResult r = RunScenario(s, Blank());
  int rows = 0;
  for (const TruthRow& row : r.truth) {
    if (r.entities[static_cast<std::size_t>(row.entity)] != "ball") continue;
    const Eigen::Vector3d& p = s.ball.placements[row.t < 0.5 - 1e-9 ? 0 : 1];
    // truth.csv's resolution: %.6f.
    EXPECT_NEAR((Eigen::Vector3d(row.x, row.y, row.z) - p).norm(), 0.0, 1e-9) << "t = " << row.t;
    ++rows;
  }
  EXPECT_EQ(rows, 101);
  EXPECT_EQ(r.metrics.at("ball.bounces"), 0.0);
  EXPECT_NEAR(r.metrics.at("ball.final_speed_mps"), 0.0, 1e-12);
  // Without the hold the same ball falls from its first placement.
  std::string text = R"(
world: robocup_msl_2004
duration: 1.0
ball:
  placements: {every_s: 0.5, positions: [[1, 0, 0.6], [-1, 1, 1.2]]}
)";
  const RunResult fallen = RunScenario(testing::LoadText(text, "not_held"), Blank());
  for (const TruthRow& row : fallen.truth) {
    if (fallen.entities[static_cast<std::size_t>(row.entity)] == "ball" && std::abs(row.t - 0.3) < 1e-9) {
      EXPECT_LT(row.z, 0.3);
    }
  }
}

TEST(HeldBall, ASmallBallForAWorldWithoutOne) {
  const Scenario s = testing::LoadText(R"(
world: vertical_stereo_field
duration: 1.0
robots:
  - name: r1
    team: cyan
    start: {position: [-1.5, 0]}
    controller: {type: scripted, commands: [{t: 0}]}
ball:
  radius: 0.075
  placements: {every_s: 1.0, hold: true, positions: [[0, 0, 0.7]]}
)",
                                       "small_ball");
  EXPECT_EQ(s.ball.radius, 0.075);
  EXPECT_TRUE(s.ball.present);
  // The kicker sits just in front of the body for this ball.
  EXPECT_NEAR(s.robots[0].spec.robot_p_kicker.x(), 0.5 * s.robots[0].body.msl.footprint_x + 0.075 + 0.01, 1e-12);
  const RunResult r = RunScenario(s, Blank());
  EXPECT_NEAR(r.metrics.at("ball.max_height_m"), 0.7, 1e-9);
}

TEST(BallGrid, PlacesTheBallAroundTheCameraAxisOfTheRobotAtItsStart) {
  auto log = std::make_shared<BallLog>();
  const Scenario s = testing::LoadText(kGridScenario, "grid", GridRegistry(log));
  ASSERT_EQ(s.ball.placements.size(), 12u);
  // L outer, then Z, then the azimuths; azimuth 0 is the robot's forward (world +y), 90 its left
  // (world -x).
  EXPECT_NEAR((s.ball.placements[0] - (kViewpoint + Eigen::Vector3d(0.0, 0.4, 0.0))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.ball.placements[1] - (kViewpoint + Eigen::Vector3d(-0.4, 0.0, 0.0))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.ball.placements[3] - (kViewpoint + Eigen::Vector3d(-0.4, 0.0, 0.1))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.ball.placements[11] - (kViewpoint + Eigen::Vector3d(-0.8, 0.0, 0.2))).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.ball.position, s.ball.placements[0]);
}

TEST(GridMetrics, BinTheErrorsByTheTrueBallAroundTheCameraAxis) {
  auto log = std::make_shared<BallLog>();
  const Scenario s = testing::LoadText(kGridScenario, "grid", GridRegistry(log));
  const std::vector<std::string> names = MetricNames(s);
  for (const char* n : {"probe.grid.L400_Z0.horizontal_error_mm", "probe.grid.L1200_Z200.vertical_error_mm",
                        "probe.grid.mean_horizontal_error_mm", "probe.grid.cells_seen"}) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), n)) << n;
  }
  const RunResult r = RunScenario(s, RecordingBall(s, log));
  const std::map<std::string, double>& m = r.metrics;
  // The log holds the ball after each physics step: a held ball has fallen g dt^2 = 0.01 mm.
  const double tol = 0.02;  // mm
  for (const double l : {0.4, 0.8}) {
    for (const double z : {0.0, 0.1, 0.2}) {
      const std::string cell = "probe.grid.L" + std::to_string(std::lround(1000 * l)) + "_Z" + std::to_string(std::lround(1000 * z));
      EXPECT_NEAR(m.at(cell + ".horizontal_error_mm"), 50.0 * l, tol) << cell;
      EXPECT_NEAR(m.at(cell + ".vertical_error_mm"), 100.0 * z, tol) << cell;
    }
  }
  // The cells at L = 1.2 m saw no ball: not written (never NaN).
  EXPECT_EQ(m.count("probe.grid.L1200_Z0.horizontal_error_mm"), 0u);
  EXPECT_EQ(m.at("probe.grid.cells_seen"), 6.0);
  EXPECT_NEAR(m.at("probe.grid.mean_horizontal_error_mm"), 0.5 * (20.0 + 40.0), tol);
  EXPECT_EQ(m.at("probe.scaled.count"), 12.0);  // one frame per placement after settle_s
  EXPECT_TRUE(r.passed);

  // grid.csv: every cell, L outer, the two azimuths of each visited cell counted.
  const std::string csv = GridCsv(r);
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < csv.size();) {
    const std::size_t end = csv.find('\n', at);
    lines.push_back(csv.substr(at, end - at));
    at = end + 1;
  }
  ASSERT_EQ(lines.size(), 1u + 9u);
  EXPECT_EQ(lines[0], "name,L_mm,Z_mm,count,horizontal_error_mm,vertical_error_mm");
  EXPECT_EQ(lines[1].substr(0, std::string("probe.grid,400,0,2,20.0").size()), "probe.grid,400,0,2,20.0");
  EXPECT_EQ(lines[6].substr(0, std::string("probe.grid,800,200,2,40.0").size()), "probe.grid,800,200,2,40.0");
  EXPECT_EQ(lines[7], "probe.grid,1200,0,0,,");

  // Written beside scored.csv only for a scenario with grid metrics.
  const std::string dir = testing::TempFolder("grid_outputs");
  WriteRunFiles(s, r, dir);
  EXPECT_EQ(testing::ReadFile(dir + "/grid.csv"), csv);
}

TEST(GridMetrics, BadInputNamesFileLineKeyAndRule) {
  auto log = std::make_shared<BallLog>();
  const Registry registry = GridRegistry(log);
  const std::string base = kGridScenario;
  // kGridScenario with the first `from` replaced by `to` (and a second pair, when given).
  const auto edit = [&](const std::string& from, const std::string& to, const std::string& from2 = "",
                        const std::string& to2 = "") {
    std::string text = base;
    for (const auto& [f, t] : {std::pair{from, to}, std::pair{from2, to2}}) {
      if (f.empty()) continue;
      const std::size_t at = text.find(f);
      EXPECT_NE(at, std::string::npos) << f;
      if (at != std::string::npos) text.replace(at, f.size(), t);
    }
    return text;
  };
  const std::vector<testing::BadCase> cases = {
      {"kicked", edit("grid_metrics:", "  kicks: [{t: 1, speed: 2}]\ngrid_metrics:"), "ball.kicks", "cannot move"},
      {"both", edit("    hold: true\n", "    hold: true\n    positions: [[0, 0]]\n"), "ball.placements",
       "exactly one of 'positions' and 'grid'"},
      {"robot", edit("robot: r1, camera: lower}\ngrid_metrics", "robot: r9, camera: lower}\ngrid_metrics"),
       "ball.placements.grid.robot", "unknown robot 'r9'"},
      {"camera", edit("robot: r1, camera: lower}\ngrid_metrics", "robot: r1, camera: upper}\ngrid_metrics"),
       "ball.placements.grid.camera", "has no camera 'upper'"},
      {"step", edit("L: [0.4, 0.8, 0.4]", "L: [0.4, 0.8, 0]"), "ball.placements.grid.L", "step"},
      {"sunk", edit("Z: [0.0, 0.2, 0.1], azimuths", "Z: [-0.4, 0.2, 0.1], azimuths"), "ball.placements.grid",
       "the point at L 0.4, Z -0.4, azimuth 0 deg: the ball's centre must be at least its radius"},
      {"estimate", edit("estimate: probe.scaled", "estimate: probe.ball2d"), "grid_metrics[0].estimate",
       "reports no 3D ball estimate 'probe.ball2d'"},
      {"name", edit("name: probe.grid,", "name: probe..grid,"), "grid_metrics[0].name", "dotted name"},
      {"twice", edit("expect:", "  - {name: probe.grid, estimate: probe.scaled, robot: r1, camera: lower, L: [0.4, 1.2, 0.4], Z: [0, 0.1, 0.1]}\nexpect:"),
       "grid_metrics[1].name", "used by another grid metric"},
      {"negative_l", edit("L: [0.4, 1.2, 0.4]", "L: [-0.4, 1.2, 0.4]"), "grid_metrics[0].L", "must be >= 0"},
      {"reversed", edit("Z: [0.0, 0.2, 0.1]}", "Z: [0.2, 0.0, 0.1]}"), "grid_metrics[0].Z", "from <= to"},
      {"metric_camera", edit("robot: r1, camera: lower, L", "robot: r1, camera: upper, L"), "grid_metrics[0].camera",
       "has no camera 'upper'"},
      {"touching", edit("L: [0.4, 0.8, 0.4]", "L: [0.2, 0.8, 0.6]", "Z: [0.0, 0.2, 0.1], azimuths", "Z: [-0.2, 0.2, 0.2], azimuths"),
       "ball.placements.grid", "the held ball's placement 0 (0.5, -0.3, 0.2) overlaps 'r1' at its start"},
      {"resized", edit("  placements:\n    every_s: 0.2", "  radius: 0.075\n  placements:\n    every_s: 0.2"), "ball.radius",
       "brings its own ball"},
      {"unknown_cell", edit("probe.grid.L400_Z100.", "probe.grid.L500_Z100."), "expect.probe.grid.L500_Z100.horizontal_error_mm",
       "unknown metric"},
  };
  testing::ExpectLoadErrors("bad_grid", cases, registry);
}

}  // namespace
}  // namespace omnisim::runner
