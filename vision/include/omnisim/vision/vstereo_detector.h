// Omni-directional vertical stereo (seed 002, Secs. 2, 3): what one omni image of the coaxial
// pair shows, from pixels only, and the radial epipolar matching of the two images.
//
// Per image (VStereoDetector::Detect), with the colour classes learned from rendered labelled
// frames (colours/vstereo.yaml, `omnisim learn-colours --objects vertical_stereo`):
//   posts  one per post class (red a, green b, blue c, yellow d): the largest blob of that class
//          above `post_min_elevation_deg` (the green post shares the carpet's hue; the carpet
//          never shows above the horizon). Its bearing is the azimuth of its centre line: each
//          pixel near the blob gets the post's share alpha in [0, 1] of its colour (in linear
//          light, between the blob's mean colour and the mean colour of the ring round it, so
//          anti-aliased edge pixels count in part), and the bearing is the direction of the sum
//          of alpha * solid angle * the pixel's unit ray, projected on the horizontal plane: a
//          vertical post's band is symmetric about its bearing at every elevation, so this is
//          exact up to the edge model. The rays come from the camera model (Unproject), so
//          non-square pixels (fx != fy) need no care. A post reaching the rim is still seen
//          (the rim is a line of constant elevation and cuts the band symmetrically).
//   blobs  the balls (class `ball`): vision::BallDetector's sub-pixel circle on the viewing
//          sphere (ball_detector.h), then re-measured from the silhouette's moments
//          (BallMomentOptions), then fitted by the camera model to its pixels' colour share
//          (BallModelOptions), which gives the unit ray to the ball's centre and its angular
//          radius; far balls too small or too mixed for the ball detector are seeded from the
//          ball class with a lower saturation floor and kept when the model explains them; a
//          ball cut by the rim or the blind centre is reported, not seen.
//   obstacles  optional (obstacle_classes, e.g. `robot`): each blob's foot, its lowest point at
//          its mean azimuth, and its azimuth extent, a blob split where its foot steps (two
//          bodies side by side); matched and triangulated like the balls.
// A blob or post whose azimuth extent meets a blocked sector (the support pillar of Sec. 3,
// which hides a sector of the lower image) is reported, not seen (the pillar itself has no post
// or ball colour; a ball it hides in part is fitted from its visible arc, then reported).
//
// Measured (tests/vision/vstereo_detector_test.cpp, rendered 256 x 240 frames with 2.5 grey
// levels of noise and 0.5 px blur): ball rays within 0.50 degree (0.57 px) for the 75 mm ball
// at L = 0.6 to 1.8 m, Z = 0 to 0.6 m (the cone from BallMomentOptions); post bearings within
// 0.26 degree (1.4 sigma) from five robot poses.
//
// Sensor frame (optics/types.h, docs/cameras.md): origin at the mirror's outer focus, z up
// along the common axis; azimuth counter-clockwise about +z from +x, in (-pi, pi]; elevation
// above the horizontal plane. Nothing here is ever NaN: what cannot be measured is not seen.
//
// Radial epipolar matching (MatchRadial): two coaxial cameras with parallel sensor frames (the
// upper one `baseline` above the lower) see a point at the same azimuth, so a point's epipolar
// line is the radial line of its azimuth in the other image and matching is 1D. For each seen
// lower blob, the seen upper blobs of the same class within the azimuth tolerance (from the
// two rays' sigmas, at least `min_azimuth_tolerance_deg`), below the lower ray in elevation
// (the upper camera looks down on anything both see), and whose angular sizes agree with the
// geometry (the ratio of distances from the two viewpoints is cos(e_upper) / cos(e_lower) by
// the law of sines, needing no baseline), are candidates; pairs are taken one to one, best
// (smallest normalised azimuth difference) first.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "omnisim/core/param_error.h"
#include "omnisim/optics/camera.h"
#include "omnisim/vision/ball_detector.h"
#include "omnisim/vision/colour.h"

namespace omnisim::vision {

// Azimuths (sensor frame) from `from_rad` counter-clockwise to `to_rad`; wraps through +-pi when
// from > to.
struct AzimuthSector {
  double from_rad = 0.0;
  double to_rad = 0.0;
};

// The ball's cone re-measured on the viewing sphere from its silhouette (after the ball
// detector's sub-pixel circle, which starts it). Round the current cone, in `sectors` equal
// sectors of bearing about its axis: the pixels of the band from core_px pitches inside the
// outline to band_px outside it each get the ball's share a of their colour (linear light,
// against the mean background of that sector's ring beyond the band, with the ball's
// brightness free: a shaded limb counts whole; not clamped, so that the noise averages out);
// the share of the band's solid angle that is ball gives the outline's angle r_k in the
// sector. r_k = radius + dx cos t_k + dy sin t_k in least squares gives the half-angle; sectors
// off by more than outlier_px (a post, another ball, an occluder in the band) are dropped
// while they leave. The axis is the direction of sum a * solid angle * ray over the core and
// the band of the kept sectors whose opposite sector is kept too (point-symmetric about the
// axis, so its centroid is the axis). Unlike edge points on profiles through a rough centre,
// these moments are not pulled in by the lit ball's dark underside. A ball whose ring meets an
// invalid pixel or the border keeps the circle; so does one the passes would move by more than
// max_step_px from it.
// Measured (the Sweep of tests/vision/vstereo_detector_test.cpp, 12 azimuths per cell of
// Table 1's grid, both cameras): the edge fit alone has ray elevations high by up to +0.58
// degree (mean |bias| per cell 0.09 lower, 0.16 upper camera) and half-angles 0.1 to 0.4 px
// small; eq. (1)'s mean |horizontal error| is 15.0 mm over 52 cells, 40 of the 51 paper cells
// seen within half the paper's. With these moments: mean |elevation bias| 0.08 and 0.10
// degree, now low (the specular highlight of a small ball lies in its band and reads as
// background against the grey wall: without it, 0.04 and 0.06), half-angles within 0.1 px,
// mean |horizontal error| 11.8 mm, 46 of 51 cells within half the paper's.
struct BallMomentOptions {
  bool enabled = true;
  int iterations = 3;        // [1, 10]: passes, each round the last estimate
  double core_px = 1.0;      // >= 0: pitches inside the outline counted whole
  double band_px = 1.5;      // > 0: pitches outside the outline measured (the blur and a pixel)
  double ring_px = 1.5;      // > 0: the background ring's width beyond the band
  int min_sector_pixels = 2;  // >= 1: else a sector takes the whole ring's background
  int sectors = 8;           // [8, 64]
  int min_sectors = 4;       // [4, sectors]: sectors the fit keeps
  double outlier_px = 1.0;   // > 0: pitches
  double max_step_px = 1.0;  // > 0: pitches: moving the axis or the radius further is refused

  std::optional<core::ParamError> Validate() const;
};

// The ball's cone fitted to its image by a model of the camera (after the moments, which start
// it): for a cone of unit axis a and half-angle r, each pixel of the window (its centre within
// r + window_px pitches of the axis) is predicted to hold the ball's share
//   m = mean over subsamples x subsamples points s of the pixel's area of
//       Phi((r - angle(s, a)) / sigma - sigma / (2 r)),   sigma = blur_px g,
// the pixel's area coverage of the sphere's exact silhouette (the cone of rays through the
// camera model: each sub-pixel point's ray from the pixel's ray and its derivatives along u
// and v) blurred by the sensor's Gaussian of blur_px (g: the angle's gradient per pixel there,
// so that a blur in pixels is one in angle, for non-square pixels too; -sigma / (2 r): the
// outline's curvature to first order). The measured share is the two-colour mixture of the
// ball's learned colour (its class's box centre) and the local background (the mean of that
// sector's ring beyond the window, as for the moments), with the ball's brightness free
// (internal::BallShare). (a, r) minimise the Huber-weighted squared differences by
// Levenberg-Marquardt. Balls of at most max_radius_px (30: every ball of the 256 x 240 rig; the
// near balls gain too, docs/results/vstereo.md). The fit is refused (the moments' cone kept)
// when it does not converge, when its window meets an invalid pixel or the border, or when it
// moves the axis or the radius by more than max_step_px from its start.
// Measured (tests/vision/vstereo_detector_test.cpp): synthetic balls of 1.8 to 2.8 px radius,
// ray within 0.024 px and half-angle within 0.008 px (0.053 and 0.012 px with 2.5 grey levels of
// noise); on the rendered Sweep the mean |L| error of eq. (1) 11.8 -> 9.3 mm.
struct BallModelOptions {
  bool enabled = true;
  double max_radius_px = 30.0;  // > 0: pitches; larger balls keep their moments
  double blur_px = 0.5;        // >= 0: the sensor's blur sigma in pixels (the camera's design)
  int subsamples = 3;          // [1, 8]: per axis, per pixel
  double window_px = 2.0;      // > 0: pitches beyond the outline fitted
  double ring_px = 1.5;        // > 0: the background ring's width beyond the window
  int sectors = 8;             // [4, 64]: background sectors
  int min_sector_pixels = 2;   // >= 1: else a sector takes the whole ring's background
  double huber = 0.15;         // > 0: share residual beyond which a pixel's weight falls as 1 / |r|
  int iterations = 12;         // [1, 50]
  double max_step_px = 1.0;    // > 0: pitches
  // Against a dark background the ball's brightness across its disc (a linear gradient) is
  // fitted with the cone (FitBallModel): a shaded limb is then not read as its outline. Both
  // this and dark_fraction since 2026-12-24 (false / 0: the fit before).
  bool shading = true;
  // Against a bright background, a window pixel whose split gives it a share a of ball but the
  // ball's own light alpha < dark_fraction a is left out of the fit: it is ball only by the
  // background light it lacks, and a ball in deep shade cannot be told from something dark that
  // is neither (the void above a wall's top, a dark edge: a third colour). 0: every pixel counts.
  double dark_fraction = 0.35;  // [0, 1)
  // Seeds beyond the ball detector's: a far ball against a grey background is 3 to 4 px across
  // and most of its pixels mix its colour with the background's below the class's saturation,
  // too few for the ball detector. The connected pixels of the ball class with its minimum
  // saturation scaled by seed_saturation_scale (hue and lightness unchanged), at least
  // seed_min_pixels of them and not within two pitches of a ball already found, start this
  // fit (their solid-angle centroid and the radius of their solid angle's disc); the fitted
  // cone is a ball when its radius is at least seed_min_radius_px, its model's largest share
  // at least seed_min_peak (the ball fills most of a pixel somewhere: not a faint tint) and it
  // explains at least seed_min_explained of the window's share variance (R^2). 1: no seeds.
  double seed_saturation_scale = 0.8;  // (0, 1]
  int seed_min_pixels = 3;             // >= 1
  double seed_min_radius_px = 1.0;     // > 0: pitches
  double seed_min_peak = 0.6;          // [0, 1]
  double seed_min_explained = 0.8;     // [0, 1]

  std::optional<core::ParamError> Validate() const;
};

// The robot's own body as its software knows it (nominal, from its design): a box standing on
// the floor round the robot's centre, and the camera's nominal mount. The pixels whose rays
// meet it see the robot itself, never an obstacle.
struct SelfBody {
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // m: along the robot's x and y
  double height = 0.0;                              // m
  Eigen::Isometry3d robot_T_sensor = Eigen::Isometry3d::Identity();
};

struct VStereoDetectorOptions {
  // The post classes, in the order Detect reports them (one VStereoPost each).
  std::vector<ColourClass> post_classes = FieldPostClasses();
  double post_min_elevation_deg = 0.5;  // [-90, 90): post pixels count only above this
  int min_post_pixels = 3;              // >= 1: class pixels of a post blob
  // A far post is one or two pixels wide and its pixels mix its colour with the wall's grey:
  // the post classes' boxes are searched with their minimum saturation scaled by this (0, 1]
  // and their lightness range widened by post_lightness_margin on each side (hue unchanged).
  double post_saturation_scale = 0.5;
  double post_lightness_margin = 0.1;   // [0, 1]
  // 1-sigma error of one sub-pixel edge, in pixels (angles: the pixel pitch at the blob): the
  // bearing's sigma is edge_sigma_px * azimuth pitch / sqrt(rows the post spans), the ball
  // ray's edge_sigma_px * pitch / sqrt(edge points / 2), both at least min_sigma_px * pitch.
  double edge_sigma_px = 0.5;    // > 0
  double min_sigma_px = 0.05;    // > 0
  // The ball: BallDetector's options; the defaults here suit 256 x 240 (balls from 1.2 px radius).
  BallDetectorOptions ball = SmallBallOptions();
  BallMomentOptions ball_moments;
  BallModelOptions ball_model;
  // Obstacles other than the ball (robots, people: the `robot` class of dark bodies): each
  // connected blob of these classes of at least min_obstacle_pixels, above
  // obstacle_min_elevation_deg (steeper rays see the robot's own body), is reported with the
  // ray to its foot: the blob's lowest point, at the blob's mean azimuth (the point where a
  // body standing on the floor meets it, nearest the robot). None by default.
  std::vector<ColourClass> obstacle_classes;
  int min_obstacle_pixels = 6;              // >= 1
  // A body in shade is darker than the lit samples its class was learned from: the obstacle
  // classes are searched from this lightness up (at most their own minimum), [0, 1].
  double obstacle_lightness_min = 0.0;
  double obstacle_min_elevation_deg = -90.0;  // [-90, 90)
  // ... and below this one (> min, <= 90): above the horizon the dark parts of the room and the
  // mirror's darkened rim would join every body into one blob; a body standing on the floor is
  // found by the part of it below the camera.
  double obstacle_max_elevation_deg = 0.0;
  // A blob is split where its lowest elevation steps by more than obstacle_split_deg between
  // neighbouring azimuth bins of obstacle_split_bin_deg: two bodies at different ranges.
  double obstacle_split_deg = 5.0;      // > 0
  double obstacle_split_bin_deg = 3.0;  // > 0
  std::optional<SelfBody> self_body;  // its pixels are never an obstacle's
  // Blocked azimuth sectors (the lower camera's support pillar) and the margin added to a blob's
  // azimuth extent when testing it against them.
  std::vector<AzimuthSector> blocked_sectors;
  double sector_margin_deg = 0.5;  // >= 0

  // The vertical stereo field's posts a, b, c, d: post_red, post_green, goal_blue, goal_yellow.
  static std::vector<ColourClass> FieldPostClasses();
  // BallDetectorOptions for balls of 1.2 to 60 px radius in a 256 x 240 omni image.
  static BallDetectorOptions SmallBallOptions();
  // The first option out of range (its key and the rule), or nothing.
  std::optional<core::ParamError> Validate() const;
};

enum class Visibility {
  kSeen,
  kNotFound,        // no blob of the class (posts only)
  kCutByRim,        // the ball's outline reaches the mirror's rim (or the image border)
  kCutByBlindCentre,  // ... the blind centre
  kBlockedSector,   // its azimuth extent meets a blocked sector
};
const char* VisibilityName(Visibility v);  // "seen", "not_found", "cut_by_rim", ...

struct VStereoPost {
  ColourClass colour = ColourClass::kNone;
  Visibility visibility = Visibility::kNotFound;
  bool seen() const { return visibility == Visibility::kSeen; }
  // Valid when seen (zero otherwise):
  double azimuth_rad = 0.0;   // bearing of the centre line, sensor frame, (-pi, pi]
  double sigma_rad = 0.0;     // its 1-sigma error
  Eigen::Vector3d ray = Eigen::Vector3d::Zero();  // unit: the bearing at the blob's mean elevation
  double elevation_min_rad = 0.0, elevation_max_rad = 0.0;  // radial extent of the blob's pixels
  double azimuth_half_width_rad = 0.0;  // half its azimuth extent (pixels' centres)
  int pixel_count = 0;
};

struct VStereoBlob {
  ColourClass colour = ColourClass::kNone;
  Visibility visibility = Visibility::kSeen;
  bool seen() const { return visibility == Visibility::kSeen; }
  Eigen::Vector3d ray = Eigen::Vector3d::Zero();  // unit ray to the centre, sensor frame
  double azimuth_rad = 0.0;     // of the ray, (-pi, pi]
  double elevation_rad = 0.0;   // of the ray
  double angular_radius_rad = 0.0;  // the cone's half-angle: a ball of radius R is R / sin() away
  double sigma_rad = 0.0;       // 1-sigma angular error of the ray (each axis)
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // Project(ray): px (u, v)
  // Sub-pixel radial position of the centre along its azimuth line: px from the principal point.
  double radial_px = 0.0;
  double pitch_rad = 0.0;       // the image's angular pixel pitch at the centre
  int pixel_count = 0;          // class pixels of the blob
  // Obstacles (not balls): `ray` is the foot's ray, `azimuth_half_width_rad` half the blob's
  // azimuth extent (what the body's width subtends), angular_radius_rad 0.
  double azimuth_half_width_rad = 0.0;
};

struct VStereoDetections {
  std::vector<VStereoPost> posts;  // one per options.post_classes entry, in that order
  std::vector<VStereoBlob> blobs;  // seen and not seen, most class pixels first
  BallDetections ball_fit;         // the ball detector's own counts of what it rejected
  // The post of a class, or nullptr when the class is not a post class.
  const VStereoPost* Post(ColourClass colour) const;
};

class VStereoDetector {
 public:
  // Builds the per-pixel ray, solid-angle and validity tables of the camera (a central model:
  // std::invalid_argument otherwise, and for invalid options or thresholds).
  VStereoDetector(const optics::Camera& camera, const ColourThresholds& colours,
                  VStereoDetectorOptions options = {});

  // `bgr`: CV_8UC3 of the camera's image size (std::invalid_argument otherwise).
  VStereoDetections Detect(const cv::Mat& bgr) const;

  const optics::Camera& camera() const { return camera_; }
  const VStereoDetectorOptions& options() const { return options_; }
  const cv::Mat& valid() const { return valid_; }  // CV_8UC1: 255 where a pixel has a ray
  const cv::Mat& self() const { return self_; }    // CV_8UC1: 255 where a ray meets the own body

 private:
  VStereoPost MeasurePost(ColourClass colour, const cv::Mat& bgr, const cv::Mat& labels) const;
  // The obstacle blobs of `colour` in the classified image (options' obstacle_classes).
  void MeasureObstacles(ColourClass colour, const cv::Mat& labels, std::vector<VStereoBlob>* out) const;
  bool Blocked(double azimuth, double half_width) const;
  // The cone (unit axis, half-angle) from the silhouette's moments, started at (axis, radius);
  // nothing when the window reaches an invalid pixel or the image's border.
  std::optional<std::pair<Eigen::Vector3d, double>> RefineBall(const cv::Mat& bgr, Eigen::Vector3d axis,
                                                               double radius, double pitch) const;

  // The cone fitted to the pixels' colour share by the camera model (BallModelOptions), started
  // at (axis, radius); nothing when refused.
  struct ModelFit {
    Eigen::Vector3d axis;
    double radius = 0.0;
    double peak = 0.0;       // the model's largest share in the window
    double explained = 0.0;  // 1 - residual / total share variance over the window
  };
  std::optional<ModelFit> FitBallModel(const cv::Mat& bgr, const Eigen::Vector3d& axis, double radius, double pitch) const;
  // Balls the ball detector missed (BallModelOptions' seeds), appended to `blobs`.
  void SeedFarBalls(const cv::Mat& bgr, std::vector<VStereoBlob>* blobs) const;

  optics::Camera camera_;
  VStereoDetectorOptions options_;
  cv::Mat self_;  // SelfBody's pixels (all 0 without one)
  ColourLut lut_;
  ColourLut post_lut_;  // the post classes alone, widened (post_saturation_scale, ...)
  ColourLut obstacle_lut_;  // the obstacle classes alone, darkened (obstacle_lightness_min)
  ColourLut seed_lut_;      // the ball class alone, widened (BallModelOptions::seed_saturation_scale)
  cv::Mat valid_;       // CV_8UC1
  cv::Mat rays_;        // CV_32FC3: unit ray per pixel (zero where invalid)
  cv::Mat weight_;      // CV_32FC1: solid angle per pixel (sr)
  cv::Mat ray_du_, ray_dv_;  // CV_32FC3: the ray's change per pixel along u and v (zero where unknown)
  Eigen::Vector3d ball_colour_ = Eigen::Vector3d::Zero();  // linear: the ball class's box centre
  cv::Mat post_zone_;   // CV_8UC1: valid and above post_min_elevation_deg
  Eigen::Vector2d principal_point_ = Eigen::Vector2d::Zero();  // px: the image of the axis
  double mid_elevation_ = 0.0;  // rad: between the lowest and highest valid elevation
  std::optional<BallDetector> ball_;
};

struct RadialMatchOptions {
  double azimuth_sigmas = 3.0;            // > 0: tolerance in the two rays' combined sigmas
  double min_azimuth_tolerance_deg = 1.0;  // > 0: the tolerance's floor (about a pixel)
  double max_azimuth_tolerance_deg = 5.0;  // >= min
  // > 0: |measured / predicted - 1| of sin(angular radius lower) / sin(angular radius upper)
  // must stay under this (0.35: the small balls' radii are good to ~10 % each).
  double size_tolerance = 0.35;

  std::optional<core::ParamError> Validate() const;
};

// A matched pair: the same object in the lower and the upper image.
struct RadialMatch {
  ColourClass colour = ColourClass::kNone;
  int lower = -1, upper = -1;   // indices into the two VStereoDetections::blobs
  Eigen::Vector3d lower_ray = Eigen::Vector3d::Zero();  // unit, lower sensor frame
  Eigen::Vector3d upper_ray = Eigen::Vector3d::Zero();  // unit, upper sensor frame
  double lower_sigma_rad = 0.0, upper_sigma_rad = 0.0;
  double lower_radial_px = 0.0, upper_radial_px = 0.0;  // sub-pixel radial positions
  double lower_elevation_rad = 0.0, upper_elevation_rad = 0.0;
  double azimuth_rad = 0.0;             // the pair's azimuth (sigma-weighted mean)
  double azimuth_difference_rad = 0.0;  // upper - lower, wrapped
};

// Throws std::invalid_argument for invalid options.
std::vector<RadialMatch> MatchRadial(const VStereoDetections& lower,
                                     const VStereoDetections& upper,
                                     const RadialMatchOptions& options = {});

}  // namespace omnisim::vision
