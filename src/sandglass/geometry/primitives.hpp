#pragma once
// Triangle meshes of analytic shapes, for walls and for STL export. All are welded and
// consistently oriented; closed shapes have outward normals (positive enclosed_volume), open ones
// keep the normals their closed versions would have. Axes: z is the revolution / vertical axis.
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/geometry/triangle_mesh.hpp"

namespace sg::geometry {

// A point of a profile or outline in a plane: (r, z) for revolve_profile, (x, z) for
// extrude_outline.
struct Point2 {
  double u = 0.0;  // r or x (m)
  double z = 0.0;  // m
};

// Box [lo, hi]: 12 triangles, or 10 without the face at z = hi.z when is_open_top.
// Throws std::invalid_argument unless lo < hi on every axis.
TriangleMesh make_box(Vec3 lo, Vec3 hi, bool is_open_top = false);

// A profile (r, z) revolved about the z axis with n_segments (>= 3) around it: a point with
// r = 0 (allowed only at the two ends) becomes a single vertex on the axis, so a profile from
// the axis back to the axis is closed. Normals lie on the right of the direction of travel in the
// (r, z) half-plane (r to the right, z up): outward for a counter-clockwise outline such as
// (0, z0) -> (r, z0) -> (r, z1) -> (0, z1). The polygon's vertices lie on the circles, so the
// mesh is the inscribed polyhedron. Throws std::invalid_argument for a bad profile.
TriangleMesh revolve_profile(const std::vector<Point2>& profile, int n_segments);

// Cylinder of radius r about the z axis from z0 to z1 (z0 < z1), n_segments around: a tube open
// at both ends (normals outward), or closed with fan caps when is_capped.
TriangleMesh make_cylinder(double radius, double z0, double z1, int n_segments, bool is_capped);

// Cone frustum about the z axis, radius r0 at z0 to r1 at z1 (z0 < z1, r0, r1 >= 0, not both 0):
// open or capped as make_cylinder; a zero radius is an apex.
TriangleMesh make_frustum(double r0, double z0, double r1, double z1, int n_segments,
                          bool is_capped);

// A simple polygon in the (x, z) plane (either orientation, no repeated points) extruded along y
// from y0 to y1 (y0 < y1): side walls, plus back (y0) and front (y1) walls triangulated by ear
// clipping. Closed, outward normals. Throws std::invalid_argument for a bad outline.
TriangleMesh extrude_outline(const std::vector<Point2>& outline, double y0, double y1);

// Signed area of a polygon (positive when counter-clockwise with u to the right, z up) (m^2).
double polygon_area(const std::vector<Point2>& outline);

}  // namespace sg::geometry
