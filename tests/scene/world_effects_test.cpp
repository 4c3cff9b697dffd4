// Daylight through the windows and the lamps' mirror images in their glass
// (scene/world_effects.h, docs/scenes.md "Daylight and reflections"), on the shipped museum.
#include <cmath>

#include <gtest/gtest.h>

#include "omnisim/scene/world_effects.h"
#include "omnisim/scene/world_file.h"
#include "scene_test_util.h"

namespace omnisim::scene {
namespace {

using testing::SourceDir;

World Museum() { return LoadWorldFile((SourceDir() / "worlds" / "museum_domus.yaml").string()); }

int Count(const World& w, const std::string& name) {
  int n = 0;
  for (const Primitive& p : w.primitives) n += p.name == name;
  return n;
}

TEST(WorldEffects, TheMuseumDeclaresItsWindowAndGlass) {
  const World w = Museum();
  ASSERT_EQ(w.illumination.daylight_windows.size(), 1u);
  EXPECT_EQ(w.illumination.daylight_windows[0], "window");
  EXPECT_FLOAT_EQ(w.illumination.daylight_emission, 0.36f);
  ASSERT_EQ(w.reflections.size(), 1u);
  // Two faces of n = 1.52: r = (0.52 / 2.52)^2 = 0.04258 a face, 2 r / (1 + r) the pane.
  const double r = std::pow(0.52 / 2.52, 2);
  EXPECT_NEAR(w.reflections[0].reflectance, 2.0 * r / (1.0 + r), 1e-12);
  EXPECT_NEAR(w.reflections[0].reflectance, 0.0817, 1e-4);
}

TEST(WorldEffects, OffTheWorldIsUnchanged) {
  const World w = Museum();
  const World same = ApplyWorldEffects(w, {});
  ASSERT_EQ(same.primitives.size(), w.primitives.size());
  for (std::size_t i = 0; i < w.primitives.size(); ++i) {
    EXPECT_EQ(same.primitives[i].name, w.primitives[i].name);
    EXPECT_EQ(same.primitives[i].material.emission, w.primitives[i].material.emission);
    EXPECT_TRUE(same.primitives[i].world_T_body.isApprox(w.primitives[i].world_T_body));
  }
}

TEST(WorldEffects, DaylightMakesTheWindowEmitAndNothingElse) {
  const World w = Museum();
  const World day = ApplyWorldEffects(w, {true, false});
  ASSERT_EQ(day.primitives.size(), w.primitives.size());
  for (std::size_t i = 0; i < w.primitives.size(); ++i) {
    const float expected = w.primitives[i].name == "window" ? 0.36f : w.primitives[i].material.emission;
    EXPECT_EQ(day.primitives[i].material.emission, expected) << w.primitives[i].name;
  }
}

TEST(WorldEffects, EveryLampHasItsMirrorImageBehindTheWindowsInnerFace) {
  const World w = Museum();
  const World mirrored = ApplyWorldEffects(w, {false, true});
  // The window box spans y -13.50 .. -13.48: its inner face, towards the lamps, is y = -13.48.
  const double plane = -13.49 + 0.01;
  int lamps = 0;
  for (const Primitive& lamp : w.primitives) {
    if (lamp.material.emission <= 0.0f) continue;
    ++lamps;
    const Eigen::Vector3d p = lamp.world_T_body.translation();
    const Eigen::Vector3d expected(p.x(), 2.0 * plane - p.y(), p.z());
    int found = 0;
    for (const Primitive& image : mirrored.primitives) {
      if (image.name != "reflection" || (image.world_T_body.translation() - expected).norm() > 1e-9) continue;
      ++found;
      // A disc facing down is mirrored in a vertical plane into a disc facing down, as large.
      EXPECT_TRUE((image.world_T_body.linear() * Eigen::Vector3d::UnitZ())
                      .isApprox(lamp.world_T_body.linear() * Eigen::Vector3d::UnitZ(), 1e-12));
      EXPECT_NEAR(image.world_T_body.linear().determinant(), 1.0, 1e-12);
      EXPECT_EQ(image.size, lamp.size);
      EXPECT_FALSE(image.collides);
      // Its emission: the pane's reflectance of the lamp's, in the window's colour (luminance
      // 0.8435 against the lamp's 0.95).
      EXPECT_NEAR(image.material.emission, 0.0817 * lamp.material.emission * 0.95 / 0.8435, 2e-3);
    }
    EXPECT_EQ(found, 1) << lamp.name;
  }
  EXPECT_EQ(lamps, 30);
  EXPECT_EQ(Count(mirrored, "reflection"), 30);
}

TEST(WorldEffects, TheWallBehindTheGlassIsOpenedAndTheViewEndsOnABackdrop) {
  const World mirrored = ApplyWorldEffects(Museum(), {true, true});
  // Nothing of the world is left in the window's rectangle within 1 m behind its inner face.
  for (const Primitive& p : mirrored.primitives) {
    if (p.shape != Shape::kBox) continue;
    const Eigen::Vector3d lo = p.world_T_body.translation() - 0.5 * p.size;
    const Eigen::Vector3d hi = p.world_T_body.translation() + 0.5 * p.size;
    const bool blocks = lo.x() < 25.0 - 1e-6 && hi.x() > -5.0 + 1e-6 && lo.z() < 8.0 - 1e-6 &&
                        hi.z() > 6.0 + 1e-6 && lo.y() < -13.48 - 1e-6 && hi.y() > -14.48 + 1e-6;
    EXPECT_FALSE(blocks) << p.name << " at " << p.world_T_body.translation().transpose();
  }
  // The wall is there around the opening: a point of the south wall beside and below it.
  auto wall_at = [&](double x, double z) {
    for (const Primitive& p : mirrored.primitives) {
      const Eigen::Vector3d d = (Eigen::Vector3d(x, -13.6, z) - p.world_T_body.translation()).cwiseAbs();
      if (p.name == "wall" && p.shape == Shape::kBox && (d.array() <= 0.5 * p.size.array()).all()) return true;
    }
    return false;
  };
  EXPECT_TRUE(wall_at(-7.0, 7.0));
  EXPECT_TRUE(wall_at(27.0, 7.0));
  EXPECT_TRUE(wall_at(10.0, 3.0));
  EXPECT_TRUE(wall_at(10.0, 10.0));
  EXPECT_FALSE(wall_at(10.0, 7.0));
  // The backdrop: the window, with the daylight, beyond the farthest image (B21 at y 3.51,
  // mirrored to -30.47), filling the opening.
  int backdrops = 0;
  for (const Primitive& p : mirrored.primitives) {
    if (p.name != "window") continue;
    ++backdrops;
    EXPECT_LT(p.world_T_body.translation().y(), -30.47);
    EXPECT_FLOAT_EQ(p.material.emission, 0.36f);
    EXPECT_GT(p.size.x(), 30.0 + 8.0 * 17.0);
  }
  EXPECT_EQ(backdrops, 1);
}

TEST(WorldEffects, AMirrorImageIsTheReflectionOfEveryPointOfThePrimitive) {
  Primitive box;
  box.shape = Shape::kBox;
  box.size = {0.4, 0.2, 0.1};
  box.world_T_body.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  box.world_T_body.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Eigen::Vector3d point(0.5, -1.0, 0.2), normal = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Primitive image = MirrorPrimitive(box, point, normal);
  // Each corner of the box, reflected, is a corner of the image.
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d local(((k & 1) ? 0.5 : -0.5) * 0.4, ((k & 2) ? 0.5 : -0.5) * 0.2, ((k & 4) ? 0.5 : -0.5) * 0.1);
    const Eigen::Vector3d corner = box.world_T_body * local;
    const Eigen::Vector3d reflected = corner - 2.0 * (corner - point).dot(normal) * normal;
    const Eigen::Vector3d in_image = image.world_T_body.inverse() * reflected;
    EXPECT_NEAR(std::abs(in_image.x()), 0.2, 1e-12);
    EXPECT_NEAR(std::abs(in_image.y()), 0.1, 1e-12);
    EXPECT_NEAR(std::abs(in_image.z()), 0.05, 1e-12);
  }
}

}  // namespace
}  // namespace omnisim::scene
