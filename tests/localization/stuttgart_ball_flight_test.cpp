// The tracker's ball model (localization/stuttgart_ball_flight.h) against an independent
// fine integration of the same physics (stuttgart_flight_truth.h).
#include "omnisim/localization/stuttgart_ball_flight.h"

#include <cmath>
#include <cstdio>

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

TEST(StuttgartBallFlight, JacobianMatchesFiniteDifferences) {
  const BallFlightModel model;
  BallState x;
  x << 1.0, 0.5, 1.0, 5.0, -2.0, 3.0;
  BallJacobian jac;
  PropagateBall(model, x, 0.1, &jac);
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    BallState up = x, down = x;
    up(i) += h;
    down(i) -= h;
    const BallState column = (PropagateBall(model, up, 0.1) - PropagateBall(model, down, 0.1)) / (2 * h);
    EXPECT_LT((column - jac.col(i)).norm(), 1e-6) << i;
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
