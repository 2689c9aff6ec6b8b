#pragma once
// Vec3: three doubles, POD, usable on host and device. Its operators are always inlined: left to
// GCC's inliner, a Vec3 passed by value into one of them can stay an aggregate copy inside the
// batch kernels' lane loops (integrate/pair_batch.hpp), and such a copy stops the loop from
// vectorising ("more than one data ref in stmt"): the plane kernel lost its vector loop that way
// when the overlap_history law was added (2.2x its instructions, +8 % for the peer discharge).
#include <cmath>

#include "sandglass/core/hd.hpp"

namespace sg {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

SG_FORCE_INLINE SG_HD inline Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
SG_FORCE_INLINE SG_HD inline Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
SG_FORCE_INLINE SG_HD inline Vec3 operator-(Vec3 a) {
  return {-a.x, -a.y, -a.z};
}
SG_FORCE_INLINE SG_HD inline Vec3 operator*(double s, Vec3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
SG_FORCE_INLINE SG_HD inline Vec3 operator*(Vec3 a, double s) {
  return {s * a.x, s * a.y, s * a.z};
}
SG_FORCE_INLINE SG_HD inline Vec3 operator/(Vec3 a, double s) {
  return {a.x / s, a.y / s, a.z / s};
}
SG_FORCE_INLINE SG_HD inline Vec3& operator+=(Vec3& a, Vec3 b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
SG_FORCE_INLINE SG_HD inline Vec3& operator-=(Vec3& a, Vec3 b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
SG_FORCE_INLINE SG_HD inline double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
SG_FORCE_INLINE SG_HD inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
SG_FORCE_INLINE SG_HD inline double norm2(Vec3 a) {
  return dot(a, a);
}
SG_FORCE_INLINE SG_HD inline double norm(Vec3 a) {
  return std::sqrt(dot(a, a));
}
// c ? a : b, one component at a time (a select the compiler can vectorise; a conditional on
// whole structs becomes a branch).
SG_FORCE_INLINE SG_HD inline Vec3 select(bool c, Vec3 a, Vec3 b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}
// The part of a perpendicular to the unit vector n.
SG_FORCE_INLINE SG_HD inline Vec3 tangential(Vec3 a, Vec3 n) {
  return a - dot(a, n) * n;
}

}  // namespace sg
