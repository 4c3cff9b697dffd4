#include "omnisim/scene/scene_file.h"

#include <filesystem>
#include <set>

#include "elements.h"
#include "omnisim/config/camera_file.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/scene/pose.h"
#include "omnisim/scene/robot.h"
#include "omnisim/scene/world_file.h"
#include "world_reader.h"

namespace omnisim::scene {
namespace {

namespace fs = std::filesystem;
using config::MapReader;
using detail::Palette;

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// `pose: {position: [x, y] | [x, y, z], yaw_deg: Y}`: a robot standing on the floor.
Eigen::Isometry3d ReadRobotPose(MapReader& r) {
  MapReader pose = r.Map("pose");
  const double zero = 0.0;
  const Eigen::Vector3d position = detail::ReadPoint(pose, "position", &zero);
  const double yaw_deg = pose.OptionalNumber("yaw_deg").value_or(0.0);
  pose.Finish();
  return PoseFromRpyDeg(position, {0.0, 0.0, yaw_deg});
}

void ApplyError(const MapReader& r, const std::optional<optics::ParamError>& error) {
  if (error) throw r.Error(error->key, error->rule);
}

// `pillar: {offset: [x, y], radius: R, from_z: Z0, to_z: Z1, colour: C}` (pillar.h) of the
// msl robot `body`; the colour from `palette`, or the built-in colours when there is none (a
// scenario).
PillarParams ReadPillar(MapReader& m, const MslRobotParams& body, const Palette* palette) {
  PillarParams p;
  p.offset = detail::ReadPoint2(m, "offset");
  p.radius = m.Number("radius");
  p.from_z = m.Number("from_z");
  p.to_z = m.Number("to_z");
  if (m.Has("colour")) p.colour = detail::ReadColour(m, "colour", palette ? *palette : detail::BuiltinPalette());
  m.Finish();
  ApplyError(m, PillarParams::Validate(p, body.footprint_x, body.footprint_y));
  return p;
}

Body ReadRobot(MapReader& r, const Palette& palette) {
  const std::string name = detail::ReadName(r);
  const Eigen::Isometry3d world_T_body = ReadRobotPose(r);
  RobotBodyParams params = ReadRobotBodyParams(r, &palette);
  Body body;
  if (params.kind == RobotKind::kMsl) {
    params.msl.name = name;
    body = MakeMslRobot(params.msl);
  } else {
    params.guide.name = name;
    body = MakeGuideRobot(params.guide);
  }
  body.world_T_body = world_T_body;
  r.Finish();
  return body;
}

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

SceneCamera ReadCamera(MapReader& c, const fs::path& folder, const std::vector<Body>& bodies) {
  const std::string name = detail::ReadName(c);
  const std::string file = ResolveCameraFile(c, c.String("file"), folder.string());
  std::string parent;
  if (std::optional<std::string> mounted_on = c.OptionalString("mounted_on")) {
    std::vector<std::string> names;
    bool found = false;
    for (const Body& b : bodies) {
      names.push_back(b.name);
      found = found || b.name == *mounted_on;
    }
    if (!found) {
      throw c.Error("mounted_on", "unknown body '" + *mounted_on + "' (bodies: " + Join(names) + ")");
    }
    parent = *mounted_on;
  }
  MapReader pose = c.Map("pose");
  const Eigen::Isometry3d parent_T_sensor = detail::ReadPlacement(pose);
  pose.Finish();
  // `sensor:` overrides the camera file's sensor section key by key (the IR-filter variant of
  // a camera is the same file with `sensor: {ir_filter: true}`).
  const config::CameraFile read = config::ReadCameraFile(file);
  const optics::SensorModel sensor = ReadSensorOverrides(c, read.sensor);
  c.Finish();
  return SceneCamera{name, file, read.camera, sensor, parent, parent_T_sensor};
}

}  // namespace

RobotBodyParams ReadRobotBodyParams(config::MapReader& r,
                                    const std::map<std::string, Eigen::Vector3f>* palette) {
  RobotBodyParams body;
  const std::string kind = r.OptionalString("kind").value_or("msl");
  if (kind == "msl") {
    body.kind = RobotKind::kMsl;
    MslRobotParams& p = body.msl;
    const std::string team = r.String("team");
    const std::optional<Team> t = TeamFromName(team);
    if (!t) throw r.Error("team", "must be cyan or magenta, but it is '" + team + "'");
    p.team = *t;
    if (r.Has("footprint")) {
      const std::vector<double> f = r.NumberList("footprint", 2);
      p.footprint_x = f[0];
      p.footprint_y = f[1];
    }
    p.height = r.OptionalNumber("height").value_or(p.height);
    p.mast_height = r.OptionalNumber("mast_height").value_or(p.mast_height);
    p.mirror_radius = r.OptionalNumber("mirror_radius").value_or(p.mirror_radius);
    p.mirror_height = r.OptionalNumber("mirror_height").value_or(p.mirror_height);
    ApplyError(r, MslRobotParams::Validate(p));
    if (std::optional<MapReader> pillar = r.OptionalMap("pillar")) p.pillar = ReadPillar(*pillar, p, palette);
  } else if (kind == "guide") {
    body.kind = RobotKind::kGuide;
    if (r.Has("team")) throw r.Error("team", "a guide robot has no team (only kind: msl has)");
    if (r.Has("pillar")) throw r.Error("pillar", "a guide robot has no pillar (only kind: msl has)");
    GuideRobotParams& p = body.guide;
    p.radius = r.OptionalNumber("radius").value_or(p.radius);
    p.height = r.OptionalNumber("height").value_or(p.height);
    p.mast_height = r.OptionalNumber("mast_height").value_or(p.mast_height);
    if (palette && r.Has("colour")) p.colour = detail::ReadColour(r, "colour", *palette);
    ApplyError(r, GuideRobotParams::Validate(p));
  } else {
    throw r.Error("kind", "must be msl or guide, but it is '" + kind + "'");
  }
  return body;
}

optics::SensorModel ReadSensorOverrides(config::MapReader& c, const optics::SensorModel& file_sensor) {
  std::optional<MapReader> section = c.OptionalMap("sensor");
  if (!section) return file_sensor;
  optics::SensorModel sensor = file_sensor;
  config::ReadSensorKeys(*section, &sensor);
  if (const std::optional<optics::ParamError> error = optics::SensorModel::Validate(sensor)) {
    throw c.Error(error->key, error->rule);
  }
  return sensor;
}

std::string ResolveCameraFile(config::MapReader& c, const std::string& file,
                              const std::string& folder) {
  return ResolveDataFile(c, "file", file, folder, "camera file");
}

std::string ResolveDataFile(config::MapReader& c, const std::string& key, const std::string& file,
                            const std::string& folder, const std::string& what) {
  const fs::path given(file);
  std::vector<fs::path> tried;
  if (given.is_absolute()) {
    tried.push_back(given);
  } else {
    tried.push_back(fs::path(folder) / given);
    tried.push_back(fs::path(DataRoot()) / given);
  }
  for (const fs::path& p : tried) {
    if (IsFile(p)) return p.lexically_normal().string();
  }
  std::vector<std::string> looked;
  for (const fs::path& p : tried) looked.push_back(p.lexically_normal().string());
  throw c.Error(key, what + " '" + file + "' does not exist (looked for " + Join(looked) + ")");
}

void ReadProps(config::MapReader& reader, const std::string& key, World* world) {
  detail::ReadElements(reader, key, world->palette, &world->primitives, &world->landmarks);
}

Scene LoadSceneFile(const std::string& path) {
  MapReader root = MapReader::FromFile(path);
  const fs::path folder = fs::path(path).parent_path();
  root.OptionalString("description");

  const std::string world_name = root.String("world");
  const std::optional<std::string> world_file = FindWorldFile(world_name, folder.string());
  if (!world_file) {
    throw root.Error("world", "unknown world '" + world_name + "': not a world name (" +
                                  Join(WorldNames()) + ") nor an existing world file");
  }
  Scene scene;
  scene.world = LoadWorldFile(*world_file);
  const Palette palette = scene.world.palette;
  ReadProps(root, "props", &scene.world);
  scene.bodies = std::move(scene.world.bodies);
  scene.world.bodies.clear();

  if (std::optional<MapReader> section = root.OptionalMap("ball")) {
    Body* existing = nullptr;
    for (Body& b : scene.bodies) {
      if (b.name == "ball") existing = &b;
    }
    Body ball = detail::ReadBall(*section, palette, existing);
    if (existing) {
      *existing = ball;
    } else {
      scene.bodies.push_back(ball);
    }
  }

  std::set<std::string> object_names;
  for (const Primitive& p : scene.world.primitives) object_names.insert(p.name);
  if (root.Has("robots")) {
    for (MapReader& r : root.MapList("robots")) {
      Body robot = ReadRobot(r, palette);
      for (const Body& b : scene.bodies) {
        if (b.name == robot.name) {
          throw r.Error("name", "'" + robot.name + "' is used twice: every body needs its own name");
        }
      }
      if (object_names.count(robot.name)) {
        throw r.Error("name", "'" + robot.name + "' is already the name of a world object or prop");
      }
      scene.bodies.push_back(std::move(robot));
    }
  }

  if (root.Has("cameras")) {
    for (MapReader& c : root.MapList("cameras")) {
      SceneCamera camera = ReadCamera(c, folder, scene.bodies);
      for (const SceneCamera& other : scene.cameras) {
        if (other.name == camera.name) {
          throw c.Error("name", "camera '" + camera.name + "' is used twice: every camera needs its own name");
        }
      }
      scene.cameras.push_back(std::move(camera));
    }
  }
  root.Finish();
  return scene;
}

}  // namespace omnisim::scene
