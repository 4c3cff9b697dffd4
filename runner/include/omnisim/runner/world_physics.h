// From the world and robot descriptions the renderer draws to what the physics collides with,
// so that what a camera sees and what the ball bounces off are the same objects.
#pragma once

#include <map>
#include <string>

#include "omnisim/runner/scenario.h"
#include "omnisim/scene/world.h"
#include "omnisim/sim/robot.h"
#include "omnisim/sim/world.h"

namespace omnisim::runner {

// The colliders of a world: every primitive with collides = true. A primitive whose top is at
// most kGroundTop above z = 0 (the carpet, the hall floor) is ground (the ball bounces and rolls
// on it; robots drive over it); everything else is an obstacle. Materials by object name:
// `overrides` first, then ground = sim::CarpetMaterial(), names starting "goal" and everything
// else = sim::PostMaterial(). Boxes, cylinders and spheres map one to one; a disc or annulus
// that collides becomes a 2 mm cylinder of its outer radius. Names are "NAME#i" (i counts the
// primitives of a world, so that they are unique).
inline constexpr double kGroundTop = 0.005;  // m
sim::WorldDescription PhysicsWorld(const scene::World& world,
                                   const std::map<std::string, sim::Material>& overrides = {});

// Highest point of a primitive above its centre's height (m), its rotation included.
double HalfHeight(const scene::Primitive& p);

// The radius of a body's circumscribed circle (m): a guide's radius, half an msl footprint's
// diagonal.
double CircumscribedRadius(const sim::RobotSpec& spec);

// The rendered body of a robot (scene/robot.h templates).
scene::Body RobotBodyOf(const std::string& name, const RobotBody& body);

// A physics spec matching the rendered body: MslRobotSpec with the body's rectangular
// footprint and height (the kicker just in front of it), or MuseumRobotSpec with the guide's
// round base; `start` is the initial pose.
sim::RobotSpec RobotSpecOf(const std::string& name, const RobotBody& body, const sim::Pose2& start,
                           double ball_radius);

}  // namespace omnisim::runner
