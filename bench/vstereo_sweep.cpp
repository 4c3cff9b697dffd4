// build/omnisim-vstereo-sweep: the vertical stereo pair's ball rays over Table 1's grid, rendered
// and detected image by image, without the scenario runner (docs/results/vstereo.md, "The
// render's sampling"). A measurement, not a benchmark: it prints, per (L, Z) cell and camera, the
// ray errors against the truth, and eq. (1)'s errors over the azimuths both cameras see.
//
//   build/omnisim-vstereo-sweep [--texels T] [--supersampling S] [--azimuths N] [--min-L M]
//                               [--scenario] [--no-noise] [--matte] [--no-stand] [--no-model] [--no-moments]
//                               [--no-shading] [--dark-fraction F] [--dump DIR] [--verbose]
//
// The rig is tests/support/vstereo_rig.h (scenes/vertical_stereo.yaml, the robot at (-1.5, 0),
// 2.5 grey levels of noise and 0.5 px blur, colours/vstereo.yaml); the detectors have their
// default options (the vstereo perception's, without the pillar sector: no grid azimuth lies in
// it). Options:
//   --texels T, --supersampling S  the renderer's texels_per_pixel and supersampling (defaults
//                    1 and 2, render::RenderOptions; the vstereo scenarios render at 4 and 4)
//   --azimuths N     azimuths per cell, -170 + 360 (k + 0.37) / N degrees (default 6)
//   --min-L M        only the cells with L >= M metres (default 0.2: all)
//   --scenario       vstereo_grid's positions instead: the robot at the origin facing +x, the
//                    azimuths 0, 90 and -90 degrees (the background differs from the default's
//                    robot at (-1.5, 0))
//   --no-noise       both cameras without the sensor noise (the blur stays)
//   --matte          the ball and its stand without the specular highlight
//   --no-stand       the ball without its stand
//   --no-model       the ball's model fit off (BallModelOptions), the moments' cone kept
//   --no-moments     the ball detector's circle alone (BallMomentOptions and the fit off)
//   --no-shading     the fit without the ball's brightness gradient against dark backgrounds
//   --dark-fraction F  BallModelOptions::dark_fraction (default 0.35; 0: every pixel counts)
//   --dump DIR       per cell, 16x crops of both cameras round the ball (the first azimuth)
//   --verbose        every ray more than 0.4 degree off
// Per cell and camera: the mean and the largest ray error, the mean signed elevation and azimuth
// (times cos elevation) errors in degrees, the half-angle's mean error in pixels; then eq. (1)'s
// mean signed and mean absolute horizontal (L) and vertical (Z) errors in mm. Last, a summary:
// the mean |elevation bias| per camera, the mean |L| error over the cells seen by both, and over
// those with L >= 1.4 m.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/core/pose2.h"
#include "omnisim/render/renderer.h"
#include "omnisim/vision/vstereo_detector.h"
#include "vstereo_rig.h"

namespace {

using namespace omnisim;
using Vec3 = Eigen::Vector3d;

constexpr double kDeg = core::kDegToRad;
constexpr double kBallRadius = 0.075;  // m: the scene's ball

double AngleBetween(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

struct Args {
  render::RenderOptions render;
  testing::VStereoRigOptions rig;
  vision::VStereoDetectorOptions detector;
  int azimuths = 6;
  double min_l = 0.2;
  bool scenario = false;
  std::string dump;
  bool verbose = false;
};

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr,
               "omnisim-vstereo-sweep: %s\nusage: omnisim-vstereo-sweep [--texels T] [--supersampling S] "
               "[--azimuths N] [--min-L M] [--scenario] [--no-noise] [--matte] [--no-stand] [--no-model] [--no-moments] "
               "[--no-shading] [--dark-fraction F] [--dump DIR] [--verbose]\n",
               why.c_str());
  std::exit(2);
}

double Number(int argc, char** argv, int* i) {
  if (*i + 1 >= argc) Usage(std::string(argv[*i]) + " needs a value");
  char* end = nullptr;
  const double v = std::strtod(argv[++*i], &end);
  if (end == argv[*i] || *end != '\0' || !std::isfinite(v)) Usage(std::string("not a number: ") + argv[*i]);
  return v;
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--texels") a.render.texels_per_pixel = Number(argc, argv, &i);
    else if (s == "--supersampling") a.render.supersampling = static_cast<int>(Number(argc, argv, &i));
    else if (s == "--azimuths") a.azimuths = static_cast<int>(Number(argc, argv, &i));
    else if (s == "--min-L") a.min_l = Number(argc, argv, &i);
    else if (s == "--scenario") a.scenario = true;
    else if (s == "--no-noise") a.rig.noise_sigma = 0.0;
    else if (s == "--matte") a.rig.specular = false;
    else if (s == "--no-stand") a.rig.stand = false;
    else if (s == "--no-model") a.detector.ball_model.enabled = false;
    else if (s == "--no-moments") a.detector.ball_moments.enabled = a.detector.ball_model.enabled = false;
    else if (s == "--no-shading") a.detector.ball_model.shading = false;
    else if (s == "--dark-fraction") a.detector.ball_model.dark_fraction = Number(argc, argv, &i);
    else if (s == "--dump" && i + 1 < argc) a.dump = argv[++i];
    else if (s == "--verbose") a.verbose = true;
    else Usage("unknown argument " + s);
  }
  if (a.azimuths < 1) Usage("--azimuths must be at least 1");
  if (const auto e = a.render.Validate()) Usage(e->key + " " + e->rule);
  if (const auto e = a.detector.ball_model.Validate()) Usage(e->key + " " + e->rule);
  return a;
}

// 16x crops of both images round the ball's true pixel, side by side, as DIR/L<L>_Z<Z>.png.
void Dump(const testing::VStereoRig& rig, const std::vector<Eigen::Isometry3d>& poses, const Vec3& ball,
          const cv::Mat (&img)[2], const std::string& dir, double l, double z) {
  cv::Mat crops[2];
  for (std::size_t c = 0; c < 2; ++c) {
    const Vec3 t = (rig.WorldTSensor(poses, c).inverse() * ball).normalized();
    const auto px = rig.scene.cameras[c].camera.Project(t);
    cv::Mat crop = cv::Mat::zeros(20, 20, CV_8UC3);
    if (px) {
      const int u0 = static_cast<int>(px->x()) - 10, v0 = static_cast<int>(px->y()) - 10;
      const cv::Rect inside = cv::Rect(u0, v0, 20, 20) & cv::Rect(0, 0, img[c].cols, img[c].rows);
      if (inside.area() > 0) img[c](inside).copyTo(crop(inside - cv::Point(u0, v0)));
    }
    cv::resize(crop, crops[c], cv::Size(320, 320), 0, 0, cv::INTER_NEAREST);
  }
  cv::Mat both;
  cv::hconcat(crops[0], crops[1], both);
  char name[64];
  std::snprintf(name, sizeof name, "/L%.1f_Z%.1f.png", l, z);
  cv::imwrite(dir + name, both);
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  const testing::VStereoRig rig(OMNISIM_SOURCE_DIR, args.rig);
  render::Renderer renderer(rig.scene, args.render);
  const vision::VStereoDetector detectors[2] = {
      vision::VStereoDetector(rig.scene.cameras[0].camera, rig.colours, args.detector),
      vision::VStereoDetector(rig.scene.cameras[1].camera, rig.colours, args.detector)};
  const double baseline =
      rig.scene.cameras[1].parent_T_sensor.translation().z() - rig.scene.cameras[0].parent_T_sensor.translation().z();
  const core::Pose2 world_T_robot = args.scenario ? core::Pose2{0.0, 0.0, 0.0} : core::Pose2{-1.5, 0.0, 0.0};
  const int azimuths = args.scenario ? 3 : args.azimuths;
  std::printf("texels_per_pixel %.2f, supersampling %d, noise %.1f, %s, %s, %s, %d azimuths per cell\n",
              args.render.texels_per_pixel, args.render.supersampling, args.rig.noise_sigma,
              args.rig.specular ? "specular" : "matte", args.rig.stand ? "stand" : "no stand",
              !args.detector.ball_moments.enabled ? "circle only"
              : args.detector.ball_model.enabled  ? "model fit"
                                                  : "moments only",
              azimuths);
  double total_bias[2] = {0, 0}, total_l = 0, far_l = 0;
  int total_cells[2] = {0, 0}, total_tri = 0, far_tri = 0;
  std::uint64_t frame = 0;
  for (int li = 1; li <= 9; ++li) {
    const double l = 0.2 * li;
    if (l < args.min_l - 1e-9) continue;
    for (int zi = 0; zi <= 7; ++zi) {
      const double z = 0.1 * zi;
      double se[2] = {0, 0}, sa[2] = {0, 0}, mx[2] = {0, 0}, sr[2] = {0, 0}, sm[2] = {0, 0};
      int n[2] = {0, 0};
      double sl = 0, sz = 0, sal = 0, saz = 0;
      int nt = 0;
      for (int k = 0; k < azimuths; ++k) {
        const double scenario_azimuths[3] = {0.0, 90.0, -90.0};
        const double azimuth = args.scenario ? scenario_azimuths[k] : -170.0 + 360.0 * (k + 0.37) / azimuths;
        const Vec3 ball = rig.BallAt(world_T_robot, l, z, azimuth * kDeg);
        const auto poses = rig.Poses(world_T_robot, ball);
        cv::Mat img[2];
        for (std::size_t c = 0; c < 2; ++c) {
          render::RenderOutputs out;
          renderer.Render(c, poses, &out, {true, false, false}, ++frame);
          img[c] = out.colour;
        }
        if (!args.dump.empty() && k == 0) Dump(rig, poses, ball, img, args.dump, l, z);
        const vision::VStereoBlob* b[2] = {nullptr, nullptr};
        vision::VStereoDetections d[2];
        for (std::size_t c = 0; c < 2; ++c) {
          d[c] = detectors[c].Detect(img[c]);
          const Vec3 t = rig.WorldTSensor(poses, c).inverse() * ball;
          const Vec3 truth = t.normalized();
          for (const vision::VStereoBlob& blob : d[c].blobs) {
            if (blob.seen() && (!b[c] || AngleBetween(blob.ray, truth) < AngleBetween(b[c]->ray, truth))) b[c] = &blob;
          }
          if (!b[c] || AngleBetween(b[c]->ray, truth) > 3 * kDeg) {
            b[c] = nullptr;
            continue;
          }
          const double te = std::asin(truth.z()), ta = std::atan2(truth.y(), truth.x());
          const double error = AngleBetween(b[c]->ray, truth) / kDeg;
          se[c] += (b[c]->elevation_rad - te) / kDeg;
          sa[c] += core::WrapAngle(b[c]->azimuth_rad - ta) * std::cos(te) / kDeg;
          sr[c] += (b[c]->angular_radius_rad - std::asin(kBallRadius / t.norm())) / b[c]->pitch_rad;
          mx[c] = std::max(mx[c], error);
          sm[c] += error;
          if (args.verbose && error > 0.4) {
            std::printf("  big: L %.1f Z %.1f az %.1f c%zu err %.3f deg elev %+.3f radius %.2f px\n", l, z, azimuth,
                        c, error, (b[c]->elevation_rad - te) / kDeg, b[c]->angular_radius_rad / b[c]->pitch_rad);
          }
          ++n[c];
        }
        if (b[0] && b[1]) {
          // Eq. (1) in the vertical plane of the lower ray's azimuth.
          const Vec3& e1 = b[0]->ray;
          const Vec3& e2 = b[1]->ray;
          const double h1 = std::hypot(e1.x(), e1.y()), h2 = std::hypot(e2.x(), e2.y());
          const double lt = h1 * h2 * baseline / (h2 * e1.z() - e2.z() * h1), zt = lt * e1.z() / h1;
          sl += lt - l;
          sz += zt - z;
          sal += std::abs(lt - l);
          saz += std::abs(zt - z);
          ++nt;
        }
      }
      for (int c = 0; c < 2; ++c) {
        if (!n[c]) continue;
        total_bias[c] += std::abs(se[c] / n[c]);
        ++total_cells[c];
      }
      if (nt) {
        total_l += sal / nt;
        ++total_tri;
        if (l > 1.4 - 1e-9) {
          far_l += sal / nt;
          ++far_tri;
        }
      }
      std::printf("L %.1f Z %.1f |", l, z);
      for (int c = 0; c < 2; ++c) {
        if (n[c]) {
          std::printf(" c%d n%d mean %5.3f max %5.3f elev %+6.3f az %+6.3f dr %+5.2fpx |", c, n[c], sm[c] / n[c],
                      mx[c], se[c] / n[c], sa[c] / n[c], sr[c] / n[c]);
        } else {
          std::printf(" c%d --- |", c);
        }
      }
      if (nt) {
        std::printf(" tri n%d L %+6.1f Z %+6.1f |L| %5.1f |Z| %5.1f", nt, 1000 * sl / nt, 1000 * sz / nt,
                    1000 * sal / nt, 1000 * saz / nt);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  std::printf("SUMMARY mean |elevation bias| lower %.3f upper %.3f deg; mean |L error| %.1f mm over %d cells, "
              "%.1f mm over the %d with L >= 1.4 m\n",
              total_bias[0] / std::max(1, total_cells[0]), total_bias[1] / std::max(1, total_cells[1]),
              1000 * total_l / std::max(1, total_tri), total_tri, 1000 * far_l / std::max(1, far_tri), far_tri);
  return 0;
}
