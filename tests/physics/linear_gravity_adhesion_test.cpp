// Gravity-dependent adhesion `adhesion: {model: linear_gravity, a, b, reference_mass}`:
//   F_adh = (a G + b) [min(m1, m2) / m_ref]  while the gap s <= delta_adh, else 0,
// with G = g / 9.80665 the local gravity in g0: |gravity| in uniform gravity, the local
// artificial gravity at the contact point in the centrifuge frame (contact/adhesion.hpp).
// Checked against its analytic force: at a gap (no Hertz force: the contact force is the law
// itself, to rounding), at equilibrium on a floor (Hertz balances weight + law), and in the
// centrifuge against a sphere held under the rotor's inner wall by the law at its local G.
//
// Scenes: alumina spheres (rho = 3827 kg/m^3, E = 20 MPa, nu = 0.3), R = 1 mm, dt = 0.2 T_R,
// a = 7.31 uN and b = 0.09 uN (the reference's Eq. 4) unless stated.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"
#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

constexpr double kR = 1.0e-3;
constexpr double kG0 = 9.80665;
constexpr double kA = 7.31e-6, kB = 0.09e-6;  // N

InteractionDef linear(int mat, double a, double b, double m_ref, double delta_adh, double e = 0.2,
                      double mu = 0.0) {
  InteractionDef d = interaction(mat, mat, e, mu);
  d.adhesion = contact::AdhesionModel::linear_gravity;
  d.adhesion_params.a_adh = a;
  d.adhesion_params.b_adh = b;
  d.adhesion_params.m_ref_adh = m_ref;
  d.adhesion_distance = delta_adh;
  return d;
}

int find_contact(const State& s, int i, int j) {
  for (size_t k = 0; k < s.contacts.size(); ++k)
    if (s.contacts.i[k] == i && s.contacts.j[k] == j) return static_cast<int>(k);
  return -1;
}

// Two spheres, R and 2 R (masses m1 and 8 m1), at rest at a gap below delta_adh: the only force
// between them is the law, on both, equal and opposite.
TEST(LinearGravityAdhesion, PairForceIsTheLawAtTheLocalG) {
  const double delta_adh = 1e-5, gap = 0.5e-5;
  for (double g : {0.0, 1.62, 3.71, 9.80665, 20.0}) {
    for (double m_ref : {0.0, 1.0e-6}) {
      Sim sim;
      const int mat = sim.add_material(alumina());
      sim.model.gravity = {0, 0, -g};
      sim.set_interactions({linear(mat, kA, kB, m_ref, delta_adh)});
      sim.model.skin = 1e-3 * delta_adh;
      sim.add_particle(mat, kR, {0, 0, 0});
      sim.add_particle(mat, 2 * kR, {3 * kR + gap, 0, 0});
      sim.init();
      const double m1 = sim.state.particles.mass[0];
      const double F = (kA * g / kG0 + kB) * (m_ref > 0 ? m1 / m_ref : 1.0);
      ASSERT_EQ(sim.state.contacts.size(), 1u);
      // exact to one rounding of each product (1e-15 relative)
      EXPECT_NEAR(sim.state.contacts.F_normal[0] / -F, 1.0, 1e-15) << "g = " << g;
      EXPECT_NEAR(sim.state.particles.f[0].x / F, 1.0, 1e-15);
      EXPECT_NEAR(sim.state.particles.f[1].x / -F, 1.0, 1e-15);
    }
  }
}

TEST(LinearGravityAdhesion, NoForceBeyondTheDistance) {
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  sim.set_interactions({linear(mat, kA, kB, 0.0, 1e-6)});
  sim.model.skin = 1e-5;
  sim.add_particle(mat, kR, {0, 0, 0});
  sim.add_particle(mat, kR, {2 * kR + 2e-6, 0, 0});  // gap 2 um > delta_adh = 1 um
  sim.init();
  EXPECT_EQ(sim.state.particles.f[0].x, 0.0);
  EXPECT_EQ(sim.state.particles.f[1].x, 0.0);
}

// On a floor the sphere settles where (4/3) E* sqrt(R) delta^1.5 = m g + a G + b.
TEST(LinearGravityAdhesion, FloorEquilibriumAtSeveralGravities) {
  for (double g : {0.063 * kG0, 0.38 * kG0, kG0}) {
    Sim sim;
    const int mat = sim.add_material(alumina());
    sim.model.gravity = {0, 0, -g};
    // a large law, so adhesion dominates the weight (m g = 4.0e-4 N at 1 G)
    const double a = 2e-3, b = 1e-4;
    sim.set_interactions({linear(mat, a, b, 0.0, 1e-8)});
    sim.add_plane(mat, {0, 0, 0}, {0, 0, 1});
    sim.add_particle(mat, kR, {0, 0, kR});
    sim.init();
    const double m = sim.state.particles.mass[0];
    const double E_star = sim.model.pair(mat, mat).E_star;
    const double load = m * g + a * g / kG0 + b;
    const double delta_eq = std::pow(load / ((4.0 / 3.0) * E_star * std::sqrt(kR)), 2.0 / 3.0);
    const double S_n = 2.0 * E_star * std::sqrt(kR * delta_eq);
    const double period = 2.0 * std::numbers::pi * std::sqrt(m / S_n);
    sim.run(static_cast<int64_t>(20.0 * period / sim.model.dt));
    const int k = find_contact(sim.state, 0, -1);
    ASSERT_GE(k, 0);
    // 1e-9 relative, as the constant model's floor test: the rounding of delta = R - z
    EXPECT_NEAR(sim.state.contacts.delta[k] / delta_eq, 1.0, 1e-9) << "g = " << g;
    // net normal force = the weight alone
    EXPECT_NEAR(sim.state.contacts.F_normal[k] / (m * g), 1.0, 1.5e-9) << "g = " << g;
  }
}

// In the centrifuge frame (no lab gravity, Omega about z) a sphere under the rotor's inner wall
// (the plane x = x_w, normal +x; the centrifugal force pulls the sphere off it) is held by the
// law at the local G of its contact point x_c = x_w - delta/2: G = Omega^2 x_c / g0. It settles
// where Hertz(delta) = a G(delta) + b - m Omega^2 (x_w + R - delta).
TEST(LinearGravityAdhesion, CentrifugeUsesTheLocalArtificialGravity) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  const double radius = 0.1, g_level = 10.0;
  const double W = motion::omega_for_g_level(g_level, radius);
  const double x_w = radius - kR;
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  sim.model.has_frame = true;  // before the interactions: the law reads it
  sim.model.frame = motion::constant_frame({0, 0, 1}, {0, 0, 0}, W);
  InteractionDef d = linear(mat, 0.0, 0.0, 0.0, 1e-8, 0.2, 0.5);
  d.rolling = contact::RollingModel::type_c;  // holds the sphere on the centrifugal ridge
  d.rolling_coefficient = 0.1;
  const double m = 3827.0 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  contact::LinearGravityAdhesion::Params& q = d.adhesion_params;
  q.a_adh = 1.5 * m * kG0;  // F = 1.5 m g0 G: one and a half times the local weight
  q.b_adh = 0.02 * m * kG0;
  sim.set_interactions({d});
  ASSERT_EQ(sim.model.pair(mat, mat).g_adh_local, 1);
  Wall w;
  w.material = mat;
  w.point = {x_w, 0, 0};
  w.normal = {1, 0, 0};
  sim.model.walls.push_back(w);
  sim.add_particle(mat, kR, {radius, 0, 0});
  sim.init();
  const double E_star = sim.model.pair(mat, mat).E_star;
  auto law = [&](double delta) {
    return q.a_adh * W * W * (x_w - 0.5 * delta) / kG0 + q.b_adh;
  };
  double d_eq = 0.0;
  for (int it = 0; it < 50; ++it)
    d_eq = std::pow(
        (law(d_eq) - m * W * W * (x_w + kR - d_eq)) / ((4.0 / 3.0) * E_star * std::sqrt(kR)),
        2.0 / 3.0);
  // at t = 0 (delta = 0, at rest) the contact pulls the sphere towards the wall by exactly the
  // law at G(x_w) = W^2 x_w / g0: 1e-15 relative
  ASSERT_EQ(sim.state.contacts.size(), 1u);
  EXPECT_NEAR(sim.state.contacts.F_normal[0] / -law(0.0), 1.0, 1e-15);
  while (sim.state.time < 40e-3) sim.run(1);
  const int k = find_contact(sim.state, 0, -1);
  ASSERT_GE(k, 0);
  // 1e-6 relative, as the constant model's centrifuge ceiling test (measured there 1.5e-9)
  EXPECT_NEAR(sim.state.contacts.delta[k] / d_eq, 1.0, 1e-6);
  // with |gravity| (= 0 here) in place of the local G the law would be b alone, 60 times
  // weaker: the sphere would have left the wall
  EXPECT_GT(law(0.0), 50.0 * q.b_adh);
}

TEST(LinearGravityAdhesion, CaseFileKeysAndErrors) {
  const std::string head =
      "time: {end: 1.0e-4, step: 1.0e-6}\ngravity: [0, 0, -1.62]\n"
      "materials:\n  m: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}\n"
      "interactions:\n  - materials: [m, m]\n    restitution: 0.5\n";
  const Case c = load_case_text(
      head +
          "    adhesion: {model: linear_gravity, a: 7.31 uN, b: 0.09 uN, distance: 10 nm, "
          "reference_mass: 2.0e-8}\n",
      "lg.yaml", ".");
  const auto& p = c.model.pair(0, 0);
  EXPECT_EQ(p.adhesion, contact::AdhesionModel::linear_gravity);
  EXPECT_NEAR(p.a_adh, 7.31e-6, 1e-20);
  EXPECT_NEAR(p.b_adh, 0.09e-6, 1e-20);
  EXPECT_DOUBLE_EQ(p.m_ref_adh, 2.0e-8);
  EXPECT_DOUBLE_EQ(p.delta_adh, 1e-8);
  EXPECT_DOUBLE_EQ(p.g_adh, 1.62);
  auto err = [&](const std::string& adh) {
    try {
      load_case_text(head + "    adhesion: " + adh + "\n", "lg.yaml", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(err("{model: linear_gravity, b: 1 uN}").find("interactions[0].adhesion.a"),
            std::string::npos);
  EXPECT_NE(err("{model: linear_gravity, a: 1 uN, fraction: 0.1}").find("adhesion.fraction"),
            std::string::npos);
  EXPECT_NE(err("{model: constant, fraction: 0.1, a: 1 uN}").find("adhesion.a"), std::string::npos);
  EXPECT_NE(err("{model: linear_gravity, a: 1 mm}").find("adhesion.a"), std::string::npos);
}

}  // namespace
}  // namespace sg::test
