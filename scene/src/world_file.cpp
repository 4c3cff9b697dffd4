#include "omnisim/scene/world_file.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "elements.h"
#include "omnisim/config/yaml_reader.h"
#include "omnisim/scene/robot.h"
#include "world_reader.h"

#ifndef OMNISIM_DEFAULT_DATA_DIR
#error "OMNISIM_DEFAULT_DATA_DIR must be defined (scene/CMakeLists.txt)"
#endif

namespace omnisim::scene {
namespace {

namespace fs = std::filesystem;
using config::MapReader;

bool IsBareName(const std::string& s) {
  return s.find('/') == std::string::npos &&
         !(s.size() >= 5 && s.compare(s.size() - 5, 5, ".yaml") == 0);
}

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// A glazing object named under `key` of `reader`: a box of the world whose rotation is the
// identity and which is thin (at most 0.1 m) along one world axis; the error names the key.
void CheckGlazing(const std::vector<Primitive>& primitives, const std::string& name, const MapReader& reader,
                  const std::string& key) {
  bool found = false;
  for (const Primitive& p : primitives) {
    if (p.name != name) continue;
    found = true;
    const bool upright = p.shape == Shape::kBox && (p.world_T_body.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-9;
    if (!upright || p.size.minCoeff() > 0.1) {
      throw reader.Error(key, "'" + name + "' must be glazing: boxes without rpy_deg, each at most 0.1 m thick along one world axis");
    }
  }
  if (!found) throw reader.Error(key, "names '" + name + "', which is no object of this world");
}

// `daylight: {windows: [NAME, ...], emission: E}` of `illumination:`, checked against the
// world's objects (read after them).
void ReadDaylight(MapReader& d, const std::vector<Primitive>& primitives, Illumination* light) {
  light->daylight_windows = d.StringList("windows");
  if (light->daylight_windows.empty()) throw d.Error("windows", "must name at least one glazing object");
  for (const std::string& name : light->daylight_windows) CheckGlazing(primitives, name, d, "windows");
  const double emission = d.Number("emission");
  if (!(emission > 0.0 && emission <= 1000.0)) {
    throw d.Error("emission", "must lie in (0, 1000] (the daylight's radiance relative to a white lit surface)");
  }
  light->daylight_emission = static_cast<float>(emission);
  d.Finish();
}

// `reflections: [{object: NAME, refractive_index: N, faces: F}, ...]`: the reflectance at normal
// incidence of a pane of F faces (1 or 2): r = ((N - 1) / (N + 1))^2 per face, and for two
// faces with the light bouncing between them (incoherently) 2 r / (1 + r).
std::vector<GlassReflection> ReadReflections(MapReader& root, const std::vector<Primitive>& primitives) {
  std::vector<GlassReflection> out;
  for (MapReader& r : root.MapList("reflections")) {
    GlassReflection g;
    g.object = r.String("object");
    CheckGlazing(primitives, g.object, r, "object");
    const double n = r.Number("refractive_index");
    if (!(n > 1.0 && n <= 3.0)) throw r.Error("refractive_index", "must lie in (1, 3] (glass: about 1.52)");
    const int faces = r.Has("faces") ? r.Integer("faces") : 2;
    if (faces != 1 && faces != 2) throw r.Error("faces", "must be 1 or 2 (a pane has two)");
    const double face = ((n - 1.0) / (n + 1.0)) * ((n - 1.0) / (n + 1.0));
    g.reflectance = faces == 1 ? face : 2.0 * face / (1.0 + face);
    for (const GlassReflection& other : out) {
      if (other.object == g.object) throw r.Error("object", "'" + g.object + "' is listed twice");
    }
    out.push_back(g);
    r.Finish();
  }
  return out;
}

Illumination ReadIllumination(MapReader& section, std::optional<MapReader>* daylight) {
  Illumination light;
  *daylight = section.OptionalMap("daylight");
  if (std::optional<double> ambient = section.OptionalNumber("ambient")) {
    if (*ambient < 0.0) throw section.Error("ambient", "must be >= 0");
    light.ambient = static_cast<float>(*ambient);
  }
  if (section.Has("directional")) {
    light.directional.clear();
    for (MapReader& d : section.MapList("directional")) {
      const std::vector<double> v = d.NumberList("direction", 3);
      const Eigen::Vector3f direction(static_cast<float>(v[0]), static_cast<float>(v[1]),
                                      static_cast<float>(v[2]));
      if (!(direction.norm() > 0.0f)) throw d.Error("direction", "must not be zero");
      const double intensity = d.Number("intensity");
      if (intensity < 0.0) throw d.Error("intensity", "must be >= 0");
      scene::Illumination::Directional directional{direction.normalized(), static_cast<float>(intensity)};
      if (std::optional<double> radius = d.OptionalNumber("angular_radius_deg")) {
        if (!(*radius >= 0.0 && *radius <= 45.0)) throw d.Error("angular_radius_deg", "must lie in [0, 45] degrees");
        directional.angular_radius_deg = static_cast<float>(*radius);
      }
      light.directional.push_back(directional);
      d.Finish();
    }
  }
  section.Finish();
  return light;
}

}  // namespace

namespace detail {

// `ball: {position: [x, y] | [x, y, z], radius, colour, specular}`: z defaults to the radius.
Body ReadBall(MapReader& b, const Palette& palette, const Body* fallback) {
  const double radius = b.Has("radius") ? Positive(b, "radius")
                                        : (fallback ? fallback->parts.front().size.x() : kMslBallRadius);
  Body ball = MakeBall("ball", radius);
  if (fallback) {
    ball.parts.front().material = fallback->parts.front().material;
  }
  if (b.Has("colour")) ball.parts.front().material.colour = ReadColour(b, "colour", palette);
  if (std::optional<double> specular = b.OptionalNumber("specular")) {
    if (*specular < 0.0 || *specular > 1.0) throw b.Error("specular", "must lie in [0, 1]");
    ball.parts.front().material.specular = static_cast<float>(*specular);
  }
  if (b.Has("position") || !fallback) {
    ball.world_T_body.translation() = ReadPoint(b, "position", &radius);
  } else {
    ball.world_T_body = fallback->world_T_body;
  }
  b.Finish();
  return ball;
}

World ReadWorld(MapReader& root) {
  World world;
  world.name = root.String("name");
  if (world.name.empty()) throw root.Error("name", "must not be empty");
  root.OptionalString("description");
  Palette palette = BuiltinPalette();
  if (std::optional<MapReader> section = root.OptionalMap("palette")) ReadPalette(*section, &palette);
  std::optional<MapReader> daylight;
  if (std::optional<MapReader> section = root.OptionalMap("illumination")) {
    world.illumination = ReadIllumination(*section, &daylight);
  }
  ReadElements(root, "objects", palette, &world.primitives, &world.landmarks);
  if (daylight) ReadDaylight(*daylight, world.primitives, &world.illumination);
  if (root.Has("reflections")) world.reflections = ReadReflections(root, world.primitives);
  if (std::optional<MapReader> ball = root.OptionalMap("ball")) {
    world.bodies.push_back(ReadBall(*ball, palette, nullptr));
  }
  world.palette = palette;
  root.Finish();
  return world;
}

}  // namespace detail

std::string DataRoot() {
  const char* env = std::getenv("OMNISIM_DATA_DIR");
  if (env && *env) return env;
  return OMNISIM_DEFAULT_DATA_DIR;
}

std::string WorldsFolder() { return (fs::path(DataRoot()) / "worlds").string(); }

std::vector<std::string> WorldNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(WorldsFolder(), ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::optional<std::string> FindWorldFile(const std::string& name_or_path,
                                         const std::string& base_folder) {
  if (name_or_path.empty()) return std::nullopt;
  if (IsBareName(name_or_path)) {
    const fs::path p = fs::path(WorldsFolder()) / (name_or_path + ".yaml");
    if (IsFile(p)) return p.string();
    return std::nullopt;
  }
  const fs::path given(name_or_path);
  if (given.is_absolute()) {
    if (IsFile(given)) return given.string();
    return std::nullopt;
  }
  for (const fs::path& base : {fs::path(base_folder), fs::path(DataRoot())}) {
    const fs::path p = base / given;
    if (IsFile(p)) return p.lexically_normal().string();
  }
  return std::nullopt;
}

World LoadWorldFile(const std::string& path) {
  MapReader reader = MapReader::FromFile(path);
  return detail::ReadWorld(reader);
}

World LoadWorld(const std::string& name_or_path) {
  const std::optional<std::string> path = FindWorldFile(name_or_path, "");
  if (!path) {
    std::string known;
    for (const auto& n : WorldNames()) known += (known.empty() ? "" : ", ") + n;
    throw config::InputError(name_or_path, 0, "",
                             "unknown world: no such world file (worlds in " + WorldsFolder() +
                                 ": " + known + ")");
  }
  return LoadWorldFile(*path);
}

}  // namespace omnisim::scene
