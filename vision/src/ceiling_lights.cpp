#include "omnisim/vision/ceiling_lights.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"

namespace omnisim::vision {

std::optional<core::ParamError> CeilingLightOptions::Validate() const {
  using core::ParamError;
  if (!(threshold >= 0.0 && threshold < 255.0)) return ParamError{"threshold", "must lie in [0, 255)"};
  if (min_area < 1) return ParamError{"min_area", "must be >= 1 pixel"};
  if (max_area < min_area) return ParamError{"max_area", "must be >= min_area"};
  if (!(max_zenith_deg > 0.0 && max_zenith_deg < 180.0)) {
    return ParamError{"max_zenith_deg", "must lie strictly between 0 and 180 degrees"};
  }
  return std::nullopt;
}

CeilingLightDetector::CeilingLightDetector(std::shared_ptr<const optics::Camera> camera,
                                           CeilingLightOptions options)
    : camera_(std::move(camera)), options_(options) {
  if (const auto error = options_.Validate()) {
    throw std::invalid_argument("CeilingLightOptions: " + error->Message());
  }
  if (!camera_) throw std::invalid_argument("CeilingLightDetector: no camera model");
  const double zenith = options_.max_zenith_deg * core::kPi / 180.0;
  cos_max_zenith_ = std::cos(zenith);
  const auto axis = camera_->Project(Eigen::Vector3d::UnitZ());
  const auto edge = camera_->Project(Eigen::Vector3d(std::sin(zenith), 0.0, std::cos(zenith)));
  if (axis && edge) horizon_radius_px_ = (*edge - *axis).norm();
}

CeilingLightDetections CeilingLightDetector::Detect(const cv::Mat& image) const {
  const optics::ImageSize& size = camera_->image();
  if (image.cols != size.width || image.rows != size.height) {
    throw std::invalid_argument("CeilingLightDetector::Detect: the image is " +
                                std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                ", the camera's " + std::to_string(size.width) + "x" +
                                std::to_string(size.height));
  }
  cv::Mat grey;
  if (image.type() == CV_8UC1) {
    grey = image;
  } else if (image.type() == CV_8UC3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    throw std::invalid_argument("CeilingLightDetector::Detect: the image must be CV_8UC1 or CV_8UC3");
  }
  cv::Mat binary, labels, stats, centroids;
  cv::threshold(grey, binary, options_.threshold, 255, cv::THRESH_BINARY);
  const int count = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);

  CeilingLightDetections out;
  for (int k = 1; k < count; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area < options_.min_area) {
      ++out.too_small;
      continue;
    }
    if (area > options_.max_area) {
      ++out.too_large;
      continue;
    }
    const int left = stats.at<int>(k, cv::CC_STAT_LEFT), top = stats.at<int>(k, cv::CC_STAT_TOP);
    const int width = stats.at<int>(k, cv::CC_STAT_WIDTH);
    const int height = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    double sum = 0.0, su = 0.0, sv = 0.0, peak = 0.0;
    for (int v = top; v < top + height; ++v) {
      const int* label_row = labels.ptr<int>(v);
      const std::uint8_t* grey_row = grey.ptr<std::uint8_t>(v);
      for (int u = left; u < left + width; ++u) {
        if (label_row[u] != k) continue;
        const double w = grey_row[u] - options_.threshold;  // > 0 inside the component
        sum += w;
        su += w * u;
        sv += w * v;
        peak = std::max(peak, static_cast<double>(grey_row[u]));
      }
    }
    CeilingLight light;
    light.pixel = Eigen::Vector2d(su / sum, sv / sum);
    light.area = area;
    light.peak = peak;
    light.flux = sum;
    const auto ray = camera_->Unproject(light.pixel);
    if (ray) {
      light.sensor_direction = ray->direction;
      light.zenith = std::acos(std::clamp(ray->direction.z(), -1.0, 1.0));
    }
    if (ray && ray->direction.z() >= cos_max_zenith_) {
      out.lights.push_back(light);
    } else {
      out.near_horizon.push_back(light);
    }
  }
  auto by_flux = [](const CeilingLight& a, const CeilingLight& b) {
    if (a.flux != b.flux) return a.flux > b.flux;
    return a.pixel.x() != b.pixel.x() ? a.pixel.x() < b.pixel.x() : a.pixel.y() < b.pixel.y();
  };
  std::sort(out.lights.begin(), out.lights.end(), by_flux);
  std::sort(out.near_horizon.begin(), out.near_horizon.end(), by_flux);
  return out;
}

}  // namespace omnisim::vision
