#pragma once
// Physical constants of the engine, defined once.

#include <numbers>

namespace sg {

// pi, for the engine's geometry (the scenarios' volumes and angles).
inline constexpr double kPi = std::numbers::pi;

// Standard gravity g0 (m/s^2): the unit G of every gravity level (scenario g_level, the unit "G",
// linear_gravity's G = g / g0, the centrifuge's level) and gravity: earth of an adhesion law.
inline constexpr double kG0 = 9.80665;

}  // namespace sg
