// world.json (docs/scenarios.md, "Outputs"): the world seen from above as data, from which
// `omnisim report` draws the run's map with matplotlib (docs/reports.md). A run draws no picture
// itself.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "omnisim/core/math.h"
#include "omnisim/runner/outputs.h"

namespace omnisim::runner {
namespace {

constexpr double kMaxDrawnBottom = 2.0;  // m: ceilings, lights and beams are left out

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

}  // namespace omnisim::runner
