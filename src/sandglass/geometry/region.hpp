#pragma once
// A region of space: a box (min, max) or a finite cylinder (base disc centre, unit axis, radius,
// height along the axis). Insert blocks draw particles in regions; probes measure in them.
#include "sandglass/core/vec3.hpp"

namespace sg {

struct Region {
  enum class Kind { box, cylinder };
  Kind kind = Kind::box;
  Vec3 min, max;                      // box (m)
  Vec3 base;                          // cylinder: centre of its base disc (m)
  Vec3 axis{0, 0, 1};                 // cylinder: unit axis from the base
  double radius = 0.0, height = 0.0;  // cylinder (m)

  bool contains(Vec3 x) const;
  double volume() const;
  // The interval the region covers along the unit direction a: [lo, hi] of x . a over it.
  void extent(Vec3 a, double& lo, double& hi) const;
  // Volume of the region shrunk by r on every side (the room for centres of spheres of radius r).
  double centre_volume(double r) const;
  // True when the sphere (centre c, radius r) lies wholly inside the region.
  bool sphere_inside(Vec3 c, double r) const;
  // Volume of the sphere (centre c, radius r) inside the region. Exact for a sphere inside,
  // outside, or cut by one plane face (a spherical cap); where it crosses several faces (an edge
  // or corner of a box, a rim of the cylinder), the product of the fractions inside each face,
  // exact for a sphere centred on an edge or corner and otherwise an approximation: at a box
  // edge (two faces, centre offsets on a 0.05 r grid over [-r, r]^2) the error is at most 0.95 %
  // of the sphere's volume. The cylinder's mantle counts as the plane tangent to it at the
  // sphere's nearest point: relative error of order r / radius in the cut part.
  double sphere_volume_inside(Vec3 c, double r) const;
};

// Volume of the part of a sphere of radius r on the inner side of a plane at signed distance d
// of its centre (d > 0: the centre is inside): 0 for d <= -r, the whole ball for d >= r.
double cap_volume_inside(double d, double r);

}  // namespace sg
