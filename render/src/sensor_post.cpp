#include "sensor_post.h"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace omnisim::render {
namespace {

using optics::BayerPattern;

// The BGR channel (0 B, 1 G, 2 R) each pixel of the 2x2 pattern keeps, row-major.
std::array<int, 4> Channels(BayerPattern p) {
  switch (p) {
    case BayerPattern::kRggb: return {2, 1, 1, 0};
    case BayerPattern::kBggr: return {0, 1, 1, 2};
    case BayerPattern::kGrbg: return {1, 2, 0, 1};
    case BayerPattern::kGbrg: return {1, 0, 2, 1};
    case BayerPattern::kNone: break;
  }
  return {0, 0, 0, 0};
}

// OpenCV names a pattern by its second row's second and third pixels (imgproc's "Bayer
// conversions"): RGGB is BayerBG, BGGR BayerRG, GRBG BayerGB, GBRG BayerGR.
int DemosaicCode(BayerPattern p) {
  switch (p) {
    case BayerPattern::kRggb: return cv::COLOR_BayerBG2BGR;
    case BayerPattern::kBggr: return cv::COLOR_BayerRG2BGR;
    case BayerPattern::kGrbg: return cv::COLOR_BayerGB2BGR;
    case BayerPattern::kGbrg: return cv::COLOR_BayerGR2BGR;
    case BayerPattern::kNone: break;
  }
  throw std::logic_error("DemosaicCode: no pattern");
}

}  // namespace

bool HasPostEffects(const optics::SensorModel& sensor) {
  return sensor.bayer != BayerPattern::kNone || sensor.jpeg_quality > 0;
}

void ApplyPostEffects(const optics::SensorModel& sensor, cv::Mat* bgr) {
  if (bgr->empty()) return;
  if (sensor.bayer != BayerPattern::kNone) {
    const std::array<int, 4> keep = Channels(sensor.bayer);
    cv::Mat mosaic(bgr->rows, bgr->cols, CV_8UC1);
    for (int i = 0; i < bgr->rows; ++i) {
      const cv::Vec3b* in = bgr->ptr<cv::Vec3b>(i);
      std::uint8_t* out = mosaic.ptr<std::uint8_t>(i);
      for (int j = 0; j < bgr->cols; ++j) out[j] = in[j][keep[static_cast<std::size_t>(2 * (i % 2) + (j % 2))]];
    }
    cv::demosaicing(mosaic, *bgr, DemosaicCode(sensor.bayer));
  }
  if (sensor.jpeg_quality > 0) {
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".jpg", *bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, sensor.jpeg_quality})) {
      throw std::runtime_error("render: JPEG encoding failed");
    }
    *bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
    if (bgr->empty()) throw std::runtime_error("render: JPEG decoding failed");
  }
}

}  // namespace omnisim::render
