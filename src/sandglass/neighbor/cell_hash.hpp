#pragma once
// Integer cell coordinates and their hash into a power-of-two bucket table, shared by the
// particle grid (neighbor_list.cpp) and the triangle grid (mesh_grid.cpp).
#include <cmath>
#include <cstdint>

namespace sg {

// floor(x / h) clamped to +-2^40 (far beyond any domain; NaN goes to the lower bound).
inline int64_t cell_coord(double x, double inv_h) {
  constexpr double kLimit = static_cast<double>(int64_t{1} << 40);
  const double c = std::floor(x * inv_h);
  if (!(c > -kLimit)) return -(int64_t{1} << 40);
  if (c > kLimit) return int64_t{1} << 40;
  return static_cast<int64_t>(c);
}

inline uint64_t cell_hash(int64_t ix, int64_t iy, int64_t iz, uint64_t mask) {
  uint64_t h = static_cast<uint64_t>(ix) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= static_cast<uint64_t>(iz) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  return (h ^ (h >> 29)) & mask;
}

}  // namespace sg
