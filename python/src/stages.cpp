// The `type: python` stages: a Python class called where the runner calls a C++ stage, with the
// same structures (runner/interfaces.h; no truth reaches it), timed and scored by the runner
// like any other. A Python exception becomes a StageError naming the stage, the simulated time
// and the traceback.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "omnisim/python/bindings.h"

namespace omnisim::python {
namespace {

namespace fs = std::filesystem;

std::string Seconds(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t = %.6g s", t);
  return buf;
}

// The exception being handled, formatted as Python prints it (traceback first).
std::string Traceback(const py::error_already_set& e) {
  const auto object = [](py::handle h) -> py::object {
    return h ? py::reinterpret_borrow<py::object>(h) : py::none();  // no traceback: None
  };
  try {
    const py::list lines =
        py::module_::import("traceback").attr("format_exception")(object(e.type()), object(e.value()), object(e.trace()));
    std::string out;
    for (const py::handle line : lines) out += line.cast<std::string>();
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
  } catch (const std::exception&) {
    return e.what();
  }
}

// "robot r1: perception python my_vision.BallFinder"
struct StageName {
  std::string kind;    // perception, localization, controller
  std::string target;  // module.class
  std::string Of(const std::string& robot) const {
    return "robot " + robot + ": " + kind + " python " + target;
  }
};

// What every Python stage has: the instance, its name, and the conversion of its failures.
class PythonStage {
 public:
  PythonStage(py::object instance, std::string name) : instance_(std::move(instance)), name_(std::move(name)) {}
  ~PythonStage() {
    py::gil_scoped_acquire gil;
    instance_ = py::object();
  }
  PythonStage(const PythonStage&) = delete;
  PythonStage& operator=(const PythonStage&) = delete;

 protected:
  [[noreturn]] void Raised(const py::error_already_set& e, const std::string& when) const {
    throw StageError(name_ + " raised at " + when + ":\n" + Traceback(e));
  }
  [[noreturn]] void Returned(const std::string& method, const py::handle& value, const std::string& expected,
                             const std::string& when) const {
    throw StageError(name_ + ": " + method + "() returned a " +
                     py::str(value.get_type().attr("__name__")).cast<std::string>() + " at " + when +
                     ", expected " + expected);
  }
  void AddPythonMetrics(runner::MetricValues* metrics) const {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(instance_, "metrics")) return;
    py::object value;
    try {
      value = instance_.attr("metrics")();
    } catch (const py::error_already_set& e) {
      Raised(e, "the end of the run (metrics)");
    }
    try {
      for (const auto& [k, v] : value.cast<std::map<std::string, double>>()) (*metrics)[k] = v;
    } catch (const py::cast_error&) {
      Returned("metrics", value, "a dict of str to float", "the end of the run");
    }
  }

  py::object instance_;
  std::string name_;
};

class PythonPerception : public runner::Perception, PythonStage {
 public:
  using PythonStage::PythonStage;
  runner::PerceptionOutput Process(const runner::CameraFrame& frame) override {
    py::gil_scoped_acquire gil;
    const std::string when = Seconds(frame.stamp) + " (camera " + frame.camera + ", frame " + std::to_string(frame.index) + ")";
    py::object value;
    try {
      value = instance_.attr("process")(frame);
    } catch (const py::error_already_set& e) {
      Raised(e, when);
    }
    runner::PerceptionOutput out;
    out.stamp = frame.stamp;
    out.camera = frame.camera;
    if (value.is_none()) return out;
    try {
      if (py::isinstance<runner::PerceptionOutput>(value)) return value.cast<runner::PerceptionOutput>();
      out.detections = value.cast<std::vector<runner::Detection>>();
    } catch (const py::cast_error&) {
      Returned("process", value, "an omnisim.PerceptionOutput, a list of omnisim.Detection or None", when);
    }
    return out;
  }
  void AddMetrics(runner::MetricValues* metrics) const override { AddPythonMetrics(metrics); }
};

class PythonEstimator : public runner::Estimator, PythonStage {
 public:
  using PythonStage::PythonStage;
  runner::Estimate Update(const runner::EstimatorInput& input) override {
    py::gil_scoped_acquire gil;
    const std::string when = Seconds(input.t);
    py::object value;
    try {
      value = instance_.attr("update")(input);
    } catch (const py::error_already_set& e) {
      Raised(e, when);
    }
    try {
      return value.cast<runner::Estimate>();
    } catch (const py::cast_error&) {
      Returned("update", value, "an omnisim.Estimate", when);
    }
  }
  void AddMetrics(runner::MetricValues* metrics) const override { AddPythonMetrics(metrics); }
};

class PythonController : public runner::Controller, PythonStage {
 public:
  PythonController(py::object instance, std::string name) : PythonStage(std::move(instance), std::move(name)) {
    if (!py::hasattr(instance_, "course")) return;
    py::object value;
    try {
      value = instance_.attr("course")();
    } catch (const py::error_already_set& e) {
      Raised(e, "the start of the run (course)");
    }
    try {
      for (const std::vector<double>& p : value.cast<std::vector<std::vector<double>>>()) {
        if (p.size() != 2) throw py::cast_error("not a point");
        course_.emplace_back(p[0], p[1]);
      }
    } catch (const py::cast_error&) {
      Returned("course", value, "a list of (x, y) points", "the start of the run");
    }
  }
  sim::Twist2 Command(const runner::ControllerInput& input) override {
    py::gil_scoped_acquire gil;
    const std::string when = Seconds(input.t);
    py::object value;
    try {
      value = instance_.attr("command")(input);
    } catch (const py::error_already_set& e) {
      Raised(e, when);
    }
    try {
      if (py::isinstance<core::Twist2>(value)) return value.cast<core::Twist2>();
      const std::vector<double> v = value.cast<std::vector<double>>();
      if (v.size() == 3) return sim::Twist2{v[0], v[1], v[2]};
    } catch (const py::cast_error&) {
    }
    Returned("command", value, "an omnisim.Twist2 or (vx, vy, omega)", when);
  }
  std::vector<sim::Vec2> Course() const override { return course_; }
  int WaypointsReached() const override { return Ask<int>("waypoints_reached", 0); }
  bool Done() const override { return Ask<bool>("done", false); }
  void AddMetrics(runner::MetricValues* metrics) const override { AddPythonMetrics(metrics); }

 private:
  template <typename T>
  T Ask(const char* method, T fallback) const {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(instance_, method)) return fallback;
    py::object value;
    try {
      value = instance_.attr(method)();
    } catch (const py::error_already_set& e) {
      Raised(e, std::string("a control tick (") + method + ")");
    }
    try {
      return value.cast<T>();
    } catch (const py::cast_error&) {
      Returned(method, value, std::is_same_v<T, bool> ? "a bool" : "an int", "a control tick");
    }
  }
  std::vector<sim::Vec2> course_;
};

// The scenario's folder first on sys.path, so that `module:` finds the files beside it.
void AddScenarioFolder(const std::string& scenario_file) {
  const std::string folder = fs::absolute(fs::path(scenario_file).parent_path()).lexically_normal().string();
  py::list path = py::module_::import("sys").attr("path");
  for (const py::handle p : path) {
    if (py::isinstance<py::str>(p) && p.cast<std::string>() == folder) return;
  }
  path.insert(0, folder);
}

// The last line of a Python exception ("ModuleNotFoundError: No module named 'x'").
std::string LastLine(const py::error_already_set& e) {
  std::string text = Traceback(e);
  const std::size_t nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

template <typename Stage, typename Adapter>
runner::RegistryEntry<Stage> Entry(const char* kind, const char* method, const char* summary,
                                   std::function<void()> start_interpreter) {
  runner::RegistryEntry<Stage> entry;
  entry.summary = summary;
  entry.factory = [kind, method, start_interpreter](config::MapReader& params,
                                                    const runner::StageSetup& setup) -> runner::Maker<Stage> {
    if (start_interpreter) start_interpreter();
    py::gil_scoped_acquire gil;
    const std::string module = params.String("module");
    const std::string cls = params.String("class");
    py::dict values;
    if (std::optional<config::MapReader> p = params.OptionalMap("params")) values = MappingToDict(*p);
    AddScenarioFolder(setup.scenario_file);
    py::object imported;
    try {
      imported = py::module_::import(module.c_str());
    } catch (const py::error_already_set& e) {
      throw params.Error("module", "cannot import '" + module + "': " + LastLine(e));
    }
    if (!py::hasattr(imported, cls.c_str())) {
      throw params.Error("class", "module '" + module + "' has no class '" + cls + "'");
    }
    py::object type = imported.attr(cls.c_str());
    if (!py::hasattr(type, method)) {
      throw params.Error("class", "'" + module + "." + cls + "' has no method " + method + "(), which a " +
                                      kind + " stage needs");
    }
    const StageName name{kind, module + "." + cls};
    auto shared = std::make_shared<std::pair<py::object, py::dict>>(std::move(type), std::move(values));
    // The Maker outlives no interpreter: scenarios end before the program's interpreter does.
    return [shared, name](const runner::RobotContext& context) -> std::unique_ptr<Stage> {
      py::gil_scoped_acquire run_gil;
      const std::string stage = name.Of(context.robot);
      try {
        // A fresh copy of the parameters per run, so that one run cannot change the next.
        py::object instance = shared->first(context, py::module_::import("copy").attr("deepcopy")(shared->second));
        return std::make_unique<Adapter>(std::move(instance), stage);
      } catch (const py::error_already_set& e) {
        throw StageError(stage + " raised at the start of the run (its constructor):\n" + Traceback(e));
      }
    };
  };
  return entry;
}

}  // namespace

void AddPythonStages(runner::Registry* registry, std::function<void()> start_interpreter) {
  registry->AddPerception(
      "python", Entry<runner::Perception, PythonPerception>(
                    "perception", "process", "a Python class: module, class, params (docs/python.md)", start_interpreter));
  registry->AddEstimator(
      "python", Entry<runner::Estimator, PythonEstimator>(
                    "localization", "update", "a Python class: module, class, params (docs/python.md)", start_interpreter));
  registry->AddController(
      "python", Entry<runner::Controller, PythonController>(
                    "controller", "command", "a Python class: module, class, params (docs/python.md)", start_interpreter));
}

}  // namespace omnisim::python
