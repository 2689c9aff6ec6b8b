#pragma once
// Periodic boundaries (case key domain.periodic): along a periodic axis the domain [min, max) is
// one period L = max - min; a particle leaving through one face re-enters through the opposite
// one (wrap), and a pair interacts through its nearest image (minimum-image branch vector).
// Walls are not periodic. The neighbour search wraps its cells along these axes
// (neighbor/neighbor_list.cpp), which needs a period of at least kMinPeriodCells cells.
#include <cmath>

#include "sandglass/core/hd.hpp"
#include "sandglass/core/vec3.hpp"

namespace sg {

// The fewest neighbour cells a period may hold: with three, the 27-cell stencil of a particle
// visits each cell once, and no pair is within reach through two images.
inline constexpr int kMinPeriodCells = 3;

struct PeriodicBox {
  bool any = false;
  bool axis[3] = {false, false, false};  // x, y, z
  Vec3 lo, hi;                           // domain.min, domain.max (m)
  Vec3 L;                                // period per axis (m); 0 on a non-periodic axis
  Vec3 inv_L;                            // 1 / L; 0 on a non-periodic axis
};

// Round to the nearest integer (ties to even) for |x| < 2^51, without a libm call: adding and
// removing 1.5 * 2^52 leaves the integer part in the mantissa. Exact 0 for x = 0.
SG_HD inline double round_nearest(double x) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
  // (IEEE arithmetic as written: the build never enables -ffast-math, which could fold it)
  return (x + kMagic) - kMagic;
}

// Nearest image of a branch vector d = x_i - x_j: d - L round(d / L) per axis; a non-periodic
// axis has L = inv_L = 0 and keeps d exactly.
SG_HD inline Vec3 min_image(const PeriodicBox& b, Vec3 d) {
  d.x -= b.L.x * round_nearest(d.x * b.inv_L.x);
  d.y -= b.L.y * round_nearest(d.y * b.inv_L.y);
  d.z -= b.L.z * round_nearest(d.z * b.inv_L.z);
  return d;
}

// Shift x into [lo, hi) along the periodic axes (a position already inside is unchanged,
// bit for bit). Returns the shift added (m).
SG_HD inline Vec3 wrap_shift(const PeriodicBox& b, Vec3 x) {
  const auto one = [](double v, double lo, double hi, double L, double inv_L) {
    if (inv_L == 0.0 || (v >= lo && v < hi)) return 0.0;
    double s = -L * std::floor((v - lo) * inv_L);
    // rounding can land exactly on the upper face: take the lower one
    if (v + s >= hi) s -= L;
    if (v + s < lo) s += L;
    return s;
  };
  return {one(x.x, b.lo.x, b.hi.x, b.L.x, b.inv_L.x), one(x.y, b.lo.y, b.hi.y, b.L.y, b.inv_L.y),
          one(x.z, b.lo.z, b.hi.z, b.L.z, b.inv_L.z)};
}

}  // namespace sg
