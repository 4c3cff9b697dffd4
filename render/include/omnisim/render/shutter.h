// The shutter's schedule: which rows of a frame are exposed when (docs/rendering.md, "The
// shutter").
//
// A frame stamped t is the light its rows gathered before their read-out (optics::Shutter).
// Rows read out together form a group: the whole image (global), one interlaced field, one
// band of a rolling shutter. A group's exposure [end - exposure_s, end] is cut into K equal
// time slices (K = the render option motion_samples; one slice without an exposure time), and
// the renderer rasterises the scene once per slice, at the slice's midpoint, with the bodies
// where they were then. Each pixel's s x s rays are dealt out to the slices: with K <= s^2 ray
// i (i = sj s + si) looks into slice i mod K only, so the K rasterisations share one mapping
// pass and every ray is still traced once (distributed ray tracing's time sampling); with more
// slices than rays every ray averages all K slices. Either way a pixel is the mean of its rays
// over the exposure.
#pragma once

#include <vector>

#include "omnisim/optics/sensor.h"

namespace omnisim::render {

// One group of rows read out together.
struct ShutterRows {
  double end_age_s = 0.0;       // how long before the stamp its exposure ends (its ids' time)
  int row_begin = 0, row_end = 0;  // the image rows [row_begin, row_end) ...
  int field = -1;               // ... all of them (-1), or only the even (0) or odd (1) ones
  std::vector<double> ages_s;   // its time slices' midpoints, before the stamp, oldest first
};

// The groups of a sensor for an image `height` rows high, with `motion_samples` time slices
// per exposure (>= 1; one when exposure_s is 0) and `rolling_bands` bands of rows for a rolling
// shutter (the rows of a band share one read-out time, their middle row's: at most
// readout_s / (2 rolling_bands) off any row's own). Disjoint; together every row of the image.
std::vector<ShutterRows> MakeShutterSchedule(const optics::SensorModel& sensor, int height,
                                             int motion_samples, int rolling_bands);

}  // namespace omnisim::render
