// Conservation laws with e = 1 and no friction (Hertz spring only, no dashpot):
//  - total energy E = kinetic + potential (-m g.x) + Hertz elastic energy (sg::energies) of a few
//    dozen spheres bouncing in a closed box of plane walls under gravity, over many collisions;
//  - total linear momentum of an isolated two-sphere collision (forces act in equal and opposite
//    pairs, so it is conserved up to rounding).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <set>
#include <utility>

#include "support/scene.hpp"

namespace sg::test {
namespace {

constexpr double kPi = std::numbers::pi;

double total_energy(const Sim& sim) {
  const Energies e = energies(sim.model, sim.state);
  return e.kinetic + e.potential + e.elastic;
}

// Pairs (i, j) in contact now (j < 0: a wall), from the last force evaluation.
std::set<std::pair<int, int>> touching(const Sim& sim) {
  std::set<std::pair<int, int>> s;
  const Contacts& cs = sim.state.contacts;
  for (size_t k = 0; k < cs.size(); ++k)
    if (cs.delta[k] > 0.0) s.emplace(cs.i[k], cs.j[k]);
  return s;
}

// Deterministic uniform numbers in [-1, 1) (a 64-bit LCG, same on every platform).
struct Lcg {
  uint64_t s = 12345;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }
};

// 64 alumina spheres (R = 1 mm) on a 4 x 4 x 4 lattice in a 10 mm closed cube of six plane walls,
// random velocities up to 0.3 m/s per component, gravity -9.81 m/s^2 along z, e = 1, mu = 0, for
// 0.04 s: about 1000 sphere-sphere and 450 sphere-wall collisions.
//
// Step: 0.05 Rayleigh times, about 55 steps per contact at the typical closing speed of 0.5 m/s
// (t_c ~ 2.8 T_R there), so that the contacts are resolved as in the restitution test. At the
// default 0.2 T_R (about 14 steps per contact) the same scene measures 9e-4 over 0.04 s, and the
// error keeps growing with the number of collisions (3.9e-3 after 4000 collisions in 0.3 s for
// 27 spheres in an 8 mm box), so the default step would not meet 1e-3 for long runs; the error
// falls with dt roughly like dt^2.5 (measured 9.0e-4, 1.8e-4, 3.1e-5, 1.0e-5 at 0.2, 0.1, 0.05,
// 0.025 T_R).
//
// Tolerance: |E(t) - E(0)| <= 1e-3 E_free at every step, with E_free = E_kin(0) + sum m g (z0 - R),
// the energy above the state where every sphere rests on the floor (what the motion can exchange;
// the absolute potential energy would depend on where z = 0 is). Velocity Verlet is symplectic:
// with a smooth force its energy error stays bounded, of order (omega dt)^2 / 8 ~ 3e-4 of the
// energy held in the contacts at 55 steps per contact, itself a few % of the total. The Hertz
// force is not smooth where contacts open and close (d^2F/d delta^2 ~ delta^(-1/2)), so each
// collision leaves a small random energy error and these add up like a random walk; 1e-3 bounds
// that with a wide margin while catching any systematic gain or loss (a dashpot left on, a
// missing term in the energy, a one-sided force update).
TEST(Energy, ElasticSpheresInClosedBoxUnderGravity) {
  const double R = 1.0e-3, L = 10.0e-3, g = 9.81;
  Sim sim;
  const int mt = sim.add_material(alumina());
  sim.set_interactions({interaction(mt, mt, 1.0)});
  sim.model.gravity = {0.0, 0.0, -g};
  sim.add_plane(mt, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0});
  sim.add_plane(mt, {L, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  sim.add_plane(mt, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0});
  sim.add_plane(mt, {0.0, L, 0.0}, {0.0, -1.0, 0.0});
  sim.add_plane(mt, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  sim.add_plane(mt, {0.0, 0.0, L}, {0.0, 0.0, -1.0});
  Lcg rng;
  const double v0 = 0.3;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) {
        const Vec3 x{1.4e-3 + 2.4e-3 * a, 1.4e-3 + 2.4e-3 * b, 1.4e-3 + 2.4e-3 * c};
        const Vec3 v{v0 * rng.next(), v0 * rng.next(), v0 * rng.next()};
        sim.add_particle(mt, R, x, v);
      }
  sim.rayleigh_fraction = 0.05;
  sim.init();

  const Particles& p = sim.state.particles;
  double E_free = 0.0;
  for (size_t q = 0; q < p.size(); ++q)
    E_free += 0.5 * p.mass[q] * norm2(p.v[q]) + p.mass[q] * g * (p.x[q].z - R);
  const double E0 = total_energy(sim);

  const auto n_steps = static_cast<int64_t>(std::ceil(0.04 / sim.model.dt));
  double worst = 0.0;
  int64_t collisions = 0, wall_collisions = 0;
  std::set<std::pair<int, int>> before = touching(sim);
  for (int64_t s = 0; s < n_steps; ++s) {
    sim.run(1);
    worst = std::max(worst, std::fabs(total_energy(sim) - E0) / E_free);
    std::set<std::pair<int, int>> now = touching(sim);
    for (const auto& ij : now)
      if (!before.count(ij)) {
        ++collisions;
        if (ij.second < 0) ++wall_collisions;
      }
    before = std::move(now);
  }
  const double drift = std::fabs(total_energy(sim) - E0) / E_free;
  std::printf(
      "[ energy ] %lld steps (dt = %.3e s, %.3f s), %lld collisions (%lld with walls): "
      "largest |dE|/E_free %.3e, final %.3e\n",
      static_cast<long long>(n_steps), sim.model.dt, sim.state.time,
      static_cast<long long>(collisions), static_cast<long long>(wall_collisions), worst, drift);
  RecordProperty("largest_relative_energy_error", std::to_string(worst));
  RecordProperty("collisions", std::to_string(collisions));
  // the scene must really test many collisions, between spheres and with walls
  EXPECT_GE(collisions - wall_collisions, 500);
  EXPECT_GE(wall_collisions, 250);
  EXPECT_LE(worst, 1e-3);  // 1e-3 of E_free: see the comment above the test
}

// Two unequal spheres (R1 = 2 R2) in an oblique collision (offset of half R2 across the line of
// motion), no gravity. The engine adds each contact force to i and subtracts it from j, so
// m1 v1 + m2 v2 changes only by rounding: per step the two updates m_i (dt/2)(f/m_i) differ by
// about 1e-16 of the impulse, so over the few hundred steps of the run the drift is a few 1e-15
// of the momentum scale |m1 v1| + |m2 v2|; 1e-12 leaves a wide margin. Returns the largest
// relative drift over the run.
double oblique_collision_momentum_drift(double e, double mu) {
  const double R2 = 1.29e-4, R1 = 2.0 * R2;
  Sim sim;
  const int mt = sim.add_material(alumina());
  sim.set_interactions({interaction(mt, mt, e, mu)});
  const Vec3 v1{0.3, 0.02, -0.01}, v2{-0.1, 0.0, 0.05};
  sim.add_particle(mt, R1, {-R1 - 0.01 * R2, 0.0, 0.0}, v1);
  sim.add_particle(mt, R2, {R2 + 0.01 * R2, 0.5 * R2, 0.0}, v2);
  sim.rayleigh_fraction = 0.1;
  sim.init();
  const Particles& p = sim.state.particles;
  const double m1 = p.mass[0], m2 = p.mass[1];
  const Vec3 P0 = m1 * p.v[0] + m2 * p.v[1];
  const double scale = m1 * norm(v1) + m2 * norm(v2);
  double worst = 0.0;
  bool touched = false, separated = false;
  for (int s = 0; s < 2000 && !separated; ++s) {
    sim.run(1);
    worst = std::max(worst, norm(m1 * p.v[0] + m2 * p.v[1] - P0) / scale);
    const double delta = R1 + R2 - norm(p.x[0] - p.x[1]);
    if (delta > 0.0) touched = true;
    if (touched && delta < 0.0) separated = true;
  }
  EXPECT_TRUE(touched);
  EXPECT_TRUE(separated);
  // the collision did change each sphere's momentum substantially
  EXPECT_GT(norm(m1 * (p.v[0] - v1)), 0.1 * scale);
  return worst;
}

// e = 1, mu = 0, as the rest of this file.
TEST(Momentum, IsolatedObliqueTwoSphereCollision) {
  const double worst = oblique_collision_momentum_drift(1.0, 0.0);
  std::printf("[ momentum ] e = 1, mu = 0: largest |P - P0| / (|m1 v1| + |m2 v2|) %.3e\n", worst);
  RecordProperty("largest_relative_momentum_error", std::to_string(worst));
  EXPECT_LE(worst, 1e-12);  // 1e-12 relative: see the comment above the helper
}

// The same with the dashpot and Coulomb friction on (e = 0.5, mu = 0.5): damping and tangential
// forces also act in equal and opposite pairs, so the bound is the same.
TEST(Momentum, IsolatedObliqueCollisionWithDampingAndFriction) {
  const double worst = oblique_collision_momentum_drift(0.5, 0.5);
  std::printf("[ momentum ] e = 0.5, mu = 0.5: largest |P - P0| / (|m1 v1| + |m2 v2|) %.3e\n",
              worst);
  RecordProperty("largest_relative_momentum_error", std::to_string(worst));
  EXPECT_LE(worst, 1e-12);  // 1e-12 relative: see the comment above the helper
}

}  // namespace
}  // namespace sg::test
