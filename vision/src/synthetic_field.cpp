#include "omnisim/vision/synthetic_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "omnisim/scene/goal_geometry.h"

namespace omnisim::vision {
namespace {

using localization::Vec2;

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  cv::Vec3d normal;
  cv::Vec3f rgb;
  std::uint16_t id = 0;
  bool floor = false;
};

struct Box {  // oriented about z
  cv::Vec3d centre, half;
  double yaw = 0.0;
  cv::Vec3f rgb;
  std::uint16_t id = 0;
};

struct Cylinder {  // vertical
  double x = 0, y = 0, radius = 0, z0 = 0, z1 = 0;
  cv::Vec3f rgb;
  std::uint16_t id = 0;
};

struct Sphere {
  cv::Vec3d centre;
  double radius = 0;
  cv::Vec3f rgb;
  std::uint16_t id = 0;
};

void IntersectBox(const Box& b, const cv::Vec3d& o, const cv::Vec3d& d, Hit* hit) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const cv::Vec3d p = o - b.centre;
  const cv::Vec3d ol(c * p[0] + s * p[1], -s * p[0] + c * p[1], p[2]);
  const cv::Vec3d dl(c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]);
  double t_near = -std::numeric_limits<double>::infinity(), t_far = -t_near;
  int axis = -1;
  double sign = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dl[i]) < 1e-15) {
      if (std::abs(ol[i]) > b.half[i]) return;
      continue;
    }
    double t1 = (-b.half[i] - ol[i]) / dl[i], t2 = (b.half[i] - ol[i]) / dl[i];
    double enter_sign = -1.0;
    if (t1 > t2) {
      std::swap(t1, t2);
      enter_sign = 1.0;
    }
    if (t1 > t_near) {
      t_near = t1;
      axis = i;
      sign = enter_sign;
    }
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far || t_near <= 1e-9 || t_near >= hit->t || axis < 0) return;
  cv::Vec3d nl(0, 0, 0);
  nl[axis] = sign;
  hit->t = t_near;
  hit->normal = cv::Vec3d(c * nl[0] - s * nl[1], s * nl[0] + c * nl[1], nl[2]);
  hit->rgb = b.rgb;
  hit->id = b.id;
  hit->floor = false;
}

void IntersectCylinder(const Cylinder& cy, const cv::Vec3d& o, const cv::Vec3d& d, Hit* hit) {
  const double ox = o[0] - cy.x, oy = o[1] - cy.y;
  const double a = d[0] * d[0] + d[1] * d[1];
  if (a < 1e-15) return;
  const double b = 2.0 * (ox * d[0] + oy * d[1]);
  const double c = ox * ox + oy * oy - cy.radius * cy.radius;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  if (t <= 1e-9 || t >= hit->t) return;
  const double z = o[2] + t * d[2];
  if (z < cy.z0 || z > cy.z1) return;
  hit->t = t;
  hit->normal = cv::Vec3d((ox + t * d[0]) / cy.radius, (oy + t * d[1]) / cy.radius, 0.0);
  hit->rgb = cy.rgb;
  hit->id = cy.id;
  hit->floor = false;
}

void IntersectSphere(const Sphere& s, const cv::Vec3d& o, const cv::Vec3d& d, Hit* hit) {
  const cv::Vec3d p = o - s.centre;
  const double b = p.dot(d), c = p.dot(p) - s.radius * s.radius;
  const double disc = b * b - c;
  if (disc < 0.0) return;
  const double t = -b - std::sqrt(disc);
  if (t <= 1e-9 || t >= hit->t) return;
  hit->t = t;
  hit->normal = (p + t * d) / s.radius;
  hit->rgb = s.rgb;
  hit->id = s.id;
  hit->floor = false;
}

float ToSrgb(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// A fixed pseudo-random shade per 5 cm carpet cell, in [-1, 1].
double CellNoise(double x, double y) {
  const auto ix = static_cast<std::int64_t>(std::floor(x / 0.05));
  const auto iy = static_cast<std::int64_t>(std::floor(y / 0.05));
  std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^
                    (static_cast<std::uint64_t>(iy) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h & 0xFFFF) / 32767.5 - 1.0;
}

// The hall around the field: a ceiling kCeilingHeight above the floor, walls at
// x = +-kHallHalfSize[0], y = +-kHallHalfSize[1].
constexpr double kCeilingHeight = 6.0;            // m
constexpr double kHallHalfSize[2] = {10.0, 8.0};  // m

// Object ids in the order of first use, from 1; each new name enters the legend.
class IdTable {
 public:
  explicit IdTable(std::map<std::uint16_t, std::string>* legend) : legend_(legend) {}
  std::uint16_t Of(const std::string& name) {
    auto it = ids_.find(name);
    if (it != ids_.end()) return it->second;
    const auto id = static_cast<std::uint16_t>(ids_.size() + 1);
    ids_[name] = id;
    (*legend_)[id] = name;
    return id;
  }

 private:
  std::map<std::string, std::uint16_t> ids_;
  std::map<std::uint16_t, std::string>* legend_;
};

// What a frame shows besides the hall and the floor, world frame.
struct Shapes {
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
};

// The goal element's boxes (scene/goal_geometry.h, its default thicknesses): a white frame and
// walls in the goal's colour.
void AddGoal(const localization::FieldGoal& g, const SyntheticFieldOptions& o, std::uint16_t id,
             std::vector<Box>* boxes) {
  const cv::Vec3f colour = g.colour == localization::GoalColour::kYellow ? o.goal_yellow : o.goal_blue;
  const double yaw = std::atan2(g.into.y(), g.into.x());
  scene::GoalGeometry geometry;
  geometry.width = g.width;
  geometry.height = g.height;
  geometry.depth = g.depth;
  for (const scene::GoalBox& b : scene::GoalBoxes(geometry)) {
    const cv::Vec3d lo(b.lo.x(), b.lo.y(), b.lo.z()), hi(b.hi.x(), b.hi.y(), b.hi.z());
    const cv::Vec3d c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const Vec2 centre = g.mouth_centre + c[0] * g.into + c[1] * g.left();
    boxes->push_back({cv::Vec3d(centre.x(), centre.y(), c[2]), half, yaw, b.frame ? o.white : colour, id});
  }
}

// Three equal bands, the middle one in the other goal's colour.
void AddCornerPost(const localization::CornerPost& p, const SyntheticFieldOptions& o, std::uint16_t id,
                   std::vector<Cylinder>* cylinders) {
  const bool yellow = p.side == localization::GoalColour::kYellow;
  const cv::Vec3f own = yellow ? o.goal_yellow : o.goal_blue;
  const cv::Vec3f other = yellow ? o.goal_blue : o.goal_yellow;
  const double band = p.height / 3.0;
  for (int k = 0; k < 3; ++k) {
    cylinders->push_back({p.position.x(), p.position.y(), p.radius, k * band, (k + 1) * band,
                          k == 1 ? other : own, id});
  }
}

// The black body and, 0.05 to 0.15 m below its top, the marker band standing out 5 mm.
void AddRobot(const SyntheticRobot& r, const SyntheticFieldOptions& o, std::uint16_t id,
              std::vector<Box>* boxes) {
  const Vec2 c = r.world_T_robot.translation();
  boxes->push_back({cv::Vec3d(c.x(), c.y(), 0.5 * r.height),
                    cv::Vec3d(r.half_size, r.half_size, 0.5 * r.height), r.world_T_robot.yaw,
                    o.robot, id});
  boxes->push_back({cv::Vec3d(c.x(), c.y(), r.height - 0.10),
                    cv::Vec3d(r.half_size + 0.005, r.half_size + 0.005, 0.05),
                    r.world_T_robot.yaw, r.marker_rgb, id});
}

// Goals, corner posts, the ball and the robots, in that order of ids.
Shapes BuildShapes(const localization::FieldMap& map, const std::optional<Vec2>& ball_world,
                   const std::vector<SyntheticRobot>& robots, const SyntheticFieldOptions& o,
                   IdTable* ids) {
  Shapes shapes;
  for (const localization::FieldGoal& g : map.goals) AddGoal(g, o, ids->Of(g.name), &shapes.boxes);
  for (const localization::CornerPost& p : map.posts) {
    AddCornerPost(p, o, ids->Of(p.name), &shapes.cylinders);
  }
  if (ball_world) {
    shapes.spheres.push_back({cv::Vec3d(ball_world->x(), ball_world->y(), o.ball_radius), o.ball_radius,
                              o.ball, ids->Of("ball")});
  }
  for (const SyntheticRobot& r : robots) AddRobot(r, o, ids->Of(r.name), &shapes.boxes);
  return shapes;
}

// The ids of the hall and the floor's paint, the first of every frame.
struct HallIds {
  std::uint16_t carpet, line, floor, wall, ceiling;
};

HallIds HallIdsOf(IdTable* ids) {
  const std::uint16_t carpet = ids->Of("carpet"), line = ids->Of("field_line");
  const std::uint16_t floor = ids->Of("floor"), wall = ids->Of("wall"), ceiling = ids->Of("ceiling");
  return {carpet, line, floor, wall, ceiling};
}

// Casts the rays of one robot pose: the hall, the shapes, the floor's paint; lit by one
// directional light (the world file's default: travelling along (0.3, 0.2, -1)) and an ambient
// term of 0.35.
class Tracer {
 public:
  Tracer(const Shapes& shapes, const HallIds& ids, const SyntheticFieldOptions& o,
         const localization::Pose2& world_T_robot)
      : shapes_(shapes),
        ids_(ids),
        o_(o),
        cy_(std::cos(world_T_robot.yaw)),
        sy_(std::sin(world_T_robot.yaw)),
        sensor_(world_T_robot.x, world_T_robot.y, o.sensor_height) {
    to_light_ = cv::Vec3d(-0.3, -0.2, 1.0);
    to_light_ /= cv::norm(to_light_);
  }

  // The linear RGB seen along a sensor-frame ray, and the object id there (0: nothing).
  cv::Vec3f Trace(const cv::Vec3d& ray_origin, const cv::Vec3d& ray_direction, std::uint16_t* id) const {
    const cv::Vec3d origin(sensor_[0] + cy_ * ray_origin[0] - sy_ * ray_origin[1],
                           sensor_[1] + sy_ * ray_origin[0] + cy_ * ray_origin[1],
                           sensor_[2] + ray_origin[2]);
    const cv::Vec3d d(cy_ * ray_direction[0] - sy_ * ray_direction[1],
                      sy_ * ray_direction[0] + cy_ * ray_direction[1], ray_direction[2]);
    Hit hit = HitHall(origin, d);
    for (const Box& b : shapes_.boxes) IntersectBox(b, origin, d, &hit);
    for (const Cylinder& c : shapes_.cylinders) IntersectCylinder(c, origin, d, &hit);
    for (const Sphere& s : shapes_.spheres) IntersectSphere(s, origin, d, &hit);
    if (hit.floor) PaintFloor(origin[0] + hit.t * d[0], origin[1] + hit.t * d[1], &hit);
    if (!std::isfinite(hit.t)) {
      *id = 0;
      return {0, 0, 0};
    }
    *id = hit.id;
    const double shade = 0.35 + 0.65 * std::max(0.0, hit.normal.dot(to_light_));
    return hit.rgb * static_cast<float>(shade);
  }

 private:
  // The floor (painted afterwards) or the ceiling, and the nearer wall.
  Hit HitHall(const cv::Vec3d& origin, const cv::Vec3d& d) const {
    Hit hit;
    if (d[2] < 0.0) {
      hit.t = -origin[2] / d[2];
      hit.normal = {0, 0, 1};
      hit.floor = true;
    } else if (d[2] > 0.0) {
      hit.t = (kCeilingHeight - origin[2]) / d[2];
      hit.normal = {0, 0, -1};
      hit.rgb = o_.ceiling;
      hit.id = ids_.ceiling;
    }
    for (int axis = 0; axis < 2; ++axis) {
      if (std::abs(d[axis]) < 1e-15) continue;
      const double t = ((d[axis] > 0 ? kHallHalfSize[axis] : -kHallHalfSize[axis]) - origin[axis]) / d[axis];
      if (t > 0.0 && t < hit.t) {
        hit.t = t;
        hit.normal = cv::Vec3d(0, 0, 0);
        hit.normal[axis] = d[axis] > 0 ? -1.0 : 1.0;
        hit.rgb = o_.hall_wall;
        hit.id = ids_.wall;
        hit.floor = false;
      }
    }
    return hit;
  }

  // The floor at (x, y): the field's lines (outline, halfway line, centre circle of 1 m), the
  // carpet (the field and the goals' areas behind the goal lines) with its cell shading, or the
  // hall's floor.
  void PaintFloor(double x, double y, Hit* hit) const {
    const double hx = o_.field_half_size[0], hy = o_.field_half_size[1], lw = 0.5 * o_.line_width;
    const bool on_carpet = (std::abs(x) <= hx && std::abs(y) <= hy) ||
                           (std::abs(x) <= hx + 0.54 && std::abs(y) <= 1.02);
    const double r = std::hypot(x, y);
    const bool line =
        std::abs(x) <= hx + lw && std::abs(y) <= hy + lw &&
        (std::abs(std::abs(x) - hx) <= lw || std::abs(std::abs(y) - hy) <= lw ||
         std::abs(x) <= lw || std::abs(r - 1.0) <= lw);
    if (line) {
      hit->rgb = o_.white;
      hit->id = ids_.line;
    } else if (on_carpet) {
      hit->rgb = o_.carpet * static_cast<float>(1.0 + 0.12 * CellNoise(x, y));
      hit->id = ids_.carpet;
    } else {
      hit->rgb = o_.hall_floor;
      hit->id = ids_.floor;
    }
  }

  const Shapes& shapes_;
  const HallIds ids_;
  const SyntheticFieldOptions& o_;
  const double cy_, sy_;    // the robot's heading
  const cv::Vec3d sensor_;  // world
  cv::Vec3d to_light_;      // world, unit
};

cv::Vec3b ToSrgbBgr(const cv::Vec3f& rgb) {
  return cv::Vec3b(cv::saturate_cast<std::uint8_t>(255.0f * ToSrgb(rgb[2])),
                   cv::saturate_cast<std::uint8_t>(255.0f * ToSrgb(rgb[1])),
                   cv::saturate_cast<std::uint8_t>(255.0f * ToSrgb(rgb[0])));
}

// The camera's blur, then its Gaussian noise (seeded).
void AddSensorEffects(const SyntheticFieldOptions& o, cv::Mat* bgr) {
  if (o.blur_sigma > 0.0) cv::GaussianBlur(*bgr, *bgr, cv::Size(), o.blur_sigma);
  if (o.noise_sigma > 0.0) {
    cv::Mat noise(bgr->size(), CV_32FC3), image;
    cv::RNG rng(o.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise_sigma);
    bgr->convertTo(image, CV_32FC3);
    image += noise;
    image.convertTo(*bgr, CV_8UC3);
  }
}

}  // namespace

SyntheticField::SyntheticField(const localization::FieldMap& map, const optics::Camera& camera,
                               SyntheticFieldOptions options)
    : map_(map), camera_(camera), options_(options) {
  const int s = std::max(1, options_.supersampling);
  const int per_pixel = s * s + 1;  // the sub-samples, then the pixel centre (for the id)
  const int w = camera_.image().width, h = camera_.image().height;
  rays_.resize(static_cast<std::size_t>(w) * h * per_pixel);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      Ray* out = &rays_[(static_cast<std::size_t>(v) * w + u) * per_pixel];
      for (int k = 0; k < per_pixel; ++k) {
        const bool centre = k == s * s;
        const double du = centre ? 0.0 : ((k % s) + 0.5) / s - 0.5;
        const double dv = centre ? 0.0 : ((k / s) + 0.5) / s - 0.5;
        const auto ray = camera_.Unproject(optics::Vec2(u + du, v + dv));
        if (!ray) continue;
        out[k].origin = cv::Vec3d(ray->origin.x(), ray->origin.y(), ray->origin.z());
        out[k].direction = cv::Vec3d(ray->direction.x(), ray->direction.y(), ray->direction.z());
        out[k].valid = true;
      }
    }
  }
}

SyntheticFrame SyntheticField::Render(const localization::Pose2& world_T_robot,
                                      const std::optional<localization::Vec2>& ball_world,
                                      const std::vector<SyntheticRobot>& robots) const {
  SyntheticFrame frame;
  IdTable ids(&frame.legend);
  const HallIds hall = HallIdsOf(&ids);
  const Shapes shapes = BuildShapes(map_, ball_world, robots, options_, &ids);
  const Tracer tracer(shapes, hall, options_, world_T_robot);
  // Each pixel: the mean colour of its sub-samples, the object id at its centre.
  const int w = camera_.image().width, h = camera_.image().height;
  const int s = std::max(1, options_.supersampling), per_pixel = s * s + 1;
  frame.bgr.create(h, w, CV_8UC3);
  frame.ids.create(h, w, CV_16UC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Ray* rays = &rays_[(static_cast<std::size_t>(v) * w + u) * per_pixel];
      cv::Vec3f sum(0, 0, 0);
      std::uint16_t id = 0;
      for (int k = 0; k < s * s; ++k) {
        if (rays[k].valid) sum += tracer.Trace(rays[k].origin, rays[k].direction, &id);
      }
      id = 0;
      if (rays[s * s].valid) tracer.Trace(rays[s * s].origin, rays[s * s].direction, &id);
      frame.bgr.at<cv::Vec3b>(v, u) = ToSrgbBgr(sum / static_cast<float>(s * s));
      frame.ids.at<std::uint16_t>(v, u) = id;
    }
  }
  AddSensorEffects(options_, &frame.bgr);
  return frame;
}

}  // namespace omnisim::vision
