// A camera of any model, as one value type: what render, vision and localization hold.
//
// Every model answers the same two questions:
//   Project(p_sensor)  -> the pixel where a point (sensor frame, metres) is imaged, or nullopt
//                         when it is not imaged (behind the lens, outside the mirror's rim, in
//                         the blind zone, outside the image);
//   Unproject(px)      -> the ray along which the world is seen through that pixel, or nullopt.
// Neither ever returns NaN. The models are exact: no lookup tables inside.
// A few queries describe the geometry behind the rays for those (the renderer) that need more
// than rays: where they are seen from (viewpoint_circle, ViewpointDistance) and, for the
// perspective model, its frustum.
#pragma once

#include <string_view>
#include <variant>

#include "omnisim/optics/conical.h"
#include "omnisim/optics/double_sphere.h"
#include "omnisim/optics/fisheye.h"
#include "omnisim/optics/hyperbolic.h"
#include "omnisim/optics/kannala_brandt.h"
#include "omnisim/optics/perspective.h"
#include "omnisim/optics/scaramuzza.h"
#include "omnisim/optics/unified.h"

namespace omnisim::optics {

// A perspective camera's field of view in its sensor frame (x right, y down, z forward): the
// directions (x, y, z), z > 0, imaged inside the image are those with x / z in [x_min, x_max]
// and y / z in [y_min, y_max], the tangents of the image's outer pixel edges (u = -0.5 and
// width - 0.5, v = -0.5 and height - 0.5; pixel edges, not centres).
struct Frustum {
  double x_min = 0.0, x_max = 0.0;  // x / z at the left and right image edges
  double y_min = 0.0, y_max = 0.0;  // y / z at the top and bottom image edges
};

class Camera {
 public:
  using Model = std::variant<PerspectiveCamera, HyperbolicCamera, ConicalCamera, FisheyeCamera, UnifiedCamera,
                             KannalaBrandtCamera, DoubleSphereCamera, ScaramuzzaCamera>;

  explicit Camera(Model model) : model_(std::move(model)) {}

  std::optional<Vec2> Project(const Vec3& p_sensor) const;
  std::optional<Ray> Unproject(const Vec2& px) const;

  const ImageSize& image() const;
  // "perspective", "hyperbolic", "conical", "fisheye", or one of the calibration toolboxes'
  // central models "unified", "kannala_brandt", "double_sphere", "scaramuzza": the camera
  // file's `model:`.
  std::string_view model_name() const;
  // True when every ray starts at the sensor origin (all models but the conical mirror).
  bool is_central() const { return !std::holds_alternative<ConicalCamera>(model_); }

  // Non-central cameras (the conical mirror): the circle on which the viewpoints of the rays
  // lie (ConicalCamera::viewpoint_circle, sensor frame, metres). nullopt for central cameras,
  // whose one viewpoint is the sensor origin.
  std::optional<ViewpointCircle> viewpoint_circle() const;
  // How far (metres) a ray that Unproject gave starts beyond its viewpoint: its viewpoint is
  // ray.origin - ViewpointDistance(ray) * ray.direction. 0 for central cameras (the ray starts
  // at the viewpoint); the conical mirror: from the ray's virtual pinhole, on
  // viewpoint_circle(), to its mirror point (ConicalCamera::VirtualPinholeDistance).
  double ViewpointDistance(const Ray& ray) const;
  // The perspective model's frustum; nullopt for the other models.
  std::optional<Frustum> perspective_frustum() const;

  // The pixel the optical axis is imaged at (the principal point; Scaramuzza's centre).
  Vec2 principal_point() const;

  const Model& model() const { return model_; }

 private:
  Model model_;
};

}  // namespace omnisim::optics
