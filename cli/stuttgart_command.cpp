// omnisim stuttgart-calibrate: the front camera's pan and tilt from the omni camera (RFC
// Stuttgart, Sec. III.B), written as a camera-pose file a scenario's camera can use.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "cli.h"
#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/pipelines/stuttgart.h"
#include "omnisim/runner/scenario.h"

namespace omnisim::cli {
namespace {

namespace fs = std::filesystem;

// [roll, pitch, yaw] (deg) of R = Rz(yaw) Ry(pitch) Rx(roll) (scene/pose.h's convention).
Eigen::Vector3d RpyDeg(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * core::kRadToDeg;
}

}  // namespace

int RunStuttgartCalibrate(const Args& args) {
  std::string scenario_name, out, robot = "rfc_1";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> const std::string& { return OptionValue(args, &i, what); };
    if (a == "--out") {
      out = value("a file");
    } else if (a == "--robot") {
      robot = value("a robot name");
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (scenario_name.empty()) {
      scenario_name = a;
    } else {
      throw UsageError{"expected one scenario"};
    }
  }
  if (scenario_name.empty()) throw UsageError{"expected a scenario (a file or a name)"};
  if (out.empty()) throw UsageError{"--out POSE.yaml is required"};
  if (fs::path(out).extension() != ".yaml") throw UsageError{"--out must name a .yaml file"};
  CheckOutputFile(out, "--out");
  const std::optional<std::string> file = runner::FindScenarioFile(scenario_name);
  if (!file) throw config::InputError(scenario_name, 0, "", "no such scenario: not a file, nor a scenario name");
  const runner::Scenario scenario = runner::LoadScenarioFile(*file);
  pipelines::FrontCameraCalibration c;
  try {
    c = pipelines::CalibrateFrontCamera(scenario, robot);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const config::InputError*>(&e)) throw;
    std::fprintf(stderr, "omnisim stuttgart-calibrate: %s\n", e.what());
    return kNoResult;
  }
  const Eigen::Vector3d p = c.calibrated.translation();
  const Eigen::Vector3d rpy = RpyDeg(c.calibrated.linear());
  const Eigen::Vector3d rpy0 = RpyDeg(c.nominal.linear());
  char pose[256];
  std::snprintf(pose, sizeof pose, "{position: [%.4f, %.4f, %.4f], rpy_deg: [%.3f, %.3f, %.3f]}", p.x(), p.y(),
                p.z(), rpy.x(), rpy.y(), rpy.z());
  // Written beside and moved into place: the file appears whole or not at all.
  const std::string staging = out + ".partial";
  {
    std::ofstream f(staging);
    f << "# The " << c.camera << " camera of " << c.robot << " calibrated by omnisim stuttgart-calibrate from\n"
      << "# " << *file << " (" << c.samples << " still-ball pairs): pan " << c.pan_deg << " deg, tilt "
      << c.tilt_deg << " deg; the rays' rms disagreement with the omni camera " << c.rms_before_deg
      << " deg before, " << c.rms_after_deg << " deg after.\n"
      << "# A scenario's camera uses it as `pose_file: " << out << "` instead of `pose:`.\n"
      << "format: omnisim_camera_pose\n"
      << "robot: " << c.robot << "\n"
      << "camera: " << c.camera << "\n"
      << "pose: " << pose << "\n";
    if (!f) throw std::runtime_error("cannot write " + staging);
  }
  fs::rename(staging, out);
  std::printf("%s camera of %s: %d still-ball pairs\n", c.camera.c_str(), c.robot.c_str(), c.samples);
  std::printf("  pan  %+7.3f deg (about the robot's z axis)\n  tilt %+7.3f deg (about the camera's x axis)\n",
              c.pan_deg, c.tilt_deg);
  std::printf("  rms disagreement with the omni camera: %.3f deg before, %.3f deg after\n", c.rms_before_deg,
              c.rms_after_deg);
  std::printf("  mounted rpy_deg [%.3f, %.3f, %.3f] -> calibrated %s\n", rpy0.x(), rpy0.y(), rpy0.z(), pose);
  std::printf("wrote %s\n", out.c_str());
  return kOk;
}

}  // namespace omnisim::cli
