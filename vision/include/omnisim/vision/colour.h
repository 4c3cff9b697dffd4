// Colour classes in HLS (Sun et al. Sec. 3: "extract the color blob of the goals, the posts
// and the ball in HSL color space"), learned from labelled training images or given by hand,
// kept in a thresholds file, and applied through a 64 x 64 x 64 lookup table over BGR.
//
// HLS here: hue in degrees [0, 360), lightness and saturation in [0, 1], from OpenCV's
// cv::cvtColor(COLOR_BGR2HLS) on 8-bit images (which stores H / 2, L x 255, S x 255).
// A class is a box in HLS: a hue arc from hue_min_deg counter-clockwise to hue_max_deg (an arc
// with min > max wraps through 0; [0, 360] is any hue), a lightness and a saturation range.
// Where boxes overlap, a colour goes to the class whose box centre is nearest, measured in
// units of each box's half-size.
//
// Thresholds file (YAML, read strictly through config::MapReader: unknown, missing or
// duplicate keys, unknown or repeated class names, ranges out of [0, 1], min > max are errors
// naming file, line, key and rule):
//
//   format: omnisim_colour_classes      # required, exactly this
//   description: learned from 12 images   # optional
//   classes:
//     - {name: goal_blue, hue_deg: [205, 235], lightness: [0.10, 0.55], saturation: [0.45, 1.0]}
//     - {name: robot, hue_deg: [0, 360], lightness: [0.0, 0.16], saturation: [0.0, 1.0]}
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>
#include "omnisim/core/param_error.h"

namespace omnisim::vision {

enum class ColourClass : std::uint8_t {
  kNone = 0,
  kGoalBlue,
  kGoalYellow,
  kBall,           // orange
  kRobot,          // black bodies
  kCarpet,         // green
  kLine,           // white field lines (and the goals' white frames)
  kMarkerCyan,     // robot team markers
  kMarkerMagenta,
  kPostRed,        // the vertical stereo field's posts a (red) and b (green); its posts c, d
  kPostGreen,      // are blue and yellow (kGoalBlue, kGoalYellow)
};
constexpr int kColourClassCount = 11;

// "none", "goal_blue", "goal_yellow", "ball", "robot", "carpet", "field_line",
// "marker_cyan", "marker_magenta", "post_red", "post_green".
const char* ColourClassName(ColourClass c);
std::optional<ColourClass> ColourClassFromName(std::string_view name);

struct HlsColour {
  double hue_deg = 0.0;     // [0, 360)
  double lightness = 0.0;   // [0, 1]
  double saturation = 0.0;  // [0, 1]
};
HlsColour ToHls(const cv::Vec3b& bgr);

struct HlsBox {
  double hue_min_deg = 0.0, hue_max_deg = 360.0;
  double lightness_min = 0.0, lightness_max = 1.0;
  double saturation_min = 0.0, saturation_max = 1.0;

  bool any_hue() const { return hue_max_deg - hue_min_deg >= 360.0; }
  bool Contains(const HlsColour& c) const;
  // max over the three axes of |value - centre| / half-size: <= 1 inside the box.
  double Score(const HlsColour& c) const;
};

struct ColourThresholds {
  std::vector<std::pair<ColourClass, HlsBox>> classes;
  std::string description;

  // Nothing when every class is a real one (not kNone), given once, with ranges in [0, 1]
  // (hue in [0, 360]) and min <= max for lightness and saturation; else the first broken rule,
  // its key the class name (and the range: "ball.lightness").
  std::optional<core::ParamError> Validate() const;
  const HlsBox* Find(ColourClass c) const;
};

// The file format above. Write throws std::runtime_error when the file cannot be written;
// Read and Parse throw config::InputError.
std::string ColourThresholdsToYaml(const ColourThresholds& thresholds);
void WriteColourThresholds(const ColourThresholds& thresholds, const std::string& path);
ColourThresholds ReadColourThresholds(const std::string& path);
ColourThresholds ParseColourThresholds(const std::string& text, const std::string& file);

// The classifier: one class per 4 x 4 x 4 cell of BGR space, from the HLS boxes at the cell's
// centre (262,144 cells, 256 KiB, built once in a few milliseconds).
class ColourLut {
 public:
  explicit ColourLut(const ColourThresholds& thresholds);

  ColourClass Classify(const cv::Vec3b& bgr) const {
    return static_cast<ColourClass>(table_[Index(bgr[0], bgr[1], bgr[2])]);
  }
  // labels: CV_8UC1 of ColourClass values, the size of bgr (CV_8UC3).
  void Classify(const cv::Mat& bgr, cv::Mat* labels) const;

  const ColourThresholds& thresholds() const { return thresholds_; }

 private:
  static std::size_t Index(std::uint8_t b, std::uint8_t g, std::uint8_t r) {
    return (static_cast<std::size_t>(b >> 2) << 12) | (static_cast<std::size_t>(g >> 2) << 6) |
           static_cast<std::size_t>(r >> 2);
  }
  ColourThresholds thresholds_;
  std::vector<std::uint8_t> table_;
};

// --- Learning ---------------------------------------------------------------------------------

// A training image and its labels, as the renderer gives them: per-pixel object ids (0: none)
// and the legend from id to object name ("goal_blue", "post_3", "ball", "carpet", "cyan_2").
struct LabelledImage {
  cv::Mat bgr;  // CV_8UC3
  cv::Mat ids;  // CV_16UC1, same size
  std::map<std::uint16_t, std::string> legend;
};

struct LearningOptions {
  // Object name -> the classes its pixels show. A name ending in '*' matches every object
  // name that starts with the rest. Objects not listed are not learned from. An object with
  // several classes (a goal with its white frame, a banded corner post, a black robot with
  // its markers) gives each pixel to the class whose built-in prototype it is nearest to
  // (hue for chromatic classes, lightness for black and white).
  std::vector<std::pair<std::string, std::vector<ColourClass>>> object_classes;
  double tail = 0.01;            // share of samples ignored at each end of every range
  double hue_margin_deg = 5.0;   // widening of the learned hue arc on each side
  double margin = 0.04;          // widening of the lightness and saturation ranges
  int erode_px = 1;              // objects' masks are eroded first: no mixed edge pixels
  double achromatic_saturation = 0.2;  // median saturation below which hue is any
  double dark_lightness = 0.15;        // median lightness below which hue and saturation are any
};

// The objects of the RoboCup worlds: goal_blue, goal_yellow (each also white: the frame),
// post_* (yellow and blue bands), ball, carpet, field_line, and robots named robot_*, cyan_*,
// magenta_* or jiaolong (black with cyan or magenta markers).
LearningOptions MslLearningOptions();
// The vertical stereo field (worlds/vertical_stereo_field.yaml): post_a red, post_b green,
// post_c blue (goal_blue), post_d yellow (goal_yellow), balls named ball* or obstacle_ball*
// (orange), the carpet, and robots as in the MSL worlds (stereo_robot and the others).
LearningOptions VerticalStereoLearningOptions();

// Learns a box per class seen in the images. Throws std::invalid_argument for images whose
// types or sizes disagree, and when no class gets any sample.
ColourThresholds LearnColourThresholds(const std::vector<LabelledImage>& images,
                                       const LearningOptions& options);

}  // namespace omnisim::vision
