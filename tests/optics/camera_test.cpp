// Camera, the variant over the four models: names, centrality, that it forwards Project,
// Unproject and image() to the wrapped model unchanged, and its geometry queries (the
// viewpoints of the rays, the perspective frustum).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "camera_invariants.h"
#include "camera_params.h"
#include "omnisim/optics/camera.h"

namespace omnisim::optics::testing {
namespace {

template <class Model>
void ExpectForwards(const Model& model, const char* name, bool central) {
  SCOPED_TRACE(name);
  const Camera camera(model);
  EXPECT_EQ(camera.model_name(), name);
  EXPECT_EQ(camera.is_central(), central);
  ASSERT_TRUE(std::holds_alternative<Model>(camera.model()));
  const Model& wrapped = std::get<Model>(camera.model());
  EXPECT_EQ(&camera.image(), &wrapped.image());
  EXPECT_EQ(camera.image().width, model.image().width);
  EXPECT_EQ(camera.image().height, model.image().height);

  // Same answers, bit for bit, on pixels in and around the image and points all around.
  std::mt19937 rng(5u);
  const ImageSize& image = model.image();
  std::uniform_real_distribution<double> u(-0.2 * image.width, 1.2 * image.width);
  std::uniform_real_distribution<double> v(-0.2 * image.height, 1.2 * image.height);
  int rays = 0;
  int pixels = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 px(u(rng), v(rng));
    const auto expected = model.Unproject(px);
    const auto got = camera.Unproject(px);
    ASSERT_EQ(got.has_value(), expected.has_value()) << "px " << px.transpose();
    if (got) {
      ++rays;
      EXPECT_EQ(got->origin, expected->origin);
      EXPECT_EQ(got->direction, expected->direction);
    }
    const Vec3 p = detail::LogUniform(rng, 0.01, 30.0) * detail::RandomDirection(rng);
    const auto expected_px = model.Project(p);
    const auto got_px = camera.Project(p);
    ASSERT_EQ(got_px.has_value(), expected_px.has_value()) << "p " << p.transpose();
    if (got_px) {
      ++pixels;
      EXPECT_EQ(*got_px, *expected_px);
    }
  }
  EXPECT_GT(rays, 100);
  EXPECT_GT(pixels, 100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(camera.Project(Vec3(nan, 0.0, 1.0)).has_value());
  EXPECT_FALSE(camera.Unproject(Vec2(nan, 0.0)).has_value());
}

TEST(Camera, ForwardsToEachModel) {
  ExpectForwards(PerspectiveCamera(PerspectiveSetB()), "perspective", true);
  ExpectForwards(HyperbolicCamera(HyperbolicSetB()), "hyperbolic", true);
  ExpectForwards(ConicalCamera(ConicalSetB()), "conical", false);
  ExpectForwards(FisheyeCamera(FisheyeSetB()), "fisheye", true);
}

TEST(Camera, IsCentralMatchesTheRays) {
  // is_central() is true exactly when every ray starts at the sensor origin.
  const Camera cameras[] = {Camera(PerspectiveCamera(PerspectiveSetA())),
                            Camera(HyperbolicCamera(HyperbolicSetA())),
                            Camera(ConicalCamera(ConicalSetA())),
                            Camera(FisheyeCamera(FisheyeSetA()))};
  for (const Camera& camera : cameras) {
    SCOPED_TRACE(std::string(camera.model_name()));
    std::mt19937 rng(6u);
    bool all_at_origin = true;
    int rays = 0;
    for (int i = 0; i < 2000; ++i) {
      const auto ray = camera.Unproject(detail::RandomPixel(rng, camera.image()));
      if (!ray) continue;
      ++rays;
      all_at_origin = all_at_origin && ray->origin == Vec3::Zero();
    }
    EXPECT_GT(rays, 100);
    EXPECT_EQ(camera.is_central(), all_at_origin);
  }
}

TEST(Camera, CentralCamerasHaveNoViewpointCircle) {
  // A central camera's rays start at their viewpoint, the sensor origin.
  const Camera cameras[] = {Camera(PerspectiveCamera(PerspectiveSetC())),
                            Camera(HyperbolicCamera(HyperbolicSetC())),
                            Camera(FisheyeCamera(FisheyeSetC()))};
  for (const Camera& camera : cameras) {
    SCOPED_TRACE(std::string(camera.model_name()));
    EXPECT_FALSE(camera.viewpoint_circle().has_value());
    std::mt19937 rng(7u);
    int rays = 0;
    for (int i = 0; i < 2000; ++i) {
      const auto ray = camera.Unproject(detail::RandomPixel(rng, camera.image()));
      if (!ray) continue;
      ++rays;
      EXPECT_EQ(camera.ViewpointDistance(*ray), 0.0);
    }
    EXPECT_GT(rays, 100);
  }
}

TEST(Camera, ConicalRaysPassThroughTheirViewpointsOnTheCircle) {
  // Each reflected ray, extended backwards by ViewpointDistance, reaches the pinhole's mirror
  // image in the cone's tangent plane: as far from the mirror point as the pinhole, at the
  // opposite azimuth, on the circle z = -D cos(2 tau), radius D sin(2 tau) (the test's own
  // formulas, docs/rendering.md).
  const ConicalCamera::Params sets[] = {ConicalSetA(), ConicalSetB(), ConicalSetC()};
  for (const ConicalCamera::Params& params : sets) {
    const ConicalCamera model(params);
    const Camera camera(model);
    const double d = params.pinhole_distance;
    const double tau = params.half_angle;
    const auto circle = camera.viewpoint_circle();
    ASSERT_TRUE(circle.has_value());
    EXPECT_NEAR(circle->centre.x(), 0.0, 1e-15);
    EXPECT_NEAR(circle->centre.y(), 0.0, 1e-15);
    EXPECT_NEAR(circle->centre.z(), -d * std::cos(2.0 * tau), 1e-15);
    EXPECT_NEAR(circle->radius, d * std::sin(2.0 * tau), 1e-15);
    std::mt19937 rng(8u);
    int rays = 0;
    double max_error = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const auto ray = camera.Unproject(detail::RandomPixel(rng, camera.image()));
      if (!ray) continue;
      ++rays;
      const Vec3& m = ray->origin;
      const double distance = camera.ViewpointDistance(*ray);
      const Vec3 viewpoint = ray->origin - distance * ray->direction;
      ASSERT_GT(distance, 0.0);
      EXPECT_NEAR(distance, (m - model.pinhole_position()).norm(), 1e-12);
      EXPECT_NEAR((viewpoint - model.VirtualPinhole(m)).norm(), 0.0, 1e-12);
      const double r_m = std::hypot(m.x(), m.y());
      const Vec3 expected(-circle->radius * m.x() / r_m, -circle->radius * m.y() / r_m,
                          circle->centre.z());
      max_error = std::max(max_error, (viewpoint - expected).norm());
    }
    EXPECT_GT(rays, 500);
    EXPECT_LT(max_error, 1e-12) << "viewpoints off the circle by up to " << max_error << " m";
  }
}

TEST(Camera, PerspectiveFrustumIsBoundedByTheImageEdges) {
  const PerspectiveCamera::Params sets[] = {PerspectiveSetA(), PerspectiveSetB(),
                                            PerspectiveSetC()};
  for (const PerspectiveCamera::Params& params : sets) {
    const Camera camera{PerspectiveCamera(params)};
    const auto frustum = camera.perspective_frustum();
    ASSERT_TRUE(frustum.has_value());
    const double w = params.image.width;
    const double h = params.image.height;
    // The rays through the image's outer edges have the frustum's tangents.
    const auto tangents = [&](double u, double v) {
      const auto ray = camera.Unproject(Vec2(u, v));
      EXPECT_TRUE(ray.has_value()) << u << ", " << v;
      return ray ? Vec2(ray->direction.x() / ray->direction.z(),
                        ray->direction.y() / ray->direction.z())
                 : Vec2(0.0, 0.0);
    };
    constexpr double kInside = 1e-9;  // px inside the last pixel's outer edge
    EXPECT_NEAR(tangents(-0.5, -0.5).x(), frustum->x_min, 1e-12);
    EXPECT_NEAR(tangents(-0.5, -0.5).y(), frustum->y_min, 1e-12);
    EXPECT_NEAR(tangents(w - 0.5 - kInside, h - 0.5 - kInside).x(), frustum->x_max, 1e-9);
    EXPECT_NEAR(tangents(w - 0.5 - kInside, h - 0.5 - kInside).y(), frustum->y_max, 1e-9);
    // Directions just inside the frustum are imaged, just outside not.
    const double xm = 0.5 * (frustum->x_min + frustum->x_max);
    const double ym = 0.5 * (frustum->y_min + frustum->y_max);
    constexpr double kEps = 1e-7;  // tangent units
    EXPECT_TRUE(camera.Project(Vec3(frustum->x_min + kEps, ym, 1.0)).has_value());
    EXPECT_FALSE(camera.Project(Vec3(frustum->x_min - kEps, ym, 1.0)).has_value());
    EXPECT_TRUE(camera.Project(Vec3(frustum->x_max - kEps, ym, 1.0)).has_value());
    EXPECT_FALSE(camera.Project(Vec3(frustum->x_max + kEps, ym, 1.0)).has_value());
    EXPECT_TRUE(camera.Project(Vec3(xm, frustum->y_min + kEps, 1.0)).has_value());
    EXPECT_FALSE(camera.Project(Vec3(xm, frustum->y_min - kEps, 1.0)).has_value());
    EXPECT_TRUE(camera.Project(Vec3(xm, frustum->y_max - kEps, 1.0)).has_value());
    EXPECT_FALSE(camera.Project(Vec3(xm, frustum->y_max + kEps, 1.0)).has_value());
  }
  EXPECT_FALSE(Camera(HyperbolicCamera(HyperbolicSetA())).perspective_frustum().has_value());
  EXPECT_FALSE(Camera(ConicalCamera(ConicalSetA())).perspective_frustum().has_value());
  EXPECT_FALSE(Camera(FisheyeCamera(FisheyeSetA())).perspective_frustum().has_value());
}

}  // namespace
}  // namespace omnisim::optics::testing
