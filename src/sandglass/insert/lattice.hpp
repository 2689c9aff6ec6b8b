#pragma once
// Lattice fill blocks (`fill:` in a case): particles on a simple cubic lattice in a box, each
// site jittered, the sizes drawn by number from mass fractions. The case reader (io/) checks the
// keys and sizes the lattice with lattice_sites; place_lattice puts the particles in.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/state/state.hpp"

namespace sg::insert {

// Lattice sites along one axis of a box span wide: the first site r_max + jitter from the face,
// then one every `spacing`, the last r_max + jitter inside the far face. As a double, so that a
// huge box cannot overflow; zero or less when not one particle fits. The one capacity rule of
// the fill blocks, the scenarios' lattices (scenario/) and the case reader's checks.
inline double lattice_sites(double span, double r_max, double jitter, double spacing) {
  return std::floor((span - 2.0 * r_max - 2.0 * jitter) / spacing) + 1.0;
}

struct LatticeFill {
  int material = 0;
  double density = 0.0;                // kg/m^3
  std::vector<double> radii, weights;  // sizes (m) and their mass fractions (sum 1)
  Vec3 lo;                             // box corner (m)
  double spacing = 0.0, jitter = 0.0;  // m
  int64_t nx = 0, ny = 0, nz = 0;      // sites per axis (lattice_sites, checked)
  int64_t count = 0;                   // particles to place (at most nx ny nz)
  uint64_t seed = 1;
  Vec3 velocity;  // m/s, every particle's
};

// Append the block's count particles to p, layer by layer (x fastest).
void place_lattice(const LatticeFill& f, Particles& p);

}  // namespace sg::insert
