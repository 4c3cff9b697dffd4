// The angle constants, defined once (C++17 has no std::numbers).
#pragma once

namespace omnisim::core {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kHalfPi = 0.5 * kPi;
constexpr double kDegToRad = kPi / 180.0;  // multiply degrees by this to get radians
constexpr double kRadToDeg = 180.0 / kPi;  // multiply radians by this to get degrees

}  // namespace omnisim::core
