#include "sandglass/motion/rotating_frame.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

namespace sg::motion {
namespace {

void expect_vec_near(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// A free particle (no forces) integrated in the rotating frame with the fictitious accelerations
// (RK4, n steps between consecutive marks, the last stage just before each step end), against
// the inertial straight line mapped into the frame: x_rot(t) = c + R(-theta(t)) (x_I(t) - c).
// Returns the worst relative error over the marks.
double free_particle_error(const RotatingFrame& f, std::vector<double> marks, int n) {
  const Vec3 x0{0.3, 0.1, 0.05}, v_inertial{-0.5, 0.8, 0.2};
  Vec3 x = to_frame_position(f, 0.0, x0);
  Vec3 v = to_frame_velocity(f, 0.0, x0, v_inertial);
  std::sort(marks.begin(), marks.end());
  double worst = 0.0;
  for (size_t k = 0; k + 1 < marks.size(); ++k) {
    const double a = marks[k], b = marks[k + 1];
    const double h = (b - a) / n;
    for (int i = 0; i < n; ++i) {
      const double t = a + i * h, tm = t + 0.5 * h;
      const double te = std::nextafter(a + (i + 1) * h, a);
      const Vec3 kx1 = v;
      const Vec3 kv1 = fictitious_acceleration(f, t, x, v);
      const Vec3 kx2 = v + (0.5 * h) * kv1;
      const Vec3 kv2 = fictitious_acceleration(f, tm, x + (0.5 * h) * kx1, kx2);
      const Vec3 kx3 = v + (0.5 * h) * kv2;
      const Vec3 kv3 = fictitious_acceleration(f, tm, x + (0.5 * h) * kx2, kx3);
      const Vec3 kx4 = v + h * kv3;
      const Vec3 kv4 = fictitious_acceleration(f, te, x + h * kx3, kx4);
      x += (h / 6.0) * (kx1 + 2.0 * kx2 + 2.0 * kx3 + kx4);
      v += (h / 6.0) * (kv1 + 2.0 * kv2 + 2.0 * kv3 + kv4);
    }
    const Vec3 x_inertial = x0 + b * v_inertial;
    const Vec3 exact = to_frame_position(f, b, x_inertial);
    const double rel = norm(x - exact) / norm(exact - f.centre);
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-8) << "t = " << b;
    // and the frame velocity matches the mapped inertial one
    const Vec3 v_exact = to_frame_velocity(f, b, x_inertial, v_inertial);
    EXPECT_LT(norm(v - v_exact) / norm(v_exact), 1e-8) << "t = " << b;
  }
  return worst;
}

TEST(RotatingFrame, FreeParticleConstantOmega) {
  const RotatingFrame f = constant_frame({0.0, 0.0, 2.0}, {0.1, -0.2, 0.0}, 10.0);
  const double err = free_particle_error(f, {0.0, 0.25, 0.5, 1.0}, 4000);
  std::printf("[ measured ] free particle, omega = 10 rad/s, z axis: max rel error %.3g\n", err);
  const RotatingFrame tilted = constant_frame({0.3, -0.5, 1.0}, {0.1, -0.2, 0.05}, -7.0);
  const double err2 = free_particle_error(tilted, {0.0, 0.5, 1.0}, 4000);
  std::printf("[ measured ] free particle, omega = -7 rad/s, tilted axis: max rel error %.3g\n",
              err2);
}

TEST(RotatingFrame, FreeParticleSpinUpRamp) {
  // 0 -> 20 rad/s over [0.2, 0.7] s: Euler term during the ramp
  const RotatingFrame f = spin_up_frame({0.0, 0.0, 1.0}, {0.1, -0.2, 0.0}, 0.0, 20.0, 0.2, 0.7);
  const double err = free_particle_error(f, {0.0, 0.2, 0.7, 1.0}, 4000);
  std::printf("[ measured ] free particle, spin-up 0 -> 20 rad/s: max rel error %.3g\n", err);
  // from a running start and on a tilted axis, slowing down
  const RotatingFrame g = spin_up_frame({1.0, 1.0, 1.0}, {0.0, 0.05, -0.1}, 15.0, 5.0, 0.1, 0.9);
  const double err2 = free_particle_error(g, {0.0, 0.1, 0.9, 1.0}, 4000);
  std::printf("[ measured ] free particle, spin-down 15 -> 5 rad/s, tilted: max rel error %.3g\n",
              err2);
}

TEST(RotatingFrame, OmegaAndAngleOfTheRamp) {
  const RotatingFrame f = spin_up_frame({0.0, 0.0, 1.0}, {}, 2.0, 12.0, 1.0, 3.0);
  EXPECT_EQ(omega_at(f, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(omega_at(f, 2.0), 7.0);
  EXPECT_EQ(omega_at(f, 3.0), 12.0);
  EXPECT_EQ(omega_rate_at(f, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(omega_rate_at(f, 2.0), 5.0);
  EXPECT_EQ(omega_rate_at(f, 3.5), 0.0);
  // theta = 2 t before t0; + area of the ramp (2 s * (2 + 12) / 2 = 14) ; then 12 rad/s
  EXPECT_DOUBLE_EQ(angle_at(f, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(angle_at(f, 2.0), 2.0 + 0.5 * (2.0 + 7.0));
  EXPECT_DOUBLE_EQ(angle_at(f, 3.0), 16.0);
  EXPECT_DOUBLE_EQ(angle_at(f, 4.0), 28.0);
  EXPECT_EQ(angle_at(f, 0.0), 0.0);
}

TEST(RotatingFrame, ParticleAtRestFeelsCentrifugalOutward) {
  const double omega = 12.0, r = 0.15;
  const RotatingFrame f = constant_frame({0.0, 0.0, 1.0}, {1.0, 2.0, 3.0}, omega);
  // at rest at radius r along (cos 30deg, sin 30deg), 0.4 m up the axis
  const Vec3 dir{std::cos(std::numbers::pi / 6.0), std::sin(std::numbers::pi / 6.0), 0.0};
  const Vec3 x = f.centre + r * dir + Vec3{0.0, 0.0, 0.4};
  const Vec3 a = fictitious_acceleration(f, 0.7, x, {});
  expect_vec_near(a, (omega * omega * r) * dir, 1e-13);
  expect_vec_near(centrifugal_acceleration(f, 0.7, x), a, 0.0);
  // Coriolis on a radial velocity u: -2 omega x u, here 2 omega |u| clockwise (-z x dir)
  const Vec3 u = 0.5 * dir;
  expect_vec_near(coriolis_acceleration(f, 0.7, u), -2.0 * omega * cross({0.0, 0.0, 1.0}, u),
                  1e-14);
  // Euler: no term at constant omega; during a spin-up -domega/dt x r (against the rotation)
  expect_vec_near(euler_acceleration(f, 0.7, x), {}, 0.0);
  const RotatingFrame s = spin_up_frame({0.0, 0.0, 1.0}, {}, 0.0, 10.0, 0.0, 2.0);
  expect_vec_near(euler_acceleration(s, 1.0, {r, 0.0, 0.0}), {0.0, -5.0 * r, 0.0}, 1e-15);
}

TEST(RotatingFrame, OmegaForGLevel) {
  const double w = omega_for_g_level(1.0, 0.1);
  EXPECT_NEAR(w, std::sqrt(98.0665), 1e-14);
  const RotatingFrame f = constant_frame({0.0, 0.0, 1.0}, {}, w);
  const Vec3 x{0.0, 0.1, 0.02};
  EXPECT_NEAR(norm(centrifugal_acceleration(f, 0.0, x)), 9.80665, 1e-12);
  // with lab gravity along the axis: |g_total| = sqrt(g0^2 + (G g0)^2)
  const Vec3 g = gravity_in_frame(f, 0.3, {0.0, 0.0, -9.80665});
  expect_vec_near(g, {0.0, 0.0, -9.80665}, 1e-15);
  EXPECT_NEAR(artificial_gravity_magnitude(f, 0.3, x, g), std::sqrt(2.0) * 9.80665, 1e-12);
  // 50 G at 0.2 m
  const RotatingFrame h = constant_frame({0.0, 0.0, 1.0}, {}, omega_for_g_level(50.0, 0.2));
  EXPECT_NEAR(norm(centrifugal_acceleration(h, 0.0, {0.2, 0.0, 0.0})), 50.0 * 9.80665, 1e-10);
}

TEST(RotatingFrame, ConversionsRoundTrip) {
  const RotatingFrame f = spin_up_frame({0.2, 0.0, 1.0}, {0.1, 0.0, 0.0}, 3.0, 9.0, 0.0, 1.0);
  const Vec3 x{0.3, -0.2, 0.1}, v{1.0, 2.0, -0.5};
  for (double t : {0.0, 0.4, 1.7}) {
    const Vec3 xr = to_frame_position(f, t, x);
    const Vec3 vr = to_frame_velocity(f, t, x, v);
    expect_vec_near(to_inertial_position(f, t, xr), x, 1e-15);
    expect_vec_near(to_inertial_velocity(f, t, xr, vr), v, 1e-14);
  }
}

TEST(RotatingFrame, Validation) {
  EXPECT_EQ(validate_frame(constant_frame({0.0, 0.0, 3.0}, {}, 5.0)), nullptr);
  EXPECT_STREQ(validate_frame(constant_frame({}, {}, 5.0)), "axis must not be zero");
  RotatingFrame f = constant_frame({0.0, 0.0, 1.0}, {}, 5.0);
  f.axis = {0.0, 0.0, 2.0};
  EXPECT_STREQ(validate_frame(f), "axis must be a unit vector");
  EXPECT_STREQ(validate_frame(spin_up_frame({0.0, 0.0, 1.0}, {}, 0.0, 1.0, 2.0, 1.0)),
               "t1 must not be before t0");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_STREQ(validate_frame(constant_frame({0.0, 0.0, 1.0}, {}, nan)), "omega must be finite");
  EXPECT_STREQ(validate_frame(constant_frame({0.0, 0.0, 1.0}, {nan, 0.0, 0.0}, 1.0)),
               "axis and centre must be finite");
}

}  // namespace
}  // namespace sg::motion
