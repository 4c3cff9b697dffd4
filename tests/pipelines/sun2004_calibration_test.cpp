// Sun et al.'s calibration in the loop (vision/sun2004_calibration.h, a scenario's
// `calibration_frames:`): the runner renders the ball at the scenario's distances through the
// physical camera; the tables fitted on those frames reproduce the true camera's ranges on an
// ideal camera and follow a decalibrated truth camera where the believed model does not. The
// test compares with the truth camera (which no stage ever gets) to judge the fit.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/vision/colour.h"
#include "omnisim/vision/range_calibration.h"
#include "omnisim/vision/sun2004_calibration.h"
#include "pipeline_test_util.h"

namespace omnisim::pipelines {
namespace {

using testing::FullRegistry;
using testing::Source;

// A perception that keeps the calibration frames it is given.
std::vector<runner::CalibrationFrame>* g_captured = nullptr;

class CaptureCalibration : public runner::Perception {
 public:
  void Calibrate(const std::vector<runner::CalibrationFrame>& frames) override {
    if (g_captured) *g_captured = frames;
  }
  runner::PerceptionOutput Process(const runner::CameraFrame& frame) override {
    runner::PerceptionOutput out;
    out.stamp = frame.stamp;
    out.camera = frame.camera;
    return out;
  }
};

runner::Registry CaptureRegistry() {
  runner::Registry r = FullRegistry();
  r.AddPerception("capture_calibration",
                  {"test: keeps its calibration frames",
                   [](config::MapReader&, const runner::StageSetup&) -> runner::Maker<runner::Perception> {
                     return [](const runner::RobotContext&) { return std::make_unique<CaptureCalibration>(); };
                   },
                   {},
                   false});
  return r;
}

const char* const kNodes = "[1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]";
const char* const kChecks = "[1.75, 2.25, 2.75, 3.25, 3.75, 4.25, 4.75]";

std::string Scenario(const std::string& truth, const std::string& perception, double duration = 0.05) {
  return R"(
name: sun_calibration
world: robocup_msl_2004
duration: )" + std::to_string(duration) + R"(
seed: 3
metrics: [timing]
robots:)" + testing::JiaolongBody() + R"(    start: {position: [-3, 1]}
    cameras:
      - name: omni
        file: )" + Source("cameras/sun2004_conical.yaml") + R"(
        pose: {position: [0, 0, 0.60]}
        rate_hz: 5
        sensor: {noise_sigma: 2.5, blur_sigma: 0.5}
        calibration_frames: {pose: {position: [0, 0]}, distances_m: )" + kNodes + R"(, check_m: )" + kChecks + R"(,
                             azimuths_deg: [0, 45, 135, 180, 225, 315]})" + truth + R"(
    perception: )" + perception + R"(
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0}]}
)";
}

struct Fitted {
  runner::Scenario scenario;
  vision::Sun2004Calibration calibration;
};

Fitted Fit(const std::string& truth) {
  const runner::Registry registry = CaptureRegistry();
  Fitted f{runner::LoadScenarioFile(
               omnisim::testing::WriteTempFile("sun_calibration.yaml", Scenario(truth, "{type: capture_calibration}")),
               registry),
           {}};
  std::vector<runner::CalibrationFrame> frames;
  g_captured = &frames;
  runner::RunScenario(f.scenario);
  g_captured = nullptr;
  EXPECT_EQ(frames.size(), 16u * 6u);
  std::vector<vision::CalibrationImage> images;
  for (const runner::CalibrationFrame& c : frames) images.push_back({c.frame.image, c.distance_m, c.azimuth_rad, c.check});
  const vision::ColourThresholds colours = vision::ReadColourThresholds(Source("colours/sun2004_conical.yaml"));
  const runner::CameraMount& m = f.scenario.robots[0].cameras[0];
  f.calibration = vision::CalibrateSun2004(images, *m.calibration, 0.60, 0.0, 0.11, colours, {});
  return f;
}

// A table's relative errors against the truth camera's floor range, every 5 cm of true floor
// distance from `from` to `to` m (at the truth's radius along +u), sorted.
struct RelativeErrors {
  double median = 0.0, worst = 0.0;
};
RelativeErrors Errors(const vision::RangeCurve& table, const optics::Camera& truth, double from, double to) {
  std::vector<double> e;
  for (double d = from; d <= to + 1e-9; d += 0.05) {
    const std::optional<double> r = vision::ModelRadius(truth, 0.60, 0.0, d);
    if (!r) {
      ADD_FAILURE() << "the truth does not image the floor at " << d << " m";
      return {1e9, 1e9};
    }
    const std::optional<double> got = table.Distance(*r);
    if (!got) {
      ADD_FAILURE() << "the table has no range at radius " << *r << " px (" << d << " m); it spans "
                    << table.min_radius() << " to " << table.max_radius() << " px";
      return {1e9, 1e9};
    }
    e.push_back(std::abs(*got - d) / d);
  }
  std::sort(e.begin(), e.end());
  return {e[e.size() / 2], e.back()};
}

TEST(Sun2004Calibration, FittedTablesReproduceAnIdealCamera) {
  const Fitted f = Fit("");
  const vision::Sun2004Calibration& c = f.calibration;
  const optics::Camera& truth = f.scenario.robots[0].cameras[0].camera->camera;
  const vision::ImageCircle ring = vision::CylindricalProjection::RingOf(truth);
  // The image circle from the images: within 0.5 px of the truth's.
  EXPECT_NEAR(c.circle.cx, ring.cx, 0.5);
  EXPECT_NEAR(c.circle.cy, ring.cy, 0.5);
  EXPECT_NEAR(c.circle.outer_radius, ring.outer_radius, 0.5);
  EXPECT_EQ(c.floor_nodes.size(), 9u);
  EXPECT_EQ(c.floor_checks.size(), 7u);
  for (const vision::RangeSample& n : c.floor_nodes) {
    std::printf("  node %.2f m: radius %.2f px, the truth's floor contact %.2f px\n", n.distance_m, n.radius_px,
                vision::ModelRadius(truth, 0.60, 0.0, n.distance_m).value_or(-1.0));
  }
  const RelativeErrors paper = Errors(*c.paper_floor, truth, 1.5, 4.5);
  const RelativeErrors refined = Errors(*c.refined_floor, truth, 1.25, 5.0);
  const RelativeErrors refined_far = Errors(*c.refined_floor, truth, 1.25, 8.0);
  std::printf("ideal camera: circle (%.2f, %.2f) r %.2f inner %.2f (truth (%.2f, %.2f) r %.2f inner %.2f)\n",
              c.circle.cx, c.circle.cy, c.circle.outer_radius, c.circle.inner_radius, ring.cx, ring.cy,
              ring.outer_radius, ring.inner_radius);
  std::printf("  floor tables against the truth: Lagrange median %.1f %%, worst %.1f %% over 1.5-4.5 m; "
              "refined (scale %.4f) worst %.1f %% over 1.25-5 m, %.1f %% over 1.25-8 m\n",
              100 * paper.median, 100 * paper.worst, c.refined_scale, 100 * refined.worst, 100 * refined_far.worst);
  std::printf("  floor residual at the 7 held-out distances: Lagrange %.3f / %.3f m, refined %.3f / %.3f m\n",
              c.paper_residual.mean_m, c.paper_residual.max_m, c.refined_residual.mean_m, c.refined_residual.max_m);
  // The paper's polynomial through nine nodes is right at most radii and swings between some
  // of them (Runge: a node's 0.3 px of quantisation is metres far out), so its median is held
  // to 3 %; the model's curve at the fitted scale to 2 % everywhere, beyond the nodes too.
  EXPECT_LT(paper.median, 0.03);
  EXPECT_LT(refined.worst, 0.02);
  EXPECT_LT(refined_far.worst, 0.03);
  EXPECT_NEAR(c.refined_scale, 1.0, 0.01);
  EXPECT_EQ(c.paper_residual.checks, 7);
  EXPECT_LT(c.refined_residual.mean_m, 0.05);
}

TEST(Sun2004Calibration, FittedTablesFollowADecalibratedTruthCamera) {
  // The physical camera's centre 2.5 px off and its focal length 4 % long: the software's file
  // (the believed model) knows neither.
  const Fitted f = Fit("\n        truth: {centre_px: [2.0, -1.5], focal_scale: 1.04}");
  const vision::Sun2004Calibration& c = f.calibration;
  const runner::CameraMount& m = f.scenario.robots[0].cameras[0];
  const optics::Camera& truth = m.camera->camera;
  const vision::ImageCircle ring = vision::CylindricalProjection::RingOf(truth);
  const vision::ImageCircle believed_ring = vision::CylindricalProjection::RingOf(*m.calibration);
  EXPECT_NEAR(c.circle.cx, ring.cx, 0.5);
  EXPECT_NEAR(c.circle.cy, ring.cy, 0.5);
  EXPECT_GT(std::hypot(believed_ring.cx - ring.cx, believed_ring.cy - ring.cy), 2.4);
  const vision::RangeCurve believed = vision::RangeCurve::CameraModelAt(*m.calibration, 0.60, 0.0);
  const RelativeErrors belief_error = Errors(believed, truth, 1.5, 4.5);
  const RelativeErrors paper = Errors(*c.paper_floor, truth, 1.5, 4.5);
  const RelativeErrors refined = Errors(*c.refined_floor, truth, 1.5, 4.5);
  std::printf("decalibrated camera: circle (%.2f, %.2f) (truth (%.2f, %.2f), believed (%.2f, %.2f))\n", c.circle.cx,
              c.circle.cy, ring.cx, ring.cy, believed_ring.cx, believed_ring.cy);
  std::printf("  floor against the truth over 1.5-4.5 m (median / worst): believed model %.1f / %.1f %%, "
              "Lagrange %.1f / %.1f %%, refined (scale %.4f) %.1f / %.1f %%\n",
              100 * belief_error.median, 100 * belief_error.worst, 100 * paper.median, 100 * paper.worst,
              c.refined_scale, 100 * refined.median, 100 * refined.worst);
  EXPECT_GT(belief_error.median, 0.08);  // the believed model does not follow the truth
  EXPECT_LT(paper.median, 0.03);         // the tables fitted on the truth's frames do
  EXPECT_LT(refined.worst, 0.02);
  EXPECT_NEAR(c.refined_scale, 1.04, 0.01);
}

TEST(Sun2004Calibration, TheStageReportsItsResidualAndBadInputIsAnError) {
  const runner::Registry registry = FullRegistry();
  const std::string perception = "{type: sun2004, colours: " + Source("colours/sun2004_conical.yaml") + "}";
  const runner::Scenario s = runner::LoadScenarioFile(
      omnisim::testing::WriteTempFile("sun_calibration_stage.yaml", Scenario("", perception, 0.25)), registry);
  const runner::RunResult r = runner::RunScenario(s);
  EXPECT_EQ(r.metrics.at("sun2004.calibration.frames"), 16 * 6);
  EXPECT_EQ(r.metrics.at("sun2004.calibration.nodes"), 9);
  EXPECT_EQ(r.metrics.at("sun2004.calibration.paper.checks"), 7);
  EXPECT_GT(r.metrics.at("sun2004.calibration.paper.residual_m.mean"), 0.0);
  EXPECT_LT(r.metrics.at("sun2004.calibration.refined.residual_m.mean"), 0.05);
  EXPECT_LT(r.metrics.at("sun2004.calibration.refined.residual_m.mean"),
            r.metrics.at("sun2004.calibration.paper.residual_m.mean"));
  // The calibration frames' noise comes from the scenario seed: the same run, the same fit.
  const runner::RunResult again = runner::RunScenario(s);
  for (const auto& [name, value] : r.metrics) {
    if (name.rfind("sun2004.calibration.", 0) == 0) {
      EXPECT_EQ(again.metrics.at(name), value) << name;
    }
  }
  // Bad input: distances that do not increase; a check distance that repeats a node.
  const auto load = [&](const std::string& from, const std::string& to) {
    std::string text = Scenario("", perception);
    text.replace(text.find(from), from.size(), to);
    runner::LoadScenarioFile(omnisim::testing::WriteTempFile("sun_calibration_bad.yaml", text), registry);
  };
  const auto expect_error = [&](const std::string& from, const std::string& to, const std::string& message) {
    try {
      load(from, to);
      ADD_FAILURE() << "no error for " << to;
    } catch (const config::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0);
    }
  };
  expect_error("[1.25, 1.5, 2.0,", "[1.25, 1.0, 2.0,", "distances_m: the distances must increase");
  expect_error("[1.75, 2.25,", "[1.5, 2.25,", "check_m: must not repeat a distance of distances_m");
}

}  // namespace
}  // namespace omnisim::pipelines
