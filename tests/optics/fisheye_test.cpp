// FisheyeCamera (Pajdla-Bakstein) against values computed by hand, its parameter rules, and
// the inversion of r(theta).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera_params.h"
#include "omnisim/core/math.h"
#include "omnisim/optics/fisheye.h"

namespace omnisim::optics::testing {
namespace {

struct TableRow {
  double theta_deg;
  double phi_deg;
  double u;  // expected, pixels
  double v;
};

Vec3 Direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// Project(direction) must hit the hand-computed pixel to 1e-9 px; Unproject of that pixel
// must give back theta (and phi) to 1e-12 rad.
void ExpectTable(const FisheyeCamera& camera, const std::vector<TableRow>& table) {
  constexpr double kPixelTol = 1e-9;
  constexpr double kAngleTol = 1e-12;
  for (const TableRow& row : table) {
    SCOPED_TRACE("theta " + std::to_string(row.theta_deg) + " deg, phi " +
                 std::to_string(row.phi_deg) + " deg");
    const double theta = row.theta_deg * core::kDegToRad;
    const double phi = row.phi_deg * core::kDegToRad;
    const Vec2 expected(row.u, row.v);
    for (const double distance : {0.1, 1.0, 7.0}) {
      const auto px = camera.Project(distance * Direction(theta, phi));
      ASSERT_TRUE(px.has_value());
      EXPECT_NEAR(px->x(), expected.x(), kPixelTol);
      EXPECT_NEAR(px->y(), expected.y(), kPixelTol);
    }
    const auto ray = camera.Unproject(expected);
    ASSERT_TRUE(ray.has_value());
    const Vec3& d = ray->direction;
    EXPECT_NEAR(std::atan2(std::hypot(d.x(), d.y()), d.z()), theta, kAngleTol);
    if (row.theta_deg > 0.0) {
      // phi compared on the circle: the angle between (cos, sin) pairs.
      const double dphi = std::atan2(std::sin(std::atan2(d.y(), d.x()) - phi),
                                     std::cos(std::atan2(d.y(), d.x()) - phi));
      EXPECT_NEAR(dphi, 0.0, kAngleTol);
    }
    EXPECT_EQ(ray->origin, Vec3::Zero());
  }
}

// a = 230, b = 2, c = 0 (the equidistant-like Gamallo lens), u0 = 320, v0 = 240, beta = 1:
// r(theta) = 230 tan(theta / 2).
TEST(FisheyeCamera, ProjectMatchesHandComputedTable) {
  const FisheyeCamera camera(FisheyeSetA());
  const double s2 = std::sqrt(2.0);
  const double s3 = std::sqrt(3.0);
  ExpectTable(camera, {
      // theta = 0: the principal point, whatever phi.
      {0.0, 0.0, 320.0, 240.0},
      // theta = 90: r = 230 tan(45) = 230 exactly.
      {90.0, 0.0, 550.0, 240.0},
      {90.0, 90.0, 320.0, 470.0},
      {90.0, 180.0, 90.0, 240.0},
      // phi = 45: r cos = r sin = 230 / sqrt(2) = 115 sqrt(2) = 162.63455967290594.
      {90.0, 45.0, 320.0 + 115.0 * s2, 240.0 + 115.0 * s2},
      // theta = 45: tan(22.5) = sqrt(2) - 1, r = 95.26911934581189.
      {45.0, 90.0, 320.0, 240.0 + 230.0 * (s2 - 1.0)},
      // theta = 30: tan(15) = 2 - sqrt(3), r = 61.628314259158245.
      {30.0, 180.0, 320.0 - 230.0 * (2.0 - s3), 240.0},
      // theta = 60: tan(30) = 1 / sqrt(3), r = 132.79056191361394.
      {60.0, 270.0, 320.0, 240.0 - 230.0 / s3},
      // r cos(60) = 115 / sqrt(3) = 66.39528095680697, r sin(60) = 230/sqrt(3) sqrt(3)/2 = 115.
      {60.0, 60.0, 320.0 + 115.0 / s3, 355.0},
  });
}

// a = 150, b = 3, c = 40, d = 3, u0 = 250.5, v0 = 190.25, beta = 1.25:
// r(theta) = 150 tan(theta / 3) + 40 sin(theta / 3), v scaled by 1.25.
TEST(FisheyeCamera, ProjectMatchesHandComputedTableWithSineTermAndAspect) {
  const FisheyeCamera camera(FisheyeSetB());
  const double s2 = std::sqrt(2.0);
  const double s3 = std::sqrt(3.0);
  const double s6 = std::sqrt(6.0);
  ExpectTable(camera, {
      {0.0, 0.0, 250.5, 190.25},
      // theta = 90: tan(30) = 1/sqrt(3), sin(30) = 1/2: r = 50 sqrt(3) + 20 = 106.60254037844386.
      {90.0, 0.0, 270.5 + 50.0 * s3, 190.25},
      // v = 190.25 - 1.25 r = 165.25 - 62.5 sqrt(3) = 56.996824526945176.
      {90.0, 270.0, 250.5, 165.25 - 62.5 * s3},
      // theta = 135: tan(45) = 1, sin(45) = sqrt(2)/2: r = 150 + 20 sqrt(2) = 178.2842712474619.
      {135.0, 180.0, 100.5 - 20.0 * s2, 190.25},
      // u = 250.5 + r / 2 = 325.5 + 10 sqrt(2) = 339.64213562373095,
      // v = 190.25 + 1.25 r sqrt(3)/2 = 190.25 + 93.75 sqrt(3) + 12.5 sqrt(6) = 383.24838499437203.
      {135.0, 60.0, 325.5 + 10.0 * s2, 190.25 + 93.75 * s3 + 12.5 * s6},
      // theta = 45: tan(15) = 2 - sqrt(3), sin(15) = (sqrt(6) - sqrt(2)) / 4:
      // r = 300 - 150 sqrt(3) + 10 sqrt(6) - 10 sqrt(2) = 50.54514066876922, v = 253.43142583596153.
      {45.0, 90.0, 250.5, 190.25 + 1.25 * (300.0 - 150.0 * s3 + 10.0 * s6 - 10.0 * s2)},
  });
}

// Theta(Radius(theta)) == theta to 1e-12 rad over [0, max_theta]; nullopt outside
// [0, r(max_theta)]; RadiusSlope is the derivative of Radius.
TEST(FisheyeCamera, ThetaInvertsRadius) {
  for (const auto& params : {FisheyeSetA(), FisheyeSetB(), FisheyeSetC()}) {
    const FisheyeCamera camera(params);
    constexpr int kSamples = 20000;
    double max_error = 0.0;
    for (int i = 0; i <= kSamples; ++i) {
      const double theta = params.max_theta * i / kSamples;
      const auto back = camera.Theta(camera.Radius(theta));
      ASSERT_TRUE(back.has_value()) << "theta " << theta;
      max_error = std::max(max_error, std::abs(*back - theta));
      // Central difference, step 1e-6 rad: error O(1e-12) relative to the slope.
      if (i > 0 && i < kSamples) {
        const double h = 1e-6;
        const double numeric = (camera.Radius(theta + h) - camera.Radius(theta - h)) / (2.0 * h);
        EXPECT_NEAR(camera.RadiusSlope(theta), numeric, 1e-6 * std::abs(numeric))
            << "theta " << theta;
      }
    }
    EXPECT_LT(max_error, 1e-12);
    std::printf("[ measure ] fisheye a=%g: max |Theta(Radius(theta)) - theta| = %.2e rad\n",
                params.a, max_error);
    const double r_max = camera.Radius(params.max_theta);
    EXPECT_EQ(camera.Theta(0.0), 0.0);
    ASSERT_TRUE(camera.Theta(r_max).has_value());
    EXPECT_NEAR(*camera.Theta(r_max), params.max_theta, 1e-12);
    EXPECT_FALSE(camera.Theta(std::nextafter(r_max, 2.0 * r_max)).has_value());
    EXPECT_FALSE(camera.Theta(-1e-12).has_value());
    EXPECT_FALSE(camera.Theta(std::numeric_limits<double>::quiet_NaN()).has_value());
    EXPECT_FALSE(camera.Theta(std::numeric_limits<double>::infinity()).has_value());
  }
}

struct RuleCase {
  const char* what;
  void (*mutate)(FisheyeCamera::Params&);
  const char* key;  // expected ParamError::key
};

TEST(FisheyeCamera, ValidateRejectsImpossibleLenses) {
  const RuleCase cases[] = {
      // r'(0) = a/b + c/d = 115 - 300 < 0: r decreases from the start.
      {"c strongly negative", [](auto& p) { p.c = -300.0; }, "lens"},
      // r' = 50 / cos^2(theta/2) + 150 cos(5 theta) < 0 around theta = 36 deg: r increases,
      // then falls back, then increases again.
      {"wiggling sine term",
       [](auto& p) {
         p.a = 100.0;
         p.c = 30.0;
         p.d = 0.2;
         p.max_theta = 90.0 * core::kDegToRad;
       },
       "lens"},
      // b must exceed 2 max_theta / pi: 2 * 100 / 180 = 1.111...
      {"b too small for max_theta",
       [](auto& p) {
         p.max_theta = 100.0 * core::kDegToRad;
         p.b = 1.1;
       },
       "lens.b"},
      {"b exactly 2 max_theta / pi",
       [](auto& p) {
         p.max_theta = 90.0 * core::kDegToRad;
         p.b = 1.0;
       },
       "lens.b"},
      {"b = 0", [](auto& p) { p.b = 0.0; }, "lens.b"},
      {"b < 0", [](auto& p) { p.b = -2.0; }, "lens.b"},
      {"d = 0", [](auto& p) { p.d = 0.0; }, "lens.d"},
      {"beta = 0", [](auto& p) { p.beta = 0.0; }, "lens.beta"},
      {"beta < 0", [](auto& p) { p.beta = -1.0; }, "lens.beta"},
      {"max_theta = 0", [](auto& p) { p.max_theta = 0.0; }, "lens.max_theta_deg"},
      {"max_theta < 0", [](auto& p) { p.max_theta = -0.1; }, "lens.max_theta_deg"},
      {"max_theta = 180 deg", [](auto& p) { p.max_theta = core::kPi; }, "lens.max_theta_deg"},
      {"max_theta = 200 deg", [](auto& p) { p.max_theta = 200.0 * core::kDegToRad; }, "lens.max_theta_deg"},
      {"a NaN", [](auto& p) { p.a = std::numeric_limits<double>::quiet_NaN(); }, "lens.a"},
      {"c infinite", [](auto& p) { p.c = std::numeric_limits<double>::infinity(); }, "lens.c"},
      {"principal point outside", [](auto& p) { p.u0 = 640.0; }, "lens.u0"},
      {"principal point above", [](auto& p) { p.v0 = -0.6; }, "lens.u0"},
      {"image width 0", [](auto& p) { p.image.width = 0; }, "image.width"},
      {"image height too large", [](auto& p) { p.image.height = 16385; }, "image.height"},
  };
  for (const RuleCase& c : cases) {
    SCOPED_TRACE(c.what);
    FisheyeCamera::Params p = FisheyeSetA();
    c.mutate(p);
    const auto error = FisheyeCamera::Validate(p);
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ(error->key, c.key);
    EXPECT_FALSE(error->rule.empty());
    EXPECT_THROW(FisheyeCamera{p}, std::invalid_argument);
  }
}

TEST(FisheyeCamera, ValidateAcceptsEdgeCases) {
  for (const auto& params : {FisheyeSetA(), FisheyeSetB(), FisheyeSetC()}) {
    EXPECT_FALSE(FisheyeCamera::Validate(params).has_value());
    EXPECT_NO_THROW(FisheyeCamera{params});
  }
  FisheyeCamera::Params p = FisheyeSetA();
  p.max_theta = 100.0 * core::kDegToRad;
  p.b = 1.12;  // just above 2 * 100 / 180
  EXPECT_FALSE(FisheyeCamera::Validate(p).has_value());
  p = FisheyeSetA();
  p.c = -100.0;  // r'(0) = 115 - 100 > 0 and r' grows: still monotonic
  EXPECT_FALSE(FisheyeCamera::Validate(p).has_value());
  p = FisheyeSetA();
  p.a = 0.0;  // pure sine lens r = 300 sin(theta / 1.2), increasing up to 108 deg
  p.c = 300.0;
  p.d = 1.2;
  EXPECT_FALSE(FisheyeCamera::Validate(p).has_value());
}

}  // namespace
}  // namespace omnisim::optics::testing
