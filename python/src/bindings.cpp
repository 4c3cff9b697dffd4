// `import omnisim`: cameras, scenes and the renderer, scenarios run whole or step by step, the
// stage structures of runner/interfaces.h, and the errors of the command line.
#include "omnisim/python/bindings.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/input_error.h"
#include "omnisim/render/renderer.h"
#include "omnisim/runner/interfaces.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/scene/scene.h"
#include "omnisim/scene/scene_file.h"

namespace omnisim::python {
namespace {

using runner::CameraFrame;
using runner::PerceptionOutput;

// --- Cameras -------------------------------------------------------------------------------

using CameraPtr = std::shared_ptr<optics::Camera>;

CameraPtr Mutable(const std::shared_ptr<const optics::Camera>& camera) {
  return std::const_pointer_cast<optics::Camera>(camera);
}

using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;

void RequireColumns(const Points& a, py::ssize_t columns, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != columns) {
    throw py::value_error(std::string(what) + " must be an N x " + std::to_string(columns) +
                          " array, but its shape is (" +
                          [&] {
                            std::string s;
                            for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
                            return s;
                          }() + ")");
  }
}

// (pixels N x 2, visible N): masked rows are 0, never NaN.
py::tuple Project(const optics::Camera& camera, const Points& points) {
  RequireColumns(points, 3, "points");
  const py::ssize_t n = points.shape(0);
  py::array_t<double> pixels({n, py::ssize_t{2}});
  py::array_t<bool> visible(n);
  const double* in = points.data();
  double* out = pixels.mutable_data();
  bool* ok = visible.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const optics::Vec3 p(in[3 * i], in[3 * i + 1], in[3 * i + 2]);
      const std::optional<optics::Vec2> px = p.allFinite() ? camera.Project(p) : std::nullopt;
      ok[i] = px.has_value();
      out[2 * i] = px ? px->x() : 0.0;
      out[2 * i + 1] = px ? px->y() : 0.0;
    }
  }
  return py::make_tuple(pixels, visible);
}

// (directions N x 3, visible N), with the rays' origins first when asked: unit directions,
// masked rows 0.
py::tuple Unproject(const optics::Camera& camera, const Points& pixels, bool origins) {
  RequireColumns(pixels, 2, "pixels");
  const py::ssize_t n = pixels.shape(0);
  py::array_t<double> directions({n, py::ssize_t{3}});
  py::array_t<double> starts({n, py::ssize_t{3}});
  py::array_t<bool> visible(n);
  const double* in = pixels.data();
  double* d = directions.mutable_data();
  double* o = starts.mutable_data();
  bool* ok = visible.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const optics::Vec2 px(in[2 * i], in[2 * i + 1]);
      const std::optional<optics::Ray> ray = px.allFinite() ? camera.Unproject(px) : std::nullopt;
      ok[i] = ray.has_value();
      for (int k = 0; k < 3; ++k) {
        d[3 * i + k] = ray ? ray->direction[k] : 0.0;
        o[3 * i + k] = ray ? ray->origin[k] : 0.0;
      }
    }
  }
  if (origins) return py::make_tuple(starts, directions, visible);
  return py::make_tuple(directions, visible);
}

void DefineCamera(py::module_& m) {
  py::class_<optics::Camera, CameraPtr>(m, "Camera",
                                        "A camera model (docs/cameras.md), from a camera file.")
      .def_static(
          "load", [](const std::string& path) { return std::make_shared<optics::Camera>(config::LoadCameraFile(path)); },
          py::arg("path"), "Reads a camera file; omnisim.InputError on any problem.")
      .def_property_readonly("model", [](const optics::Camera& c) { return std::string(c.model_name()); })
      .def_property_readonly("width", [](const optics::Camera& c) { return c.image().width; })
      .def_property_readonly("height", [](const optics::Camera& c) { return c.image().height; })
      .def_property_readonly("is_central", &optics::Camera::is_central)
      .def("project", &Project, py::arg("points"),
           "points: N x 3 (sensor frame, m) -> (pixels N x 2, visible N bool); pixels of "
           "points that are not imaged are 0, never NaN.")
      .def("unproject", &Unproject, py::arg("pixels"), py::arg("origins") = false,
           "pixels: N x 2 -> (directions N x 3 unit, visible N bool), or with origins=True "
           "(origins N x 3, directions, visible); rows of pixels without a ray are 0.")
      .def("__repr__", [](const optics::Camera& c) {
        return "<omnisim.Camera " + std::string(c.model_name()) + " " + std::to_string(c.image().width) + "x" +
               std::to_string(c.image().height) + ">";
      });
}

// --- The stage structures (runner/interfaces.h) ----------------------------------------------

Eigen::Matrix4d Matrix(const Eigen::Isometry3d& t) { return t.matrix(); }
Eigen::Isometry3d Isometry(const Eigen::Matrix4d& m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = m.topLeftCorner<3, 3>();
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

template <typename T, typename C>
void Transform(C& c, const char* name, Eigen::Isometry3d T::*member) {
  c.def_property(
      name, [member](const T& self) { return Matrix(self.*member); },
      [member](T& self, const Eigen::Matrix4d& m) { self.*member = Isometry(m); }, "4 x 4 matrix");
}

void DefineStageTypes(py::module_& m) {
  py::class_<core::Pose2>(m, "Pose2", "A planar pose: x, y (m), yaw (rad).")
      .def(py::init([](double x, double y, double yaw) { return core::Pose2{x, y, yaw}; }), py::arg("x") = 0.0,
           py::arg("y") = 0.0, py::arg("yaw") = 0.0)
      .def_readwrite("x", &core::Pose2::x)
      .def_readwrite("y", &core::Pose2::y)
      .def_readwrite("yaw", &core::Pose2::yaw)
      .def("__mul__", [](const core::Pose2& a, const core::Pose2& b) { return a * b; })
      .def("inverse", &core::Pose2::Inverse)
      .def("__repr__", [](const core::Pose2& p) {
        return "omnisim.Pose2(x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) + ", yaw=" + std::to_string(p.yaw) + ")";
      });
  py::class_<core::Twist2>(m, "Twist2", "A planar velocity: vx, vy (m/s), omega (rad/s).")
      .def(py::init([](double vx, double vy, double omega) { return core::Twist2{vx, vy, omega}; }),
           py::arg("vx") = 0.0, py::arg("vy") = 0.0, py::arg("omega") = 0.0)
      .def_readwrite("vx", &core::Twist2::vx)
      .def_readwrite("vy", &core::Twist2::vy)
      .def_readwrite("omega", &core::Twist2::omega)
      .def("__repr__", [](const core::Twist2& t) {
        return "omnisim.Twist2(vx=" + std::to_string(t.vx) + ", vy=" + std::to_string(t.vy) + ", omega=" + std::to_string(t.omega) + ")";
      });

  py::class_<runner::CameraInfo> info(m, "CameraInfo");
  info.def_readonly("name", &runner::CameraInfo::name)
      .def_property_readonly("model", [](const runner::CameraInfo& c) { return Mutable(c.model); })
      .def_readonly("rate_hz", &runner::CameraInfo::rate_hz);
  Transform(info, "robot_T_sensor", &runner::CameraInfo::robot_T_sensor);

  py::class_<runner::RobotContext>(m, "RobotContext", "What a stage knows of its robot when a run starts.")
      .def_readonly("robot", &runner::RobotContext::robot)
      .def_property_readonly("drive", [](const runner::RobotContext& c) {
        return c.drive == sim::DriveKind::kOmni ? "omni" : "differential";
      })
      .def_property_readonly("max_speed", [](const runner::RobotContext& c) { return c.limits.max_speed; })
      .def_property_readonly("max_omega", [](const runner::RobotContext& c) { return c.limits.max_omega; })
      .def_readonly("known_world_T_robot_start", &runner::RobotContext::known_world_T_robot_start)
      .def_readonly("cameras", &runner::RobotContext::cameras)
      .def_readonly("control_period", &runner::RobotContext::control_period)
      .def_readonly("seed", &runner::RobotContext::seed);

  py::class_<CameraFrame> frame(m, "CameraFrame", "What perception gets: the image and what the robot knows of its camera.");
  frame.def_readonly("stamp", &CameraFrame::stamp)
      .def_readonly("index", &CameraFrame::index)
      .def_readonly("camera", &CameraFrame::camera)
      .def_property_readonly("model", [](const CameraFrame& f) { return Mutable(f.model); })
      .def_property_readonly(
          "image", [](py::object self) { return ImageView(self.cast<const CameraFrame&>().image, self, false); },
          "H x W x 3 uint8 BGR, read-only, the runner's own pixels (no copy)");
  Transform(frame, "robot_T_sensor", &CameraFrame::robot_T_sensor);

  py::class_<runner::Detection>(m, "Detection")
      .def(py::init([](std::string label, Eigen::Vector2d pixel, Eigen::Vector3d direction, std::optional<double> range,
                       double score) {
             runner::Detection d;
             d.label = std::move(label);
             d.pixel = pixel;
             d.sensor_direction = direction;
             d.range = range;
             d.score = score;
             return d;
           }),
           py::arg("label") = "", py::arg("pixel") = Eigen::Vector2d::Zero(),
           py::arg("sensor_direction") = Eigen::Vector3d::UnitX(), py::arg("range") = std::nullopt,
           py::arg("score") = 1.0)
      .def_readwrite("label", &runner::Detection::label)
      .def_readwrite("pixel", &runner::Detection::pixel)
      .def_readwrite("sensor_direction", &runner::Detection::sensor_direction)
      .def_readwrite("range", &runner::Detection::range)
      .def_readwrite("score", &runner::Detection::score);

  py::class_<PerceptionOutput>(m, "PerceptionOutput")
      .def(py::init([](double stamp, std::string camera, std::vector<runner::Detection> detections, py::object observations) {
             PerceptionOutput out;
             out.stamp = stamp;
             out.camera = std::move(camera);
             out.detections = std::move(detections);
             if (!observations.is_none()) out.observations = observations;
             return out;
           }),
           py::arg("stamp") = 0.0, py::arg("camera") = "", py::arg("detections") = std::vector<runner::Detection>{},
           py::arg("observations") = py::none())
      .def_readwrite("stamp", &PerceptionOutput::stamp)
      .def_readwrite("camera", &PerceptionOutput::camera)
      .def_readwrite("detections", &PerceptionOutput::detections)
      .def_property(
          "observations",
          [](const PerceptionOutput& p) -> py::object {
            if (const py::object* o = std::any_cast<py::object>(&p.observations)) return *o;
            return py::none();
          },
          [](PerceptionOutput& p, py::object o) {
            if (o.is_none()) {
              p.observations.reset();
            } else {
              p.observations = std::move(o);
            }
          },
          "any Python object, for the estimator of the same pipeline; None when a C++ stage's");

  py::class_<runner::OdometryReading>(m, "OdometryReading")
      .def_readonly("stamp", &runner::OdometryReading::stamp)
      .def_readonly("command_robot", &runner::OdometryReading::command_robot)
      .def_readonly("wheel_twist_robot", &runner::OdometryReading::wheel_twist_robot)
      .def_readonly("wheel_angles", &runner::OdometryReading::wheel_angles)
      .def_readonly("odom_T_robot", &runner::OdometryReading::odom_T_robot);

  py::class_<runner::EstimatorInput>(m, "EstimatorInput")
      .def_readonly("t", &runner::EstimatorInput::t)
      .def_readonly("odometry", &runner::EstimatorInput::odometry)
      .def_readonly("perceptions", &runner::EstimatorInput::perceptions);

  py::class_<runner::ObjectEstimate>(m, "ObjectEstimate")
      .def(py::init([](std::string label, Eigen::Vector3d p) { return runner::ObjectEstimate{std::move(label), p}; }),
           py::arg("label") = "", py::arg("world_p") = Eigen::Vector3d::Zero())
      .def_readwrite("label", &runner::ObjectEstimate::label)
      .def_readwrite("world_p", &runner::ObjectEstimate::world_p);

  py::class_<runner::ScoredEstimate>(m, "ScoredEstimate",
                                     "An extra estimate to be scored (runner/interfaces.h): exactly one of "
                                     "world_T_robot, world_p_ball, world_p_ball_3d, world_objects.")
      .def(py::init([](std::string name, double stamp, std::optional<core::Pose2> pose, std::optional<Eigen::Vector2d> ball,
                       std::optional<Eigen::Vector3d> ball_3d, std::optional<std::vector<runner::ObjectEstimate>> objects) {
             return runner::ScoredEstimate{std::move(name), stamp, pose, ball, ball_3d, std::move(objects)};
           }),
           py::arg("name") = "", py::arg("stamp") = 0.0, py::arg("world_T_robot") = std::nullopt,
           py::arg("world_p_ball") = std::nullopt, py::arg("world_p_ball_3d") = std::nullopt,
           py::arg("world_objects") = std::nullopt)
      .def_readwrite("name", &runner::ScoredEstimate::name)
      .def_readwrite("stamp", &runner::ScoredEstimate::stamp)
      .def_readwrite("world_T_robot", &runner::ScoredEstimate::world_T_robot)
      .def_readwrite("world_p_ball", &runner::ScoredEstimate::world_p_ball)
      .def_readwrite("world_p_ball_3d", &runner::ScoredEstimate::world_p_ball_3d)
      .def_readwrite("world_objects", &runner::ScoredEstimate::world_objects);

  py::class_<runner::Estimate>(m, "Estimate")
      .def(py::init([](double stamp, bool valid, core::Pose2 pose, std::optional<Eigen::Vector3d> ball,
                       std::optional<Eigen::Vector3d> ball_v, std::vector<runner::ScoredEstimate> scored) {
             runner::Estimate e;
             e.stamp = stamp;
             e.valid = valid;
             e.world_T_robot = pose;
             e.world_p_ball = ball;
             e.world_v_ball = ball_v;
             e.scored = std::move(scored);
             return e;
           }),
           py::arg("stamp") = 0.0, py::arg("valid") = false, py::arg("world_T_robot") = core::Pose2{},
           py::arg("world_p_ball") = std::nullopt, py::arg("world_v_ball") = std::nullopt,
           py::arg("scored") = std::vector<runner::ScoredEstimate>{})
      .def_readwrite("stamp", &runner::Estimate::stamp)
      .def_readwrite("valid", &runner::Estimate::valid)
      .def_readwrite("world_T_robot", &runner::Estimate::world_T_robot)
      .def_readwrite("world_p_ball", &runner::Estimate::world_p_ball)
      .def_readwrite("world_v_ball", &runner::Estimate::world_v_ball)
      .def_readwrite("world_omega_ball", &runner::Estimate::world_omega_ball)
      .def_readwrite("scored", &runner::Estimate::scored);

  py::class_<runner::ControllerInput>(m, "ControllerInput")
      .def_readonly("t", &runner::ControllerInput::t)
      .def_readonly("estimate", &runner::ControllerInput::estimate);
}

// --- Scenes and the renderer ---------------------------------------------------------------

struct PyRenderer {
  std::vector<std::string> cameras;  // the scene's camera names, in order
  std::size_t bodies = 0;
  std::unique_ptr<render::Renderer> renderer;
};

std::size_t CameraIndex(const std::vector<std::string>& names, const py::object& camera) {
  if (py::isinstance<py::str>(camera)) {
    const std::string name = camera.cast<std::string>();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return i;
    }
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw py::key_error("no camera '" + name + "' in the scene (its cameras: " + known + ")");
  }
  const long long i = camera.cast<long long>();
  if (i < 0 || static_cast<std::size_t>(i) >= names.size()) {
    throw py::index_error("camera " + std::to_string(i) + ": the scene has " + std::to_string(names.size()));
  }
  return static_cast<std::size_t>(i);
}

std::unique_ptr<PyRenderer> MakeRenderer(const scene::Scene& scene, int supersampling, double texels_per_pixel,
                                         int face_size, int face_bands, std::uint64_t noise_seed) {
  render::RenderOptions o;
  o.supersampling = supersampling;
  o.texels_per_pixel = texels_per_pixel;
  o.face_size = face_size;
  o.face_bands = face_bands;
  o.noise_seed = noise_seed;
  if (const std::optional<core::ParamError> e = o.Validate()) throw py::value_error(e->key + ": " + e->rule);
  auto r = std::make_unique<PyRenderer>();
  for (const scene::SceneCamera& c : scene.cameras) r->cameras.push_back(c.name);
  r->bodies = scene.bodies.size();
  r->renderer = std::make_unique<render::Renderer>(scene, o);
  return r;
}

// {"image": H x W x 3 uint8 BGR, "ids": H x W uint16, "depth": H x W float32 (m along the
// pixel's ray)}, the last two when asked; each array owns what the GL readback wrote.
py::dict Render(PyRenderer& r, const py::object& camera, double time, bool ids, bool depth,
                const std::optional<std::vector<Eigen::Matrix4d>>& poses) {
  const std::size_t index = CameraIndex(r.cameras, camera);
  if (!(time >= 0.0) || !std::isfinite(time)) throw py::value_error("time must be a finite number >= 0 s");
  std::vector<Eigen::Isometry3d> world_T_bodies;
  if (poses) {
    if (poses->size() != r.bodies) {
      throw py::value_error("poses: one 4 x 4 pose per scene body (" + std::to_string(r.bodies) + "), got " +
                            std::to_string(poses->size()));
    }
    for (const Eigen::Matrix4d& p : *poses) world_T_bodies.push_back(Isometry(p));
  }
  render::OutputSelection selection;
  selection.ids = ids;
  selection.distance = depth;
  render::RenderOutputs out;
  // As `omnisim render --time`: the time numbers the frame, for the sensor noise.
  const auto frame = static_cast<std::uint64_t>(std::llround(time * 1e6));
  {
    py::gil_scoped_release release;
    r.renderer->Render(index, world_T_bodies, &out, selection, frame);
  }
  py::dict result;
  result["image"] = ImageArray(std::move(out.colour));
  if (ids) result["ids"] = ImageArray(std::move(out.ids));
  if (depth) result["depth"] = ImageArray(std::move(out.distance));
  return result;
}

void DefineRendering(py::module_& m) {
  py::class_<scene::Scene, std::shared_ptr<scene::Scene>>(m, "Scene", "A scene file: a world, bodies, cameras (docs/scenes.md).")
      .def_static(
          "load", [](const std::string& path) { return std::make_shared<scene::Scene>(scene::LoadSceneFile(path)); },
          py::arg("path"))
      .def_property_readonly("cameras",
                             [](const scene::Scene& s) {
                               std::vector<std::string> names;
                               for (const scene::SceneCamera& c : s.cameras) names.push_back(c.name);
                               return names;
                             })
      .def("camera", [](const scene::Scene& s, const py::object& camera) {
        std::vector<std::string> names;
        for (const scene::SceneCamera& c : s.cameras) names.push_back(c.name);
        return std::make_shared<optics::Camera>(s.cameras[CameraIndex(names, camera)].camera);
      })
      .def_property_readonly("bodies", [](const scene::Scene& s) {
        std::vector<std::string> names;
        for (const scene::Body& b : s.bodies) names.push_back(b.name);
        return names;
      });

  const render::RenderOptions defaults;
  py::class_<PyRenderer>(m, "Renderer", "The off-screen renderer over one scene (docs/rendering.md).")
      .def(py::init(&MakeRenderer), py::arg("scene"), py::arg("supersampling") = defaults.supersampling,
           py::arg("texels_per_pixel") = defaults.texels_per_pixel, py::arg("face_size") = defaults.face_size,
           py::arg("face_bands") = defaults.face_bands, py::arg("noise_seed") = defaults.noise_seed)
      .def("render", &Render, py::arg("camera"), py::arg("time") = 0.0, py::arg("ids") = false,
           py::arg("depth") = false, py::arg("poses") = std::nullopt,
           "camera: name or index; -> {'image', and 'ids', 'depth' when asked}")
      .def_property_readonly("last_render_ms", [](const PyRenderer& r) { return r.renderer->last_timings().total; })
      .def_property_readonly("gl_renderer", [](const PyRenderer& r) { return r.renderer->gl_renderer(); });
  m.def(
      "render",
      [defaults](const scene::Scene& scene, const py::object& camera, double time, bool ids, bool depth) {
        std::unique_ptr<PyRenderer> r = MakeRenderer(scene, defaults.supersampling, defaults.texels_per_pixel,
                                                     defaults.face_size, defaults.face_bands, defaults.noise_seed);
        return Render(*r, camera, time, ids, depth, std::nullopt);
      },
      py::arg("scene"), py::arg("camera"), py::arg("time") = 0.0, py::arg("ids") = false, py::arg("depth") = false,
      "One frame with a renderer of its own (set-up included); use omnisim.Renderer for many.");
}

// --- Scenarios ---------------------------------------------------------------------------------

struct StepFrame {
  std::string robot;
  CameraFrame frame;
  PerceptionOutput perception;
};

struct PyResult {
  std::shared_ptr<const runner::Scenario> scenario;
  runner::RunResult result;
};

struct PyScenario {
  std::shared_ptr<runner::Scenario> scenario;
  std::unique_ptr<runner::SteppedRun> run;  // once step() was called
  std::vector<StepFrame> frames;            // the frames of the last step
  bool finished = false;
};

runner::ScenarioOverrides Overrides(std::optional<std::uint64_t> seed) {
  runner::ScenarioOverrides o;
  o.seed = seed;
  return o;
}

std::unique_ptr<PyScenario> Wrap(runner::Scenario s, std::optional<double> duration) {
  if (duration) runner::SetDuration(&s, *duration, "duration");
  auto out = std::make_unique<PyScenario>();
  out->scenario = std::make_shared<runner::Scenario>(std::move(s));
  return out;
}

void RequireNotFinished(const PyScenario& s) {
  if (s.finished) throw py::value_error("this scenario's run is finished: load it again to run it again");
}

runner::SteppedRun& Started(PyScenario& s) {
  RequireNotFinished(s);
  if (!s.run) {
    runner::RunOptions options;
    PyScenario* self = &s;
    options.on_frame = [self](std::size_t robot, const CameraFrame& frame, const PerceptionOutput& output) {
      self->frames.push_back(StepFrame{self->scenario->robots[robot].name, frame, output});
    };
    s.run = std::make_unique<runner::SteppedRun>(*s.scenario, options);
  }
  return *s.run;
}

// The run being stepped (started now when none is), for reading; after a stage raised too.
const runner::SteppedRun& Current(PyScenario& s) { return s.run ? *s.run : Started(s); }

PyResult Finish(PyScenario& s) {
  runner::SteppedRun& run = Started(s);
  s.frames.clear();
  s.finished = true;
  return PyResult{s.scenario, run.Finish()};
}

// Steps; a run that raised (a stage's StageError) is over: its state is half a step.
bool Step(PyScenario& s, int steps) {
  runner::SteppedRun& run = Started(s);
  s.frames.clear();
  bool more = true;
  try {
    for (int i = 0; i < steps && more; ++i) more = run.Step();
  } catch (...) {
    s.finished = true;
    throw;
  }
  return more;
}

// The current truth: per robot and occluder (x, y, yaw), the ball (x, y, z).
py::dict Truth(const runner::SteppedRun& run) {
  const sim::SimState& state = run.state();
  const std::vector<std::string>& names = run.so_far().entities;
  py::dict out;
  for (std::size_t i = 0; i < state.robots.size() && i < names.size(); ++i) {
    const sim::Pose2& p = state.robots[i].world_T_robot;
    out[py::str(names[i])] = py::make_tuple(p.x, p.y, p.yaw);
  }
  if (run.scenario().ball.present) {
    const sim::Vec3& b = state.ball.world_p_ball;
    out["ball"] = py::make_tuple(b.x(), b.y(), b.z());
  }
  return out;
}

// The estimates.csv rows so far as an N x 7 float64 array (t, robot, quantity, estimate, truth,
// error, age).
py::array_t<double> EstimateRows(const std::vector<runner::EstimateRow>& rows) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), py::ssize_t{7}});
  double* d = out.mutable_data();
  for (const runner::EstimateRow& r : rows) {
    for (const double v : {r.t, double(r.robot), double(r.quantity), r.estimate, r.truth, r.error, r.age}) *d++ = v;
  }
  return out;
}

// scored.csv's rows (the estimates scored at their stamps) by name: each an N x 3 float64
// array of t, position_error (m) and heading_error (deg, absolute), in the order scored.
py::dict ScoredRows(const std::vector<runner::ScoredRow>& rows) {
  std::map<std::string, std::vector<const runner::ScoredRow*>> by_name;
  for (const runner::ScoredRow& r : rows) by_name[r.name].push_back(&r);
  py::dict out;
  for (const auto& [name, list] : by_name) {
    py::array_t<double> a({static_cast<py::ssize_t>(list.size()), py::ssize_t{3}});
    double* d = a.mutable_data();
    for (const runner::ScoredRow* r : list) {
      *d++ = r->t;
      *d++ = r->position_error;
      *d++ = r->heading_error;
    }
    out[py::str(name)] = a;
  }
  return out;
}

// truth.csv's rows as an N x 8 float64 array (t, entity, x, y, z, roll, pitch, yaw).
py::array_t<double> TruthRows(const std::vector<runner::TruthRow>& rows) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), py::ssize_t{8}});
  double* d = out.mutable_data();
  for (const runner::TruthRow& r : rows) {
    for (const double v : {r.t, double(r.entity), r.x, r.y, r.z, r.roll, r.pitch, r.yaw}) *d++ = v;
  }
  return out;
}

void DefineScenarios(py::module_& m) {
  py::class_<StepFrame>(m, "StepFrame", "A frame a robot's perception got in the last step, and its output.")
      .def_readonly("robot", &StepFrame::robot)
      .def_readonly("frame", &StepFrame::frame)
      .def_readonly("perception", &StepFrame::perception);

  py::class_<PyResult>(m, "Result", "A finished run: what `omnisim run` writes.")
      .def_property_readonly("metrics", [](const PyResult& r) { return r.result.metrics; })
      .def_property_readonly("passed", [](const PyResult& r) { return r.result.passed; })
      .def_property_readonly("frames_rendered", [](const PyResult& r) { return r.result.frames_rendered; })
      .def_property_readonly("wall_seconds", [](const PyResult& r) { return r.result.wall_seconds; })
      .def_property_readonly("entities", [](const PyResult& r) { return r.result.entities; })
      .def_property_readonly("truth", [](const PyResult& r) { return TruthRows(r.result.truth); },
                             "N x 8: t, entity, x, y, z, roll, pitch, yaw (truth.csv)")
      .def_property_readonly("estimates", [](const PyResult& r) { return EstimateRows(r.result.estimates); },
                             "N x 7: t, robot, quantity, estimate, truth, error, age (estimates.csv)")
      .def("metrics_json", [](const PyResult& r) { return runner::MetricsJson(r.result); })
      .def("truth_csv", [](const PyResult& r) { return runner::TruthCsv(r.result); })
      .def("estimates_csv", [](const PyResult& r) { return runner::EstimatesCsv(*r.scenario, r.result); })
      .def("scored_csv", [](const PyResult& r) { return runner::ScoredCsv(*r.scenario, r.result); })
      .def(
          "write",
          [](const PyResult& r, const std::string& folder) {
            runner::OutputFolder out(folder);
            runner::WriteRunFiles(*r.scenario, r.result, out.staging());
            out.Commit();
          },
          py::arg("folder"), "Writes the run's files (not frames/) into folder, whole or not at all.");

  py::class_<PyScenario>(m, "Scenario", "A scenario (docs/scenarios.md), run whole or step by step.")
      .def_static(
          "load",
          [](const std::string& name_or_path, std::optional<std::uint64_t> seed, std::optional<double> duration) {
            const std::string file = runner::RequireScenarioFile(name_or_path);
            return Wrap(runner::LoadScenarioFile(file, Overrides(seed)), duration);
          },
          py::arg("path"), py::arg("seed") = std::nullopt, py::arg("duration") = std::nullopt,
          "A scenario file or a name in scenarios/; omnisim.InputError on any problem.")
      .def_static(
          "from_dict",
          [](const py::dict& d, const std::string& file, std::optional<std::uint64_t> seed, std::optional<double> duration) {
            return Wrap(runner::LoadScenarioString(DictToYaml(d), file, Overrides(seed)), duration);
          },
          py::arg("scenario"), py::arg("file") = "<dict>", py::arg("seed") = std::nullopt,
          py::arg("duration") = std::nullopt,
          "The scenario as a dict (a scenario file's keys); `file` names it in errors and its "
          "folder resolves relative paths.")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario->name; })
      .def_property_readonly("file", [](const PyScenario& s) { return s.scenario->file; })
      .def_property_readonly("duration", [](const PyScenario& s) { return s.scenario->duration; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.scenario->seed; })
      .def_property_readonly("time_step", [](const PyScenario& s) { return s.scenario->time_step; })
      .def_property_readonly("robots", [](const PyScenario& s) {
        std::vector<std::string> names;
        for (const runner::ScenarioRobot& r : s.scenario->robots) names.push_back(r.name);
        return names;
      })
      .def_property_readonly("metric_names", [](const PyScenario& s) { return runner::MetricNames(*s.scenario); })
      .def(
          "run",
          [](PyScenario& s, std::optional<std::string> out) {
            if (s.run) {
              if (out) throw py::value_error("run(out=...) after step(): use finish() and Result.write");
              return Finish(s);
            }
            RequireNotFinished(s);
            s.finished = true;
            if (out) return PyResult{s.scenario, runner::RunToFolder(*s.scenario, *out)};
            return PyResult{s.scenario, runner::RunScenario(*s.scenario)};
          },
          py::arg("out") = std::nullopt,
          "Runs to the end (the rest, after step()); with out, writes the files there as "
          "`omnisim run --out` does, frames/ included.")
      .def("step", &Step, py::arg("steps") = 1,
           "Advances physics steps; False once the run has reached its end.")
      .def("finish", &Finish, "The remaining steps, then the metrics.")
      .def_property_readonly("time", [](PyScenario& s) { return Current(s).time(); })
      .def_property_readonly("truth", [](PyScenario& s) { return Truth(Current(s)); },
                             "now: {robot or occluder: (x, y, yaw), 'ball': (x, y, z)}")
      .def_property_readonly("frames", [](const PyScenario& s) { return s.frames; },
                             "the frames perceived in the last step() call")
      .def_property_readonly("estimates", [](PyScenario& s) { return EstimateRows(Current(s).so_far().estimates); },
                             "estimates.csv's rows so far, N x 7")
      .def_property_readonly("truth_rows", [](PyScenario& s) { return TruthRows(Current(s).so_far().truth); },
                             "truth.csv's rows so far, N x 8")
      .def_property_readonly("scored", [](PyScenario& s) { return ScoredRows(Current(s).so_far().scored); },
                             "scored.csv's rows so far by name: {name: N x 3 (t, position_error, heading_error)}");
}

// --- Errors ----------------------------------------------------------------------------------

void DefineErrors(py::module_& m) {
  // Leaked on purpose: the translator below needs them for the life of the process.
  static const py::handle input_error =
      py::exception<config::InputError>(m, "InputError", PyExc_ValueError).release();
  static const py::handle stage_error = py::exception<StageError>(m, "StageError", PyExc_RuntimeError).release();
  static const py::handle output_error =
      py::exception<runner::OutputWriteError>(m, "OutputWriteError", PyExc_OSError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error)(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("key") = e.key();
      error.attr("rule") = e.rule();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    } catch (const StageError& e) {
      PyErr_SetString(stage_error.ptr(), e.what());
    } catch (const runner::OutputWriteError& e) {
      PyErr_SetString(output_error.ptr(), e.what());
    }
  });
}

}  // namespace

void DefineModule(py::module_& m) {
  m.doc() = "omnisim: simulation testbed for omnidirectional robot vision (docs/python.md)";
  DefineErrors(m);
  DefineCamera(m);
  DefineStageTypes(m);
  DefineRendering(m);
  DefineScenarios(m);
}

}  // namespace omnisim::python
