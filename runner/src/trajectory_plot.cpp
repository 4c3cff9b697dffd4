// trajectory.png: the world seen from above with every trajectory of the run.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/runner/outputs.h"

namespace omnisim::runner {
namespace {

constexpr double kMaxDrawnBottom = 2.0;  // m: ceilings, lights and beams are left out
constexpr int kMaxSide = 1400;           // px, the longer side of the map
constexpr int kMargin = 24;              // px

cv::Scalar ToBgr(const Eigen::Vector3f& linear) {
  auto enc = [](float c) {
    const double v = std::max(0.0, std::min(1.0, static_cast<double>(c)));
    return 255.0 * (v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055);
  };
  return cv::Scalar(enc(linear.z()), enc(linear.y()), enc(linear.x()));
}

// Points on the primitive's surface (world frame), whose top-down hull is its footprint.
std::vector<Eigen::Vector3d> SurfacePoints(const scene::Primitive& p) {
  std::vector<Eigen::Vector3d> body;
  const Eigen::Vector3d s = p.size;
  switch (p.shape) {
    case scene::Shape::kBox:
      for (int i = 0; i < 8; ++i) {
        body.emplace_back((i & 1 ? 0.5 : -0.5) * s.x(), (i & 2 ? 0.5 : -0.5) * s.y(),
                          (i & 4 ? 0.5 : -0.5) * s.z());
      }
      break;
    case scene::Shape::kCylinder:
    case scene::Shape::kSphere:
    case scene::Shape::kDisc:
    case scene::Shape::kAnnulus: {
      const double r = s.x();
      const double h = p.shape == scene::Shape::kCylinder ? 0.5 * s.z() : 0.0;
      for (int k = 0; k < 32; ++k) {
        const double a = 2.0 * core::kPi * k / 32.0;
        body.emplace_back(r * std::cos(a), r * std::sin(a), -h);
        body.emplace_back(r * std::cos(a), r * std::sin(a), h);
      }
      if (p.shape == scene::Shape::kSphere) {
        for (auto& q : body) q.z() = 0.0;
      }
      break;
    }
  }
  for (auto& q : body) q = p.world_T_body * q;
  return body;
}

struct Map {
  double x0 = 0.0, y1 = 0.0, scale = 50.0;  // px per metre
  cv::Point2f Px(double x, double y) const {
    return {static_cast<float>(kMargin + (x - x0) * scale),
            static_cast<float>(kMargin + (y1 - y) * scale)};
  }
  cv::Point P(double x, double y) const {
    const cv::Point2f f = Px(x, y);
    return {static_cast<int>(std::lround(f.x * 16.0f)), static_cast<int>(std::lround(f.y * 16.0f))};
  }
};

// Polyline with sub-pixel precision (shift 4).
void Polyline(cv::Mat& img, const Map& map, const std::vector<sim::Vec2>& pts, const cv::Scalar& colour,
              int thickness) {
  if (pts.size() < 2) return;
  std::vector<cv::Point> px;
  px.reserve(pts.size());
  for (const sim::Vec2& q : pts) px.push_back(map.P(q.x(), q.y()));
  cv::polylines(img, px, false, colour, thickness, cv::LINE_AA, 4);
}

const cv::Scalar kRobotColours[] = {{40, 40, 230}, {230, 90, 30}, {30, 170, 30}, {200, 40, 200}};
const cv::Scalar kBallRolling(0, 90, 230);
const cv::Scalar kBallFlying(140, 170, 255);
const cv::Scalar kBallEstimate(190, 70, 20);  // the first robot's estimate of the ball
// m between two truth rows (one output interval) beyond which the ball was placed, not moved.
constexpr double kBallJump = 0.5;
const cv::Scalar kEstimateColours[] = {{0, 230, 255}, {255, 230, 0}, {150, 255, 150}, {255, 170, 255}};

// The world rectangle (x, y) that the map shows.
struct Bounds {
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  void Extend(double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
};

// A primitive seen from above: the hull of its surface points.
struct Footprint {
  double top;
  const scene::Primitive* p;
  std::vector<Eigen::Vector3d> pts;
};

// The primitives that are drawn (bottom below kMaxDrawnBottom), lowest top first so that lines
// lie on the carpet; each extends `bounds`.
std::vector<Footprint> Footprints(const std::vector<scene::Primitive>& primitives, Bounds* bounds) {
  std::vector<Footprint> items;
  for (const scene::Primitive& p : primitives) {
    std::vector<Eigen::Vector3d> pts = SurfacePoints(p);
    double bottom = std::numeric_limits<double>::max(), top = -bottom;
    for (const auto& q : pts) {
      bottom = std::min(bottom, q.z());
      top = std::max(top, q.z());
    }
    if (p.shape == scene::Shape::kSphere) {
      bottom -= p.size.x();
      top += p.size.x();
    }
    if (bottom >= kMaxDrawnBottom) continue;
    for (const auto& q : pts) bounds->Extend(q.x(), q.y());
    items.push_back({top, &p, std::move(pts)});
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Footprint& a, const Footprint& b) { return a.top < b.top; });
  return items;
}

// Every entity's path (x, y) and height over time, from the truth rows, in RunResult::entities'
// order; each point extends `bounds`.
struct Tracks {
  std::vector<std::vector<sim::Vec2>> paths;
  std::vector<std::vector<double>> heights;
};

Tracks TracksOf(const RunResult& result, Bounds* bounds) {
  Tracks tracks;
  tracks.paths.resize(result.entities.size());
  tracks.heights.resize(result.entities.size());
  for (const TruthRow& r : result.truth) {
    tracks.paths[static_cast<std::size_t>(r.entity)].emplace_back(r.x, r.y);
    tracks.heights[static_cast<std::size_t>(r.entity)].push_back(r.z);
    bounds->Extend(r.x, r.y);
  }
  return tracks;
}

// The picture's parts, top to bottom: the map, the ball's height panel (panel > 0 only when the
// ball leaves the floor), the legend strip.
struct Layout {
  Map map;
  int width = 0, map_height = 0, panel = 0, height = 0;
};

Layout LayoutFor(Bounds bounds, bool height_panel) {
  if (bounds.xmin > bounds.xmax) {
    bounds.xmin = bounds.ymin = -1.0;
    bounds.xmax = bounds.ymax = 1.0;
  }
  Layout layout;
  const double span = std::max({bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin, 1.0});
  layout.map.scale = std::min(100.0, (kMaxSide - 2.0 * kMargin) / span);
  layout.map.x0 = bounds.xmin;
  layout.map.y1 = bounds.ymax;
  layout.width = static_cast<int>(std::ceil((bounds.xmax - bounds.xmin) * layout.map.scale)) + 2 * kMargin;
  layout.map_height = static_cast<int>(std::ceil((bounds.ymax - bounds.ymin) * layout.map.scale)) + 2 * kMargin;
  layout.panel = height_panel ? 150 : 0;
  layout.height = layout.map_height + layout.panel + 60;
  return layout;
}

// The world: annuli lying flat as circles, everything else as its filled footprint.
void DrawWorld(cv::Mat& img, const Map& map, const std::vector<Footprint>& items) {
  for (const Footprint& it : items) {
    const scene::Primitive& p = *it.p;
    const cv::Scalar colour = ToBgr(p.material.colour);
    const bool horizontal = std::abs(p.world_T_body.linear()(2, 2)) > 0.999;
    if (p.shape == scene::Shape::kAnnulus && horizontal) {
      const double outer = p.size.x(), inner = p.size.y();
      const Eigen::Vector3d c = p.world_T_body.translation();
      const int thickness = std::max(1, static_cast<int>(std::lround((outer - inner) * map.scale)));
      cv::circle(img, map.P(c.x(), c.y()),
                 static_cast<int>(std::lround(0.5 * (outer + inner) * map.scale * 16.0)), colour,
                 thickness, cv::LINE_AA, 4);
      continue;
    }
    std::vector<cv::Point2f> pts;
    for (const auto& q : it.pts) pts.push_back(map.Px(q.x(), q.y()));
    std::vector<cv::Point2f> hull;
    cv::convexHull(pts, hull);
    std::vector<cv::Point> poly;
    for (const auto& q : hull) {
      poly.emplace_back(static_cast<int>(std::lround(q.x * 16.0f)), static_cast<int>(std::lround(q.y * 16.0f)));
    }
    if (poly.size() >= 3) cv::fillConvexPoly(img, poly, colour, cv::LINE_AA, 4);
  }
}

// Occluders (paths[first], the next `count`): thin grey paths, a circle where each ends.
void DrawOccluders(cv::Mat& img, const Map& map, const std::vector<std::vector<sim::Vec2>>& paths,
                   std::size_t first, std::size_t count) {
  for (std::size_t i = first; i < first + count; ++i) {
    const std::vector<sim::Vec2>& path = paths[i];
    Polyline(img, map, path, cv::Scalar(90, 90, 90), 1);
    if (!path.empty()) {
      const sim::Vec2 e = path.back();
      cv::circle(img, map.P(e.x(), e.y()), static_cast<int>(0.25 * map.scale * 16), cv::Scalar(60, 60, 60), 1,
                 cv::LINE_AA, 4);
    }
  }
}

// The ball: orange on the floor, yellow-white in the air, a star where it was kicked.
void DrawBall(cv::Mat& img, const Map& map, const Scenario& scenario, const std::vector<sim::Vec2>& bp,
              const std::vector<double>& bz) {
  for (std::size_t k = 1; k < bp.size(); ++k) {
    if ((bp[k] - bp[k - 1]).norm() > kBallJump) continue;  // a placement: no path between
    const bool flying = bz[k] > scenario.ball.radius + 0.03;
    cv::line(img, map.P(bp[k - 1].x(), bp[k - 1].y()), map.P(bp[k].x(), bp[k].y()),
             flying ? kBallFlying : kBallRolling, flying ? 3 : 2,
             cv::LINE_AA, 4);
  }
  for (const sim::Kick& kick : scenario.ball.kicks) {
    // The ball's position at the kick, from the truth rows.
    const double dt = scenario.output_interval;
    const std::size_t k = std::min(bp.size() - 1, static_cast<std::size_t>(std::max(0.0, kick.time / dt)));
    if (!bp.empty()) {
      cv::drawMarker(img, cv::Point(static_cast<int>(map.Px(bp[k].x(), bp[k].y()).x),
                                    static_cast<int>(map.Px(bp[k].x(), bp[k].y()).y)),
                     cv::Scalar(0, 0, 0), cv::MARKER_STAR, 14, 1, cv::LINE_AA);
    }
  }
}

// The first robot's estimate of the ball (estimates.csv's ball_x, ball_y, ball_z at every
// control tick that had one), as runs of samples no more than 0.1 s apart.
struct BallEstimateTrack {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
};

BallEstimateTrack BallEstimateOf(const RunResult& result) {
  int qx = -1, qy = -1, qz = -1;
  for (std::size_t q = 0; q < kEstimateQuantities.size(); ++q) {
    if (kEstimateQuantities[q] == "ball_x") qx = static_cast<int>(q);
    if (kEstimateQuantities[q] == "ball_y") qy = static_cast<int>(q);
    if (kEstimateQuantities[q] == "ball_z") qz = static_cast<int>(q);
  }
  std::map<double, Eigen::Vector3d> by_t;
  std::map<double, int> seen;
  for (const EstimateRow& r : result.estimates) {
    if (r.robot != 0 || (r.quantity != qx && r.quantity != qy && r.quantity != qz)) continue;
    Eigen::Vector3d& p = by_t[r.t];
    p[r.quantity == qx ? 0 : r.quantity == qy ? 1 : 2] = r.estimate;
    ++seen[r.t];
  }
  BallEstimateTrack track;
  for (const auto& [t, p] : by_t) {
    if (seen[t] != 3) continue;
    track.t.push_back(t);
    track.p.push_back(p);
  }
  return track;
}

// Consecutive samples of a track closer than 0.1 s in time (and not a placement apart).
bool Joined(const BallEstimateTrack& e, std::size_t k) {
  return e.t[k] - e.t[k - 1] <= 0.1 + 1e-9 && (e.p[k] - e.p[k - 1]).head<2>().norm() <= kBallJump;
}

void DrawBallEstimate(cv::Mat& img, const Map& map, const BallEstimateTrack& e) {
  for (std::size_t k = 1; k < e.t.size(); ++k) {
    if (!Joined(e, k)) continue;
    cv::line(img, map.P(e.p[k - 1].x(), e.p[k - 1].y()), map.P(e.p[k].x(), e.p[k].y()), kBallEstimate, 1,
             cv::LINE_AA, 4);
  }
}

// Robots: course (white, a cross at each waypoint), true path (solid), estimate (thin, light);
// a ring at the start with the robot's name, a dot at the end.
void DrawRobots(cv::Mat& img, const Map& map, const Scenario& scenario, const RunResult& result,
                const std::vector<std::vector<sim::Vec2>>& paths) {
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const cv::Scalar colour = kRobotColours[i % 4];
    const cv::Scalar est = kEstimateColours[i % 4];
    if (i < result.courses.size()) {
      Polyline(img, map, result.courses[i], cv::Scalar(255, 255, 255), 1);
      for (std::size_t k = 1; k < result.courses[i].size(); ++k) {
        const cv::Point2f q = map.Px(result.courses[i][k].x(), result.courses[i][k].y());
        cv::drawMarker(img, cv::Point(static_cast<int>(q.x), static_cast<int>(q.y)),
                       cv::Scalar(255, 255, 255), cv::MARKER_TILTED_CROSS, 12, 2, cv::LINE_AA);
      }
    }
    Polyline(img, map, paths[i], colour, 2);
    if (i < result.estimated_paths.size()) Polyline(img, map, result.estimated_paths[i], est, 1);
    if (!paths[i].empty()) {
      const sim::Vec2 a = paths[i].front(), e = paths[i].back();
      cv::circle(img, map.P(a.x(), a.y()), 5 * 16, colour, 2, cv::LINE_AA, 4);
      cv::circle(img, map.P(e.x(), e.y()), 4 * 16, colour, -1, cv::LINE_AA, 4);
      const cv::Point2f q = map.Px(a.x(), a.y());
      cv::putText(img, scenario.robots[i].name, cv::Point(static_cast<int>(q.x) + 8, static_cast<int>(q.y) - 8),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
}

// The panel below the map: axes, the ball centre's height over time (0 to ball_top), a label.
void DrawHeightPanel(cv::Mat& img, const Layout& layout, const Scenario& scenario,
                     const std::vector<double>& bz, double ball_top, const BallEstimateTrack& estimate) {
  const int map_height = layout.map_height, width = layout.width;
  const int top = map_height + 10, bottom = map_height + layout.panel - 22, left = 60, right = width - 20;
  cv::rectangle(img, cv::Point(0, map_height), cv::Point(width, map_height + layout.panel),
                cv::Scalar(255, 255, 255), -1);
  cv::line(img, cv::Point(left, bottom), cv::Point(right, bottom), cv::Scalar(0, 0, 0), 1);
  cv::line(img, cv::Point(left, top), cv::Point(left, bottom), cv::Scalar(0, 0, 0), 1);
  std::vector<cv::Point> pts;
  for (std::size_t k = 0; k < bz.size(); ++k) {
    const double t = static_cast<double>(k) * scenario.output_interval;
    const double u = left + (right - left) * t / std::max(scenario.duration, 1e-9);
    const double v = bottom - (bottom - top) * bz[k] / ball_top;
    pts.emplace_back(static_cast<int>(std::lround(u * 16.0)), static_cast<int>(std::lround(v * 16.0)));
  }
  cv::polylines(img, pts, false, kBallRolling, 2, cv::LINE_AA, 4);
  auto at = [&](double t, double z) {
    const double u = left + (right - left) * t / std::max(scenario.duration, 1e-9);
    const double v = bottom - (bottom - top) * std::clamp(z / ball_top, 0.0, 1.0);
    return cv::Point(static_cast<int>(std::lround(u * 16.0)), static_cast<int>(std::lround(v * 16.0)));
  };
  for (std::size_t k = 1; k < estimate.t.size(); ++k) {
    if (!Joined(estimate, k)) continue;
    cv::line(img, at(estimate.t[k - 1], estimate.p[k - 1].z()), at(estimate.t[k], estimate.p[k].z()), kBallEstimate,
             1, cv::LINE_AA, 4);
  }
  char label[160];
  std::snprintf(label, sizeof label, "ball centre height (0 - %.2f m) over time (0 - %.1f s)", ball_top,
                scenario.duration);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline);
  cv::putText(img, label, cv::Point(right - size.width, top + 12), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

// The strip at the bottom: the scenario's name, seed and duration, and a key per line style.
void DrawLegend(cv::Mat& img, const Layout& layout, const Scenario& scenario, bool ball_estimate) {
  const int y0 = layout.height - 52;
  cv::rectangle(img, cv::Point(0, y0 - 6), cv::Point(layout.width, layout.height), cv::Scalar(255, 255, 255), -1);
  char title[256];
  std::snprintf(title, sizeof title, "%s  seed %llu  %.1f s", scenario.name.c_str(),
                static_cast<unsigned long long>(scenario.seed), scenario.duration);
  cv::putText(img, title, cv::Point(10, y0 + 12), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  int x = 10;
  auto key = [&](const cv::Scalar& colour, int thickness, const std::string& label) {
    cv::line(img, cv::Point(x, y0 + 34), cv::Point(x + 24, y0 + 34), colour, thickness, cv::LINE_AA);
    cv::putText(img, label, cv::Point(x + 30, y0 + 38), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    x += 40 + static_cast<int>(label.size()) * 8;
  };
  for (std::size_t i = 0; i < scenario.robots.size() && i < 4; ++i) {
    key(kRobotColours[i], 2, scenario.robots[i].name + " true");
    key(kEstimateColours[i], 2, scenario.robots[i].name + " estimated");
  }
  key(cv::Scalar(170, 170, 170), 2, "course (white)");
  if (scenario.ball.present) {
    key(kBallRolling, 2, "ball on the floor");
    key(kBallFlying, 3, "ball in the air");
    if (ball_estimate) key(kBallEstimate, 1, scenario.robots.front().name + "'s ball estimate");
  }
  if (!scenario.occluders.empty()) key(cv::Scalar(90, 90, 90), 1, "occluders");
}

// JSON text of a name: quotes, backslashes and control characters escaped.
std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// A coordinate in metres, to 0.1 mm, never "-0.0000".
std::string Metres(double v) {
  if (std::abs(v) < 5e-5) v = 0.0;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string XY(double x, double y) { return "[" + Metres(x) + ", " + Metres(y) + "]"; }

std::string ColourHex(const Eigen::Vector3f& linear) {
  const cv::Scalar bgr = ToBgr(linear);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<unsigned>(std::lround(bgr[2])),
                static_cast<unsigned>(std::lround(bgr[1])), static_cast<unsigned>(std::lround(bgr[0])));
  return buf;
}

}  // namespace

std::string WorldJson(const Scenario& scenario, const RunResult& result) {
  Bounds bounds;
  const std::vector<Footprint> items = Footprints(scenario.world.primitives, &bounds);
  std::string out = "{\n  \"format\": \"omnisim_world_map\",\n  \"version\": 1,\n";
  out += "  \"world\": " + JsonString(scenario.world.name) + ",\n";
  out += "  \"scenario\": " + JsonString(scenario.name) + ",\n";
  out += "  \"shapes\": [";
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Footprint& it = items[i];
    const scene::Primitive& p = *it.p;
    out += std::string(i ? "," : "") + "\n    {\"name\": " + JsonString(p.name) + ", \"kind\": \"" +
           (p.paint ? "paint" : p.collides ? "solid" : "surface") + "\", \"colour\": \"" +
           ColourHex(p.material.colour) + "\", \"top_m\": " + Metres(it.top) + ", ";
    const bool horizontal = std::abs(p.world_T_body.linear()(2, 2)) > 0.999;
    if (p.shape == scene::Shape::kAnnulus && horizontal) {
      const Eigen::Vector3d c = p.world_T_body.translation();
      out += "\"ring\": {\"centre\": " + XY(c.x(), c.y()) + ", \"inner_m\": " + Metres(p.size.y()) +
             ", \"outer_m\": " + Metres(p.size.x()) + "}}";
      continue;
    }
    std::vector<cv::Point2f> pts, hull;
    for (const auto& q : it.pts) pts.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
    cv::convexHull(pts, hull);
    out += "\"polygon\": [";
    for (std::size_t k = 0; k < hull.size(); ++k) out += (k ? ", " : "") + XY(hull[k].x, hull[k].y);
    out += "]}";
  }
  out += "\n  ],\n  \"landmarks\": [";
  const scene::Landmarks& l = scenario.world.landmarks;
  bool first = true;
  const auto landmark = [&](const char* kind, const std::string& name, const std::string& label, double x,
                            double y, double z) {
    out += std::string(first ? "" : ",") + "\n    {\"kind\": \"" + kind + "\", \"name\": " + JsonString(name) +
           ", \"label\": " + JsonString(label) + ", \"position\": [" + Metres(x) + ", " + Metres(y) + ", " +
           Metres(z) + "]}";
    first = false;
  };
  for (const auto& g : l.goals) landmark("goal", g.name, g.name, g.mouth_centre.x(), g.mouth_centre.y(), 0.0);
  for (const auto& c : l.corner_posts) landmark("corner_post", c.name, c.name, c.position.x(), c.position.y(), c.z);
  for (const auto& s : l.lights) landmark("light", s.name, s.label, s.position.x(), s.position.y(), s.position.z());
  out += "\n  ],\n  \"entities\": [";
  for (std::size_t i = 0; i < result.entities.size(); ++i) {
    const char* kind = i < scenario.robots.size()                              ? "robot"
                       : i < scenario.robots.size() + scenario.occluders.size() ? "occluder"
                                                                                : "ball";
    out += std::string(i ? "," : "") + "\n    {\"name\": " + JsonString(result.entities[i]) + ", \"kind\": \"" +
           kind + "\"";
    if (i < result.courses.size() && result.courses[i].size() >= 2) {
      out += ", \"course\": [";
      for (std::size_t k = 0; k < result.courses[i].size(); ++k) {
        out += (k ? ", " : "") + XY(result.courses[i][k].x(), result.courses[i][k].y());
      }
      out += "]";
    }
    out += "}";
  }
  out += "\n  ],\n  \"ball_radius_m\": " + Metres(scenario.ball.present ? scenario.ball.radius : 0.0) + "\n}\n";
  return out;
}

void WriteTrajectoryPng(const Scenario& scenario, const RunResult& result, const std::string& path) {
  Bounds bounds;
  const std::vector<Footprint> items = Footprints(scenario.world.primitives, &bounds);
  const Tracks tracks = TracksOf(result, &bounds);
  for (const auto& course : result.courses) {
    for (const auto& q : course) bounds.Extend(q.x(), q.y());
  }
  // The ball is the last entity; the height panel shows when it leaves the floor.
  const int ball_row = static_cast<int>(result.entities.size()) - 1;
  const bool ball = scenario.ball.present && ball_row >= 0;
  double ball_top = 0.0;
  if (ball) {
    for (double z : tracks.heights[static_cast<std::size_t>(ball_row)]) ball_top = std::max(ball_top, z);
  }
  const bool height_panel = scenario.ball.present && ball_top > scenario.ball.radius + 0.05;
  const Layout layout = LayoutFor(bounds, height_panel);
  cv::Mat img(layout.height, layout.width, CV_8UC3, cv::Scalar(245, 245, 245));

  DrawWorld(img, layout.map, items);
  DrawOccluders(img, layout.map, tracks.paths, scenario.robots.size(), scenario.occluders.size());
  if (ball) {
    DrawBall(img, layout.map, scenario, tracks.paths[static_cast<std::size_t>(ball_row)],
             tracks.heights[static_cast<std::size_t>(ball_row)]);
  }
  const BallEstimateTrack ball_estimate = ball ? BallEstimateOf(result) : BallEstimateTrack{};
  DrawBallEstimate(img, layout.map, ball_estimate);
  DrawRobots(img, layout.map, scenario, result, tracks.paths);
  if (height_panel) {
    DrawHeightPanel(img, layout, scenario, tracks.heights[static_cast<std::size_t>(ball_row)], ball_top,
                    ball_estimate);
  }
  DrawLegend(img, layout, scenario, !ball_estimate.t.empty());
  errno = 0;
  if (!cv::imwrite(path, img)) ThrowOutputWriteError(path);
}

}  // namespace omnisim::runner
