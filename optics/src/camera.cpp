#include "omnisim/optics/camera.h"

namespace omnisim::optics {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace

std::optional<Vec2> Camera::Project(const Vec3& p_sensor) const {
  return std::visit([&](const auto& m) { return m.Project(p_sensor); }, model_);
}

std::optional<Ray> Camera::Unproject(const Vec2& px) const {
  return std::visit([&](const auto& m) { return m.Unproject(px); }, model_);
}

const ImageSize& Camera::image() const {
  return std::visit([](const auto& m) -> const ImageSize& { return m.image(); }, model_);
}

std::string_view Camera::model_name() const {
  return std::visit(Overloaded{[](const PerspectiveCamera&) { return "perspective"; },
                               [](const HyperbolicCamera&) { return "hyperbolic"; },
                               [](const ConicalCamera&) { return "conical"; },
                               [](const FisheyeCamera&) { return "fisheye"; },
                               [](const UnifiedCamera&) { return "unified"; },
                               [](const KannalaBrandtCamera&) { return "kannala_brandt"; },
                               [](const DoubleSphereCamera&) { return "double_sphere"; },
                               [](const ScaramuzzaCamera&) { return "scaramuzza"; }},
                    model_);
}

Vec2 Camera::principal_point() const {
  return std::visit(Overloaded{[](const FisheyeCamera& m) { return Vec2(m.params().u0, m.params().v0); },
                               [](const ScaramuzzaCamera& m) { return Vec2(m.params().yc, m.params().xc); },
                               [](const auto& m) { return Vec2(m.params().pinhole.cx, m.params().pinhole.cy); }},
                    model_);
}

std::optional<ViewpointCircle> Camera::viewpoint_circle() const {
  if (const auto* conical = std::get_if<ConicalCamera>(&model_)) {
    return conical->viewpoint_circle();
  }
  return std::nullopt;
}

double Camera::ViewpointDistance(const Ray& ray) const {
  if (const auto* conical = std::get_if<ConicalCamera>(&model_)) {
    return conical->VirtualPinholeDistance(ray.origin);
  }
  return 0.0;
}

std::optional<Frustum> Camera::perspective_frustum() const {
  const auto* perspective = std::get_if<PerspectiveCamera>(&model_);
  if (perspective == nullptr) return std::nullopt;
  const Pinhole& k = perspective->params().pinhole;
  const ImageSize& image = perspective->image();
  Frustum f;
  f.x_min = (-0.5 - k.cx) / k.fx;
  f.x_max = (image.width - 0.5 - k.cx) / k.fx;
  f.y_min = (-0.5 - k.cy) / k.fy;
  f.y_max = (image.height - 0.5 - k.cy) / k.fy;
  return f;
}

}  // namespace omnisim::optics
