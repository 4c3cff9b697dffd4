// Camera files: the shipped ones load, malformed ones are rejected with the file, line, key and
// rule, both by LoadCameraFile and by the omnisim program (exit 2), and the line numbers of a
// block-style file point at the offending line.
#include "omnisim/config/camera_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"

namespace omnisim::config {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Helpers

fs::path TempFolder() {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_config_test";
  fs::create_directories(dir);
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const fs::path path = TempFolder() / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `omnisim project FILE 0 0 1` and collects what it prints on stdout and stderr.
CliRun RunProject(const std::string& camera_file) {
  const auto result = omnisim::testing::RunOmnisim("project '" + camera_file + "' 0 0 1");
  return {result.exit_code, result.out + result.err};
}

// The InputError that loading `path` throws; fails the test when it loads or throws another type.
std::optional<InputError> LoadError(const std::string& path) {
  try {
    LoadCameraFile(path);
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": expected an InputError, got: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << path << ": loaded, but it should have been rejected";
  return std::nullopt;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// "FILE:LINE: KEY: " as InputError formats it (no line when 0, no key when empty).
std::string Prefix(const std::string& file, int line, const std::string& key) {
  std::string prefix = file;
  if (line > 0) prefix += ":" + std::to_string(line);
  prefix += ": ";
  if (!key.empty()) prefix += key + ": ";
  return prefix;
}

// ---------------------------------------------------------------------------------------------
// a. Every shipped camera file loads, and its model is the one its `model:` key names.

TEST(ShippedCameraFiles, EveryFileLoadsAndIsTheModelItNames) {
  const fs::path folder = fs::path(OMNISIM_SOURCE_DIR) / "cameras";
  ASSERT_TRUE(fs::is_directory(folder)) << folder;
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string path = entry.path().string();
    names.insert(entry.path().stem().string());
    SCOPED_TRACE(path);
    const std::optional<std::string> model = PeekTopLevelScalar(path, "model");
    ASSERT_TRUE(model) << "the file names no model";
    try {
      const optics::Camera camera = LoadCameraFile(path);
      EXPECT_EQ(camera.model_name(), *model);
      EXPECT_GT(camera.image().width, 0);
      // Every camera sees something a fifth of the image height right of the image centre.
      const double u = 0.5 * camera.image().width + 0.2 * camera.image().height;
      const double v = 0.5 * camera.image().height;
      EXPECT_TRUE(camera.Unproject({u, v})) << "no ray at (" << u << ", " << v << ")";
    } catch (const InputError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  // The seed papers' cameras (docs/seed_cameras.md) are all there.
  for (const char* name :
       {"default_hyperbolic", "sun2004_conical", "stuttgart_omni", "stuttgart_front",
        "vertical_stereo_upper", "vertical_stereo_lower", "gamallo_fisheye"}) {
    EXPECT_TRUE(names.count(name)) << "cameras/" << name << ".yaml is missing";
  }
}

TEST(ShippedCameraFiles, TheirModelsAreTheSeedPapersModels) {
  const std::map<std::string, std::string> expected = {
      {"default_hyperbolic", "hyperbolic"},    {"sun2004_conical", "conical"},
      {"stuttgart_omni", "hyperbolic"},        {"stuttgart_front", "perspective"},
      {"vertical_stereo_upper", "hyperbolic"}, {"vertical_stereo_lower", "hyperbolic"},
      {"gamallo_fisheye", "fisheye"}};
  for (const auto& [name, model] : expected) {
    const std::string path = std::string(OMNISIM_SOURCE_DIR) + "/cameras/" + name + ".yaml";
    EXPECT_EQ(LoadCameraFile(path).model_name(), model) << path;
  }
}

// What docs/seed_cameras.md says each camera sees; mounting heights are the ones it assumes.
optics::Camera Shipped(const std::string& name) {
  return LoadCameraFile(std::string(OMNISIM_SOURCE_DIR) + "/cameras/" + name + ".yaml");
}

TEST(ShippedCameraFiles, StuttgartOmniSeesTheBallOnTheFloorFromOneToSixMetres) {
  const optics::Camera camera = Shipped("stuttgart_omni");
  for (double d = 1.0; d <= 6.0; d += 0.5) {
    EXPECT_TRUE(camera.Project({d, 0.0, -0.80})) << "floor point at " << d << " m";
    EXPECT_TRUE(camera.Project({0.0, -d, -0.69})) << "ball centre at " << d << " m";
  }
  // The mirror's rim is imaged at the 160 px radius of Sec. III.B.
  EXPECT_TRUE(camera.Unproject({319.5 + 159.5, 239.5}));
  EXPECT_FALSE(camera.Unproject({319.5 + 160.5, 239.5}));
  EXPECT_TRUE(camera.Unproject({319.5, 239.5 - 159.5}));
  EXPECT_FALSE(camera.Unproject({319.5, 239.5 - 160.5}));
}

TEST(ShippedCameraFiles, SunConicalSeesTheFloorAroundTheRobotAndTheGoals) {
  const optics::Camera camera = Shipped("sun2004_conical");
  ASSERT_FALSE(camera.is_central());
  for (double d = 0.8; d <= 6.0; d += 0.2) {  // apex 0.60 m above the floor
    EXPECT_TRUE(camera.Project({d, 0.0, -0.60})) << "floor at " << d << " m";
  }
  for (double d = 3.0; d <= 14.0; d += 0.5) {  // a 1 m goal's top edge
    EXPECT_TRUE(camera.Project({-d, 0.0, 0.40})) << "goal top at " << d << " m";
  }
  // A vertical ray reflects at 90 - 2 tau = -45 degrees.
  const auto ray = camera.Unproject({167.0 + 9.0, 127.0});
  ASSERT_TRUE(ray);
  EXPECT_LT(ray->direction.z(), -0.6);
}

TEST(ShippedCameraFiles, StuttgartFrontSeesTheBallOneToThreeMetresAhead) {
  const optics::Camera camera = Shipped("stuttgart_front");
  for (double d = 1.0; d <= 3.0; d += 0.25) {  // camera 0.50 m up, ball centre 0.11 m up
    EXPECT_TRUE(camera.Project({0.0, 0.39, d})) << d;
  }
}

TEST(ShippedCameraFiles, VerticalStereoCamerasAreIdenticalAndShareTheTableOneField) {
  const optics::Camera upper = Shipped("vertical_stereo_upper");
  const optics::Camera lower = Shipped("vertical_stereo_lower");
  const double baseline = 0.30;  // the comment in both files
  // Cells of the paper's Table 1 that both cameras see (L, Z from the lower viewpoint), the whole
  // 75 mm ball: both tangent rays of its outline in the vertical plane are imaged. The nearest,
  // (0.2, 0), reaches 68.3 degrees below the upper viewpoint, inside its blind centre's -72.9.
  const auto outline_seen = [](const optics::Camera& camera, double l, double z) {
    const double d = std::hypot(l, z), e = std::atan2(z, l), a = std::asin(0.075 / d);
    const double t = std::sqrt(d * d - 0.075 * 0.075);
    return camera.Project({t * std::cos(e + a), 0.0, t * std::sin(e + a)}).has_value() &&
           camera.Project({t * std::cos(e - a), 0.0, t * std::sin(e - a)}).has_value();
  };
  for (const auto& [l, z] : std::vector<std::pair<double, double>>{
           {0.2, 0.0}, {0.4, 0.2}, {0.8, 0.5}, {1.0, 0.6}, {1.8, 0.7}, {1.8, 0.0}}) {
    EXPECT_TRUE(outline_seen(lower, l, z) && outline_seen(upper, l, z - baseline)) << "L = " << l << ", Z = " << z;
  }
  // Nearer than Table 1's first column, the ball meets the upper camera's blind centre.
  EXPECT_FALSE(outline_seen(upper, 0.15, -baseline));
  // Too high and too close for the lower camera's +37.5 degree field limit.
  EXPECT_FALSE(lower.Project({0.2, 0.0, 0.3}));
  for (const optics::Vec3& p : {optics::Vec3(1.0, 0.2, -0.3), optics::Vec3(-0.5, 2.0, 0.4)}) {
    const auto a = upper.Project(p);
    const auto b = lower.Project(p);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(*a, *b);
  }
}

TEST(ShippedCameraFiles, GamalloFisheyeSeesTheWholeHemisphereInsideTheImage) {
  const optics::Camera camera = Shipped("gamallo_fisheye");
  const auto horizon = camera.Project({1.0, 0.0, 0.0});
  ASSERT_TRUE(horizon);
  EXPECT_NEAR(horizon->x() - 319.5, 229.4, 0.1);
  EXPECT_TRUE(camera.Project({1.0, 0.0, -0.04}));   // 92.3 degrees from the axis
  EXPECT_FALSE(camera.Project({1.0, 0.0, -0.05}));  // 92.9 degrees
  // A ceiling light of Table I (3.24 m up) seen from 1.8 m, 10 m away.
  EXPECT_TRUE(camera.Project({10.0, 0.0, 1.44}));
}

TEST(ShippedCameraFiles, DefaultCameraSeesTheFloorPointsOfTheDemo) {
  const optics::Camera camera = Shipped("default_hyperbolic");
  for (double d : {0.5, 1.0, 2.0, 4.0, 8.0}) {  // run.sh: the floor 0.5 m below
    EXPECT_TRUE(camera.Project({d, 0.0, -0.5})) << d;
  }
}

// ---------------------------------------------------------------------------------------------
// b. Malformed camera files.

const char kHyperbolicHead[] =  // lines 1-3; the mirror follows on line 4
    "model: hyperbolic\n"
    "image: {width: 640, height: 480}\n"
    "pinhole: {fx: 400, fy: 400, cx: 319.5, cy: 239.5}\n";
const char kGoodMirror[] = "mirror: {a: 0.028, b: 0.023, rim_radius: 0.030}\n";

const char kConicalHead[] =  // lines 1-3
    "model: conical\n"
    "image: {width: 320, height: 240}\n"
    "pinhole: {fx: 280, fy: 280, cx: 167, cy: 127}\n";

const char kFisheyeHead[] =  // lines 1-2; the lens follows on line 3
    "model: fisheye\n"
    "image: {width: 640, height: 480}\n";

std::string Lens(const std::string& a, const std::string& b, const std::string& c,
                 const std::string& d, const std::string& extra = "") {
  return "lens: {a: " + a + ", b: " + b + ", c: " + c + ", d: " + d +
         ", u0: 319.5, v0: 239.5, beta: 1.0, max_theta_deg: 92.5" + extra + "}\n";
}

std::string Hyperbolic(const std::string& mirror) { return kHyperbolicHead + mirror; }

// The calibration toolboxes' models: image and pinhole on lines 2-3, the model's section on 4.
std::string Toolbox(const std::string& model, const std::string& section) {
  return "model: " + model + "\nimage: {width: 640, height: 480}\n" +
         (model == "scaramuzza" ? std::string("\n") : std::string("pinhole: {fx: 150, fy: 150, cx: 319.5, cy: 239.5}\n")) +
         model + ": {" + section + "}\n";
}

std::string Conical(const std::string& angle, const std::string& base, const std::string& distance,
                    const std::string& extra = "") {
  return std::string(kConicalHead) + "mirror: {half_angle_deg: " + angle +
         ", base_radius: " + base + ", pinhole_distance: " + distance + extra + "}\n";
}

enum class Kind { kFile, kMissing, kFolder };

struct BadFile {
  std::string name;  // also the temp file's name
  std::string text;
  std::string key;                // InputError::key(); "" for the file as a whole
  int line;                       // InputError::line(); -1: not checked
  std::vector<std::string> rule;  // fragments of the message
  Kind kind = Kind::kFile;
};

// gtest prints a row by its name.
void PrintTo(const BadFile& row, std::ostream* os) { *os << row.name; }

// A "billion laughs": nine levels of ten aliases of the level below, 10^9 values from a
// kilobyte, under the top-level key `key`.
std::string AliasBomb(const std::string& key) {
  std::string text = key + ":\n  l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string below = "*l" + std::to_string(level - 1);
    text += "  l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) text += (i ? ", " : "") + below;
    text += "]\n";
  }
  return text;
}

// clang-format off
std::vector<BadFile> BadFiles() {
  return {
      // Unknown keys, at the top level and inside the sections.
      {"unknown_top_level_key", Hyperbolic(kGoodMirror) + "focal_length: 0.004\n",
       "focal_length", 5, {"unknown key", "known keys here: ", "mirror"}},
      {"unknown_mirror_key",
       Hyperbolic("mirror: {a: 0.028, b: 0.023, rim_radius: 0.030, rim: 1}\n"),
       "mirror.rim", 4, {"unknown key", "a, b, blind_radius, rim_radius"}},
      {"unknown_lens_key", kFisheyeHead + Lens("230", "2", "0", "1", ", k1: 0.1"),
       "lens.k1", 3, {"unknown key"}},
      {"pinhole_section_in_fisheye",
       kFisheyeHead + Lens("230", "2", "0", "1") + "pinhole: {fx: 400, fy: 400, cx: 0, cy: 0}\n",
       "pinhole", 4, {"unknown key"}},
      {"mirror_section_in_perspective",
       "model: perspective\nimage: {width: 640, height: 480}\n"
       "pinhole: {fx: 400, fy: 400, cx: 319.5, cy: 239.5}\n" + std::string(kGoodMirror),
       "mirror", 4, {"unknown key"}},
      // Missing keys.
      {"missing_mirror_key", Hyperbolic("mirror: {a: 0.028, b: 0.023}\n"),
       "mirror.rim_radius", 4, {"missing required key"}},
      {"missing_section",
       "model: hyperbolic\nimage: {width: 640, height: 480}\n" + std::string(kGoodMirror),
       "pinhole", -1, {"missing required key"}},
      {"missing_model", "image: {width: 640, height: 480}\n",
       "model", -1, {"missing required key"}},
      {"missing_lens_key", kFisheyeHead + std::string("lens: {a: 230, b: 2, c: 0, d: 1}\n"),
       "lens.u0", 3, {"missing required key"}},
      // Wrong types.
      {"string_where_number",
       "model: hyperbolic\nimage: {width: 640, height: 480}\n"
       "pinhole: {fx: four hundred, fy: 400, cx: 319.5, cy: 239.5}\n" + std::string(kGoodMirror),
       "pinhole.fx", 3, {"must be a number", "'four hundred'"}},
      {"quoted_string_where_number",
       Hyperbolic("mirror: {a: \"0.028\", b: 0.023, rim_radius: 0.030}\n"),
       "mirror.a", 4, {"must be a number", "quoted string"}},
      {"mapping_where_number",
       Hyperbolic("mirror: {a: {value: 0.028}, b: 0.023, rim_radius: 0.030}\n"),
       "mirror.a", 4, {"must be a number", "a mapping"}},
      {"list_where_mapping", "model: hyperbolic\nimage: [640, 480]\n",
       "image", 2, {"must be a mapping of keys", "a list"}},
      {"null_where_number", Hyperbolic("mirror: {a: , b: 0.023, rim_radius: 0.030}\n"),
       "mirror.a", 4, {"must be a number", "nothing (null)"}},
      {"bool_where_number", Hyperbolic("mirror: {a: true, b: 0.023, rim_radius: 0.030}\n"),
       "mirror.a", 4, {"must be a number", "'true'"}},
      {"non_integer_width",
       "model: perspective\nimage: {width: 640.5, height: 480}\n"
       "pinhole: {fx: 400, fy: 400, cx: 319.5, cy: 239.5}\n",
       "image.width", 2, {"must be an integer", "'640.5'"}},
      // Non-finite numbers.
      {"nan", Hyperbolic("mirror: {a: 0.028, b: .nan, rim_radius: 0.030}\n"),
       "mirror.b", 4, {"must be a finite number", "'.nan'"}},
      {"inf", Hyperbolic("mirror: {a: 0.028, b: 0.023, rim_radius: .inf}\n"),
       "mirror.rim_radius", 4, {"must be a finite number", "'.inf'"}},
      {"minus_inf_in_lens", kFisheyeHead + Lens("-.inf", "2", "0", "1"),
       "lens.a", 3, {"must be a finite number", "'-.inf'"}},
      // Parameters of a camera that cannot exist.
      {"a_zero", Hyperbolic("mirror: {a: 0, b: 0.023, rim_radius: 0.030}\n"),
       "mirror.a", 4, {"must be a finite number > 0"}},
      {"a_negative", Hyperbolic("mirror: {a: -0.028, b: 0.023, rim_radius: 0.030}\n"),
       "mirror.a", 4, {"must be a finite number > 0"}},
      {"half_angle_zero", Conical("0", "0.04", "0.08"),
       "mirror.half_angle_deg", 4, {"must lie strictly between 0 and 90 degrees"}},
      {"half_angle_ninety", Conical("90", "0.04", "0.08"),
       "mirror.half_angle_deg", 4, {"must lie strictly between 0 and 90 degrees"}},
      {"blind_radius_at_rim",
       Hyperbolic("mirror: {a: 0.028, b: 0.023, rim_radius: 0.030, blind_radius: 0.030}\n"),
       "mirror.blind_radius", 4, {"must be >= 0 and < mirror.rim_radius"}},
      {"blind_radius_beyond_cone_base", Conical("60", "0.04", "0.08", ", blind_radius: 0.05"),
       "mirror.blind_radius", 4, {"must be >= 0 and < mirror.base_radius"}},
      {"rim_around_the_image",
       "model: hyperbolic\nimage: {width: 640, height: 480}\n"
       "pinhole: {fx: 2000, fy: 2000, cx: 319.5, cy: 239.5}\n" + std::string(kGoodMirror),
       "mirror.rim_radius", 4, {"the mirror rim must be seen by the camera", "640x480 image"}},
      {"rim_beside_the_image",
       "model: hyperbolic\nimage: {width: 640, height: 480}\n"
       "pinhole: {fx: 400, fy: 400, cx: 3000, cy: 239.5}\n" + std::string(kGoodMirror),
       "mirror.rim_radius", 4,
       {"the mirror rim must be seen by the camera", "outside", "640x480 image"}},
      {"cone_base_around_the_image", Conical("60", "0.04", "0.001"),
       "mirror.base_radius", 4, {"the mirror rim must be seen by the camera", "320x240 image"}},
      {"fisheye_decreasing_at_axis", kFisheyeHead + Lens("230", "2", "-300", "1"),
       "lens", 3, {"must increase strictly", "stops increasing at theta = 0 degrees"}},
      {"fisheye_folds_back", kFisheyeHead + Lens("10", "2", "200", "0.5"),
       "lens", 3, {"must increase strictly on [0, max_theta]", "stops increasing at theta = 45.4"}},
      {"fisheye_tan_infinite", kFisheyeHead + Lens("230", "1", "0", "1"),
       "lens.b", 3, {"must exceed 2 max_theta / pi"}},
      {"zero_width",
       "model: perspective\nimage: {width: 0, height: 480}\n"
       "pinhole: {fx: 400, fy: 400, cx: 319.5, cy: 239.5}\n",
       "image.width", 2, {"must be an integer in [1, 8192]"}},
      // Issue 19: a 16384x16384 camera asked the renderer for 28 GiB (and more at supersampling
      // 4, or for its camera grid): the loader states what it needs and the limit.
      {"huge_image",
       "model: perspective\nimage: {width: 8192, height: 8192}\n"
       "pinhole: {fx: 4000, fy: 4000, cx: 4095.5, cy: 4095.5}\n",
       "image", 2, {"8192x8192 is 67108864 pixels, over the limit of 16777216 (4096x4096)",
                    "would need about 10.0 GiB of memory", "the limit 2.5 GiB"}},
      {"image_side_16384",
       "model: perspective\nimage: {width: 16384, height: 16}\n"
       "pinhole: {fx: 4000, fy: 4000, cx: 8191.5, cy: 7.5}\n",
       "image.width", 2, {"must be an integer in [1, 8192]"}},
      {"negative_focal_length",
       "model: perspective\nimage: {width: 640, height: 480}\n"
       "pinhole: {fx: 400, fy: -400, cx: 319.5, cy: 239.5}\n",
       "pinhole.fy", 3, {"must be a finite number > 0"}},
      // The file as a whole.
      {"unknown_model", "model: parabolic\nimage: {width: 640, height: 480}\n",
       "model", 1, {"must be one of hyperbolic, conical, fisheye, perspective", "'parabolic'"}},
      {"duplicate_top_level_key", Hyperbolic(kGoodMirror) + "model: conical\n",
       "model", 5, {"duplicate key"}},
      {"second_document", Hyperbolic(kGoodMirror) + "---\nmodel: conical\n",
       "", 5, {"a second YAML document starts here"}},
      {"second_document_after_a_first_marker", "---\n" + Hyperbolic(kGoodMirror) + "---\n",
       "", 6, {"a second YAML document starts here"}},
      {"duplicate_mirror_key", Hyperbolic("mirror: {a: 0.028, a: 0.023, rim_radius: 0.030}\n"),
       "mirror.a", 4, {"duplicate key"}},
      {"yaml_syntax_error_unclosed_brace",
       Hyperbolic("mirror: {a: 0.028, b: 0.023, rim_radius: 0.030\n"),
       "", -1, {"invalid YAML", "end of map flow not found"}},
      {"yaml_syntax_error_bad_indent",
       Hyperbolic("mirror:\n  a: 0.028\n b: 0.023\n  rim_radius: 0.030\n"),
       "", 6, {"invalid YAML"}},
      {"yaml_tab_indent", "model: hyperbolic\n\timage: {width: 640, height: 480}\n",
       "", 2, {"invalid YAML", "tab"}},
      {"empty_file", "",
       "", 0, {"the file must hold a mapping of keys", "nothing (null)"}},
      {"only_comments", "# model: hyperbolic\n\n",
       "", 0, {"the file must hold a mapping of keys", "nothing (null)"}},
      {"top_level_list", "- model: hyperbolic\n",
       "", 1, {"the file must hold a mapping of keys", "a list"}},
      // Issue 19: anchors and aliases are refused before any value is built (an alias bomb
      // under an unknown key ran for minutes at full CPU).
      {"yaml_alias_bomb_under_unknown_key", Hyperbolic(kGoodMirror) + AliasBomb("lols"),
       "lols.l0", 6, {"an anchor '&l0' is not allowed", "no YAML anchors (&name) or aliases (*name)"}},
      {"yaml_anchor_on_a_section",
       "model: hyperbolic\nimage: &size {width: 640, height: 480}\n"
       "pinhole: {fx: 400, fy: 400, cx: 319.5, cy: 239.5}\n" + std::string(kGoodMirror),
       "image", 2, {"an anchor '&size' is not allowed"}},
      // The calibration toolboxes' models (issue 16).
      {"unified_missing_xi", Toolbox("unified", "max_theta_deg: 100"),
       "unified.xi", 4, {"missing"}},
      {"unified_field_beyond_the_model", Toolbox("unified", "xi: 0.5, max_theta_deg: 125"),
       "unified.max_theta_deg", 4, {"must lie strictly between 0 and 120", "not one-to-one"}},
      {"unified_folding_distortion", Toolbox("unified", "xi: 0.9, k1: -0.5, max_theta_deg: 110"),
       "unified", 4, {"distortion (k1, k2, p1, p2) must be one-to-one", "lower unified.max_theta_deg"}},
      {"unified_zero_fy",
       "model: unified\nimage: {width: 640, height: 480}\npinhole: {fx: 150, fy: 0, cx: 319.5, cy: 239.5}\n"
       "unified: {xi: 0.9, max_theta_deg: 100}\n",
       "pinhole.fy", 3, {"other than 0"}},
      {"unified_unknown_key", Toolbox("unified", "xi: 0.9, k3: 0.1, max_theta_deg: 100"),
       "unified.k3", 4, {"unknown key"}},
      {"kannala_brandt_not_increasing", Toolbox("kannala_brandt", "k1: -0.3, max_theta_deg: 120"),
       "kannala_brandt", 4, {"must increase strictly", "lower kannala_brandt.max_theta_deg"}},
      {"kannala_brandt_min_above_max", Toolbox("kannala_brandt", "min_theta_deg: 100, max_theta_deg: 90"),
       "kannala_brandt.min_theta_deg", 4, {"< max_theta_deg"}},
      {"double_sphere_alpha_one", Toolbox("double_sphere", "xi: -0.2, alpha: 1, max_theta_deg: 90"),
       "double_sphere.alpha", 4, {"[0, 1)"}},
      {"double_sphere_missing_field", Toolbox("double_sphere", "xi: -0.2, alpha: 0.6"),
       "double_sphere.max_theta_deg", 4, {"missing"}},
      {"scaramuzza_positive_a0", Toolbox("scaramuzza", "pol: [100, 0, 0.001], xc: 240, yc: 320, max_theta_deg: 90"),
       "scaramuzza.pol[0]", 4, {"must be < 0", "OCamCalib"}},
      {"scaramuzza_pol_not_a_list", Toolbox("scaramuzza", "pol: -100, xc: 240, yc: 320, max_theta_deg: 90"),
       "scaramuzza.pol", 4, {"list"}},
      {"scaramuzza_folding_polynomial",
       Toolbox("scaramuzza", "pol: [-100, 0, 0.01, -0.0001], xc: 240, yc: 320, max_theta_deg: 170"),
       "scaramuzza.pol", 4, {"must increase strictly", "lower scaramuzza.max_theta_deg"}},
      {"pinhole_section_in_scaramuzza",
       "model: scaramuzza\nimage: {width: 640, height: 480}\npinhole: {fx: 150, fy: 150, cx: 319.5, cy: 239.5}\n"
       "scaramuzza: {pol: [-150, 0, 0.002], xc: 240, yc: 320, max_theta_deg: 90}\n",
       "pinhole", 3, {"unknown key"}},
      {"file_does_not_exist", "",
       "", 0, {"cannot open the file", "No such file or directory"}, Kind::kMissing},
      {"path_is_a_folder", "",
       "", 0, {"cannot open the file", "folder"}, Kind::kFolder},
  };
}
// clang-format on

class MalformedCameraFile : public ::testing::TestWithParam<BadFile> {
 protected:
  // Creates what the row describes and returns its path. Each test has its own files, so that
  // tests run in parallel never share one.
  static std::string Make(const BadFile& row, const std::string& test) {
    const fs::path path = TempFolder() / (row.name + "_" + test + ".yaml");
    fs::remove_all(path);
    if (row.kind == Kind::kFolder) fs::create_directories(path);
    if (row.kind == Kind::kFile) WriteFile(path.filename().string(), row.text);
    return path.string();
  }
};

TEST_P(MalformedCameraFile, LoadingThrowsAnInputErrorNamingFileLineKeyAndRule) {
  const BadFile& row = GetParam();
  const std::string path = Make(row, "load");
  const auto error = LoadError(path);
  ASSERT_TRUE(error);
  const std::string what = error->what();
  EXPECT_EQ(error->file(), path) << what;
  EXPECT_EQ(error->key(), row.key) << what;
  if (row.line >= 0) {
    EXPECT_EQ(error->line(), row.line) << what;
  }
  for (const auto& fragment : row.rule) {
    EXPECT_TRUE(Contains(error->rule(), fragment)) << "'" << fragment << "' not in: " << what;
  }
  EXPECT_EQ(what, Prefix(path, error->line(), error->key()) + error->rule());
}

TEST_P(MalformedCameraFile, TheProgramExitsTwoWithTheSameMessage) {
  const BadFile& row = GetParam();
  const std::string path = Make(row, "cli");
  const CliRun run = RunProject(path);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(Contains(run.output, path)) << run.output;
  if (!row.key.empty()) {
    EXPECT_TRUE(Contains(run.output, ": " + row.key + ": ")) << run.output;
  }
  if (row.line > 0) {
    EXPECT_TRUE(Contains(run.output, path + ":" + std::to_string(row.line) + ": ")) << run.output;
  }
  for (const auto& fragment : row.rule) {
    EXPECT_TRUE(Contains(run.output, fragment)) << "'" << fragment << "' not in: " << run.output;
  }
  // The whole message, exactly as LoadCameraFile words it.
  if (const auto error = LoadError(path)) {
    EXPECT_TRUE(Contains(run.output, std::string("error: ") + error->what())) << run.output;
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, MalformedCameraFile, ::testing::ValuesIn(BadFiles()),
                         [](const ::testing::TestParamInfo<BadFile>& row) {
                           return row.param.name;
                         });

TEST(MalformedCameraFiles, TheTableCoversEveryKindOfMistake) {
  const auto rows = BadFiles();
  EXPECT_GE(rows.size(), 12u);
  std::set<std::string> names;
  for (const auto& row : rows) EXPECT_TRUE(names.insert(row.name).second) << row.name;
}

// The calibration toolboxes' models load from their sections, with the defaults documented.
TEST(ToolboxCameraFiles, EachModelLoadsWithItsParameters) {
  const std::string unified = WriteFile(
      "toolbox_unified.yaml", Toolbox("unified", "xi: 0.9, s: 0.5, k1: -0.05, p2: 0.001, min_theta_deg: 10, max_theta_deg: 110"));
  const optics::Camera unified_camera = LoadCameraFile(unified);  // kept: params() refers into it
  const auto& u = std::get<optics::UnifiedCamera>(unified_camera.model()).params();
  EXPECT_EQ(u.xi, 0.9);
  EXPECT_EQ(u.skew, 0.5);
  EXPECT_EQ(u.k1, -0.05);
  EXPECT_EQ(u.k2, 0.0);
  EXPECT_EQ(u.p2, 0.001);
  EXPECT_NEAR(u.min_theta, 10.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(u.max_theta, 110.0 * M_PI / 180.0, 1e-15);
  const std::string kb = WriteFile("toolbox_kb.yaml", Toolbox("kannala_brandt", "k1: 0.01, k4: 0.0001, max_theta_deg: 95"));
  const optics::Camera kb_camera = LoadCameraFile(kb);  // kept: params() refers into it
  const auto& k = std::get<optics::KannalaBrandtCamera>(kb_camera.model()).params();
  EXPECT_EQ(k.k1, 0.01);
  EXPECT_EQ(k.k4, 0.0001);
  EXPECT_EQ(k.min_theta, 0.0);
  const std::string ds = WriteFile("toolbox_ds.yaml", Toolbox("double_sphere", "xi: -0.2, alpha: 0.6, max_theta_deg: 100"));
  const optics::Camera ds_camera = LoadCameraFile(ds);  // kept: params() refers into it
  const auto& d = std::get<optics::DoubleSphereCamera>(ds_camera.model()).params();
  EXPECT_EQ(d.xi, -0.2);
  EXPECT_EQ(d.alpha, 0.6);
  const std::string sc = WriteFile(
      "toolbox_sc.yaml", Toolbox("scaramuzza", "pol: [-150, 0, 0.002], invpol: [150, 80, 5], xc: 240.5, yc: 320.5, d: 0.001, max_theta_deg: 90"));
  const optics::Camera camera = LoadCameraFile(sc);
  EXPECT_EQ(camera.model_name(), "scaramuzza");
  const auto& s = std::get<optics::ScaramuzzaCamera>(camera.model()).params();
  EXPECT_EQ(s.pol.size(), 3u);
  EXPECT_EQ(s.invpol.size(), 3u);
  EXPECT_EQ(s.c, 1.0);
  EXPECT_EQ(s.d, 0.001);
  EXPECT_EQ(s.e, 0.0);
  EXPECT_EQ(camera.principal_point(), optics::Vec2(320.5, 240.5));
}

// ---------------------------------------------------------------------------------------------
// c. Line numbers in a block-style file.

const std::vector<std::string> kBlockFile = {
    "# A block-style camera file: one key per line.",  // 1
    "model: hyperbolic",                               // 2
    "",                                                // 3
    "image:",                                          // 4
    "  width: 640",                                    // 5
    "  height: 480",                                   // 6
    "pinhole:",                                        // 7
    "  fx: 400",                                       // 8
    "  fy: 400",                                       // 9
    "  cx: 319.5",                                     // 10
    "  cy: 239.5",                                     // 11
    "# the mirror, in metres",                         // 12
    "mirror:",                                         // 13
    "  a: 0.028",                                      // 14
    "  b: 0.023",                                      // 15
    "  rim_radius: 0.030",                             // 16
    "  blind_radius: 0.004",                           // 17
};

// kBlockFile with its 1-based line `line` replaced (or, past the end, appended).
std::string BlockFileWith(int line, const std::string& text) {
  std::vector<std::string> lines = kBlockFile;
  if (line > static_cast<int>(lines.size())) {
    lines.push_back(text);
  } else {
    lines[static_cast<std::size_t>(line - 1)] = text;
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(BlockStyleCameraFile, LoadsAsWritten) {
  const std::string path = WriteFile("block_good.yaml", BlockFileWith(1, kBlockFile[0]));
  const optics::Camera camera = LoadCameraFile(path);
  EXPECT_EQ(camera.model_name(), "hyperbolic");
  const auto& params = std::get<optics::HyperbolicCamera>(camera.model()).params();
  EXPECT_EQ(params.image.width, 640);
  EXPECT_DOUBLE_EQ(params.pinhole.cx, 319.5);
  EXPECT_DOUBLE_EQ(params.blind_radius, 0.004);
}

TEST(BlockStyleCameraFile, EveryErrorPointsAtItsOwnLine) {
  struct Case {
    int line;          // the line that is replaced (or appended past the end)
    std::string text;  // its new text
    std::string key;
    int expected_line;
    std::string rule;
  };
  const std::vector<Case> cases = {
      {2, "model: parabolic", "model", 2, "must be one of"},
      {3, "model: conical", "model", 3, "duplicate key"},
      {5, "  width: 640.5", "image.width", 5, "must be an integer"},
      {6, "  height: -480", "image.height", 6, "must be an integer in [1, 8192]"},
      {8, "  fx: {value: 400}", "pinhole.fx", 8, "a mapping"},
      {9, "  fy: -400", "pinhole.fy", 9, "must be a finite number > 0"},
      {10, "  cx: .nan", "pinhole.cx", 10, "must be a finite number"},
      {11, "  cz: 239.5", "pinhole.cy", 7, "missing required key"},
      {14, "  a: 0", "mirror.a", 14, "must be a finite number > 0"},
      {15, "  b: [0.023]", "mirror.b", 15, "a list"},
      {15, "  a: 0.023", "mirror.a", 15, "duplicate key"},
      {15, " b: 0.023", "", 15, "invalid YAML"},
      {16, "  rim: 0.030", "mirror.rim_radius", 13, "missing required key"},
      {17, "  blind_radius: 0.5", "mirror.blind_radius", 17, "< mirror.rim_radius"},
      {18, "  focus: 0.036", "mirror.focus", 18, "unknown key"},
      {18, "lens: {a: 1}", "lens", 18, "unknown key"},
  };
  int index = 0;
  for (const auto& c : cases) {
    const std::string path =
        WriteFile("block_bad_" + std::to_string(index++) + ".yaml", BlockFileWith(c.line, c.text));
    SCOPED_TRACE(path + ": line " + std::to_string(c.line) + " '" + c.text + "'");
    const auto error = LoadError(path);
    if (!error) continue;
    EXPECT_EQ(error->key(), c.key) << error->what();
    EXPECT_EQ(error->line(), c.expected_line) << error->what();
    EXPECT_TRUE(Contains(error->rule(), c.rule)) << error->what();
  }
}

TEST(BlockStyleCameraFile, ShippedFilesReportTheLineOfTheKey) {
  // In a shipped file with comments between the sections, a rule broken by a value points at
  // the line that holds it.
  const std::string source =
      ReadAll(std::string(OMNISIM_SOURCE_DIR) + "/cameras/sun2004_conical.yaml");
  ASSERT_FALSE(source.empty());
  std::istringstream in(source);
  std::string text;
  int mirror_line = 0;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.rfind("mirror:", 0) == 0) {
      mirror_line = number;
      line = "mirror: {half_angle_deg: 90, base_radius: 0.06, pinhole_distance: 0.02}";
    }
    text += line + "\n";
  }
  ASSERT_GT(mirror_line, 1);
  const auto error = LoadError(WriteFile("sun_broken.yaml", text));
  ASSERT_TRUE(error);
  EXPECT_EQ(error->key(), "mirror.half_angle_deg");
  EXPECT_EQ(error->line(), mirror_line);
}

}  // namespace
}  // namespace omnisim::config
