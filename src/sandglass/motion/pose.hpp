#pragma once
// Rigid poses: a rotation matrix and a translation, POD, usable on host and device.
//   x_world = R x_body + T
// Composition (a after b): (a o b)(x) = R_a (R_b x + T_b) + T_a = (R_a R_b) x + (R_a T_b + T_a).
// Rotation by the angle theta (rad, right hand) about the unit axis a (Rodrigues):
//   R = cos(theta) I + sin(theta) [a]_x + (1 - cos(theta)) a a^T
#include <cmath>

#include "sandglass/core/hd.hpp"
#include "sandglass/core/vec3.hpp"

namespace sg::motion {

// Row-major 3x3 matrix; the default is the identity.
struct Mat3 {
  double m[3][3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
};

SG_HD inline Vec3 operator*(const Mat3& a, Vec3 x) {
  return {a.m[0][0] * x.x + a.m[0][1] * x.y + a.m[0][2] * x.z,
          a.m[1][0] * x.x + a.m[1][1] * x.y + a.m[1][2] * x.z,
          a.m[2][0] * x.x + a.m[2][1] * x.y + a.m[2][2] * x.z};
}

SG_HD inline Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 c;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      c.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    }
  }
  return c;
}

SG_HD inline Mat3 transpose(const Mat3& a) {
  Mat3 t;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.m[i][j] = a.m[j][i];
  }
  return t;
}

// Rodrigues' formula; `unit_axis` must have length 1.
SG_HD inline Mat3 axis_angle(Vec3 unit_axis, double theta) {
  const double c = std::cos(theta), s = std::sin(theta), k = 1.0 - c;
  const Vec3 a = unit_axis;
  Mat3 r;
  r.m[0][0] = c + k * a.x * a.x;
  r.m[0][1] = k * a.x * a.y - s * a.z;
  r.m[0][2] = k * a.x * a.z + s * a.y;
  r.m[1][0] = k * a.y * a.x + s * a.z;
  r.m[1][1] = c + k * a.y * a.y;
  r.m[1][2] = k * a.y * a.z - s * a.x;
  r.m[2][0] = k * a.z * a.x - s * a.y;
  r.m[2][1] = k * a.z * a.y + s * a.x;
  r.m[2][2] = c + k * a.z * a.z;
  return r;
}

// Maps body coordinates (the wall's coordinates at t = 0) to world: x = rotation x_b + translation.
struct Pose {
  Mat3 rotation;
  Vec3 translation;
};

// A point of the body, in world coordinates.
SG_HD inline Vec3 apply(const Pose& p, Vec3 x_body) {
  return p.rotation * x_body + p.translation;
}
// A direction of the body (normal, axis), in world coordinates.
SG_HD inline Vec3 apply_direction(const Pose& p, Vec3 d_body) {
  return p.rotation * d_body;
}

// a o b: first b, then a.
SG_HD inline Pose compose(const Pose& a, const Pose& b) {
  return {a.rotation * b.rotation, a.rotation * b.translation + a.translation};
}

// x_body = R^T (x_world - T)
SG_HD inline Pose inverse(const Pose& p) {
  const Mat3 rt = transpose(p.rotation);
  return {rt, -(rt * p.translation)};
}

// Rotation by theta about the axis through `pivot` along `unit_axis`:
//   x -> pivot + R (x - pivot), so T = pivot - R pivot.
SG_HD inline Pose rotation_about(Vec3 unit_axis, Vec3 pivot, double theta) {
  const Mat3 r = axis_angle(unit_axis, theta);
  return {r, pivot - r * pivot};
}

}  // namespace sg::motion
