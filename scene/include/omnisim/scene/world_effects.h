// Daylight through a world's windows and the mirror images of its emitters in their glass
// (docs/scenes.md, "Daylight and reflections"): switched on per run (a scenario's `render:
// {daylight: true, reflections: true}`, `omnisim render --daylight --reflections`), off by
// default so that a run that does not ask draws the world as it was.
#pragma once

#include "omnisim/scene/world.h"

namespace omnisim::scene {

struct WorldEffects {
  bool daylight = false;     // the glazing of illumination.daylight emits the daylight
  bool reflections = false;  // the glass of `reflections:` mirrors the emitters
};

// The world as drawn with `effects` (a world without the keys an effect needs is returned
// unchanged by it; the scenario and CLI readers reject asking for one that is missing).
//  - daylight: each window's boxes get material.emission = illumination.daylight_emission.
//  - reflections, per glazing object G (a box thin along world axis a, its inner face the one
//    towards the side of most of the world's emitters): the glass is a planar mirror there, so
//    every emitter on the inner side gets a mirror image across that face (object name
//    `reflection`, emission reflectance x its own, in G's colour), and the view through G is
//    opened: G itself moves out behind the farthest image (a backdrop with G's material, and
//    the daylight's emission when daylight is on, large enough to fill the opening from
//    anywhere inside), and every other axis-aligned box behind G's rectangle (the wall it is
//    set in) is cut around it. The walls then hide each image wherever the glass is not.
World ApplyWorldEffects(const World& world, const WorldEffects& effects);

// The mirror image of the primitive p in the plane through `point` with unit `normal`: its
// centre reflected and its frame turned so that its shape is the mirror image (exact for the
// renderer's shapes, all symmetric under the flip of their body x axis).
Primitive MirrorPrimitive(const Primitive& p, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

}  // namespace omnisim::scene
