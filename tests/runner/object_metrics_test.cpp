// `object_metrics:` (scenario.h: ObjectMetric): the obstacles an objects estimate finds, matched
// one to one to the truth, with the expected, hidden, missed and false ones counted.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "object_scores.h"
#include "omnisim/runner/run.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

// r1 at the centre spot facing +x; pillar_a 1 m ahead hides box_b (2 m ahead, thinner and
// lower) from it; pillar_c 1.5 m to the left; far_d 2.8 m to the right, beyond the metric's
// 2.5 m range; the occluder opp 1.5 m behind.
const char* kObjectsScenario = R"(
world: robocup_msl_2004
duration: 0.5
seed: 1
robots:
  - name: r1
    team: cyan
    start: {position: [0.0, 0.0], yaw_deg: 0}
    localization: {type: object_probe}
    controller: {type: scripted, commands: [{t: 0}]}
occluders:
  - name: opp
    team: magenta
    start: {position: [-1.5, 0.0], yaw_deg: 0}
props:
  - cylinder: {name: pillar_a, position: [1.0, 0.0, 0.5], radius: 0.1, height: 1.0, colour: grey}
  - cylinder: {name: box_b, position: [2.0, 0.0, 0.25], radius: 0.05, height: 0.5, colour: grey}
  - cylinder: {name: pillar_c, position: [0.0, 1.5, 0.5], radius: 0.1, height: 1.0, colour: grey}
  - cylinder: {name: far_d, position: [0.0, -2.8, 0.5], radius: 0.1, height: 1.0, colour: grey}
object_metrics:
  - {name: probe.objects, estimate: probe.seen, robot: r1, objects: [pillar_a, box_b, pillar_c, far_d, opp],
     range: [0.2, 2.5]}
)";

// Test-only estimator (it knows the props' places from the test, not from the truth): every
// tick, pillar_a 5 cm ahead of and 2 cm beside its centre, box_b (hidden, but found), a false
// object at (-2, 2), and pillar_c 0.1 m off on every other tick.
class ObjectProbe : public Estimator {
 public:
  Estimate Update(const EstimatorInput& input) override {
    Estimate e;
    e.stamp = input.t;
    ScoredEstimate seen{"probe.seen", input.t, std::nullopt, std::nullopt};
    std::vector<ObjectEstimate> objects = {{"pillar", Eigen::Vector3d(1.05, 0.02, 0.5)},
                                           {"box", Eigen::Vector3d(2.0, 0.0, 0.25)},
                                           {"ghost", Eigen::Vector3d(-2.0, 2.0, 0.0)}};
    if (tick_++ % 2 == 0) objects.push_back({"pillar", Eigen::Vector3d(0.0, 1.6, 0.5)});
    seen.world_objects = objects;
    e.scored.push_back(seen);
    return e;
  }

 private:
  int tick_ = 0;
};

Registry ObjectRegistry() {
  Registry registry = Registry::Default();
  registry.AddEstimator("object_probe", {"test only",
                                         [](config::MapReader&, const StageSetup&) -> Maker<Estimator> {
                                           return [](const RobotContext&) { return std::make_unique<ObjectProbe>(); };
                                         },
                                         ScoredMetricNames("probe.seen", ScoredKind::kObjects), false});
  return registry;
}

TEST(ObjectMetrics, MatchedMissedHiddenAndFalseObjectsAreCounted) {
  const Scenario s = testing::LoadText(kObjectsScenario, "objects", ObjectRegistry());
  ASSERT_EQ(s.object_metrics.size(), 1u);
  const RunResult r = RunScenario(s, RunOptions{});
  const std::map<std::string, double>& m = r.metrics;
  const double frames = m.at("probe.objects.frames");
  ASSERT_GT(frames, 10.0);
  const double even = std::ceil(frames / 2.0);
  EXPECT_EQ(m.at("probe.seen.count"), frames);
  EXPECT_EQ(m.at("probe.seen.detections"), 3.0 * frames + even);
  EXPECT_EQ(m.at("probe.objects.estimates"), 3.0 * frames + even);
  // pillar_a every frame, 5.4 cm off; pillar_c on half of them, 10 cm off; opp never.
  EXPECT_EQ(m.at("probe.objects.pillar_a.expected"), frames);
  EXPECT_EQ(m.at("probe.objects.pillar_a.detection_rate"), 1.0);
  EXPECT_NEAR(m.at("probe.objects.pillar_a.position_error_m.mean"), std::hypot(0.05, 0.02), 1e-12);
  EXPECT_EQ(m.at("probe.objects.pillar_c.detected"), even);
  EXPECT_NEAR(m.at("probe.objects.pillar_c.position_error_m.mean"), 0.1, 1e-12);
  EXPECT_EQ(m.at("probe.objects.opp.expected"), frames);
  EXPECT_EQ(m.at("probe.objects.opp.detection_rate"), 0.0);
  EXPECT_EQ(m.count("probe.objects.opp.position_error_m.mean"), 0u);
  // box_b is hidden behind pillar_a: found, so not false, but neither expected nor missed.
  EXPECT_EQ(m.at("probe.objects.box_b.hidden"), frames);
  EXPECT_EQ(m.at("probe.objects.box_b.expected"), 0.0);
  EXPECT_EQ(m.count("probe.objects.box_b.detection_rate"), 0u);
  EXPECT_NEAR(m.at("probe.objects.box_b.position_error_m.mean"), 0.0, 1e-12);
  // far_d is out of range: not expected, not hidden.
  EXPECT_EQ(m.at("probe.objects.far_d.expected"), 0.0);
  EXPECT_EQ(m.at("probe.objects.far_d.hidden"), 0.0);
  // Totals.
  EXPECT_EQ(m.at("probe.objects.expected"), 3.0 * frames);
  EXPECT_EQ(m.at("probe.objects.detected"), frames + even);
  EXPECT_EQ(m.at("probe.objects.missed"), 2.0 * frames - even);
  EXPECT_EQ(m.at("probe.objects.hidden"), frames);
  EXPECT_EQ(m.at("probe.objects.false"), frames);
  EXPECT_EQ(m.at("probe.objects.false_per_frame"), 1.0);
  EXPECT_NEAR(m.at("probe.objects.detection_rate"), (frames + even) / (3.0 * frames), 1e-12);
  EXPECT_NEAR(m.at("probe.objects.position_error_m.max"), 0.1, 1e-12);
  // scored.csv: one row per matched detection, named after its object.
  int pillar_a_rows = 0;
  for (const ScoredRow& row : r.scored) {
    if (row.name == "probe.objects.pillar_a") {
      ++pillar_a_rows;
      EXPECT_DOUBLE_EQ(row.truth_x, 1.0);
      EXPECT_DOUBLE_EQ(row.x, 1.05);
    }
  }
  EXPECT_EQ(pillar_a_rows, static_cast<int>(frames));
  // Every name written is declared (expect: can name them).
  const std::vector<std::string> declared = MetricNames(s);
  for (const auto& [name, value] : m) {
    if (name.rfind("probe.", 0) != 0) continue;
    EXPECT_NE(std::find(declared.begin(), declared.end(), name), declared.end()) << name;
  }
}

TEST(ObjectMetrics, HiddenOnlyBehindANearerObjectAtLeastAsTallCoveringItsBearings) {
  const Eigen::Vector2d eye(0.0, 0.0);
  const TruthObject far{"far", Eigen::Vector2d(2.0, 0.0), 0.05, 0.5};
  const TruthObject wide{"wide", Eigen::Vector2d(1.0, 0.0), 0.1, 1.0};
  const TruthObject low{"low", Eigen::Vector2d(1.0, 0.0), 0.1, 0.3};
  const TruthObject thin{"thin", Eigen::Vector2d(1.0, 0.0), 0.02, 1.0};
  const TruthObject aside{"aside", Eigen::Vector2d(1.0, 0.08), 0.1, 1.0};
  const TruthObject behind{"behind", Eigen::Vector2d(3.0, 0.0), 0.5, 1.0};
  EXPECT_TRUE(HiddenBy(eye, far, {wide}));
  EXPECT_FALSE(HiddenBy(eye, far, {low}));     // lower than the object: seen over it
  EXPECT_FALSE(HiddenBy(eye, far, {thin}));    // covers only part of its bearings
  EXPECT_FALSE(HiddenBy(eye, far, {aside}));   // off to one side: part shows
  EXPECT_FALSE(HiddenBy(eye, far, {behind}));  // farther away
  EXPECT_FALSE(HiddenBy(eye, far, {far}));     // not by itself
  // Inside an object: it hides nothing and is never hidden.
  const TruthObject around{"around", Eigen::Vector2d(0.1, 0.0), 0.5, 2.0};
  EXPECT_FALSE(HiddenBy(eye, far, {around}));
  EXPECT_FALSE(HiddenBy(eye, around, {wide}));
}

TEST(ObjectMetrics, BadEntriesNameTheKeyAndTheRule) {
  const std::string text = kObjectsScenario;
  const auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  testing::ExpectLoadErrors(
      "object_metrics",
      {{"unknown_object", edit("far_d, opp]", "far_d, nobody]"), "object_metrics[0].objects", "is not the ball"},
       {"self", edit("far_d, opp]", "far_d, r1]"), "object_metrics[0].objects", "is not the ball"},
       {"twice", edit("far_d, opp]", "far_d, far_d]"), "object_metrics[0].objects", "named twice"},
       {"estimate", edit("estimate: probe.seen", "estimate: probe.nothing"), "object_metrics[0].estimate",
        "reports no objects estimate"},
       {"range", edit("range: [0.2, 2.5]", "range: [2.5, 0.2]"), "object_metrics[0].range", "0 <= min < max"},
       {"name", edit("name: probe.objects", "name: 'probe objects'"), "object_metrics[0].name", "dotted name"}},
      ObjectRegistry());
}

}  // namespace
}  // namespace omnisim::runner
