// Reflections of the museum's emitters in its floor (docs/scenes.md, "Daylight and reflections",
// "What they do not model"): not drawn, because the Gamallo scenarios' upward fisheye cannot
// image them. A horizontal floor mirrors an emitter at height h to -h; seen from the camera at
// height h_c and horizontal distance d it lies atan((h + h_c) / d) below the horizon, and the
// fisheye sees only a few degrees below it. This test makes that a bound: for every emitter of
// the world every Gamallo scenario loads (the 30 lamps, and the window band that emits with
// daylight on), mirrored in the floor's plane (scene::MirrorPrimitive), for the robot standing
// anywhere on the hall's floor at four headings, the scenario's camera (its file and its mount,
// the physical one where a `truth:` moves it) images none of it, even tilted towards it by
// kTiltAllowanceDeg. It reports the closest approach and how far away a lamp would have to be
// for its reflection to enter the image; if a future camera or world brings one into view the
// test fails, and floor reflections must then be built.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "omnisim/core/math.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/scene/world_effects.h"
#include "pipeline_test_util.h"

namespace omnisim::pipelines {
namespace {

using testing::FullRegistry;
using testing::Source;

constexpr double kDeg = core::kPi / 180.0;
// The camera tilted towards each mirrored point by this much: 3 sigma of the _real profile's
// mount error (gamallo_domus_path_real: `mount: {rotate_deg: {sigma: [0.5, 0.5, 0.5]}}`) plus 3
// sigma of every Gamallo scenario's mount swing (`mount_swing: {roll_deg: 0.5, pitch_deg: 0.5}`),
// both checked against the loaded scenarios below.
constexpr double kTiltAllowanceDeg = 3.0;
constexpr double kSigmas = 3.0;

// The shipped scenarios whose world is the museum: every scenarios/*.yaml with a top-level
// `world: museum_domus` line.
std::vector<std::string> MuseumScenarios() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(Source("scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("world: museum_domus", 0) == 0) {
        out.push_back(entry.path().string());
        break;
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Points on a primitive's surface (world frame): a disc's rim and centre, a box's edges every
// tenth of their length and its face centres; enough for the extreme of an angle over a convex
// emitter, which lies on its boundary.
std::vector<Eigen::Vector3d> SurfacePoints(const scene::Primitive& p) {
  std::vector<Eigen::Vector3d> body;
  if (p.shape == scene::Shape::kDisc || p.shape == scene::Shape::kAnnulus) {
    body.push_back(Eigen::Vector3d::Zero());
    for (int k = 0; k < 32; ++k) {
      const double a = k * 2.0 * core::kPi / 32.0;
      body.emplace_back(p.size.x() * std::cos(a), p.size.x() * std::sin(a), 0.0);
    }
  } else {
    // A box (or the bounding box of a cylinder or sphere: a superset, the conservative side).
    const Eigen::Vector3d h = p.shape == scene::Shape::kBox ? Eigen::Vector3d(p.size / 2.0)
                              : p.shape == scene::Shape::kCylinder
                                  ? Eigen::Vector3d(p.size.x(), p.size.y(), p.size.z() / 2.0)
                                  : Eigen::Vector3d(p.size);
    for (int axis = 0; axis < 3; ++axis) {
      for (int corner = 0; corner < 4; ++corner) {
        for (int k = 0; k <= 10; ++k) {
          Eigen::Vector3d q;
          q[axis] = h[axis] * (-1.0 + 0.2 * k);
          q[(axis + 1) % 3] = h[(axis + 1) % 3] * (corner & 1 ? 1.0 : -1.0);
          q[(axis + 2) % 3] = h[(axis + 2) % 3] * (corner & 2 ? 1.0 : -1.0);
          body.push_back(q);
        }
      }
      for (const double s : {-1.0, 1.0}) {
        Eigen::Vector3d q = Eigen::Vector3d::Zero();
        q[axis] = s * h[axis];
        body.push_back(q);
      }
    }
  }
  std::vector<Eigen::Vector3d> out;
  for (const auto& q : body) out.push_back(p.world_T_body * q);
  return out;
}

// How far below its horizon (degrees, from the sensor's xy plane) the camera images anything:
// the largest depression at which Project images some azimuth, from 30 degrees down in steps of
// 0.01 (a camera that sees 30 degrees below its horizon fails the test at 30).
double FieldBelowHorizonDeg(const optics::Camera& camera) {
  for (int i = 3000; i >= -9000; --i) {
    const double depression = i * 0.01 * kDeg;
    for (int k = 0; k < 72; ++k) {
      const double a = k * 5.0 * kDeg;
      const Eigen::Vector3d d(std::cos(depression) * std::cos(a), std::cos(depression) * std::sin(a),
                              -std::sin(depression));
      if (camera.Project(d * 10.0)) return i * 0.01;
    }
  }
  return -90.0;
}

struct Emitter {
  std::string name;
  std::vector<Eigen::Vector3d> mirrored;  // its surface points mirrored in the floor
  bool daylight = false;                  // glazing of illumination.daylight, else a lamp
};

TEST(FloorReflections, NoEmittersMirrorImageInTheMuseumFloorIsImagedByAGamalloCamera) {
  const std::vector<std::string> files = MuseumScenarios();
  // gamallo_domus_path, _path_real, _sweep and _crowd at least.
  ASSERT_GE(files.size(), 4u);
  // The closest approach of a lamp's reflection [0] and of the window's [1].
  double closest_depression[2] = {90.0, 90.0}, closest_margin[2] = {90.0, 90.0};
  std::string closest_what[2];
  int imaged_checks = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const runner::Scenario s = runner::LoadScenarioFile(file, FullRegistry());
    // A knocked mount (`events:`) would tilt the camera beyond the allowance: none has one.
    EXPECT_TRUE(s.events.empty()) << "a mount event: add its rotation to kTiltAllowanceDeg";
    // The window emits with daylight on (what gamallo_domus_path_real draws); its glass's
    // mirror images are left out (a second reflection, at most 8 % of a lamp).
    const scene::World world = scene::ApplyWorldEffects(s.world, {true, false});
    const auto floor = std::find_if(world.primitives.begin(), world.primitives.end(),
                                    [](const scene::Primitive& p) { return p.name == "floor"; });
    ASSERT_NE(floor, world.primitives.end());
    ASSERT_EQ(floor->shape, scene::Shape::kBox);
    const Eigen::Vector3d centre = floor->world_T_body.translation();
    const double floor_z = centre.z() + floor->size.z() / 2.0;
    std::vector<Emitter> emitters;
    int lamps = 0;
    for (const scene::Primitive& p : world.primitives) {
      if (!(p.material.emission > 0.0f)) continue;
      const scene::Primitive image =
          scene::MirrorPrimitive(p, Eigen::Vector3d(0.0, 0.0, floor_z), Eigen::Vector3d::UnitZ());
      const auto& windows = world.illumination.daylight_windows;
      emitters.push_back({p.name, SurfacePoints(image), std::find(windows.begin(), windows.end(), p.name) != windows.end()});
      lamps += p.material.emission > 1.0f;
      for (const auto& q : emitters.back().mirrored) ASSERT_LT(q.z(), floor_z) << p.name;
    }
    // Every light but those `lights_off:` switched off (they emit nothing, so mirror nothing).
    EXPECT_EQ(lamps + static_cast<int>(s.lights_off.names.size()), static_cast<int>(world.landmarks.lights.size()));
    // The lamps and the window band.
    EXPECT_EQ(static_cast<int>(std::count_if(emitters.begin(), emitters.end(), [](const Emitter& e) { return e.daylight; })),
              static_cast<int>(emitters.size()) - lamps);
    EXPECT_GE(static_cast<int>(emitters.size()), lamps + 1);
    for (const runner::ScenarioRobot& robot : s.robots) {
      EXPECT_LE(kSigmas * std::max(robot.spec.mount_swing.roll_stddev, robot.spec.mount_swing.pitch_stddev),
                1.5 * kDeg);
      for (const runner::CameraMount& mount : robot.cameras) {
        const optics::Camera& camera = mount.camera->camera;
        const double field_below = FieldBelowHorizonDeg(camera);
        // The fisheye's 185 degrees: 2.5 below its horizon.
        EXPECT_GT(field_below, 0.0);
        EXPECT_LT(field_below + kTiltAllowanceDeg, 10.0);
        if (mount.truth) {
          // The drawn mount error: within 3 sigma (1.5 degrees) of the profile.
          EXPECT_LE(std::max(std::abs(mount.truth->mount_rotate_deg.x()), std::abs(mount.truth->mount_rotate_deg.y())),
                    1.5);
        }
        // The hall's floor inside its walls, every metre, the robot's body 0.3 m from the walls.
        const double x0 = centre.x() - floor->size.x() / 2.0 + 0.3, x1 = centre.x() + floor->size.x() / 2.0 - 0.3;
        const double y0 = centre.y() - floor->size.y() / 2.0 + 0.3, y1 = centre.y() + floor->size.y() / 2.0 - 0.3;
        for (double x = x0; x <= x1 + 1e-9; x += (x1 - x0) / std::ceil(x1 - x0)) {
          for (double y = y0; y <= y1 + 1e-9; y += (y1 - y0) / std::ceil(y1 - y0)) {
            for (int heading = 0; heading < 4; ++heading) {
              Eigen::Isometry3d world_T_robot = Eigen::Isometry3d::Identity();
              world_T_robot.translation() = Eigen::Vector3d(x, y, floor_z);
              world_T_robot.linear() = Eigen::AngleAxisd(heading * 0.5 * core::kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
              const Eigen::Isometry3d sensor_T_world = (world_T_robot * mount.true_robot_T_sensor).inverse();
              for (const Emitter& e : emitters) {
                for (const Eigen::Vector3d& q : e.mirrored) {
                  const Eigen::Vector3d p = sensor_T_world * q;
                  ASSERT_FALSE(camera.Project(p).has_value())
                      << e.name << "'s floor reflection is imaged from (" << x << ", " << y << ")";
                  // Tilted towards it: the optical axis turned by the allowance towards p.
                  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(p).normalized();
                  const Eigen::Vector3d tilted = Eigen::AngleAxisd(-kTiltAllowanceDeg * kDeg, axis) * p;
                  ASSERT_FALSE(camera.Project(tilted).has_value())
                      << e.name << "'s floor reflection is imaged from (" << x << ", " << y << ") with the camera tilted";
                  imaged_checks += 2;
                  const double depression = std::asin(-p.z() / p.norm()) / kDeg;
                  const int kind = e.daylight ? 1 : 0;
                  if (depression - field_below < closest_margin[kind]) {
                    closest_margin[kind] = depression - field_below;
                    closest_depression[kind] = depression;
                    std::ostringstream what;
                    what << e.name << " (" << q.x() << ", " << q.y() << ", " << -q.z() << ") from (" << x << ", "
                         << y << "), " << mount.name << " in " << s.name;
                    closest_what[kind] = what.str();
                  }
                }
              }
            }
          }
        }
        // How far a lamp's reflection must be to enter the image: the lowest lamp at h above
        // the floor, the camera at h_c, the reflection atan((h + h_c) / d) below the horizon.
        double lowest = 1e9;
        for (const auto& light : world.landmarks.lights) lowest = std::min(lowest, light.position.z() - floor_z);
        const double h_c = mount.true_robot_T_sensor.translation().z();
        const double hall = std::hypot(floor->size.x(), floor->size.y());
        const double enter = (lowest + h_c) / std::tan(field_below * kDeg);
        const double enter_tilted = (lowest + h_c) / std::tan((field_below + kTiltAllowanceDeg) * kDeg);
        std::printf("%s %s: field %.2f deg below the horizon; the lowest lamp (%.2f m) reflected enters "
                    "beyond %.1f m (%.1f m tilted %.1f deg); the hall's diagonal %.1f m\n",
                    s.name.c_str(), mount.name.c_str(), field_below, lowest, enter, enter_tilted,
                    kTiltAllowanceDeg, hall);
        EXPECT_GT(enter_tilted, hall);
      }
    }
  }
  for (int kind = 0; kind < 2; ++kind) {
    std::printf("closest approach of %s: %.2f deg below the horizon, %.2f deg beyond the field's edge: %s\n",
                kind == 0 ? "a lamp's reflection" : "the window's", closest_depression[kind], closest_margin[kind],
                closest_what[kind].c_str());
    EXPECT_GT(closest_margin[kind], kTiltAllowanceDeg);
  }
  EXPECT_GT(imaged_checks, 100000);
}

}  // namespace
}  // namespace omnisim::pipelines
