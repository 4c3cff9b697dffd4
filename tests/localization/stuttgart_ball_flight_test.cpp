// The tracker's ball model (localization/stuttgart_ball_flight.h) against an independent
// fine integration of the same physics (stuttgart_flight_truth.h).
#include "omnisim/localization/stuttgart_ball_flight.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "stuttgart_flight_truth.h"

namespace omnisim::localization {
namespace {

using testing::FlightTruth;
using Vec3 = Eigen::Vector3d;

BallState Chip() {
  BallState x;
  x << 0.0, 0.0, 0.11, 7.5 * std::cos(0.6), 0.0, 7.5 * std::sin(0.6);  // 7.5 m/s at 34 degrees
  return x;
}

// Column i of d PropagateBall(x, dt) / dx by central differences.
BallState NumericColumn(const BallFlightModel& model, const BallState& x, double dt, int i) {
  const double h = 1e-6;
  BallState up = x, down = x;
  up(i) += h;
  down(i) -= h;
  return (PropagateBall(model, up, dt) - PropagateBall(model, down, dt)) / (2 * h);
}

TEST(StuttgartBallFlight, PropagationMatchesAFineIntegrationThroughBounces) {
  const BallFlightModel model;
  const FlightTruth truth(model, Chip(), 4.0);
  double worst = 0.0;
  for (double t = 0.05; t <= 4.0; t += 0.05) {
    worst = std::max(worst, (PropagateBall(model, Chip(), t).head<3>() - truth.At(t).head<3>()).norm());
  }
  std::printf("propagation vs 0.1 ms RK4 over 4 s, %zu bounces: <= %.1f um\n", truth.bounces().size(), 1e6 * worst);
  EXPECT_GE(truth.bounces().size(), 3u);
  EXPECT_LT(worst, 0.01);
  // It ends rolling, slowing at c_rr g / (1 + k) plus drag, never leaving the floor.
  const BallState end = PropagateBall(model, Chip(), 4.0);
  EXPECT_TRUE(model.OnFloor(end));
  EXPECT_DOUBLE_EQ(end(2), model.radius);
}

TEST(StuttgartBallFlight, LandingAndPlaneCrossingMatchTheFineIntegration) {
  const BallFlightModel model;
  const FlightTruth truth(model, Chip(), 4.0);
  ASSERT_FALSE(truth.bounces().empty());
  const std::optional<BallEvent> landing = PredictLanding(model, Chip());
  ASSERT_TRUE(landing);
  const BallState first = truth.bounces().front();
  const double t_first = truth.bounce_times().front();
  std::printf("landing: %.4f s %.4f m (truth %.4f s %.4f m)\n", landing->dt, landing->position.x(), t_first, first(0));
  EXPECT_NEAR(landing->dt, t_first, 1e-3);
  EXPECT_LT((landing->position - first.head<3>()).norm(), 0.005);
  EXPECT_NEAR(landing->position.z(), model.radius, 1e-9);
  EXPECT_LT(landing->velocity.z(), 0.0);
  // From just after the start, the landing is the same event.
  const std::optional<BallEvent> later = PredictLanding(model, truth.At(0.3));
  ASSERT_TRUE(later);
  EXPECT_NEAR(later->dt + 0.3, t_first, 2e-3);
  // The plane beyond the first bounce: found through it.
  const double plane_x = truth.At(1.6)(0);
  const std::optional<BallEvent> crossing = PredictPlaneCrossing(model, Chip(), plane_x);
  ASSERT_TRUE(crossing);
  EXPECT_NEAR(crossing->dt, 1.6, 2e-3);
  EXPECT_LT((crossing->position - truth.At(1.6).head<3>()).norm(), 0.01);
  // Behind the ball, or beyond where it stops: never.
  EXPECT_FALSE(PredictPlaneCrossing(model, Chip(), -1.0));
  EXPECT_FALSE(PredictPlaneCrossing(model, Chip(), 100.0));
  // On the floor: no landing.
  BallState rolling;
  rolling << 0.0, 0.0, model.radius, 2.0, 0.0, 0.0;
  EXPECT_FALSE(PredictLanding(model, rolling));
}

// A ball kicked without spin keeps 1 / (1 + k_I) = 60 % of its ground speed at its first bounce
// (times bounce_retention); it leaves spinning as it rolls, and the second bounce takes next to
// nothing but bounce_retention off.
TEST(StuttgartBallFlight, TheSpinFromTheFirstBounceSparesTheNext) {
  const BallFlightModel model;
  const FlightTruth truth(model, Chip(), 4.0);
  ASSERT_GE(truth.bounces().size(), 3u);
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();
  std::vector<double> kept;
  double t = 0.0;
  for (int b = 0; b < 2; ++b) {
    const double t_hit = truth.bounce_times()[static_cast<std::size_t>(b)];
    const BallState before = PropagateBall(model, Chip(), t_hit - 0.01);
    const BallState after = PropagateBall(model, Chip(), t_hit + 0.01);
    kept.push_back(after.segment<2>(3).norm() / before.segment<2>(3).norm());
    t = t_hit;
  }
  PropagateBall(model, Chip(), t + 0.01, nullptr, nullptr, &spin);
  std::printf("ground speed kept: first bounce %.3f, second %.3f; spin after %.1f rad/s\n", kept[0], kept[1], spin.norm());
  EXPECT_NEAR(kept[0], model.bounce_retention / (1.0 + model.inertia_factor), 0.01);
  EXPECT_NEAR(kept[1], model.bounce_retention, 0.02);
  EXPECT_GT(spin.y(), 0.0);  // top spin about +y for a ball running along +x
  // The same chip with the spin forgotten at the second bounce (a fresh start just before it)
  // loses 40 % again.
  const double t2 = truth.bounce_times()[1];
  const BallState before = PropagateBall(model, Chip(), t2 - 0.01);
  const BallState fresh = PropagateBall(model, before, 0.02);
  EXPECT_LT(fresh.segment<2>(3).norm() / before.segment<2>(3).norm(), 0.62);
}

// A goal's wall: the ball rolling into it comes back at the wall's restitution, pushed out to
// one radius; above the wall or beside it, it passes.
TEST(StuttgartBallFlight, ObstaclesTurnTheBallBack) {
  BallFlightModel model;
  BallObstacle wall;
  wall.centre = Eigen::Vector3d(2.0, 0.0, 0.5);
  wall.half_size = Eigen::Vector3d(0.01, 1.0, 0.5);
  wall.restitution = 0.6;
  model.obstacles = {wall};
  EXPECT_FALSE(model.Validate());
  BallState roll;
  roll << 0.0, 0.0, model.radius, 3.0, 0.0, 0.0;
  bool bounced = false;
  BallJacobian jac;
  const BallState back = PropagateBall(model, roll, 1.5, &jac, &bounced);
  EXPECT_TRUE(bounced);
  EXPECT_LT(back(3), 0.0);
  EXPECT_LT(back(0), 2.0 - 0.01 - model.radius + 1e-9);
  EXPECT_DOUBLE_EQ(back(2), model.radius);  // still on the floor
  // Just after the contact: the normal speed reversed and scaled by 0.6.
  const double contact_x = 2.0 - 0.01 - model.radius;
  const std::optional<BallEvent> cross = PredictPlaneCrossing(model, roll, contact_x - 0.005);
  ASSERT_TRUE(cross);
  const BallState near = PropagateBall(model, roll, cross->dt);
  const BallState hit = PropagateBall(model, roll, cross->dt + 0.01);
  EXPECT_NEAR(hit(3) / near(3), -0.6, 0.01);
  // The Jacobian through the contact, by finite differences (position kept off the contact).
  for (int i = 3; i < 6; ++i) {
    EXPECT_LT((NumericColumn(model, roll, 1.5, i).tail<3>() - jac.col(i).tail<3>()).norm(), 0.05) << i;
  }
  // Beside the wall it rolls on.
  BallState beside = roll;
  beside(1) = 1.5;
  EXPECT_GT(PropagateBall(model, beside, 1.5)(3), 0.0);
  // A bad obstacle names its field.
  model.obstacles[0].half_size.x() = 0.0;
  ASSERT_TRUE(model.Validate());
  EXPECT_EQ(model.Validate()->key, "obstacles[0].half_size");
}

TEST(StuttgartBallFlight, JacobianMatchesFiniteDifferences) {
  const BallFlightModel model;
  BallState x;
  x << 1.0, 0.5, 1.0, 5.0, -2.0, 3.0;
  BallJacobian jac;
  PropagateBall(model, x, 0.1, &jac);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT((NumericColumn(model, x, 0.1, i) - jac.col(i)).norm(), 1e-6) << i;
  }
  // Rolling: the floor holds z and v_z.
  BallState roll;
  roll << 0.0, 0.0, model.radius, 2.0, 1.0, 0.0;
  PropagateBall(model, roll, 0.1, &jac);
  EXPECT_TRUE(jac.row(2).isZero());
  EXPECT_TRUE(jac.row(5).isZero());
}

TEST(StuttgartBallFlight, ValidateNamesTheBrokenRule) {
  EXPECT_FALSE(BallFlightModel{}.Validate());
  BallFlightModel m;
  m.restitution = 1.0;
  ASSERT_TRUE(m.Validate());
  EXPECT_EQ(m.Validate()->key, "restitution");
  m = {};
  m.max_step = 0.0;
  EXPECT_EQ(m.Validate()->key, "max_step");
}

}  // namespace
}  // namespace omnisim::localization
