// omnisim project / unproject / camera: the camera models from the command line, and
// `omnisim camera import / export`: the calibration toolboxes' files (docs/cameras.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/input_error.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/core/math.h"
#include "omnisim/optics/conversion.h"
#include "omnisim/optics/fit.h"
#include "omnisim/render/camera_grid.h"
#include "omnisim/render/renderer.h"
#include "omnisim/scene/checkerboard.h"
#include "omnisim/scene/scene.h"

namespace omnisim::cli {
namespace {

// Reads all of stdin as rows of `count` numbers, before anything is printed, so that a
// malformed line gives exit 2 without half-written output.
std::vector<std::vector<double>> ReadRows(int count, const char* names) {
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int number = 1; std::getline(std::cin, line); ++number) {
    std::istringstream fields(line);
    std::vector<std::string> words;
    for (std::string w; fields >> w;) words.push_back(w);
    if (static_cast<int>(words.size()) != count) {
      throw config::InputError("stdin", number, "",
                               std::string("expected '") + names + "', but the line is '" +
                                   line + "'");
    }
    std::vector<double> row;
    for (const auto& w : words) {
      try {
        row.push_back(ParseNumber(w, "a value"));
      } catch (const UsageError& e) {
        throw config::InputError("stdin", number, "", e.message);
      }
    }
    rows.push_back(row);
  }
  return rows;
}

void PrintPixel(const optics::Vec2& px) { std::printf("%.9f %.9f\n", px.x(), px.y()); }

void PrintRay(const optics::Ray& ray) {
  std::printf("%.12f %.12f %.12f %.12f %.12f %.12f\n", ray.origin.x(), ray.origin.y(),
              ray.origin.z(), ray.direction.x(), ray.direction.y(), ray.direction.z());
}

}  // namespace

int RunProject(const Args& args) {
  if (args.size() != 2 && args.size() != 4) {
    throw UsageError{"expected CAMERA.yaml followed by X Y Z, or by '-'"};
  }
  if (args.size() == 2 && args[1] != "-") throw UsageError{"expected X Y Z or '-'"};
  std::vector<std::vector<double>> points;
  if (args.size() == 4) {
    points.push_back({ParseNumber(args[1], "X"), ParseNumber(args[2], "Y"),
                      ParseNumber(args[3], "Z")});
  }
  const optics::Camera camera = config::LoadCameraFile(args[0]);
  if (args.size() == 2) points = ReadRows(3, "X Y Z");
  for (const auto& p : points) {
    const auto px = camera.Project({p[0], p[1], p[2]});
    if (px) {
      PrintPixel(*px);
    } else if (args.size() == 4) {
      std::fprintf(stderr, "not visible: the camera does not image (%g, %g, %g)\n", p[0], p[1],
                   p[2]);
      return kNoResult;
    } else {
      std::printf("none\n");
    }
  }
  return kOk;
}

int RunUnproject(const Args& args) {
  if (args.size() != 2 && args.size() != 3) {
    throw UsageError{"expected CAMERA.yaml followed by U V, or by '-'"};
  }
  if (args.size() == 2 && args[1] != "-") throw UsageError{"expected U V or '-'"};
  std::vector<std::vector<double>> pixels;
  if (args.size() == 3) pixels.push_back({ParseNumber(args[1], "U"), ParseNumber(args[2], "V")});
  const optics::Camera camera = config::LoadCameraFile(args[0]);
  if (args.size() == 2) pixels = ReadRows(2, "U V");
  for (const auto& px : pixels) {
    const auto ray = camera.Unproject({px[0], px[1]});
    if (ray) {
      PrintRay(*ray);
    } else if (args.size() == 3) {
      std::fprintf(stderr, "no ray: pixel (%g, %g) sees nothing\n", px[0], px[1]);
      return kNoResult;
    } else {
      std::printf("none\n");
    }
  }
  return kOk;
}

namespace {

// --- camera import / export: the calibration toolboxes' files ---------------------------------

constexpr double kDeg = 180.0 / core::kPi;

// The shortest of %.15g..%.17g that reads back as x.
std::string Num(double x) {
  char text[40];
  for (const int digits : {15, 16, 17}) {
    std::snprintf(text, sizeof text, "%.*g", digits, x);
    if (std::strtod(text, nullptr) == x) break;
  }
  return text;
}

std::string List(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Num(v[i]);
  return out + "]";
}

// Every line of `text` as a comment line, "# " first.
std::string Commented(const std::string& text, const char* mark = "# ") {
  std::string out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) out += mark + line + "\n";
  return out;
}

// The omnisim camera file of a toolbox model, after `comments`.
std::string CameraYaml(const optics::Camera& camera, const std::string& comments) {
  std::ostringstream y;
  y << Commented(comments);
  y << "model: " << camera.model_name() << "\n";
  y << "image: {width: " << camera.image().width << ", height: " << camera.image().height << "}\n";
  const auto field = [](double min_theta, double max_theta) {
    return "min_theta_deg: " + Num(min_theta * kDeg) + ", max_theta_deg: " + Num(max_theta * kDeg);
  };
  const auto pinhole = [](const optics::Pinhole& k) {
    return "pinhole: {fx: " + Num(k.fx) + ", fy: " + Num(k.fy) + ", cx: " + Num(k.cx) + ", cy: " + Num(k.cy) + "}\n";
  };
  if (const auto* u = std::get_if<optics::UnifiedCamera>(&camera.model())) {
    const auto& p = u->params();
    y << pinhole(p.pinhole) << "unified: {xi: " << Num(p.xi) << ", s: " << Num(p.skew) << ", k1: " << Num(p.k1)
      << ", k2: " << Num(p.k2) << ", p1: " << Num(p.p1) << ", p2: " << Num(p.p2) << ", "
      << field(p.min_theta, p.max_theta) << "}\n";
  } else if (const auto* k = std::get_if<optics::KannalaBrandtCamera>(&camera.model())) {
    const auto& p = k->params();
    y << pinhole(p.pinhole) << "kannala_brandt: {k1: " << Num(p.k1) << ", k2: " << Num(p.k2) << ", k3: " << Num(p.k3)
      << ", k4: " << Num(p.k4) << ", " << field(p.min_theta, p.max_theta) << "}\n";
  } else if (const auto* d = std::get_if<optics::DoubleSphereCamera>(&camera.model())) {
    const auto& p = d->params();
    y << pinhole(p.pinhole) << "double_sphere: {xi: " << Num(p.xi) << ", alpha: " << Num(p.alpha) << ", "
      << field(p.min_theta, p.max_theta) << "}\n";
  } else if (const auto* sc = std::get_if<optics::ScaramuzzaCamera>(&camera.model())) {
    const auto& p = sc->params();
    y << "scaramuzza:\n  pol: " << List(p.pol) << "\n";
    if (!p.invpol.empty()) y << "  invpol: " << List(p.invpol) << "\n";
    y << "  xc: " << Num(p.xc) << "\n  yc: " << Num(p.yc) << "\n  c: " << Num(p.c) << "\n  d: " << Num(p.d)
      << "\n  e: " << Num(p.e) << "\n  min_theta_deg: " << Num(p.min_theta * kDeg)
      << "\n  max_theta_deg: " << Num(p.max_theta * kDeg) << "\n";
  } else {
    throw std::logic_error("CameraYaml: not a toolbox model");
  }
  return y.str();
}

// The angle of a unit direction from a model's axis (+z; -z for scaramuzza).
double AxisAngle(const optics::Camera& camera, const optics::Vec3& d) {
  const bool minus_z = std::holds_alternative<optics::ScaramuzzaCamera>(camera.model());
  return std::atan2(std::hypot(d.x(), d.y()), minus_z ? -d.z() : d.z());
}

// A toolbox file says nothing about its field. The largest max_theta below `limit` for which
// the model is valid (one-to-one), less half a degree, and no farther than the farthest image
// corner's ray when every corner sees something. `rule_at` names the file's key for a broken
// rule that is not the field's.
template <class Model>
optics::Camera WithField(typename Model::Params p, double limit, const std::string& file, const std::string& key) {
  p.min_theta = 0.0;
  p.max_theta = std::min(1.0 * core::kDegToRad, 0.5 * limit);
  if (auto e = Model::Validate(p)) {
    throw config::InputError(file, 0, key, "makes a camera that cannot exist: " + e->Message());
  }
  double lo = p.max_theta, hi = limit * (1.0 - 1e-9);
  p.max_theta = hi;
  if (!Model::Validate(p)) {
    lo = hi;
  } else {
    for (int i = 0; i < 60; ++i) {
      p.max_theta = 0.5 * (lo + hi);
      (Model::Validate(p) ? hi : lo) = p.max_theta;
    }
  }
  p.max_theta = std::max(0.5 * lo, lo - 0.5 * core::kDegToRad);
  const optics::Camera wide{Model(p)};
  const optics::ImageSize& image = wide.image();
  double corner = 0.0;
  bool all = true;
  for (const optics::Vec2& px : {optics::Vec2(0, 0), optics::Vec2(image.width - 1, 0),
                                 optics::Vec2(0, image.height - 1), optics::Vec2(image.width - 1, image.height - 1)}) {
    const auto ray = wide.Unproject(px);
    if (!ray) {
      all = false;
      break;
    }
    corner = std::max(corner, AxisAngle(wide, ray->direction));
  }
  if (all) p.max_theta = std::min(p.max_theta, corner + 0.5 * core::kDegToRad);
  return optics::Camera(Model(p));
}

std::string FieldNote(const optics::Camera& camera) {
  double max_theta = 0.0;
  std::visit(
      [&max_theta](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, optics::UnifiedCamera> || std::is_same_v<M, optics::KannalaBrandtCamera> ||
                      std::is_same_v<M, optics::DoubleSphereCamera> || std::is_same_v<M, optics::ScaramuzzaCamera>) {
          max_theta = m.params().max_theta;
        }
      },
      camera.model());
  char text[240];
  std::snprintf(text, sizeof text,
                "max_theta_deg = %.3f: chosen by the import (the file gives no field): the largest field on which "
                "the model is one-to-one, less 0.5 degrees, and no wider than the image's corners (+0.5 degrees). "
                "Set it to the calibrated field.",
                max_theta * kDeg);
  return text;
}

// --- cv::FileStorage files (opencv-omnidir, opencv-fisheye) -----------------------------------

cv::FileNode RequireNode(const cv::FileStorage& fs, const std::string& file, const std::vector<std::string>& names) {
  for (const auto& n : names) {
    const cv::FileNode node = fs[n];
    if (!node.empty()) return node;
  }
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : " or ") + n;
  throw config::InputError(file, 0, names.front(), "missing required key (" + all + ")");
}

cv::Mat ReadMat(const cv::FileStorage& fs, const std::string& file, const std::vector<std::string>& names,
                int rows, int cols, const std::string& what) {
  const cv::FileNode node = RequireNode(fs, file, names);
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    m = cv::Mat();
  }
  if (m.empty() || !(m.total() == static_cast<std::size_t>(rows * cols)) ||
      (rows > 1 && (m.rows != rows || m.cols != cols))) {
    throw config::InputError(file, 0, node.name(), "must be " + what);
  }
  m.convertTo(m, CV_64F);
  for (int i = 0; i < static_cast<int>(m.total()); ++i) {
    if (!std::isfinite(m.at<double>(i))) throw config::InputError(file, 0, node.name(), "must hold finite numbers");
  }
  return m.reshape(1, rows);
}

double ReadReal(const cv::FileStorage& fs, const std::string& file, const std::string& name) {
  const cv::FileNode node = RequireNode(fs, file, {name});
  if (node.isReal() || node.isInt()) return static_cast<double>(node);
  // cv::omnidir::calibrate's xi is a 1x1 matrix.
  return ReadMat(fs, file, {name}, 1, 1, "a number or a 1x1 matrix").at<double>(0);
}

optics::ImageSize ReadSize(const cv::FileStorage& fs, const std::string& file) {
  optics::ImageSize size;
  for (const auto& [key, out] : {std::pair<std::string, int*>{"image_width", &size.width}, {"image_height", &size.height}}) {
    const cv::FileNode node = fs[key];
    if (node.empty()) {
      throw config::InputError(file, 0, key, "missing required key: the image size (image_width, image_height), as "
                                             "OpenCV's calibration samples write it");
    }
    if (!node.isInt()) throw config::InputError(file, 0, key, "must be an integer number of pixels");
    *out = static_cast<int>(node);
  }
  if (auto e = optics::ValidateImage(size)) throw config::InputError(file, 0, e->key == "image.width" ? "image_width" : "image_height", e->rule);
  return size;
}

cv::FileStorage OpenStorage(const std::string& file) {
  if (!std::filesystem::is_regular_file(file)) throw config::InputError(file, 0, "", "cannot open the file: no such file");
  try {
    cv::FileStorage fs(file, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw config::InputError(file, 0, "", "cannot read the file as a cv::FileStorage YAML file");
    return fs;
  } catch (const cv::Exception& e) {
    throw config::InputError(file, 0, "", std::string("not a cv::FileStorage YAML file: ") + e.err);
  }
}

optics::Pinhole PinholeFromK(const cv::Mat& k, const std::string& file, const std::string& key, double* skew) {
  if (k.at<double>(1, 0) != 0.0 || k.at<double>(2, 0) != 0.0 || k.at<double>(2, 1) != 0.0 || k.at<double>(2, 2) != 1.0) {
    throw config::InputError(file, 0, key, "must be a camera matrix [fx s cx; 0 fy cy; 0 0 1]");
  }
  if (skew) {
    *skew = k.at<double>(0, 1);
  } else if (k.at<double>(0, 1) != 0.0) {
    throw config::InputError(file, 0, key, "must have no skew (K(0, 1) = 0): omnisim's kannala_brandt has none");
  }
  return {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2)};
}

optics::Camera ImportOpenCv(const std::string& file, bool omnidir) {
  const cv::FileStorage fs = OpenStorage(file);
  const cv::Mat k = ReadMat(fs, file, {"K", "camera_matrix"}, 3, 3, "a 3x3 matrix");
  const cv::Mat d = ReadMat(fs, file, {"D", "distortion_coefficients"}, 1, 4, "4 numbers (" +
                            std::string(omnidir ? "k1, k2, p1, p2" : "k1, k2, k3, k4") + ")");
  const std::string k_key = fs["K"].empty() ? "camera_matrix" : "K";
  const std::string d_key = fs["D"].empty() ? "distortion_coefficients" : "D";
  const optics::ImageSize size = ReadSize(fs, file);
  if (omnidir) {
    optics::UnifiedCamera::Params p;
    p.image = size;
    p.pinhole = PinholeFromK(k, file, k_key, &p.skew);
    p.xi = ReadReal(fs, file, "xi");
    p.k1 = d.at<double>(0);
    p.k2 = d.at<double>(1);
    p.p1 = d.at<double>(2);
    p.p2 = d.at<double>(3);
    return WithField<optics::UnifiedCamera>(p, optics::UnifiedCamera::ThetaLimit(std::max(0.0, p.xi)), file,
                                            k_key + ", " + d_key + ", xi");
  }
  optics::KannalaBrandtCamera::Params p;
  p.image = size;
  p.pinhole = PinholeFromK(k, file, k_key, nullptr);
  p.k1 = d.at<double>(0);
  p.k2 = d.at<double>(1);
  p.k3 = d.at<double>(2);
  p.k4 = d.at<double>(3);
  return WithField<optics::KannalaBrandtCamera>(p, core::kPi, file, k_key + ", " + d_key);
}

std::string MatYaml(const std::string& name, int rows, int cols, const std::vector<double>& data) {
  std::string out = name + ": !!opencv-matrix\n   rows: " + std::to_string(rows) + "\n   cols: " +
                    std::to_string(cols) + "\n   dt: d\n   data: [ ";
  for (std::size_t i = 0; i < data.size(); ++i) out += (i ? ", " : "") + Num(data[i]);
  return out + " ]\n";
}

// --- OCamCalib's calib_results.txt ------------------------------------------------------------

optics::Camera ImportOcamCalib(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw config::InputError(file, 0, "", "cannot open the file");
  struct Row {
    int line;
    std::vector<double> values;
  };
  std::vector<Row> rows;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    const auto start = text.find_first_not_of(" \t\r");
    if (start == std::string::npos || text[start] == '#') continue;
    std::istringstream fields(text);
    Row row{number, {}};
    for (std::string w; fields >> w;) {
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw config::InputError(file, number, "", "expected numbers, but found '" + w + "'");
      }
      row.values.push_back(v);
    }
    rows.push_back(row);
  }
  const char* names[] = {"pol", "invpol", "center", "affine", "image size"};
  if (rows.size() != 5) {
    throw config::InputError(file, rows.size() < 5 ? 0 : rows[5].line, rows.size() < 5 ? names[rows.size()] : "",
                             "calib_results.txt holds five lines of numbers (pol, invpol, center, affine, image "
                             "size), but this file has " + std::to_string(rows.size()));
  }
  const auto polynomial = [&](const Row& row, const char* key) {
    const auto n = row.values.empty() ? -1.0 : row.values[0];
    if (!(n >= 1.0 && n == std::floor(n) && row.values.size() == static_cast<std::size_t>(n) + 1)) {
      throw config::InputError(file, row.line, key, "must be a count N followed by N coefficients, lowest degree first");
    }
    return std::vector<double>(row.values.begin() + 1, row.values.end());
  };
  const auto exactly = [&](const Row& row, const char* key, std::size_t n, const char* what) {
    if (row.values.size() != n) throw config::InputError(file, row.line, key, std::string("must be ") + what);
  };
  optics::ScaramuzzaCamera::Params p;
  p.pol = polynomial(rows[0], "pol");
  p.invpol = polynomial(rows[1], "invpol");
  exactly(rows[2], "center", 2, "two numbers, the row and the column of the centre");
  exactly(rows[3], "affine", 3, "three numbers, c, d and e");
  exactly(rows[4], "image size", 2, "two integers, the height and the width");
  p.xc = rows[2].values[0];
  p.yc = rows[2].values[1];
  p.c = rows[3].values[0];
  p.d = rows[3].values[1];
  p.e = rows[3].values[2];
  const double h = rows[4].values[0], w = rows[4].values[1];
  if (h != std::floor(h) || w != std::floor(w)) {
    throw config::InputError(file, rows[4].line, "image size", "must be two integers, the height and the width");
  }
  p.image = {static_cast<int>(w), static_cast<int>(h)};
  if (auto e = optics::ValidateImage(p.image)) throw config::InputError(file, rows[4].line, "image size", e->rule);
  // Name the file's line for the model's rules on the polynomial, centre and affine part.
  p.min_theta = 0.0;
  p.max_theta = 1.0 * core::kDegToRad;
  if (auto e = optics::ScaramuzzaCamera::Validate(p)) {
    const std::string& k = e->key;
    const int line = k.rfind("scaramuzza.pol", 0) == 0 ? rows[0].line
                     : k.rfind("scaramuzza.invpol", 0) == 0 ? rows[1].line
                     : (k == "scaramuzza.xc" || k == "scaramuzza.yc") ? rows[2].line : rows[3].line;
    const std::string key = k.rfind("scaramuzza.pol", 0) == 0 ? "pol"
                            : k.rfind("scaramuzza.invpol", 0) == 0 ? "invpol"
                            : (k == "scaramuzza.xc" || k == "scaramuzza.yc") ? "center" : "affine";
    throw config::InputError(file, line, key, e->rule);
  }
  return WithField<optics::ScaramuzzaCamera>(p, core::kPi, file, "pol");
}

std::string Poly(const std::vector<double>& c) {
  std::string out = std::to_string(c.size());
  for (const double x : c) out += " " + Num(x);
  return out;
}

std::string OcamCalibText(const optics::ScaramuzzaCamera::Params& p, const std::string& comments) {
  std::ostringstream t;
  t << Commented(comments) << "\n";
  t << "#polynomial coefficients for the DIRECT mapping function (ocam_model.ss in MATLAB). These are used by "
       "cam2world\n\n" << Poly(p.pol) << "\n\n";
  t << "#polynomial coefficients for the inverse mapping function (ocam_model.invpol in MATLAB). These are used by "
       "world2cam\n\n" << Poly(p.invpol) << "\n\n";
  t << "#center: \"row\" and \"column\", starting from 0 (C convention)\n\n" << Num(p.xc) << " " << Num(p.yc) << "\n\n";
  t << "#affine parameters \"c\", \"d\", \"e\"\n\n" << Num(p.c) << " " << Num(p.d) << " " << Num(p.e) << "\n\n";
  t << "#image size: \"height\" and \"width\"\n\n" << p.image.height << " " << p.image.width << "\n\n";
  return t.str();
}

// --- Kalibr camchain YAML ---------------------------------------------------------------------

optics::Camera ImportKalibr(const std::string& file, const std::string& name) {
  config::MapReader root = config::MapReader::FromFile(file);
  if (!root.IsMap(name)) {
    std::string cams;
    for (const auto& k : root.Keys()) cams += (cams.empty() ? "" : ", ") + k;
    throw root.Error(name, "missing: the camchain has no camera '" + name + "' (it has: " + cams + "); pick one with --camera");
  }
  config::MapReader cam = root.Map(name);
  // The rest of the camchain (T_cam_imu, rostopic, cam_overlaps, ...) is not the camera's
  // intrinsics and is left unread.
  const std::string model = cam.String("camera_model");
  const std::string distortion = cam.OptionalString("distortion_model").value_or("none");
  const std::vector<double> res = cam.NumberList("resolution", 2);
  if (res[0] != std::floor(res[0]) || res[1] != std::floor(res[1])) throw cam.Error("resolution", "must be two integers, width and height");
  const optics::ImageSize size{static_cast<int>(res[0]), static_cast<int>(res[1])};
  if (auto e = optics::ValidateImage(size)) throw cam.Error("resolution", e->rule);
  const std::size_t n_dist = distortion == "none" ? 0 : distortion == "fov" ? 1 : 4;
  if (distortion != "none" && distortion != "radtan" && distortion != "equidistant") {
    throw cam.Error("distortion_model", "must be radtan, equidistant or none (omnisim has no '" + distortion + "' model)");
  }
  const std::vector<double> dist =
      n_dist == 0 ? (cam.Has("distortion_coeffs") ? cam.NumberList("distortion_coeffs", 0, 0) : std::vector<double>{})
                  : cam.NumberList("distortion_coeffs", n_dist);
  const auto fail = [&](const std::string& key, const core::ParamError& e) {
    return cam.Error(key, "makes a camera that cannot exist: " + e.Message());
  };
  if (model == "eucm") {
    throw cam.Error("camera_model", "eucm (the extended unified model) is not one of omnisim's models: calibrate as ds "
                                    "(double sphere) or omni instead");
  }
  if (model == "omni" || (model == "pinhole" && distortion != "equidistant")) {
    if (distortion == "equidistant") throw cam.Error("distortion_model", "must be radtan or none for the omni model");
    const std::vector<double> k = cam.NumberList("intrinsics", model == "omni" ? 5 : 4);
    optics::UnifiedCamera::Params p;
    p.image = size;
    const std::size_t o = model == "omni" ? 1 : 0;
    p.xi = model == "omni" ? k[0] : 0.0;
    p.pinhole = {k[o], k[o + 1], k[o + 2], k[o + 3]};
    if (!dist.empty()) {
      p.k1 = dist[0];
      p.k2 = dist[1];
      p.p1 = dist[2];
      p.p2 = dist[3];
    }
    p.max_theta = 1.0 * core::kDegToRad;
    if (auto e = optics::UnifiedCamera::Validate(p)) throw fail(e->key.rfind("unified.k", 0) == 0 || e->key.rfind("unified.p", 0) == 0 ? "distortion_coeffs" : "intrinsics", *e);
    return WithField<optics::UnifiedCamera>(p, optics::UnifiedCamera::ThetaLimit(p.xi), file, name + ".intrinsics");
  }
  if (model == "pinhole") {  // + equidistant: Kannala-Brandt
    const std::vector<double> k = cam.NumberList("intrinsics", 4);
    optics::KannalaBrandtCamera::Params p;
    p.image = size;
    p.pinhole = {k[0], k[1], k[2], k[3]};
    p.k1 = dist[0];
    p.k2 = dist[1];
    p.k3 = dist[2];
    p.k4 = dist[3];
    p.max_theta = 1.0 * core::kDegToRad;
    if (auto e = optics::KannalaBrandtCamera::Validate(p)) throw fail(e->key.rfind("pinhole", 0) == 0 ? "intrinsics" : "distortion_coeffs", *e);
    return WithField<optics::KannalaBrandtCamera>(p, core::kPi, file, name + ".intrinsics");
  }
  if (model == "ds") {
    if (distortion != "none") throw cam.Error("distortion_model", "must be none for the ds model");
    const std::vector<double> k = cam.NumberList("intrinsics", 6);
    optics::DoubleSphereCamera::Params p;
    p.image = size;
    p.xi = k[0];
    p.alpha = k[1];
    p.pinhole = {k[2], k[3], k[4], k[5]};
    p.max_theta = 1.0 * core::kDegToRad;
    if (auto e = optics::DoubleSphereCamera::Validate(p)) throw fail("intrinsics", *e);
    return WithField<optics::DoubleSphereCamera>(p, optics::DoubleSphereCamera::ThetaLimit(p.xi, p.alpha), file,
                                                 name + ".intrinsics");
  }
  throw cam.Error("camera_model", "must be omni, ds, pinhole or eucm, but it is '" + model + "'");
}

std::string KalibrText(const optics::Camera& camera, const std::string& comments) {
  std::ostringstream t;
  t << Commented(comments) << "cam0:\n";
  const auto& size = camera.image();
  if (const auto* u = std::get_if<optics::UnifiedCamera>(&camera.model())) {
    const auto& p = u->params();
    t << "  camera_model: " << (p.xi == 0.0 ? "pinhole" : "omni") << "\n  intrinsics: "
      << List(p.xi == 0.0 ? std::vector<double>{p.pinhole.fx, p.pinhole.fy, p.pinhole.cx, p.pinhole.cy}
                          : std::vector<double>{p.xi, p.pinhole.fx, p.pinhole.fy, p.pinhole.cx, p.pinhole.cy})
      << "\n  distortion_model: radtan\n  distortion_coeffs: " << List({p.k1, p.k2, p.p1, p.p2}) << "\n";
  } else if (const auto* k = std::get_if<optics::KannalaBrandtCamera>(&camera.model())) {
    const auto& p = k->params();
    t << "  camera_model: pinhole\n  intrinsics: " << List({p.pinhole.fx, p.pinhole.fy, p.pinhole.cx, p.pinhole.cy})
      << "\n  distortion_model: equidistant\n  distortion_coeffs: " << List({p.k1, p.k2, p.k3, p.k4}) << "\n";
  } else if (const auto* d = std::get_if<optics::DoubleSphereCamera>(&camera.model())) {
    const auto& p = d->params();
    t << "  camera_model: ds\n  intrinsics: "
      << List({p.xi, p.alpha, p.pinhole.fx, p.pinhole.fy, p.pinhole.cx, p.pinhole.cy})
      << "\n  distortion_model: none\n  distortion_coeffs: []\n";
  } else {
    throw std::logic_error("KalibrText: no Kalibr model");
  }
  t << "  resolution: [" << size.width << ", " << size.height << "]\n";
  return t.str();
}

// --- the conversions ---------------------------------------------------------------------------

const char* const kFormats = "opencv-omnidir, opencv-fisheye, ocamcalib or kalibr";

struct Converted {
  optics::Camera camera;
  std::string how;  // comment lines: exact or fitted, with the residuals
};

std::string Residuals(const optics::FitReport& r) {
  char text[200];
  std::snprintf(text, sizeof text, "residual over %d samples: RMS %.4f px, max %.4f px", r.samples, r.rms_px, r.max_px);
  return text;
}

// `camera` as the toolbox model `target`: itself, the exact conversion, or a fit.
Converted ToModel(const optics::Camera& camera, const std::string& target) {
  if (camera.model_name() == target) return {camera, "the same model: copied exactly"};
  if (target == "unified") {
    if (const auto* h = std::get_if<optics::HyperbolicCamera>(&camera.model())) {
      const auto conversion = optics::UnifiedFromHyperbolic(h->params());
      const optics::Camera unified{optics::UnifiedCamera(conversion.params)};
      const optics::FitReport check = optics::MeasureFit(camera, unified, conversion.unified_R_hyperbolic);
      return {unified,
              "exact: the hyperbolic mirror is a unified camera (docs/cameras.md): xi = 2e / (1 + e^2), fx' = fx k,\n"
              "fy' = -fy k (a mirror image), k = b^2 / (a^2 + c^2); frame: the mirror's turned by pi about x,\n"
              "p = (x, -y, -z). Check, " + Residuals(check)};
    }
  }
  const optics::FitResult fit = optics::FitToolboxModel(camera, target);
  const Eigen::Matrix3d r = optics::FitFrame(camera, target);
  std::ostringstream frame;
  frame << "frame: p_" << target << " = [" << r.row(0) << "; " << r.row(1) << "; " << r.row(2) << "] p_sensor";
  return {fit.camera, "least-squares fit: " + fit.report.method + "\n" + Residuals(fit.report) + "\n" + frame.str() +
                          (camera.is_central() ? "" : "\n(the camera is not central: the residual is how wrong a central model is for it)")};
}

// The toolbox model a format holds, for `camera`.
std::string TargetModel(const optics::Camera& camera, const std::string& format) {
  if (format == "opencv-omnidir") return "unified";
  if (format == "opencv-fisheye") return "kannala_brandt";
  if (format == "ocamcalib") return "scaramuzza";
  // kalibr: omni for the mirrors and unified cameras, ds for double sphere, else equidistant.
  const std::string m(camera.model_name());
  if (m == "hyperbolic" || m == "conical" || m == "unified" || m == "perspective") return "unified";
  if (m == "double_sphere") return "double_sphere";
  return "kannala_brandt";
}

void WriteWhole(const std::string& out, const std::string& text) {
  const std::filesystem::path partial = out + ".partial";
  {
    std::ofstream f(partial, std::ios::binary);
    f << text;
    if (!f.flush()) {
      std::filesystem::remove(partial);
      throw config::InputError(out, 0, "--out", "cannot write the file");
    }
  }
  std::filesystem::rename(partial, out);
}

// FORMAT of camera import and export: one of kFormats, or a usage error.
void CheckFormat(const std::string& format) {
  if (format != "opencv-omnidir" && format != "opencv-fisheye" && format != "ocamcalib" && format != "kalibr") {
    throw UsageError{"FORMAT must be " + std::string(kFormats) + ", but it is '" + format + "'"};
  }
}

int RunCameraImport(const Args& args) {
  std::string format, file, out, name = "cam0";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--out") {
      out = OptionValue(args, &i, "CAMERA.yaml");
    } else if (a == "--camera") {
      name = OptionValue(args, &i, "a camchain camera name (cam0)");
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (format.empty()) {
      format = a;
    } else if (file.empty()) {
      file = a;
    } else {
      throw UsageError{"unexpected argument '" + a + "'"};
    }
  }
  if (format.empty() || file.empty()) throw UsageError{"expected: camera import FORMAT FILE --out CAMERA.yaml"};
  if (out.empty()) throw UsageError{"expected --out CAMERA.yaml"};
  CheckFormat(format);
  CheckOutputFile(out, "--out");
  const optics::Camera camera = format == "opencv-omnidir"   ? ImportOpenCv(file, true)
                                : format == "opencv-fisheye" ? ImportOpenCv(file, false)
                                : format == "ocamcalib"      ? ImportOcamCalib(file)
                                                             : ImportKalibr(file, name);
  const std::string comments = "Imported by `omnisim camera import " + format + "` from " +
                               std::filesystem::path(file).filename().string() + " (docs/cameras.md).\n" +
                               FieldNote(camera);
  WriteWhole(out, CameraYaml(camera, comments));
  std::printf("wrote %s (%s camera, %dx%d)\n", out.c_str(), std::string(camera.model_name()).c_str(),
              camera.image().width, camera.image().height);
  return kOk;
}

int RunCameraExport(const Args& args) {
  std::string camera_file, format, out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--out") {
      out = OptionValue(args, &i, "FILE");
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (camera_file.empty()) {
      camera_file = a;
    } else if (format.empty()) {
      format = a;
    } else {
      throw UsageError{"unexpected argument '" + a + "'"};
    }
  }
  if (camera_file.empty() || format.empty()) throw UsageError{"expected: camera export CAMERA.yaml FORMAT --out FILE"};
  if (out.empty()) throw UsageError{"expected --out FILE"};
  CheckFormat(format);
  CheckOutputFile(out, "--out");
  const optics::Camera camera = config::LoadCameraFile(camera_file);
  const std::string target = TargetModel(camera, format);
  const Converted c = [&] {
    try {
      return ToModel(camera, target);
    } catch (const std::runtime_error& e) {
      throw config::InputError(camera_file, 0, "model",
                               "cannot be exported as " + format + " (" + target + "): " + e.what());
    }
  }();
  const std::string header = "Exported by `omnisim camera export` from " +
                             std::filesystem::path(camera_file).filename().string() + " (" +
                             std::string(camera.model_name()) + ") as " + target + ".\n" + c.how +
                             "\nThe field (omnisim's min/max_theta_deg) is not part of this format.";
  std::string text;
  if (format == "opencv-omnidir" || format == "opencv-fisheye") {
    std::vector<double> k, d;
    double xi = 0.0;
    if (const auto* u = std::get_if<optics::UnifiedCamera>(&c.camera.model())) {
      const auto& p = u->params();
      k = {p.pinhole.fx, p.skew, p.pinhole.cx, 0, p.pinhole.fy, p.pinhole.cy, 0, 0, 1};
      d = {p.k1, p.k2, p.p1, p.p2};
      xi = p.xi;
    } else {
      const auto& p = std::get<optics::KannalaBrandtCamera>(c.camera.model()).params();
      k = {p.pinhole.fx, 0, p.pinhole.cx, 0, p.pinhole.fy, p.pinhole.cy, 0, 0, 1};
      d = {p.k1, p.k2, p.k3, p.k4};
    }
    text = "%YAML:1.0\n---\n" + Commented(header) + "image_width: " + std::to_string(c.camera.image().width) +
           "\nimage_height: " + std::to_string(c.camera.image().height) + "\n" + MatYaml("K", 3, 3, k) +
           MatYaml("D", 1, 4, d) + (format == "opencv-omnidir" ? "xi: " + Num(xi) + "\n" : "");
  } else if (format == "ocamcalib") {
    text = OcamCalibText(std::get<optics::ScaramuzzaCamera>(c.camera.model()).params(), header);
  } else {
    if (const auto* u = std::get_if<optics::UnifiedCamera>(&c.camera.model()); u && u->params().skew != 0.0) {
      throw config::InputError(camera_file, 0, "unified.s", "must be 0 for kalibr, whose omni model has no skew");
    }
    text = KalibrText(c.camera, header);
  }
  WriteWhole(out, text);
  std::printf("wrote %s (%s as %s)\n", out.c_str(), std::string(camera.model_name()).c_str(), target.c_str());
  std::printf("%s", Commented(c.how, "  ").c_str());
  return kOk;
}

}  // namespace

int RunCamera(const Args& args) {
  if (!args.empty() && args[0] == "import") return RunCameraImport(Args(args.begin() + 1, args.end()));
  if (!args.empty() && args[0] == "export") return RunCameraExport(Args(args.begin() + 1, args.end()));
  std::string camera_file, out;
  render::CameraGridOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
      return args[++i];
    };
    if (a == "--out") {
      out = value();
    } else if (a == "--azimuth-step") {
      options.azimuth_step_deg = ParseNumber(value(), a);
    } else if (a == "--polar-step") {
      options.polar_step_deg = ParseNumber(value(), a);
    } else if (a == "--no-legend") {
      options.legend = false;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (camera_file.empty()) {
      camera_file = a;
    } else {
      throw UsageError{"unexpected argument '" + a + "'"};
    }
  }
  if (camera_file.empty()) throw UsageError{"expected CAMERA.yaml"};
  if (out.empty()) throw UsageError{"expected --out GRID.png"};
  for (const double step : {options.azimuth_step_deg, options.polar_step_deg}) {
    if (!(step >= 0.5 && step <= 90.0)) {
      throw UsageError{"--azimuth-step and --polar-step must lie in [0.5, 90] degrees"};
    }
  }
  const std::filesystem::path out_path(out);
  if (out_path.extension() != ".png") {
    throw config::InputError(out, 0, "--out", "the grid image must be a .png file");
  }
  const auto dir = out_path.has_parent_path() ? out_path.parent_path() : ".";
  if (!std::filesystem::is_directory(dir)) {
    throw config::InputError(out, 0, "--out", "the folder '" + dir.string() + "' does not exist");
  }
  CheckOutputFile(out, "--out");
  const optics::Camera camera = config::LoadCameraFile(camera_file);
  const cv::Mat image = render::DrawCameraGrid(camera, options);
  // Write beside the target and rename, so that a failed write leaves no partial file.
  const std::filesystem::path partial = out_path.string() + ".partial.png";
  if (!cv::imwrite(partial.string(), image)) {
    std::filesystem::remove(partial);
    throw config::InputError(out, 0, "--out", "cannot write the image");
  }
  std::filesystem::rename(partial, out_path);
  std::printf("wrote %s (%dx%d, %s camera)\n", out.c_str(), image.cols, image.rows,
              std::string(camera.model_name()).c_str());
  return kOk;
}

namespace {

// --- calibrate-check: OpenCV calibrates omnisim's rendered checkerboards ----------------------

// The board is scene/checkerboard.h's (9 x 7 squares of 35 mm), the scene files' `checkerboard:`.
using Board = scene::Checkerboard;

// Its inner corners as OpenCV's points.
std::vector<cv::Point3d> CornersCv(const Board& b) {
  std::vector<cv::Point3d> out;
  for (const Eigen::Vector3d& c : b.Corners()) out.emplace_back(c.x(), c.y(), c.z());
  return out;
}

bool IsMirrorModel(const optics::Camera& c) {
  const std::string m(c.model_name());
  return m == "hyperbolic" || m == "conical" || m == "unified";
}

// Seeded board poses (sensor_T_board) that put the whole board inside the image, at least
// 110 px (or 30 % of a small image's height) across, facing the camera.
std::vector<Eigen::Isometry3d> BoardPoses(const optics::Camera& camera, const Board& board, int views,
                                          std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto& image = camera.image();
  const bool lens = !IsMirrorModel(camera);
  // The direction the image centre sees: cv::fisheye images only the half-space in front of it.
  const auto centre_ray = camera.Unproject(camera.principal_point());
  const optics::Vec3 axis_dir = centre_ray ? centre_ray->direction : optics::Vec3(0, 0, 1);
  std::vector<Eigen::Isometry3d> poses;
  for (int tries = 0; static_cast<int>(poses.size()) < views && tries < 20000; ++tries) {
    const optics::Vec2 px(unit(rng) * (image.width - 1), unit(rng) * (image.height - 1));
    const auto ray = camera.Unproject(px);
    if (!ray) continue;
    const optics::Vec3 d = ray->direction;
    if (lens && d.dot(axis_dir) < std::cos(60.0 * core::kDegToRad)) continue;  // cv::fisheye: z > 0 only
    // 0.18 to 1.2 m, log-uniform: near for the wide cameras, farther for the narrow ones.
    const double distance = 0.18 * std::exp(std::log(1.2 / 0.18) * unit(rng));
    // The board's normal towards the camera, tilted up to 30 degrees; a random turn in its plane.
    optics::Vec3 axis = d.unitOrthogonal();
    axis = Eigen::AngleAxisd(2.0 * core::kPi * unit(rng), d) * axis;
    const Eigen::Matrix3d tilt = Eigen::AngleAxisd(30.0 * core::kDegToRad * unit(rng), axis).toRotationMatrix();
    const optics::Vec3 z_b = tilt * (-d);
    optics::Vec3 x_b = z_b.unitOrthogonal();
    x_b = Eigen::AngleAxisd(2.0 * core::kPi * unit(rng), z_b) * x_b;
    Eigen::Matrix3d r;
    r.col(0) = x_b;
    r.col(1) = z_b.cross(x_b);
    r.col(2) = z_b;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = distance * d - r * board.Centre();
    // Every corner of the white margin and every inner corner imaged, 4 px inside the image.
    bool ok = true;
    double u_min = 1e9, u_max = -1e9, v_min = 1e9, v_max = -1e9;
    std::vector<cv::Point3d> probe = CornersCv(board);
    const double s = board.square;
    for (const double x : {-1.5 * s, (board.cols - 0.5) * s}) {
      for (const double y : {-1.5 * s, (board.rows - 0.5) * s}) probe.emplace_back(x, y, 0.0);
    }
    for (const auto& c : probe) {
      const auto q = camera.Project(t * optics::Vec3(c.x, c.y, c.z));
      if (!q || q->x() < 4 || q->y() < 4 || q->x() > image.width - 5 || q->y() > image.height - 5) {
        ok = false;
        break;
      }
      u_min = std::min(u_min, q->x());
      u_max = std::max(u_max, q->x());
      v_min = std::min(v_min, q->y());
      v_max = std::max(v_max, q->y());
    }
    const double min_extent = std::min(110.0, 0.3 * std::min(image.width, image.height));
    if (!ok || std::max(u_max - u_min, v_max - v_min) < min_extent) continue;
    poses.push_back(t);
  }
  return poses;
}

int CalibrateCheck(const Args& args) {
  std::string camera_file, save;
  int views = 20;
  std::uint32_t seed = 1;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--views") {
      const double v = ParseNumber(OptionValue(args, &i, "a number of views"), a);
      if (!(v >= 4 && v <= 200 && v == std::floor(v))) throw UsageError{"--views must be an integer in [4, 200]"};
      views = static_cast<int>(v);
    } else if (a == "--seed") {
      const double v = ParseNumber(OptionValue(args, &i, "a seed"), a);
      if (!(v >= 0 && v < 4294967296.0 && v == std::floor(v))) throw UsageError{"--seed must be an integer >= 0"};
      seed = static_cast<std::uint32_t>(v);
    } else if (a == "--save") {
      save = OptionValue(args, &i, "a folder for the rendered views");
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"unknown option '" + a + "'"};
    } else if (camera_file.empty()) {
      camera_file = a;
    } else {
      throw UsageError{"unexpected argument '" + a + "'"};
    }
  }
  if (camera_file.empty()) throw UsageError{"expected CAMERA.yaml"};
  if (!save.empty() && !std::filesystem::is_directory(save)) {
    throw config::InputError(save, 0, "--save", "the folder does not exist");
  }
  const optics::Camera camera = config::LoadCameraFile(camera_file);
  const bool mirror = IsMirrorModel(camera);
  const Board board;
  // Candidate poses: four for each view wanted; views are rendered until `views` of them have
  // their corners found.
  const std::vector<Eigen::Isometry3d> poses = BoardPoses(camera, board, 4 * views, seed);
  if (static_cast<int>(poses.size()) < views) {
    throw config::InputError(camera_file, 0, "", "found only " + std::to_string(poses.size()) +
                                                     " board poses the camera sees whole (wanted " +
                                                     std::to_string(views) + ")");
  }
  scene::Scene s;
  s.world.primitives = scene::CheckerboardPrimitives(board, Eigen::Isometry3d::Identity(), "board");
  s.cameras.push_back({"camera", camera_file, camera, {}, "", poses[0].inverse()});
  render::Renderer renderer(s);
  const cv::Size pattern(board.cols - 1, board.rows - 1);
  std::vector<cv::Mat> object_points, image_points;
  int found = 0;
  std::size_t rendered = 0;
  for (std::size_t v = 0; v < poses.size() && found < views; ++v) {
    ++rendered;
    renderer.SetCameraMount(0, poses[v].inverse());
    render::RenderOutputs out;
    render::OutputSelection only_colour;
    only_colour.ids = false;
    only_colour.distance = false;
    renderer.Render(0, {}, &out, only_colour);
    cv::Mat grey;
    cv::cvtColor(out.colour, grey, cv::COLOR_BGR2GRAY);
    if (!save.empty()) cv::imwrite(save + "/view_" + std::to_string(v) + ".png", out.colour);
    std::vector<cv::Point2f> corners;
    // OpenCV's sector-based detector (accurate to a fraction of a pixel on its own), else the
    // classic one refined by cornerSubPix.
    if (!cv::findChessboardCornersSB(grey, pattern, corners, cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
      if (!cv::findChessboardCorners(grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
        continue;
      }
      cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
    }
    ++found;
    cv::Mat obj(1, static_cast<int>(corners.size()), CV_64FC3), img(1, static_cast<int>(corners.size()), CV_64FC2);
    const std::vector<cv::Point3d> world = CornersCv(board);
    for (std::size_t k = 0; k < corners.size(); ++k) {
      obj.at<cv::Vec3d>(0, static_cast<int>(k)) = cv::Vec3d(world[k].x, world[k].y, world[k].z);
      img.at<cv::Vec2d>(0, static_cast<int>(k)) = cv::Vec2d(corners[k].x, corners[k].y);
    }
    object_points.push_back(obj);
    image_points.push_back(img);
  }
  std::printf("calibrate-check %s: %s camera, %dx%d; board %dx%d squares of %.0f mm; %d of %zu views' corners found "
              "(seed %u)\n",
              camera_file.c_str(), std::string(camera.model_name()).c_str(), camera.image().width,
              camera.image().height, board.cols, board.rows, 1000.0 * board.square, found, rendered, seed);
  if (found < 4) {
    std::printf("too few views with corners to calibrate\n");
    return kNoResult;
  }
  const cv::Size size(camera.image().width, camera.image().height);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-10);
  if (mirror) {
    const Converted exact = ToModel(camera, "unified");
    const auto& e = std::get<optics::UnifiedCamera>(exact.camera.model()).params();
    const bool hyperbolic = camera.model_name() == "hyperbolic";
    std::printf("  %s: xi %.6f, fx %.4f, |fy| %.4f, cx %.4f, cy %.4f, D [%.3g, %.3g, %.3g, %.3g]\n",
                hyperbolic ? "exact (UnifiedFromHyperbolic)" : "omnisim's own unified form", e.xi, e.pinhole.fx,
                std::abs(e.pinhole.fy), e.pinhole.cx, e.pinhole.cy, e.k1, e.k2, e.p1, e.p2);
    if (!hyperbolic) std::printf("%s", Commented(exact.how, "    ").c_str());
    bool met = false;
    // Twice: the distortion free (what a user would run), then fixed at the exact model's 0
    // (the unified model's xi, focal length and k1 are strongly correlated over a partial
    // field, so the free run may trade one for another at the same residual).
    for (const bool fix_distortion : {false, true}) {
      if (fix_distortion && (e.k1 != 0.0 || e.k2 != 0.0 || e.p1 != 0.0 || e.p2 != 0.0)) continue;
      cv::Mat k, d, xi;
      std::vector<cv::Mat> rvecs, tvecs;
      const int flags = cv::omnidir::CALIB_FIX_SKEW |
                        (fix_distortion ? cv::omnidir::CALIB_FIX_K1 | cv::omnidir::CALIB_FIX_K2 |
                                              cv::omnidir::CALIB_FIX_P1 | cv::omnidir::CALIB_FIX_P2
                                        : 0);
      if (fix_distortion) d = cv::Mat::zeros(1, 4, CV_64F);
      const double rms = cv::omnidir::calibrate(object_points, image_points, size, k, xi, d, rvecs, tvecs, flags, criteria);
      const double cxi = xi.at<double>(0), fx = k.at<double>(0, 0), fy = k.at<double>(1, 1);
      std::printf("cv::omnidir::calibrate (%s): RMS reprojection error %.4f px\n",
                  fix_distortion ? "D fixed at 0, as the exact model" : "D free", rms);
      std::printf("  recovered: xi %.6f, fx %.4f, fy %.4f, cx %.4f, cy %.4f, D [%.3g, %.3g, %.3g, %.3g]\n", cxi, fx, fy,
                  k.at<double>(0, 2), k.at<double>(1, 2), d.at<double>(0), d.at<double>(1), d.at<double>(2),
                  d.at<double>(3));
      const double dxi = 100.0 * (cxi - e.xi) / e.xi, dfx = 100.0 * (fx - e.pinhole.fx) / e.pinhole.fx,
                   dfy = 100.0 * (fy - std::abs(e.pinhole.fy)) / std::abs(e.pinhole.fy);
      const bool ok = std::abs(dxi) < 1.0 && std::abs(dfx) < 0.5 && std::abs(dfy) < 0.5 && rms < 0.2;
      std::printf("  difference: xi %+.3f %%, fx %+.3f %%, fy %+.3f %%; targets (xi within 1 %%, focal lengths within "
                  "0.5 %%, RMS under 0.2 px): %s\n", dxi, dfx, dfy, ok ? "met" : "missed");
      met = met || (fix_distortion && ok);
    }
    std::printf("  (fy is recovered positive: a mirror image calibrated with positive focal lengths describes the "
                "world mirrored, docs/cameras.md)\n");
    if (hyperbolic) std::printf("targets %s\n", met ? "met" : "MISSED");
  } else {
    const Converted fit = ToModel(camera, "kannala_brandt");
    const auto& e = std::get<optics::KannalaBrandtCamera>(fit.camera.model()).params();
    const cv::Matx33d k_guess(e.pinhole.fx, 0, e.pinhole.cx, 0, e.pinhole.fy, e.pinhole.cy, 0, 0, 1);
    const cv::Vec4d d_guess(e.k1, e.k2, e.k3, e.k4);
    std::vector<cv::Mat> obj3, img2;
    int dropped = 0;
    for (std::size_t v = 0; v < object_points.size(); ++v) {
      // cv::fisheye's own start (InitExtrinsics) fails on some views ("fabs(norm_u1) > 0"):
      // keep those whose extrinsics it can start from, with the intrinsics fixed at the guess.
      std::vector<cv::Mat> one_obj = {object_points[v].reshape(3, 1)}, one_img = {image_points[v].reshape(2, 1)};
      cv::Matx33d k1 = k_guess;
      cv::Vec4d d1 = d_guess;
      std::vector<cv::Vec3d> r1, t1;
      try {
        cv::fisheye::calibrate(one_obj, one_img, size, k1, d1, r1, t1,
                               cv::fisheye::CALIB_USE_INTRINSIC_GUESS | cv::fisheye::CALIB_FIX_INTRINSIC, criteria);
      } catch (const cv::Exception&) {
        ++dropped;
        continue;
      }
      obj3.push_back(one_obj[0]);
      img2.push_back(one_img[0]);
    }
    if (dropped > 0) std::printf("  %d view(s) dropped: cv::fisheye cannot start their extrinsics\n", dropped);
    if (obj3.size() < 4) {
      std::printf("too few views for cv::fisheye::calibrate\n");
      return kNoResult;
    }
    cv::Matx33d k = k_guess;
    cv::Vec4d d(0, 0, 0, 0);
    std::vector<cv::Vec3d> rvecs, tvecs;
    double rms = 0.0;
    try {
      rms = cv::fisheye::calibrate(obj3, img2, size, k, d, rvecs, tvecs,
                                   cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW |
                                       cv::fisheye::CALIB_USE_INTRINSIC_GUESS,
                                   criteria);
    } catch (const cv::Exception& x) {
      std::printf("cv::fisheye::calibrate failed: %s\n", x.what());
      return kNoResult;
    }
    std::printf("cv::fisheye::calibrate: RMS reprojection error %.4f px\n", rms);
    std::printf("  recovered: fx %.4f, fy %.4f, cx %.4f, cy %.4f, D [%.5g, %.5g, %.5g, %.5g]\n", k(0, 0), k(1, 1),
                k(0, 2), k(1, 2), d[0], d[1], d[2], d[3]);
    std::printf("  omnisim's own kannala_brandt form: fx %.4f, fy %.4f, cx %.4f, cy %.4f, D [%.5g, %.5g, %.5g, %.5g]\n",
                e.pinhole.fx, e.pinhole.fy, e.pinhole.cx, e.pinhole.cy, e.k1, e.k2, e.k3, e.k4);
    std::printf("%s", Commented(fit.how, "    ").c_str());
    std::printf("  model mismatch: cv::fisheye fits theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8) to the %s's "
                "projection; the line above is how far that polynomial can be from it over the whole image. The "
                "boards are seen within 60 degrees of the axis only (cv::fisheye takes theta from x / z), so the "
                "recovered k1..k4 describe that part of the field.\n",
                std::string(camera.model_name()).c_str());
  }
  return kOk;
}

}  // namespace

int RunCalibrateCheck(const Args& args) { return CalibrateCheck(args); }

}  // namespace omnisim::cli
