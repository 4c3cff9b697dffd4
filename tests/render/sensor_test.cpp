// The sensor model (exposure, vignetting, blur, noise, 8-bit, IR filter, the colour-filter array
// and JPEG), determinism, the id legend, and the outputs' conventions.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "render_test_util.h"

namespace omnisim::render {
namespace {

using namespace testing;

// A perspective camera 2 m above a grey floor, looking down, with a lit box, an orange ball
// and an emissive disc (a lamp) in view.
scene::Scene TestScene(const optics::SensorModel& sensor) {
  scene::Scene s;
  s.world.primitives.push_back(Box("floor", Vec3(0, 0, -0.05), Vec3(6, 6, 0.1), {0.4f, 0.4f, 0.4f}));
  s.world.primitives.push_back(Box("box", Vec3(0.5, 0.3, 0.2), Vec3(0.4, 0.4, 0.4), {0.7f, 0.7f, 0.7f}));
  s.world.primitives.push_back(Sphere("ball", Vec3(-0.4, -0.3, 0.11), 0.11));
  scene::Primitive lamp;
  lamp.name = "lamp";
  lamp.shape = scene::Shape::kDisc;
  lamp.world_T_body.translation() = Vec3(-0.5, 0.5, 0.01);
  lamp.size = Vec3(0.12, 0.12, 0.0);
  lamp.material.colour = {1.0f, 0.95f, 0.85f};
  lamp.material.emission = 4.0f;
  s.world.primitives.push_back(lamp);
  scene::SceneCamera camera = DownwardCamera(320, 240, 250.0, 2.0);
  camera.sensor = sensor;
  s.cameras.push_back(camera);
  return s;
}

RenderOutputs RenderWith(const optics::SensorModel& sensor, const RenderOptions& options = {},
                         std::uint64_t frame = 0) {
  Renderer renderer(TestScene(sensor), options);
  RenderOutputs out;
  renderer.Render(0, {}, &out, {}, frame);
  return out;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

double MeanGrey(const cv::Mat& bgr, const cv::Rect& roi = {}) {
  cv::Mat grey;
  cv::cvtColor(roi.area() > 0 ? bgr(roi) : bgr, grey, cv::COLOR_BGR2GRAY);
  return cv::mean(grey)[0];
}

TEST(RenderSensor, OutputsHaveTheDocumentedTypesAndSizes) {
  const RenderOutputs out = RenderWith({});
  EXPECT_EQ(out.colour.type(), CV_8UC3);
  EXPECT_EQ(out.ids.type(), CV_16UC1);
  EXPECT_EQ(out.distance.type(), CV_32FC1);
  EXPECT_EQ(out.colour.size(), cv::Size(320, 240));
  // The floor under the camera is 2 m away along the optical axis.
  EXPECT_NEAR(out.distance.at<float>(120, 160), 2.0f, 0.002f);
}

TEST(RenderSensor, SameSceneSeedAndFrameGiveIdenticalBytes) {
  optics::SensorModel noisy;
  noisy.noise_sigma = 3.0;
  noisy.blur_sigma = 0.7;
  const RenderOutputs a = RenderWith(noisy);
  const RenderOutputs b = RenderWith(noisy);
  EXPECT_TRUE(SameBytes(a.colour, b.colour));
  EXPECT_TRUE(SameBytes(a.ids, b.ids));
  EXPECT_TRUE(SameBytes(a.distance, b.distance));
  // The same renderer, twice.
  Renderer renderer(TestScene(noisy));
  RenderOutputs c, d;
  renderer.Render(0, {}, &c, {}, 7);
  renderer.Render(0, {}, &d, {}, 7);
  EXPECT_TRUE(SameBytes(c.colour, d.colour));
  // Another frame or another seed draws other noise.
  RenderOutputs e;
  renderer.Render(0, {}, &e, {}, 8);
  EXPECT_FALSE(SameBytes(c.colour, e.colour));
  RenderOptions other_seed;
  other_seed.noise_seed = 99;
  EXPECT_FALSE(SameBytes(a.colour, RenderWith(noisy, other_seed).colour));
}

TEST(RenderSensor, NoiseHasTheConfiguredSigma) {
  const RenderOutputs clean = RenderWith({});
  optics::SensorModel noisy;
  noisy.noise_sigma = 4.0;
  const RenderOutputs frame_1 = RenderWith(noisy, {}, 1);
  const RenderOutputs frame_2 = RenderWith(noisy, {}, 2);
  EXPECT_FALSE(SameBytes(clean.colour, frame_1.colour));
  // Two frames' noise is independent: their difference has sigma sqrt(2) * 4 and mean 0 (the
  // lamp's saturated pixels aside, under 1 % of the image).
  cv::Mat a, b;
  frame_1.colour.convertTo(a, CV_32F);
  frame_2.colour.convertTo(b, CV_32F);
  cv::Scalar mean, sigma;
  cv::meanStdDev(b - a, mean, sigma);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(sigma[c], std::sqrt(2.0) * 4.0, 0.5) << "channel " << c;
    EXPECT_NEAR(mean[c], 0.0, 0.1) << "channel " << c;
  }
  // Against the clean image: within the half level of 8-bit rounding on average.
  clean.colour.convertTo(b, CV_32F);
  cv::meanStdDev(a - b, mean, sigma);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], 0.0, 0.55) << "channel " << c;
  // Sigma 0 is exactly off.
  optics::SensorModel zero;
  zero.noise_sigma = 0.0;
  EXPECT_TRUE(SameBytes(clean.colour, RenderWith(zero).colour));
}

TEST(RenderSensor, BlurSmoothsEdgesAndKeepsTheMean) {
  const RenderOutputs sharp = RenderWith({});
  optics::SensorModel blurred;
  blurred.blur_sigma = 1.5;
  const RenderOutputs soft = RenderWith(blurred);
  const auto gradient_energy = [](const cv::Mat& bgr) {
    cv::Mat grey, gx;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::Sobel(grey, gx, CV_32F, 1, 0);
    return cv::norm(gx, cv::NORM_L2SQR);
  };
  EXPECT_LT(gradient_energy(soft.colour), 0.6 * gradient_energy(sharp.colour));
  EXPECT_NEAR(MeanGrey(soft.colour), MeanGrey(sharp.colour), 1.5);
  // Ground truth is never blurred.
  EXPECT_TRUE(SameBytes(sharp.ids, soft.ids));
}

TEST(RenderSensor, PixelsWithoutARayStayBlackWithNoiseAndBlur) {
  scene::Scene s = TestScene({});
  s.cameras[0].camera = CameraFromFile("default_hyperbolic.yaml");
  s.cameras[0].sensor.noise_sigma = 5.0;
  s.cameras[0].sensor.blur_sigma = 1.0;
  Renderer renderer(s);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  EXPECT_EQ(out.colour.at<cv::Vec3b>(2, 2), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(out.colour.at<cv::Vec3b>(240, 10), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(out.ids.at<std::uint16_t>(2, 2), 0);
  EXPECT_EQ(out.distance.at<float>(2, 2), 0.0f);
  EXPECT_NE(out.colour.at<cv::Vec3b>(240, 100), cv::Vec3b(0, 0, 0));  // inside the rim
}

TEST(RenderSensor, ExposureAndVignettingScaleTheRadiance) {
  const RenderOutputs base = RenderWith({});
  optics::SensorModel brighter;
  brighter.exposure_ev = 1.0;
  EXPECT_GT(MeanGrey(RenderWith(brighter).colour), MeanGrey(base.colour) + 15.0);
  optics::SensorModel vignetted;
  vignetted.vignetting = 0.6;
  const RenderOutputs v = RenderWith(vignetted);
  const cv::Rect corner(0, 0, 30, 30), centre(145, 105, 30, 30);
  // The floor's corner loses about 1 - 0.6 * 0.9^2 of its radiance; the centre almost nothing.
  EXPECT_LT(MeanGrey(v.colour, corner), 0.8 * MeanGrey(base.colour, corner));
  EXPECT_GT(MeanGrey(v.colour, centre), 0.97 * MeanGrey(base.colour, centre));
}

// The 8-bit encoding against the sRGB curve. With no ambient light and no lamps, an emissive
// surface of colour g and emission 1 has radiance g. The atlas keeps sqrt(radiance) in 8 bits, so
// g = (k / 255)^2 comes back as exactly (k / 255)^2 for every k, and the pixel must be the exact
// sRGB encoding of it rounded to the nearest level: every level 0..255 is checked, each on its
// own patch of a 16 x 16 grid under a camera looking straight down.
TEST(RenderSensor, EightBitOutputIsTheSrgbCurveRoundedToTheNearestLevel) {
  scene::Scene s;
  s.world.illumination.ambient = 0.0f;
  s.world.illumination.directional.clear();
  constexpr double kCell = 0.1;
  for (int k = 0; k < 256; ++k) {
    const double x = (k % 16 - 7.5) * kCell, y = (k / 16 - 7.5) * kCell;
    const float g = static_cast<float>((k / 255.0) * (k / 255.0));
    scene::Primitive patch = Box("patch_" + std::to_string(k), Vec3(x, y, 0.005),
                                 Vec3(kCell, kCell, 0.01), {g, g, g});
    patch.material.emission = 1.0f;
    s.world.primitives.push_back(patch);
  }
  s.cameras.push_back(DownwardCamera(320, 320, 375.0, 2.0));
  const optics::Camera& camera = s.cameras.back().camera;
  const Eigen::Isometry3d world_T_sensor = s.cameras.back().parent_T_sensor;
  Renderer renderer(s);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  double worst = 0.0;
  for (int k = 0; k < 256; ++k) {
    const Vec3 centre((k % 16 - 7.5) * kCell, (k / 16 - 7.5) * kCell, 0.01);
    const auto px = camera.Project(world_T_sensor.inverse() * centre);
    ASSERT_TRUE(px.has_value());
    const cv::Vec3b bgr = out.colour.at<cv::Vec3b>(static_cast<int>(std::lround(px->y())),
                                                   static_cast<int>(std::lround(px->x())));
    const double c = (k / 255.0) * (k / 255.0);
    const double exact = 255.0 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055);
    for (int ch = 0; ch < 3; ++ch) {
      // Rounded to the nearest level: within half a level, and a hair more where the exact
      // value lies on a rounding boundary (the polynomial is within 1e-4 of a level).
      EXPECT_LE(std::abs(bgr[ch] - exact), 0.5 + 2e-4) << "k " << k << " channel " << ch;
      worst = std::max(worst, std::abs(bgr[ch] - exact));
    }
  }
  EXPECT_GT(worst, 0.4);  // the check is not vacuous: some levels do round by almost half
}

TEST(RenderSensor, IrFilterLeavesOnlyEmissiveSurfacesBright) {
  Renderer visible(TestScene({}));
  RenderOutputs out;
  visible.Render(0, {}, &out);
  optics::SensorModel ir;
  ir.ir_filter = true;
  Renderer infrared(TestScene(ir));
  RenderOutputs ir_out;
  infrared.Render(0, {}, &ir_out);
  const auto mean_of = [](const RenderOutputs& o, std::uint16_t id) {
    cv::Mat grey;
    cv::cvtColor(o.colour, grey, cv::COLOR_BGR2GRAY);
    return cv::mean(grey, o.ids == id)[0];
  };
  const std::uint16_t box = visible.legend().Id("box"), lamp = visible.legend().Id("lamp");
  EXPECT_GT(mean_of(out, box), 150.0);
  EXPECT_LT(mean_of(ir_out, box), 50.0);
  EXPECT_GT(mean_of(ir_out, lamp), 230.0);
}

TEST(RenderSensor, ShadingMakesTheBallNotOneFlatColour) {
  const RenderOutputs out = RenderWith({});
  cv::Mat grey;
  cv::cvtColor(out.colour, grey, cv::COLOR_BGR2GRAY);
  Renderer renderer(TestScene({}));
  cv::Scalar mean, sigma;
  cv::meanStdDev(grey, mean, sigma, out.ids == renderer.legend().Id("ball"));
  EXPECT_GT(sigma[0], 8.0);  // lit side, shadowed side, highlight
}

TEST(RenderSensor, EdgesAreAntiAliased) {
  // The ball's outline takes intermediate values between the ball and the floor.
  RenderOptions one;
  one.supersampling = 1;
  one.bilinear = false;
  const auto intermediate = [](const RenderOutputs& out) {
    cv::Mat grey;
    cv::cvtColor(out.colour, grey, cv::COLOR_BGR2GRAY);
    int n = 0;
    for (int v = 1; v + 1 < grey.rows; ++v) {
      for (int u = 1; u + 1 < grey.cols; ++u) {
        const int g = grey.at<std::uint8_t>(v, u);
        n += g != grey.at<std::uint8_t>(v, u - 1) && g != grey.at<std::uint8_t>(v, u + 1);
      }
    }
    return n;
  };
  EXPECT_GT(intermediate(RenderWith({})), intermediate(RenderWith({}, one)));
}

// The colour-filter array: each pixel keeps one channel and the image is demosaiced from the
// mosaic. Flat regions keep their colour; edges get the mosaic's colour fringes; every pixel of
// the 2x2 pattern holds exactly the ideal image's value in its own channel.
TEST(RenderSensor, BayerMosaicKeepsFlatColoursAndItsOwnChannelAndFringesEdges) {
  const RenderOutputs ideal = RenderWith({});
  for (const optics::BayerPattern pattern :
       {optics::BayerPattern::kRggb, optics::BayerPattern::kBggr, optics::BayerPattern::kGrbg, optics::BayerPattern::kGbrg}) {
    optics::SensorModel sensor;
    sensor.bayer = pattern;
    const RenderOutputs out = RenderWith(sensor);
    ASSERT_EQ(out.colour.size(), ideal.colour.size());
    EXPECT_TRUE(SameBytes(out.colour, RenderWith(sensor).colour)) << "deterministic";
    // The floor far from any edge: the same colour within a grey level.
    const cv::Rect flat(20, 200, 30, 30);
    cv::Mat diff;
    cv::absdiff(out.colour(flat), ideal.colour(flat), diff);
    double worst = 0.0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    EXPECT_LE(worst, 1.0) << optics::BayerPatternName(pattern);
    // Each photosite's own channel is the ideal one.
    const int own[4][4] = {{2, 1, 1, 0}, {0, 1, 1, 2}, {1, 2, 0, 1}, {1, 0, 2, 1}};
    const int k = static_cast<int>(pattern) - 1;
    int mismatches = 0;
    for (int i = 2; i < out.colour.rows - 2; ++i) {
      for (int j = 2; j < out.colour.cols - 2; ++j) {
        const int c = own[k][2 * (i % 2) + (j % 2)];
        mismatches += out.colour.at<cv::Vec3b>(i, j)[c] != ideal.colour.at<cv::Vec3b>(i, j)[c];
      }
    }
    EXPECT_EQ(mismatches, 0) << optics::BayerPatternName(pattern);
    // The ball's outline against the floor: interpolated colours differ from the ideal ones.
    cv::absdiff(out.colour, ideal.colour, diff);
    double edge = 0.0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &edge);
    EXPECT_GT(edge, 20.0) << optics::BayerPatternName(pattern);
  }
}

TEST(RenderSensor, JpegLosesMoreAtALowerQuality) {
  const RenderOutputs ideal = RenderWith({});
  double previous = 1e9;
  for (const int quality : {10, 50, 95}) {
    optics::SensorModel sensor;
    sensor.jpeg_quality = quality;
    const RenderOutputs out = RenderWith(sensor);
    EXPECT_TRUE(SameBytes(out.colour, RenderWith(sensor).colour)) << "deterministic";
    const double psnr = cv::PSNR(out.colour, ideal.colour);
    EXPECT_GT(psnr, 20.0) << quality;
    if (quality > 10) {
      EXPECT_GT(psnr, previous + 2.0) << quality;
    }
    previous = psnr;
  }
  optics::SensorModel bad;
  bad.jpeg_quality = 101;
  ASSERT_TRUE(optics::SensorModel::Validate(bad));
  EXPECT_EQ(optics::SensorModel::Validate(bad)->key, "sensor.jpeg_quality");
}

TEST(RenderLegend, NamesGetIdsInOrderAndJson) {
  IdLegend legend;
  EXPECT_EQ(legend.Add("carpet"), 1);
  EXPECT_EQ(legend.Add("post_1"), 2);
  EXPECT_EQ(legend.Add("carpet"), 1);
  EXPECT_EQ(legend.Id("post_1"), 2);
  EXPECT_EQ(legend.Id("nothing"), IdLegend::kNone);
  EXPECT_EQ(legend.Name(0), "none");
  EXPECT_EQ(legend.Name(2), "post_1");
  EXPECT_THROW(legend.Name(3), std::out_of_range);
  EXPECT_EQ(legend.ToJson(),
            "{\n  \"none\": 0,\n  \"ids\": {\n    \"1\": \"carpet\",\n    \"2\": \"post_1\"\n  }\n}\n");
}

TEST(RenderLegend, BodyPartsTakeTheirNamesAndMountedCamerasHideTheirOwnMirror) {
  scene::Scene s;
  s.world.primitives.push_back(Box("floor", Vec3(0, 0, -0.05), Vec3(10, 10, 0.1)));
  scene::Body robot;
  robot.name = "robot_1";
  scene::Primitive body = Box("", Vec3(0, 0, 0.25), Vec3(0.4, 0.4, 0.5), {0.1f, 0.1f, 0.1f});
  scene::Primitive mirror = Sphere("", Vec3(0, 0, 0.8), 0.03, {0.8f, 0.8f, 0.8f});
  mirror.self_view = false;
  robot.parts = {body, mirror};
  scene::Body other = robot;
  other.name = "robot_2";
  other.world_T_body.translation() = Vec3(1.5, 0, 0);
  s.bodies = {robot, other};
  optics::Camera camera = CameraFromFile("default_hyperbolic.yaml");
  // Just above robot_1's mirror sphere's centre: inside it, were it drawn.
  s.cameras.push_back({"omni", "", camera, {}, "robot_1", Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.8))});
  Renderer renderer(s);
  EXPECT_EQ(renderer.legend().Name(1), "floor");
  EXPECT_EQ(renderer.legend().Id("robot_1"), 2);
  EXPECT_EQ(renderer.legend().Id("robot_2"), 3);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  EXPECT_GT(FindBlob(out.ids, 2).pixels, 1000);  // its own body below the mirror
  EXPECT_GT(FindBlob(out.ids, 3).pixels, 50);    // the other robot
  // Moving the bodies moves what the mounted camera sees: robot_2 farther away looks smaller.
  std::vector<Eigen::Isometry3d> poses = {robot.world_T_body, other.world_T_body};
  poses[1].translation().x() = 3.0;
  RenderOutputs far;
  renderer.Render(0, poses, &far);
  EXPECT_LT(FindBlob(far.ids, 3).pixels, FindBlob(out.ids, 3).pixels);
  EXPECT_THROW(renderer.Render(0, {robot.world_T_body}, &far), std::invalid_argument);
  EXPECT_THROW(renderer.Render(1, {}, &far), std::invalid_argument);
}

TEST(RenderOptionsRules, InvalidOptionsAreRejectedWithTheRule) {
  RenderOptions o;
  EXPECT_FALSE(o.Validate().has_value());
  o.supersampling = 0;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->key, "supersampling");
  EXPECT_THROW(Renderer(TestScene({}), o), std::invalid_argument);
  o = RenderOptions{};
  o.face_bands = 9;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->key, "face_bands");
}

TEST(RenderContext, ReportsTheGlRenderer) {
  Renderer renderer(TestScene({}));
  EXPECT_NE(renderer.gl_version().find("4.5"), std::string::npos) << renderer.gl_version();
  EXPECT_FALSE(renderer.gl_renderer().empty());
}


// A renderer's first frame is rendered as every later one: creating the GL targets on the first
// frame once unbound the surface-variation texture, and the first frame came out without it
// (up to 42 grey levels off on the carpet).
TEST(RenderSensor, TheFirstFrameIsRenderedAsEveryLaterOne) {
  for (const char* file : {"default_hyperbolic.yaml", "sun2004_conical.yaml", "gamallo_fisheye.yaml",
                           "stuttgart_front.yaml"}) {
    scene::Scene s;
    s.world.primitives.push_back(Box("floor", Vec3(0, 0, -0.05), Vec3(6, 6, 0.1), {0.4f, 0.4f, 0.4f}));
    s.world.primitives.back().material.variation = 0.3f;
    s.world.primitives.push_back(Box("box", Vec3(0.9, 0.3, 0.2), Vec3(0.4, 0.4, 0.4), {0.7f, 0.7f, 0.7f}));
    s.world.primitives.back().material.variation = 0.3f;
    s.cameras.push_back(StaticCamera(CameraFromFile(file), SomePose()));
    Renderer renderer(s);
    RenderOutputs first, second;
    renderer.Render(0, {}, &first);
    renderer.Render(0, {}, &second);
    EXPECT_TRUE(SameBytes(first.colour, second.colour)) << file;
  }
}

// The shade variation varies over a wall's surface, up it as much as along it: the noise was
// once looked up at world (x, y) on every surface, constant up a wall, which showed vertical
// streaks. A perspective camera looks straight at a wall 3 m away (2.4 m x 1.8 m of it in view,
// lit evenly: a flat face under directional light); the grey levels' spread down each column
// and along each row must be alike (before the fix: 0 down, 3.2 along).
TEST(RenderSensor, ShadeVariationVariesUpAWallAsMuchAsAlongIt) {
  scene::Scene s;
  s.world.primitives.push_back(Box("wall", Vec3(3.05, 0, 1.0), Vec3(0.1, 8.0, 6.0), {0.6f, 0.6f, 0.6f}));
  s.world.primitives.back().material.variation = 0.3f;
  optics::PerspectiveCamera::Params p;
  p.image = {320, 240};
  p.pinhole = {400.0, 400.0, 159.5, 119.5};
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  world_T_sensor.translation() = Vec3(0, 0, 1.0);
  Eigen::Matrix3d r;  // sensor x: world -y, sensor y (image down): world -z, optical axis: +x
  r.col(0) = Vec3(0, -1, 0);
  r.col(1) = Vec3(0, 0, -1);
  r.col(2) = Vec3(1, 0, 0);
  world_T_sensor.linear() = r;
  s.cameras.push_back(StaticCamera(optics::Camera(optics::PerspectiveCamera(p)), world_T_sensor));
  Renderer renderer(s);
  RenderOutputs out;
  renderer.Render(0, {}, &out);
  cv::Mat grey;
  cv::cvtColor(out.colour, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey, CV_64F);
  // Mean over columns of the spread down each column, and over rows of the spread along each.
  double down = 0.0, along = 0.0;
  for (int c = 0; c < grey.cols; ++c) {
    cv::Scalar mean, sd;
    cv::meanStdDev(grey.col(c), mean, sd);
    down += sd[0] / grey.cols;
  }
  for (int r0 = 0; r0 < grey.rows; ++r0) {
    cv::Scalar mean, sd;
    cv::meanStdDev(grey.row(r0), mean, sd);
    along += sd[0] / grey.rows;
  }
  EXPECT_GT(along, 2.0) << down;  // the variation shows (30 % of the shade)
  EXPECT_GT(down, 0.5 * along) << along;  // and as much up the wall as along it
  EXPECT_LT(down, 2.0 * along) << along;
}


// Auto-exposure: a camera three stops under-exposed meters its frames and brightens until their
// mean is the target level; without it the frames stay dark. The gain amplifies the noise.
TEST(RenderSensor, AutoExposureBringsTheMeanToItsTargetAndItsGainAmplifiesTheNoise) {
  const auto mean_level = [](const cv::Mat& colour) {
    // The mean 8-bit luminance of the linear light, back to a level (the meter's own measure).
    double sum = 0.0;
    for (int v = 0; v < colour.rows; ++v) {
      for (int u = 0; u < colour.cols; ++u) {
        const cv::Vec3b& p = colour.at<cv::Vec3b>(v, u);
        double y = 0.0;
        const double w[3] = {0.0722, 0.7152, 0.2126};
        for (int c = 0; c < 3; ++c) {
          const double x = p[c] / 255.0;
          y += w[c] * (x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
        }
        sum += y;
      }
    }
    const double m = sum / static_cast<double>(colour.total());
    return 255.0 * (m <= 0.0031308 ? 12.92 * m : 1.055 * std::pow(m, 1.0 / 2.4) - 0.055);
  };
  optics::SensorModel dark;
  dark.exposure_ev = -3.0;
  optics::SensorModel metered = dark;
  metered.auto_exposure = true;
  metered.ae_target_level = 118.0;
  metered.ae_speed = 0.5;
  Renderer fixed(TestScene(dark)), automatic(TestScene(metered));
  RenderOutputs a, b;
  std::vector<double> levels;
  for (int frame = 0; frame < 12; ++frame) {
    fixed.Render(0, {}, &a, {}, static_cast<std::uint64_t>(frame));
    automatic.Render(0, {}, &b, {}, static_cast<std::uint64_t>(frame));
    levels.push_back(mean_level(b.colour));
  }
  EXPECT_EQ(fixed.auto_exposure_ev(0), 0.0);
  EXPECT_LT(mean_level(a.colour), 75.0);        // three stops under: dark
  EXPECT_NEAR(levels.front(), mean_level(a.colour), 0.5);  // the first frame is not corrected yet
  EXPECT_NEAR(levels.back(), 118.0, 6.0);      // the last ones are (clipping: within 6 levels)
  EXPECT_GT(automatic.auto_exposure_ev(0), 1.0);
  EXPECT_LE(automatic.auto_exposure_ev(0), 4.0);
  // The noise: the same sensor with 2 levels of noise, metered or not: the difference of two
  // late frames (other noise, the same light) on the floor.
  const auto floor_noise = [](optics::SensorModel sensor) {
    sensor.noise_sigma = 2.0;
    Renderer renderer(TestScene(sensor));
    RenderOutputs out;
    cv::Mat previous;
    for (int frame = 0; frame < 12; ++frame) {
      renderer.Render(0, {}, &out, {}, static_cast<std::uint64_t>(frame));
      if (frame == 10) previous = out.colour.clone();
    }
    const cv::Rect floor(20, 200, 30, 30);
    cv::Mat now, before;
    out.colour(floor).convertTo(now, CV_64F);
    previous(floor).convertTo(before, CV_64F);
    const cv::Mat d = now - before;
    cv::Scalar mean, stddev;
    cv::meanStdDev(d.reshape(1), mean, stddev);
    return stddev[0] / std::sqrt(2.0);
  };
  EXPECT_GT(floor_noise(metered), 1.8 * floor_noise(dark));
}

// Auto-exposure darkens an over-exposed camera too, within its ae_max_ev.
TEST(RenderSensor, AutoExposureDarkensWithinItsRange) {
  optics::SensorModel bright;
  bright.exposure_ev = 3.0;
  bright.auto_exposure = true;
  bright.ae_max_ev = 1.5;
  bright.ae_speed = 1.0;
  Renderer renderer(TestScene(bright));
  RenderOutputs out;
  for (int frame = 0; frame < 8; ++frame) renderer.Render(0, {}, &out, {}, static_cast<std::uint64_t>(frame));
  EXPECT_DOUBLE_EQ(renderer.auto_exposure_ev(0), -1.5);
  EXPECT_EQ(optics::SensorModel::Validate([] {
              optics::SensorModel s;
              s.ae_speed = 0.0;
              return s;
            }())->key,
            "sensor.ae_speed");
}


// Bloom: the lamp (emission 4, saturated) glows beyond its outline; its core stays saturated,
// and the image away from it is unchanged.
TEST(RenderSensor, BloomSpreadsTheLightAboveSaturationIntoAHalo) {
  const RenderOutputs ideal = RenderWith({});
  optics::SensorModel sensor;
  sensor.bloom = 0.3;
  sensor.bloom_sigma_px = 4.0;
  const RenderOutputs bloomed = RenderWith(sensor);
  cv::Mat ideal_grey, bloomed_grey;
  cv::cvtColor(ideal.colour, ideal_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bloomed.colour, bloomed_grey, cv::COLOR_BGR2GRAY);
  // The lamp: the ideal image's saturated pixels.
  const cv::Mat lamp = ideal_grey >= 250;
  ASSERT_GT(cv::countNonZero(lamp), 50);
  // Its halo: a ring 2 to 6 px outside it, brighter by more than 10 levels on average.
  cv::Mat near, far;
  cv::dilate(lamp, near, cv::getStructuringElement(cv::MORPH_ELLIPSE, {13, 13}));
  cv::Mat inner;
  cv::dilate(lamp, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  const cv::Mat ring = near & ~inner;
  cv::Mat gain;
  cv::subtract(bloomed_grey, ideal_grey, gain, cv::noArray(), CV_32F);
  EXPECT_GT(cv::mean(gain, ring)[0], 10.0);
  // The core stays saturated.
  EXPECT_GE(cv::mean(bloomed_grey, lamp)[0], 250.0);
  // 30 px away nothing changes beyond a level.
  cv::dilate(lamp, far, cv::getStructuringElement(cv::MORPH_ELLIPSE, {61, 61}));
  cv::Mat diff;
  cv::absdiff(bloomed.colour, ideal.colour, diff);
  double worst = 0.0;
  cv::Mat away;
  cv::cvtColor(diff, away, cv::COLOR_BGR2GRAY);
  away.setTo(0, far);
  cv::minMaxLoc(away, nullptr, &worst);
  EXPECT_LE(worst, 1.0);
}

}  // namespace
}  // namespace omnisim::render
