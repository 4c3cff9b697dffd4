// Ball physics: flight with drag against an independent RK4, bounces against the restitution,
// rolling against the rolling resistance, kicks, spin and the goal net.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "omnisim/sim/simulation.h"
#include "test_worlds.h"

namespace omnisim::sim {
namespace {

using testing::EmptyWorld;
using testing::FloorOnly;
using testing::ModelOn;
using testing::MslField;
using testing::MslFieldSize;

struct FlightSummary {
  double apex_z = 0.0;     // m
  Vec2 landing_xy;         // m, where the centre comes back down to the launch height
  double flight_time = 0;  // s
};

// Independent reference: RK4 (h = 0.1 ms) of dv/dt = g - (c/m)|v|v, dx/dt = v, with
// c = 1/2 rho Cd pi r^2 written out here from the numbers, not from the simulation's code.
FlightSummary Rk4Flight(const Vec3& p0, const Vec3& v0, double rho, double cd, double radius,
                        double mass, const Vec3& gravity) {
  const double c_over_m = 0.5 * rho * cd * core::kPi * radius * radius / mass;
  auto accel = [&](const Vec3& v) -> Vec3 { return gravity - c_over_m * v.norm() * v; };
  const double h = 1e-4;
  Vec3 p = p0;
  Vec3 v = v0;
  FlightSummary out;
  out.apex_z = p.z();
  double t = 0.0;
  while (true) {
    const Vec3 k1v = accel(v), k1p = v;
    const Vec3 k2v = accel(v + 0.5 * h * k1v), k2p = v + 0.5 * h * k1v;
    const Vec3 k3v = accel(v + 0.5 * h * k2v), k3p = v + 0.5 * h * k2v;
    const Vec3 k4v = accel(v + h * k3v), k4p = v + h * k3v;
    const Vec3 p_next = p + h / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
    const Vec3 v_next = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    out.apex_z = std::max(out.apex_z, p_next.z());
    if (v_next.z() < 0.0 && p_next.z() < p0.z()) {
      const double f = (p.z() - p0.z()) / (p.z() - p_next.z());
      const Vec3 landing = p + f * (p_next - p);
      out.landing_xy = landing.head<2>();
      out.flight_time = t + f * h;
      return out;
    }
    p = p_next;
    v = v_next;
    t += h;
  }
}

FlightSummary SimulatedFlight(Simulation& sim, double z0) {
  FlightSummary out;
  Vec3 previous = sim.state().ball.world_p_ball;
  out.apex_z = previous.z();
  for (int i = 0; i < 10000; ++i) {
    sim.Step();
    const BallState& b = sim.state().ball;
    out.apex_z = std::max(out.apex_z, b.world_p_ball.z());
    if (b.world_v_ball.z() < 0.0 && b.world_p_ball.z() < z0) {
      const double f = (previous.z() - z0) / (previous.z() - b.world_p_ball.z());
      out.landing_xy = (previous + f * (b.world_p_ball - previous)).head<2>();
      out.flight_time = sim.state().time - (1.0 - f) * sim.model().time_step;
      return out;
    }
    previous = b.world_p_ball;
  }
  ADD_FAILURE() << "the ball never came down";
  return out;
}

TEST(BallFlight, ChipKickMatchesRk4WithDrag) {
  SimModel model = ModelOn(EmptyWorld());  // nothing to bounce on: pure flight
  const Vec3 launch(1.0, -2.0, model.ball.radius);
  model.ball_initial_position = launch;
  Simulation sim(model, 1);
  Kick chip;
  chip.time = 0.0;
  chip.speed = 9.0;                  // m/s, a strong MSL chip
  chip.azimuth = 0.5;                // rad
  chip.elevation = 40.0 * core::kPi / 180.0;
  ASSERT_TRUE(sim.ScheduleKick(chip));
  const FlightSummary simulated = SimulatedFlight(sim, launch.z());

  const Vec3 v0 = 9.0 * Vec3(std::cos(chip.elevation) * std::cos(0.5),
                             std::cos(chip.elevation) * std::sin(0.5), std::sin(chip.elevation));
  const FlightSummary reference = Rk4Flight(launch, v0, 1.2, 0.25, 0.11, 0.43, {0, 0, -9.81});
  const FlightSummary vacuum = Rk4Flight(launch, v0, 0.0, 0.25, 0.11, 0.43, {0, 0, -9.81});

  const double apex_ref = reference.apex_z - launch.z();
  const double range_ref = (reference.landing_xy - launch.head<2>()).norm();
  const double apex_error = std::abs(simulated.apex_z - reference.apex_z) / apex_ref;
  const double landing_error = (simulated.landing_xy - reference.landing_xy).norm() / range_ref;
  std::printf("chip: apex %.4f m (rk4 %.4f, vacuum %.4f), range %.4f m (rk4 %.4f, vacuum %.4f), "
              "apex err %.3f %%, landing err %.3f %%\n",
              simulated.apex_z - launch.z(), apex_ref, vacuum.apex_z - launch.z(),
              (simulated.landing_xy - launch.head<2>()).norm(), range_ref,
              (vacuum.landing_xy - launch.head<2>()).norm(), 100 * apex_error,
              100 * landing_error);
  EXPECT_LT(apex_error, 0.01);
  EXPECT_LT(landing_error, 0.01);
  // The 1 % check only means something if drag moves the answer by more than that.
  EXPECT_GT((vacuum.landing_xy - reference.landing_xy).norm() / range_ref, 0.03);
  EXPECT_GT((vacuum.apex_z - reference.apex_z) / apex_ref, 0.02);
}

// Heights of the ball's bottom at the successive apexes after bounces.
std::vector<double> BounceApexes(Simulation& sim, double seconds, int max_count) {
  std::vector<double> apexes;
  double previous_vz = sim.state().ball.world_v_ball.z();
  const double r = sim.model().ball.radius;
  for (int i = 0; i < static_cast<int>(seconds / sim.model().time_step); ++i) {
    const double z_before = sim.state().ball.world_p_ball.z();
    sim.Step();
    const double vz = sim.state().ball.world_v_ball.z();
    if (previous_vz > 0.0 && vz <= 0.0) {
      apexes.push_back(std::max(z_before, sim.state().ball.world_p_ball.z()) - r);
      if (static_cast<int>(apexes.size()) == max_count) break;
    }
    previous_vz = vz;
  }
  return apexes;
}

TEST(BallBounce, DropHeightsFollowRestitutionSquared) {
  SimModel model = ModelOn(FloorOnly());
  model.world.air_density = 0.0;  // restitution alone
  const double h0 = 2.0;          // m, FIFA's rebound-test drop height
  model.ball_initial_position = Vec3(0, 0, model.ball.radius + h0);
  Simulation sim(model, 1);
  const std::vector<double> apexes = BounceApexes(sim, 6.0, 4);
  ASSERT_EQ(apexes.size(), 4u);
  const double e = kCarpetBallRestitution;
  double expected = h0;
  for (std::size_t n = 0; n < apexes.size(); ++n) {
    expected *= e * e;
    std::printf("bounce %zu: %.4f m, e^2n h0 = %.4f m (%.2f %%)\n", n + 1, apexes[n], expected,
                100 * (apexes[n] / expected - 1));
    EXPECT_NEAR(apexes[n] / expected, 1.0, 0.02) << "bounce " << n + 1;
  }
}

TEST(BallBounce, DragLowersTheBounces) {
  SimModel model = ModelOn(FloorOnly());
  model.ball_initial_position = Vec3(0, 0, model.ball.radius + 2.0);
  Simulation with_air(model, 1);
  model.world.air_density = 0.0;
  Simulation without_air(model, 1);
  const double first_with = BounceApexes(with_air, 3.0, 1).at(0);
  const double first_without = BounceApexes(without_air, 3.0, 1).at(0);
  EXPECT_LT(first_with, first_without - 0.005);
}

// A rolling ball decelerates at c_rr g / (1 + k), stays on the floor and keeps its heading, in
// every direction. Bullet clamps its rolling friction per world axis; sim::Simulation aligns the
// clamp with the rolling direction. Before that, a ball rolling at 45 degrees slowed sqrt(2)
// times faster than along x, and one at 30 degrees curved towards the x axis (27.8 to 0 degrees
// of heading in 2.5 s).
class BallRollingDirection : public ::testing::TestWithParam<double> {};

TEST_P(BallRollingDirection, KeepsItsHeadingAndTheAxisDeceleration) {
  SimModel model = ModelOn(FloorOnly());
  model.world.air_density = 0.0;
  const double r = model.ball.radius;
  model.ball_initial_position = Vec3(0, 0, r);
  const double heading = GetParam() * core::kPi / 180.0;
  const Vec3 direction(std::cos(heading), std::sin(heading), 0.0);
  const double v0 = 3.0;
  Simulation sim(model, 1);
  // Pure rolling: omega = (z x v) / r.
  sim.SetBallState({Vec3(0, 0, r), v0 * direction, Vec3::UnitZ().cross(direction) * (v0 / r)});
  sim.Advance(0.5);
  const double t1 = sim.state().time;
  const double v1 = sim.state().ball.world_v_ball.norm();
  sim.Advance(2.5);
  const BallState& b = sim.state().ball;
  const double measured = (v1 - b.world_v_ball.norm()) / (sim.state().time - t1);
  const double expected =
      kCarpetBallRollingResistance * 9.81 / (1.0 + model.ball.inertia_factor);
  const double velocity_heading = std::atan2(b.world_v_ball.y(), b.world_v_ball.x());
  const double position_heading = std::atan2(b.world_p_ball.y(), b.world_p_ball.x());
  std::printf("rolling at %.0f deg: deceleration %.4f m/s^2, expected %.4f (%.2f %%); z %.5f\n",
              GetParam(), measured, expected, 100 * (measured / expected - 1), b.world_p_ball.z());
  EXPECT_NEAR(measured / expected, 1.0, 0.03) << GetParam() << " deg";
  EXPECT_NEAR(b.world_p_ball.z(), r, 0.002) << GetParam() << " deg";  // it rolls, it does not hop
  EXPECT_NEAR(core::WrapAngle(velocity_heading - heading), 0.0, 1e-3) << GetParam() << " deg";
  EXPECT_NEAR(core::WrapAngle(position_heading - heading), 0.0, 1e-3) << GetParam() << " deg";
}

INSTANTIATE_TEST_SUITE_P(Headings, BallRollingDirection,
                         ::testing::Values(0.0, 30.0, 45.0, 60.0, 135.0, -100.0));

// Independent 1-D reference for a flat kick without spin (Euler, h = 0.1 ms): sliding, the
// friction mu m g slows the centre and spins the ball up while rolling resistance c_rr m g r
// resists the spin; once the contact point stops slipping the ball rolls, and rolling resistance
// and drag act through the rolling body's effective mass m (1 + k).
double FlatKickReferenceDistance(double v0, double mu, double c_rr, double k, double radius,
                                 double c_over_m) {
  const double g = 9.81;
  const double h = 1e-4;
  double v = v0, omega = 0.0, x = 0.0;
  while (v - omega * radius > 1e-9) {  // sliding
    const double a = -mu * g - c_over_m * v * v;
    const double alpha = (mu - c_rr) * g / (k * radius);
    v += a * h;
    omega += alpha * h;
    x += v * h;
  }
  while (v > 0.0) {  // rolling
    v -= (c_rr * g + c_over_m * v * v) / (1.0 + k) * h;
    x += std::max(v, 0.0) * h;
  }
  return x;
}

TEST(BallRolling, FlatKickSlidesRollsAndStops) {
  SimModel model = ModelOn(FloorOnly());
  const double r = model.ball.radius;
  model.ball_initial_position = Vec3(0, 0, r);
  Simulation sim(model, 1);
  Kick flat;
  flat.speed = 4.0;
  // Off the world axes, where Bullet's per-axis rolling friction turned a kicked ball (30 degrees
  // became 27 after the first step, 0 after 2.5 s): the ball must stay on its line.
  flat.azimuth = 30.0 * core::kPi / 180.0;
  ASSERT_TRUE(sim.ScheduleKick(flat));
  double max_z = 0.0;
  double stopped_at = -1.0;
  double worst_heading = 0.0;
  for (int i = 0; i < 30000 && stopped_at < 0; ++i) {
    sim.Step();
    max_z = std::max(max_z, sim.state().ball.world_p_ball.z());
    const Vec3& v = sim.state().ball.world_v_ball;
    if (v.head<2>().norm() > 0.2) {
      worst_heading = std::max(worst_heading, std::abs(std::atan2(v.y(), v.x()) - flat.azimuth));
    }
    if (sim.state().ball.world_v_ball.norm() < 0.005) stopped_at = sim.state().time;
  }
  ASSERT_GT(stopped_at, 0.0) << "the ball never stopped";
  const double c_over_m = 0.5 * 1.2 * 0.25 * core::kPi * r * r / model.ball.mass;
  const double reference =
      FlatKickReferenceDistance(4.0, kCarpetBallFriction, kCarpetBallRollingResistance,
                                model.ball.inertia_factor, r, c_over_m);
  const double distance = sim.state().ball.world_p_ball.head<2>().norm();
  std::printf("flat kick at 30 deg: stopped after %.2f s, %.3f m (1-D reference %.3f m, %.2f %%), "
              "max z %.4f, heading within %.2g rad\n", stopped_at, distance, reference,
              100 * (distance / reference - 1), max_z, worst_heading);
  EXPECT_LT(max_z, r + 0.005);  // a flat kick stays on the floor
  EXPECT_LT(worst_heading, 1e-3);
  EXPECT_NEAR(std::atan2(sim.state().ball.world_p_ball.y(), sim.state().ball.world_p_ball.x()),
              flat.azimuth, 1e-3);
  EXPECT_NEAR(distance / reference, 1.0, 0.03);
}

TEST(BallSpin, SidespinCurvesTheBall) {
  SimModel model = ModelOn(EmptyWorld());
  model.ball_initial_position = Vec3(0, 0, 1.0);
  Simulation plain(model, 1);
  Simulation curled(model, 1);
  Kick kick;
  kick.speed = 20.0;
  kick.elevation = 0.1;
  ASSERT_TRUE(plain.ScheduleKick(kick));
  kick.kick_omega_ball = Vec3(0, 0, 30.0);  // rad/s about +z: curls to the left (+y)
  ASSERT_TRUE(curled.ScheduleKick(kick));
  plain.Advance(0.5);
  curled.Advance(0.5);
  EXPECT_NEAR(plain.state().ball.world_p_ball.y(), 0.0, 1e-9);
  EXPECT_GT(curled.state().ball.world_p_ball.y(), 0.2);
}

TEST(BallSpin, BackspinCarriesAChipFurther) {
  SimModel model = ModelOn(EmptyWorld());
  Simulation plain(model, 1);
  Simulation backspin(model, 1);
  Kick chip;
  chip.speed = 8.0;
  chip.elevation = 30.0 * core::kPi / 180.0;
  ASSERT_TRUE(plain.ScheduleKick(chip));
  chip.kick_omega_ball = Vec3(0, -40.0, 0);  // backspin: omega x v points up (Magnus lift)
  ASSERT_TRUE(backspin.ScheduleKick(chip));
  const FlightSummary a = SimulatedFlight(plain, model.ball.radius);
  const FlightSummary b = SimulatedFlight(backspin, model.ball.radius);
  std::printf("chip 8 m/s at 30 deg: range %.3f m plain, %.3f m with 40 rad/s backspin\n",
              a.landing_xy.norm(), b.landing_xy.norm());
  EXPECT_GT(b.landing_xy.norm(), a.landing_xy.norm() + 0.3);
  EXPECT_GT(b.apex_z, a.apex_z);
}

TEST(BallKick, FromRobotLeavesTheKickerAlongItsHeading) {
  SimModel model = ModelOn(FloorOnly());
  model.robots.push_back(MslRobotSpec("striker", Pose2{1.0, 2.0, core::kPi / 2}));
  Simulation sim(model, 1);
  Kick kick;
  kick.robot = "striker";
  kick.speed = 5.0;
  kick.elevation = 0.5;
  kick.time = 0.1;
  ASSERT_TRUE(sim.ScheduleKick(kick));
  sim.Advance(0.1);
  EXPECT_NEAR(sim.state().ball.world_v_ball.norm(), 0.0, 1e-9);  // not yet
  sim.Step();
  const BallState& b = sim.state().ball;
  EXPECT_NEAR(b.world_p_ball.x(), 1.0, 0.01);
  EXPECT_GT(b.world_p_ball.y(), 2.0 + 0.37);
  EXPECT_NEAR(b.world_v_ball.x(), 0.0, 1e-6);
  EXPECT_NEAR(b.world_v_ball.y(), 5.0 * std::cos(0.5), 0.02);
  EXPECT_NEAR(b.world_v_ball.z(), 5.0 * std::sin(0.5), 0.02);
}

TEST(BallKick, UnknownRobotOrPastTimeIsRefused) {
  Simulation sim(ModelOn(FloorOnly()), 1);
  sim.Advance(0.1);
  std::string error;
  Kick kick;
  kick.time = 0.2;
  kick.robot = "nobody";
  EXPECT_FALSE(sim.ScheduleKick(kick, &error));
  EXPECT_NE(error.find("nobody"), std::string::npos);
  kick.robot.clear();
  kick.time = 0.05;
  EXPECT_FALSE(sim.ScheduleKick(kick, &error));
  EXPECT_NE(error.find("past"), std::string::npos);
}

TEST(BallField, ShotIntoTheGoalIsCaughtByTheNet) {
  SimModel model = ModelOn(MslField());
  const double r = model.ball.radius;
  model.ball_initial_position = Vec3(3.0, 0.3, r);
  Simulation sim(model, 1);
  Kick shot;
  shot.speed = 10.0;
  shot.elevation = 0.15;  // rises ~0.11 m: under the 1 m crossbar
  ASSERT_TRUE(sim.ScheduleKick(shot));
  double max_x = 0.0;
  for (int i = 0; i < 3000; ++i) {
    sim.Step();
    max_x = std::max(max_x, sim.state().ball.world_p_ball.x());
  }
  EXPECT_GT(max_x, 6.0 + r) << "wholly over the goal line";
  EXPECT_LT(max_x, 6.5 - r + 0.01) << "stopped by the back net (inner face at x = 6.5)";
  EXPECT_LT(sim.state().ball.world_v_ball.x(), 0.0 + 1.5) << "the net took the speed out";
}

TEST(BallField, ShotAtThePostBouncesBack) {
  SimModel model = ModelOn(MslField());
  model.ball_initial_position = Vec3(3.0, 1.0625, model.ball.radius);  // in line with the post
  model.world.air_density = 0.0;
  Simulation sim(model, 1);
  Kick shot;
  shot.speed = 6.0;
  ASSERT_TRUE(sim.ScheduleKick(shot));
  sim.Advance(1.5);
  EXPECT_LT(sim.state().ball.world_v_ball.x(), 0.0) << "rebounded";
  EXPECT_LT(sim.state().ball.world_p_ball.x(), 6.0 - 0.11);
}

// At an impact the ball never sinks more than 1 mm into what it hits (at the ends of the steps,
// which is all a user sees). With one 1 ms step and penetrating contacts only, it went |v_n| dt
// deep for a step before its contact acted (4.5 mm at a 9 m/s chip's first bounce, 3.2 mm after
// a 2 m drop, 9.9 mm into a post at 12 m/s); Simulation sub-steps such a step
// (SimModel::max_impact_depth).
double DeepestSinkIntoTheFloor(Simulation& sim, double seconds, int* bounces) {
  const double r = sim.model().ball.radius;
  double deepest = 0.0, previous_vz = 0.0;
  *bounces = 0;
  const auto steps = static_cast<int>(std::llround(seconds / sim.model().time_step));
  for (int i = 0; i < steps; ++i) {
    sim.Step();
    const BallState& b = sim.state().ball;
    deepest = std::max(deepest, r - b.world_p_ball.z());
    if (previous_vz < -0.5 && b.world_v_ball.z() > 0.5) ++*bounces;
    previous_vz = b.world_v_ball.z();
  }
  return deepest;
}

TEST(BallImpact, AChipAndADropNeverSinkMoreThanAMillimetreIntoTheFloor) {
  SimModel model = ModelOn(FloorOnly());
  {
    Simulation sim(model, 1);
    Kick chip;
    chip.speed = 9.0;
    chip.elevation = 40.0 * core::kDegToRad;
    ASSERT_TRUE(sim.ScheduleKick(chip));
    int bounces = 0;
    const double deepest = DeepestSinkIntoTheFloor(sim, 4.0, &bounces);
    std::printf("chip: deepest %.3f mm over %d bounces\n", 1e3 * deepest, bounces);
    EXPECT_GE(bounces, 3);
    EXPECT_LE(deepest, 1e-3);
  }
  {
    model.ball_initial_position = Vec3(0, 0, model.ball.radius + 2.0);  // lands at 6.3 m/s
    Simulation sim(model, 1);
    int bounces = 0;
    const double deepest = DeepestSinkIntoTheFloor(sim, 4.0, &bounces);
    std::printf("drop: deepest %.3f mm over %d bounces\n", 1e3 * deepest, bounces);
    EXPECT_GE(bounces, 3);
    EXPECT_LE(deepest, 1e-3);
  }
}

TEST(BallImpact, AShotNeverSinksMoreThanAMillimetreIntoThePost) {
  const MslFieldSize size;
  const double post_x = 0.5 * size.length + size.post_radius;
  const double post_y = 0.5 * size.goal_width + size.post_radius;
  for (const double speed : {6.0, 12.0}) {
    SimModel model = ModelOn(MslField());
    const double r = model.ball.radius;
    model.ball_initial_position = Vec3(3.0, post_y, r);  // in line with the post's axis
    model.world.air_density = 0.0;
    Simulation sim(model, 1);
    Kick shot;
    shot.speed = speed;
    ASSERT_TRUE(sim.ScheduleKick(shot));
    double deepest = -1.0;
    for (int i = 0; i < 1500; ++i) {
      sim.Step();
      const Vec3& p = sim.state().ball.world_p_ball;
      deepest = std::max(deepest, size.post_radius + r - std::hypot(p.x() - post_x, p.y() - post_y));
    }
    std::printf("%.0f m/s: deepest %.4f mm (negative: a gap)\n", speed, 1e3 * deepest);
    EXPECT_LT(sim.state().ball.world_v_ball.x(), 0.0) << speed << " m/s: rebounded";
    EXPECT_LE(deepest, 1e-3) << speed << " m/s";
  }
}

}  // namespace
}  // namespace omnisim::sim
