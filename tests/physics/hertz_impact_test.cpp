// Elastic Hertz impact (e = 1, no friction, no gravity) against the closed-form solution
// (Johnson, Contact Mechanics, 1985, sec. 11.4; /work/shared/reference/contact-models.md):
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)
//   F_max     = (4/3) E* sqrt(R*) delta_max^(3/2)
//   t_c       = 2.94328 delta_max / v
// with v the closing speed. The effective properties are computed here from the inputs, not taken
// from the engine: 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j, R* and m* harmonic, a plane wall
// with its own E and nu but infinite radius and mass (R* = R, m* = m).
//
// Measurement: the overlap comes from the particle positions (geometry, independent of the contact
// code), the force from the engine's total force on the particle, the contact time from the two
// zero crossings of the overlap, linearly interpolated between steps (exact on entry, where the
// particles move at constant speed; O(dt^2 delta'') on exit, where the Hertz force ~ delta^(3/2)
// vanishes). dt = t_c / 200: velocity Verlet on a contact of 200 steps has a relative error of
// order (pi dt / t_c)^2 ~ 2.5e-4 in the extrema and duration, and sampling the peak at discrete
// steps misses it by at most about (pi / 200)^2 / 8 ~ 3e-5, so 0.5 % on the peaks and 1 % on the
// contact time leave a wide margin while still catching a wrong E*, R* or m* (a factor 2 in any of
// them moves delta_max by 15 % or more).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "support/scene.hpp"

namespace sg::test {
namespace {

constexpr double kPi = std::numbers::pi;

double sphere_mass(double rho, double R) {
  return rho * 4.0 / 3.0 * kPi * R * R * R;
}

double e_star(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

struct Analytic {
  double delta_max = 0.0;  // m
  double F_max = 0.0;      // N
  double t_c = 0.0;        // s
};

Analytic hertz_analytic(double E_s, double R_s, double m_s, double v) {
  Analytic a;
  a.delta_max = std::pow(15.0 * m_s * v * v / (16.0 * E_s * std::sqrt(R_s)), 0.4);
  a.F_max = 4.0 / 3.0 * E_s * std::sqrt(R_s) * std::pow(a.delta_max, 1.5);
  a.t_c = 2.94328 * a.delta_max / v;
  return a;
}

struct Measured {
  double delta_max = 0.0;            // largest overlap seen (m)
  double F_max = 0.0;                // largest |force| on particle 0 (N)
  double t_in = -1.0, t_out = -1.0;  // interpolated start and end of the contact (s)
  double t_c() const { return t_out - t_in; }
};

// Steps sim until the contact has ended (plus a few steps), tracking overlap and force.
// overlap(sim) gives the current geometric overlap of the pair.
template <class Overlap>
Measured run_impact(Sim& sim, Overlap overlap, int64_t max_steps) {
  Measured m;
  double prev = overlap(sim);
  double t_prev = sim.state.time;
  int after = 0;
  for (int64_t s = 0; s < max_steps; ++s) {
    sim.run(1);
    const double d = overlap(sim);
    const double t = sim.state.time;
    if (prev <= 0.0 && d > 0.0 && m.t_in < 0.0)
      m.t_in = t_prev + (t - t_prev) * (-prev) / (d - prev);
    if (prev > 0.0 && d <= 0.0 && m.t_out < 0.0)
      m.t_out = t_prev + (t - t_prev) * prev / (prev - d);
    m.delta_max = std::max(m.delta_max, d);
    m.F_max = std::max(m.F_max, norm(sim.state.particles.f[0]));
    prev = d;
    t_prev = t;
    if (m.t_out >= 0.0 && ++after > 5) break;
  }
  return m;
}

void report(const char* name, const Measured& m, const Analytic& a) {
  std::printf("[ %s ] delta_max err %.3e, F_max err %.3e, t_c err %.3e (relative)\n", name,
              m.delta_max / a.delta_max - 1.0, m.F_max / a.F_max - 1.0, m.t_c() / a.t_c - 1.0);
}

// Two spheres of one material approach along x with velocities v1 (> 0) and -v2.
struct PairCase {
  Material mat;
  double R1, R2, v1, v2;
};

struct PairOutcome {
  Measured m;
  Analytic a;
  double m1, m2;
  double u1, u2;  // x velocities after the impact (m/s)
};

PairOutcome run_pair(const PairCase& c) {
  PairOutcome o;
  o.m1 = sphere_mass(c.mat.density, c.R1);
  o.m2 = sphere_mass(c.mat.density, c.R2);
  const double v = c.v1 + c.v2;
  o.a = hertz_analytic(e_star(c.mat, c.mat), c.R1 * c.R2 / (c.R1 + c.R2),
                       o.m1 * o.m2 / (o.m1 + o.m2), v);
  const double dt = o.a.t_c / 200.0;
  const double gap = 20.0 * v * dt;  // 20 free steps before the contact
  Sim sim;
  const int mt = sim.add_material(c.mat);
  sim.set_interactions({interaction(mt, mt, 1.0)});
  sim.add_particle(mt, c.R1, {-c.R1 - 0.5 * gap, 0.0, 0.0}, {c.v1, 0.0, 0.0});
  sim.add_particle(mt, c.R2, {c.R2 + 0.5 * gap, 0.0, 0.0}, {-c.v2, 0.0, 0.0});
  sim.dt_override = dt;
  sim.init();
  const double R_sum = c.R1 + c.R2;
  o.m = run_impact(
      sim,
      [R_sum](const Sim& s) {
        return R_sum - norm(s.state.particles.x[0] - s.state.particles.x[1]);
      },
      1000);
  o.u1 = sim.state.particles.v[0].x;
  o.u2 = sim.state.particles.v[1].x;
  return o;
}

TEST(HertzImpact, EqualSpheres) {
  const PairCase c{alumina(), 1.29e-4, 1.29e-4, 0.05, 0.05};
  const PairOutcome o = run_pair(c);
  report("equal spheres", o.m, o.a);
  ASSERT_GT(o.m.t_in, 0.0);
  ASSERT_GT(o.m.t_out, o.m.t_in);
  EXPECT_NEAR(o.m.delta_max / o.a.delta_max, 1.0, 5e-3);  // 0.5 %: see the header
  EXPECT_NEAR(o.m.F_max / o.a.F_max, 1.0, 5e-3);          // 0.5 %
  EXPECT_NEAR(o.m.t_c() / o.a.t_c, 1.0, 1e-2);            // 1 %
  // e = 1 with equal masses: the velocities are exchanged. Verlet returns the energy of a
  // smooth contact to O((dt/t_c)^2) ~ 1e-4 relative; 1e-3 of the closing speed is the bound.
  const double v = c.v1 + c.v2;
  std::printf("[ equal spheres ] rebound velocity err %.3e, %.3e (of v)\n", (o.u1 + c.v2) / v,
              (o.u2 - c.v1) / v);
  EXPECT_NEAR(o.u1, -c.v2, 1e-3 * v);
  EXPECT_NEAR(o.u2, c.v1, 1e-3 * v);
}

TEST(HertzImpact, UnequalSpheresRadiusRatio2) {
  const PairCase c{alumina(), 2.0 * 1.29e-4, 1.29e-4, 0.03, 0.07};
  const PairOutcome o = run_pair(c);
  report("unequal spheres R1 = 2 R2", o.m, o.a);
  ASSERT_GT(o.m.t_in, 0.0);
  ASSERT_GT(o.m.t_out, o.m.t_in);
  EXPECT_NEAR(o.m.delta_max / o.a.delta_max, 1.0, 5e-3);  // 0.5 %: see the header
  EXPECT_NEAR(o.m.F_max / o.a.F_max, 1.0, 5e-3);          // 0.5 %
  EXPECT_NEAR(o.m.t_c() / o.a.t_c, 1.0, 1e-2);            // 1 %
  // e = 1: 1D elastic collision, u1 = ((m1 - m2) v1 + 2 m2 v2')/(m1 + m2) with v2' = -v2, and
  // symmetrically for u2; 1e-3 of the closing speed as for equal spheres.
  const double M = o.m1 + o.m2;
  const double u1 = ((o.m1 - o.m2) * c.v1 - 2.0 * o.m2 * c.v2) / M;
  const double u2 = (2.0 * o.m1 * c.v1 + (o.m1 - o.m2) * c.v2) / M;
  const double v = c.v1 + c.v2;
  std::printf("[ unequal spheres ] rebound velocity err %.3e, %.3e (of v)\n", (o.u1 - u1) / v,
              (o.u2 - u2) / v);
  EXPECT_NEAR(o.u1, u1, 1e-3 * v);
  EXPECT_NEAR(o.u2, u2, 1e-3 * v);
}

// A sphere hits a fixed plane wall of another material: E* mixes both materials, R* = R, m* = m.
TEST(HertzImpact, SphereOnWall) {
  const Material ball = alumina();
  const Material wall{"stiffer wall", 7800.0, 1.0e8, 0.25};
  const double R = 1.29e-4, v = 0.1;
  const double m = sphere_mass(ball.density, R);
  const Analytic a = hertz_analytic(e_star(ball, wall), R, m, v);
  const double dt = a.t_c / 200.0;
  Sim sim;
  const int mb = sim.add_material(ball);
  const int mw = sim.add_material(wall);
  sim.set_interactions({interaction(mb, mb, 1.0), interaction(mb, mw, 1.0)});
  sim.add_plane(mw, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0});
  sim.add_particle(mb, R, {R + 20.0 * v * dt, 0.0, 0.0}, {-v, 0.0, 0.0});
  sim.dt_override = dt;
  sim.init();
  const Measured ms = run_impact(
      sim, [R](const Sim& s) { return R - s.state.particles.x[0].x; }, 1000);
  report("sphere on plane wall", ms, a);
  ASSERT_GT(ms.t_in, 0.0);
  ASSERT_GT(ms.t_out, ms.t_in);
  EXPECT_NEAR(ms.delta_max / a.delta_max, 1.0, 5e-3);  // 0.5 %: see the header
  EXPECT_NEAR(ms.F_max / a.F_max, 1.0, 5e-3);          // 0.5 %
  EXPECT_NEAR(ms.t_c() / a.t_c, 1.0, 1e-2);            // 1 %
  // e = 1: the sphere rebounds at v; 1e-3 v as for the pairs
  std::printf("[ sphere on plane wall ] rebound velocity err %.3e (of v)\n",
              sim.state.particles.v[0].x / v - 1.0);
  EXPECT_NEAR(sim.state.particles.v[0].x, v, 1e-3 * v);
}

}  // namespace
}  // namespace sg::test
