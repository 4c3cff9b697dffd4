// Shadows of moving bodies on the floor (RenderOptions::shadows) against a CPU reference: every
// floor pixel's centre ray meets the plane z = 0, and from there a ray towards the light is cast
// at the bodies' sphere, box and cylinder. Where the reference says the pixel is in shadow (and
// its four half-pixel neighbours agree), the floor's linear radiance must be the ambient share
// of the lit one; where it says lit, the pixel is the same byte as without shadows. With an
// extended light (angular_radius_deg) the penumbra softens the edge but keeps the shadow's
// integrated darkness.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

constexpr double kMountHeight = 0.7082;  // cameras/default_hyperbolic.yaml on the MSL mast
constexpr double kAmbient = 0.35, kIntensity = 0.65;
const Vec3 kTravel = Vec3(0.45, 0.3, -1.0).normalized();  // the direction the light travels

struct Caster {
  scene::Shape shape;
  Vec3 centre;
  Vec3 size;  // as scene::Primitive::size
};

// A ball in the air, a robot-sized box and a person-sized cylinder, each its own moving body.
const std::vector<Caster>& Casters() {
  static const std::vector<Caster> casters = {
      {scene::Shape::kSphere, Vec3(0.9, 0.5, 0.35), Vec3::Constant(0.11)},
      {scene::Shape::kBox, Vec3(-1.0, -0.6, 0.3), Vec3(0.45, 0.45, 0.6)},
      {scene::Shape::kCylinder, Vec3(0.5, -1.3, 0.85), Vec3(0.2, 0.2, 1.7)},
  };
  return casters;
}

scene::Scene ShadowScene(double angular_radius_deg) {
  scene::Scene s;
  s.world.name = "shadows";
  s.world.primitives.push_back(Box("carpet", Vec3(0, 0, -0.01), Vec3(12, 12, 0.02), {0.5f, 0.5f, 0.5f}));
  s.world.illumination.ambient = static_cast<float>(kAmbient);
  scene::Illumination::Directional light;
  light.direction_world = kTravel.cast<float>();
  light.intensity = static_cast<float>(kIntensity);
  light.angular_radius_deg = static_cast<float>(angular_radius_deg);
  s.world.illumination.directional = {light};
  for (std::size_t i = 0; i < Casters().size(); ++i) {
    const Caster& c = Casters()[i];
    scene::Primitive part = Box("caster_" + std::to_string(i), Vec3::Zero(), c.size, {0.8f, 0.3f, 0.1f});
    part.shape = c.shape;
    scene::Body body;
    body.name = part.name;
    body.parts = {part};
    body.world_T_body = Eigen::Isometry3d::Identity();
    body.world_T_body.translation() = c.centre;
    s.bodies.push_back(body);
  }
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  world_T_sensor.translation().z() = kMountHeight;
  s.cameras.push_back(StaticCamera(CameraFromFile("default_hyperbolic.yaml"), world_T_sensor));
  return s;
}

// Where the pixel's ray meets the floor, or nothing; `along`: metres along the ray from its
// origin (the renderer's distance output, when the floor is what the pixel sees).
std::optional<Vec3> FloorHit(const optics::Camera& camera, const Vec2& px, double* along = nullptr) {
  const auto ray = camera.Unproject(px);
  if (!ray || ray->direction.z() >= -1e-6) return std::nullopt;
  const Vec3 origin = ray->origin + Vec3(0, 0, kMountHeight);
  const double t = -origin.z() / ray->direction.z();
  if (along) *along = t;
  return origin + t * ray->direction;
}

// Whether the ray from floor point p towards the light meets a caster (exact, hard shadow).
bool InShadow(const Vec3& p) {
  const Vec3 l = -kTravel;
  for (const Caster& c : Casters()) {
    const Vec3 o = p - c.centre;
    if (c.shape == scene::Shape::kSphere) {
      const double b = o.dot(l), disc = b * b - (o.squaredNorm() - c.size.x() * c.size.x());
      if (disc >= 0.0 && -b + std::sqrt(disc) > 0.0) return true;
    } else if (c.shape == scene::Shape::kBox) {
      double t0 = 0.0, t1 = 1e30;
      for (int k = 0; k < 3; ++k) {
        const double a = (-0.5 * c.size[k] - o[k]) / l[k], b = (0.5 * c.size[k] - o[k]) / l[k];
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
      }
      if (t0 <= t1) return true;
    } else {
      // Within the cylinder's height the ray's horizontal track must come within its radius.
      const double lo = (-0.5 * c.size.z() - o.z()) / l.z(), hi = (0.5 * c.size.z() - o.z()) / l.z();
      const Eigen::Vector2d o2 = o.head<2>(), l2 = l.head<2>();
      if (hi < std::max(lo, 0.0)) continue;
      const double t = std::clamp(-o2.dot(l2) / l2.squaredNorm(), std::max(lo, 0.0), hi);
      if ((o2 + t * l2).norm() <= c.size.x()) return true;
    }
  }
  return false;
}

// Whether every pixel within two of (u, v) sees the floor: the colour's sub-pixel rays and the
// cube map's bilinear lookups mix a caster's silhouette into the floor pixels beside it.
bool FloorAround(const cv::Mat& floor_seen, int u, int v) {
  for (int dv = -2; dv <= 2; ++dv) {
    for (int du = -2; du <= 2; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= floor_seen.cols || y >= floor_seen.rows || !floor_seen.at<std::uint8_t>(y, x)) {
        return false;
      }
    }
  }
  return true;
}

double Linear(const cv::Mat& colour, int u, int v) {
  const cv::Vec3b& p = colour.at<cv::Vec3b>(v, u);
  return (SrgbToLinear(p[0]) + SrgbToLinear(p[1]) + SrgbToLinear(p[2])) / 3.0;
}

RenderOutputs RenderWith(double angular_radius_deg, bool shadows) {
  RenderOptions options;
  options.shadows = shadows;
  Renderer renderer(ShadowScene(angular_radius_deg), options);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  return out;
}

TEST(RenderShadows, HardShadowsMatchTheRayCastAndDarkenToTheAmbientShare) {
  const optics::Camera camera = CameraFromFile("default_hyperbolic.yaml");
  const RenderOutputs lit = RenderWith(0.0, false), shaded = RenderWith(0.0, true);
  const double expected_ratio = kAmbient / (kAmbient + kIntensity * -kTravel.z());
  // Pixels whose centre ray sees the floor (the renderer's distance is the floor's, no caster in
  // front).
  cv::Mat floor_seen(lit.distance.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < lit.distance.rows; ++v) {
    for (int u = 0; u < lit.distance.cols; ++u) {
      double along = 0.0;
      if (FloorHit(camera, Vec2(u, v), &along)) {
        floor_seen.at<std::uint8_t>(v, u) = std::abs(lit.distance.at<float>(v, u) - along) < 0.01;
      }
    }
  }
  int inside = 0, outside = 0, wrong_inside = 0, changed_outside = 0;
  for (int v = 0; v < lit.colour.rows; ++v) {
    for (int u = 0; u < lit.colour.cols; ++u) {
      // Only floor pixels whose centre and eight neighbours a pixel and a half away the reference
      // agrees on (the colour rays sample the cube map bilinearly: a texel's colour reaches about
      // a pixel further).
      int shadowed = 0, floor = 0;
      for (const Vec2& d : {Vec2(0, 0), Vec2(1.5, 0), Vec2(-1.5, 0), Vec2(0, 1.5), Vec2(0, -1.5), Vec2(1.1, 1.1),
                            Vec2(-1.1, 1.1), Vec2(1.1, -1.1), Vec2(-1.1, -1.1)}) {
        const auto hit = FloorHit(camera, Vec2(u, v) + d);
        if (!hit || hit->head<2>().norm() > 5.5) continue;
        ++floor;
        shadowed += InShadow(*hit);
      }
      if (floor < 9 || (shadowed != 0 && shadowed != 9)) continue;
      if (lit.ids.at<std::uint16_t>(v, u) != shaded.ids.at<std::uint16_t>(v, u)) continue;
      if (!FloorAround(floor_seen, u, v)) continue;
      if (shadowed == 9) {
        ++inside;
        const double ratio = Linear(shaded.colour, u, v) / Linear(lit.colour, u, v);
        if (std::abs(ratio - expected_ratio) > 0.05) ++wrong_inside;
      } else {
        ++outside;
        changed_outside += lit.colour.at<cv::Vec3b>(v, u) != shaded.colour.at<cv::Vec3b>(v, u);
      }
    }
  }
  std::printf("[ measure ] floor pixels in shadow %d (ratio off by > 0.05: %d), lit %d (changed: %d); "
              "expected ratio %.3f\n", inside, wrong_inside, outside, changed_outside, expected_ratio);
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 10000);
  EXPECT_LE(wrong_inside, inside / 100);
  EXPECT_EQ(changed_outside, 0);
}

TEST(RenderShadows, APenumbraSoftensTheEdgeAndKeepsTheShadowsDarkness) {
  const RenderOutputs lit = RenderWith(0.0, false), hard = RenderWith(0.0, true);
  const RenderOutputs soft = RenderWith(4.0, true);
  double hard_dark = 0.0, soft_dark = 0.0;
  int hard_partial = 0, soft_partial = 0, hard_any = 0, soft_any = 0;
  const double full = 1.0 - kAmbient / (kAmbient + kIntensity * -kTravel.z());
  for (int v = 0; v < lit.colour.rows; ++v) {
    for (int u = 0; u < lit.colour.cols; ++u) {
      if (lit.ids.at<std::uint16_t>(v, u) != hard.ids.at<std::uint16_t>(v, u)) continue;
      const double base = Linear(lit.colour, u, v);
      if (base <= 0.0) continue;
      const double h = (1.0 - Linear(hard.colour, u, v) / base) / full;
      const double s = (1.0 - Linear(soft.colour, u, v) / base) / full;
      hard_dark += h;
      soft_dark += s;
      hard_any += h > 0.03;
      soft_any += s > 0.03;
      hard_partial += h > 0.1 && h < 0.9;
      soft_partial += s > 0.1 && s < 0.9;
    }
  }
  std::printf("[ measure ] darkness (pixels x full shadow): hard %.1f, soft %.1f; partial pixels hard %d, "
              "soft %d; touched hard %d, soft %d\n", hard_dark, soft_dark, hard_partial, soft_partial, hard_any,
              soft_any);
  EXPECT_GT(soft_partial, 2 * hard_partial);
  EXPECT_GT(soft_any, hard_any);
  EXPECT_NEAR(soft_dark, hard_dark, 0.1 * hard_dark);
}

TEST(RenderShadows, OffByDefaultAndTheSameBytesForTheSameFrame) {
  const RenderOutputs a = RenderWith(2.0, true), b = RenderWith(2.0, true);
  EXPECT_EQ(cv::norm(a.colour, b.colour, cv::NORM_INF), 0.0);
  EXPECT_FALSE(RenderOptions{}.shadows);
}

}  // namespace
}  // namespace omnisim::render
