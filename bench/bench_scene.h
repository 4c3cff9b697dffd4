// The renderer benchmarks' scene (docs/benchmarks.md, "Renderer"): the full RoboCup MSL field of
// scenes/msl_8robots.yaml with one camera of a chosen model on robot cyan_4, and the bodies'
// motion from frame to frame. Shared by build/omnisim-bench (Render/...) and
// build/omnisim-render-frames (instruction counts under callgrind).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/optics/camera.h"
#include "omnisim/scene/scene.h"

namespace omnisim::bench {

enum Model { kHyperbolic, kFisheye, kConical, kPerspective };

// A path below the source tree.
std::string Source(const std::string& path);

// The same optics on a sensor with `factor` times the pixels per axis.
optics::Camera Scaled(const optics::Camera& camera, double factor);

// The benchmark scene with one camera of `model` at `width` pixels across, on robot cyan_4
// (near the centre circle, facing the magenta half): the omni cameras on its mast, the fisheye
// looking straight down from the same place, the perspective camera looking forward.
scene::Scene BenchScene(Model model, int width);

// The bodies move every frame, as in the closed loop: the robots drive slowly and the ball
// rolls. Periodic in `frame` with period 300.
std::vector<Eigen::Isometry3d> MovedBodies(const scene::Scene& scene, std::int64_t frame);

// The benchmark programs' flags: `text` as an integer in [lo, hi], or nothing; the model a
// --camera value names (hyperbolic, fisheye, conical, perspective), or nothing.
std::optional<int> IntInRange(const std::string& text, int lo, int hi);
std::optional<Model> ModelFromName(const std::string& name);

}  // namespace omnisim::bench
