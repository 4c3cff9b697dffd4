#include "omnisim/render/camera_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"

namespace omnisim::render {
namespace {

// Distance in pixels from a pixel to the nearest line value = k * step, given the value and its
// gradient magnitude there; `period` handles the azimuth's wrap-around.
double LineDistance(double value, double gradient, double step) {
  const double offset = std::abs(value - step * std::round(value / step));
  return gradient > 1e-12 ? offset / gradient : 1e9;
}

double WrappedDifference(double a, double b) {
  double d = a - b;
  while (d > 180.0) d -= 360.0;
  while (d < -180.0) d += 360.0;
  return d;
}

void Blend(cv::Vec3b& pixel, const cv::Vec3b& colour, double alpha) {
  alpha = std::clamp(alpha, 0.0, 1.0);
  for (int k = 0; k < 3; ++k) {
    pixel[k] = static_cast<uchar>(std::lround((1.0 - alpha) * pixel[k] + alpha * colour[k]));
  }
}

std::vector<std::string> LegendLines(const optics::Camera& camera,
                                     const CameraGridOptions& options) {
  std::ostringstream head;
  head << camera.model_name() << " " << camera.image().width << "x" << camera.image().height
       << (camera.is_central() ? ", central" : ", non-central");
  std::ostringstream az;
  az << "azimuth every " << options.azimuth_step_deg << " deg (red +x, green +y)";
  std::ostringstream polar;
  polar << "polar angle every " << options.polar_step_deg << " deg from +z (yellow: 90)";
  return {head.str(), az.str(), polar.str(), "grey: sees nothing, dark red: blind zone"};
}

}  // namespace

cv::Mat DrawCameraGrid(const optics::Camera& camera, const CameraGridOptions& options) {
  const int width = camera.image().width;
  const int height = camera.image().height;
  cv::Mat1b valid(height, width, uchar{0});
  cv::Mat1d azimuth(height, width, 0.0);  // degrees
  cv::Mat1d polar(height, width, 0.0);    // degrees
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const auto ray = camera.Unproject({u, v});
      if (!ray) continue;
      const optics::Vec3& d = ray->direction;
      valid(v, u) = 255;
      azimuth(v, u) = std::atan2(d.y(), d.x()) * core::kRadToDeg;
      polar(v, u) = std::acos(std::clamp(d.z(), -1.0, 1.0)) * core::kRadToDeg;
    }
  }

  // Pixels that see nothing: the part connected to the image border is outside the rim (or
  // the lens circle); enclosed parts are the blind zone.
  cv::Mat1b invalid;
  cv::bitwise_not(valid, invalid);
  cv::Mat1i labels;
  const int count = cv::connectedComponents(invalid, labels, 8, CV_32S);
  std::vector<bool> touches_border(static_cast<std::size_t>(count), false);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if ((u == 0 || v == 0 || u == width - 1 || v == height - 1) && invalid(v, u)) {
        touches_border[static_cast<std::size_t>(labels(v, u))] = true;
      }
    }
  }

  const cv::Vec3b kOutside(64, 64, 64), kBlind(30, 30, 110), kUpper(235, 215, 190),
      kLower(180, 205, 215), kLine(90, 90, 90), kHorizon(0, 215, 255), kAxisX(40, 40, 220),
      kAxisY(40, 170, 40), kEdge(20, 20, 20);
  cv::Mat3b image(height, width);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      cv::Vec3b& pixel = image(v, u);
      if (!valid(v, u)) {
        pixel = touches_border[static_cast<std::size_t>(labels(v, u))] ? kOutside : kBlind;
        continue;
      }
      pixel = polar(v, u) < 90.0 ? kUpper : kLower;
      // Central differences where the neighbours are valid, one-sided otherwise.
      const auto gradient = [&](const cv::Mat1d& f, bool wrap) {
        double gu = 0.0, gv = 0.0;
        const int u0 = u > 0 && valid(v, u - 1) ? u - 1 : u;
        const int u1 = u + 1 < width && valid(v, u + 1) ? u + 1 : u;
        const int v0 = v > 0 && valid(v - 1, u) ? v - 1 : v;
        const int v1 = v + 1 < height && valid(v + 1, u) ? v + 1 : v;
        if (u1 != u0) {
          const double d = f(v, u1) - f(v, u0);
          gu = (wrap ? WrappedDifference(f(v, u1), f(v, u0)) : d) / (u1 - u0);
        }
        if (v1 != v0) {
          const double d = f(v1, u) - f(v0, u);
          gv = (wrap ? WrappedDifference(f(v1, u), f(v0, u)) : d) / (v1 - v0);
        }
        return std::hypot(gu, gv);
      };
      const double g_polar = gradient(polar, false);
      const double g_azimuth = gradient(azimuth, true);
      const double polar_dist = LineDistance(polar(v, u), g_polar, options.polar_step_deg);
      const double azimuth_dist =
          LineDistance(azimuth(v, u), g_azimuth, options.azimuth_step_deg);
      Blend(pixel, kLine, 1.0 - polar_dist / 0.8);
      Blend(pixel, kLine, 1.0 - azimuth_dist / 0.8);
      const double horizon_dist = g_polar > 1e-12 ? std::abs(polar(v, u) - 90.0) / g_polar : 1e9;
      Blend(pixel, kHorizon, 1.6 - horizon_dist / 1.2);
      const double x_dist = g_azimuth > 1e-12 ? std::abs(azimuth(v, u)) / g_azimuth : 1e9;
      const double y_dist =
          g_azimuth > 1e-12 ? std::abs(azimuth(v, u) - 90.0) / g_azimuth : 1e9;
      Blend(pixel, kAxisX, 1.6 - x_dist / 1.2);
      Blend(pixel, kAxisY, 1.6 - y_dist / 1.2);
    }
  }
  // Outline of the region that sees something: the rim, the lens circle, the blind zone.
  cv::Mat1b eroded;
  cv::erode(valid, eroded, cv::Mat());
  cv::Mat1b edge;
  cv::subtract(valid, eroded, edge);
  image.setTo(kEdge, edge);

  if (!options.legend) return image;
  const std::vector<std::string> lines = LegendLines(camera, options);
  const double scale = std::clamp(width / 900.0, 0.3, 0.6);
  const int line_height = static_cast<int>(std::ceil(26 * scale)) + 4;
  cv::Mat3b canvas(height + line_height * static_cast<int>(lines.size()) + 6, width,
                   cv::Vec3b(255, 255, 255));
  image.copyTo(canvas(cv::Rect(0, 0, width, height)));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    cv::putText(canvas, lines[i],
                cv::Point(4, height + line_height * static_cast<int>(i + 1)),
                cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return canvas;
}

}  // namespace omnisim::render
