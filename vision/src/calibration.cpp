#include "omnisim/vision/calibration.h"

#include <algorithm>
#include <cmath>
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

}  // namespace

std::optional<CircleEstimate> EstimateImageCircle(const cv::Mat& bgr,
                                                  const CircleEstimationOptions& options) {
  cv::Mat grey8, grey;
  if (bgr.channels() == 3) {
    cv::cvtColor(bgr, grey8, cv::COLOR_BGR2GRAY);
  } else {
    grey8 = bgr;
  }
  grey8.convertTo(grey, CV_32F);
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
    // RANSAC.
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
    inliers.clear();
    for (const cv::Point2d& p : edges) {
      if (Distance(*best, p) <= options.inlier_px) inliers.push_back(p);
    }
    const auto fitted = FitCircle(inliers);
    if (!fitted) return std::nullopt;
    circle = *fitted;
    // The final inlier set is measured against the refined circle.
    inliers.clear();
    for (const cv::Point2d& p : edges) {
      if (Distance(circle, p) <= options.inlier_px) inliers.push_back(p);
    }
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

}  // namespace omnisim::vision
