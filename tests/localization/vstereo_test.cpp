// The coaxial stereo of the omni-directional vertical stereo paper (localization/vstereo.h) on
// exact and on noisy rays, with the rig of scenes/vertical_stereo.yaml (foci at 0.40 and 0.70 m)
// and the shipped camera files' fields of view.
#include "omnisim/localization/vstereo.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "omnisim/config/camera_file.h"
#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"
#include "omnisim/core/random.h"

namespace omnisim::localization {
namespace {

using core::kDegToRad;
using Eigen::Vector3d;

// scenes/vertical_stereo.yaml mounts the lower camera's focus at 0.40 m, the upper's at 0.70 m.
const VerticalRig kRig{0.40, 0.70};

Vector3d RayFrom(double bz, const Vector3d& p_robot) {
  return (p_robot - Vector3d(0.0, 0.0, bz)).normalized();
}

const optics::HyperbolicCamera& Hyperbolic(const optics::Camera& camera) {
  return std::get<optics::HyperbolicCamera>(camera.model());
}

optics::Camera LoadCamera(const char* name) {
  return config::LoadCameraFile(std::string(OMNISIM_SOURCE_DIR) + "/cameras/" + name);
}

// The paper's grid (Table 1: L = 0.2..1.8 m, Z = 0..0.7 m) at azimuths that include the axes,
// where the paper's printed form divides 0 by 0.
TEST(CoaxialStereo, RadialEquationOneIsExactOnThePapersGrid) {
  for (int i = 1; i <= 9; ++i) {
    for (int j = 0; j <= 7; ++j) {
      for (const double az_deg : {0.0, 37.0, 90.0, 180.0, -90.0, -143.0}) {
        const double L = 0.2 * i, Z = 0.1 * j, az = az_deg * kDegToRad;
        const Vector3d p(L * std::cos(az), L * std::sin(az), Z);
        const auto point = TriangulateCoaxial(kRig, RayFrom(0.40, p), RayFrom(0.70, p));
        ASSERT_TRUE(point) << p.transpose();
        EXPECT_LT((point->p_robot - p).norm(), 1e-9) << p.transpose();
        EXPECT_NEAR(point->distance, L, 1e-9);
        EXPECT_NEAR(point->height, Z, 1e-9);
        EXPECT_NEAR(std::abs(core::WrapAngle(point->azimuth - az)), 0.0, 1e-12);
        EXPECT_GT(point->parallax, 0.0);
      }
    }
  }
}

// Where ex != 0 the radial form is the paper's printed eq. (1) (ex_i in place of rho_i).
TEST(CoaxialStereo, AgreesWithThePrintedFormOffTheYAxis) {
  const double bz1 = kRig.bz_lower, bz2 = kRig.bz_upper;
  for (const Vector3d& p :
       {Vector3d(1.0, 0.3, 0.2), Vector3d(-0.7, -0.9, 0.6), Vector3d(0.4, 0, 0)}) {
    const Vector3d e1 = RayFrom(bz1, p), e2 = RayFrom(bz2, p);
    const double den = e2.x() * e1.z() - e2.z() * e1.x();
    const Vector3d printed(e1.x() * e2.x() * (bz2 - bz1) / den, e1.y() * e2.x() * (bz2 - bz1) / den,
                           (e1.z() * e2.x() * bz2 - e2.z() * e1.x() * bz1) / den);
    const auto point = TriangulateCoaxial(kRig, e1, e2);
    ASSERT_TRUE(point);
    EXPECT_LT((point->p_robot - printed).norm(), 1e-9) << p.transpose();
  }
  // At azimuth 90 degrees the printed form's denominator vanishes; the radial form does not.
  const Vector3d p(0.0, 1.2, 0.3);
  const Vector3d e1 = RayFrom(bz1, p), e2 = RayFrom(bz2, p);
  EXPECT_NEAR(e2.x() * e1.z() - e2.z() * e1.x(), 0.0, 1e-15);
  const auto point = TriangulateCoaxial(kRig, e1, e2);
  ASSERT_TRUE(point);
  EXPECT_LT((point->p_robot - p).norm(), 1e-9);
}

TEST(CoaxialStereo, RefusesWhatItCannotAnswerWithTheReason) {
  const Vector3d p(1.0, 0.5, 0.3);
  const Vector3d e1 = RayFrom(0.40, p), e2 = RayFrom(0.70, p);
  const auto refusal = [](const Vector3d& a, const Vector3d& b,
                          const CoaxialStereoOptions& options = {}) {
    StereoRefusal why = StereoRefusal::kNone;
    const auto point = TriangulateCoaxial(kRig, a, b, options, &why);
    EXPECT_FALSE(point);
    return why;
  };
  EXPECT_EQ(refusal(e1, e1), StereoRefusal::kParallel);
  EXPECT_EQ(refusal(e2, e1), StereoRefusal::kDiverging);
  const Eigen::AngleAxisd turn(5.0 * kDegToRad, Vector3d::UnitZ());
  EXPECT_EQ(refusal(e1, turn * e2), StereoRefusal::kAzimuthMismatch);
  EXPECT_EQ(refusal(Vector3d::UnitZ(), e2), StereoRefusal::kOnAxis);
  EXPECT_EQ(refusal(Vector3d(NAN, 0, 0), e2), StereoRefusal::kNotFinite);
  EXPECT_EQ(refusal(2.0 * e1, e2), StereoRefusal::kNotFinite);
  CoaxialStereoOptions near;
  near.max_distance = 0.5;
  EXPECT_EQ(refusal(e1, e2, near), StereoRefusal::kTooFar);
  // A mismatch within the tolerance is kept and reported.
  const Eigen::AngleAxisd small(1.0 * kDegToRad, Vector3d::UnitZ());
  const auto kept = TriangulateCoaxial(kRig, e1, small * e2);
  ASSERT_TRUE(kept);
  EXPECT_NEAR(kept->azimuth_difference, 1.0 * kDegToRad, 1e-12);
  EXPECT_LT((kept->p_robot - p).norm(), 1e-9);  // the upper azimuth does not enter eq. (1)
  EXPECT_THROW(TriangulateCoaxial(VerticalRig{0.7, 0.4}, e1, e2), std::invalid_argument);
}

// The first-order covariance against the spread of eq. (1) over perturbed rays (seeded): each
// variance within 10 % and the normalized error squared averaging 3 (within 0.25) over 4000
// draws, at a near, a far and a high point.
TEST(CoaxialStereo, CovarianceMatchesTheSpreadOfPerturbedRays) {
  CoaxialStereoOptions options;
  options.lower = {0.002, 0.003};
  options.upper = {0.0015, 0.003};
  core::Rng rng(20260613);
  for (const Vector3d& p :
       {Vector3d(0.6, 0.2, 0.1), Vector3d(-1.2, 1.0, 0.45), Vector3d(0.3, -1.6, 0.7)}) {
    const auto exact = TriangulateCoaxial(kRig, RayFrom(0.40, p), RayFrom(0.70, p), options);
    ASSERT_TRUE(exact);
    const double az1 = Azimuth(RayFrom(0.40, p)), el1 = Elevation(RayFrom(0.40, p));
    const double az2 = Azimuth(RayFrom(0.70, p)), el2 = Elevation(RayFrom(0.70, p));
    const int n = 4000;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    double nees = 0.0;
    const Eigen::Matrix3d information = exact->covariance.inverse();
    for (int k = 0; k < n; ++k) {
      const Vector3d a = DirectionOf(az1 + options.lower.azimuth_sigma * rng.Normal(),
                                     el1 + options.lower.elevation_sigma * rng.Normal());
      const Vector3d b = DirectionOf(az2 + options.upper.azimuth_sigma * rng.Normal(),
                                     el2 + options.upper.elevation_sigma * rng.Normal());
      const auto noisy = TriangulateCoaxial(kRig, a, b, options);
      ASSERT_TRUE(noisy);
      const Vector3d e = noisy->p_robot - p;
      scatter += e * e.transpose();
      nees += e.dot(information * e);
    }
    scatter /= n;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(scatter(i, i) / exact->covariance(i, i), 1.0, 0.1)
          << p.transpose() << " axis " << i;
    }
    EXPECT_NEAR(nees / n, 3.0, 0.25) << p.transpose();
    EXPECT_NEAR(exact->height_sigma * exact->height_sigma, exact->covariance(2, 2), 1e-15);
  }
}

// The shipped cameras see elevations -72.9 to +37.5 degrees at every azimuth (their files'
// comments); directions 0.2 degrees inside the band are imaged, 0.2 degrees outside are not.
TEST(CommonView, HyperbolicBandOfTheShippedCameras) {
  for (const char* name : {"vertical_stereo_lower.yaml", "vertical_stereo_upper.yaml"}) {
    const optics::Camera camera = LoadCamera(name);
    const auto band = HyperbolicElevationBand(Hyperbolic(camera));
    ASSERT_TRUE(band) << name;
    EXPECT_NEAR(band->min_elevation / kDegToRad, -72.9, 0.05) << name;
    EXPECT_NEAR(band->max_elevation / kDegToRad, 37.5, 0.05) << name;
    const double margin = 0.2 * kDegToRad;
    for (int k = 0; k < 72; ++k) {
      const double az = 5.0 * k * kDegToRad;
      EXPECT_TRUE(camera.Project(10.0 * DirectionOf(az, band->max_elevation - margin))) << az;
      EXPECT_TRUE(camera.Project(10.0 * DirectionOf(az, band->min_elevation + margin))) << az;
      EXPECT_FALSE(camera.Project(10.0 * DirectionOf(az, band->max_elevation + margin))) << az;
      EXPECT_FALSE(camera.Project(10.0 * DirectionOf(az, band->min_elevation - margin))) << az;
    }
  }
  // An image that clips the mirror ring has no one band.
  optics::HyperbolicCamera::Params clipped =
      Hyperbolic(LoadCamera("vertical_stereo_lower.yaml")).params();
  clipped.pinhole.cx = 40.0;
  EXPECT_FALSE(HyperbolicElevationBand(optics::HyperbolicCamera(clipped)));
}

CommonView ShippedCommonView() {
  const auto band = HyperbolicElevationBand(Hyperbolic(LoadCamera("vertical_stereo_lower.yaml")));
  return {band.value_or(ElevationBand{}), band.value_or(ElevationBand{})};
}

TEST(CommonView, PointsAndWholeBalls) {
  const CommonView view = ShippedCommonView();
  ASSERT_FALSE(view.Validate());
  const double top = view.lower.max_elevation;
  // A point just below and just above the lower camera's upper limit, 1 m out.
  StereoRefusal why = StereoRefusal::kNone;
  EXPECT_TRUE(view.Sees(kRig, Vector3d(1.0, 0.0, 0.40 + std::tan(top - 1e-3)), 0.0, &why));
  EXPECT_EQ(why, StereoRefusal::kNone);
  EXPECT_FALSE(view.Sees(kRig, Vector3d(1.0, 0.0, 0.40 + std::tan(top + 1e-3)), 0.0, &why));
  EXPECT_EQ(why, StereoRefusal::kOutsideCommonView);
  // A ball whose centre is 2 degrees inside but whose angular radius is 4 degrees.
  const double d = 1.0, alpha = 4.0 * kDegToRad;
  const Vector3d centre =
      Vector3d(0.0, 0.0, 0.40) + d * DirectionOf(core::kHalfPi, top - 2.0 * kDegToRad);
  EXPECT_TRUE(view.Sees(kRig, centre, 0.0));
  EXPECT_FALSE(view.Sees(kRig, centre, d * std::sin(alpha)));
  // Under the upper camera's lower limit: seen by the lower camera only.
  const Vector3d low(0.15, 0.0, 0.05);
  EXPECT_LT(Elevation(RayFrom(0.70, low)), view.upper.min_elevation);
  EXPECT_GT(Elevation(RayFrom(0.40, low)), view.lower.min_elevation);
  EXPECT_FALSE(view.Sees(kRig, low));
  EXPECT_FALSE(view.Sees(kRig, Vector3d(0.0, 0.0, 1.0), 0.0, &why));
  EXPECT_EQ(why, StereoRefusal::kOnAxis);
  EXPECT_FALSE(view.Sees(kRig, Vector3d(0.05, 0.0, 0.40), 0.075));  // the ball holds the focus
}

// Table 1's cells with Z from the lower focus (the camera files' reading): the 75 mm ball is
// seen wholly by both cameras in every cell the paper reports, (200, 0) included (its outline
// 4.6 degrees inside the upper camera's blind centre), and in one cell the paper leaves blank,
// (1200, 700).
TEST(CommonView, TableOneCellsForTheShippedCameras) {
  const CommonView view = ShippedCommonView();
  const int first_seen_column[8] = {0, 1, 1, 2, 3, 3, 4, 6};  // the paper's, per Z = 0..700
  for (int j = 0; j <= 7; ++j) {
    for (int i = 0; i < 9; ++i) {
      const double L = 0.2 * (i + 1), Z = 0.1 * j;
      const bool paper = i >= first_seen_column[j];
      const bool seen = view.Sees(kRig, Vector3d(L, 0.0, 0.40 + Z), 0.075);
      const bool exception = i == 5 && j == 7;
      EXPECT_EQ(seen, paper != exception) << "L " << L << " Z " << Z;
    }
  }
  // Triangulation refuses a ball outside the view, with the reason: 0.15 m out, the upper
  // camera's blind centre cuts it.
  CoaxialStereoOptions options;
  options.common_view = view;
  options.object_radius = 0.075;
  const Vector3d p(0.15, 0.0, 0.40);
  StereoRefusal why = StereoRefusal::kNone;
  EXPECT_TRUE(TriangulateCoaxial(kRig, RayFrom(0.40, p), RayFrom(0.70, p)));
  EXPECT_FALSE(TriangulateCoaxial(kRig, RayFrom(0.40, p), RayFrom(0.70, p), options, &why));
  EXPECT_EQ(why, StereoRefusal::kOutsideCommonView);
}

// A point at L in [L_min, L_max] appears in the other camera inside the interval, at its ends
// for L_min and L_max, outside it for L beyond the range; from either camera.
TEST(RadialEpipolar, ElevationRangeCoversTheDepthRange) {
  for (const RigCamera from : {RigCamera::kLower, RigCamera::kUpper}) {
    const double bz_from = from == RigCamera::kLower ? 0.40 : 0.70;
    const double bz_other = from == RigCamera::kLower ? 0.70 : 0.40;
    const double el_from = (from == RigCamera::kLower ? 5.0 : -20.0) * kDegToRad;
    const auto interval = EpipolarElevations(kRig, from, el_from, 0.3, 2.0);
    ASSERT_TRUE(interval);
    const auto other = [&](double L) {
      return std::atan2(bz_from + L * std::tan(el_from) - bz_other, L);
    };
    const double e_min = std::min(other(0.3), other(2.0)), e_max = std::max(other(0.3), other(2.0));
    EXPECT_NEAR(interval->min_elevation, e_min, 1e-12);
    EXPECT_NEAR(interval->max_elevation, e_max, 1e-12);
    for (const double L : {0.3, 0.5, 1.0, 1.7, 2.0}) {
      EXPECT_GE(other(L), interval->min_elevation - 1e-12);
      EXPECT_LE(other(L), interval->max_elevation + 1e-12);
    }
    for (const double L : {0.2, 3.0}) {
      EXPECT_TRUE(other(L) < interval->min_elevation || other(L) > interval->max_elevation) << L;
    }
  }
  const ElevationBand band{-0.1, 0.1};
  EXPECT_FALSE(EpipolarElevations(kRig, RigCamera::kLower, -1.2, 0.3, 2.0, band));
  EXPECT_FALSE(EpipolarElevations(kRig, RigCamera::kLower, 0.0, 2.0, 0.3));
  EXPECT_FALSE(EpipolarElevations(kRig, RigCamera::kLower, core::kHalfPi, 0.3, 2.0));
}

// The segment's ends are the interval's directions imaged; the true point's pixel lies on it.
TEST(RadialEpipolar, PixelSegmentHoldsTheMatch) {
  const optics::Camera upper = LoadCamera("vertical_stereo_upper.yaml");
  const Vector3d p(0.8, 0.6, 0.25);
  const double az = Azimuth(RayFrom(0.40, p));
  const auto interval =
      EpipolarElevations(kRig, RigCamera::kLower, Elevation(RayFrom(0.40, p)), 0.5, 3.0);
  ASSERT_TRUE(interval);
  const auto segment = EpipolarSegmentPx(upper, az, *interval);
  ASSERT_TRUE(segment);
  const auto match = upper.Project(p - Vector3d(0.0, 0.0, 0.70));
  ASSERT_TRUE(match);
  const Eigen::Vector2d along = segment->to_px - segment->from_px;
  const Eigen::Vector2d to_match = *match - segment->from_px;
  EXPECT_LT(std::abs(along.x() * to_match.y() - along.y() * to_match.x()) / along.norm(), 1e-6);
  const double t = to_match.dot(along) / along.squaredNorm();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 1.0);
  // Pointing the segment out of the mirror's field gives nothing.
  EXPECT_FALSE(EpipolarSegmentPx(upper, az, ElevationInterval{0.0, 1.2}));
}

}  // namespace
}  // namespace omnisim::localization
