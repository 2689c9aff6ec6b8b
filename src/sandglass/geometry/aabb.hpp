#pragma once
// Axis-aligned bounding box, POD, usable on host and device.
#include "sandglass/core/hd.hpp"
#include "sandglass/core/vec3.hpp"

namespace sg::geometry {

// An empty box has lo > hi (the default: +big to -big), so growing it by any point gives that
// point's box.
struct Aabb {
  Vec3 lo{1e300, 1e300, 1e300};
  Vec3 hi{-1e300, -1e300, -1e300};
};

// True when the box holds no point (lo > hi on some axis).
SG_HD inline bool is_empty(const Aabb& b) {
  return b.lo.x > b.hi.x || b.lo.y > b.hi.y || b.lo.z > b.hi.z;
}

// The box grown to hold the point p.
SG_HD inline Aabb grown(Aabb b, Vec3 p) {
  b.lo = {p.x < b.lo.x ? p.x : b.lo.x, p.y < b.lo.y ? p.y : b.lo.y, p.z < b.lo.z ? p.z : b.lo.z};
  b.hi = {p.x > b.hi.x ? p.x : b.hi.x, p.y > b.hi.y ? p.y : b.hi.y, p.z > b.hi.z ? p.z : b.hi.z};
  return b;
}

// The box of the triangle (a, b, c).
SG_HD inline Aabb triangle_aabb(Vec3 a, Vec3 b, Vec3 c) {
  Aabb box;
  return grown(grown(grown(box, a), b), c);
}

// Edge lengths hi - lo (zero for an empty box).
SG_HD inline Vec3 extent(const Aabb& b) {
  return is_empty(b) ? Vec3{} : b.hi - b.lo;
}

// True when the boxes share a point; margin widens a (m).
SG_HD inline bool overlaps(const Aabb& a, const Aabb& b, double margin = 0.0) {
  return a.lo.x - margin <= b.hi.x && b.lo.x <= a.hi.x + margin && a.lo.y - margin <= b.hi.y &&
         b.lo.y <= a.hi.y + margin && a.lo.z - margin <= b.hi.z && b.lo.z <= a.hi.z + margin;
}

}  // namespace sg::geometry
