#include "omnisim/render/shutter.h"

#include <algorithm>

namespace omnisim::render {

namespace {

std::vector<ShutterRows> RowGroups(const optics::SensorModel& sensor, int height, int bands) {
  switch (sensor.shutter) {
    case optics::Shutter::kGlobal: return {ShutterRows{0.0, 0, height, -1, {}}};
    case optics::Shutter::kInterlaced:
      return {ShutterRows{sensor.readout_s, 0, height, 0, {}}, ShutterRows{0.0, 0, height, 1, {}}};
    case optics::Shutter::kRolling: break;
  }
  std::vector<ShutterRows> groups;
  bands = std::clamp(bands, 1, std::max(1, height));
  for (int b = 0; b < bands; ++b) {
    ShutterRows g;
    g.row_begin = static_cast<int>(static_cast<long long>(height) * b / bands);
    g.row_end = static_cast<int>(static_cast<long long>(height) * (b + 1) / bands);
    const double middle = 0.5 * (g.row_begin + g.row_end - 1);
    g.end_age_s = height > 1 ? sensor.readout_s * (1.0 - middle / (height - 1)) : 0.0;
    groups.push_back(g);
  }
  return groups;
}

}  // namespace

std::vector<ShutterRows> MakeShutterSchedule(const optics::SensorModel& sensor, int height,
                                             int motion_samples, int rolling_bands) {
  std::vector<ShutterRows> groups = RowGroups(sensor, height, rolling_bands);
  const int slices = sensor.exposure_s > 0.0 ? std::max(1, motion_samples) : 1;
  for (ShutterRows& g : groups) {
    for (int k = 0; k < slices; ++k) {
      g.ages_s.push_back(g.end_age_s + sensor.exposure_s * (1.0 - (k + 0.5) / slices));
    }
  }
  return groups;
}

}  // namespace omnisim::render
