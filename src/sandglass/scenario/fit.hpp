#pragma once
// Fits shared by the scenarios' analyses: least-squares lines, and the angle of repose of a heap
// seen from the side (the reference's Fig. 4b: a straight line through the heap surface on each
// flank).
//
// The one angle-of-repose fit (fit_heap), used by the hourglass and the repose analyses.
//
// Surface-particle selection. Particles are seen from the side: each is a point (x, z_top) with
// x its coordinate along the view's horizontal axis and z_top its top (centre + radius along up;
// side_view projects them, the depth direction collapsed as a camera sees it). The range
// [x_min, x_max] is cut into `bins` equal bins (or bins of about bin_width); a bin's surface point
// is the highest top in it, the particle an observer looking from the side sees against the sky;
// points outside the range are ignored. Left out of the fits:
//   - empty bins (use = empty);
//   - near walls (use = wall): bins whose surface point lies within wall_margin of the
//     container's outline (the polyline `outline` in the (x, z) plane; empty: no walls), where
//     the wall holds the heap up, and bins whose centre lies within edge_margin of x_min or x_max
//     (a heap on a base without walls: the base's edges, where it runs off);
//   - the apex (use = apex): bins within apex_margin of the apex, where the heap is rounded, and
//     the apex bin itself, which belongs to neither flank. The apex is `apex` if given, else the
//     centre of the highest bin not left out for a wall (the first of equals);
//   - the toe (use = toe): bins whose surface point is below min_height, where a free heap rounds
//     off into its base.
// Left flank: bins left of the apex; right flank: right of it. Each flank's line z = a + b x is
// fitted by least squares through its bins' surface points (at the bin centres) if it has at
// least min_bins of them; angle_left = atan(b_left), angle_right = atan(-b_right) (degrees,
// positive for a heap), and angle = their mean (or the one flank fitted; NaN if none).
#include <cmath>
#include <limits>
#include <vector>

#include "sandglass/core/least_squares.hpp"
#include "sandglass/core/vec3.hpp"
#include "sandglass/geometry/primitives.hpp"

namespace sg::scenario {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


struct HeapProfileDef {
  double x_min = 0.0, x_max = 0.0;  // range binned (m)
  double bin_width = 0.0;           // m; the number of bins is ceil((x_max - x_min) / bin_width)
  size_t bins = 0;                  // if > 0: this many bins instead
  double wall_margin = 0.0;         // m, distance to the outline below which a bin is left out
  double edge_margin = 0.0;         // m, distance of a bin centre to x_min or x_max, likewise
  double apex_margin = 0.0;         // m, |x - x_apex| below which a bin is left out
  double apex = kNaN;               // m, the apex's x; NaN: the highest bin's centre
  double min_height = -std::numeric_limits<double>::infinity();  // m, the toe cut
  std::vector<geometry::Point2> outline;  // closed polyline (u = x, z), empty: no walls
  size_t min_bins = 3;                    // per flank, for its fit
};

enum class BinUse : int { empty = 0, wall = 1, apex = 2, left = 3, right = 4, toe = 5 };
const char* bin_use_name(BinUse u);  // "empty", "wall", "apex", "left", "right", "toe"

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

// The side view of particles: x[i] = centre . axis, top[i] = centre . up + radius (axis and up
// need not be unit vectors).
void side_view(const std::vector<Vec3>& centres, const std::vector<double>& radii, Vec3 axis,
               Vec3 up, std::vector<double>& x, std::vector<double>& top);

// Distance from (x, z) to the closed polyline (infinity if it is empty).
double distance_to_outline(const std::vector<geometry::Point2>& outline, double x, double z);

}  // namespace sg::scenario
