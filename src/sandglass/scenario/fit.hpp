#pragma once
// Fits shared by the scenarios' analyses: least-squares lines, and the angle of repose of a heap
// seen from the side (the reference's Fig. 4b: a straight line through the heap surface on each
// flank).
//
// Heap surface (fit_heap). Particles are seen from the side: each is a point (x, z_top) with x
// its coordinate along the viewing plane's horizontal axis and z_top = z + radius its top. The
// x range is cut into bins of bin_width; a bin's surface point is the highest top in it (the
// particle an observer looking from the side sees against the sky). Left out of the fits:
//   - empty bins;
//   - bins whose surface point lies within wall_margin of the container's outline (the polyline
//     `outline` in the (x, z) plane; empty: no walls), where the wall holds the heap up;
//   - bins within apex_margin of the apex (the bin with the highest surface point among those
//     not left out for a wall), where the heap is rounded; the apex bin itself.
// Left flank: bins left of the apex; right flank: right of it. Each flank's line
// z = a + b x is fitted by least squares through its bins' surface points (at the bin centres);
// angle_left = atan(b_left), angle_right = atan(-b_right) (degrees, positive for a heap), and
// angle = their mean (or the one flank that has >= min_bins bins; NaN if none).
#include <cmath>
#include <limits>
#include <vector>

#include "sandglass/geometry/primitives.hpp"

namespace sg::scenario {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct LineFit {
  double slope = kNaN;
  double intercept = kNaN;
  double r2 = kNaN;  // coefficient of determination, 1 - SS_res / SS_tot (1 for a flat exact line)
  size_t n = 0;
};

// Least-squares line y = intercept + slope x (NaN members with fewer than 2 points or all x
// equal).
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct HeapProfileDef {
  double x_min = 0.0, x_max = 0.0;  // range binned (m)
  double bin_width = 0.0;           // m
  double wall_margin = 0.0;         // m, distance to the outline below which a bin is left out
  double apex_margin = 0.0;         // m, |x - x_apex| below which a bin is left out
  std::vector<geometry::Point2> outline;  // closed polyline (u = x, z), empty: no walls
  size_t min_bins = 3;                    // per flank, for its fit
};

enum class BinUse : int { empty = 0, wall = 1, apex = 2, left = 3, right = 4 };

struct HeapBin {
  double x = 0.0;     // bin centre (m)
  double top = kNaN;  // highest particle top in the bin (m), NaN if empty
  BinUse use = BinUse::empty;
};

struct HeapFit {
  std::vector<HeapBin> bins;
  double x_apex = kNaN, z_apex = kNaN;
  LineFit left, right;
  double angle_left_deg = kNaN, angle_right_deg = kNaN, angle_deg = kNaN;
};

// Heap surface of the points (x[i], top[i]) and its two flank lines.
HeapFit fit_heap(const std::vector<double>& x, const std::vector<double>& top,
                 const HeapProfileDef& def);

// Distance from (x, z) to the closed polyline (infinity if it is empty).
double distance_to_outline(const std::vector<geometry::Point2>& outline, double x, double z);

}  // namespace sg::scenario
