// build/omnisim-gamallo-figures: runs a Gamallo et al. scenario like `omnisim run` and writes
// the data of what docs/results/gamallo.md shows; report/omnisim_report.py draws the figures
// (docs/images/gamallo_*.png) with matplotlib, by the commands this tool prints:
//
//   omnisim-gamallo-figures SCENARIO.yaml --out DIR [--csv DIR2] [--frame K] [--duration S]
//
//   DIR2/gamallo_NAME_images.csv  per image: truth, the three estimates and their errors
//   DIR2/gamallo_NAME_detections.csv  per image: the detected lights' pixels (DIR2: DIR)
//   DIR2/gamallo_NAME_map.json    (not for a sweep of placements) the hall's free space, its
//                                 obstacles and the beacons: with the images CSV, `gamallo-path`
//                                 draws the map with the true path and, per image, the paper's
//                                 search as published (gamallo.paper), the extended search
//                                 (gamallo.global) and the MCL (gamallo.mcl), as in Fig. 10(a)
//   DIR/gamallo_NAME_frameK.png, .json  image K (default 8) as rendered, and the detected lights,
//                                 Map(P) at the search's estimate and the horizon rule's circle:
//                                 `gamallo-frame` draws them (Fig. 7, 8)
//   (`gamallo-errors` and `gamallo-sweep` draw the error per image (Fig. 10(b), (c)) or a
//   sweep's cumulative error from the images CSV.)
// and prints a summary of the errors. The stages are the registry's gamallo_lights,
// gamallo_global and gamallo_mcl, wrapped to record what they hand the runner: the scored
// estimates and each image's detections. The truth comes from the run's own state at each
// frame's stamp, as the runner scores it.
//
//   omnisim-gamallo-figures --sample-poses N --world WORLD.yaml --seed S
//
// prints N poses uniform over the world's free space (the sweep's placements).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "omnisim/config/input_error.h"
#include "omnisim/core/math.h"
#include "omnisim/localization/gamallo_map.h"
#include "omnisim/pipelines/gamallo.h"
#include "omnisim/pipelines/world_maps.h"
#include "omnisim/runner/builtins.h"
#include "omnisim/runner/run.h"
#include "omnisim/runner/scenario.h"
#include "omnisim/scene/world_file.h"

namespace {

namespace fs = std::filesystem;
namespace loc = omnisim::localization;
using namespace omnisim;

struct ImageRecord {
  double stamp = 0.0;
  std::vector<Eigen::Vector2d> detected;
  std::optional<sim::Pose2> paper, global, mcl, truth;
};

struct Recorder {
  std::map<long long, ImageRecord> images;  // by stamp in microseconds
  int frame_index = 8;
  cv::Mat frame;  // image `frame_index`
  double frame_stamp = -1.0;
  int frames_seen = 0;
  std::map<std::int64_t, sim::Pose2> truth_by_step;

  ImageRecord& At(double stamp) {
    ImageRecord& r = images[std::llround(stamp * 1e6)];
    r.stamp = stamp;
    return r;
  }
};

class RecordingPerception : public runner::Perception {
 public:
  RecordingPerception(std::unique_ptr<runner::Perception> inner, std::shared_ptr<Recorder> rec)
      : inner_(std::move(inner)), rec_(std::move(rec)) {}
  runner::PerceptionOutput Process(const runner::CameraFrame& frame) override {
    runner::PerceptionOutput out = inner_->Process(frame);
    if (const auto* lights = std::any_cast<pipelines::GamalloLights>(&out.observations)) {
      rec_->At(out.stamp).detected = lights->pixels;
      if (rec_->frames_seen++ == rec_->frame_index) {
        rec_->frame = frame.image.clone();
        rec_->frame_stamp = frame.stamp;
      }
    }
    return out;
  }
  void AddMetrics(runner::MetricValues* m) const override { inner_->AddMetrics(m); }

 private:
  std::unique_ptr<runner::Perception> inner_;
  std::shared_ptr<Recorder> rec_;
};

class RecordingEstimator : public runner::Estimator {
 public:
  RecordingEstimator(std::unique_ptr<runner::Estimator> inner, std::shared_ptr<Recorder> rec)
      : inner_(std::move(inner)), rec_(std::move(rec)) {}
  runner::Estimate Update(const runner::EstimatorInput& in) override {
    runner::Estimate e = inner_->Update(in);
    for (const runner::ScoredEstimate& s : e.scored) {
      if (!s.world_T_robot) continue;
      if (s.name == "gamallo.global") rec_->At(s.stamp).global = s.world_T_robot;
      if (s.name == "gamallo.mcl") rec_->At(s.stamp).mcl = s.world_T_robot;
      if (s.name == "gamallo.paper") rec_->At(s.stamp).paper = s.world_T_robot;
    }
    return e;
  }
  void AddMetrics(runner::MetricValues* m) const override { inner_->AddMetrics(m); }

 private:
  std::unique_ptr<runner::Estimator> inner_;
  std::shared_ptr<Recorder> rec_;
};

// The registry with the Gamallo stages wrapped by the recorders.
runner::Registry RecordingRegistry(const std::shared_ptr<Recorder>& rec) {
  runner::Registry registry = runner::Registry::WithBuiltins();
  pipelines::AddGamallo(&registry);
  {
    runner::RegistryEntry<runner::Perception> entry = *registry.FindPerception("gamallo_lights");
    auto factory = entry.factory;
    entry.factory = [factory, rec](config::MapReader& p, const runner::StageSetup& s) {
      runner::Maker<runner::Perception> make = factory(p, s);
      return runner::Maker<runner::Perception>([make, rec](const runner::RobotContext& robot) {
        return std::make_unique<RecordingPerception>(make(robot), rec);
      });
    };
    registry.AddPerception("gamallo_lights", entry);
  }
  for (const char* name : {"gamallo_global", "gamallo_mcl"}) {
    runner::RegistryEntry<runner::Estimator> entry = *registry.FindEstimator(name);
    auto factory = entry.factory;
    entry.factory = [factory, rec](config::MapReader& p, const runner::StageSetup& s) {
      runner::Maker<runner::Estimator> make = factory(p, s);
      return runner::Maker<runner::Estimator>([make, rec](const runner::RobotContext& robot) {
        return std::make_unique<RecordingEstimator>(make(robot), rec);
      });
    };
    registry.AddEstimator(name, entry);
  }
  return registry;
}

double PositionError(const sim::Pose2& a, const sim::Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double HeadingErrorDeg(const sim::Pose2& a, const sim::Pose2& b) {
  return std::abs(std::remainder(a.yaw - b.yaw, 2.0 * core::kPi)) / core::kDegToRad;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string JsonString(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

// The hall's map as the figure script draws it (report/omnisim_report.py gamallo-path): the free
// space's bounds, its obstacles (discs and boxes, grown by the clearance) and the beacons.
void WriteMapJson(const loc::BeaconMap& beacons, const loc::FreeSpace& area, const std::string& path) {
  std::ofstream out(path);
  out << "{\n  \"free_space\": {\"min\": [" << Num(area.min.x()) << ", " << Num(area.min.y()) << "], \"max\": ["
      << Num(area.max.x()) << ", " << Num(area.max.y()) << "]},\n  \"discs\": [";
  for (std::size_t i = 0; i < area.discs.size(); ++i) {
    const auto& d = area.discs[i];
    out << (i ? ",\n    " : "\n    ") << "{\"centre\": [" << Num(d.centre.x()) << ", " << Num(d.centre.y())
        << "], \"radius\": " << Num(d.radius) << "}";
  }
  out << "],\n  \"boxes\": [";
  for (std::size_t i = 0; i < area.boxes.size(); ++i) {
    const auto& b = area.boxes[i];
    out << (i ? ",\n    " : "\n    ") << "{\"centre\": [" << Num(b.centre.x()) << ", " << Num(b.centre.y())
        << "], \"half_size\": [" << Num(b.half_size.x()) << ", " << Num(b.half_size.y()) << "], \"yaw\": " << Num(b.yaw)
        << "}";
  }
  out << "],\n  \"beacons\": [";
  for (std::size_t i = 0; i < beacons.beacons.size(); ++i) {
    const loc::Beacon& b = beacons.beacons[i];
    out << (i ? ",\n    " : "\n    ") << "{\"name\": " << JsonString(b.name) << ", \"x\": " << Num(b.world_p.x())
        << ", \"y\": " << Num(b.world_p.y()) << "}";
  }
  out << "]\n}\n";
}

// Image K as the camera gave it (FRAME.png, the pixels the stages saw) and what the figure
// script draws on it (report/omnisim_report.py gamallo-frame): the detected lights, Map(P) at the
// search's estimate with the beacons' names, the horizon rule's circle (70 degrees, Fig. 7, 8).
void WriteFrameData(const Recorder& rec, const ImageRecord& image, const loc::BeaconMap& beacons,
                    const runner::Scenario& scenario, const std::string& stem) {
  if (rec.frame.empty()) return;
  cv::imwrite(stem + ".png", rec.frame);
  const runner::ScenarioRobot& robot = scenario.robots.front();
  const auto& mount = robot.cameras.front();
  loc::CeilingCameraSetup setup;
  setup.camera = std::make_shared<const optics::Camera>(mount.camera->camera);
  setup.robot_T_sensor = mount.robot_T_sensor;
  setup.max_zenith = 72.0 * core::kDegToRad;
  const Eigen::Vector2d centre = *setup.camera->Project(Eigen::Vector3d::UnitZ());
  const double z70 = 70.0 * core::kDegToRad;
  const double radius = (*setup.camera->Project(Eigen::Vector3d(std::sin(z70), 0, std::cos(z70))) - centre).norm();
  std::ofstream out(stem + ".json");
  out << "{\n  \"image\": " << JsonString(fs::path(stem + ".png").filename().string()) << ",\n  \"index\": "
      << rec.frame_index << ",\n  \"stamp\": " << Num(image.stamp) << ",\n  \"horizon\": {\"centre\": ["
      << Num(centre.x()) << ", " << Num(centre.y()) << "], \"radius\": " << Num(radius)
      << ", \"zenith_deg\": 70},\n  \"detected\": [";
  for (std::size_t i = 0; i < image.detected.size(); ++i) {
    out << (i ? ", " : "") << "[" << Num(image.detected[i].x()) << ", " << Num(image.detected[i].y()) << "]";
  }
  out << "],\n  \"map_at_estimate\": [";
  if (image.global) {
    const loc::Pose2 pose{image.global->x, image.global->y, image.global->yaw};
    const auto pixels = loc::MapThroughModel(beacons, setup, pose);
    bool first = true;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      if (!pixels[i]) continue;
      out << (first ? "\n    " : ",\n    ") << "{\"name\": " << JsonString(beacons.beacons[i].name) << ", \"u\": "
          << Num(pixels[i]->x()) << ", \"v\": " << Num(pixels[i]->y()) << "}";
      first = false;
    }
  }
  out << "]\n}\n";
}

struct Summary {
  std::vector<double> position, heading;
  void Add(const sim::Pose2& e, const sim::Pose2& t) {
    position.push_back(PositionError(e, t));
    heading.push_back(HeadingErrorDeg(e, t));
  }
  void Print(const std::string& name) const {
    if (position.empty()) return;
    auto mean = [](const std::vector<double>& v) {
      double s = 0.0;
      for (double x : v) s += x;
      return s / static_cast<double>(v.size());
    };
    const double failures = static_cast<double>(std::count_if(position.begin(), position.end(), [](double e) { return e > 1.0; }));
    std::printf("%-16s images %4zu  position mean %.3f max %.3f m  heading mean %.2f max %.2f deg  error > 1 m: %.1f %%\n",
                name.c_str(), position.size(), mean(position), *std::max_element(position.begin(), position.end()),
                mean(heading), *std::max_element(heading.begin(), heading.end()), 100.0 * failures / static_cast<double>(position.size()));
  }
};

int Usage() {
  std::cerr << "usage: omnisim-gamallo-figures SCENARIO.yaml --out DIR [--csv DIR2] [--frame K] [--duration S]\n"
               "       omnisim-gamallo-figures --sample-poses N --world WORLD.yaml --seed S\n";
  return 2;
}

// N poses uniform over the world's free space (as the localization stages see it, 0.35 m of
// clearance) with uniform headings, as the lines of a scenario's `placements: {poses: [...]}`.
int SamplePoses(int count, const std::string& world, std::uint64_t seed) {
  const loc::FreeSpace area = pipelines::GamalloFreeSpace(scene::LoadWorldFile(world), 0.35);
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); };
  for (int k = 0; k < count;) {
    const Eigen::Vector2d p(area.min.x() + (area.max.x() - area.min.x()) * uniform(),
                            area.min.y() + (area.max.y() - area.min.y()) * uniform());
    const double yaw = -180.0 + 360.0 * uniform();
    if (!area.Contains(p)) continue;
    std::printf("        - {position: [%.3f, %.3f], yaw_deg: %.1f}\n", p.x(), p.y(), yaw);
    ++k;
  }
  return 0;
}

int Main(int argc, char** argv) {
  std::string scenario_file, out, csv_out;
  int frame = 8;
  std::optional<double> duration;
  if (argc == 7 && std::string(argv[1]) == "--sample-poses" && std::string(argv[3]) == "--world" &&
      std::string(argv[5]) == "--seed") {
    return SamplePoses(std::stoi(argv[2]), argv[4], std::stoull(argv[6]));
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--csv" && i + 1 < argc) {
      csv_out = argv[++i];
    } else if (a == "--frame" && i + 1 < argc) {
      frame = std::stoi(argv[++i]);
    } else if (a == "--duration" && i + 1 < argc) {
      duration = std::stod(argv[++i]);
    } else if (scenario_file.empty() && a.rfind("--", 0) != 0) {
      scenario_file = a;
    } else {
      return Usage();
    }
  }
  if (scenario_file.empty() || out.empty()) {
    return Usage();
  }
  auto rec = std::make_shared<Recorder>();
  rec->frame_index = frame;
  const runner::Registry registry = RecordingRegistry(rec);
  runner::Scenario scenario = runner::LoadScenarioFile(scenario_file, registry);
  if (duration) runner::SetDuration(&scenario, *duration, "--duration");
  runner::RunOptions options;
  options.on_step = [rec](const sim::SimState& state) { rec->truth_by_step[state.step] = state.robots.front().world_T_robot; };
  const runner::RunResult result = runner::RunScenario(scenario, options);
  if (csv_out.empty()) csv_out = out;
  fs::create_directories(out);
  fs::create_directories(csv_out);

  std::vector<ImageRecord> images;
  Summary paper, global, mcl;
  for (auto& [key, r] : rec->images) {
    const auto it = rec->truth_by_step.lower_bound(std::llround(r.stamp / scenario.time_step));
    if (it != rec->truth_by_step.end()) r.truth = it->second;
    if (r.truth && r.paper) paper.Add(*r.paper, *r.truth);
    if (r.truth && r.global) global.Add(*r.global, *r.truth);
    if (r.truth && r.mcl) mcl.Add(*r.mcl, *r.truth);
    images.push_back(r);
  }
  const loc::BeaconMap beacons = pipelines::BeaconMapFromWorld(scenario.world, scenario.world_file);
  const loc::FreeSpace area = pipelines::GamalloFreeSpace(scenario.world, 0.35);
  const std::string stem = (fs::path(out) / ("gamallo_" + scenario.name.substr(scenario.name.find('_') + 1))).string();
  const bool sweep = !scenario.robots.front().placements.empty();
  const std::string data = (fs::path(csv_out) / fs::path(stem).filename()).string();
  if (!sweep) WriteMapJson(beacons, area, data + "_map.json");
  const std::string frame_stem = stem + "_frame" + std::to_string(frame);
  if (!rec->frame.empty()) WriteFrameData(*rec, rec->At(rec->frame_stamp), beacons, scenario, frame_stem);
  std::ofstream csv(data + "_images.csv");
  csv << "stamp,detections,truth_x,truth_y,truth_yaw,paper_x,paper_y,paper_yaw,paper_error_m,paper_error_deg,"
         "global_x,global_y,global_yaw,global_error_m,global_error_deg,mcl_x,mcl_y,mcl_yaw,mcl_error_m,mcl_error_deg\n";
  for (const ImageRecord& r : images) {
    csv << r.stamp << ',' << r.detected.size();
    auto pose = [&](const std::optional<sim::Pose2>& p) {
      if (p) {
        csv << ',' << p->x << ',' << p->y << ',' << p->yaw;
      } else {
        csv << ",,,";
      }
    };
    pose(r.truth);
    for (const auto* e : {&r.paper, &r.global, &r.mcl}) {
      pose(*e);
      if (*e && r.truth) {
        csv << ',' << PositionError(**e, *r.truth) << ',' << HeadingErrorDeg(**e, *r.truth);
      } else {
        csv << ",,";
      }
    }
    csv << '\n';
  }
  std::ofstream lights(data + "_detections.csv");
  lights << "stamp,u,v\n";
  for (const ImageRecord& r : images) {
    for (const Eigen::Vector2d& d : r.detected) lights << r.stamp << ',' << d.x() << ',' << d.y() << '\n';
  }
  paper.Print("gamallo.paper");
  global.Print("gamallo.global");
  mcl.Print("gamallo.mcl");
  for (const auto& [name, value] : result.metrics) {
    if (name.rfind("gamallo.", 0) == 0 && name.find(".p95") == std::string::npos) {
      std::printf("%s %.6g\n", name.c_str(), value);
    }
  }
  std::printf("wrote %s_images.csv, %s_detections.csv%s%s\n", data.c_str(), data.c_str(),
              sweep ? "" : (", " + data + "_map.json").c_str(),
              rec->frame.empty() ? "" : (", " + frame_stem + ".png and " + frame_stem + ".json").c_str());
  // The figures are drawn with matplotlib from these files (docs/reports.md).
  if (!sweep) {
    std::printf("draw %s_path.png with: python3 report/omnisim_report.py gamallo-path %s_images.csv --map %s_map.json "
                "--out %s_path.png --title '%s: the estimates of each image'\n",
                stem.c_str(), data.c_str(), data.c_str(), stem.c_str(), scenario.name.c_str());
  }
  if (!rec->frame.empty()) {
    std::printf("draw %s_frame.png with: python3 report/omnisim_report.py gamallo-frame %s.json --out %s_frame.png\n",
                stem.c_str(), frame_stem.c_str(), stem.c_str());
  }
  const std::string title = sweep ? scenario.name + ": " + std::to_string(images.size()) + " random poses"
                                  : scenario.name + ": error per image (cf. the paper's Fig. 10(b), (c))";
  std::printf("draw %s_errors.png with: python3 report/omnisim_report.py %s %s_images.csv --out %s_errors.png "
              "--title '%s'\n",
              stem.c_str(), sweep ? "gamallo-sweep" : "gamallo-errors", data.c_str(), stem.c_str(), title.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const config::InputError& e) {
    std::cerr << "omnisim-gamallo-figures: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "omnisim-gamallo-figures: internal error: " << e.what() << "\n";
    return 4;
  }
}
