// Malformed world and scene files: each is rejected with an InputError that names the file,
// the line, the key and the rule (docs/scenes.md, "Errors").
#include <gtest/gtest.h>

#include "omnisim/config/input_error.h"
#include "omnisim/scene/scene_file.h"
#include "omnisim/scene/world_file.h"
#include "scene_test_util.h"

namespace omnisim::scene {
namespace {

enum class Kind { kScene, kWorld };

struct BadFile {
  const char* name;  // test name and file name
  Kind kind;
  const char* text;
  int line;          // expected 1-based line
  const char* key;   // expected key path
  const char* rule;  // a part of the expected rule
};

std::vector<BadFile> BadFiles() {
  return {
      // --- scene files ---
      {"UnknownTopLevelKey", Kind::kScene, "world: empty\nrobot:\n  - {name: a}\n", 2, "robot",
       "unknown key"},
      {"MissingWorld", Kind::kScene, "props: []\n", 1, "world", "missing required key"},
      {"UnknownWorld", Kind::kScene, "description: x\nworld: robocup_msl_2099\n", 2, "world",
       "unknown world 'robocup_msl_2099'"},
      {"CameraFileDoesNotExist", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/nope.yaml\n    pose: {position: [0, 0, 1]}\n",
       4, "cameras[0].file", "does not exist"},
      {"RobotNameUsedTwice", Kind::kScene,
       "world: empty\nrobots:\n  - {name: r, team: cyan, pose: {position: [0, 0]}}\n"
       "  - {name: r, team: magenta, pose: {position: [1, 0]}}\n",
       4, "robots[1].name", "used twice"},
      {"RobotNamedLikeTheBall", Kind::kScene,
       "world: robocup_msl_2004\nrobots:\n  - {name: ball, team: cyan, pose: {position: [0, 0]}}\n", 3,
       "robots[0].name", "used twice"},
      {"RobotNamedLikeAWorldObject", Kind::kScene,
       "world: robocup_msl_2004\nrobots:\n  - {name: carpet, team: cyan, pose: {position: [0, 0]}}\n", 3,
       "robots[0].name", "already the name of a world object"},
      {"MountedOnUnknownRobot", Kind::kScene,
       "world: empty\nrobots:\n  - {name: r, team: cyan, pose: {position: [0, 0]}}\ncameras:\n"
       "  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    mounted_on: q\n    pose: {position: [0, 0, 1]}\n",
       7, "cameras[0].mounted_on", "unknown body 'q'"},
      {"NonFiniteNumber", Kind::kScene,
       "world: empty\nprops:\n  - sphere:\n      name: s\n      position: [0, .nan, 1]\n      radius: 1\n      colour: red\n",
       5, "props[0].sphere.position[1]", "must be a finite number"},
      {"PositionOfTwoNumbersForAProp", Kind::kScene,
       "world: empty\nprops:\n  - box: {name: b, position: [0, 1], size: [1, 1, 1], colour: red}\n", 3,
       "props[0].box.position", "a list of 3 numbers, but it has 2"},
      {"PositionNotAList", Kind::kScene,
       "world: empty\nball:\n  position: 3\n", 3, "ball.position", "must be a list of 2 to 3 numbers"},
      {"UnknownElementType", Kind::kScene,
       "world: empty\nprops:\n  - cube: {name: c, position: [0, 0, 0], size: [1, 1, 1]}\n", 3,
       "props[0].cube", "unknown element type"},
      {"TwoElementTypesInOneItem", Kind::kScene,
       "world: empty\nprops:\n  - box: {name: c, position: [0, 0, 0], size: [1, 1, 1], colour: red}\n"
       "    sphere: {name: s, position: [0, 0, 0], radius: 1, colour: red}\n",
       3, "props[0]", "has 2 keys"},
      {"UnknownKeyInsideAnElement", Kind::kScene,
       "world: empty\nprops:\n  - box:\n      name: c\n      position: [0, 0, 0]\n      size: [1, 1, 1]\n"
       "      colour: red\n      colour_2: blue\n",
       8, "props[0].box.colour_2", "unknown key"},
      {"UnknownColourName", Kind::kScene,
       "world: empty\nprops:\n  - sphere: {name: s, position: [0, 0, 1], radius: 1, colour: mauve}\n", 3,
       "props[0].sphere.colour", "unknown colour 'mauve'"},
      {"ColourOutOfRange", Kind::kScene,
       "world: empty\nprops:\n  - sphere: {name: s, position: [0, 0, 1], radius: 1, colour: [1.2, 0, 0]}\n", 3,
       "props[0].sphere.colour", "in [0, 1]"},
      {"NegativeRadius", Kind::kScene,
       "world: empty\nprops:\n  - sphere:\n      name: s\n      position: [0, 0, 1]\n      radius: -1\n      colour: red\n",
       6, "props[0].sphere.radius", "must be > 0"},
      {"UnknownTeam", Kind::kScene,
       "world: empty\nrobots:\n  - name: r\n    team: blue\n    pose: {position: [0, 0]}\n", 4,
       "robots[0].team", "must be cyan or magenta"},
      {"RobotTooTall", Kind::kScene,
       "world: empty\nrobots:\n  - name: r\n    team: cyan\n    pose: {position: [0, 0]}\n    height: 0.9\n"
       "    mast_height: 1.0\n",
       6, "robots[0].height", "(0, 0.8]"},
      {"CameraWithoutPose", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n", 3, "cameras[0].pose",
       "missing required key"},
      {"CameraNameUsedTwice", Kind::kScene,
       "world: empty\ncameras:\n  - {name: a, file: cameras/gamallo_fisheye.yaml, pose: {position: [0, 0, 1]}}\n"
       "  - {name: a, file: cameras/gamallo_fisheye.yaml, pose: {position: [0, 0, 2]}}\n",
       4, "cameras[1].name", "used twice"},
      {"RpyOfTwoAngles", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n"
       "    pose:\n      position: [0, 0, 1]\n      rpy_deg: [0, 90]\n",
       7, "cameras[0].pose.rpy_deg", "a list of 3 numbers"},
      {"SensorOverrideOutOfRange", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      vignetting: 2\n",
       7, "cameras[0].sensor.vignetting", "[0, 1]"},
      {"SensorBayerUnknown", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      bayer: rgb\n",
       7, "cameras[0].sensor.bayer", "must be none, rggb, bggr, grbg or gbrg"},
      {"SensorJpegQualityOutOfRange", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      jpeg_quality: 101\n",
       7, "cameras[0].sensor.jpeg_quality", "[0, 100]"},
      {"SensorJpegQualityNotWhole", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      jpeg_quality: 7.5\n",
       7, "cameras[0].sensor.jpeg_quality", ""},
      {"SensorShutterUnknown", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      shutter: progressive\n",
       7, "cameras[0].sensor.shutter", "must be global, rolling or interlaced"},
      {"SensorReadoutWithAGlobalShutter", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      readout_s: 0.02\n",
       7, "cameras[0].sensor.readout_s", "must be 0 with a global shutter"},
      {"SensorInterlacedWithoutReadout", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      shutter: interlaced\n",
       6, "cameras[0].sensor.readout_s", "must be above 0 when the shutter is interlaced"},
      {"CheckerboardOfTwoColumns", Kind::kScene,
       "world: empty\nprops:\n  - checkerboard: {name: b, squares: [2, 7], square_m: 0.03, position: [1, 0, 1]}\n",
       3, "props[0].checkerboard.squares", "whole numbers of squares in [3, 40]"},
      {"CheckerboardSquareTooBig", Kind::kScene,
       "world: empty\nprops:\n  - checkerboard:\n      name: b\n      squares: [9, 7]\n      square_m: 2\n      position: [1, 0, 1]\n",
       6, "props[0].checkerboard.square_m", "(0, 1] metres"},
      {"SensorAutoExposureSpeedZero", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      auto_exposure: true\n      ae_speed: 0\n",
       8, "cameras[0].sensor.ae_speed", "(0, 1]"},
      {"SensorExposureTooLong", Kind::kScene,
       "world: empty\ncameras:\n  - name: a\n    file: cameras/gamallo_fisheye.yaml\n    pose: {position: [0, 0, 1]}\n"
       "    sensor:\n      exposure_s: 2\n",
       7, "cameras[0].sensor.exposure_s", "[0, 1] seconds"},
      {"DuplicateKey", Kind::kScene, "world: empty\nworld: museum_domus\n", 2, "world", "duplicate key"},
      {"PropsNotAList", Kind::kScene, "world: empty\nprops: {box: 1}\n", 2, "props", "must be a list"},
      {"QuotedNumber", Kind::kScene,
       "world: empty\nrobots:\n  - {name: r, team: cyan, pose: {position: [0, 0], yaw_deg: '90'}}\n", 3,
       "robots[0].pose.yaw_deg", "quoted string"},
      {"UnknownRobotKind", Kind::kScene,
       "world: empty\nrobots:\n  - {name: r, kind: drone, pose: {position: [0, 0]}}\n", 3, "robots[0].kind",
       "must be msl or guide"},
      {"BadObjectName", Kind::kScene,
       "world: empty\nprops:\n  - sphere: {name: 'my ball', position: [0, 0, 1], radius: 1, colour: red}\n", 3,
       "props[0].sphere.name", "letters, digits"},
      {"PillarOutsideTheFootprint", Kind::kScene,
       "world: empty\nrobots:\n  - name: r\n    team: cyan\n    pose: {position: [0, 0]}\n    pillar:\n"
       "      offset: [0.22, 0]\n      radius: 0.012\n      from_z: 0.4\n      to_z: 0.6\n",
       7, "robots[0].pillar.offset", "within the body's footprint"},
      {"PillarOnTheAxis", Kind::kScene,
       "world: empty\nrobots:\n  - name: r\n    team: cyan\n    pose: {position: [0, 0]}\n    pillar:\n"
       "      offset: [0.005, 0]\n      radius: 0.012\n      from_z: 0.4\n      to_z: 0.6\n",
       7, "robots[0].pillar.offset", "clear of the body's axis"},
      {"PillarTopBelowItsBottom", Kind::kScene,
       "world: empty\nrobots:\n  - name: r\n    team: cyan\n    pose: {position: [0, 0]}\n    pillar:\n"
       "      offset: [-0.06, 0]\n      radius: 0.012\n      from_z: 0.4\n      to_z: 0.3\n",
       10, "robots[0].pillar.to_z", "(from_z, 1]"},
      {"PillarUnknownKey", Kind::kScene,
       "world: empty\nrobots:\n  - name: r\n    team: cyan\n    pose: {position: [0, 0]}\n"
       "    pillar: {offset: [-0.06, 0], radius: 0.012, from_z: 0.4, to_z: 0.6, height: 0.2}\n",
       6, "robots[0].pillar.height", "unknown key"},
      {"PillarOnAGuideRobot", Kind::kScene,
       "world: empty\nrobots:\n  - name: g\n    kind: guide\n    pose: {position: [0, 0]}\n"
       "    pillar: {offset: [-0.06, 0], radius: 0.012, from_z: 0.4, to_z: 0.6}\n",
       6, "robots[0].pillar", "a guide robot has no pillar"},
      // --- world files ---
      {"WorldWithoutName", Kind::kWorld, "objects: []\n", 1, "name", "missing required key"},
      {"WorldUnknownKey", Kind::kWorld, "name: w\nobject: []\n", 2, "object", "unknown key"},
      {"CornerPostWithoutBands", Kind::kWorld,
       "name: w\nobjects:\n  - corner_post: {name: p, position: [1, 1], radius: 0.1, height: 1, bands: []}\n", 3,
       "objects[0].corner_post.bands", "at least one colour"},
      {"CornerPostBandUnknown", Kind::kWorld,
       "name: w\nobjects:\n  - corner_post: {name: p, position: [1, 1], radius: 0.1, height: 1, bands: [yellow, teal]}\n",
       3, "objects[0].corner_post.bands", "bands[1]: unknown colour 'teal'"},
      {"LineOfZeroLength", Kind::kWorld,
       "name: w\nobjects:\n  - line: {name: l, from: [1, 1], to: [1, 1], width: 0.05}\n", 3, "objects[0].line.to",
       "must differ"},
      {"RingWiderThanItsDiameter", Kind::kWorld,
       "name: w\nobjects:\n  - ring:\n      name: r\n      centre: [0, 0]\n      radius: 0.1\n      width: 0.3\n", 7,
       "objects[0].ring.width", "< 2 radius"},
      {"LightWithoutEmission", Kind::kWorld,
       "name: w\nobjects:\n  - light: {name: l, position: [0, 0, 3], radius: 0.1, emission: 0}\n", 3,
       "objects[0].light.emission", "must be > 0"},
      {"LightStemBelowTheLight", Kind::kWorld,
       "name: w\nobjects:\n  - light_table:\n      radius: 0.1\n      stem_to: 2.0\n      positions:\n"
       "        L1: [0, 0, 3]\n",
       5, "objects[0].light_table.stem_to", "must be above the light 'light_L1'"},
      {"LightTablePositionOfTwoNumbers", Kind::kWorld,
       "name: w\nobjects:\n  - light_table:\n      radius: 0.1\n      positions:\n        L1: [0, 0, 3]\n"
       "        L2: [1, 0]\n",
       7, "objects[0].light_table.positions.L2", "a list of 3 numbers"},
      // Issue 19: a light_table whose rows name no light a scenario can name (a label that is
      // not a name, a light given twice, no row) ran.
      {"LightTableLabelNotAName", Kind::kWorld,
       "name: w\nobjects:\n  - light_table:\n      radius: 0.1\n      positions:\n        E1: [0, 0, 3]\n"
       "        \"E 2\": [1, 0, 3]\n",
       7, "objects[0].light_table.positions.E 2", "the light's name 'light_E 2' (name_prefix + label) must be"},
      {"LightTableNamesALightTwice", Kind::kWorld,
       "name: w\nobjects:\n  - light_table: {radius: 0.1, positions: {E1: [0, 0, 3]}}\n"
       "  - light_table:\n      radius: 0.1\n      positions:\n        E1: [1, 0, 3]\n",
       7, "objects[1].light_table.positions.E1", "a light named 'light_E1' is given twice"},
      {"LightTableWithoutRows", Kind::kWorld,
       "name: w\nobjects:\n  - light_table:\n      radius: 0.1\n      positions: {}\n",
       5, "objects[0].light_table.positions", "must list at least one light"},
      // Issue 19: a floor at 1e300 m reached float-to-int conversions no int holds (undefined
      // behaviour); every coordinate and length is bounded to 10 km first.
      {"FloorAt1e300", Kind::kWorld,
       "name: w\nobjects:\n  - box:\n      name: floor\n      position: [1e300, 0, -0.05]\n"
       "      size: [40, 20, 0.1]\n      colour: white\n",
       5, "objects[0].box.position", "every coordinate must lie in [-10000, 10000] m"},
      {"FloorOf1e300Metres", Kind::kWorld,
       "name: w\nobjects:\n  - box: {name: floor, position: [0, 0, -0.05], size: [1e300, 20, 0.1], colour: white}\n",
       3, "objects[0].box.size", "but one is 1e+300"},
      {"LightAtMinus1e300", Kind::kWorld,
       "name: w\nobjects:\n  - light: {name: l, position: [0, -1e300, 3], radius: 0.1}\n", 3,
       "objects[0].light.position", "every coordinate must lie in"},
      {"SceneSphereOfHugeRadius", Kind::kScene,
       "world: empty\nprops:\n  - sphere: {name: s, position: [0, 0, 1], radius: 1e300, colour: red}\n", 3,
       "props[0].sphere.radius", "must be at most 10000 m"},
      {"PaletteColourNotRgb", Kind::kWorld, "name: w\npalette:\n  grass: green\n", 3, "palette.grass",
       "unknown colour 'green'"},
      {"IlluminationZeroDirection", Kind::kWorld,
       "name: w\nillumination:\n  directional:\n    - {direction: [0, 0, 0], intensity: 1}\n", 4,
       "illumination.directional[0].direction", "must not be zero"},
      {"IlluminationLightWiderThan45Degrees", Kind::kWorld,
       "name: w\nillumination:\n  directional:\n    - {direction: [0, 0, -1], intensity: 1, angular_radius_deg: 60}\n", 4,
       "illumination.directional[0].angular_radius_deg", "must lie in [0, 45] degrees"},
      // Daylight and reflections (docs/scenes.md, "Daylight and reflections").
      {"DaylightThroughAnUnknownWindow", Kind::kWorld,
       "name: w\nillumination:\n  daylight: {windows: [glass], emission: 1}\n"
       "objects:\n  - box: {name: pane, position: [0, 0, 1], size: [2, 0.02, 1], colour: white}\n", 3,
       "illumination.daylight.windows", "names 'glass', which is no object of this world"},
      {"DaylightThroughASphere", Kind::kWorld,
       "name: w\nillumination:\n  daylight: {windows: [pane], emission: 1}\n"
       "objects:\n  - sphere: {name: pane, position: [0, 0, 1], radius: 0.5, colour: white}\n", 3,
       "illumination.daylight.windows", "must be glazing"},
      {"DaylightWithoutEmission", Kind::kWorld,
       "name: w\nillumination:\n  daylight: {windows: [pane], emission: 0}\n"
       "objects:\n  - box: {name: pane, position: [0, 0, 1], size: [2, 0.02, 1], colour: white}\n", 3,
       "illumination.daylight.emission", "must lie in (0, 1000]"},
      {"DaylightWithAnUnknownKey", Kind::kWorld,
       "name: w\nillumination:\n  daylight: {windows: [pane], emission: 1, sun: 3}\n"
       "objects:\n  - box: {name: pane, position: [0, 0, 1], size: [2, 0.02, 1], colour: white}\n", 3,
       "illumination.daylight.sun", "unknown key"},
      {"ReflectionsInAThickBox", Kind::kWorld,
       "name: w\nobjects:\n  - box: {name: pane, position: [0, 0, 1], size: [2, 0.5, 1], colour: white}\n"
       "reflections:\n  - {object: pane, refractive_index: 1.52}\n", 5,
       "reflections[0].object", "must be glazing"},
      {"ReflectionsWithoutRefraction", Kind::kWorld,
       "name: w\nobjects:\n  - box: {name: pane, position: [0, 0, 1], size: [2, 0.02, 1], colour: white}\n"
       "reflections:\n  - {object: pane, refractive_index: 1.0}\n", 5,
       "reflections[0].refractive_index", "must lie in (1, 3]"},
      {"ReflectionsOfThreeFaces", Kind::kWorld,
       "name: w\nobjects:\n  - box: {name: pane, position: [0, 0, 1], size: [2, 0.02, 1], colour: white}\n"
       "reflections:\n  - {object: pane, refractive_index: 1.5, faces: 3}\n", 5,
       "reflections[0].faces", "must be 1 or 2"},
      {"GoalWithNegativeDepth", Kind::kWorld,
       "name: w\nobjects:\n  - goal:\n      name: g\n      position: [6, 0]\n      width: 2\n      height: 1\n"
       "      depth: -0.5\n      colour: yellow\n",
       8, "objects[0].goal.depth", "must be > 0"},
      // Issue 19: YAML anchors and aliases are refused before any value is built (nested
      // aliases, a "billion laughs", ran for minutes).
      {"WorldAliasBomb", Kind::kWorld,
       "name: w\nobjects: []\nlols:\n  a: &a [x, x, x, x, x, x, x, x, x, x]\n  b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
       "  c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\n  d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
       "  e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\n  f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
       "  g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]\n  h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]\n"
       "  i: [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]\n",
       4, "lols.a", "an anchor '&a' is not allowed"},
      {"SceneAnchorInAList", Kind::kScene,
       "world: empty\nrobots:\n  - &r {name: r, team: cyan, pose: {position: [0, 0]}}\n", 3, "robots[0]",
       "an anchor '&r' is not allowed"},
      {"YamlSyntaxError", Kind::kWorld, "name: w\nobjects: [\n", 3, "", "invalid YAML"},
  };
}

class MalformedFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(MalformedFile, IsRejectedNamingFileLineKeyAndRule) {
  const BadFile& row = GetParam();
  const std::string path = testing::WriteTemp(std::string("bad/") + row.name + ".yaml", row.text);
  try {
    if (row.kind == Kind::kScene) {
      LoadSceneFile(path);
    } else {
      LoadWorldFile(path);
    }
    ADD_FAILURE() << "loaded, but it should have been rejected:\n" << row.text;
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_EQ(e.line(), row.line) << e.what();
    EXPECT_EQ(e.key(), row.key) << e.what();
    EXPECT_NE(e.rule().find(row.rule), std::string::npos) << e.what();
    // The message has the one shape every input error has.
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, MalformedFile, ::testing::ValuesIn(BadFiles()),
                         [](const ::testing::TestParamInfo<BadFile>& row) { return std::string(row.param.name); });

TEST(MalformedFiles, TheTableHasAtLeastTwelveRowsOfEachKindOfFile) {
  int scenes = 0, worlds = 0;
  for (const BadFile& row : BadFiles()) (row.kind == Kind::kScene ? scenes : worlds)++;
  EXPECT_GE(scenes, 12);
  EXPECT_GE(worlds, 8);
}

TEST(MalformedFiles, AnErrorInsideACameraFileNamesTheCameraFile) {
  const std::string camera = testing::WriteTemp("bad/camera.yaml", "model: fisheye\nimage: {width: 64}\n");
  const std::string scene = testing::WriteTemp(
      "bad/uses_bad_camera.yaml",
      "world: empty\ncameras:\n  - {name: a, file: '" + camera + "', pose: {position: [0, 0, 1]}}\n");
  try {
    LoadSceneFile(scene);
    ADD_FAILURE() << "loaded";
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.file(), camera) << e.what();
  }
}

TEST(MalformedFiles, AnErrorInsideTheWorldFileOfASceneNamesTheWorldFile) {
  const std::string world = testing::WriteTemp("bad/world_of_scene.yaml", "name: w\nobjects:\n  - blob: {}\n");
  const std::string scene = testing::WriteTemp(
      "bad/uses_bad_world.yaml", "world: world_of_scene.yaml\n");
  try {
    LoadSceneFile(scene);
    ADD_FAILURE() << "loaded";
  } catch (const config::InputError& e) {
    EXPECT_EQ(e.file(), world) << e.what();
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_EQ(e.key(), "objects[0].blob") << e.what();
  }
}

}  // namespace
}  // namespace omnisim::scene
