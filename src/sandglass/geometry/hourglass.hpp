#pragma once
// Parametric hourglass: two chambers joined by converging hoppers and a straight throat,
// symmetric about z = 0 with the throat centred at the origin, z the long (gravity) axis.
//
// Outline in the (x, z) plane, right half, from the bottom end wall up (the left half mirrors it):
//   (W/2, -L/2) -> (W/2, -z_c) -> (w/2, -L_t/2) -> (w/2, L_t/2) -> (W/2, z_c) -> (W/2, L/2)
// with W = chamber_width, w = throat_width, L = total_length, L_t = throat_length,
// hopper height h_h = (W - w) / (2 tan(hopper_half_angle)), z_c = L_t/2 + h_h, and the straight
// chamber wall of each bulb h_c = (L - L_t) / 2 - h_h. With the defaults h_h = 20.78 mm and
// h_c = 15.72 mm.
//   - quasi-2D slab (axisymmetric = false): the outline extruded over y in [-t/2, t/2]: chamber
//     and throat walls, hopper walls, end walls, and the flat front and back walls. Closed.
//   - axisymmetric: the outline revolved about z (W and w are diameters), `segments` around,
//     end walls included. Closed. The mesh is the inscribed polyhedron: its volume is that of
//     regular n-gon frustums (hourglass_mesh_volume), slightly below the round one.
// Normals point out of the hourglass (away from the grains); mesh contacts act on both sides.
//
// Defaults are our working assumption, not the flight hardware: the ISS hourglass dimensions are
// not published, and we take a slab about 30 mm wide, 5 mm thick and 75 mm long with a 60 degree
// hopper apex angle (30 degree half-angle from the vertical) and a throat about 6 mm wide.
#include <optional>
#include <string>
#include <vector>

#include "sandglass/geometry/primitives.hpp"
#include "sandglass/geometry/triangle_mesh.hpp"

namespace sg::geometry {

struct HourglassDef {
  double chamber_width = 30e-3;         // W: slab width along x, or bulb diameter (m)
  double thickness = 5e-3;              // t: slab depth along y; unused when axisymmetric (m)
  double total_length = 75e-3;          // L: end wall to end wall along z (m)
  double hopper_half_angle_deg = 30.0;  // hopper wall from the z axis, in (0, 90) (deg)
  double throat_width = 6e-3;           // w: throat width or diameter, < W (m)
  double throat_length = 2e-3;          // L_t: straight throat, >= 0 (0: a sharp edge) (m)
  bool axisymmetric = false;
  int segments = 48;  // around the axis when axisymmetric, >= 3
};

// A problem with a definition: the member's name and what is wrong with it.
struct DefProblem {
  std::string key;
  std::string reason;
};

// The first problem with def, if any (positive finite sizes, throat narrower than the chambers,
// angle in (0, 90) degrees, a straight chamber wall of positive height, segments >= 3).
std::optional<DefProblem> check_hourglass(const HourglassDef& def);

// Hopper height h_h (m).
double hourglass_hopper_height(const HourglassDef& def);
// Straight chamber wall of each bulb, h_c (m).
double hourglass_chamber_height(const HourglassDef& def);
// The full outline, counter-clockwise in (x, z) (x to the right, z up), 12 points (10 with a zero
// throat length).
std::vector<Point2> hourglass_outline(const HourglassDef& def);
// Area of the outline, 2 W h_c + (W + w) h_h + w L_t (m^2).
double hourglass_outline_area(const HourglassDef& def);
// Volume enclosed by the mesh: outline area times thickness for the slab; for the axisymmetric
// mesh the sum of regular n-gon frustums, (n/2) sin(2 pi/n) h (r0^2 + r0 r1 + r1^2) / 3 (m^3).
double hourglass_mesh_volume(const HourglassDef& def);

// The hourglass mesh. Throws std::invalid_argument("hourglass <key>: <reason>") for a bad def.
TriangleMesh make_hourglass(const HourglassDef& def);

}  // namespace sg::geometry
