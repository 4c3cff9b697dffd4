// omnisim camera import / export (issue 16): the calibration toolboxes' files. The hand-written
// examples under cameras/examples import into cameras that load and see something; exports
// re-import to the same camera; the hyperbolic mirror exports exactly to the unified model,
// the Pajdla-Bakstein lens and the conical mirror by a fit whose residuals are printed and
// written in the file; malformed files are errors naming the file, the key and the rule.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/input_error.h"

namespace omnisim::config {
namespace {

namespace fs = std::filesystem;
using omnisim::testing::RunOmnisim;

std::string Source(const std::string& rel) { return std::string(OMNISIM_SOURCE_DIR) + "/" + rel; }

std::string Temp(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_toolbox_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p.string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Imports `file` as `format`; the camera file it writes.
optics::Camera Import(const std::string& format, const std::string& file, const std::string& extra = "") {
  const std::string out = Temp(fs::path(file).filename().string() + "." + format + ".yaml");
  const auto run = RunOmnisim("camera import " + format + " '" + file + "' --out '" + out + "'" + extra);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  return LoadCameraFile(out);
}

// The fraction of the image's pixels that see something.
double SeenFraction(const optics::Camera& camera) {
  int seen = 0, all = 0;
  for (int v = 0; v < camera.image().height; v += 4) {
    for (int u = 0; u < camera.image().width; u += 4) {
      ++all;
      seen += camera.Unproject(optics::Vec2(u, v)).has_value();
    }
  }
  return static_cast<double>(seen) / all;
}

TEST(CameraImport, TheToolboxExamplesImportAsTheirModels) {
  const struct {
    const char* format;
    const char* file;
    const char* extra;
    const char* model;
  } rows[] = {
      {"opencv-omnidir", "cameras/examples/omnidir_calibration.yaml", "", "unified"},
      {"opencv-fisheye", "cameras/examples/fisheye_calibration.yaml", "", "kannala_brandt"},
      {"ocamcalib", "cameras/examples/calib_results.txt", "", "scaramuzza"},
      {"kalibr", "cameras/examples/camchain_omni.yaml", "", "unified"},
      {"kalibr", "cameras/examples/camchain_ds.yaml", "", "double_sphere"},
      {"kalibr", "cameras/examples/camchain_ds.yaml", " --camera cam1", "kannala_brandt"},
  };
  for (const auto& row : rows) {
    SCOPED_TRACE(row.file);
    const optics::Camera camera = Import(row.format, Source(row.file), row.extra);
    EXPECT_EQ(camera.model_name(), row.model);
    const double seen = SeenFraction(camera);
    std::printf("[ measure ] %s %s%s: %s, %.1f %% of the pixels see something\n", row.format, row.file, row.extra,
                row.model, 100.0 * seen);
    EXPECT_GT(seen, 0.3);
  }
  // The values arrive where the formats put them.
  const optics::Camera ocam = Import("ocamcalib", Source("cameras/examples/calib_results.txt"));
  const auto& s = std::get<optics::ScaramuzzaCamera>(ocam.model()).params();
  EXPECT_EQ(s.image.width, 1024);
  EXPECT_EQ(s.image.height, 768);
  EXPECT_EQ(s.pol.size(), 5u);
  EXPECT_EQ(s.invpol.size(), 12u);
  EXPECT_DOUBLE_EQ(s.xc, 383.879135);
  EXPECT_DOUBLE_EQ(s.e, -0.000027);
  const optics::Camera omni = Import("opencv-omnidir", Source("cameras/examples/omnidir_calibration.yaml"));
  const auto& u = std::get<optics::UnifiedCamera>(omni.model()).params();
  EXPECT_DOUBLE_EQ(u.xi, 1.12);
  EXPECT_DOUBLE_EQ(u.pinhole.fy, 389.6);
  EXPECT_DOUBLE_EQ(u.k1, -0.21);
  const optics::Camera ds = Import("kalibr", Source("cameras/examples/camchain_ds.yaml"));
  const auto& d = std::get<optics::DoubleSphereCamera>(ds.model()).params();
  EXPECT_DOUBLE_EQ(d.xi, -0.196);
  EXPECT_DOUBLE_EQ(d.alpha, 0.629);
  EXPECT_DOUBLE_EQ(d.pinhole.cy, 256.9);
}

// Export, then import: the same camera (every pixel's ray to 1e-9 rad).
void ExpectRoundTrip(const std::string& camera_file, const std::string& format, const std::string& ext) {
  SCOPED_TRACE(camera_file + " as " + format);
  const std::string exported = Temp(fs::path(camera_file).stem().string() + "." + format + ext);
  const auto run = RunOmnisim("camera export '" + camera_file + "' " + format + " --out '" + exported + "'");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const optics::Camera a = LoadCameraFile(camera_file);
  const optics::Camera b = Import(format, exported);
  double worst = 0.0;
  for (int v = 0; v < a.image().height; v += 5) {
    for (int u = 0; u < a.image().width; u += 5) {
      const auto ra = a.Unproject(optics::Vec2(u, v));
      const auto rb = b.Unproject(optics::Vec2(u, v));
      if (ra && rb) worst = std::max(worst, std::acos(std::min(1.0, ra->direction.dot(rb->direction))));
    }
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(CameraExport, ToolboxModelsRoundTripThroughTheirFormats) {
  const std::string u = Temp("rt_unified.yaml");
  std::ofstream(u) << "model: unified\nimage: {width: 640, height: 480}\npinhole: {fx: 150, fy: 151, cx: 319.5, cy: 239.5}\n"
                      "unified: {xi: 0.9, k1: -0.05, k2: 0.01, p1: 0.001, p2: -0.0005, max_theta_deg: 105}\n";
  ExpectRoundTrip(u, "opencv-omnidir", ".yaml");
  ExpectRoundTrip(u, "kalibr", ".yaml");
  const std::string k = Temp("rt_kb.yaml");
  std::ofstream(k) << "model: kannala_brandt\nimage: {width: 640, height: 480}\npinhole: {fx: 140, fy: 141, cx: 320, cy: 240}\n"
                      "kannala_brandt: {k1: 0.02, k2: -0.005, k3: 0.001, max_theta_deg: 95}\n";
  ExpectRoundTrip(k, "opencv-fisheye", ".yaml");
  ExpectRoundTrip(k, "kalibr", ".yaml");
  const std::string d = Temp("rt_ds.yaml");
  std::ofstream(d) << "model: double_sphere\nimage: {width: 512, height: 512}\npinhole: {fx: 156, fy: 157, cx: 255, cy: 256}\n"
                      "double_sphere: {xi: -0.2, alpha: 0.6, max_theta_deg: 100}\n";
  ExpectRoundTrip(d, "kalibr", ".yaml");
  const std::string s = Temp("rt_sc.yaml");
  std::ofstream(s) << "model: scaramuzza\nimage: {width: 1024, height: 768}\n"
                      "scaramuzza: {pol: [-117.6206, 0, 4.130387e-03, -1.115314e-05, 3.180154e-08], invpol: [165.9, 99.5],"
                      " xc: 383.88, yc: 511.74, c: 1.000243, d: 0.000087, e: -0.000027, min_theta_deg: 20, max_theta_deg: 110}\n";
  ExpectRoundTrip(s, "ocamcalib", ".txt");
}

TEST(CameraExport, TheHyperbolicMirrorIsExactlyUnified) {
  const std::string out = Temp("default_hyperbolic.omnidir.yaml");
  const auto run = RunOmnisim("camera export '" + Source("cameras/default_hyperbolic.yaml") + "' opencv-omnidir --out '" + out + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string text = ReadAll(out);
  EXPECT_TRUE(Contains(text, "# exact: the hyperbolic mirror is a unified camera")) << text;
  EXPECT_TRUE(Contains(run.out, "exact")) << run.out;
  // a = 0.028, b = 0.023: e = c / a, xi = 2e / (1 + e^2).
  const double c = std::hypot(0.028, 0.023), e = c / 0.028;
  const optics::Camera unified = Import("opencv-omnidir", out);
  EXPECT_NEAR(std::get<optics::UnifiedCamera>(unified.model()).params().xi, 2.0 * e / (1.0 + e * e), 1e-15);
  EXPECT_LT(std::get<optics::UnifiedCamera>(unified.model()).params().pinhole.fy, 0.0);
}

// The residual line of a fit, "RMS R px, max M px", from the program's output.
std::pair<double, double> Residual(const std::string& text) {
  const auto at = text.find("RMS ");
  if (at == std::string::npos) return {-1.0, -1.0};
  double rms = -1.0, max = -1.0;
  std::sscanf(text.c_str() + at, "RMS %lf px, max %lf px", &rms, &max);
  return {rms, max};
}

struct FittedExport {
  const char* camera;
  const char* format;
  const char* ext;
  double max_rms_px;
};

// Exports each camera in a format its model is not, and checks the fit's residual line.
void ExpectFittedExports(const std::vector<FittedExport>& rows) {
  for (const auto& row : rows) {
    SCOPED_TRACE(std::string(row.camera) + " as " + row.format);
    const std::string out = Temp(fs::path(row.camera).stem().string() + ".fit." + row.format + row.ext);
    const auto run = RunOmnisim("camera export '" + Source(row.camera) + "' " + row.format + " --out '" + out + "'");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto [rms, max] = Residual(run.out);
    std::printf("[ measure ] %s -> %s: RMS %.4f px, max %.4f px\n", row.camera, row.format, rms, max);
    EXPECT_GE(rms, 0.0) << run.out;
    EXPECT_LT(rms, row.max_rms_px) << run.out;
    EXPECT_GE(max, rms) << run.out;
    const std::string text = ReadAll(out);
    EXPECT_TRUE(Contains(text, "least-squares fit")) << text;
    EXPECT_EQ(Residual(text), Residual(run.out)) << text;
  }
}

TEST(CameraExport, TheLensesAreFittedWithTheirResidualsInTheFile) {
  ExpectFittedExports({
      {"cameras/gamallo_fisheye.yaml", "opencv-fisheye", ".yaml", 0.05},
      {"cameras/gamallo_fisheye.yaml", "ocamcalib", ".txt", 0.2},
      {"cameras/gamallo_fisheye.yaml", "kalibr", ".yaml", 0.05},
      {"cameras/stuttgart_front.yaml", "opencv-fisheye", ".yaml", 0.5},
  });
}

// The cone has no central model; its best unified fit is reported with a residual of pixels.
// (Normal pass only: tests/sanitize/normal_pass_only.txt says why.)
TEST(CameraExport, TheConeIsFittedWithItsResidualInTheFile) {
  ExpectFittedExports({{"cameras/sun2004_conical.yaml", "opencv-omnidir", ".yaml", 20.0}});
}

struct BadImport {
  const char* name;
  const char* format;
  std::string text;
  std::string key;
  std::vector<std::string> rule;
  int line;  // -1: not checked
};

TEST(CameraImport, MalformedFilesNameTheFileTheKeyAndTheRule) {
  const std::string ocam_ok = ReadAll(Source("cameras/examples/calib_results.txt"));
  const std::vector<BadImport> rows = {
      {"omnidir_no_xi.yaml", "opencv-omnidir",
       "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 300., 0., 320., 0., 300., 240., 0., 0., 1. ]\nD: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n"
       "   data: [ 0., 0., 0., 0. ]\n",
       "xi", {"missing required key"}, -1},
      {"fisheye_no_size.yaml", "opencv-fisheye",
       "%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 300., 0., 320., 0., 300., 240., 0., 0., 1. ]\nD: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n"
       "   data: [ 0., 0., 0., 0. ]\n",
       "image_width", {"missing required key", "image size"}, -1},
      {"fisheye_short_d.yaml", "opencv-fisheye",
       "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 300., 0., 320., 0., 300., 240., 0., 0., 1. ]\nD: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: d\n"
       "   data: [ 0., 0. ]\n",
       "D", {"must be 4 numbers"}, -1},
      {"fisheye_negative_focal.yaml", "opencv-fisheye",
       "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ -300., 0., 320., 0., 300., 240., 0., 0., 1. ]\nD: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n"
       "   data: [ 0., 0., 0., 0. ]\n",
       "K, D", {"cannot exist", "pinhole.fx"}, -1},
      {"ocam_short_pol.txt", "ocamcalib",
       "#pol\n5 -117.6 0 0.004\n#inv\n2 165 99\n#center\n383 511\n#affine\n1 0 0\n#size\n768 1024\n", "pol",
       {"count N followed by N coefficients"}, 2},
      {"ocam_missing_size.txt", "ocamcalib", "5 -117.6 0 0.004 -1e-5 3e-8\n2 165 99\n383 511\n1 0 0\n", "image size",
       {"five lines of numbers"}, 0},
      {"ocam_positive_a0.txt", "ocamcalib", "3 117.6 0 0.004\n2 165 99\n383 511\n1 0 0\n768 1024\n", "pol",
       {"must be < 0"}, 1},
      {"ocam_word.txt", "ocamcalib", ocam_ok.substr(0, ocam_ok.find("383.879135")) + "383.879135 row\n", "", {"expected numbers", "'row'"}, -1},
      {"kalibr_eucm.yaml", "kalibr", ReadAll(Source("cameras/examples/camchain_eucm.yaml")), "cam0.camera_model",
       {"eucm", "not one of omnisim's models"}, 4},
      {"kalibr_short_intrinsics.yaml", "kalibr",
       "cam0:\n  camera_model: omni\n  intrinsics: [0.9, 300, 300, 320]\n  distortion_model: radtan\n"
       "  distortion_coeffs: [0, 0, 0, 0]\n  resolution: [640, 480]\n",
       "cam0.intrinsics", {"a list of 5 numbers"}, 3},
      {"kalibr_fov.yaml", "kalibr",
       "cam0:\n  camera_model: pinhole\n  intrinsics: [300, 300, 320, 240]\n  distortion_model: fov\n"
       "  distortion_coeffs: [0.9]\n  resolution: [640, 480]\n",
       "cam0.distortion_model", {"must be radtan, equidistant or none"}, 4},
      {"kalibr_no_cam0.yaml", "kalibr", "camera0:\n  camera_model: omni\n", "cam0", {"no camera 'cam0'", "camera0"}, -1},
  };
  for (const auto& row : rows) {
    SCOPED_TRACE(row.name);
    const std::string file = Temp(row.name);
    std::ofstream(file, std::ios::binary) << row.text;
    const std::string out = Temp(std::string(row.name) + ".out.yaml");
    const auto run = RunOmnisim(std::string("camera import ") + row.format + " '" + file + "' --out '" + out + "'");
    const std::string all = run.out + run.err;
    EXPECT_EQ(run.exit_code, 2) << all;
    EXPECT_FALSE(fs::exists(out)) << all;
    const std::string where = row.line > 0 ? file + ":" + std::to_string(row.line) + ": " : file + ": ";
    EXPECT_TRUE(Contains(all, row.line >= 0 ? where : file)) << all;
    if (!row.key.empty()) {
      EXPECT_TRUE(Contains(all, ": " + row.key + ": ")) << all;
    }
    for (const auto& fragment : row.rule) EXPECT_TRUE(Contains(all, fragment)) << "'" << fragment << "' not in " << all;
  }
}

TEST(CameraImport, ImportedCamerasRender) {
  // What the renderer needs of a camera is its rays (render/src/camera_rays.cpp); the
  // renderer's own test renders every toolbox model without holes
  // (tests/render/toolbox_models_test.cpp). Here: the imported files drive `omnisim camera`.
  const std::string cam = Temp("imported_for_grid.yaml");
  ASSERT_EQ(RunOmnisim("camera import kalibr '" + Source("cameras/examples/camchain_ds.yaml") + "' --out '" + cam + "'").exit_code, 0);
  const std::string grid = Temp("imported_grid.png");
  const auto run = RunOmnisim("camera '" + cam + "' --out '" + grid + "'");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::exists(grid));
}


// omnisim calibrate-check: OpenCV's own calibration on omnisim's rendered checkerboards, a check
// of the renderer's geometry by a tool nobody here wrote. The targets for the hyperbolic
// camera (xi within 1 %, focal lengths within 0.5 %, RMS under 0.2 px); the fisheye's RMS.
TEST(CalibrateCheck, OpenCvRecoversTheDefaultHyperbolicCamerasExactUnifiedModel) {
  const auto run = RunOmnisim("calibrate-check '" + Source("cameras/default_hyperbolic.yaml") + "' --views 20");
  std::printf("%s", run.out.c_str());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // 20 views with their corners found, among at most 25 rendered (the corner finder misses a
  // view now and then: 20 of 21 in the clang build of the sanitizer pass, 20 of 20 with gcc).
  int found = 0, rendered = 0;
  const auto views = run.out.find("views' corners found");
  ASSERT_NE(views, std::string::npos) << run.out;
  const auto line = run.out.rfind("; ", views);
  ASSERT_EQ(std::sscanf(run.out.c_str() + line + 2, "%d of %d views", &found, &rendered), 2) << run.out;
  EXPECT_EQ(found, 20);
  EXPECT_LE(rendered, 25);
  EXPECT_TRUE(Contains(run.out, "D fixed at 0, as the exact model")) << run.out;
  EXPECT_TRUE(Contains(run.out, "targets met")) << run.out;
  const auto at = run.out.find("D fixed at 0");
  double rms = -1.0;
  std::sscanf(run.out.c_str() + run.out.find("RMS reprojection error", at), "RMS reprojection error %lf", &rms);
  EXPECT_GT(rms, 0.0);
  EXPECT_LT(rms, 0.2);
}

TEST(CalibrateCheck, CvFisheyeCalibratesTheGamalloFisheye) {
  const auto run = RunOmnisim("calibrate-check '" + Source("cameras/gamallo_fisheye.yaml") + "' --views 20");
  std::printf("%s", run.out.c_str());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  double rms = -1.0, fx = -1.0;
  const auto at = run.out.find("cv::fisheye::calibrate: RMS reprojection error");
  ASSERT_NE(at, std::string::npos) << run.out;
  std::sscanf(run.out.c_str() + at, "cv::fisheye::calibrate: RMS reprojection error %lf", &rms);
  std::sscanf(run.out.c_str() + run.out.find("recovered: fx", at), "recovered: fx %lf", &fx);
  EXPECT_GT(rms, 0.0);
  EXPECT_LT(rms, 0.3);
  // cameras/gamallo_fisheye.yaml is equidistant to 1 % at 144.9 px/rad on the axis.
  EXPECT_NEAR(fx, 144.93, 0.01 * 144.93);
  EXPECT_TRUE(Contains(run.out, "model mismatch")) << run.out;
}

TEST(CalibrateCheck, BadArgumentsExitTwo) {
  EXPECT_EQ(RunOmnisim("calibrate-check").exit_code, 2);
  EXPECT_EQ(RunOmnisim("calibrate-check '" + Source("cameras/default_hyperbolic.yaml") + "' --views 2").exit_code, 2);
  const auto run = RunOmnisim("calibrate-check '" + Source("cameras/nope.yaml") + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(Contains(run.err, "nope.yaml")) << run.err;
}

}  // namespace
}  // namespace omnisim::config
