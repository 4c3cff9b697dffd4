// build/omnisim-render-compare: how far one rendered image is from another (a change to the
// renderer against the current one, docs/benchmarks.md): the largest and the mean absolute
// difference of an 8-bit level over all pixels and channels, and the share of pixels with any
// channel changed.
//
//   omnisim-render-compare BEFORE.png AFTER.png
//
// Exit 0 on success (whatever the difference), 2 on bad input (a file that does not load, or
// images of different sizes or channel counts).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: omnisim-render-compare BEFORE.png AFTER.png\n");
    return 2;
  }
  cv::Mat images[2];
  for (int k = 0; k < 2; ++k) {
    images[k] = cv::imread(argv[1 + k], cv::IMREAD_UNCHANGED);
    if (images[k].empty()) {
      std::fprintf(stderr, "omnisim-render-compare: %s: cannot read the image\n", argv[1 + k]);
      return 2;
    }
    if (images[k].depth() != CV_8U) {
      std::fprintf(stderr, "omnisim-render-compare: %s: not an 8-bit image\n", argv[1 + k]);
      return 2;
    }
  }
  if (images[0].size() != images[1].size() || images[0].channels() != images[1].channels()) {
    std::fprintf(stderr, "omnisim-render-compare: %s and %s differ in size or channels\n", argv[1], argv[2]);
    return 2;
  }
  const int channels = images[0].channels();
  int max_difference = 0;
  std::uint64_t sum = 0, changed = 0;
  for (int y = 0; y < images[0].rows; ++y) {
    const std::uint8_t* a = images[0].ptr<std::uint8_t>(y);
    const std::uint8_t* b = images[1].ptr<std::uint8_t>(y);
    for (int x = 0; x < images[0].cols; ++x) {
      bool pixel_changed = false;
      for (int c = 0; c < channels; ++c) {
        const int d = std::abs(int(a[x * channels + c]) - int(b[x * channels + c]));
        sum += static_cast<std::uint64_t>(d);
        if (d > max_difference) max_difference = d;
        if (d != 0) pixel_changed = true;
      }
      if (pixel_changed) ++changed;
    }
  }
  const double pixels = double(images[0].total());
  std::printf("max %d  mean %.4f  changed %.3f %% (%llu of %.0f pixels)\n", max_difference,
              double(sum) / (pixels * channels), 100.0 * double(changed) / pixels,
              static_cast<unsigned long long>(changed), pixels);
  return 0;
}
