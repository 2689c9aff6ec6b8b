#pragma once
// Analytic surface of revolution for walls: the lateral surface of a cone frustum (a cylinder
// when r0 == r1) about an axis through `base` with unit direction `axis`, from radius r0 at axial
// coordinate z0 to r1 at z1, open at both ends and acting on both sides. The closest point is
// found in the meridian half-plane through the point: the nearest point (rho, z) on the segment
// (r0, z0)-(r1, z1), which is exact (no facets); at the rims it is the rim circle (an edge).
#include "sandglass/core/vec3.hpp"

namespace sg::geometry {

struct FrustumClosest {
  Vec3 point;         // closest point on the surface (m)
  double dist = 0.0;  // |c - point| (m)
  Vec3 n;             // unit, from the surface towards c
  // normal curvature of the surface across the meridian (the hoop direction) at the closest
  // point, (n . e_r) / r by Meusnier's theorem (1/m): > 0 when c is on the convex side (outside),
  // < 0 on the concave side (inside); 0 at a rim (an edge) or an apex. The curvature along the
  // meridian is 0 (a straight segment).
  double kappa = 0.0;
};

SG_HD inline FrustumClosest frustum_closest(Vec3 c, Vec3 base, Vec3 axis, double r0, double z0,
                                            double r1, double z1) {
  const Vec3 d = c - base;
  const double z = dot(d, axis);
  const Vec3 radial = d - z * axis;
  double rho = norm(radial);
  Vec3 e_r;
  if (rho > 1e-12 * (std::fabs(z) + r0 + r1)) {
    e_r = radial / rho;
  } else {  // on the axis (to rounding): every meridian is as close; take one perpendicular
    rho = 0.0;
    const Vec3 ref = axis.x * axis.x < 0.5 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    e_r = cross(axis, ref) / norm(cross(axis, ref));
  }
  // closest point on the meridian segment A = (r0, z0), B = (r1, z1)
  const double ar = r1 - r0, az = z1 - z0;
  double t = ((rho - r0) * ar + (z - z0) * az) / (ar * ar + az * az);
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  const double qr = r0 + t * ar, qz = z0 + t * az;
  FrustumClosest out;
  out.point = base + qz * axis + qr * e_r;
  const double dr = rho - qr, dz = z - qz;
  out.dist = std::sqrt(dr * dr + dz * dz);
  if (out.dist > 0.0) {
    out.n = (dr / out.dist) * e_r + (dz / out.dist) * axis;
  } else {  // on the surface: the meridian normal, towards the outside
    const double len = std::sqrt(ar * ar + az * az);
    out.n = (az / len) * e_r + (-ar / len) * axis;
  }
  if (t > 0.0 && t < 1.0 && qr > 0.0) out.kappa = dot(out.n, e_r) / qr;
  return out;
}

}  // namespace sg::geometry
