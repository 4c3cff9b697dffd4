#include "omnisim/vision/colour.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"

namespace omnisim::vision {
namespace {

constexpr const char* kFormat = "omnisim_colour_classes";

constexpr std::array<const char*, kColourClassCount> kNames = {
    "none", "goal_blue", "goal_yellow", "ball", "robot",
    "carpet", "field_line", "marker_cyan", "marker_magenta", "post_red", "post_green"};

// Signed hue difference a - b, in (-180, 180].
double HueDiff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

HlsColour FromCvHls(const cv::Vec3b& hls) {
  return {2.0 * hls[0], hls[1] / 255.0, hls[2] / 255.0};
}

// How far a colour is from what a class looks like (only to split multi-class objects).
double PrototypeDistance(ColourClass c, const HlsColour& x) {
  double hue = 0.0;
  switch (c) {
    case ColourClass::kRobot: return x.lightness / 0.2;
    case ColourClass::kLine: return (1.0 - x.lightness) / 0.25 + x.saturation / 0.5;
    case ColourClass::kGoalYellow: hue = 54.0; break;
    case ColourClass::kGoalBlue: hue = 218.0; break;
    case ColourClass::kBall: hue = 36.0; break;
    case ColourClass::kCarpet: hue = 125.0; break;
    case ColourClass::kMarkerCyan: hue = 183.0; break;
    case ColourClass::kMarkerMagenta: hue = 309.0; break;
    case ColourClass::kPostRed: hue = 0.0; break;
    case ColourClass::kPostGreen: hue = 125.0; break;
    case ColourClass::kNone: return 1e9;
  }
  return std::abs(HueDiff(x.hue_deg, hue)) / 45.0 + std::max(0.0, 0.25 - x.saturation) / 0.1 +
         std::max(0.0, 0.1 - x.lightness) / 0.05 + std::max(0.0, x.lightness - 0.92) / 0.04;
}

bool Matches(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') {
    return name.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0;
  }
  return pattern == name;
}

double Quantile(std::vector<double>& v, double q) {
  const auto k = static_cast<std::size_t>(
      std::clamp(q * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

HlsBox LearnBox(const std::vector<HlsColour>& samples, const LearningOptions& o) {
  std::vector<double> h, l, s;
  for (const HlsColour& c : samples) {
    l.push_back(c.lightness);
    s.push_back(c.saturation);
  }
  HlsBox box;
  std::vector<double> l_copy = l, s_copy = s;
  const double median_l = Quantile(l_copy, 0.5), median_s = Quantile(s_copy, 0.5);
  box.lightness_min = std::max(0.0, Quantile(l, o.tail) - o.margin);
  box.lightness_max = std::min(1.0, Quantile(l, 1.0 - o.tail) + o.margin);
  if (median_l < o.dark_lightness) return box;  // black: any hue, any saturation
  box.saturation_min = std::max(0.0, Quantile(s, o.tail) - o.margin);
  box.saturation_max = std::min(1.0, Quantile(s, 1.0 - o.tail) + o.margin);
  if (median_s < o.achromatic_saturation) return box;  // white or grey: any hue
  // The hue arc around the circular mean.
  double sx = 0.0, sy = 0.0;
  for (const HlsColour& c : samples) {
    sx += std::cos(c.hue_deg * core::kPi / 180.0);
    sy += std::sin(c.hue_deg * core::kPi / 180.0);
  }
  const double mean = std::atan2(sy, sx) * 180.0 / core::kPi;
  for (const HlsColour& c : samples) h.push_back(HueDiff(c.hue_deg, mean));
  const double lo = Quantile(h, o.tail) - o.hue_margin_deg;
  const double hi = Quantile(h, 1.0 - o.tail) + o.hue_margin_deg;
  if (hi - lo >= 360.0) return box;
  box.hue_min_deg = std::fmod(mean + lo + 720.0, 360.0);
  box.hue_max_deg = std::fmod(mean + hi + 720.0, 360.0);
  return box;
}

}  // namespace

const char* ColourClassName(ColourClass c) { return kNames[static_cast<std::size_t>(c)]; }

std::optional<ColourClass> ColourClassFromName(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<ColourClass>(i);
  }
  return std::nullopt;
}

HlsColour ToHls(const cv::Vec3b& bgr) {
  cv::Mat one(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), hls;
  cv::cvtColor(one, hls, cv::COLOR_BGR2HLS);
  return FromCvHls(hls.at<cv::Vec3b>(0, 0));
}

bool HlsBox::Contains(const HlsColour& c) const { return Score(c) <= 1.0; }

double HlsBox::Score(const HlsColour& c) const {
  auto axis = [](double v, double lo, double hi) {
    const double half = 0.5 * (hi - lo);
    const double d = std::abs(v - 0.5 * (lo + hi));
    return half > 0.0 ? d / half : (d == 0.0 ? 0.0 : 1e9);
  };
  double score = std::max(axis(c.lightness, lightness_min, lightness_max),
                          axis(c.saturation, saturation_min, saturation_max));
  if (!any_hue()) {
    double width = hue_max_deg - hue_min_deg;
    if (width < 0.0) width += 360.0;
    const double centre = hue_min_deg + 0.5 * width;
    const double d = std::abs(HueDiff(c.hue_deg, centre));
    score = std::max(score, width > 0.0 ? d / (0.5 * width) : (d == 0.0 ? 0.0 : 1e9));
  }
  return score;
}

std::optional<core::ParamError> ColourThresholds::Validate() const {
  using core::ParamError;
  std::vector<bool> seen(kColourClassCount, false);
  for (const auto& [c, box] : classes) {
    const std::string name = ColourClassName(c);
    if (c == ColourClass::kNone) return ParamError{name, "'none' is not a class to threshold"};
    if (seen[static_cast<std::size_t>(c)]) return ParamError{name, "class " + name + " given twice"};
    seen[static_cast<std::size_t>(c)] = true;
    auto unit = [](double v) { return v >= 0.0 && v <= 1.0; };
    if (!(box.hue_min_deg >= 0.0 && box.hue_min_deg <= 360.0 && box.hue_max_deg >= 0.0 &&
          box.hue_max_deg <= 360.0)) {
      return ParamError{name + ".hue_deg", "values must lie in [0, 360]"};
    }
    if (!unit(box.lightness_min) || !unit(box.lightness_max) || box.lightness_min > box.lightness_max) {
      return ParamError{name + ".lightness", "must be [min, max] with 0 <= min <= max <= 1"};
    }
    if (!unit(box.saturation_min) || !unit(box.saturation_max) ||
        box.saturation_min > box.saturation_max) {
      return ParamError{name + ".saturation", "must be [min, max] with 0 <= min <= max <= 1"};
    }
  }
  return std::nullopt;
}

const HlsBox* ColourThresholds::Find(ColourClass c) const {
  for (const auto& [k, box] : classes) {
    if (k == c) return &box;
  }
  return nullptr;
}

// --- File ---------------------------------------------------------------------------------------

std::string ColourThresholdsToYaml(const ColourThresholds& t) {
  std::ostringstream out;
  out << "# Colour classes in HLS for omnisim's vision (docs/sun2004_method.md): hue in degrees,\n"
         "# an arc from the first value counter-clockwise to the second; lightness, saturation in [0, 1].\n";
  out << "format: " << kFormat << "\n";
  if (!t.description.empty()) {
    std::string d = t.description;
    std::replace(d.begin(), d.end(), '"', '\'');
    out << "description: \"" << d << "\"\n";
  }
  out << "classes:\n" << std::fixed;
  for (const auto& [c, b] : t.classes) {
    out << "  - {name: " << ColourClassName(c) << ", hue_deg: [" << std::setprecision(1)
        << b.hue_min_deg << ", " << b.hue_max_deg << "], lightness: [" << std::setprecision(4)
        << b.lightness_min << ", " << b.lightness_max << "], saturation: [" << b.saturation_min
        << ", " << b.saturation_max << "]}\n";
  }
  return out.str();
}

void WriteColourThresholds(const ColourThresholds& thresholds, const std::string& path) {
  std::ofstream file(path);
  file << ColourThresholdsToYaml(thresholds);
  if (!file) throw std::runtime_error(path + ": cannot write the colour thresholds");
}

namespace {
ColourThresholds ReadThresholds(config::MapReader root) {
  const std::string format = root.String("format");
  if (format != kFormat) {
    throw root.Error("format", std::string("must be '") + kFormat + "' (a colour thresholds file)");
  }
  ColourThresholds t;
  t.description = root.OptionalString("description").value_or("");
  std::vector<config::MapReader> list = root.MapList("classes");
  if (list.empty()) throw root.Error("classes", "must list at least one class");
  for (config::MapReader& entry : list) {
    const std::string name = entry.String("name");
    const auto c = ColourClassFromName(name);
    if (!c || *c == ColourClass::kNone) {
      throw entry.Error("name", "unknown colour class '" + name +
                                    "' (goal_blue, goal_yellow, ball, robot, carpet, field_line, "
                                    "marker_cyan, marker_magenta, post_red, post_green)");
    }
    if (t.Find(*c)) throw entry.Error("name", "class '" + name + "' given twice");
    HlsBox box;
    const auto hue = entry.NumberList("hue_deg", 2);
    const auto lightness = entry.NumberList("lightness", 2);
    const auto saturation = entry.NumberList("saturation", 2);
    entry.Finish();
    box.hue_min_deg = hue[0];
    box.hue_max_deg = hue[1];
    box.lightness_min = lightness[0];
    box.lightness_max = lightness[1];
    box.saturation_min = saturation[0];
    box.saturation_max = saturation[1];
    for (double v : hue) {
      if (!(v >= 0.0 && v <= 360.0)) throw entry.Error("hue_deg", "values must lie in [0, 360] degrees");
    }
    auto check = [&](const char* key, const std::vector<double>& v) {
      if (!(v[0] >= 0.0 && v[1] <= 1.0 && v[0] <= v[1])) {
        throw entry.Error(key, "must be [min, max] with 0 <= min <= max <= 1");
      }
    };
    check("lightness", lightness);
    check("saturation", saturation);
    t.classes.emplace_back(*c, box);
  }
  root.Finish();
  return t;
}
}  // namespace

ColourThresholds ReadColourThresholds(const std::string& path) {
  return ReadThresholds(config::MapReader::FromFile(path));
}

ColourThresholds ParseColourThresholds(const std::string& text, const std::string& file) {
  return ReadThresholds(config::MapReader::FromString(text, file));
}

// --- Lookup table ---------------------------------------------------------------------------------

ColourLut::ColourLut(const ColourThresholds& thresholds)
    : thresholds_(thresholds), table_(64 * 64 * 64, 0) {
  if (const auto error = thresholds_.Validate()) throw std::invalid_argument("ColourLut: " + error->Message());
  // Every cell's centre colour, converted to HLS in one call.
  cv::Mat centres(64, 64 * 64, CV_8UC3), hls;
  for (int b = 0; b < 64; ++b) {
    auto* row = centres.ptr<cv::Vec3b>(b);
    for (int g = 0; g < 64; ++g) {
      for (int r = 0; r < 64; ++r) {
        row[g * 64 + r] = cv::Vec3b(static_cast<std::uint8_t>(4 * b + 2),
                                    static_cast<std::uint8_t>(4 * g + 2),
                                    static_cast<std::uint8_t>(4 * r + 2));
      }
    }
  }
  cv::cvtColor(centres, hls, cv::COLOR_BGR2HLS);
  for (int b = 0; b < 64; ++b) {
    const auto* row = hls.ptr<cv::Vec3b>(b);
    for (int gr = 0; gr < 64 * 64; ++gr) {
      const HlsColour c = FromCvHls(row[gr]);
      double best = 1.0;
      ColourClass best_class = ColourClass::kNone;
      for (const auto& [k, box] : thresholds_.classes) {
        const double score = box.Score(c);
        if (score <= best) {
          best = score;
          best_class = k;
        }
      }
      table_[static_cast<std::size_t>(b) * 4096 + static_cast<std::size_t>(gr)] =
          static_cast<std::uint8_t>(best_class);
    }
  }
}

void ColourLut::Classify(const cv::Mat& bgr, cv::Mat* labels) const {
  CV_Assert(bgr.type() == CV_8UC3);
  labels->create(bgr.size(), CV_8UC1);
  const std::uint8_t* table = table_.data();
  for (int i = 0; i < bgr.rows; ++i) {
    const std::uint8_t* in = bgr.ptr<std::uint8_t>(i);
    std::uint8_t* out = labels->ptr<std::uint8_t>(i);
    for (int j = 0; j < bgr.cols; ++j, in += 3) out[j] = table[Index(in[0], in[1], in[2])];
  }
}

// --- Learning -----------------------------------------------------------------------------------

LearningOptions MslLearningOptions() {
  using C = ColourClass;
  LearningOptions o;
  const std::vector<C> robot = {C::kRobot, C::kMarkerCyan, C::kMarkerMagenta};
  o.object_classes = {
      {"goal_blue", {C::kGoalBlue, C::kLine}},
      {"goal_yellow", {C::kGoalYellow, C::kLine}},
      {"post_*", {C::kGoalYellow, C::kGoalBlue}},
      {"ball", {C::kBall}},
      {"carpet", {C::kCarpet}},
      {"field_line", {C::kLine}},
      {"robot_*", robot},
      {"cyan_*", robot},
      {"magenta_*", robot},
      {"jiaolong", robot},
  };
  return o;
}

LearningOptions VerticalStereoLearningOptions() {
  using C = ColourClass;
  LearningOptions o;
  const std::vector<C> robot = {C::kRobot, C::kMarkerCyan, C::kMarkerMagenta};
  o.object_classes = {
      {"post_a", {C::kPostRed}},
      {"post_b", {C::kPostGreen}},
      {"post_c", {C::kGoalBlue}},
      {"post_d", {C::kGoalYellow}},
      {"ball*", {C::kBall}},
      {"obstacle_ball*", {C::kBall}},
      {"carpet", {C::kCarpet}},
      {"stereo_robot*", robot},
      {"robot_*", robot},
      {"cyan_*", robot},
      {"magenta_*", robot},
  };
  return o;
}

ColourThresholds LearnColourThresholds(const std::vector<LabelledImage>& images,
                                       const LearningOptions& options) {
  std::vector<std::vector<HlsColour>> samples(kColourClassCount);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  for (const LabelledImage& image : images) {
    if (image.bgr.type() != CV_8UC3 || image.ids.type() != CV_16UC1 ||
        image.bgr.size() != image.ids.size()) {
      throw std::invalid_argument(
          "LearnColourThresholds: each image needs CV_8UC3 colour and CV_16UC1 ids of one size");
    }
    cv::Mat hls;
    cv::cvtColor(image.bgr, hls, cv::COLOR_BGR2HLS);
    for (const auto& [id, name] : image.legend) {
      const std::vector<ColourClass>* classes = nullptr;
      for (const auto& [pattern, list] : options.object_classes) {
        if (Matches(pattern, name)) {
          classes = &list;
          break;
        }
      }
      if (!classes || classes->empty() || id == 0) continue;
      cv::Mat mask = image.ids == id;
      if (options.erode_px > 0) cv::erode(mask, mask, kernel, {-1, -1}, options.erode_px);
      for (int i = 0; i < mask.rows; ++i) {
        const std::uint8_t* m = mask.ptr<std::uint8_t>(i);
        const cv::Vec3b* h = hls.ptr<cv::Vec3b>(i);
        for (int j = 0; j < mask.cols; ++j) {
          if (!m[j]) continue;
          const HlsColour c = FromCvHls(h[j]);
          ColourClass best = classes->front();
          if (classes->size() > 1) {
            double best_distance = 1e18;
            for (ColourClass k : *classes) {
              const double d = PrototypeDistance(k, c);
              if (d < best_distance) {
                best_distance = d;
                best = k;
              }
            }
          }
          samples[static_cast<std::size_t>(best)].push_back(c);
        }
      }
    }
  }
  ColourThresholds t;
  int used = 0;
  for (int k = 1; k < kColourClassCount; ++k) {
    const auto& s = samples[static_cast<std::size_t>(k)];
    if (s.size() < 20) continue;
    t.classes.emplace_back(static_cast<ColourClass>(k), LearnBox(s, options));
    ++used;
  }
  if (used == 0) throw std::invalid_argument("LearnColourThresholds: no class got any sample");
  std::ostringstream d;
  d << "learned from " << images.size() << " labelled image" << (images.size() == 1 ? "" : "s");
  t.description = d.str();
  return t;
}

}  // namespace omnisim::vision
