#include "sandglass/geometry/region.hpp"

#include <algorithm>
#include <cmath>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/sphere.hpp"

namespace sg {

namespace {

// fraction of a sphere's volume on the inner side of a plane at signed distance d of its centre
double inside_fraction(double d, double r) {
  return cap_volume_inside(d, r) / sphere_volume(r);
}

// distance of x from the cylinder's axis line, and its height along the axis from the base
void cylinder_coords(const Region& g, Vec3 x, double& h, double& rho) {
  const Vec3 rel = x - g.base;
  h = dot(rel, g.axis);
  rho = norm(rel - h * g.axis);
}

}  // namespace

double cap_volume_inside(double d, double r) {
  if (d <= -r) return 0.0;
  if (d >= r) return sphere_volume(r);
  const double h = r - d;  // height of the cap outside
  return sphere_volume(r) - kPi * h * h * (3.0 * r - h) / 3.0;
}

bool Region::contains(Vec3 x) const {
  if (kind == Kind::box)
    return x.x >= min.x && x.x <= max.x && x.y >= min.y && x.y <= max.y && x.z >= min.z &&
           x.z <= max.z;
  double h, rho;
  cylinder_coords(*this, x, h, rho);
  return h >= 0.0 && h <= height && rho <= radius;
}

double Region::volume() const {
  if (kind == Kind::box) return (max.x - min.x) * (max.y - min.y) * (max.z - min.z);
  return kPi * radius * radius * height;
}

void Region::extent(Vec3 a, double& lo, double& hi) const {
  if (kind == Kind::box) {
    lo = std::min(a.x * min.x, a.x * max.x) + std::min(a.y * min.y, a.y * max.y) +
         std::min(a.z * min.z, a.z * max.z);
    hi = std::max(a.x * min.x, a.x * max.x) + std::max(a.y * min.y, a.y * max.y) +
         std::max(a.z * min.z, a.z * max.z);
    return;
  }
  const double p0 = dot(base, a), p1 = dot(base + height * axis, a);
  const double c = dot(axis, a);
  const double spread = radius * std::sqrt(std::max(0.0, 1.0 - c * c));
  lo = std::min(p0, p1) - spread;
  hi = std::max(p0, p1) + spread;
}

double Region::centre_volume(double r) const {
  if (kind == Kind::box) {
    const double a = max.x - min.x - 2.0 * r, b = max.y - min.y - 2.0 * r,
                 c = max.z - min.z - 2.0 * r;
    return a > 0.0 && b > 0.0 && c > 0.0 ? a * b * c : 0.0;
  }
  const double rho = radius - r, h = height - 2.0 * r;
  return rho > 0.0 && h > 0.0 ? kPi * rho * rho * h : 0.0;
}

bool Region::sphere_inside(Vec3 c, double r) const {
  if (kind == Kind::box)
    return c.x - r >= min.x && c.y - r >= min.y && c.z - r >= min.z && c.x + r <= max.x &&
           c.y + r <= max.y && c.z + r <= max.z;
  const Vec3 d = c - base;
  const double z = dot(d, axis);
  return z >= r && z <= height - r && norm(d - z * axis) <= radius - r;
}

double Region::sphere_volume_inside(Vec3 c, double r) const {
  double f = 1.0;
  if (kind == Kind::box) {
    const double d[6] = {c.x - min.x, max.x - c.x, c.y - min.y,
                         max.y - c.y, c.z - min.z, max.z - c.z};
    for (double di : d) {
      if (di <= -r) return 0.0;
      if (di < r) f *= inside_fraction(di, r);
    }
  } else {
    double h, rho;
    cylinder_coords(*this, c, h, rho);
    for (double di : {h, height - h, radius - rho}) {
      if (di <= -r) return 0.0;
      if (di < r) f *= inside_fraction(di, r);
    }
  }
  return f * sphere_volume(r);
}

}  // namespace sg
