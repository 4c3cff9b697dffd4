// The paper's four single-frame methods (localization/stuttgart.h) on synthetic detections of
// known balls through the shipped camera files (stuttgart_fixtures.h): each is exact where its
// assumptions hold, to what a circle fitted to the ball's (slightly elliptic) image allows.
#include "omnisim/localization/stuttgart.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "stuttgart_fixtures.h"

namespace omnisim::localization {
namespace {

using testing::DetectBall;
using testing::ObserveBall;
using testing::StuttgartFront;
using testing::StuttgartOmni;
using Vec3 = Eigen::Vector3d;

constexpr double kR = kStuttgartBallRadius;

// Balls 1.3 to 3 m ahead (a ground ball nearer than 1.3 m leaves the front camera's view at the
// bottom), within 15 degrees of ahead, centre at `height`: the paper's static test (Sec. IV).
std::vector<Vec3> StaticBalls(double height) {
  std::vector<Vec3> balls;
  for (const double d : {1.3, 1.75, 2.25, 3.0}) {
    for (const double phi_deg : {-15.0, 0.0, 15.0}) {
      const double phi = phi_deg * core::kDegToRad;
      balls.emplace_back(d * std::cos(phi), d * std::sin(phi), height);
    }
  }
  return balls;
}

double AngleDeg(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * core::kRadToDeg; }

struct RayPair {
  BallRay omni, front;
};

RayPair Observe(const Vec3& robot_p_ball) {
  const std::optional<BallRay> omni = ObserveBall(StuttgartOmni(), robot_p_ball, 1.0);
  const std::optional<BallRay> front = ObserveBall(StuttgartFront(), robot_p_ball, 1.0);
  EXPECT_TRUE(omni && front) << robot_p_ball.transpose();
  return {omni.value_or(BallRay{}), front.value_or(BallRay{})};
}

// The largest error of a method over the static balls on the floor and at 0.4 m, each divided by
// scale(ball, rays) (1 for metres); infinity (and a failure) where the method gives nothing.
double WorstError(const std::function<std::optional<Vec3>(const RayPair&)>& method,
                  const std::function<double(const Vec3&, const RayPair&)>& scale) {
  double worst = 0.0;
  for (const double h : {kR, 0.4}) {
    for (const Vec3& p : StaticBalls(h)) {
      const RayPair rays = Observe(p);
      const std::optional<Vec3> est = method(rays);
      if (!est) {
        ADD_FAILURE() << "no estimate for " << p.transpose();
        return std::numeric_limits<double>::infinity();
      }
      worst = std::max(worst, (*est - p).norm() / scale(p, rays));
    }
  }
  return worst;
}

TEST(StuttgartBallRay, PointsAtTheCentreWithTheSubtendedAngle) {
  for (const MountedCamera& cam : {StuttgartOmni(), StuttgartFront()}) {
    double worst_dir = 0.0, worst_alpha = 0.0;
    for (const double h : {kR, 0.4}) {
      for (const Vec3& p : StaticBalls(h)) {
        const std::optional<BallRay> ray = ObserveBall(cam, p, 2.5);
        ASSERT_TRUE(ray) << p.transpose();
        EXPECT_EQ(ray->camera, cam.id);
        EXPECT_EQ(ray->stamp, 2.5);
        EXPECT_NEAR(ray->direction.norm(), 1.0, 1e-9);
        EXPECT_TRUE(ray->origin.isApprox(cam.robot_T_sensor.translation(), 1e-12));
        EXPECT_GT(ray->direction_covariance.trace(), 0.0);
        ASSERT_TRUE(ray->angular_radius && ray->range_rel_sigma);
        const double dist = (p - ray->origin).norm();
        worst_dir = std::max(worst_dir, AngleDeg(ray->direction, p - ray->origin));
        worst_alpha = std::max(worst_alpha, std::abs(*ray->angular_radius / std::asin(kR / dist) - 1.0));
      }
    }
    std::printf("%s: centre ray error <= %.4f deg, angular radius error <= %.3f %%\n",
                std::string(cam.camera->model_name()).c_str(), worst_dir, 100.0 * worst_alpha);
    EXPECT_LT(worst_dir, 0.02);
    EXPECT_LT(worst_alpha, 0.005);
  }
}

// The covariance MakeBallRay reports is the spread of the rays of noisy detections.
TEST(StuttgartBallRay, CovarianceIsThePixelNoiseThroughTheModel) {
  for (const MountedCamera& cam : {StuttgartOmni(), StuttgartFront()}) {
    const Vec3 p(2.5, 0.6, 0.3);
    // The centre pixel's ray alone (no radius, so no silhouette cone replaces it).
    const auto centre_ray = [&cam](BallDetection d) {
      d.radius_px = 0.0;
      return MakeBallRay(d, cam, 0.0);
    };
    const std::optional<BallDetection> exact = DetectBall(cam, p);
    ASSERT_TRUE(exact);
    const std::optional<BallRay> nominal = centre_ray(*exact);
    ASSERT_TRUE(nominal);
    core::Rng rng(12);
    const testing::DetectionNoise noise{BallRayOptions{}.pixel_sigma, 0.0};  // the pixel noise the rays assume
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      const std::optional<BallDetection> d = DetectBall(cam, p, kR, noise, &rng);
      ASSERT_TRUE(d);
      const std::optional<BallRay> ray = centre_ray(*d);
      ASSERT_TRUE(ray);
      const Vec3 e = ray->direction - nominal->direction;
      scatter += e * e.transpose() / n;
    }
    const double ratio = scatter.trace() / nominal->direction_covariance.trace();
    std::printf("%s: sample/predicted direction variance %.3f\n", std::string(cam.camera->model_name()).c_str(), ratio);
    EXPECT_NEAR(ratio, 1.0, 0.2);
  }
}

TEST(StuttgartMethods, OmniIsExactForAGroundBall) {
  double worst = 0.0;
  for (const Vec3& p : StaticBalls(kR)) {
    const std::optional<Vec3> est = EstimateOmni(Observe(p).omni);
    ASSERT_TRUE(est);
    worst = std::max(worst, (*est - p).norm());
  }
  std::printf("omni, ground balls: error <= %.2f mm\n", 1e3 * worst);
  EXPECT_LT(worst, 0.002);
}

// A raised ball is put where its ray meets the floor plane: farther out along the same bearing
// (the paper's Fig. 2 and its "overestimated distances").
TEST(StuttgartMethods, OmniMisplacesARaisedBallAlongItsRay) {
  for (const Vec3& p : StaticBalls(0.4)) {
    const RayPair rays = Observe(p);
    const std::optional<Vec3> est = EstimateOmni(rays.omni);
    ASSERT_TRUE(est);
    const Vec3 o = rays.omni.origin;
    const Vec3 expected = o + (kR - o.z()) / (p.z() - o.z()) * (p - o);
    EXPECT_LT((*est - expected).norm(), 0.003 * (expected - o).norm()) << p.transpose();
    EXPECT_GT(est->head<2>().norm(), 1.7 * p.head<2>().norm());
    EXPECT_NEAR(std::atan2(est->y(), est->x()), std::atan2(p.y(), p.x()), 1e-3);
  }
}

TEST(StuttgartMethods, PerspectiveIsExactFromSize) {
  // On the optical axis the image is a circle and the size range exact.
  const Vec3 ahead(testing::kFrontAhead + 2.0, 0.0, 0.5);
  const std::optional<Vec3> on_axis = EstimatePerspective(Observe(ahead).front);
  ASSERT_TRUE(on_axis);
  EXPECT_LT((*on_axis - ahead).norm(), 1e-6);
  const double worst = WorstError([](const RayPair& r) { return EstimatePerspective(r.front); },
                                  [](const Vec3& p, const RayPair& r) { return (p - r.front.origin).norm(); });
  // Off the axis the image is an ellipse (up to 30 degrees off axis here) and a fitted circle
  // lies inside it radially and outside it across: the cone through it is 0.4 % off in size.
  std::printf("perspective: error <= %.3f %% of the range\n", 100.0 * worst);
  EXPECT_LT(worst, 0.005);
}

TEST(StuttgartMethods, TriangulationIsExactForSynchronizedRays) {
  const double worst = WorstError([](const RayPair& r) { return EstimateTriangulation(r.omni, r.front); },
                                  [](const Vec3&, const RayPair&) { return 1.0; });
  std::printf("triangulation, synchronized: error <= %.2f mm\n", 1e3 * worst);
  EXPECT_LT(worst, 0.002);
}

// The paper's Sec. III.B: "the tracking of moving objects results in skew lines, when it is not
// possible to synchronize the cameras". A ball crossing at 6 m/s, the front frame half a 30 Hz
// period older than the omni frame: the ball moved 10 cm in between.
TEST(StuttgartMethods, TriangulationIsBiasedForUnsynchronizedRays) {
  const Vec3 velocity(0.0, 6.0, 0.0);
  const double lag = 1.0 / 60.0;
  for (const Vec3& p : StaticBalls(0.4)) {
    const std::optional<BallRay> omni = ObserveBall(StuttgartOmni(), p, 1.0);
    const std::optional<BallRay> front = ObserveBall(StuttgartFront(), p - lag * velocity, 1.0 - lag);
    ASSERT_TRUE(omni && front);
    const std::optional<Vec3> est = EstimateTriangulation(*omni, *front);
    ASSERT_TRUE(est);
    EXPECT_GT((*est - p).norm(), 0.03) << p.transpose();
  }
}

TEST(StuttgartMethods, CombinationIsExact) {
  const double worst = WorstError(
      [](const RayPair& r) {
        const std::optional<Vec3> est = EstimateCombination(r.omni, r.front);
        if (est) {  // the bearing is the omni camera's alone
          EXPECT_NEAR(std::atan2(est->y(), est->x()), std::atan2(r.omni.direction.y(), r.omni.direction.x()), 1e-12);
        }
        return est;
      },
      [](const Vec3& p, const RayPair&) { return p.head<2>().norm(); });
  // d is the perspective camera's size range: its 0.4 % off the axis (above).
  std::printf("combination: error <= %.3f %% of d\n", 100.0 * worst);
  EXPECT_LT(worst, 0.005);
}

TEST(StuttgartMethods, UndefinedGeometryIsNulloptNeverNan) {
  BallRay omni;
  omni.origin = Vec3(0.0, 0.0, 0.8);
  omni.direction = Vec3(1.0, 0.0, 0.0);  // level: never meets the floor plane
  EXPECT_FALSE(EstimateOmni(omni));
  omni.direction = Vec3(0.0, 0.0, 1.0);  // up
  EXPECT_FALSE(EstimateOmni(omni));
  omni.direction = Vec3(0.0, 0.0, -1.0);  // straight down: a ground point, but no bearing
  EXPECT_TRUE(EstimateOmni(omni));
  BallRay front;
  front.camera = StereoCamera::kPerspective;
  front.origin = Vec3(0.1, 0.0, 0.5);
  front.direction = Vec3(1.0, 0.0, 0.0);
  EXPECT_FALSE(EstimatePerspective(front));  // no size
  EXPECT_FALSE(EstimateCombination(omni, front));
  front.angular_radius = 0.05;
  EXPECT_FALSE(EstimateCombination(omni, front));  // the omni ray has no bearing
  // Parallel rays, and rays that meet behind a camera.
  omni.direction = Vec3(1.0, 0.0, 0.0);
  EXPECT_FALSE(EstimateTriangulation(omni, front));
  omni.direction = Vec3(-1.0, 0.0, -0.3).normalized();
  EXPECT_FALSE(EstimateTriangulation(omni, front));
  // Detections that do not unproject, or are not numbers.
  const MountedCamera cam = StuttgartFront();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(MakeBallRay({Eigen::Vector2d(nan, 100.0), 5.0, std::nullopt}, cam, 0.0));
  EXPECT_FALSE(MakeBallRay({Eigen::Vector2d(-50.0, 100.0), 5.0, std::nullopt}, cam, 0.0));
  EXPECT_FALSE(MakeBallRay({Eigen::Vector2d(300.0, 200.0), 5.0, std::nullopt}, cam, nan));
  EXPECT_FALSE(MakeBallRay({Eigen::Vector2d(320.0, 240.0), 5.0, std::nullopt}, MountedCamera{}, 0.0));
  const std::optional<BallRay> no_size = MakeBallRay({Eigen::Vector2d(320.0, 240.0), nan, std::nullopt}, cam, 0.0);
  ASSERT_TRUE(no_size);
  EXPECT_FALSE(no_size->angular_radius);
  EXPECT_FALSE(EstimatePerspective(*no_size));
  // The omni image's centre is the blind zone; its rim lies beyond the image circle.
  const MountedCamera omni_cam = StuttgartOmni();
  EXPECT_FALSE(MakeBallRay({Eigen::Vector2d(319.5, 239.5), 3.0, std::nullopt}, omni_cam, 0.0));
  // A ball cut by the image border keeps its ray; whatever the methods give is finite.
  core::Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const BallDetection d{Eigen::Vector2d(640.0 * rng.Uniform01(), 480.0 * rng.Uniform01()), 40.0 * rng.Uniform01(),
                          std::nullopt};
    const std::optional<BallRay> o = MakeBallRay(d, omni_cam, 0.0);
    const std::optional<BallRay> f = MakeBallRay(d, cam, 0.0);
    for (const std::optional<BallRay>& r : {o, f}) {
      if (!r) continue;
      EXPECT_TRUE(r->direction.allFinite() && r->direction_covariance.allFinite());
      if (r->angular_radius) {
        EXPECT_TRUE(std::isfinite(*r->angular_radius) && *r->angular_radius > 0.0);
      }
    }
    if (!o || !f) continue;
    for (const std::optional<Vec3>& e : {EstimateOmni(*o), EstimatePerspective(*f), EstimateTriangulation(*o, *f),
                                         EstimateCombination(*o, *f)}) {
      if (e) {
        EXPECT_TRUE(e->allFinite());
      }
    }
  }
}


TEST(StuttgartOptions, ValidateNamesTheBrokenRule) {
  EXPECT_FALSE(BallRayOptions{}.Validate());
  EXPECT_FALSE(StereoOptions{}.Validate());
  BallRayOptions ray;
  ray.rim_samples = 3;
  ASSERT_TRUE(ray.Validate());
  EXPECT_EQ(ray.Validate()->key, "rim_samples");
  ray = {};
  ray.pixel_sigma = 0.0;
  EXPECT_EQ(ray.Validate()->key, "pixel_sigma");
  StereoOptions stereo;
  stereo.min_ray_angle_deg = 0.0;
  EXPECT_EQ(stereo.Validate()->key, "min_ray_angle_deg");
  stereo = {};
  stereo.max_range = 0.05;
  EXPECT_EQ(stereo.Validate()->key, "max_range");
}

}  // namespace
}  // namespace omnisim::localization
