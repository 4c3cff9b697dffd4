// `survey:` (scenario.h Survey): the stages are given a surveyed copy of the world's landmarks,
// walls and obstacles, with seeded errors, while the renderer and the physics keep the world
// (issue 14).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omnisim/runner/outputs.h"
#include "omnisim/runner/registry.h"
#include "omnisim/runner/scenario.h"
#include "runner_test_util.h"

namespace omnisim::runner {
namespace {

std::string Museum(const std::string& survey, int seed = 3) {
  return "world: museum_domus\nduration: 0.1\nseed: " + std::to_string(seed) + "\n" + survey + R"(
robots:
  - name: guide
    kind: guide
    start: {position: [0, 0], yaw_deg: 0}
    controller: {type: scripted, commands: [{t: 0}]}
)";
}

TEST(Survey, WithoutErrorsTheStagesGetTheWorld) {
  const Scenario plain = testing::LoadText(Museum(""), "survey_plain");
  const Scenario zero = testing::LoadText(Museum("survey: {sigma_m: 0}\n"), "survey_zero");
  ASSERT_FALSE(plain.world.landmarks.lights.empty());
  EXPECT_FALSE(plain.survey);
  for (const Scenario* s : {&plain, &zero}) {
    ASSERT_EQ(s->software_world.landmarks.lights.size(), s->world.landmarks.lights.size());
    for (std::size_t i = 0; i < s->world.landmarks.lights.size(); ++i) {
      EXPECT_EQ(s->software_world.landmarks.lights[i].position, s->world.landmarks.lights[i].position) << i;
    }
  }
}

TEST(Survey, MovesEveryLandmarkByItsSeededErrorAndKeepsTheWorld) {
  const std::string keys = "survey: {sigma_m: 0.05, height_sigma_m: 0.02, scale: 1.001}\n";
  const Scenario a = testing::LoadText(Museum(keys), "survey_a");
  const Scenario b = testing::LoadText(Museum(keys), "survey_b");
  const Scenario c = testing::LoadText(Museum(keys, 4), "survey_c");
  const Scenario plain = testing::LoadText(Museum(""), "survey_none");
  const auto& truth = a.world.landmarks.lights;
  const auto& map = a.software_world.landmarks.lights;
  ASSERT_EQ(map.size(), truth.size());
  ASSERT_GE(truth.size(), 20u);
  double sum_sq = 0.0, sum_sq_z = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    // The world the renderer draws is untouched.
    EXPECT_EQ(truth[i].position, plain.world.landmarks.lights[i].position) << i;
    const Eigen::Vector2d d = map[i].position.head<2>() - 1.001 * truth[i].position.head<2>();
    sum_sq += d.squaredNorm() / 2.0;
    sum_sq_z += std::pow(map[i].position.z() - truth[i].position.z(), 2);
    EXPECT_EQ(map[i].position, b.software_world.landmarks.lights[i].position) << "the seed gives the draws";
    EXPECT_NE(map[i].position, c.software_world.landmarks.lights[i].position) << "another seed, other draws";
  }
  // The spread is the survey's (n >= 20 lights: within a factor of 2 of sigma).
  const double sigma = std::sqrt(sum_sq / static_cast<double>(truth.size()));
  const double sigma_z = std::sqrt(sum_sq_z / static_cast<double>(truth.size()));
  EXPECT_GT(sigma, 0.025);
  EXPECT_LT(sigma, 0.1);
  EXPECT_GT(sigma_z, 0.01);
  EXPECT_LT(sigma_z, 0.04);
  // survey.csv: one row per landmark, the truth and the survey.
  const std::string csv = SurveyCsv(a);
  EXPECT_EQ(csv.rfind("kind,name,true_x,true_y,true_z,survey_x,survey_y,survey_z\n", 0), 0u);
  EXPECT_NE(csv.find("light," + truth[0].name + ","), std::string::npos);
}

TEST(Survey, TheStagesFactoriesAreGivenTheSurvey) {
  // A perception whose factory records the first light of the world it is given.
  auto seen = std::make_shared<Eigen::Vector3d>(Eigen::Vector3d::Zero());
  Registry registry = Registry::WithBuiltins();
  registry.AddPerception("map_probe", {"test only",
                                       [seen](config::MapReader&, const StageSetup& setup) -> Maker<Perception> {
                                         *seen = setup.world->landmarks.lights.at(0).position;
                                         return nullptr;
                                       },
                                       {}});
  std::string text = Museum("survey: {sigma_m: 0.05}\n");
  text.replace(text.find("    controller:"), 0, "    perception: {type: map_probe}\n");
  const Scenario s = testing::LoadText(text, "survey_probe", registry);
  EXPECT_EQ(*seen, s.software_world.landmarks.lights.at(0).position);
  EXPECT_NE(*seen, s.world.landmarks.lights.at(0).position);
}

TEST(Survey, BadInputNamesTheKeyAndTheRule) {
  const std::vector<testing::BadCase> cases = {
      {"sigma", Museum("survey: {sigma_m: -1}\n"), "survey.sigma_m", "must lie in [0, 10]"},
      {"scale", Museum("survey: {scale: 1.5}\n"), "survey.scale", "must lie in (0.9, 1.1)"},
      {"scale_sigma", Museum("survey: {scale: {sigma: -0.1}}\n"), "survey.scale.sigma", "must be >= 0"},
      {"unknown", Museum("survey: {sigma: 0.1}\n"), "survey.sigma", "unknown key"},
  };
  testing::ExpectLoadErrors("bad_survey", cases);
}


// The walls and obstacles are surveyed too: every colliding primitive's centre moves by its
// seeded error and its footprint scales with the map; the rendered world keeps its own.
TEST(Survey, WallsAndObstaclesAreSurveyed) {
  const Scenario a = testing::LoadText(Museum("survey: {sigma_m: 0.05, scale: 1.002}\n"), "survey_walls");
  const Scenario plain = testing::LoadText(Museum(""), "survey_walls_none");
  ASSERT_EQ(a.software_world.primitives.size(), a.world.primitives.size());
  int moved = 0, colliding = 0;
  for (std::size_t i = 0; i < a.world.primitives.size(); ++i) {
    const scene::Primitive& t = a.world.primitives[i];
    const scene::Primitive& m = a.software_world.primitives[i];
    EXPECT_EQ(t.world_T_body.translation(), plain.world.primitives[i].world_T_body.translation()) << i;
    if (!t.collides) {
      EXPECT_EQ(m.world_T_body.translation(), t.world_T_body.translation()) << t.name;
      continue;
    }
    ++colliding;
    const Eigen::Vector2d d = m.world_T_body.translation().head<2>() - 1.002 * t.world_T_body.translation().head<2>();
    moved += d.norm() > 1e-9;
    EXPECT_LT(d.norm(), 0.4) << t.name;  // 8 sigma
    EXPECT_DOUBLE_EQ(m.world_T_body.translation().z(), t.world_T_body.translation().z()) << t.name;
    EXPECT_DOUBLE_EQ(m.size.x(), 1.002 * t.size.x()) << t.name;
  }
  ASSERT_GE(colliding, 5);
  EXPECT_EQ(moved, colliding);
  // (Gamallo's free space built from it: GamalloPipeline.TheFreeSpaceIsBuiltFromTheSurvey.)
  // survey.csv lists them.
  EXPECT_NE(SurveyCsv(a).find("\nobstacle,"), std::string::npos);
}

}  // namespace
}  // namespace omnisim::runner
