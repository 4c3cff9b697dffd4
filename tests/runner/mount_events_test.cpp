// Camera mount events (`events: [{t, robot, camera, rotate_deg}]`: the true mount the renderer
// uses turns, the nominal one the software gets stays), a camera's `calibration:` file (the
// model the software gets while the renderer keeps `file`) and its `truth:` block (the renderer
// uses the file with errors, the software the file).
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

// What the test perception saw of each frame.
struct SeenFrame {
  std::uint64_t index = 0;
  cv::Mat image;
  Eigen::Isometry3d robot_T_sensor;
  std::shared_ptr<const optics::Camera> model;
};

class FrameProbe : public Perception {
 public:
  explicit FrameProbe(std::shared_ptr<std::vector<SeenFrame>> seen) : seen_(std::move(seen)) {}
  PerceptionOutput Process(const CameraFrame& frame) override {
    seen_->push_back({frame.index, frame.image.clone(), frame.robot_T_sensor, frame.model});
    PerceptionOutput out;
    out.stamp = frame.stamp;
    out.camera = frame.camera;
    return out;
  }

 private:
  std::shared_ptr<std::vector<SeenFrame>> seen_;
};

Registry ProbeRegistry(std::shared_ptr<std::vector<SeenFrame>> seen) {
  Registry registry = Registry::WithBuiltins();
  registry.AddPerception("frame_probe", {"test only",
                                         [seen](config::MapReader&, const StageSetup&) -> Maker<Perception> {
                                           return [seen](const RobotContext&) {
                                             return std::make_unique<FrameProbe>(seen);
                                           };
                                         },
                                         {}});
  return registry;
}

// A robot with a 160 x 120 hyperbolic camera (`camera_keys` appended to its mount) looking at
// the field, three frames at 0, 0.1 and 0.2 s.
std::string Scenario3Frames(const std::string& rpy, const std::string& camera_keys, const std::string& events) {
  return R"(
world: robocup_msl_2004
duration: 0.25
seed: 7
robots:
  - name: r1
    team: cyan
    start: {position: [-2, 0.5], yaw_deg: 20}
    cameras:
      - {name: omni, file: )" + testing::LowResCameraFile() + R"(, pose: {position: [0, 0, 0.8], rpy_deg: )" + rpy +
         R"(}, rate_hz: 10)" + camera_keys + R"(}
    perception: {type: frame_probe}
    controller: {type: scripted, commands: [{t: 0}]}
ball: {position: [-1, 0]}
)" + events;
}

std::vector<SeenFrame> Frames(const std::string& text, const std::string& name) {
  auto seen = std::make_shared<std::vector<SeenFrame>>();
  const Registry registry = ProbeRegistry(seen);
  const Scenario s = testing::LoadText(text, name, registry);
  RunOptions options;
  options.frame_mode = FrameMode::kRender;
  RunScenario(s, options);
  return *seen;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(MountEvents, FromTheEventOnTheCameraSeesFromTheKnockedMountAndTheSoftwareKeepsTheNominal) {
  const std::vector<SeenFrame> knocked =
      Frames(Scenario3Frames("[0, 0, 0]", "", "events: [{t: 0.15, robot: r1, camera: omni, rotate_deg: [0, 0, 3]}]\n"),
          "events_knocked");
  const std::vector<SeenFrame> nominal = Frames(Scenario3Frames("[0, 0, 0]", "", ""), "events_nominal");
  const std::vector<SeenFrame> turned = Frames(Scenario3Frames("[0, 0, 3]", "", ""), "events_turned");
  ASSERT_EQ(knocked.size(), 3u);
  ASSERT_EQ(nominal.size(), 3u);
  ASSERT_EQ(turned.size(), 3u);
  // Before the event: the nominal images; from it on: those of a camera mounted 3 deg turned.
  EXPECT_TRUE(SameBytes(knocked[0].image, nominal[0].image));
  EXPECT_TRUE(SameBytes(knocked[1].image, nominal[1].image));
  EXPECT_TRUE(SameBytes(knocked[2].image, turned[2].image));
  EXPECT_FALSE(SameBytes(knocked[2].image, nominal[2].image));
  // The software is told the nominal mount throughout.
  for (const SeenFrame& f : knocked) {
    EXPECT_TRUE(f.robot_T_sensor.isApprox(nominal[f.index].robot_T_sensor, 0.0)) << f.index;
  }
}

TEST(MountEvents, ACalibrationFileIsTheSoftwaresModelAndTheRendererKeepsTheFile) {
  // The mirror centre 3 px off in the software's model.
  const std::string decalibrated = omnisim::testing::WriteTempFile(
      "runner_lowres_decalibrated.yaml",
      "model: hyperbolic\nimage: {width: 160, height: 120}\npinhole: {fx: 157.5, fy: 157.5, cx: 82.5, cy: 59.5}\n"
      "mirror: {a: 0.028, b: 0.023, rim_radius: 0.030, blind_radius: 0.0018}\n");
  const std::vector<SeenFrame> with = Frames(Scenario3Frames("[0, 0, 0]", ", calibration: " + decalibrated, ""), "calibrated");
  const std::vector<SeenFrame> without = Frames(Scenario3Frames("[0, 0, 0]", "", ""), "uncalibrated");
  ASSERT_EQ(with.size(), 3u);
  EXPECT_TRUE(SameBytes(with[0].image, without[0].image));  // rendered from `file`
  const Eigen::Vector3d p(0.6, 0.3, -0.7);  // a point below the mirror, sensor frame
  const auto a = with[0].model->Project(p), b = without[0].model->Project(p);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(a->x() - b->x(), 3.0, 1e-9);
  EXPECT_NEAR(a->y() - b->y(), 0.0, 1e-9);
}

TEST(MountEvents, BadInputNamesFileLineKeyAndRule) {
  const std::string perspective = omnisim::testing::WriteTempFile(
      "runner_lowres_perspective.yaml", "model: perspective\nimage: {width: 160, height: 120}\n"
                                        "pinhole: {fx: 150, fy: 150, cx: 79.5, cy: 59.5}\n");
  const std::string bigger = omnisim::testing::WriteTempFile(
      "runner_bigger_hyperbolic.yaml",
      "model: hyperbolic\nimage: {width: 320, height: 240}\npinhole: {fx: 315, fy: 315, cx: 159.5, cy: 119.5}\n"
      "mirror: {a: 0.028, b: 0.023, rim_radius: 0.030, blind_radius: 0.0018}\n");
  const auto event = [](const std::string& e) { return Scenario3Frames("[0, 0, 0]", "", "events: [" + e + "]\n"); };
  const auto truth = [](const std::string& t) { return Scenario3Frames("[0, 0, 0]", ", truth: " + t, ""); };
  const auto on_perspective = [&perspective](const std::string& keys) {
    std::string text = Scenario3Frames("[0, 0, 0]", keys, "");
    return text.replace(text.find(testing::LowResCameraFile()), testing::LowResCameraFile().size(), perspective);
  };
  const std::vector<testing::BadCase> cases = {
      {"late", event("{t: 0.25, robot: r1, camera: omni, rotate_deg: [0, 0, 3]}"), "events[0].t",
       "must lie in [0, duration)"},
      {"robot", event("{t: 0.1, robot: r2, camera: omni, rotate_deg: [0, 0, 3]}"), "events[0].robot", "unknown robot 'r2'"},
      {"camera", event("{t: 0.1, robot: r1, camera: front, rotate_deg: [0, 0, 3]}"), "events[0].camera",
       "has no camera 'front'"},
      {"angle", event("{t: 0.1, robot: r1, camera: omni, rotate_deg: [0, 0, 400]}"), "events[0].rotate_deg",
       "must lie in [-180, 180]"},
      {"angle_nan", event("{t: 0.1, robot: r1, camera: omni, rotate_deg: [0, .nan, 0]}"), "events[0].rotate_deg[1]", ""},
      {"unknown", event("{t: 0.1, robot: r1, camera: omni, rotate_deg: [0, 0, 1], shift: 2}"), "events[0].shift",
       "unknown key"},
      {"calibration_missing", Scenario3Frames("[0, 0, 0]", ", calibration: cameras/nope.yaml", ""),
       "robots[0].cameras[0].calibration", "does not exist"},
      {"calibration_model", Scenario3Frames("[0, 0, 0]", ", calibration: " + perspective, ""),
       "robots[0].cameras[0].calibration", "must be a hyperbolic camera"},
      {"calibration_size", Scenario3Frames("[0, 0, 0]", ", calibration: " + bigger, ""),
       "robots[0].cameras[0].calibration", "image size"},
      {"truth_key", truth("{centre: [1, 0]}"), "robots[0].cameras[0].truth.centre", "unknown key"},
      {"truth_param", truth("{params: {lens.a: 1}}"), "robots[0].cameras[0].truth.params.lens.a",
       "is not a parameter of the hyperbolic camera (one of: pinhole.cx"},
      {"truth_sigma", truth("{centre_px: {sigma: [1, -1]}}"), "robots[0].cameras[0].truth.centre_px.sigma",
       "every sigma must be >= 0"},
      {"truth_sigma_size", truth("{centre_px: {sigma: [1]}}"), "robots[0].cameras[0].truth.centre_px.sigma", ""},
      {"truth_focal", truth("{focal_scale: 3}"), "robots[0].cameras[0].truth.focal_scale", "must lie in (0.5, 2)"},
      {"truth_impossible", truth("{params: {mirror.a: -0.05}}"), "robots[0].cameras[0].truth.params",
       "makes a camera that cannot exist: mirror.a: must be"},
      {"truth_mount", truth("{mount: {position_m: [2, 0, 0]}}"), "robots[0].cameras[0].truth.mount.position_m",
       "at most 1 m"},
      {"truth_rotation", truth("{mount: {rotate_deg: [0, 200, 0]}}"), "robots[0].cameras[0].truth.mount.rotate_deg",
       "[-180, 180]"},
      {"truth_mirror_tilt", truth("{mirror_tilt_deg: [12, 0]}"), "robots[0].cameras[0].truth.mirror_tilt_deg",
       "makes a camera that cannot exist: mirror.tilt_deg: each tilt must be finite and at most 10 degrees"},
      {"truth_mirror_offset", truth("{mirror_offset_m: [0, 0.02, 0]}"), "robots[0].cameras[0].truth.mirror_offset_m",
       "at most 0.01 m"},
      {"truth_mirror_size", truth("{mirror_tilt_deg: [1, 0, 0]}"), "robots[0].cameras[0].truth.mirror_tilt_deg", ""},
      {"truth_mirror_perspective", on_perspective(", truth: {mirror_offset_m: [0.001, 0, 0]}"),
       "robots[0].cameras[0].truth.mirror_offset_m", "hyperbolic cameras only, and this camera is perspective"},
  };
  auto seen = std::make_shared<std::vector<SeenFrame>>();
  const Registry registry = ProbeRegistry(seen);
  testing::ExpectLoadErrors("bad_events", cases, registry);
}

TEST(CameraTruth, TheRendererSeesTheTrueCameraAndTheSoftwareTheFile) {
  // The truth's centre 3 px off renders what a file with that centre renders; the software is
  // given the file.
  const std::string shifted = omnisim::testing::WriteTempFile(
      "runner_lowres_shifted.yaml",
      "model: hyperbolic\nimage: {width: 160, height: 120}\npinhole: {fx: 157.5, fy: 157.5, cx: 82.5, cy: 59.5}\n"
      "mirror: {a: 0.028, b: 0.023, rim_radius: 0.030, blind_radius: 0.0018}\n");
  std::string text = Scenario3Frames("[0, 0, 0]", ", truth: {centre_px: [3, 0]}", "");
  const std::vector<SeenFrame> truth = Frames(text, "truth_centre");
  const std::vector<SeenFrame> nominal = Frames(Scenario3Frames("[0, 0, 0]", "", ""), "truth_nominal");
  std::string shifted_text = Scenario3Frames("[0, 0, 0]", "", "");
  shifted_text.replace(shifted_text.find(testing::LowResCameraFile()), testing::LowResCameraFile().size(), shifted);
  const std::vector<SeenFrame> physical = Frames(shifted_text, "truth_physical");
  ASSERT_EQ(truth.size(), 3u);
  ASSERT_EQ(physical.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(SameBytes(truth[k].image, physical[k].image)) << k;
    EXPECT_FALSE(SameBytes(truth[k].image, nominal[k].image)) << k;
    const Eigen::Vector3d p(0.6, 0.3, -0.7);
    const auto a = truth[k].model->Project(p), b = nominal[k].model->Project(p);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(*a, *b) << "the software's model is the file's";
  }
  // The mount error: the images of a camera mounted 3 degrees turned; the software is told the
  // nominal mount.
  const std::vector<SeenFrame> knocked =
      Frames(Scenario3Frames("[0, 0, 0]", ", truth: {mount: {rotate_deg: [0, 0, 3]}}", ""), "truth_mount");
  const std::vector<SeenFrame> turned = Frames(Scenario3Frames("[0, 0, 3]", "", ""), "truth_turned");
  ASSERT_EQ(knocked.size(), 3u);
  EXPECT_TRUE(SameBytes(knocked[1].image, turned[1].image));
  EXPECT_TRUE(knocked[1].robot_T_sensor.isApprox(nominal[1].robot_T_sensor, 0.0));
}

TEST(Belief, ExactHandsTheSoftwareTheCameraAsRenderedAndTheRunSaysSo) {
  // belief: exact gives the software the truth's model and mount; the default, calibrated, the
  // file's and the nominal mount. The images are the same either way.
  const std::string keys = ", truth: {centre_px: [3, -1], mount: {rotate_deg: [0, 0, 2]}}";
  const std::string calibrated_text = Scenario3Frames("[0, 0, 0]", keys, "");
  std::string exact_text = calibrated_text;
  exact_text.replace(exact_text.find("seed: 7"), 7, "seed: 7\nbelief: exact");
  const std::vector<SeenFrame> calibrated = Frames(calibrated_text, "belief_calibrated");
  const std::vector<SeenFrame> exact = Frames(exact_text, "belief_exact");
  ASSERT_EQ(calibrated.size(), 3u);
  ASSERT_EQ(exact.size(), 3u);
  auto seen = std::make_shared<std::vector<SeenFrame>>();
  const Scenario s = testing::LoadText(exact_text, "belief_exact_load", ProbeRegistry(seen));
  EXPECT_EQ(s.belief, Belief::kExact);
  const CameraMount& m = s.robots[0].cameras[0];
  const Eigen::Vector3d p(0.6, 0.3, -0.7);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(SameBytes(calibrated[k].image, exact[k].image)) << k;
    const auto rendered = m.camera->camera.Project(p), got = exact[k].model->Project(p);
    const auto believed = calibrated[k].model->Project(p);
    ASSERT_TRUE(rendered && got && believed);
    EXPECT_EQ(*got, *rendered) << "exact: the software's model is the rendered one";
    EXPECT_NEAR((*rendered - *believed).x(), 3.0, 1e-9) << "calibrated: the file's";
    EXPECT_TRUE(exact[k].robot_T_sensor.isApprox(m.true_robot_T_sensor, 1e-12));
    EXPECT_FALSE(calibrated[k].robot_T_sensor.isApprox(m.true_robot_T_sensor, 1e-6));
  }
  // The run's header says which belief it had; camera_truth.yaml too.
  RunResult r;
  r.scenario = "x";
  r.belief = BeliefName(s.belief);
  EXPECT_NE(MetricsJson(r).find("\"belief\": \"exact\""), std::string::npos) << MetricsJson(r);
  EXPECT_NE(CameraTruthYaml(s).find("belief: exact"), std::string::npos);
  const Scenario c = testing::LoadText(calibrated_text, "belief_calibrated_load", ProbeRegistry(seen));
  EXPECT_EQ(c.belief, Belief::kCalibrated);
  EXPECT_STREQ(BeliefName(c.belief), "calibrated");
}

TEST(Belief, BadValuesAreErrors) {
  auto seen = std::make_shared<std::vector<SeenFrame>>();
  // Scenario3Frames with `belief: VALUE` after its seed (line 5) and `camera_keys` on its camera.
  const auto expect_error = [&](const std::string& value, const std::string& camera_keys, const std::string& message) {
    std::string text = Scenario3Frames("[0, 0, 0]", camera_keys, "");
    text.replace(text.find("seed: 7"), 7, "seed: 7\nbelief: " + value);
    try {
      testing::LoadText(text, "belief_bad", ProbeRegistry(seen));
      ADD_FAILURE() << "no error for belief: " << value;
    } catch (const config::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expect_error("truth", "", ":5: belief: must be calibrated or exact, but it is 'truth'");
  expect_error("exact", ", calibration: " + testing::LowResCameraFile(), "calibration: must not be given with belief: exact");
}

TEST(CameraTruth, DrawsFollowTheSeedAndAreWrittenOut) {
  auto seen = std::make_shared<std::vector<SeenFrame>>();
  const Registry registry = ProbeRegistry(seen);
  const std::string keys = ", truth: {centre_px: {sigma: [2, 2]}, focal_scale: {sigma: 0.01}, "
                           "params: {mirror.a: {sigma: 0.0005}, pinhole.fy: 0.5}}";
  std::string text = Scenario3Frames("[0, 0, 0]", keys, "");
  const Scenario a = testing::LoadText(text, "truth_draw_a", registry);
  const Scenario b = testing::LoadText(text, "truth_draw_b", registry);
  text.replace(text.find("seed: 7"), 7, "seed: 8");
  const Scenario c = testing::LoadText(text, "truth_draw_c", registry);
  const CameraTruth& ta = *a.robots[0].cameras[0].truth;
  const CameraTruth& tb = *b.robots[0].cameras[0].truth;
  const CameraTruth& tc = *c.robots[0].cameras[0].truth;
  EXPECT_EQ(ta.centre_px, tb.centre_px);
  EXPECT_EQ(ta.focal_scale, tb.focal_scale);
  EXPECT_NE(ta.centre_px, tc.centre_px);
  EXPECT_NE(ta.focal_scale, 1.0);
  ASSERT_EQ(ta.params.size(), 2u);
  EXPECT_EQ(ta.params[0].first, "mirror.a");
  EXPECT_EQ(ta.params[1], (std::pair<std::string, double>("pinhole.fy", 0.5)));
  // The renderer's camera holds the errors; the software's is the file's.
  const auto& mount = a.robots[0].cameras[0];
  const auto& physical = std::get<optics::HyperbolicCamera>(mount.camera->camera.model()).params();
  const auto& belief = std::get<optics::HyperbolicCamera>(mount.calibration->model()).params();
  EXPECT_NEAR(physical.pinhole.cx - belief.pinhole.cx, ta.centre_px.x(), 1e-12);
  EXPECT_NEAR(physical.pinhole.fx / belief.pinhole.fx, ta.focal_scale, 1e-12);
  EXPECT_NEAR(physical.pinhole.fy - belief.pinhole.fy * ta.focal_scale, 0.5, 1e-12);
  EXPECT_NEAR(physical.a - belief.a, ta.params[0].second, 1e-15);
  // camera_truth.yaml records them.
  const std::string yaml = CameraTruthYaml(a);
  EXPECT_NE(yaml.find("format: omnisim_camera_truth"), std::string::npos);
  EXPECT_NE(yaml.find("camera: omni"), std::string::npos);
  EXPECT_NE(yaml.find("pinhole.fy: 0.5"), std::string::npos) << yaml;
}

TEST(CameraTruth, AMisalignedMirrorIsRenderedAndRecordedAndTheSoftwareKeepsTheFile) {
  auto seen = std::make_shared<std::vector<SeenFrame>>();
  const Registry registry = ProbeRegistry(seen);
  const std::string keys = ", truth: {mirror_tilt_deg: {sigma: [1, 1]}, mirror_offset_m: [0.001, 0, 0]}";
  const std::string text = Scenario3Frames("[0, 0, 0]", keys, "");
  const Scenario a = testing::LoadText(text, "truth_mirror_a", registry);
  const CameraTruth& t = *a.robots[0].cameras[0].truth;
  EXPECT_NE(t.mirror_tilt_deg.x(), 0.0);
  EXPECT_EQ(t.mirror_offset_m, Eigen::Vector3d(0.001, 0, 0));
  const auto& physical = std::get<optics::HyperbolicCamera>(a.robots[0].cameras[0].camera->camera.model());
  const auto& belief = std::get<optics::HyperbolicCamera>(a.robots[0].cameras[0].calibration->model());
  EXPECT_FALSE(physical.aligned());
  EXPECT_TRUE(belief.aligned());
  EXPECT_NEAR(physical.params().mirror_tilt.y(), t.mirror_tilt_deg.y() * core::kDegToRad, 1e-15);
  const std::string yaml = CameraTruthYaml(a);
  EXPECT_NE(yaml.find("mirror_offset_m: [0.001, 0, 0]"), std::string::npos) << yaml;
  // The images differ from the aligned camera's; the software's model is the file's.
  const std::vector<SeenFrame> tilted = Frames(text, "truth_mirror_frames");
  const std::vector<SeenFrame> nominal = Frames(Scenario3Frames("[0, 0, 0]", "", ""), "truth_mirror_nominal");
  ASSERT_EQ(tilted.size(), 3u);
  EXPECT_FALSE(SameBytes(tilted[0].image, nominal[0].image));
  const Eigen::Vector3d p(0.6, 0.3, -0.7);
  EXPECT_EQ(*tilted[0].model->Project(p), *nominal[0].model->Project(p));
}

// A camera-pose file (`pose_file:`, as omnisim stuttgart-calibrate writes it) mounts the camera
// exactly as the same `pose:` would.
TEST(CameraPoseFile, MountsTheCameraAsItsPoseWould) {
  const std::string file = omnisim::testing::WriteTempFile(
      "runner_omni_pose.yaml",
      "# written by a test\nformat: omnisim_camera_pose\nrobot: r1\ncamera: omni\n"
      "pose: {position: [0.01, 0, 0.8], rpy_deg: [1.5, 0, 2]}\n");
  std::string text = Scenario3Frames("[1.5, 0, 2]", "", "");
  const std::vector<SeenFrame> posed = Frames(text, "posed");
  text.replace(text.find("pose: {position: [0, 0, 0.8], rpy_deg: [1.5, 0, 2]}"),
               std::strlen("pose: {position: [0, 0, 0.8], rpy_deg: [1.5, 0, 2]}"), "pose_file: " + file);
  const std::vector<SeenFrame> filed = Frames(text, "pose_filed");
  ASSERT_EQ(filed.size(), 3u);
  // The file's position is 1 cm off the `pose:` one: the mounts differ by exactly that.
  EXPECT_NEAR((filed[0].robot_T_sensor.translation() - posed[0].robot_T_sensor.translation()).norm(), 0.01, 1e-12);
  EXPECT_TRUE(filed[0].robot_T_sensor.linear().isApprox(posed[0].robot_T_sensor.linear(), 1e-12));
  EXPECT_FALSE(SameBytes(filed[0].image, posed[0].image));
}

TEST(CameraPoseFile, BadInputNamesFileLineKeyAndRule) {
  const auto with_file = [](const std::string& name, const std::string& contents) {
    std::string text = Scenario3Frames("[0, 0, 0]", "", "");
    const std::string path = omnisim::testing::WriteTempFile(name, contents);
    text.replace(text.find("pose: {position: [0, 0, 0.8], rpy_deg: [0, 0, 0]}"),
                 std::strlen("pose: {position: [0, 0, 0.8], rpy_deg: [0, 0, 0]}"), "pose_file: " + path);
    return text;
  };
  auto seen = std::make_shared<std::vector<SeenFrame>>();
  const Registry registry = ProbeRegistry(seen);
  // In the scenario: both keys at once.
  testing::ExpectLoadErrors("bad_pose_file",
                            {{"both", Scenario3Frames("[0, 0, 0]", ", pose_file: x.yaml", ""),
                              "robots[0].cameras[0].pose_file", "exactly one"}},
                            registry);
  // In the pose file: the error names that file, its line and key.
  struct FileCase {
    std::string name, contents, key, rule;
    int line;
  };
  const FileCase cases[] = {
      {"pose_missing.yaml", "x: 1\n", "format", "missing required key", 1},
      {"pose_format.yaml", "format: omnisim_camera\ncamera: omni\npose: {position: [0, 0, 1]}\n", "format",
       "must be omnisim_camera_pose", 1},
      {"pose_camera.yaml", "format: omnisim_camera_pose\ncamera: front\npose: {position: [0, 0, 1]}\n", "camera",
       "not 'omni'", 2},
      {"pose_extra.yaml", "format: omnisim_camera_pose\ncamera: omni\npose: {position: [0, 0, 1]}\nscale: 2\n",
       "scale", "unknown key", 4},
  };
  for (const FileCase& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      testing::LoadText(with_file(c.name, c.contents), "pose_file_user", registry);
      ADD_FAILURE() << "loaded";
    } catch (const config::InputError& e) {
      EXPECT_NE(e.file().find(c.name), std::string::npos) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.rule), std::string::npos) << e.what();
    }
  }
}


// The shutter in the loop (render/shutter.h): the renderer is given the bodies' poses over the
// exposure from the run's recorded steps.

// The ball rolling at 8 m/s across the camera's view; a 30 ms exposure smears it over two of
// its diameters, and the same run gives the same bytes.
TEST(ShutterInTheLoop, AMovingBallIsSmearedOverTheExposureAndRunsRepeat) {
  const std::string sharp_text = Scenario3Frames("[0, 0, 0]", "", "");
  std::string moving = sharp_text;
  const std::string still_ball = "ball: {position: [-1, 0]}";
  moving.replace(moving.find(still_ball), still_ball.size(), "ball: {position: [-1.3, -0.6], velocity: [0, 8, 0]}");
  std::string blurred = moving;
  const std::string rate = "rate_hz: 10";
  blurred.replace(blurred.find(rate), rate.size(), "rate_hz: 10, sensor: {exposure_s: 0.03}");
  const std::vector<SeenFrame> sharp = Frames(moving, "shutter_sharp");
  const std::vector<SeenFrame> a = Frames(blurred, "shutter_blur_a");
  const std::vector<SeenFrame> b = Frames(blurred, "shutter_blur_b");
  ASSERT_EQ(sharp.size(), 3u);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(SameBytes(a[i].image, b[i].image)) << i;
  // The frame at 0 s has no past: the ball is where it starts, as in the sharp run.
  EXPECT_TRUE(SameBytes(a[0].image, sharp[0].image));
  // Later frames differ from the sharp ones where the ball moved, and only a little elsewhere.
  for (std::size_t i = 1; i < 3; ++i) {
    cv::Mat diff;
    cv::absdiff(a[i].image, sharp[i].image, diff);
    cv::Mat grey;
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::countNonZero(grey > 30), 8) << i;
    EXPECT_LT(cv::countNonZero(grey > 30), 200) << i;
  }
}

// A placement is a jump, not a motion: a frame right after the ball is placed sees it only at
// its new place, as an instantaneous shutter does.
TEST(ShutterInTheLoop, APlacementIsNotSmeared) {
  std::string text = Scenario3Frames("[0, 0, 0]", "", "");
  const std::string still_ball = "ball: {position: [-1, 0]}";
  text.replace(text.find(still_ball), still_ball.size(),
               "ball: {placements: {every_s: 0.1, positions: [[-1, 0], [-1.5, 0.6], [-0.6, -0.5]]}}");
  std::string exposed = text;
  const std::string rate = "rate_hz: 10";
  exposed.replace(exposed.find(rate), rate.size(), "rate_hz: 10, sensor: {exposure_s: 0.05}");
  const std::vector<SeenFrame> sharp = Frames(text, "placed_sharp");
  const std::vector<SeenFrame> blurred = Frames(exposed, "placed_exposed");
  ASSERT_EQ(sharp.size(), 3u);
  ASSERT_EQ(blurred.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    cv::Mat diff;
    cv::absdiff(sharp[i].image, blurred[i].image, diff);
    double worst = 0.0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    EXPECT_LE(worst, 1.0) << "frame " << i;
  }
}

}  // namespace
}  // namespace omnisim::runner
