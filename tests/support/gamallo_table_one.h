// Gamallo et al., Table I ("Position in metres of the beacons"), as printed (its last row,
// "R65", is B65): the paper's numbers, which the museum world and the localization tests are
// held to.
#pragma once

#include <string>
#include <vector>

namespace omnisim::testing {

struct TableOneBeacon {
  std::string label;
  double x, y, z;  // m, the paper's world frame
};

inline const std::vector<TableOneBeacon>& GamalloTableOne() {
  static const std::vector<TableOneBeacon> table = {
      {"E1", -3.45, -2.26, 11.39},  {"E2", 1.34, -2.15, 11.24},   {"E3", 5.9, -2.04, 11.29},
      {"E4", 10.56, -2.25, 11.43},  {"E5", 15.8, -2.50, 11.48},   {"E6", 21.1, -2.80, 11.60},
      {"A1", -6.45, -10.00, 11.39}, {"A2", 0.34, -9.15, 10.50},   {"A3", 5.9, -10.24, 10.50},
      {"A4", 10.56, -11.25, 10.50}, {"A5", 15.8, -10.50, 10.50},  {"A6", 21.1, -5.70, 10.50},
      {"B11", 14.98, 2.86, 3.25},   {"B12", 14.98, 2.00, 3.25},   {"B13", 14.99, 1.69, 3.29},
      {"B21", 17.71, 3.51, 3.24},   {"B22", 17.5, 2.28, 3.24},    {"B31", 20.16, 3.21, 3.16},
      {"B41", 22.13, 3.08, 3.16},   {"B42", 22.13, 2.08, 3.16},   {"B43", 22.13, 0.3, 3.16},
      {"B51", 24.34, 2.47, 3.14},   {"B52", 24.34, 2.07, 3.14},   {"B53", 24.54, 1.77, 3.14},
      {"B54", 24.34, -0.97, 3.24},  {"B61", 27.50, 1.97, 3.24},   {"B62", 27.50, 1.67, 3.24},
      {"B63", 27.50, 1.37, 3.24},   {"B64", 27.50, 0.17, 3.24},   {"B65", 27.50, -1.27, 3.24},
  };
  return table;
}

}  // namespace omnisim::testing
