// BallDetector on synthetic images: an anti-aliased orange disc (cv::circle, LINE_AA, a centre
// and radius at 1/256 px through the shift bits) on green, whole, cut by the image border or a
// rim mask, occluded by a black box, too small; the stuttgart cameras' masks and base points.
#include "omnisim/vision/ball_detector.h"

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "omnisim/config/camera_file.h"
#include "omnisim/core/math.h"
#include "omnisim/core/random.h"

namespace omnisim::vision {
namespace {

const cv::Scalar kGreen(40, 150, 50);    // BGR: the carpet
const cv::Scalar kOrange(20, 120, 250);  // BGR: the ball
const cv::Scalar kBlack(25, 25, 25);     // BGR: a robot

const ColourLut& Lut() {
  static const ColourLut lut = [] {
    ColourThresholds t;
    t.classes = {{ColourClass::kBall, {10.0, 50.0, 0.2, 0.85, 0.5, 1.0}},
                 {ColourClass::kCarpet, {90.0, 160.0, 0.15, 0.7, 0.3, 1.0}},
                 {ColourClass::kRobot, {0.0, 360.0, 0.0, 0.16, 0.0, 1.0}}};
    return ColourLut(t);
  }();
  return lut;
}

constexpr int kShift = 8;  // cv::circle's fractional bits: 1/256 px

cv::Point Fixed(double u, double v) {
  return {static_cast<int>(std::lround(u * (1 << kShift))), static_cast<int>(std::lround(v * (1 << kShift)))};
}

cv::Mat Field(int width = 640, int height = 480) { return cv::Mat(height, width, CV_8UC3, kGreen); }

void DrawBall(cv::Mat* image, double u, double v, double radius) {
  cv::circle(*image, Fixed(u, v), static_cast<int>(std::lround(radius * (1 << kShift))), kOrange, cv::FILLED,
             cv::LINE_AA, kShift);
}

// The radius of the disc cv::circle draws: its anti-aliased coverage is a disc about 0.6 px
// wider than asked for (sum of coverage = pi r^2), so the drawn outline is the truth.
double DrawnRadius(double radius) {
  const int size = static_cast<int>(2.0 * radius) + 8;
  cv::Mat coverage = cv::Mat::zeros(size, size, CV_8UC1);
  cv::circle(coverage, Fixed(0.5 * size + 0.3, 0.5 * size + 0.2), static_cast<int>(std::lround(radius * (1 << kShift))),
             255, cv::FILLED, cv::LINE_AA, kShift);
  return std::sqrt(cv::sum(coverage)[0] / 255.0 / core::kPi);
}

void AddNoise(cv::Mat* image, double sigma, std::uint64_t seed) {
  core::Rng rng(seed);
  for (int i = 0; i < image->rows; ++i) {
    auto* row = image->ptr<cv::Vec3b>(i);
    for (int j = 0; j < image->cols * 3; ++j) {
      std::uint8_t& value = reinterpret_cast<std::uint8_t*>(row)[j];
      value = cv::saturate_cast<std::uint8_t>(value + sigma * rng.Normal());
    }
  }
}

// cv::circle mixes the 8-bit values, not linear light.
BallDetectorOptions Options() {
  BallDetectorOptions o;
  o.srgb = false;
  return o;
}

BallDetections Detect(const cv::Mat& image, BallImageGeometry geometry = {}) {
  return BallDetector(std::move(geometry), Options()).Detect(image, Lut());
}

void ExpectFinite(const BallCandidate& b) {
  for (double v : {b.centre.x(), b.centre.y(), b.radius_px, b.base.x(), b.base.y(), b.arc_fraction, b.rms_px}) {
    EXPECT_TRUE(std::isfinite(v));
  }
}

// Sub-pixel centres over the pixel grid's phases (an n x n pattern of offsets).
std::vector<Eigen::Vector2d> Centres(double u0, double v0, int n = 7) {
  std::vector<Eigen::Vector2d> centres;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) centres.emplace_back(u0 + a * 0.96 / n + 0.5 * b, v0 + b * 0.98 / n + 0.03 * a);
  }
  return centres;
}

TEST(BallDetector, WholeBallCentreAndRadiusSubPixel) {
  const double drawn = DrawnRadius(15.0);
  EXPECT_NEAR(drawn, 15.6, 0.1);
  double worst_centre = 0.0, worst_radius = 0.0;
  for (const Eigen::Vector2d& c : Centres(300.0, 200.0)) {
    cv::Mat image = Field();
    DrawBall(&image, c.x(), c.y(), 15.0);
    const BallDetections d = Detect(image);
    ASSERT_EQ(d.balls.size(), 1u);
    const BallCandidate& b = d.balls.front();
    ExpectFinite(b);
    worst_centre = std::max(worst_centre, (b.centre - c).norm());
    worst_radius = std::max(worst_radius, std::abs(b.radius_px - drawn));
    EXPECT_FALSE(b.cut);
    EXPECT_FALSE(b.occluded);
    EXPECT_GT(b.arc_fraction, 0.97);
    EXPECT_LT(b.rms_px, 0.15);
    EXPECT_NEAR(b.pixel_count, core::kPi * drawn * drawn, core::kPi * drawn);  // +- half a pixel of outline
    EXPECT_NEAR((b.base - Eigen::Vector2d(b.centre.x(), b.centre.y() + b.radius_px)).norm(), 0.0, 1e-12);
  }
  EXPECT_LT(worst_centre, 0.1) << "px, 15 px ball";
  EXPECT_LT(worst_radius, 0.1) << "px, 15 px ball";
}

TEST(BallDetector, NoisyBallsOfSeveralSizes) {
  std::uint64_t seed = 1;
  for (double radius : {4.0, 8.0, 15.0, 40.0, 90.0}) {
    const double drawn = DrawnRadius(radius);
    double worst_centre = 0.0, worst_radius = 0.0;
    for (const Eigen::Vector2d& c : Centres(120.0, 120.0, 4)) {
      cv::Mat image = Field(240, 240);
      DrawBall(&image, c.x(), c.y(), radius);
      AddNoise(&image, 2.5, seed++);
      const BallDetections d = Detect(image);
      ASSERT_EQ(d.balls.size(), 1u) << "radius " << radius;
      worst_centre = std::max(worst_centre, (d.balls.front().centre - c).norm());
      worst_radius = std::max(worst_radius, std::abs(d.balls.front().radius_px - drawn));
    }
    // 2.5 grey levels of noise: 0.25 px for the 4 px ball, 0.15 px from 8 px up.
    EXPECT_LT(worst_centre, radius < 5.0 ? 0.25 : 0.15) << "radius " << radius;
    EXPECT_LT(worst_radius, radius < 5.0 ? 0.25 : 0.15) << "radius " << radius;
  }
}

// One ball, cut, fitted from its arc: centre and radius within `tolerance` px of the drawn disc.
const BallCandidate& ExpectCutBall(const BallDetections& d, const Eigen::Vector2d& centre, double radius,
                                   double tolerance) {
  EXPECT_EQ(d.balls.size(), 1u);
  static const BallCandidate none;
  if (d.balls.empty()) return none;
  const BallCandidate& b = d.balls.front();
  EXPECT_LT((b.centre - centre).norm(), tolerance);
  EXPECT_NEAR(b.radius_px, DrawnRadius(radius), tolerance);
  EXPECT_TRUE(b.cut);
  EXPECT_GT(b.cut_points, 0);
  return b;
}

TEST(BallDetector, BallCutByTheImageBorderIsFittedFromItsArc) {
  // Centres 6 px inside the left border and 8 px above the bottom one: about 63 % and 67 % of
  // the outline is visible.
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(6.0, 240.3), Eigen::Vector2d(320.4, 471.0)}) {
    cv::Mat image = Field();
    DrawBall(&image, c.x(), c.y(), 15.0);
    const BallDetections d = Detect(image);
    const BallCandidate& b = ExpectCutBall(d, c, 15.0, 0.2);
    EXPECT_GT(b.arc_fraction, 0.5);
    EXPECT_LT(b.arc_fraction, 0.75);
  }
}

TEST(BallDetector, BallMostlyOutsideTheImageIsNotSeen) {
  // Centre 10 px outside the left border: a quarter of the outline shows, under min_arc_fraction.
  cv::Mat image = Field();
  DrawBall(&image, -10.0, 240.0, 15.0);
  const BallDetections d = Detect(image);
  EXPECT_TRUE(d.balls.empty());
  EXPECT_EQ(d.too_small + d.too_few_points + d.short_arc + d.bad_fit, 1);
}

TEST(BallDetector, BallCutByTheRimMaskIsFittedFromItsArc) {
  const Eigen::Vector2d image_centre(319.5, 239.5);
  BallImageGeometry geometry;
  geometry.valid = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::circle(geometry.valid, Fixed(image_centre.x(), image_centre.y()), 160 << kShift, 255, cv::FILLED, cv::LINE_8,
             kShift);
  geometry.base = BallImageGeometry::Base::kTowardsImageCentre;
  geometry.image_centre = image_centre;
  // Outside the rim the omni image is black, as the renderer draws it.
  const auto rim_image = [&](const Eigen::Vector2d& c) {
    cv::Mat image = Field();
    DrawBall(&image, c.x(), c.y(), 12.0);
    image.setTo(cv::Scalar(0, 0, 0), geometry.valid == 0);
    return image;
  };
  // On the rim at 35 degrees: about half the ball is inside.
  const Eigen::Vector2d on_rim = image_centre + 158.0 * Eigen::Vector2d(std::cos(0.61), std::sin(0.61));
  const BallDetections d = Detect(rim_image(on_rim), geometry);
  const BallCandidate& b = ExpectCutBall(d, on_rim, 12.0, 0.3);
  EXPECT_LT(b.arc_fraction, 0.6);
  // The base point: on the circle, towards the image centre.
  const Eigen::Vector2d towards = (image_centre - b.centre).normalized();
  EXPECT_NEAR((b.base - (b.centre + b.radius_px * towards)).norm(), 0.0, 1e-9);

  // Further out only a sliver shows: not seen.
  const Eigen::Vector2d beyond = image_centre + 168.0 * Eigen::Vector2d(std::cos(0.61), std::sin(0.61));
  EXPECT_TRUE(Detect(rim_image(beyond), geometry).balls.empty());
}

TEST(BallDetector, OccludedBallIsFittedFromItsVisibleArc) {
  // A black box over the right 30 % of the disc's area: the chord 4.0 px right of the centre.
  double worst = 0.0;
  for (const Eigen::Vector2d& c : Centres(300.0, 200.0)) {
    cv::Mat image = Field();
    DrawBall(&image, c.x(), c.y(), 15.0);
    cv::rectangle(image, Fixed(c.x() + 4.0, c.y() - 40.0), Fixed(c.x() + 60.0, c.y() + 40.0), kBlack, cv::FILLED,
                  cv::LINE_AA, kShift);
    const BallDetections d = Detect(image);
    ASSERT_EQ(d.balls.size(), 1u);
    const BallCandidate& b = d.balls.front();
    worst = std::max(worst, (b.centre - c).norm());
    EXPECT_NEAR(b.radius_px, DrawnRadius(15.0), 0.2);
    EXPECT_TRUE(b.occluded);
    EXPECT_FALSE(b.cut);
    EXPECT_GT(b.dropped_points, 15);
    // 211 of 360 degrees show; the points next to the occluder are not used either.
    EXPECT_GT(b.arc_fraction, 0.45);
    EXPECT_LT(b.arc_fraction, 0.6);
  }
  EXPECT_LT(worst, 0.2) << "px, 15 px ball, 30 % occluded";
}

TEST(BallDetector, TinyThinOrEmptyIsNotSeen) {
  EXPECT_TRUE(Detect(Field()).balls.empty());
  cv::Mat black(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_TRUE(Detect(black).balls.empty());

  cv::Mat tiny = Field();
  DrawBall(&tiny, 100.3, 100.6, 2.0);
  const BallDetections t = Detect(tiny);
  EXPECT_TRUE(t.balls.empty());

  cv::Mat line = Field();
  cv::line(line, {50, 300}, {400, 310}, kOrange, 2);
  const BallDetections l = Detect(line);
  EXPECT_TRUE(l.balls.empty());
  EXPECT_GE(l.too_small + l.too_few_points + l.short_arc + l.bad_fit, 1);

  // The whole image in ball colour: every outline pixel is on the border.
  const BallDetections all = Detect(cv::Mat(480, 640, CV_8UC3, kOrange));
  EXPECT_TRUE(all.balls.empty());
  EXPECT_EQ(all.too_few_points, 1);

  // A square of ball colour is no circle.
  cv::Mat square = Field();
  cv::rectangle(square, {200, 200}, {240, 240}, kOrange, cv::FILLED);
  EXPECT_TRUE(Detect(square).balls.empty());
}

TEST(BallDetector, SeveralBallsLargestFirst) {
  cv::Mat image = Field();
  DrawBall(&image, 100.2, 100.7, 10.0);
  DrawBall(&image, 400.6, 300.1, 25.0);
  const BallDetections d = Detect(image);
  ASSERT_EQ(d.balls.size(), 2u);
  EXPECT_LT((d.balls[0].centre - Eigen::Vector2d(400.6, 300.1)).norm(), 0.1);
  EXPECT_LT((d.balls[1].centre - Eigen::Vector2d(100.2, 100.7)).norm(), 0.1);
}

TEST(BallDetector, Deterministic) {
  cv::Mat image = Field();
  DrawBall(&image, 200.37, 150.81, 13.3);
  AddNoise(&image, 2.5, 7);
  const BallDetections a = Detect(image), b = Detect(image);
  ASSERT_EQ(a.balls.size(), 1u);
  ASSERT_EQ(b.balls.size(), 1u);
  EXPECT_EQ(a.balls[0].centre, b.balls[0].centre);
  EXPECT_EQ(a.balls[0].radius_px, b.balls[0].radius_px);
  EXPECT_EQ(a.balls[0].boundary_points, b.balls[0].boundary_points);
}

TEST(BallDetector, GeometryFromTheStuttgartCameras) {
  const optics::Camera omni = config::LoadCameraFile(OMNISIM_SOURCE_DIR "/cameras/stuttgart_omni.yaml");
  const BallImageGeometry g = BallImageGeometry::FromCamera(omni);
  ASSERT_EQ(g.valid.size(), cv::Size(640, 480));
  EXPECT_EQ(g.base, BallImageGeometry::Base::kTowardsImageCentre);
  EXPECT_EQ(g.image_centre, Eigen::Vector2d(319.5, 239.5));
  // The rim: about 160 px from the centre; the blind centre shows nothing.
  EXPECT_TRUE(g.valid.at<std::uint8_t>(240, 319 + 150));
  EXPECT_FALSE(g.valid.at<std::uint8_t>(240, 319 + 170));
  EXPECT_FALSE(g.valid.at<std::uint8_t>(240, 320));
  EXPECT_FALSE(g.valid.at<std::uint8_t>(0, 0));

  const optics::Camera front = config::LoadCameraFile(OMNISIM_SOURCE_DIR "/cameras/stuttgart_front.yaml");
  const BallImageGeometry f = BallImageGeometry::FromCamera(front);
  EXPECT_EQ(f.base, BallImageGeometry::Base::kLowestPoint);
  EXPECT_TRUE(f.valid.empty());  // every pixel has a ray
}

TEST(BallDetector, OptionsAndInputsAreChecked) {
  EXPECT_FALSE(BallDetectorOptions{}.Validate().has_value());
  // Each broken rule is named by its key.
  const std::vector<std::pair<std::string, std::function<void(BallDetectorOptions*)>>> broken = {
      {"seed_step_px", [](BallDetectorOptions* o) { o->seed_step_px = 0; }},
      {"max_radius_px", [](BallDetectorOptions* o) { o->max_radius_px = 2.0; }},
      {"min_arc_fraction", [](BallDetectorOptions* o) { o->min_arc_fraction = 0.0; }},
      {"profile_half_width_px", [](BallDetectorOptions* o) { o->profile_half_width_px = 0.5; }},
      {"min_boundary_points", [](BallDetectorOptions* o) { o->min_boundary_points = 2; }},
      {"max_outside_share", [](BallDetectorOptions* o) { o->max_outside_share = 0.0; }},
      {"max_edge_points", [](BallDetectorOptions* o) { o->max_edge_points = 5; }},
  };
  for (const auto& [key, change] : broken) {
    BallDetectorOptions o;
    change(&o);
    const auto error = o.Validate();
    ASSERT_TRUE(error.has_value()) << key;
    EXPECT_EQ(error->key, key);
    EXPECT_THROW(BallDetector({}, o), std::invalid_argument) << key;
  }

  BallImageGeometry g;
  g.valid = cv::Mat::ones(240, 320, CV_8UC1);
  const BallDetector detector(g, {});
  EXPECT_THROW(detector.Detect(Field(), Lut()), std::invalid_argument);  // 640 x 480 against 320 x 240
  EXPECT_THROW(detector.Detect(cv::Mat::zeros(240, 320, CV_8UC1), Lut()), std::invalid_argument);
}

}  // namespace
}  // namespace omnisim::vision
