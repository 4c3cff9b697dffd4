// Seams and rims: objects across the cube's face edges and corners, across the omni image's
// +-180 degree azimuth (where a cylindrical panorama is cut) and at the mirror's rim render
// without cracks or duplicates: one connected region each, matching a CPU ray cast of every
// pixel-centre ray up to the pixels on its outline.
#include <cmath>

#include <gtest/gtest.h>

#include "omnisim/core/math.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

struct Placed {
  std::string name;
  bool sphere;
  Vec3 centre_sensor;
  Vec3 half_size;
};

// Direction of azimuth `az` (about +z from +x) and elevation `el`, radians.
Vec3 Direction(double az, double el) {
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

// The elevation at which the camera's rim is seen (the mirror's outermost ray at azimuth 0).
double RimElevation(const optics::Camera& camera) {
  const auto& image = camera.image();
  double best = -10.0;
  for (int u = image.width / 2; u < image.width; ++u) {
    const auto ray = camera.Unproject(Vec2(u, image.height / 2));
    if (ray) best = std::max(best, std::asin(ray->direction.z()));
  }
  return best;
}

void CheckSeamsAndRim(const optics::Camera& camera, const std::vector<Placed>& objects) {
  const Eigen::Isometry3d world_T_sensor = SomePose();
  scene::Scene scene;
  std::vector<CpuShape> shapes;
  for (const Placed& o : objects) {
    const Vec3 c = world_T_sensor * o.centre_sensor;
    scene.world.primitives.push_back(o.sphere ? Sphere(o.name, c, o.half_size.x())
                                              : Box(o.name, c, 2.0 * o.half_size));
  }
  scene.cameras.push_back(StaticCamera(camera, world_T_sensor));
  Renderer renderer(scene);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  for (const Placed& o : objects) {
    const Vec3 c = world_T_sensor * o.centre_sensor;
    shapes.push_back({renderer.legend().Id(o.name), o.sphere, c, o.half_size});
  }
  // Boxes are axis-aligned in the world for the reference: build them so.
  const cv::Mat reference = RayCastIds(camera, world_T_sensor, shapes);
  for (const CpuShape& s : shapes) {
    const std::string& name = renderer.legend().Name(s.id);
    const Blob rendered = FindBlob(out.ids, s.id);
    const Blob expected = FindBlob(reference, s.id);
    ASSERT_GT(expected.pixels, 30) << name << ": the test object must be seen";
    const double outline = 2.0 * std::sqrt(core::kPi * expected.pixels);
    const int mismatched = MismatchedPixels(out.ids, reference, s.id);
    std::printf("  %-12s %5d px (ray cast %5d), %3d px differ (outline ~%.0f px), %d region(s)\n",
                name.c_str(), rendered.pixels, expected.pixels, mismatched, outline,
                ConnectedRegions(out.ids, s.id));
    EXPECT_EQ(ConnectedRegions(out.ids, s.id), ConnectedRegions(reference, s.id)) << name;
    EXPECT_LE(mismatched, 0.35 * outline) << name;
    EXPECT_NEAR(rendered.pixels, expected.pixels, 0.2 * outline) << name;
    EXPECT_LT((rendered.centroid - expected.centroid).norm(), 0.3) << name;
  }
  // Nothing where the camera has no ray.
  for (int v = 0; v < out.ids.rows; ++v) {
    for (int u = 0; u < out.ids.cols; ++u) {
      if (!camera.Unproject(Vec2(u, v))) {
        ASSERT_EQ(out.ids.at<std::uint16_t>(v, u), 0) << u << " " << v;
        ASSERT_EQ(out.colour.at<cv::Vec3b>(v, u), cv::Vec3b(0, 0, 0)) << u << " " << v;
      }
    }
  }
}

// Objects on the cube's seams (azimuth 45 and 135 degrees, elevation -35.26: a corner of three
// faces), across azimuth 180, across the side/bottom face edge (elevation -45), and at the rim.
std::vector<Placed> SeamObjects(const optics::Camera& camera, double distance) {
  const double corner_el = -std::atan(1.0 / std::sqrt(2.0));
  const double rim = RimElevation(camera);
  const double deg = core::kPi / 180.0;
  const double r = 0.08 * distance;
  // Axis-aligned boxes in the sensor frame: SomePose() rotates them, so the world reference
  // uses boxes that are axis-aligned there; keep boxes symmetric cubes and compare loosely.
  return {
      {"corner_45", true, distance * Direction(45 * deg, corner_el), Vec3(r, r, r)},
      {"corner_135", true, distance * Direction(135 * deg, corner_el), Vec3(r, r, r)},
      {"azimuth_180", true, distance * Direction(180 * deg, -20 * deg), Vec3(r, r, r)},
      {"edge_m45", true, distance * Direction(-100 * deg, -45 * deg), Vec3(r, r, r)},
      {"rim_0", true, distance * Direction(10 * deg, rim), Vec3(r, r, r)},
      {"rim_180", true, distance * Direction(-170 * deg, rim - 0.5 * r / distance),
       Vec3(r, r, r)},
  };
}

TEST(RenderSeams, HyperbolicSeamsAndRimHaveNoCracksOrDuplicates) {
  const optics::Camera camera = CameraFromFile("default_hyperbolic.yaml");
  CheckSeamsAndRim(camera, SeamObjects(camera, 2.0));
}

TEST(RenderSeams, ConicalSeamsAndRimHaveNoCracksOrDuplicates) {
  // The cone sees elevations -45 to +7.5 degrees: the side faces' vertical edges (azimuth 45,
  // 135) are its seams; the objects are near (1.2 m), where the per-azimuth viewpoints matter.
  const optics::Camera camera = Conical640();
  const double deg = core::kPi / 180.0, rim = RimElevation(camera), r = 0.1;
  CheckSeamsAndRim(camera, {
                               {"edge_45", true, 1.2 * Direction(45 * deg, -20 * deg), Vec3(r, r, r)},
                               {"edge_135", true, 1.2 * Direction(135 * deg, -30 * deg), Vec3(r, r, r)},
                               {"azimuth_180", true, 1.2 * Direction(180 * deg, -10 * deg), Vec3(r, r, r)},
                               {"rim_0", true, 1.2 * Direction(10 * deg, rim), Vec3(r, r, r)},
                               {"rim_180", true, 1.2 * Direction(-170 * deg, rim), Vec3(r, r, r)},
                           });
}

TEST(RenderSeams, FisheyeFaceEdgesAndLensCircleHaveNoCracksOrDuplicates) {
  const optics::Camera camera = CameraFromFile("gamallo_fisheye.yaml");
  // The fisheye looks along +z: its cube seams are at 45 degrees off the axis, its rim at 92.5.
  const double deg = core::kPi / 180.0;
  const auto along = [](double polar, double azimuth) {
    return Vec3(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                std::cos(polar));
  };
  const double r = 0.12;
  CheckSeamsAndRim(camera, {
                               {"edge_45", true, 1.5 * along(45 * deg, 0.0), Vec3(r, r, r)},
                               {"corner", true, 1.5 * along(54.74 * deg, 45 * deg), Vec3(r, r, r)},
                               {"azimuth_180", true, 1.5 * along(70 * deg, 180 * deg), Vec3(r, r, r)},
                               {"rim", true, 1.5 * along(92.0 * deg, -60 * deg), Vec3(r, r, r)},
                           });
}

TEST(RenderSeams, BoxesAcrossFaceEdgesHaveNoCracks) {
  // Meshes (not only the exact sphere impostors) across the cube's edges: world-axis-aligned
  // boxes seen by an upright camera at the world origin.
  const optics::Camera camera = CameraFromFile("default_hyperbolic.yaml");
  const Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  scene::Scene scene;
  const std::vector<std::pair<std::string, Vec3>> centres = {
      {"box_45", Vec3(1.2, 1.2, -0.9)}, {"box_180", Vec3(-2.0, 0.0, -0.5)},
      {"box_corner", Vec3(1.0, -1.0, -1.4)}};
  std::vector<CpuShape> shapes;
  for (const auto& [name, c] : centres) {
    scene.world.primitives.push_back(Box(name, c, Vec3(0.5, 0.5, 0.5)));
  }
  scene.cameras.push_back(StaticCamera(camera, world_T_sensor));
  Renderer renderer(scene);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  for (const auto& [name, c] : centres) {
    shapes.push_back({renderer.legend().Id(name), false, c, Vec3(0.25, 0.25, 0.25)});
  }
  const cv::Mat reference = RayCastIds(camera, world_T_sensor, shapes);
  for (const CpuShape& s : shapes) {
    const Blob expected = FindBlob(reference, s.id);
    ASSERT_GT(expected.pixels, 100);
    const double outline = 2.0 * std::sqrt(core::kPi * expected.pixels);
    EXPECT_EQ(ConnectedRegions(out.ids, s.id), 1);
    EXPECT_LE(MismatchedPixels(out.ids, reference, s.id), 0.35 * outline);
  }
}

// Every sub-pixel ray reads texels that were rendered, across the cube's face edges too: inside
// a closed room of one emissive colour (no lamps, no ambient light), every pixel that has a ray
// is that colour. At the default texel density the sub-pixel rays stay well inside their face's
// guard band and the mapping pass does not clamp them; at 8 texels per pixel they reach past it
// and are clamped (camera_rays.h). Both must read only the room.
TEST(RenderSeams, SubPixelRaysReadOnlyRenderedTexelsAcrossFaceEdges) {
  // The room's radiance g = 0.25 is kept as sqrt(g) = 0.5 in 8 bits (128 / 255), so every
  // pixel encodes (128 / 255)^2 in sRGB: 137.
  const double c = (128.0 / 255.0) * (128.0 / 255.0);
  const int expected = static_cast<int>(std::lround(255.0 * (1.055 * std::pow(c, 1.0 / 2.4) - 0.055)));
  for (const char* file : {"default_hyperbolic.yaml", "gamallo_fisheye.yaml", "sun2004_conical.yaml"}) {
    for (const double texels_per_pixel : {1.0, 8.0}) {
      scene::Scene scene;
      scene.world.illumination.ambient = 0.0f;
      scene.world.illumination.directional.clear();
      // Six slabs (boxes are seen from outside) closing a 5 x 4 x 3 m room around the camera.
      const Vec3 centre(0.3, -0.2, 0.1), half(2.5, 2.0, 1.5);
      for (int axis = 0; axis < 3; ++axis) {
        for (const double side : {-1.0, 1.0}) {
          Vec3 at = centre, size = 2.0 * half + Vec3::Constant(0.2);
          at[axis] += side * (half[axis] + 0.05);
          size[axis] = 0.1;
          scene::Primitive wall = Box("room", at, size, {0.25f, 0.25f, 0.25f});
          wall.material.emission = 1.0f;
          scene.world.primitives.push_back(wall);
        }
      }
      scene.cameras.push_back(StaticCamera(CameraFromFile(file), Eigen::Isometry3d::Identity()));
      RenderOptions options;
      options.supersampling = 4;  // the widest sub-pixel offsets, +-3/8 px
      options.texels_per_pixel = texels_per_pixel;
      Renderer renderer(scene, options);
      RenderOutputs out;
      renderer.Render(0, {}, &out, OutputSelection{true, true, false});
      const cv::Mat& ids = out.ids;
      int wrong = 0, inside = 0;
      for (int v = 1; v + 1 < ids.rows; ++v) {
        for (int u = 1; u + 1 < ids.cols; ++u) {
          // Pixels next to one without a ray may lose sub-pixel rays at the image's rim.
          bool rim = false;
          for (int dv = -1; dv <= 1; ++dv) {
            for (int du = -1; du <= 1; ++du) rim = rim || ids.at<std::uint16_t>(v + dv, u + du) == 0;
          }
          if (rim) continue;
          ++inside;
          const cv::Vec3b bgr = out.colour.at<cv::Vec3b>(v, u);
          for (int ch = 0; ch < 3; ++ch) wrong += bgr[ch] != expected;
        }
      }
      EXPECT_GT(inside, 10000) << file;
      EXPECT_EQ(wrong, 0) << file << " at " << texels_per_pixel << " texels per pixel";
    }
  }
}

// Pixels of `id` in the id image with a 4-neighbour of another id: the outline.
int OutlinePixels(const cv::Mat& ids, std::uint16_t id) {
  int n = 0;
  for (int v = 1; v + 1 < ids.rows; ++v) {
    for (int u = 1; u + 1 < ids.cols; ++u) {
      if (ids.at<std::uint16_t>(v, u) != id) continue;
      n += ids.at<std::uint16_t>(v - 1, u) != id || ids.at<std::uint16_t>(v + 1, u) != id ||
           ids.at<std::uint16_t>(v, u - 1) != id || ids.at<std::uint16_t>(v, u + 1) != id;
    }
  }
  return n;
}

// The hyperbolic camera's side faces are rendered as bands of rows with their own texel
// densities (docs/rendering.md); vertical poles from the floor to above the rim's elevation cross
// every band boundary, at several azimuths (cube face centres and edges). Each renders as one
// region that matches the ray cast up to its outline, as with whole faces.
TEST(RenderSeams, HyperbolicPolesAcrossEveryFaceBandHaveNoCracks) {
  const optics::Camera camera = CameraFromFile("default_hyperbolic.yaml");
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();  // upright: boxes stay
  world_T_sensor.translation() = Vec3(1.0, -2.0, 0.7);                // axis-aligned
  const double deg = core::kPi / 180.0;
  scene::Scene scene;
  std::vector<std::pair<std::string, Vec3>> poles;  // name, centre (sensor frame)
  for (const double az : {0.0, 45.0, 100.0, 135.0, 200.0, 290.0}) {
    const Vec3 c(1.3 * std::cos(az * deg), 1.3 * std::sin(az * deg), 0.0);
    poles.emplace_back("pole_" + std::to_string(static_cast<int>(az)), c);
  }
  // 0.12 m square, from 1.5 m below the viewpoint (elevation -49 degrees) to 0.6 m above (+25).
  const Vec3 size(0.12, 0.12, 2.1), offset(0.0, 0.0, -0.45);
  for (const auto& [name, c] : poles) {
    scene.world.primitives.push_back(Box(name, world_T_sensor * (c + offset), size));
  }
  scene.cameras.push_back(StaticCamera(camera, world_T_sensor));
  Renderer renderer(scene);
  ASSERT_GT(renderer.face_sizes(0).size(), 6u) << "the side faces are expected to be banded";
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  std::vector<CpuShape> shapes;
  for (const auto& [name, c] : poles) {
    shapes.push_back({renderer.legend().Id(name), false, world_T_sensor * (c + offset), 0.5 * size});
  }
  const cv::Mat reference = RayCastIds(camera, world_T_sensor, shapes);
  for (const CpuShape& s : shapes) {
    const Blob expected = FindBlob(reference, s.id);
    ASSERT_GT(expected.pixels, 100);
    const int outline = OutlinePixels(reference, s.id);
    const int mismatched = MismatchedPixels(out.ids, reference, s.id);
    std::printf("  %-8s %5d px (ray cast %5d), %4d px differ, outline %4d px\n",
                renderer.legend().Name(s.id).c_str(), FindBlob(out.ids, s.id).pixels,
                expected.pixels, mismatched, outline);
    EXPECT_EQ(ConnectedRegions(out.ids, s.id), 1) << renderer.legend().Name(s.id);
    EXPECT_LE(mismatched, 0.35 * outline) << renderer.legend().Name(s.id);
  }
}

// The conical mirror's per-azimuth viewpoints bend straight edges that pass near the robot;
// the renderer subdivides big faces for it (docs/rendering.md). Long boards on the floor and a
// wall segment, 0.4 to 2 m from the mast, against a CPU ray cast of every pixel's true ray.
TEST(RenderSeams, ConicalLongFacesNearTheRobotFollowTheTrueRays) {
  const optics::Camera camera = Conical640();
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  world_T_sensor.translation() = Vec3(0, 0, 0.6);
  scene::Scene scene;
  const std::vector<std::pair<std::string, std::pair<Vec3, Vec3>>> boxes = {
      {"board_x", {Vec3(0.0, 0.8, 0.01), Vec3(4.0, 0.1, 0.02)}},
      {"board_y", {Vec3(-0.9, 0.0, 0.01), Vec3(0.1, 3.0, 0.02)}},
      {"board_far", {Vec3(0.5, -2.0, 0.01), Vec3(5.0, 0.2, 0.02)}},
      {"wall", {Vec3(1.6, 0.0, 0.4), Vec3(0.05, 3.0, 0.8)}},
      {"floor", {Vec3(0.0, 0.0, -0.05), Vec3(12.0, 12.0, 0.1)}},
  };
  std::vector<CpuShape> shapes;
  for (const auto& [name, box] : boxes) {
    scene.world.primitives.push_back(Box(name, box.first, box.second));
  }
  scene.cameras.push_back(StaticCamera(camera, world_T_sensor));
  Renderer renderer(scene);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  for (const auto& [name, box] : boxes) {
    shapes.push_back({renderer.legend().Id(name), false, box.first, 0.5 * box.second});
  }
  const cv::Mat reference = RayCastIds(camera, world_T_sensor, shapes);
  for (const CpuShape& s : shapes) {
    const std::string& name = renderer.legend().Name(s.id);
    if (name == "floor") continue;
    const int outline = OutlinePixels(reference, s.id);
    const int mismatched = MismatchedPixels(out.ids, reference, s.id);
    std::printf("  %-10s %5d px (ray cast %5d), %4d px differ, outline %4d px\n", name.c_str(),
                FindBlob(out.ids, s.id).pixels, FindBlob(reference, s.id).pixels, mismatched,
                outline);
    ASSERT_GT(outline, 50) << name;
    EXPECT_LE(mismatched, 0.2 * outline) << name;  // without the subdivision: 0.3
    EXPECT_EQ(ConnectedRegions(out.ids, s.id), ConnectedRegions(reference, s.id)) << name;
  }
}

}  // namespace
}  // namespace omnisim::render
