// Particle order (neighbor/neighbor_list.hpp: model.sort_particles): permute_particles keeps every
// contact and its history as seen from the new order, and a run whose particles are re-sorted
// along the Morton curve at each rebuild follows the same trajectories, particle by particle
// (matched by id), as the same run in case-file order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "sandglass/neighbor/neighbor_list.hpp"
#include "support/scene.hpp"

namespace sg::test {
namespace {

contact::ContactHistory history(double s) {
  contact::ContactHistory h;
  h.xi = {1.0 * s, 2.0 * s, 3.0 * s};
  h.m_roll = {4.0 * s, 5.0 * s, 6.0 * s};
  h.is_sliding = s > 2.0;
  h.e_spring = 7.0 * s;
  return h;
}

// Five particles, three pairs and two wall entries (one of them a mesh entry with its slot),
// reversed: every pair's two particles swap places, so each takes the mirrored history.
TEST(ParticleOrder, PermuteRenumbersContactsAndMirrorsSwappedPairs) {
  State s;
  for (int q = 0; q < 5; ++q) s.particles.add(0, 1e-3, 3827.0, {q * 1e-3, 0, 0}, {}, {});
  s.contacts.resize(5);
  const int keys[5][2] = {{0, -2}, {0, 1}, {1, 3}, {2, -1}, {2, 4}};
  for (int k = 0; k < 5; ++k) {
    s.contacts.i[k] = keys[k][0];
    s.contacts.j[k] = keys[k][1];
    s.contacts.history[k] = history(k + 1.0);
    s.contacts.delta[k] = 1e-6 * (k + 1);
    s.contacts.is_active[k] = 1;
  }
  s.contacts.mesh_set[3] = 0;  // particle 2's entry with wall 0 is a mesh entry
  s.mesh_slots.resize(1);
  s.mesh_slots[0].n = 1;
  permute_particles(s, {4, 3, 2, 1, 0});

  const Particles& p = s.particles;
  for (int q = 0; q < 5; ++q) EXPECT_EQ(p.id[q], 4 - q);
  EXPECT_DOUBLE_EQ(p.x[0].x, 4e-3);
  const Contacts& c = s.contacts;
  ASSERT_EQ(c.size(), 5u);
  // sorted by (i, j) with j > i for pairs
  for (size_t k = 0; k < c.size(); ++k) {
    if (c.j[k] >= 0) {
      EXPECT_GT(c.j[k], c.i[k]);
    }
    if (k > 0) {
      EXPECT_TRUE(c.i[k - 1] < c.i[k] || (c.i[k - 1] == c.i[k] && c.j[k - 1] < c.j[k])) << k;
    }
  }
  // each entry found by its particles' ids, with its own overlap; pairs mirrored, walls not
  int found = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    const int64_t a = p.id[c.i[k]];
    const int64_t b = c.j[k] >= 0 ? p.id[c.j[k]] : c.j[k];
    for (int o = 0; o < 5; ++o) {
      const bool pair = keys[o][1] >= 0;
      if (!(pair ? (a == keys[o][1] && b == keys[o][0]) : (a == keys[o][0] && b == keys[o][1])))
        continue;
      ++found;
      const contact::ContactHistory h = history(o + 1.0), got = c.history[k];
      const double sign = pair ? -1.0 : 1.0;
      EXPECT_EQ(got.xi.x, sign * h.xi.x);
      EXPECT_EQ(got.xi.z, sign * h.xi.z);
      EXPECT_EQ(got.m_roll.y, sign * h.m_roll.y);
      EXPECT_EQ(got.is_sliding, h.is_sliding);
      EXPECT_EQ(got.e_spring, h.e_spring);
      EXPECT_EQ(c.delta[k], 1e-6 * (o + 1));
      EXPECT_EQ(c.mesh_set[k], o == 3 ? 0 : -1);
    }
  }
  EXPECT_EQ(found, 5);
}

// 1,344 polydisperse spheres (radii 0.7 to 1 mm) in a box, placed on a lattice in shuffled order,
// with friction, Type C rolling resistance and adhesion, falling and colliding for 1,500 steps:
// once with the particles re-sorted at each rebuild, once in their case-file order.
struct Bed {
  Sim sim;
  explicit Bed(bool sort) {
    const int mat = sim.add_material(alumina());
    sim.model.gravity = {0, 0, -9.81};
    sim.model.sort_particles = sort;
    sim.set_interactions({sticky_rolling(mat)});
    const double pitch = 2.05e-3, L = 8 * pitch;
    sim.add_plane(mat, {0, 0, 0}, {0, 0, 1});
    sim.add_plane(mat, {0, 0, 0}, {1, 0, 0});
    sim.add_plane(mat, {L, 0, 0}, {-1, 0, 0});
    sim.add_plane(mat, {0, 0, 0}, {0, 1, 0});
    sim.add_plane(mat, {0, L, 0}, {0, -1, 0});
    std::vector<int> cells(8 * 8 * 21);
    for (size_t q = 0; q < cells.size(); ++q) cells[q] = static_cast<int>(q);
    std::mt19937_64 rng(7);
    std::shuffle(cells.begin(), cells.end(), rng);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (const int c : cells) {
      const int i = c % 8, j = (c / 8) % 8, k = c / 64;
      const double r = 0.85e-3 + 0.15e-3 * u(rng);
      const Vec3 x{(i + 0.5) * pitch + 0.02e-3 * u(rng), (j + 0.5) * pitch + 0.02e-3 * u(rng),
                   1.05e-3 + k * pitch + 0.02e-3 * u(rng)};
      sim.add_particle(mat, r, x, {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)},
                       {100.0 * u(rng), 100.0 * u(rng), 100.0 * u(rng)});
    }
    sim.init();
  }
};

// by id: positions and angular velocities
std::vector<Vec3> by_id(const Particles& p, const std::vector<Vec3>& a) {
  std::vector<Vec3> out(p.size());
  for (size_t q = 0; q < p.size(); ++q) out[static_cast<size_t>(p.id[q])] = a[q];
  return out;
}

int64_t touching(const Contacts& c) {
  int64_t n = 0;
  for (size_t k = 0; k < c.size(); ++k) n += c.delta[k] > 0.0;
  return n;
}

// The two runs differ only in the order in which forces are summed (a rounding of ~1e-16 per
// sum, grown by the collisions): positions agree to 1e-9 of the smallest radius and angular
// velocities to 1e-6 rad/s (the spins start at up to 100 rad/s), and the contacts are the same.
// The sorted run's order is not the case-file order (the sort ran), and an unsorted run's is.
TEST(ParticleOrder, SortedRunFollowsTheUnsortedRun) {
  ASSERT_GE(8 * 8 * 21, kMinSortParticles);
  Bed sorted(true), plain(false);
  int64_t seen = 0;  // touching contacts, summed every 10 steps
  for (int s = 0; s < 150; ++s) {
    sorted.sim.run(10);
    plain.sim.run(10);
    seen += touching(plain.sim.state.contacts);
    ASSERT_EQ(touching(sorted.sim.state.contacts), touching(plain.sim.state.contacts)) << s;
  }
  const Particles& ps = sorted.sim.state.particles;
  const Particles& pp = plain.sim.state.particles;
  ASSERT_EQ(ps.size(), pp.size());
  EXPECT_FALSE(std::is_sorted(ps.id.begin(), ps.id.end()));
  EXPECT_TRUE(std::is_sorted(pp.id.begin(), pp.id.end()));
  EXPECT_GT(sorted.sim.ws.n_rebuilds, 2);
  const std::vector<Vec3> xs = by_id(ps, ps.x), xp = by_id(pp, pp.x);
  const std::vector<Vec3> ws = by_id(ps, ps.w), wp = by_id(pp, pp.w);
  double dx = 0.0, dw = 0.0, moved = 0.0;
  const Bed start(false);
  const std::vector<Vec3> x0 = by_id(start.sim.state.particles, start.sim.state.particles.x);
  for (size_t q = 0; q < xs.size(); ++q) {
    dx = std::max(dx, norm(xs[q] - xp[q]));
    dw = std::max(dw, norm(ws[q] - wp[q]));
    moved = std::max(moved, norm(xp[q] - x0[q]));
  }
  std::printf(
      "[ measured ] largest difference: %.3g m in position, %.3g rad/s in spin; "
      "%lld touching contacts seen; largest move %.3g m\n",
      dx, dw, static_cast<long long>(seen), moved);
  EXPECT_LT(dx, 1e-9 * 0.6e-3);
  EXPECT_LT(dw, 1e-6);
  EXPECT_GT(moved, 0.1e-3);  // the spheres did move: the comparison can fail
  EXPECT_GT(seen, 15000);    // measured 21,479
  EXPECT_EQ(sorted.sim.state.contacts.size(), plain.sim.state.contacts.size());
}

}  // namespace
}  // namespace sg::test
