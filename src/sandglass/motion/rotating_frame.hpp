#pragma once
// The centrifuge frame: coordinates rotating with angular velocity omega(t) = omega(t) a about
// the axis along the unit vector a through the point c. The frame coincides with the inertial
// one at t = 0 and has turned by theta(t) = integral_0^t omega dt' since:
//   x_inertial = c + R(a, theta) (x_rot - c),     x_rot = c + R(a, -theta) (x_inertial - c)
//   v_rot = R(a, -theta) (v_inertial - omega x (x_inertial - c))
// A particle at r = x_rot - c moving with v = v_rot in the frame feels the fictitious
// accelerations
//   a = -omega x (omega x r)    centrifugal, |.| = omega^2 r_perp outward
//       - 2 omega x v           Coriolis
//       - domega/dt x r         Euler (during a spin-up)
// (omega, r, v in frame coordinates; the axis is fixed in both frames).
//
// omega(t): constant (omega0 = omega1) or a linear spin-up ramp from omega0 at t0 to omega1 at
// t1, held at omega0 before t0 and at omega1 after t1:
//   omega(t) = omega0 + (omega1 - omega0) (t - t0) / (t1 - t0)   for t0 <= t < t1
//   domega/dt = (omega1 - omega0) / (t1 - t0)                    for t0 <= t < t1, else 0
//   theta(t) = G(t) - G(0) with G(t) = omega0 t + (omega1 - omega0) q(t),
//     q = 0 (t <= t0), (t - t0)^2 / (2 (t1 - t0)) (t0 < t < t1), t - t0 - (t1 - t0) / 2 (t >= t1)
// t1 = t0 is an instant jump (no Euler term is modelled for it).
//
// Artificial gravity for the constant adhesion (g at the contact point):
//   g_total(x) = gravity_frame + (-omega x (omega x r)),   |g_total|
// with gravity_frame the lab gravity in frame coordinates (gravity_in_frame); for a vertical
// axis it is constant. omega_for_g_level(G, R) = sqrt(G g0 / R) gives |centrifugal| = G g0 at
// r_perp = R (g0 = 9.80665 m/s^2).
#include <cmath>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/hd.hpp"
#include "sandglass/core/vec3.hpp"
#include "sandglass/motion/pose.hpp"

namespace sg::motion {

struct RotatingFrame {
  Vec3 axis{0.0, 0.0, 1.0};   // unit
  Vec3 centre;                // a point on the axis (m)
  double omega0 = 0.0;        // rad/s, before and at t0
  double omega1 = 0.0;        // rad/s, at and after t1
  double t0 = 0.0, t1 = 0.0;  // s, t0 <= t1
};

// The axis may have any length; a non-zero one is normalised (validate_frame rejects zero).
SG_HD inline Vec3 unit_or_zero(Vec3 a) {
  const double n = norm(a);
  return n > 0.0 ? a / n : a;
}
SG_HD inline RotatingFrame constant_frame(Vec3 axis, Vec3 centre, double omega) {
  return {unit_or_zero(axis), centre, omega, omega, 0.0, 0.0};
}
SG_HD inline RotatingFrame spin_up_frame(Vec3 axis, Vec3 centre, double omega0, double omega1,
                                         double t0, double t1) {
  return {unit_or_zero(axis), centre, omega0, omega1, t0, t1};
}

// Reason the frame is invalid, or nullptr: non-finite values, zero axis, an axis that is not
// of unit length (within 1e-12), t1 < t0. The caller wraps it into InputError.
inline const char* validate_frame(const RotatingFrame& f) {
  const auto fin = [](Vec3 a) {
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
  };
  if (!fin(f.axis) || !fin(f.centre)) return "axis and centre must be finite";
  if (!(norm(f.axis) > 0.0)) return "axis must not be zero";
  if (!(std::fabs(norm(f.axis) - 1.0) <= 1e-12)) return "axis must be a unit vector";
  if (!std::isfinite(f.omega0) || !std::isfinite(f.omega1)) return "omega must be finite";
  if (!std::isfinite(f.t0) || !std::isfinite(f.t1)) return "t0 and t1 must be finite";
  if (f.t1 < f.t0) return "t1 must not be before t0";
  return nullptr;
}

// omega(t) (rad/s)
SG_HD inline double omega_at(const RotatingFrame& f, double t) {
  if (t < f.t0) return f.omega0;
  if (t >= f.t1) return f.omega1;
  return f.omega0 + (f.omega1 - f.omega0) * (t - f.t0) / (f.t1 - f.t0);
}

// domega/dt (rad/s^2)
SG_HD inline double omega_rate_at(const RotatingFrame& f, double t) {
  return (t >= f.t0 && t < f.t1) ? (f.omega1 - f.omega0) / (f.t1 - f.t0) : 0.0;
}

// theta(t) = integral_0^t omega (rad)
SG_HD inline double angle_at(const RotatingFrame& f, double t) {
  const auto g = [&f](double tt) {
    double q = 0.0;
    if (tt >= f.t1) {
      q = tt - f.t0 - 0.5 * (f.t1 - f.t0);
    } else if (tt > f.t0) {
      q = (tt - f.t0) * (tt - f.t0) / (2.0 * (f.t1 - f.t0));
    }
    return f.omega0 * tt + (f.omega1 - f.omega0) * q;
  };
  return g(t) - g(0.0);
}

SG_HD inline Vec3 omega_vector_at(const RotatingFrame& f, double t) {
  return omega_at(f, t) * f.axis;
}

// -omega x (omega x r), r = x - centre
SG_HD inline Vec3 centrifugal_acceleration(const RotatingFrame& f, double t, Vec3 x) {
  const Vec3 w = omega_vector_at(f, t);
  return -cross(w, cross(w, x - f.centre));
}

// -2 omega x v
SG_HD inline Vec3 coriolis_acceleration(const RotatingFrame& f, double t, Vec3 v) {
  return -2.0 * cross(omega_vector_at(f, t), v);
}

// -domega/dt x r
SG_HD inline Vec3 euler_acceleration(const RotatingFrame& f, double t, Vec3 x) {
  return -cross(omega_rate_at(f, t) * f.axis, x - f.centre);
}

// Sum of the three, for a particle at x (frame coordinates) moving with v in the frame.
SG_HD inline Vec3 fictitious_acceleration(const RotatingFrame& f, double t, Vec3 x, Vec3 v) {
  const Vec3 w = omega_vector_at(f, t);
  const Vec3 dw = omega_rate_at(f, t) * f.axis;
  const Vec3 r = x - f.centre;
  return -cross(w, cross(w, r)) - 2.0 * cross(w, v) - cross(dw, r);
}

// R(a, theta(t)): frame directions -> inertial directions.
SG_HD inline Mat3 frame_rotation(const RotatingFrame& f, double t) {
  return axis_angle(f.axis, angle_at(f, t));
}

// x_rot = c + R^T (x_inertial - c)
SG_HD inline Vec3 to_frame_position(const RotatingFrame& f, double t, Vec3 x_inertial) {
  return f.centre + transpose(frame_rotation(f, t)) * (x_inertial - f.centre);
}
// v_rot = R^T (v_inertial - omega x (x_inertial - c))
SG_HD inline Vec3 to_frame_velocity(const RotatingFrame& f, double t, Vec3 x_inertial,
                                    Vec3 v_inertial) {
  const Vec3 w = omega_vector_at(f, t);
  return transpose(frame_rotation(f, t)) * (v_inertial - cross(w, x_inertial - f.centre));
}
// x_inertial = c + R (x_rot - c)
SG_HD inline Vec3 to_inertial_position(const RotatingFrame& f, double t, Vec3 x_rot) {
  return f.centre + frame_rotation(f, t) * (x_rot - f.centre);
}
// v_inertial = R (v_rot + omega x (x_rot - c))
SG_HD inline Vec3 to_inertial_velocity(const RotatingFrame& f, double t, Vec3 x_rot, Vec3 v_rot) {
  const Vec3 w = omega_vector_at(f, t);
  return frame_rotation(f, t) * (v_rot + cross(w, x_rot - f.centre));
}

// Lab gravity in frame coordinates: R^T g.
SG_HD inline Vec3 gravity_in_frame(const RotatingFrame& f, double t, Vec3 gravity_inertial) {
  return transpose(frame_rotation(f, t)) * gravity_inertial;
}

// g_total(x) = gravity_frame - omega x (omega x r)
SG_HD inline Vec3 artificial_gravity(const RotatingFrame& f, double t, Vec3 x, Vec3 gravity_frame) {
  return gravity_frame + centrifugal_acceleration(f, t, x);
}
SG_HD inline double artificial_gravity_magnitude(const RotatingFrame& f, double t, Vec3 x,
                                                 Vec3 gravity_frame) {
  return norm(artificial_gravity(f, t, x, gravity_frame));
}

// Angular speed giving G times g0 of centrifugal acceleration at the radius (m): sqrt(G g0 / R).
SG_HD inline double omega_for_g_level(double G, double radius) {
  return std::sqrt(G * kG0 / radius);
}

}  // namespace sg::motion
