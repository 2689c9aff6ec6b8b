#pragma once
// The volume and mass of a sphere, defined once. The order of operations is part of the engine's
// numbers (a particle's mass sets the bits of every trajectory that follows): keep it.
#include "sandglass/core/constants.hpp"

namespace sg {

inline double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

// density 4/3 pi r^3, evaluated left to right (the particle store's order)
inline double sphere_mass(double density, double r) {
  return density * 4.0 / 3.0 * kPi * r * r * r;
}

}  // namespace sg
