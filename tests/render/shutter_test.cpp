// The shutter (render/shutter.h): motion blur over the exposure time, interlaced fields and a
// rolling shutter. The schedule is checked on its own (every ray of every pixel counted once
// over the exposure), then the renderer against itself: a shutter's frame is what the sharp
// renderer gives at the schedule's times, combined independently here.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/render/shutter.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

// ---------------------------------------------------------------------------------------------
// The schedule.

optics::SensorModel Shutter(optics::Shutter kind, double exposure_s, double readout_s) {
  optics::SensorModel s;
  s.shutter = kind;
  s.exposure_s = exposure_s;
  s.readout_s = readout_s;
  return s;
}

// Every row belongs to exactly one group, whose K slices cover its exposure at their midpoints,
// inside the sensor's history.
TEST(ShutterSchedule, EveryRowIsInOneGroupAndItsSlicesCoverItsExposure) {
  const int height = 37;
  for (const optics::SensorModel& sensor :
       {Shutter(optics::Shutter::kGlobal, 0.02, 0.0), Shutter(optics::Shutter::kRolling, 0.01, 0.03),
        Shutter(optics::Shutter::kInterlaced, 0.015, 0.02), Shutter(optics::Shutter::kRolling, 0.0, 0.03)}) {
    for (int k : {1, 2, 4, 9, 16}) {
      const std::vector<ShutterRows> groups = MakeShutterSchedule(sensor, height, k, 5);
      const std::string what = std::string(optics::ShutterName(sensor.shutter)) + " k=" + std::to_string(k);
      for (int row = 0; row < height; ++row) {
        int in = 0;
        for (const ShutterRows& g : groups) {
          in += row >= g.row_begin && row < g.row_end && (g.field < 0 || row % 2 == g.field);
        }
        EXPECT_EQ(in, 1) << what << " row " << row;
      }
      const std::size_t slices = sensor.exposure_s > 0.0 ? static_cast<std::size_t>(k) : 1;
      for (const ShutterRows& g : groups) {
        ASSERT_EQ(g.ages_s.size(), slices) << what;
        for (std::size_t i = 0; i < slices; ++i) {
          const double midpoint = g.end_age_s + sensor.exposure_s * (1.0 - (static_cast<double>(i) + 0.5) /
                                                                               static_cast<double>(slices));
          EXPECT_NEAR(g.ages_s[i], midpoint, 1e-15) << what;
          EXPECT_GE(g.ages_s[i], 0.0) << what;
          EXPECT_LE(g.ages_s[i], sensor.history_s() + 1e-12) << what;
        }
      }
    }
  }
}

TEST(ShutterSchedule, RowsAreReadOutInOrderAndTheLastEndsAtTheStamp) {
  const std::vector<ShutterRows> rolling =
      MakeShutterSchedule(Shutter(optics::Shutter::kRolling, 0.0, 0.032), 480, 4, 8);
  ASSERT_EQ(rolling.size(), 8u);
  for (std::size_t b = 0; b < 8; ++b) {
    EXPECT_EQ(rolling[b].row_begin, static_cast<int>(60 * b));
    EXPECT_EQ(rolling[b].row_end, static_cast<int>(60 * (b + 1)));
    // The band's middle row's read-out: 0.032 (1 - r / 479) before the stamp.
    const double middle = 60.0 * static_cast<double>(b) + 29.5;
    EXPECT_NEAR(rolling[b].end_age_s, 0.032 * (1.0 - middle / 479.0), 1e-12);
  }
  const std::vector<ShutterRows> fields =
      MakeShutterSchedule(Shutter(optics::Shutter::kInterlaced, 0.0, 0.02), 240, 4, 8);
  ASSERT_EQ(fields.size(), 2u);
  EXPECT_EQ(fields[0].field, 0);
  EXPECT_DOUBLE_EQ(fields[0].end_age_s, 0.02);
  EXPECT_EQ(fields[1].field, 1);
  EXPECT_DOUBLE_EQ(fields[1].end_age_s, 0.0);
  // A global exposure of 20 ms in 4 slices: their midpoints, 17.5 .. 2.5 ms before the stamp.
  const std::vector<ShutterRows> global = MakeShutterSchedule(Shutter(optics::Shutter::kGlobal, 0.02, 0.0), 240, 4, 8);
  ASSERT_EQ(global.size(), 1u);
  ASSERT_EQ(global[0].ages_s.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(global[0].ages_s[k], 0.02 - 0.005 * (static_cast<double>(k) + 0.5), 1e-15);
  }
}

TEST(ShutterSchedule, SensorRulesNameTheirKey) {
  EXPECT_EQ(optics::SensorModel::Validate(Shutter(optics::Shutter::kGlobal, 0.0, 0.01))->key, "sensor.readout_s");
  EXPECT_EQ(optics::SensorModel::Validate(Shutter(optics::Shutter::kRolling, 0.0, 0.0))->key, "sensor.readout_s");
  EXPECT_EQ(optics::SensorModel::Validate(Shutter(optics::Shutter::kInterlaced, 0.0, 1.5))->key, "sensor.readout_s");
  EXPECT_EQ(optics::SensorModel::Validate(Shutter(optics::Shutter::kGlobal, -0.01, 0.0))->key, "sensor.exposure_s");
  EXPECT_EQ(optics::SensorModel::Validate(Shutter(optics::Shutter::kGlobal, 2.0, 0.0))->key, "sensor.exposure_s");
  EXPECT_FALSE(optics::SensorModel::Validate(Shutter(optics::Shutter::kInterlaced, 0.02, 0.02)));
  for (optics::Shutter s : {optics::Shutter::kGlobal, optics::Shutter::kRolling, optics::Shutter::kInterlaced}) {
    EXPECT_EQ(optics::ShutterFromName(optics::ShutterName(s)), s);
  }
  EXPECT_FALSE(optics::ShutterFromName("progressive"));
}

// ---------------------------------------------------------------------------------------------
// The renderer.

// A downward perspective camera 2 m over a grey floor with a box; the ball (the one body)
// flies along +x at `speed` m/s and is at x = 0 at the stamp.
constexpr double kSpeed = 8.0;

scene::Scene FlyingBallScene(const optics::SensorModel& sensor) {
  scene::Scene s;
  s.world.primitives.push_back(Box("floor", Vec3(0, 0, -0.05), Vec3(6, 6, 0.1), {0.4f, 0.4f, 0.4f}));
  s.world.primitives.push_back(Box("box", Vec3(0.5, 0.3, 0.2), Vec3(0.4, 0.4, 0.4), {0.7f, 0.7f, 0.7f}));
  scene::Body ball;
  ball.name = "ball";
  ball.parts.push_back(Sphere("ball", Vec3(0, 0, 0), 0.11));
  s.bodies.push_back(ball);
  optics::PerspectiveCamera::Params p;
  p.image = {320, 240};
  p.pinhole = {250.0, 250.0, 159.5, 119.5};
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  world_T_sensor.translation() = Vec3(0, 0, 2.0);
  world_T_sensor.linear() = Eigen::AngleAxisd(core::kPi, Vec3::UnitX()).toRotationMatrix();
  scene::SceneCamera camera = StaticCamera(optics::Camera(optics::PerspectiveCamera(p)), world_T_sensor);
  camera.sensor = sensor;
  s.cameras.push_back(camera);
  return s;
}

Eigen::Isometry3d BallAt(double age_s) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Vec3(-kSpeed * age_s, -0.2, 0.3);
  return t;
}

Renderer::BodyPosesAt Flight() {
  return [](double age_s, std::vector<Eigen::Isometry3d>* poses) { (*poses)[0] = BallAt(age_s); };
}

// The sharp frame (an instantaneous global shutter) `age_s` before the stamp.
RenderOutputs Sharp(const RenderOptions& options, double age_s) {
  Renderer renderer(FlyingBallScene({}), options);
  RenderOutputs out;
  renderer.Render(0, {BallAt(age_s)}, &out);
  return out;
}

RenderOutputs Exposed(const optics::SensorModel& sensor, const RenderOptions& options, bool ids = false) {
  Renderer renderer(FlyingBallScene(sensor), options);
  RenderOutputs out;
  OutputSelection selection;
  selection.ids = ids;
  selection.distance = ids;
  renderer.RenderExposure(0, Flight(), &out, selection);
  return out;
}

// sRGB 8-bit -> linear, and back (the renderer's encoding, docs/rendering.md).
cv::Mat Linear(const cv::Mat& srgb8) {
  cv::Mat out(srgb8.size(), CV_32FC3);
  for (int v = 0; v < srgb8.rows; ++v) {
    for (int u = 0; u < srgb8.cols; ++u) {
      for (int c = 0; c < 3; ++c) {
        const double x = srgb8.at<cv::Vec3b>(v, u)[c] / 255.0;
        out.at<cv::Vec3f>(v, u)[c] =
            static_cast<float>(x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
      }
    }
  }
  return out;
}

double MaxDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double worst = 0.0;
  cv::minMaxLoc(d.reshape(1), nullptr, &worst);
  return worst;
}

// Where the ball's colour is: its centroid (pixels) and area, from the red-minus-blue channel.
struct Blob {
  double u = 0.0, v = 0.0, area = 0.0;
};
Blob BallBlob(const cv::Mat& colour) {
  Blob b;
  double sum = 0.0;
  for (int v = 0; v < colour.rows; ++v) {
    for (int u = 0; u < colour.cols; ++u) {
      const cv::Vec3b& p = colour.at<cv::Vec3b>(v, u);
      const double w = std::max(0, static_cast<int>(p[2]) - static_cast<int>(p[0]));
      sum += w;
      b.u += w * u;
      b.v += w * v;
      b.area += w > 40.0;
    }
  }
  b.u /= sum;
  b.v /= sum;
  return b;
}

// With nothing moving, a shutter's frame is the sharp frame: the sub-frames' rays add up to
// the same mean.
TEST(RenderShutter, AStillSceneRendersAsTheSharpFrame) {
  RenderOptions options;
  Renderer sharp(FlyingBallScene({}), options);
  RenderOutputs reference;
  sharp.Render(0, {BallAt(0.0)}, &reference);
  for (const optics::SensorModel& sensor :
       {Shutter(optics::Shutter::kGlobal, 0.02, 0.0), Shutter(optics::Shutter::kInterlaced, 0.01, 0.02),
        Shutter(optics::Shutter::kRolling, 0.01, 0.03)}) {
    Renderer renderer(FlyingBallScene(sensor), options);
    RenderOutputs out;
    renderer.RenderExposure(0, [](double, std::vector<Eigen::Isometry3d>* p) { (*p)[0] = BallAt(0.0); }, &out);
    EXPECT_LE(MaxDiff(out.colour, reference.colour), 1.0) << optics::ShutterName(sensor.shutter);
  }
}

// A sensor without temporal effects renders exactly as Render at the stamp.
TEST(RenderShutter, WithoutAnExposureTimeItIsTheOrdinaryRender) {
  optics::SensorModel sensor;
  sensor.noise_sigma = 2.0;
  Renderer a(FlyingBallScene(sensor)), b(FlyingBallScene(sensor));
  RenderOutputs x, y;
  a.Render(0, {BallAt(0.0)}, &x, {}, 7);
  b.RenderExposure(0, Flight(), &y, {}, 7);
  EXPECT_EQ(MaxDiff(x.colour, y.colour), 0.0);
  EXPECT_EQ(MaxDiff(x.ids, y.ids), 0.0);
}

// Motion blur with one ray per pixel: every sub-frame takes all rays, so the frame is the mean
// of the sharp frames at the four slices' midpoints (in linear light), within the 8-bit steps.
TEST(RenderShutter, MotionBlurIsTheMeanOfTheSharpFramesOverTheExposure) {
  RenderOptions options;
  options.supersampling = 1;
  options.motion_samples = 4;
  const double exposure = 0.02;
  const RenderOutputs blurred = Exposed(Shutter(optics::Shutter::kGlobal, exposure, 0.0), options);
  cv::Mat mean = cv::Mat::zeros(blurred.colour.size(), CV_32FC3);
  for (int k = 0; k < 4; ++k) mean += 0.25 * Linear(Sharp(options, exposure * (1.0 - (k + 0.5) / 4)).colour);
  const cv::Mat got = Linear(blurred.colour);
  // One 8-bit step of sRGB near black is 0.0003 in linear light, near white 0.009.
  cv::Mat d;
  cv::absdiff(got, mean, d);
  double worst = 0.0;
  cv::minMaxLoc(d.reshape(1), nullptr, &worst);
  EXPECT_LE(worst, 0.01);
  // And the blur is there: the ball is smeared over 8 m/s x 15 ms = 0.12 m, 17 px at 1.7 m.
  const Blob sharp = BallBlob(Sharp(options, 0.0).colour);
  const Blob smeared = BallBlob(blurred.colour);
  EXPECT_GT(smeared.area, 1.15 * sharp.area);
}

// With 2 x 2 rays and 4 slices each ray is seen at its own time, with 2 slices two rays each
// (distributed time sampling): the ball's centroid is the sharp frames' mean centroid.
TEST(RenderShutter, TimeSamplesDealtToRaysKeepTheCentroid) {
  for (int slices : {2, 4}) {
    RenderOptions options;
    options.motion_samples = slices;
    const double exposure = 0.02;
    const RenderOutputs dealt = Exposed(Shutter(optics::Shutter::kGlobal, exposure, 0.0), options);
    double u = 0.0, v = 0.0;
    for (int k = 0; k < slices; ++k) {
      const Blob b = BallBlob(Sharp(options, exposure * (1.0 - (k + 0.5) / slices)).colour);
      u += b.u / slices;
      v += b.v / slices;
    }
    const Blob got = BallBlob(dealt.colour);
    EXPECT_NEAR(got.u, u, 0.3) << slices;
    EXPECT_NEAR(got.v, v, 0.3) << slices;
    // The ball at the exposure's middle (10 ms back) is 20 px from where it is at the stamp.
    const Blob now = BallBlob(Sharp(options, 0.0).colour);
    EXPECT_GT(std::abs(got.u - now.u) + std::abs(got.v - now.v), 10.0) << slices;
  }
}

// Interlaced fields: the even rows are the sharp frame a field period back, the odd rows the
// sharp frame at the stamp, ids included.
TEST(RenderShutter, InterlacedFieldsAreTheSharpFramesAtTheirTimes) {
  RenderOptions options;
  const double field = 0.02;
  const RenderOutputs frame = Exposed(Shutter(optics::Shutter::kInterlaced, 0.0, field), options, true);
  const RenderOutputs even = Sharp(options, field), odd = Sharp(options, 0.0);
  double worst = 0.0;
  int id_mismatches = 0;
  for (int v = 0; v < frame.colour.rows; ++v) {
    const RenderOutputs& ref = v % 2 == 0 ? even : odd;
    worst = std::max(worst, MaxDiff(frame.colour.row(v), ref.colour.row(v)));
    for (int u = 0; u < frame.ids.cols; ++u) {
      id_mismatches += frame.ids.at<std::uint16_t>(v, u) != ref.ids.at<std::uint16_t>(v, u);
    }
  }
  EXPECT_LE(worst, 1.0);
  EXPECT_EQ(id_mismatches, 0);
  // The fields differ where the ball moved: 16 cm in 20 ms.
  EXPECT_GT(MaxDiff(even.colour, odd.colour), 100.0);
}

// A rolling shutter: each band of rows is the sharp frame at its band's read-out time.
TEST(RenderShutter, RollingShutterBandsAreTheSharpFramesAtTheirReadOut) {
  RenderOptions options;
  options.rolling_bands = 4;
  const double readout = 0.03;
  const optics::SensorModel sensor = Shutter(optics::Shutter::kRolling, 0.0, readout);
  const RenderOutputs frame = Exposed(sensor, options);
  for (const ShutterRows& band : MakeShutterSchedule(sensor, 240, 4, 4)) {
    const RenderOutputs ref = Sharp(options, band.end_age_s);
    const cv::Range rows(band.row_begin, band.row_end);
    EXPECT_LE(MaxDiff(frame.colour.rowRange(rows), ref.colour.rowRange(rows)), 1.0) << band.row_begin;
  }
}

// The same scene, seed and frame give the same bytes through the shutter, noise included.
TEST(RenderShutter, Deterministic) {
  optics::SensorModel sensor = Shutter(optics::Shutter::kInterlaced, 0.01, 0.02);
  sensor.noise_sigma = 2.0;
  sensor.blur_sigma = 0.7;
  RenderOutputs a = Exposed(sensor, {}), b = Exposed(sensor, {});
  EXPECT_EQ(MaxDiff(a.colour, b.colour), 0.0);
}

}  // namespace
}  // namespace omnisim::render
