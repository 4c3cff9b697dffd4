// The world as data: what the renderer draws and (later) what the physics collides with.
//
// A world file (worlds/NAME.yaml, docs/scenes.md) is a list of primitives. Each primitive has
// an object name, the unit of ground truth: every pixel of a rendered id image says which
// name it sees ("goal_blue", "post_3", "ball", "robot_2", "light_E1"). Several primitives may
// share a name (the three colour bands of one corner post are one object).
//
// Frame: the world frame, metres, z up; for the RoboCup field the origin is the field centre
// and +x points towards the yellow goal.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omnisim/scene/goal_geometry.h"

namespace omnisim::scene {

enum class Shape {
  kBox,       // size = full extents (x, y, z), centred on the body origin
  kCylinder,  // size = (radius, radius, height), axis along body z, centred
  kSphere,    // size = (radius, radius, radius)
  kDisc,      // size = (radius, radius, 0): a flat disc in the body xy plane, facing +z
  kAnnulus,   // size = (outer radius, inner radius, 0): a flat ring in the body xy plane
};

struct Material {
  Eigen::Vector3f colour{0.5f, 0.5f, 0.5f};  // diffuse reflectance, linear RGB in [0, 1]
  float emission = 0.0f;       // emitted radiance relative to a white lit surface (lights > 1)
  float variation = 0.0f;      // relative shade variation across the surface (carpet), [0, 1]
  float specular = 0.0f;       // strength of a soft highlight (ball, painted posts), [0, 1]
};

struct Primitive {
  std::string name;                 // object name; the id legend lists one id per name
  Shape shape = Shape::kBox;
  Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // metres, meaning per Shape
  Material material;
  bool collides = true;             // a physics collider (painted lines and lights are not)
  // False for the parts a camera mounted on this primitive's own body must not draw: its
  // mirror and the mast top around the viewpoint (other robots' cameras do see them).
  bool self_view = true;
  // Paint on the surface below (a `line` or `ring`): the renderer filters it over each texel's
  // footprint against that surface, so that a stripe thinner than a texel stays continuous.
  bool paint = false;
};

// Scene illumination: a sky-like ambient term and directional lights (sun, hall lamps).
struct Illumination {
  float ambient = 0.35f;                          // relative ambient radiance
  struct Directional {
    Eigen::Vector3f direction_world{0.3f, 0.2f, -1.0f};  // direction the light travels
    float intensity = 0.65f;
    // Half the angle the source subtends (degrees): the shadows' penumbra (render's `shadows`)
    // grows by tan of it per metre from the occluder to the floor. The sun's by default.
    float angular_radius_deg = 0.27f;
  };
  std::vector<Directional> directional{Directional{}};
  // `daylight:` the sky seen through the windows (docs/scenes.md, "Daylight and reflections"):
  // the glazing objects (axis-aligned boxes) and the radiance of the daylight through them,
  // relative to a white lit surface as a lamp's emission is. Drawn only when a run asks for it
  // (WorldEffects::daylight, world_effects.h); empty: the world has no daylight.
  std::vector<std::string> daylight_windows;
  float daylight_emission = 0.0f;
};

// `reflections:` glazing whose glass mirrors the world's emitters (docs/scenes.md): per object,
// its reflectance at normal incidence (Fresnel, from the glass's refractive index and the number
// of its faces). Drawn only when a run asks for it (WorldEffects::reflections).
struct GlassReflection {
  std::string object;     // a box of the world, thin along one world axis
  double reflectance = 0.0;
};

// A rigid group of primitives that moves (a robot, the ball, a walking person): its parts are
// given in the body frame and world_T_body is updated every frame, by the physics or a script.
struct Body {
  std::string name;                        // "robot_1", "ball", "person_3"
  std::vector<Primitive> parts;            // poses are body_T_part (in Primitive::world_T_body)
  Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
};

// The landmarks of a world as the file states them, beside the primitives they expand to: what a
// robot's software may know a priori (the field map of Sun et al., the beacon map of Gamallo et
// al.) is built from these, so that a world file is read once and by one parser.
// Where a landmark's element stands in its file, so that a rule a map's builder finds later
// (say, a goal that no colour can be told from) still names the file's line and key.
struct ElementSource {
  int line = 0;      // 1-based line of the element's `name`; 0 when not read from a file
  std::string path;  // key path of the element's mapping: "objects[3].goal"
};

struct GoalLandmark {
  ElementSource source;
  std::string name;                                   // object name: "goal_yellow", "goal_blue"
  Eigen::Vector2d mouth_centre = Eigen::Vector2d::Zero();  // m, middle of the mouth on the goal line
  double yaw = 0.0;          // rad, the direction from the field into the goal
  GoalGeometry geometry;     // the opening, depth and thicknesses (goal_geometry.h)
};

struct CornerPostLandmark {
  ElementSource source;
  std::string name;                                   // object name: "post_1"
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, the axis
  double radius = 0.0;                                 // m
  double height = 0.0;                                 // m, all bands together
  double z = 0.0;                                      // m, the bottom
  std::vector<std::string> bands;                      // palette names, bottom to top
};

struct LightLandmark {
  ElementSource source;
  std::string name;   // object name of the emitting disc: "light_E1"
  std::string label;  // the light's own label: a light_table's key ("E1"), else the name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, centre of the emitting disc
  double radius = 0.0;                                 // m
};

struct Landmarks {
  std::vector<GoalLandmark> goals;               // in file order
  std::vector<CornerPostLandmark> corner_posts;  // in file order
  std::vector<LightLandmark> lights;             // in file order (a table's in its key order)
};

struct World {
  std::string name;                    // "robocup_msl_2004", "museum_domus", ...
  std::vector<Primitive> primitives;
  // The goals, corner posts and lights among the primitives, as their elements give them.
  Landmarks landmarks;
  Illumination illumination;
  std::vector<GlassReflection> reflections;
  // Movable bodies the world brings, at their rest pose (the MSL ball on the centre spot).
  // LoadSceneFile moves them into Scene::bodies, so a loaded scene's world has none.
  std::vector<Body> bodies;
  // The named colours of the world file (with the built-in ones), for the props a scene adds.
  std::map<std::string, Eigen::Vector3f> palette;
};

}  // namespace omnisim::scene
