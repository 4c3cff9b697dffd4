// ConicalCamera::Project against a brute-force search for the reflection point.
//
// The search knows only the cone, the pinhole and the law of reflection: it samples the mirror
// surface by (azimuth phi, height z in [0, H]), reflects the pinhole ray to each sample about
// the cone's normal (computed here from the surface equation), and keeps the sample whose
// reflected ray passes closest to the world point; a 41 x 41 grid around the best sample,
// shrunk 4x per round for 15 rounds, refines it. The mirror point found is imaged with the
// pinhole formula. Nothing of the model's closed form (mirroring across the generator) is used.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "camera_params.h"
#include "omnisim/core/math.h"
#include "omnisim/optics/conical.h"

namespace omnisim::optics::testing {
namespace {

struct Reflection {
  Vec3 mirror;      // the best mirror point
  double distance;  // from the world point to its reflected ray, metres
};

class BruteForce {
 public:
  explicit BruteForce(const ConicalCamera::Params& p)
      : p_(p), tan_tau_(std::tan(p.half_angle)), height_(p.base_radius / tan_tau_) {}

  // Distance from `point` to the ray reflected at the mirror point (phi, z); a sample whose
  // ray points away from the point counts as its distance to the mirror point plus 1 m.
  double Distance(const Vec3& point, double cos_phi, double sin_phi, double z) const {
    const double r = z * tan_tau_;
    const Vec3 m(r * cos_phi, r * sin_phi, z);
    const Vec3 in = (m - Vec3(0.0, 0.0, -p_.pinhole_distance)).normalized();
    // Gradient of sqrt(x^2 + y^2) - z tan(tau), the air side being where it is positive.
    const Vec3 n = Vec3(cos_phi, sin_phi, -tan_tau_) / std::sqrt(1.0 + tan_tau_ * tan_tau_);
    const Vec3 out = in - 2.0 * in.dot(n) * n;
    const Vec3 w = point - m;
    const double t = w.dot(out);
    if (t < 0.0) return w.norm() + 1.0;
    return (w - t * out).norm();
  }

  Reflection Search(const Vec3& point) const {
    constexpr int kCoarsePhi = 360;
    constexpr int kCoarseZ = 41;
    constexpr int kGrid = 41;
    constexpr int kRounds = 15;
    double best_phi = 0.0;
    double best_z = 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kCoarsePhi; ++i) {
      const double phi = -core::kPi + 2.0 * core::kPi * i / kCoarsePhi;
      const double c = std::cos(phi);
      const double s = std::sin(phi);
      for (int j = 0; j < kCoarseZ; ++j) {
        const double z = height_ * j / (kCoarseZ - 1);
        const double d = Distance(point, c, s, z);
        if (d < best) {
          best = d;
          best_phi = phi;
          best_z = z;
        }
      }
    }
    double half_phi = 2.0 * (2.0 * core::kPi / kCoarsePhi);
    double half_z = 2.0 * height_ / (kCoarseZ - 1);
    for (int round = 0; round < kRounds; ++round) {
      const double phi0 = best_phi;
      const double z_lo = std::max(0.0, best_z - half_z);
      const double z_hi = std::min(height_, best_z + half_z);
      for (int i = 0; i < kGrid; ++i) {
        const double phi = phi0 - half_phi + 2.0 * half_phi * i / (kGrid - 1);
        const double c = std::cos(phi);
        const double s = std::sin(phi);
        for (int j = 0; j < kGrid; ++j) {
          const double z = z_lo + (z_hi - z_lo) * j / (kGrid - 1);
          const double d = Distance(point, c, s, z);
          if (d < best) {
            best = d;
            best_phi = phi;
            best_z = z;
          }
        }
      }
      half_phi /= 4.0;
      half_z /= 4.0;
    }
    const double r = best_z * tan_tau_;
    return {Vec3(r * std::cos(best_phi), r * std::sin(best_phi), best_z), best};
  }

  Vec2 Pixel(const Vec3& m) const {
    const double depth = m.z() + p_.pinhole_distance;
    return {p_.pinhole.cx + p_.pinhole.fx * m.x() / depth,
            p_.pinhole.cy + p_.pinhole.fy * m.y() / depth};
  }

 private:
  ConicalCamera::Params p_;
  double tan_tau_;
  double height_;
};

void ExpectMatchesBruteForce(const char* name, const ConicalCamera::Params& params) {
  SCOPED_TRACE(name);
  constexpr double kPixelTol = 1e-4;       // brute force vs Project
  constexpr double kConvergedM = 1e-9;     // the search must find an exact reflection
  constexpr int kNear = 150;               // 0.1 m .. 1.5 m from the apex
  constexpr int kFar = 100;                // 1.5 m .. 6 m
  constexpr int kRejected = 60;            // points Project rejects, checked the other way
  const ConicalCamera camera(params);
  const BruteForce brute(params);
  std::mt19937 rng(99u);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> near(0.1, 1.5);
  std::uniform_real_distribution<double> far(1.5, 6.0);
  int near_count = 0;
  int far_count = 0;
  int rejected_count = 0;
  double max_diff = 0.0;
  double max_distance = 0.0;
  while (near_count < kNear || far_count < kFar || rejected_count < kRejected) {
    const Vec3 dir = Vec3(n(rng), n(rng), n(rng)).normalized();
    const bool want_near = near_count < kNear;
    const Vec3 point = (want_near ? near(rng) : far(rng)) * dir;
    const auto px = camera.Project(point);
    if (!px) {
      if (rejected_count >= kRejected) continue;
      ++rejected_count;
      // Rejected: then no reflection through the point may land clearly inside the valid
      // region (mirror radius within [blind, base] and pixel inside the image, with margins).
      const Reflection found = brute.Search(point);
      const double radius = std::hypot(found.mirror.x(), found.mirror.y());
      const Vec2 pixel = brute.Pixel(found.mirror);
      const bool clearly_visible =
          found.distance < kConvergedM && radius > params.blind_radius * (1.0 + 1e-6) &&
          radius > 1e-9 && radius < params.base_radius * (1.0 - 1e-6) && pixel.x() > -0.499 &&
          pixel.x() < params.image.width - 0.501 && pixel.y() > -0.499 &&
          pixel.y() < params.image.height - 0.501;
      EXPECT_FALSE(clearly_visible) << "point " << point.transpose()
                                    << " rejected by Project, but reflected at "
                                    << found.mirror.transpose() << " to pixel "
                                    << pixel.transpose();
      continue;
    }
    if (want_near) {
      ++near_count;
    } else if (far_count < kFar) {
      ++far_count;
    } else {
      continue;
    }
    const Reflection found = brute.Search(point);
    const Vec2 pixel = brute.Pixel(found.mirror);
    const double diff = (pixel - *px).norm();
    max_diff = std::max(max_diff, diff);
    max_distance = std::max(max_distance, found.distance);
    EXPECT_LT(found.distance, kConvergedM) << "search did not converge for " << point.transpose();
    EXPECT_LT(diff, kPixelTol) << "point " << point.transpose() << ": Project " << px->transpose()
                               << ", brute force " << pixel.transpose();
  }
  std::printf("[ measure ] %s: %d near + %d far points, max |Project - brute force| = %.3e px, "
              "max residual distance %.3e m\n",
              name, near_count, far_count, max_diff, max_distance);
}

TEST(ConicalCamera, ProjectMatchesBruteForceReflectionSearch) {
  ExpectMatchesBruteForce("conical A (tau 60 deg)", ConicalSetA());
  ExpectMatchesBruteForce("conical B (tau 65 deg, blind zone)", ConicalSetB());
}

}  // namespace
}  // namespace omnisim::optics::testing
