// Constant adhesion, Eq. (1) of the reference paper (shared/reference, contact-models.md):
//   F_adh = f_adh g min(m_1, m_2)  while the surface gap s <= delta_adh, else 0,
// attractive along the normal; against a wall the particle's own mass. g is |case gravity| or
// 9.80665 m/s^2 (InteractionDef::adhesion_gravity_earth).
//
// Scenes: alumina spheres (Table 1 of the paper: rho = 3827 kg/m^3, E = 2e7 Pa, nu = 0.3) of
// radius 1 mm, restitution kRestitution, dt = 0.2 T_R (Sim default). Every check compares with an
// analytic value; each tolerance is stated beside its assertion with the reason for its size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/scene.hpp"

namespace sg::test {
namespace {

constexpr double kR = 1.0e-3;       // sphere radius (m)
constexpr double kG = 9.81;         // case gravity magnitude (m/s^2), != kG0 on purpose
constexpr double kDeltaAdh = 1e-8;  // 10 nm, the value of the reference paper (m)
// Restitution of every pair: strong damping (gamma_n = 1.335, damping ratio gamma_n / 2 = 0.67 of
// the linearised contact, amplitude falling by e^-5.6 per period), so that a contact settles to
// rounding level well within kSettlePeriods natural periods.
constexpr double kRestitution = 0.2;
constexpr double kSettlePeriods = 20.0;

InteractionDef adhesive(int a, int b, double f_adh, double delta_adh, bool earth = false,
                        double mu = 0.0) {
  InteractionDef d = interaction(a, b, kRestitution, mu);
  d.adhesion = contact::AdhesionModel::constant;
  d.adhesion_params.f_adh = f_adh;
  d.adhesion_distance = delta_adh;
  d.adhesion_gravity_earth = earth;
  return d;
}

// Overlap at which the Hertz force (4/3) E* sqrt(R*) delta^1.5 equals F.
double hertz_overlap(double E_star, double R_star, double F) {
  return std::pow(F / ((4.0 / 3.0) * E_star * std::sqrt(R_star)), 2.0 / 3.0);
}

// Index of the contact (i, j) in the current list, or -1.
int find_contact(const State& s, int i, int j) {
  for (size_t k = 0; k < s.contacts.size(); ++k)
    if (s.contacts.i[k] == i && s.contacts.j[k] == j) return static_cast<int>(k);
  return -1;
}

// One sphere touching a horizontal plane at z = 0 (delta = 0, at rest).
//   ceiling: normal -z, sphere below (centre at -R); floor: normal +z, sphere above (centre at R).
struct PlaneScene {
  Sim sim;
  int mat = -1;
  PlaneScene(bool ceiling, double f_adh, double delta_adh, Vec3 gravity, bool earth = false) {
    mat = sim.add_material(alumina());
    sim.model.gravity = gravity;
    sim.set_interactions({adhesive(mat, mat, f_adh, delta_adh, earth)});
    const double side = ceiling ? -1.0 : 1.0;
    sim.add_plane(mat, {0, 0, 0}, {0, 0, side});
    sim.add_particle(mat, kR, {0, 0, side * kR});
    sim.init();
  }
  double mass() const { return sim.state.particles.mass[0]; }
  double E_star() const { return sim.model.pair(mat, mat).E_star; }
};

// (1a) Under a ceiling with f_adh = 1.5 the sphere stays: it settles where the Hertz force
// balances the net pull, F_e(delta) = (f_adh - 1) m g.
TEST(Adhesion, CeilingHoldsWhenAdhesionExceedsWeight) {
  const double f_adh = 1.5;
  PlaneScene sc(true, f_adh, kDeltaAdh, {0, 0, -kG});
  Sim& sim = sc.sim;
  const double m = sc.mass();
  const double delta_eq = hertz_overlap(sc.E_star(), kR, (f_adh - 1.0) * m * kG);
  // natural period of the linearised contact at the equilibrium: 2 pi sqrt(m / (2 E* a))
  const double S_n = 2.0 * sc.E_star() * std::sqrt(kR * delta_eq);
  const double period = 2.0 * M_PI * std::sqrt(m / S_n);
  const int64_t n_steps = static_cast<int64_t>(kSettlePeriods * period / sim.model.dt);
  double z_min = 0.0;
  for (int64_t s = 0; s < n_steps; ++s) {
    sim.run(1);
    z_min = std::min(z_min, sim.state.particles.x[0].z);
  }
  const int k = find_contact(sim.state, 0, -1);
  ASSERT_GE(k, 0);
  const double delta = sim.state.contacts.delta[k];
  // Tolerance 1e-9 relative: the oscillation has decayed by ~e^-110 after kSettlePeriods, so
  // what is left is the rounding of delta = R + z (ulp(1e-3 m) / delta_eq ~ 1e-12).
  EXPECT_NEAR(delta / delta_eq, 1.0, 1e-9) << "delta = " << delta << ", delta_eq = " << delta_eq;
  // It never left: the lowest point stays within the adhesion range of the ceiling (the start,
  // z = -R, is the lowest a damped motion from rest can reach).
  EXPECT_GE(z_min, -kR - kDeltaAdh);
  // net normal force on the sphere: F_c - F_adh = (f - 1) m g - f m g = -m g, i.e. +m g upward
  // along n = -z; 1e-9 relative as for delta (F_e ~ delta^1.5).
  EXPECT_NEAR(sim.state.contacts.F_normal[k] / (-m * kG), 1.0, 1e-9);
  // At rest: |v| < 1e-12 m/s. What remains is the rounding limit cycle: the position quantum
  // ulp(1e-3 m) ~ 2e-19 m times the contact frequency ~5e3 1/s gives ~1e-15 m/s; 1e-12 m/s is
  // still 1e-10 of the speed g T the sphere would gain in one contact period T if it fell.
  EXPECT_LT(norm(sim.state.particles.v[0]), 1e-12);
}

// (1b) Under a ceiling with f_adh = 0.5 the sphere falls. While the gap is <= delta_adh the net
// acceleration is (1 - f_adh) g downward; beyond it, free fall at g. The force must follow Eq. (1)
// exactly at every step, and z(t) the piecewise-parabolic analytic solution.
TEST(Adhesion, CeilingReleasesWhenAdhesionBelowWeight) {
  const double f_adh = 0.5;
  const double delta_adh = 1.0e-5;  // 1 % of R so that the adhesive phase lasts ~130 steps (m)
  PlaneScene sc(true, f_adh, delta_adh, {0, 0, -kG});
  Sim& sim = sc.sim;
  const Particles& p = sim.state.particles;
  const double m = sc.mass();
  const double dt = sim.model.dt;
  const double a1 = (1.0 - f_adh) * kG;               // downward acceleration while adhering
  const double t1 = std::sqrt(2.0 * delta_adh / a1);  // time the gap reaches delta_adh (s)
  const double v1 = a1 * t1;
  auto z_exact = [&](double t) {
    if (t <= t1) return -kR - 0.5 * a1 * t * t;
    const double u = t - t1;
    return -kR - delta_adh - v1 * u - 0.5 * kG * u * u;
  };
  const double t_end = 0.02;  // s; the sphere falls ~2 mm
  const int64_t n_steps = static_cast<int64_t>(t_end / dt);
  double worst_z = 0.0, worst_f = 0.0;
  int64_t last_adhering = -1;
  for (int64_t s = 0; s < n_steps; ++s) {
    const double gap = -kR - p.x[0].z;  // surface gap to the ceiling (m)
    // Eq. (1) against the wall, with the gap of this evaluation: exact up to rounding
    const double fz_expected = -m * kG + (gap <= delta_adh ? f_adh * kG * m : 0.0);
    worst_f = std::max(worst_f, std::fabs(p.f[0].z - fz_expected) / (m * kG));
    if (gap <= delta_adh) last_adhering = s;
    const double t = sim.state.time;
    worst_z = std::max(worst_z, std::fabs(p.x[0].z - z_exact(t)) / (f_adh * kG * dt * (t + dt)));
    sim.run(1);
  }
  // Force law: 1e-14 of m g (a couple of roundings of m g and f g m).
  EXPECT_LT(worst_f, 1e-14);
  EXPECT_EQ(p.f[0].x, 0.0);
  EXPECT_EQ(p.f[0].y, 0.0);
  // Position: velocity Verlet is exact for a constant force, so the only error is that the
  // adhesion switches off at a step, not at t1: the impulse differs by at most f g dt / 2, hence
  // |z - z_exact| <= f g dt (t + dt) (a factor 2 margin on the displacement).
  EXPECT_LT(worst_z, 1.0);
  // The adhesive phase lasted t1 to within a step, and the sphere really fell.
  EXPECT_NEAR(static_cast<double>(last_adhering) * dt, t1, 1.01 * dt);
  EXPECT_NEAR(p.x[0].z, z_exact(sim.state.time), f_adh * kG * dt * (sim.state.time + dt));
  EXPECT_LT(p.x[0].z, -kR - 1.0e-3);
}

// (2) On a floor the sphere settles where F_e(delta) = (1 + f_adh) m g, for several f_adh.
TEST(Adhesion, FloorEquilibriumOverlap) {
  for (double f_adh : {0.0, 0.5, 2.0, 10.0}) {
    PlaneScene sc(false, f_adh, kDeltaAdh, {0, 0, -kG});
    Sim& sim = sc.sim;
    const double m = sc.mass();
    const double delta_eq = hertz_overlap(sc.E_star(), kR, (1.0 + f_adh) * m * kG);
    const double S_n = 2.0 * sc.E_star() * std::sqrt(kR * delta_eq);
    const double period = 2.0 * M_PI * std::sqrt(m / S_n);
    sim.run(static_cast<int64_t>(kSettlePeriods * period / sim.model.dt));
    const int k = find_contact(sim.state, 0, -1);
    ASSERT_GE(k, 0);
    const double delta = sim.state.contacts.delta[k];
    // 1e-9 relative, as in the ceiling test: the residual is the rounding of delta = R - z.
    EXPECT_NEAR(delta / delta_eq, 1.0, 1e-9) << "f_adh = " << f_adh;
    // (4/3) E* sqrt(R) delta^1.5 against (1 + f) m g directly: 1.5e-9 relative (F ~ delta^1.5)
    const double F_e = (4.0 / 3.0) * sc.E_star() * std::sqrt(kR) * std::pow(delta, 1.5);
    EXPECT_NEAR(F_e / ((1.0 + f_adh) * m * kG), 1.0, 1.5e-9) << "f_adh = " << f_adh;
    // The net normal force on the sphere balances its weight alone: F_c - F_adh = m g.
    EXPECT_NEAR(sim.state.contacts.F_normal[k] / (m * kG), 1.0, 1.5e-9) << "f_adh = " << f_adh;
  }
}

// Two spheres of radii R and 2 R (mass ratio 8), zero case gravity, adhesion g = 9.80665
// (`earth`), starting at rest at a gap below delta_adh. The skin is tiny, so the pair is in the
// list only because the search reaches delta_adh past contact.
struct PairScene {
  Sim sim;
  int mat = -1;
  static constexpr double R1 = kR, R2 = 2.0 * kR;
  PairScene(double f_adh, double delta_adh, double gap, bool earth, Vec3 gravity = {},
            double mu = 0.0, Vec3 v1 = {}, Vec3 w1 = {}) {
    mat = sim.add_material(alumina());
    sim.model.gravity = gravity;
    sim.set_interactions({adhesive(mat, mat, f_adh, delta_adh, earth, mu)});
    sim.model.skin = 1e-3 * delta_adh;
    sim.add_particle(mat, R1, {0, 0, 0}, v1, w1);
    sim.add_particle(mat, R2, {R1 + R2 + gap, 0, 0});
    sim.init();
  }
  double m1() const { return sim.state.particles.mass[0]; }
  double m2() const { return sim.state.particles.mass[1]; }
  double E_star() const { return sim.model.pair(mat, mat).E_star; }
};

// (3) The min-mass rule, momentum conservation and the search at a positive gap.
TEST(Adhesion, PairForceUsesSmallerMass) {
  const double f_adh = 1.0;
  const double delta_adh = 1.0e-5;  // 1 % of R1 (m)
  const double gap0 = 0.5 * delta_adh;
  PairScene sc(f_adh, delta_adh, gap0, true);
  Sim& sim = sc.sim;
  const Particles& p = sim.state.particles;
  const double m1 = sc.m1(), m2 = sc.m2();
  ASSERT_NEAR(m2 / m1, 8.0, 1e-14);
  const double F = f_adh * kG0 * m1;  // Eq. (1) with min(m1, m2) = m1 (N)

  // At the start: a candidate at a gap of 5 um although the skin is 10 nm, with the force of
  // Eq. (1) on both spheres, equal and opposite (exact up to one rounding: 1e-15 relative).
  ASSERT_EQ(sim.state.contacts.size(), 1u);
  EXPECT_EQ(sim.state.contacts.i[0], 0);
  EXPECT_EQ(sim.state.contacts.j[0], 1);
  EXPECT_NEAR(sim.state.contacts.delta[0], -gap0, 1e-12 * kR);
  EXPECT_NEAR(sim.state.contacts.F_normal[0] / -F, 1.0, 1e-15);
  EXPECT_NEAR(p.f[0].x / F, 1.0, 1e-15);   // sphere 0 pulled towards +x
  EXPECT_NEAR(p.f[1].x / -F, 1.0, 1e-15);  // sphere 1 towards -x
  EXPECT_EQ(p.f[0].y, 0.0);
  EXPECT_EQ(p.f[0].z, 0.0);

  // Approach and settle. Relative acceleration F (1/m1 + 1/m2); closing time sqrt(2 gap0 / a).
  const double a_rel = F * (1.0 / m1 + 1.0 / m2);
  const double t_close = std::sqrt(2.0 * gap0 / a_rel);
  const double m_star = m1 * m2 / (m1 + m2);
  const double R_star = PairScene::R1 * PairScene::R2 / (PairScene::R1 + PairScene::R2);
  const double delta_eq = hertz_overlap(sc.E_star(), R_star, F);
  const double S_n = 2.0 * sc.E_star() * std::sqrt(R_star * delta_eq);
  const double period = 2.0 * M_PI * std::sqrt(m_star / S_n);
  const int64_t n_steps = static_cast<int64_t>((t_close + kSettlePeriods * period) / sim.model.dt);
  const double v_scale = a_rel * t_close;  // closing speed at contact (m/s)
  double worst_p = 0.0, worst_v = 0.0;
  int n_gap_steps = 0;
  bool touched = false;
  for (int64_t s = 0; s < n_steps; ++s) {
    sim.run(1);
    const Vec3 P = m1 * p.v[0] + m2 * p.v[1];
    worst_p = std::max(worst_p, norm(P) / (m1 * v_scale));
    // Until the first touch (the last force evaluation was at a gap), the force stays f g m1, not
    // f g m2 or f g m*: F_normal exactly, and the velocities are those of a constant force,
    // v1 = F t / m1, v2 = -F t / m2 (velocity Verlet is exact for it; 1e-12 of rounding).
    ASSERT_EQ(sim.state.contacts.size(), 1u);
    touched = touched || sim.state.contacts.delta[0] > 0.0;
    if (!touched) {
      EXPECT_NEAR(sim.state.contacts.F_normal[0] / -F, 1.0, 1e-15);
      const double t = sim.state.time;
      worst_v = std::max(worst_v, std::fabs(p.v[0].x - F * t / m1) / (F * t / m1));
      worst_v = std::max(worst_v, std::fabs(p.v[1].x + F * t / m2) / (F * t / m2));
      ++n_gap_steps;
    }
  }
  // the gap phase lasted t_close to within a step (here ~60 steps)
  EXPECT_NEAR(n_gap_steps * sim.model.dt, t_close, 1.01 * sim.model.dt);
  EXPECT_LT(worst_v, 1e-12);
  // Momentum starts at zero and the pair forces are applied as +f / -f of one value, so only
  // the rounding of m v is left: 1e-12 of m1 v_scale, as the brief asks.
  EXPECT_LT(worst_p, 1e-12);

  // Equilibrium: (4/3) E* sqrt(R*) delta^1.5 = f g min(m1, m2); 1e-9 relative as for the walls.
  ASSERT_EQ(sim.state.contacts.size(), 1u);
  const double delta = sim.state.contacts.delta[0];
  EXPECT_NEAR(delta / delta_eq, 1.0, 1e-9) << "delta = " << delta << ", delta_eq = " << delta_eq;
  // For contrast: with m* in place of min(m1, m2) the overlap would be (8/9)^(2/3) = 0.924 of
  // delta_eq, far outside the tolerance (with max(m1, m2) it would be 4 times delta_eq).
  EXPECT_GT(std::fabs(delta - hertz_overlap(sc.E_star(), R_star, F * m_star / m1)),
            0.05 * delta_eq);
  // The pair's centre of mass has not moved: m1 x1 + m2 x2 conserved, 1e-12 of m1 R1 (rounding).
  const double com0 = m2 * (PairScene::R1 + PairScene::R2 + gap0);
  EXPECT_NEAR((m1 * p.x[0].x + m2 * p.x[1].x - com0) / (m1 * kR), 0.0, 1e-12);
}

// (4) The g of Eq. (1): `case` takes |gravity| of the case, `earth` 9.80665 m/s^2.
TEST(Adhesion, GravityOptionCaseVsEarth) {
  const double g_moon = 1.62;  // m/s^2
  const double f_adh = 2.0;
  for (bool earth : {false, true}) {
    PlaneScene sc(false, f_adh, kDeltaAdh, {0, 0, -g_moon}, earth);
    Sim& sim = sc.sim;
    const double g_adh = earth ? kG0 : g_moon;
    EXPECT_EQ(sim.model.pair(sc.mat, sc.mat).g_adh, g_adh);  // exact: a copy (sqrt(g^2) = g)
    const double m = sc.mass();
    // contact force on the floor: weight plus adhesion, m (g_case + f g_adh)
    const double F_eq = m * (g_moon + f_adh * g_adh);
    const double delta_eq = hertz_overlap(sc.E_star(), kR, F_eq);
    const double S_n = 2.0 * sc.E_star() * std::sqrt(kR * delta_eq);
    const double period = 2.0 * M_PI * std::sqrt(m / S_n);
    // initial force: gravity plus Eq. (1), exact up to rounding (1e-15 relative)
    EXPECT_NEAR(sim.state.particles.f[0].z / -F_eq, 1.0, 1e-15) << "earth = " << earth;
    sim.run(static_cast<int64_t>(kSettlePeriods * period / sim.model.dt));
    const int k = find_contact(sim.state, 0, -1);
    ASSERT_GE(k, 0);
    // 1e-9 relative, as in FloorEquilibriumOverlap
    EXPECT_NEAR(sim.state.contacts.delta[k] / delta_eq, 1.0, 1e-9) << "earth = " << earth;
  }
  // Zero case gravity with `case`: g = 0, so no adhesion at all. A pair at a gap of
  // delta_adh / 2 feels no force and does not move (exactly); with `earth` it attracts.
  for (bool earth : {false, true}) {
    PairScene sc(1.0, 1e-5, 0.5e-5, earth);
    Sim& sim = sc.sim;
    EXPECT_EQ(sim.model.pair(sc.mat, sc.mat).g_adh, earth ? kG0 : 0.0);
    sim.run(20);
    const double moved = PairScene::R1 + PairScene::R2 + 0.5e-5 - sim.state.particles.x[1].x +
                         sim.state.particles.x[0].x;
    if (earth) {
      // closing by a_rel t^2 / 2 (Verlet is exact for the constant force): 1e-9 relative
      const double m1 = sc.m1(), m2 = sc.m2();
      const double a_rel = kG0 * m1 * (1.0 / m1 + 1.0 / m2);
      const double t = sim.state.time;
      EXPECT_NEAR(moved / (0.5 * a_rel * t * t), 1.0, 1e-9);
    } else {
      EXPECT_EQ(moved, 0.0);
      EXPECT_EQ(norm(sim.state.particles.v[0]), 0.0);
    }
  }
}

// (5) Adhesion gives no friction. A sphere under a ceiling with f_adh = 1 exactly and
// g = |gravity| hangs at a gap of delta_adh / 2: adhesion balances the weight, there is no
// overlap, and it slides and spins freely although mu = 0.5 and Type C rolling are set.
TEST(Adhesion, NoFrictionWithoutOverlap) {
  const double delta_adh = 1.0e-5;  // m
  const Vec3 v0{0.1, 0.05, 0.0};    // m/s, along the ceiling
  const Vec3 w0{3.0, -2.0, 5.0};    // rad/s
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, -kG};
  InteractionDef d = adhesive(mat, mat, 1.0, delta_adh, false, 0.5);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.3;
  sim.set_interactions({d});
  sim.add_plane(mat, {0, 0, 0}, {0, 0, -1});
  const double z0 = -kR - 0.5 * delta_adh;
  sim.add_particle(mat, kR, {0, 0, z0}, v0, w0);
  sim.init();
  const Particles& p = sim.state.particles;
  const int64_t n_steps = 2000;  // 0.03 s; the sphere slides 3 mm along the ceiling
  for (int64_t s = 0; s <= n_steps; ++s) {
    const int k = find_contact(sim.state, 0, -1);
    ASSERT_GE(k, 0) << "step " << s;
    ASSERT_LT(sim.state.contacts.delta[k], 0.0);  // a gap: held by adhesion only
    // no tangential force, no torque, and the net force is zero: f g m - m g, both one product
    // of the same doubles, cancel exactly
    ASSERT_EQ(sim.state.contacts.F_t[k], 0.0) << "step " << s;
    ASSERT_EQ(norm(p.torque[0]), 0.0) << "step " << s;
    ASSERT_LE(norm(p.f[0]), 1e-15 * p.mass[0] * kG) << "step " << s;
    if (s < n_steps) sim.run(1);
  }
  // free sliding: velocity and spin unchanged, position advanced by v0 t (1e-12 relative,
  // accumulated rounding of x += dt v over 2000 steps)
  EXPECT_EQ(p.v[0].x, v0.x);
  EXPECT_EQ(p.v[0].y, v0.y);
  EXPECT_EQ(p.w[0].x, w0.x);
  EXPECT_EQ(p.w[0].y, w0.y);
  EXPECT_EQ(p.w[0].z, w0.z);
  EXPECT_NEAR(p.x[0].x / (v0.x * sim.state.time), 1.0, 1e-12);
  EXPECT_NEAR(p.x[0].y / (v0.y * sim.state.time), 1.0, 1e-12);
  EXPECT_NEAR(p.x[0].z, z0, 1e-15);

  // A particle pair at a gap with a tangential relative velocity and spin, zero gravity and
  // `earth` adhesion: the first evaluations give a purely normal force (F_t = 0, no torque).
  PairScene ps(1.0, delta_adh, 0.5 * delta_adh, true, {}, 0.5, {0.0, 0.2, -0.1}, {4.0, 1.0, 2.0});
  for (int s = 0; s < 5; ++s) {
    ASSERT_EQ(ps.sim.state.contacts.size(), 1u);
    ASSERT_LT(ps.sim.state.contacts.delta[0], 0.0);
    EXPECT_EQ(ps.sim.state.contacts.F_t[0], 0.0);
    // the force on sphere 0 is along the line of centres: |f x n| <= 1e-14 |f| (rounding of n)
    const Vec3 f0 = ps.sim.state.particles.f[0];
    const Vec3 d01 = ps.sim.state.particles.x[1] - ps.sim.state.particles.x[0];
    EXPECT_LE(norm(cross(f0, d01 / norm(d01))), 1e-14 * norm(f0)) << "step " << s;
    EXPECT_EQ(norm(ps.sim.state.particles.torque[0]), 0.0);
    EXPECT_EQ(norm(ps.sim.state.particles.torque[1]), 0.0);
    ps.sim.run(1);
  }
}

// (5, continued) With overlap, the friction limit uses the repulsive force F_c only, not
// F_c + F_adh. A sphere hanging under a ceiling (f_adh = 1.5, so F_c = (f - 1) m g = m g / 2) is
// launched along it at v0 without spin: it slides with deceleration mu (f - 1) g (an engine that
// added adhesion to the normal load would give mu (2 f - 1) g, four times more) until it rolls at
// (5/7) v0 (angular momentum about the contact point), after t_r = 2 v0 / (7 mu (f - 1) g).
TEST(Adhesion, FrictionLimitExcludesAdhesion) {
  const double f_adh = 1.5, mu = 0.3, v0 = 0.05;
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, -kG};
  sim.set_interactions({adhesive(mat, mat, f_adh, kDeltaAdh, false, mu)});
  sim.add_plane(mat, {0, 0, 0}, {0, 0, -1});
  sim.add_particle(mat, kR, {0, 0, -kR});
  sim.init();
  Particles& p = sim.state.particles;
  const double m = p.mass[0];
  const double E_star = sim.model.pair(mat, mat).E_star;
  const double delta_eq = hertz_overlap(E_star, kR, (f_adh - 1.0) * m * kG);
  const double period = 2.0 * M_PI * std::sqrt(m / (2.0 * E_star * std::sqrt(kR * delta_eq)));
  sim.run(static_cast<int64_t>(kSettlePeriods * period / sim.model.dt));  // hang at rest
  p.v[0] = {v0, 0, 0};
  const double a_slide = mu * (f_adh - 1.0) * kG;
  const double t_r = 2.0 * v0 / (7.0 * a_slide);
  const double t0 = sim.state.time;
  sim.run(static_cast<int64_t>(0.5 * t_r / sim.model.dt));
  const double t = sim.state.time - t0;
  // Sliding: tolerance 1 % of the speed lost, a t (the tangential spring takes a few steps to
  // reach the Coulomb limit at the start; F_c itself is constant to 1e-9).
  EXPECT_NEAR(p.v[0].x, v0 - a_slide * t, 0.01 * a_slide * t);
  // it is still sliding, and the spin grew as (5/2) a t / R (torque R mu F_c, I = 2/5 m R^2),
  // with the sign of rolling under a ceiling (w_y = -v / R when rolling): 1 % as above
  EXPECT_NEAR(p.w[0].y, -2.5 * a_slide * t / kR, 0.025 * a_slide * t / kR);
  sim.run(static_cast<int64_t>(1.5 * t_r / sim.model.dt));
  // Rolling at (5/7) v0 with w_y = -v / R. Tolerance 1e-3 of v0: the tangential spring keeps a
  // small damped elastic oscillation once the slip stops.
  EXPECT_NEAR(p.v[0].x, 5.0 / 7.0 * v0, 1e-3 * v0);
  EXPECT_NEAR(p.w[0].y * kR, -5.0 / 7.0 * v0, 1e-3 * v0);
  // still hanging at the equilibrium overlap: the tangential law does not feed back on F_c, so
  // 1e-9 relative as in CeilingHoldsWhenAdhesionExceedsWeight
  const int k = find_contact(sim.state, 0, -1);
  ASSERT_GE(k, 0);
  EXPECT_NEAR(sim.state.contacts.delta[k] / delta_eq, 1.0, 1e-9);
}

}  // namespace
}  // namespace sg::test
