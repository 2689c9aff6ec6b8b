#pragma once
// Particles from a LAMMPS data file (atom_style sphere or granular: the "Atoms" section lines
// are `id type diameter density x y z [...]`, SI units), as the peer codes read their packings.
#include <string>
#include <vector>

#include "sandglass/core/vec3.hpp"

namespace sg {

struct DataParticle {
  long long id = 0;
  double radius = 0.0;   // m
  double density = 0.0;  // kg/m^3
  Vec3 x;                // m
};

// Reads the Atoms section of `path`, in file order. Throws InputError naming the file and line
// (key `key`) on a missing file, a missing Atoms section, a short or non-numeric line, a
// non-positive diameter or density, or a count that differs from the header's "N atoms".
std::vector<DataParticle> read_lammps_data(const std::string& path, const std::string& key);

}  // namespace sg
