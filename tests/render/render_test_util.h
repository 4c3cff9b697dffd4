// Scenes and measurements shared by the renderer tests: cameras of every model, scenes of
// small coloured markers at known points, and centroids of objects in rendered id images.
#pragma once

#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "omnisim/config/camera_file.h"
#include "omnisim/core/math.h"
#include "omnisim/optics/camera.h"
#include "omnisim/render/renderer.h"
#include "omnisim/scene/scene.h"

namespace omnisim::render::testing {

using optics::Vec2;
using optics::Vec3;

// The same images, byte for byte (an empty image is the same as none: not at all).
inline bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return !a.empty() && a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

inline optics::Camera CameraFromFile(const std::string& name) {
  return config::LoadCameraFile(std::string(OMNISIM_SOURCE_DIR) + "/cameras/" + name);
}

// Sun et al.'s conical camera (cameras/sun2004_conical.yaml) at twice the resolution: 640 x 480.
inline optics::Camera Conical640() {
  optics::ConicalCamera::Params p;
  p.image = {640, 480};
  p.pinhole = {172.0, 172.0, 334.0, 254.0};
  p.half_angle = 67.5 * core::kPi / 180.0;
  p.base_radius = 0.06;
  p.pinhole_distance = 0.0212;
  p.blind_radius = 0.002;
  return optics::Camera(optics::ConicalCamera(p));
}

// A camera pose that is not the identity, so that every test also checks world_T_sensor.
inline Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(1.0, -2.0, 0.7));
  t.rotate(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()));
  t.rotate(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
  return t;
}

inline scene::Primitive Sphere(const std::string& name, const Vec3& centre_world, double radius,
                               const Eigen::Vector3f& colour = {0.9f, 0.4f, 0.1f}) {
  scene::Primitive p;
  p.name = name;
  p.shape = scene::Shape::kSphere;
  p.world_T_body = Eigen::Isometry3d::Identity();
  p.world_T_body.translation() = centre_world;
  p.size = Vec3::Constant(radius);
  p.material.colour = colour;
  return p;
}

inline scene::Primitive Box(const std::string& name, const Vec3& centre_world, const Vec3& size,
                            const Eigen::Vector3f& colour = {0.5f, 0.5f, 0.5f}) {
  scene::Primitive p;
  p.name = name;
  p.shape = scene::Shape::kBox;
  p.world_T_body = Eigen::Isometry3d::Identity();
  p.world_T_body.translation() = centre_world;
  p.size = size;
  p.material.colour = colour;
  return p;
}

inline scene::SceneCamera StaticCamera(const optics::Camera& camera,
                                       const Eigen::Isometry3d& world_T_sensor,
                                       const std::string& name = "camera") {
  return scene::SceneCamera{name, "", camera, {}, "", world_T_sensor};
}

// A perspective camera of width x height pixels, focal length f px, `above` metres over the
// world origin looking straight down.
inline scene::SceneCamera DownwardCamera(int width, int height, double f, double above) {
  optics::PerspectiveCamera::Params p;
  p.image = {width, height};
  p.pinhole = {f, f, 0.5 * (width - 1), 0.5 * (height - 1)};
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  world_T_sensor.translation() = Vec3(0, 0, above);
  world_T_sensor.linear() = Eigen::AngleAxisd(core::kPi, Vec3::UnitX()).toRotationMatrix();
  return StaticCamera(optics::Camera(optics::PerspectiveCamera(p)), world_T_sensor);
}

// An 8-bit sRGB level as linear radiance in [0, 1] (the renderer's output encoding).
inline double SrgbToLinear(double level) {
  const double c = level / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Angle (radians) between the rays of neighbouring pixels at px: the camera's local resolution.
inline double PixelAngle(const optics::Camera& camera, const Vec2& px) {
  const auto a = camera.Unproject(px);
  const auto b = camera.Unproject(px + Vec2(1.0, 0.0));
  const auto c = camera.Unproject(px + Vec2(0.0, 1.0));
  double angle = 1e9;
  if (a && b) angle = std::min(angle, std::acos(std::min(1.0, a->direction.dot(b->direction))));
  if (a && c) angle = std::min(angle, std::acos(std::min(1.0, a->direction.dot(c->direction))));
  return angle;
}

struct Marker {
  std::string name;
  Vec3 centre_sensor;
  double radius = 0.0;
  Vec2 expected_px;  // Project(centre_sensor)
};

// Markers seen at the given pixels, at `distance` metres along each pixel's ray from its origin,
// `radius_px` pixels in (angular) radius. Pixels whose marker the camera does not project are
// skipped.
inline std::vector<Marker> MarkersAt(const optics::Camera& camera, const std::vector<Vec2>& pixels,
                                     const std::vector<double>& distances, double radius_px) {
  std::vector<Marker> markers;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const auto ray = camera.Unproject(pixels[i]);
    if (!ray) continue;
    const double d = distances[i % distances.size()];
    Marker m;
    m.name = "marker_" + std::to_string(markers.size());
    m.centre_sensor = ray->At(d);
    m.radius = radius_px * PixelAngle(camera, pixels[i]) * d;
    const auto px = camera.Project(m.centre_sensor);
    if (!px) continue;
    m.expected_px = *px;
    markers.push_back(m);
  }
  return markers;
}

inline scene::Scene MarkerScene(const optics::Camera& camera,
                                const std::vector<Marker>& markers,
                                const Eigen::Isometry3d& world_T_sensor) {
  scene::Scene s;
  s.world.name = "markers";
  for (const Marker& m : markers) {
    s.world.primitives.push_back(Sphere(m.name, world_T_sensor * m.centre_sensor, m.radius));
  }
  s.cameras.push_back(StaticCamera(camera, world_T_sensor));
  return s;
}

struct Blob {
  int pixels = 0;
  Vec2 centroid = Vec2::Zero();
};

// Pixels of the id image showing `id`, and their centroid.
inline Blob FindBlob(const cv::Mat& ids, std::uint16_t id) {
  Blob b;
  for (int v = 0; v < ids.rows; ++v) {
    for (int u = 0; u < ids.cols; ++u) {
      if (ids.at<std::uint16_t>(v, u) != id) continue;
      ++b.pixels;
      b.centroid += Vec2(u, v);
    }
  }
  if (b.pixels > 0) b.centroid /= b.pixels;
  return b;
}

// The marker's pixels found by casting every pixel-centre ray (Camera::Unproject) at the
// sphere on the CPU: an independent reference for the id image.
inline Blob RayCastBlob(const optics::Camera& camera, const Marker& m) {
  Blob b;
  const auto px = camera.Project(m.centre_sensor);
  const int reach = 60;
  const int u0 = px ? static_cast<int>(px->x()) : 0;
  const int v0 = px ? static_cast<int>(px->y()) : 0;
  for (int v = std::max(0, v0 - reach); v < std::min(camera.image().height, v0 + reach); ++v) {
    for (int u = std::max(0, u0 - reach); u < std::min(camera.image().width, u0 + reach); ++u) {
      const auto ray = camera.Unproject(Vec2(u, v));
      if (!ray) continue;
      const Vec3 oc = m.centre_sensor - ray->origin;
      const double along = oc.dot(ray->direction);
      if (along > 0.0 && (oc - along * ray->direction).squaredNorm() <= m.radius * m.radius) {
        ++b.pixels;
        b.centroid += Vec2(u, v);
      }
    }
  }
  if (b.pixels > 0) b.centroid /= b.pixels;
  return b;
}

// Number of 4-connected regions of `id` in the id image.
int ConnectedRegions(const cv::Mat& ids, std::uint16_t id);

// Grid of pixels across the camera's image where Unproject gives a ray.
inline std::vector<Vec2> PixelGrid(const optics::Camera& camera, int step, int margin = 6) {
  std::vector<Vec2> pixels;
  const auto& image = camera.image();
  for (int v = margin; v < image.height - margin; v += step) {
    for (int u = margin; u < image.width - margin; u += step) {
      bool ok = true;
      for (int dv = -margin; dv <= margin && ok; dv += margin) {
        for (int du = -margin; du <= margin && ok; du += margin) {
          ok = camera.Unproject(Vec2(u + du, v + dv)).has_value();
        }
      }
      if (ok) pixels.emplace_back(u + 0.37, v + 0.21);  // off the pixel centres on purpose
    }
  }
  return pixels;
}

}  // namespace omnisim::render::testing

namespace omnisim::render::testing {

// An independent reference for id images: every pixel-centre ray (Camera::Unproject) cast on
// the CPU at spheres and axis-aligned boxes (world frame), the nearest hit's id; 0 for none.
struct CpuShape {
  std::uint16_t id = 0;
  bool sphere = true;
  Vec3 centre_world = Vec3::Zero();
  Vec3 half_size = Vec3::Zero();  // box: half extents; sphere: (radius, -, -)
};

inline cv::Mat RayCastIds(const optics::Camera& camera, const Eigen::Isometry3d& world_T_sensor,
                          const std::vector<CpuShape>& shapes) {
  const auto& image = camera.image();
  cv::Mat ids(image.height, image.width, CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const auto ray = camera.Unproject(Vec2(u, v));
      if (!ray) continue;
      const Vec3 o = world_T_sensor * ray->origin;
      const Vec3 d = world_T_sensor.linear() * ray->direction;
      double best = 1e30;
      std::uint16_t id = 0;
      for (const CpuShape& s : shapes) {
        double t = -1.0;
        if (s.sphere) {
          const Vec3 oc = o - s.centre_world;
          const double b = oc.dot(d);
          const double c = oc.squaredNorm() - s.half_size.x() * s.half_size.x();
          const double disc = b * b - c;
          if (disc >= 0.0) t = -b - std::sqrt(disc);
        } else {
          double t0 = -1e30, t1 = 1e30;
          for (int k = 0; k < 3; ++k) {
            const double lo = s.centre_world[k] - s.half_size[k] - o[k];
            const double hi = s.centre_world[k] + s.half_size[k] - o[k];
            if (std::abs(d[k]) < 1e-15) {
              if (lo > 0.0 || hi < 0.0) t0 = 1e30;
              continue;
            }
            double a = lo / d[k], b = hi / d[k];
            if (a > b) std::swap(a, b);
            t0 = std::max(t0, a);
            t1 = std::min(t1, b);
          }
          if (t0 <= t1) t = t0;
        }
        if (t > 0.0 && t < best) {
          best = t;
          id = s.id;
        }
      }
      ids.at<std::uint16_t>(v, u) = id;
    }
  }
  return ids;
}

// Pixels where exactly one of the two id images shows `id`.
inline int MismatchedPixels(const cv::Mat& a, const cv::Mat& b, std::uint16_t id) {
  int n = 0;
  for (int v = 0; v < a.rows; ++v) {
    for (int u = 0; u < a.cols; ++u) {
      n += (a.at<std::uint16_t>(v, u) == id) != (b.at<std::uint16_t>(v, u) == id);
    }
  }
  return n;
}

}  // namespace omnisim::render::testing
