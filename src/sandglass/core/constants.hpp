#pragma once
// Physical constants of the engine, defined once.

namespace sg {

// Standard gravity g0 (m/s^2): the unit G of every gravity level (scenario g_level, the unit "G",
// linear_gravity's G = g / g0, the centrifuge's level) and gravity: earth of an adhesion law.
inline constexpr double kG0 = 9.80665;

}  // namespace sg
