#pragma once
// The angle of repose of a heap seen from the side (the reference paper's Fig. 4b): the surface
// is the highest particle top (centre + radius along `up`) in each bin along a horizontal `axis`
// (the depth direction is collapsed, as a camera sees it); each flank is a least-squares line
// through the surface bins between the heap's extent (less a margin near the walls or the base's
// edges) and the apex (less a margin), optionally only where the surface stands above a height
// (the toe of a free heap, which rounds off into the base, is left out that way).
// Used by the hourglass and the repose scenarios alike. Lengths in m, angles in degrees.
#include <cstddef>
#include <limits>
#include <vector>

#include "sandglass/core/vec3.hpp"

// (In its own namespace: scenario/fit.hpp of the hourglass work has a LineFit of its own; the two
// are to be unified.)
namespace sg::scenario::heap_angle {

// Surface heights per bin: bin k covers [lo + k w, lo + (k + 1) w), w = (hi - lo) / bins.
struct SurfaceProfile {
  std::vector<double> x;  // bin centres along the axis (m)
  std::vector<double> h;  // highest top along up (m); NaN where the bin holds no particle
};

// Particles whose centre projects outside [lo, hi) are ignored. `axis` and `up` need not be unit.
SurfaceProfile surface_profile(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                               Vec3 axis, Vec3 up, double lo, double hi, int bins);

struct LineFit {
  bool ok = false;  // at least two points at distinct x
  size_t n = 0;
  double slope = 0.0, intercept = 0.0;
  double r2 = 0.0;  // coefficient of determination (1 for collinear points)
};
// Ordinary least squares y = intercept + slope x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct FlankOptions {
  double lo = 0.0, hi = 0.0;  // the heap's extent along the axis (walls, or the base's edges)
  double wall_margin = 0.0;   // surface bins within this of lo or hi are left out (m)
  double apex_margin = 0.0;   // ... and within this of the apex (m)
  double min_height = -std::numeric_limits<double>::infinity();  // ... and those below this (m)
  // apex position along the axis; NaN: the centre of the highest bin (first of equals)
  double apex = std::numeric_limits<double>::quiet_NaN();
};

struct HeapAngle {
  double apex_x = 0.0, apex_h = 0.0;       // apex position and the highest surface height (m)
  LineFit left, right;                     // surface rising towards the apex / falling after it
  double left_deg = 0.0, right_deg = 0.0;  // atan of each flank's slope, positive for a heap
  double mean_deg = 0.0;  // mean of the fitted flanks (one flank alone if only one fits)
  bool ok = false;        // at least one flank fitted
  std::vector<char> used_left, used_right;  // per profile bin: was it in that flank's fit
};

HeapAngle fit_heap_angle(const SurfaceProfile& profile, const FlankOptions& options);

}  // namespace sg::scenario::heap_angle
