#include "omnisim/vision/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/core/random.h"

namespace omnisim::vision {
namespace {

struct Circle {
  cv::Point2d centre;
  double radius = 0.0;
};

// Bilinear grey level at a sub-pixel position (the position must lie inside the image).
double Sample(const cv::Mat& grey, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const int x1 = std::min(x0 + 1, grey.cols - 1), y1 = std::min(y0 + 1, grey.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = grey.ptr<float>(y0);
  const float* r1 = grey.ptr<float>(y1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x1]);
}

bool Inside(const cv::Mat& grey, double x, double y) {
  return x >= 0.0 && y >= 0.0 && x <= grey.cols - 1.0 && y <= grey.rows - 1.0;
}

// Where, between radii r_in (inside) and r_out (outside) along direction d from c, the grey
// level passes midway between its values at both ends.
std::optional<double> MidLevelCrossing(const cv::Mat& grey, cv::Point2d c, cv::Point2d d,
                                       double r_in, double r_out) {
  if (!Inside(grey, c.x + r_in * d.x, c.y + r_in * d.y) ||
      !Inside(grey, c.x + r_out * d.x, c.y + r_out * d.y)) {
    return std::nullopt;
  }
  const double in = Sample(grey, c.x + r_in * d.x, c.y + r_in * d.y);
  const double out = Sample(grey, c.x + r_out * d.x, c.y + r_out * d.y);
  if (std::abs(in - out) < 10.0) return std::nullopt;
  const double level = 0.5 * (in + out);
  const double step = 0.125;
  const double dir = r_out > r_in ? 1.0 : -1.0;
  double prev_r = r_in, prev = in;
  for (double r = r_in + dir * step; dir * (r - r_out) <= 1e-9; r += dir * step) {
    const double v = Sample(grey, c.x + r * d.x, c.y + r * d.y);
    if ((prev - level) * (v - level) <= 0.0 && prev != v) {
      return prev_r + (r - prev_r) * (prev - level) / (prev - v);
    }
    prev_r = r;
    prev = v;
  }
  return std::nullopt;
}

std::optional<Circle> CircleThrough(cv::Point2d a, cv::Point2d b, cv::Point2d c) {
  const double d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
  if (std::abs(d) < 1e-9) return std::nullopt;
  const double a2 = a.dot(a), b2 = b.dot(b), c2 = c.dot(c);
  const cv::Point2d centre((a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d,
                           (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d);
  return Circle{centre, std::hypot(a.x - centre.x, a.y - centre.y)};
}

// Least squares: the algebraic (Kasa) fit, then Gauss-Newton on the geometric distances.
std::optional<Circle> FitCircle(const std::vector<cv::Point2d>& points) {
  if (points.size() < 3) return std::nullopt;
  cv::Mat A(static_cast<int>(points.size()), 3, CV_64F), b(static_cast<int>(points.size()), 1, CV_64F);
  for (int i = 0; i < A.rows; ++i) {
    const cv::Point2d& p = points[static_cast<std::size_t>(i)];
    A.at<double>(i, 0) = p.x;
    A.at<double>(i, 1) = p.y;
    A.at<double>(i, 2) = 1.0;
    b.at<double>(i, 0) = -(p.x * p.x + p.y * p.y);
  }
  cv::Mat x;
  if (!cv::solve(A, b, x, cv::DECOMP_SVD)) return std::nullopt;
  Circle c;
  c.centre = {-0.5 * x.at<double>(0), -0.5 * x.at<double>(1)};
  c.radius = std::sqrt(std::max(0.0, c.centre.dot(c.centre) - x.at<double>(2)));
  for (int iteration = 0; iteration < 10; ++iteration) {
    cv::Matx33d JtJ = cv::Matx33d::zeros();
    cv::Vec3d Jtr(0, 0, 0);
    for (const cv::Point2d& p : points) {
      const double dx = p.x - c.centre.x, dy = p.y - c.centre.y;
      const double r = std::hypot(dx, dy);
      if (r < 1e-9) continue;
      const cv::Vec3d j(-dx / r, -dy / r, -1.0);  // d(r - R) / d(cx, cy, R)
      const double residual = r - c.radius;
      JtJ += j * j.t();
      Jtr += j * residual;
    }
    cv::Vec3d step;
    if (!cv::solve(cv::Mat(JtJ), cv::Mat(-Jtr), cv::Mat(step, false), cv::DECOMP_CHOLESKY)) break;
    c.centre.x += step[0];
    c.centre.y += step[1];
    c.radius += step[2];
    if (cv::norm(step) < 1e-10) break;
  }
  return c;
}

double Distance(const Circle& c, cv::Point2d p) {
  return std::abs(std::hypot(p.x - c.centre.x, p.y - c.centre.y) - c.radius);
}

// RANSAC over three-point circles, then least squares on the inliers; `inliers` gets the
// points within options.inlier_px of the refined circle.
std::optional<Circle> RobustCircle(const std::vector<cv::Point2d>& edges, const CircleEstimationOptions& options,
                                   core::Rng& rng, std::vector<cv::Point2d>* inliers) {
  std::optional<Circle> best;
  std::size_t best_count = 0;
  for (int it = 0; it < options.ransac_iterations; ++it) {
    // Drawn one by one: the order of a call's arguments is unspecified.
    const std::size_t first = rng.UniformIndex(edges.size());
    const std::size_t second = rng.UniformIndex(edges.size());
    const std::size_t third = rng.UniformIndex(edges.size());
    const auto c = CircleThrough(edges[first], edges[second], edges[third]);
    if (!c || c->radius < 4.0) continue;
    std::size_t count = 0;
    for (const cv::Point2d& p : edges) count += Distance(*c, p) <= options.inlier_px ? 1 : 0;
    if (count > best_count) {
      best_count = count;
      best = c;
    }
  }
  if (!best) return std::nullopt;
  inliers->clear();
  for (const cv::Point2d& p : edges) {
    if (Distance(*best, p) <= options.inlier_px) inliers->push_back(p);
  }
  const auto fitted = FitCircle(*inliers);
  if (!fitted) return std::nullopt;
  // The final inlier set is measured against the refined circle.
  inliers->clear();
  for (const cv::Point2d& p : edges) {
    if (Distance(*fitted, p) <= options.inlier_px) inliers->push_back(p);
  }
  return fitted;
}

// The image's grey levels, 8-bit and as float.
void Grey(const cv::Mat& bgr, cv::Mat* grey8, cv::Mat* grey) {
  if (bgr.channels() == 3) {
    cv::cvtColor(bgr, *grey8, cv::COLOR_BGR2GRAY);
  } else {
    *grey8 = bgr;
  }
  grey8->convertTo(*grey, CV_32F);
}

}  // namespace

std::optional<CircleEstimate> EstimateImageCircle(const cv::Mat& bgr,
                                                  const CircleEstimationOptions& options) {
  cv::Mat grey8, grey;
  Grey(bgr, &grey8, &grey);
  cv::Mat bright;
  double threshold = options.dark_threshold;
  if (threshold < 0.0) {
    threshold = cv::threshold(grey8, bright, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  } else {
    cv::threshold(grey8, bright, threshold, 255, cv::THRESH_BINARY);
  }
  const cv::Moments m = cv::moments(bright, true);
  if (m.m00 < 100.0 || m.m00 > 0.98 * static_cast<double>(grey.total())) return std::nullopt;  // no dark surround
  Circle circle{{m.m10 / m.m00, m.m01 / m.m00}, std::sqrt(m.m00 / core::kPi)};

  CircleEstimate result;
  std::vector<cv::Point2d> inliers;
  core::Rng rng(options.seed);  // portable draws: the same image gives the same answer anywhere
  for (int pass = 0; pass < std::max(1, options.passes); ++pass) {
    // Rim crossings: walking in from well outside, the first sample above the threshold.
    std::vector<cv::Point2d> edges;
    const double r_far = 1.25 * circle.radius + 4.0;
    for (int k = 0; k < options.rays; ++k) {
      const double a = 2.0 * core::kPi * k / options.rays;
      const cv::Point2d d(std::cos(a), std::sin(a));
      double r = r_far;
      while (r > 0.5 * circle.radius && !Inside(grey, circle.centre.x + r * d.x, circle.centre.y + r * d.y)) {
        r -= 0.5;
      }
      if (r <= 0.5 * circle.radius || r < circle.radius) continue;  // the border cuts this line
      if (Sample(grey, circle.centre.x + r * d.x, circle.centre.y + r * d.y) >= threshold) continue;
      for (; r > 0.5 * circle.radius; r -= 0.5) {
        if (Sample(grey, circle.centre.x + r * d.x, circle.centre.y + r * d.y) >= threshold) {
          if (auto exact = MidLevelCrossing(grey, circle.centre, d, r - 2.5, r + 3.0)) {
            edges.push_back(circle.centre + *exact * d);
          }
          break;
        }
      }
    }
    if (edges.size() < 8) return std::nullopt;
    const std::optional<Circle> fitted = RobustCircle(edges, options, rng, &inliers);
    if (!fitted) return std::nullopt;
    circle = *fitted;
    result.edge_points = static_cast<int>(edges.size());
  }
  double sum2 = 0.0;
  for (const cv::Point2d& p : inliers) sum2 += Distance(circle, p) * Distance(circle, p);
  result.inliers = static_cast<int>(inliers.size());
  result.rms_px = inliers.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(inliers.size()));
  result.circle = ImageCircle{circle.centre.x, circle.centre.y, 0.0, circle.radius};

  // The inner radius: the dark centre's edge, where there is one.
  if (Inside(grey, circle.centre.x, circle.centre.y) &&
      Sample(grey, circle.centre.x, circle.centre.y) < threshold) {
    std::vector<double> inner;
    for (int k = 0; k < options.rays; ++k) {
      const double a = 2.0 * core::kPi * k / options.rays;
      const cv::Point2d d(std::cos(a), std::sin(a));
      for (double r = 0.5; r < 0.5 * circle.radius; r += 0.5) {
        if (!Inside(grey, circle.centre.x + r * d.x, circle.centre.y + r * d.y)) break;
        if (Sample(grey, circle.centre.x + r * d.x, circle.centre.y + r * d.y) >= threshold) {
          if (auto exact = MidLevelCrossing(grey, circle.centre, d, r + 2.0, std::max(0.0, r - 2.5))) {
            inner.push_back(*exact);
          }
          break;
        }
      }
    }
    if (inner.size() >= static_cast<std::size_t>(options.rays) / 2) {
      std::nth_element(inner.begin(), inner.begin() + static_cast<long>(inner.size() / 2), inner.end());
      result.circle.inner_radius = inner[inner.size() / 2];
    }
  }
  return result;
}

std::optional<CircleEstimate> EstimateCentreDisc(const cv::Mat& bgr, const cv::Point2d& guess,
                                                 const CentreDiscOptions& options) {
  if (!(options.x_scale > 0.0) || !(options.max_radius_px > 0.0)) return std::nullopt;
  cv::Mat grey8, grey;
  Grey(bgr, &grey8, &grey);
  // The level between the disc and its surround, over a window twice the disc's largest
  // size about the guess.
  const double half_rows = 2.0 * options.max_radius_px, half_cols = half_rows * options.x_scale;
  const cv::Rect window = cv::Rect(static_cast<int>(std::floor(guess.x - half_cols)),
                                   static_cast<int>(std::floor(guess.y - half_rows)),
                                   static_cast<int>(std::ceil(2.0 * half_cols)) + 1,
                                   static_cast<int>(std::ceil(2.0 * half_rows)) + 1) &
                          cv::Rect(0, 0, grey8.cols, grey8.rows);
  if (window.area() < 16 || !Inside(grey, guess.x, guess.y)) return std::nullopt;
  // The disc is the window's darkest part and a small one, its surround most of the window
  // (Otsu's split would follow anything brighter beside it): a quarter of the way from the
  // darkest percent to the median (a darker ring round the disc, as the upper camera's view of
  // the lower camera's housing, stays above it).
  std::vector<std::uint8_t> levels;
  levels.reserve(static_cast<std::size_t>(window.area()));
  for (int y = window.y; y < window.y + window.height; ++y) {
    const std::uint8_t* row = grey8.ptr<std::uint8_t>(y);
    levels.insert(levels.end(), row + window.x, row + window.x + window.width);
  }
  std::sort(levels.begin(), levels.end());
  const double darkest = levels[levels.size() / 100], median = levels[levels.size() / 2];
  if (median - darkest < 20.0) return std::nullopt;
  const double threshold = darkest + 0.25 * (median - darkest);
  // Fitted in rows: x divided by x_scale, so that the disc is a circle.
  const auto scaled = [&](cv::Point2d p) { return cv::Point2d((p.x - guess.x) / options.x_scale, p.y - guess.y); };
  const auto image = [&](cv::Point2d q) { return cv::Point2d(guess.x + q.x * options.x_scale, guess.y + q.y); };
  // The start: the centroid of the dark region nearest the guess (the disc may have moved off it).
  cv::Mat dark, labels, stats, centroids;
  cv::threshold(grey8(window), dark, threshold, 255, cv::THRESH_BINARY_INV);
  const int count = cv::connectedComponentsWithStats(dark, labels, stats, centroids, 8, CV_32S);
  std::optional<cv::Point2d> start;
  double nearest = 0.0;
  for (int k = 1; k < count; ++k) {
    if (stats.at<int>(k, cv::CC_STAT_AREA) < 10) continue;
    const cv::Point2d c(window.x + centroids.at<double>(k, 0), window.y + centroids.at<double>(k, 1));
    const double d = std::hypot(c.x - guess.x, c.y - guess.y);
    if (!start || d < nearest) {
      start = c;
      nearest = d;
    }
  }
  if (!start) return std::nullopt;
  cv::Point2d centre = *start;
  CircleEstimate result;
  std::vector<cv::Point2d> inliers;
  std::optional<Circle> circle;
  core::Rng rng(options.fit.seed);
  for (int pass = 0; pass < std::max(1, options.fit.passes); ++pass) {
    if (!Inside(grey, centre.x, centre.y) || Sample(grey, centre.x, centre.y) > threshold) return std::nullopt;
    // Walking out from the centre, the first sample above the level (Otsu's: above it is
    // bright), then its mid-level crossing.
    std::vector<cv::Point2d> edges;
    for (int k = 0; k < options.fit.rays; ++k) {
      const double a = 2.0 * core::kPi * k / options.fit.rays;
      const cv::Point2d d(options.x_scale * std::cos(a), std::sin(a));
      for (double r = 0.25; r <= options.max_radius_px; r += 0.25) {
        if (!Inside(grey, centre.x + r * d.x, centre.y + r * d.y)) break;
        if (Sample(grey, centre.x + r * d.x, centre.y + r * d.y) > threshold) {
          if (auto exact = MidLevelCrossing(grey, centre, d, std::max(0.0, r - 2.5), r + 2.5)) {
            edges.push_back(scaled(centre + *exact * d));
          }
          break;
        }
      }
    }
    if (static_cast<int>(edges.size()) < options.fit.rays / 2) return std::nullopt;
    circle = RobustCircle(edges, options.fit, rng, &inliers);

    if (!circle || !(circle->radius < options.max_radius_px)) return std::nullopt;
    centre = image(circle->centre);
    result.edge_points = static_cast<int>(edges.size());
  }
  double sum2 = 0.0;
  for (const cv::Point2d& p : inliers) sum2 += Distance(*circle, p) * Distance(*circle, p);
  result.inliers = static_cast<int>(inliers.size());
  result.rms_px = inliers.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(inliers.size()));
  result.circle = ImageCircle{centre.x, centre.y, 0.0, circle->radius};
  return result;
}

}  // namespace omnisim::vision
