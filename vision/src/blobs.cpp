#include "omnisim/vision/blobs.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"

namespace omnisim::vision {
namespace {

int Find(std::vector<int>& parent, int a) {
  while (parent[static_cast<std::size_t>(a)] != a) {
    parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    a = parent[static_cast<std::size_t>(a)];
  }
  return a;
}

double WrapPi(double a) {
  a = std::remainder(a, 2.0 * core::kPi);
  return a <= -core::kPi ? a + 2.0 * core::kPi : a;
}

}  // namespace

double EigenArea(double radial_index, double theta_left_deg, double theta_right_deg) {
  return radial_index * (theta_right_deg - theta_left_deg) / 180.0;
}

double EigenArea(const Blob& blob, const CylindricalProjection& projection) {
  const double degrees_per_column = 360.0 / projection.size().width;
  return EigenArea(projection.RadialIndex(blob.bottom_row()), blob.left * degrees_per_column,
                   blob.right * degrees_per_column);
}

namespace {

// One connected component of equal-class pixels.
struct Component {
  ColourClass colour = ColourClass::kNone;
  int area = 0;
  int left = 0, top = 0, right = 0, bottom = 0;  // right and bottom exclusive
  double sum_x = 0.0, sum_y = 0.0;               // of pixel indices
};

// 8-connected components of the pixels of the wanted classes, each of one class, in one
// two-pass union-find sweep over all classes at once (several times faster here than one
// cv::connectedComponentsWithStats per class). `components` gets CV_32SC1 labels: index + 1
// into the result, 0 elsewhere.
std::vector<Component> LabelComponents(const cv::Mat& labels, const std::vector<ColourClass>& wanted,
                                       cv::Mat* components) {
  bool want[kColourClassCount] = {};
  for (ColourClass c : wanted) want[static_cast<std::size_t>(c)] = true;
  const int H = labels.rows, W = labels.cols;
  components->create(H, W, CV_32SC1);
  std::vector<int> parent(1, 0);
  auto find = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      parent[static_cast<std::size_t>(a)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
      a = parent[static_cast<std::size_t>(a)];
    }
    return a;
  };
  for (int i = 0; i < H; ++i) {
    const std::uint8_t* row = labels.ptr<std::uint8_t>(i);
    const std::uint8_t* up = i > 0 ? labels.ptr<std::uint8_t>(i - 1) : nullptr;
    int* out = components->ptr<int>(i);
    const int* out_up = i > 0 ? components->ptr<int>(i - 1) : nullptr;
    for (int j = 0; j < W; ++j) {
      const std::uint8_t c = row[j];
      if (!want[c]) {
        out[j] = 0;
        continue;
      }
      int label = 0;
      auto join = [&](int other) {
        if (!other) return;
        if (!label) {
          label = other;
          return;
        }
        const int a = find(label), b = find(other);
        if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      };
      if (j > 0 && row[j - 1] == c) join(out[j - 1]);
      if (up) {
        if (j > 0 && up[j - 1] == c) join(out_up[j - 1]);
        if (up[j] == c) join(out_up[j]);
        if (j + 1 < W && up[j + 1] == c) join(out_up[j + 1]);
      }
      if (!label) {
        label = static_cast<int>(parent.size());
        parent.push_back(label);
      }
      out[j] = label;
    }
  }
  // Second pass: final, compact labels and the statistics.
  std::vector<int> final_of(parent.size(), 0);
  std::vector<Component> result;
  for (int i = 0; i < H; ++i) {
    const std::uint8_t* row = labels.ptr<std::uint8_t>(i);
    int* out = components->ptr<int>(i);
    for (int j = 0; j < W; ++j) {
      if (!out[j]) continue;
      const int root = find(out[j]);
      int& f = final_of[static_cast<std::size_t>(root)];
      if (!f) {
        Component c;
        c.colour = static_cast<ColourClass>(row[j]);
        c.left = j;
        c.right = j + 1;
        c.top = i;
        c.bottom = i + 1;
        result.push_back(c);
        f = static_cast<int>(result.size());
      }
      Component& c = result[static_cast<std::size_t>(f - 1)];
      ++c.area;
      c.left = std::min(c.left, j);
      c.right = std::max(c.right, j + 1);
      c.bottom = i + 1;
      c.sum_x += j;
      c.sum_y += i;
      out[j] = f;
    }
  }
  return result;
}

}  // namespace

std::vector<Blob> ExtractPanoramaBlobs(const cv::Mat& labels, const std::vector<ColourClass>& colours,
                                       const BlobOptions& options, cv::Mat* components) {
  CV_Assert(labels.type() == CV_8UC1);
  cv::Mat local;
  cv::Mat& comp = components ? *components : local;
  const std::vector<Component> parts = LabelComponents(labels, colours, &comp);
  const int n = static_cast<int>(parts.size()) + 1;  // label 0 is the background
  const int W = labels.cols, H = labels.rows;
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  if (options.merge_seam && W > 1) {
    for (int i = 0; i < H; ++i) {
      const int a = comp.at<int>(i, 0);
      if (!a) continue;
      for (int di = -1; di <= 1; ++di) {
        if (i + di < 0 || i + di >= H) continue;
        const int b = comp.at<int>(i + di, W - 1);
        if (b && parts[static_cast<std::size_t>(a - 1)].colour == parts[static_cast<std::size_t>(b - 1)].colour) {
          parent[static_cast<std::size_t>(Find(parent, a))] = Find(parent, b);
        }
      }
    }
  }
  std::vector<std::vector<int>> groups(static_cast<std::size_t>(n));
  for (int label = 1; label < n; ++label) groups[static_cast<std::size_t>(Find(parent, label))].push_back(label);

  std::vector<Blob> blobs;
  for (const auto& group : groups) {
    if (group.empty()) continue;
    Blob blob;
    blob.colour = parts[static_cast<std::size_t>(group.front() - 1)].colour;
    blob.components = group;
    blob.split_at_seam = group.size() > 1;
    double left = 1e18, right = -1e18, top = 1e18, bottom = -1e18, sx = 0.0, sy = 0.0;
    int area = 0;
    for (int label : group) {
      const Component& c = parts[static_cast<std::size_t>(label - 1)];
      // In a seam group, the parts at the left edge continue the parts at the right edge.
      const bool touches_left = c.left == 0, touches_right = c.right == W;
      const double shift = blob.split_at_seam && touches_left && !touches_right ? W : 0.0;
      left = std::min(left, c.left + shift);
      right = std::max(right, c.right + shift);
      top = std::min(top, static_cast<double>(c.top));
      bottom = std::max(bottom, static_cast<double>(c.bottom));
      sx += c.sum_x + c.area * (0.5 + shift);
      sy += c.sum_y + c.area * 0.5;
      area += c.area;
    }
    if (area < options.min_area) continue;
    blob.area = area;
    blob.left = left;
    blob.right = right;
    blob.top = top;
    blob.bottom = bottom;
    blob.centroid_x = sx / area;
    blob.centroid_y = sy / area;
    blobs.push_back(blob);
  }
  std::sort(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) { return a.area > b.area; });
  return blobs;
}

std::vector<Blob> ExtractPanoramaBlobs(const cv::Mat& labels, ColourClass colour,
                                       const BlobOptions& options, cv::Mat* components) {
  return ExtractPanoramaBlobs(labels, std::vector<ColourClass>{colour}, options, components);
}

std::vector<CircularBlob> ExtractCircularBlobs(const cv::Mat& labels, ColourClass colour,
                                               const ImageCircle& circle,
                                               const BlobOptions& options) {
  CV_Assert(labels.type() == CV_8UC1);
  cv::Mat ring = cv::Mat::zeros(labels.size(), CV_8UC1);
  cv::circle(ring, {static_cast<int>(std::lround(circle.cx)), static_cast<int>(std::lround(circle.cy))},
             static_cast<int>(std::lround(circle.outer_radius)), 255, cv::FILLED);
  if (circle.inner_radius > 0.0) {
    cv::circle(ring, {static_cast<int>(std::lround(circle.cx)), static_cast<int>(std::lround(circle.cy))},
               static_cast<int>(std::lround(circle.inner_radius)), 0, cv::FILLED);
  }
  cv::Mat inside = cv::Mat::zeros(labels.size(), CV_8UC1);
  labels.copyTo(inside, ring);
  cv::Mat comp;
  const std::vector<Component> parts = LabelComponents(inside, {colour}, &comp);
  std::vector<CircularBlob> out;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Component& c = parts[k];
    const int label = static_cast<int>(k) + 1;
    if (c.area < options.min_area) continue;
    CircularBlob b;
    const int x = c.left, w = c.right - c.left, y = c.top, h = c.bottom - c.top;
    b.box.colour = colour;
    b.box.area = c.area;
    b.box.left = x;
    b.box.right = x + w;
    b.box.top = y;
    b.box.bottom = y + h;
    b.box.centroid_x = c.sum_x / c.area + 0.5;
    b.box.centroid_y = c.sum_y / c.area + 0.5;
    b.box.components = {label};
    b.azimuth_centroid = std::atan2(c.sum_y / c.area - circle.cy, c.sum_x / c.area - circle.cx);
    double lo = 0.0, hi = 0.0, rmin = 1e18, rmax = 0.0;
    for (int i = y; i < y + h; ++i) {
      const int* row = comp.ptr<int>(i);
      for (int j = x; j < x + w; ++j) {
        if (row[j] != label) continue;
        const double du = j - circle.cx, dv = i - circle.cy;
        const double d = WrapPi(std::atan2(dv, du) - b.azimuth_centroid);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
        const double r = std::hypot(du, dv);
        rmin = std::min(rmin, r);
        rmax = std::max(rmax, r);
      }
    }
    b.azimuth_cw = WrapPi(b.azimuth_centroid + lo);
    b.azimuth_ccw = WrapPi(b.azimuth_centroid + hi);
    b.radius_min = rmin;
    b.radius_max = rmax;
    b.e = EigenArea(rmin - circle.inner_radius, lo * 180.0 / core::kPi, hi * 180.0 / core::kPi);
    out.push_back(b);
  }
  std::sort(out.begin(), out.end(),
            [](const CircularBlob& a, const CircularBlob& b) { return a.box.area > b.box.area; });
  return out;
}

}  // namespace omnisim::vision
