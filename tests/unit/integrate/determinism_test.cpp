// Thread-count independence of a step (integrate/step.hpp): the per-contact pass writes one slot
// per contact and the per-particle pass sums contacts in a fixed order, so the state after N
// steps is bit-identical for any number of OpenMP threads, and reruns repeat it exactly.
#include <gtest/gtest.h>

#include "sandglass/state/workspace.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>

#include "support/scene.hpp"

namespace sg::test {
namespace {

void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// 1176 polydisperse alumina spheres (radii 0.6 to 1.2 mm) on a jittered 7 x 7 x 24 lattice (more
// than kMinParallel particles at every step and, once the spheres close up, contact-list entries,
// so the loops really run on several threads; the test counts both through the run) with
// random velocities of up to 0.2 m/s, falling into a 18.2 mm box (floor and four side walls).
// Friction mu = 0.5, rolling Type C mu_r = 0.1, constant adhesion f = 0.5 within 10 um.
// periodic: the same spheres without side walls in a box periodic in x and y (the lattice is
// periodic too, so neighbours touch through the faces from the start).
struct Pour {
  Sim sim;
  explicit Pour(bool periodic = false) {
    const int mat = sim.add_material(alumina());
    sim.model.gravity = {0, 0, -9.81};
    sim.set_interactions({sticky_rolling(mat)});
    const double pitch = 2.6e-3, L = 7 * pitch;
    sim.add_plane(mat, {0, 0, 0}, {0, 0, 1});
    if (periodic) {
      sim.model.has_domain = true;
      sim.model.domain_min = {0, 0, -1e-3};
      sim.model.domain_max = {L, L, 1.0};
      set_periodic(sim.model, true, true, false);
      // without the side walls' candidates the list would stay below kMinParallel entries
      // while the lattice closes up: a wider skin (no change to the physics) takes the
      // contact pass parallel from the start
      sim.model.skin = 1.2e-3;
    } else {
      sim.add_plane(mat, {0, 0, 0}, {1, 0, 0});
      sim.add_plane(mat, {L, 0, 0}, {-1, 0, 0});
      sim.add_plane(mat, {0, 0, 0}, {0, 1, 0});
      sim.add_plane(mat, {0, L, 0}, {0, -1, 0});
    }
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 24; ++k)
      for (int j = 0; j < 7; ++j)
        for (int i = 0; i < 7; ++i) {
          const double r = 0.9e-3 + 0.3e-3 * u(rng);
          const Vec3 x{(i + 0.5) * pitch + 0.05e-3 * u(rng), (j + 0.5) * pitch + 0.05e-3 * u(rng),
                       1.25e-3 + k * pitch + 0.05e-3 * u(rng)};
          const Vec3 v{0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)};
          const Vec3 w{100.0 * u(rng), 100.0 * u(rng), 100.0 * u(rng)};
          sim.add_particle(mat, r, x, v, w);
        }
    sim.init();
  }
};

struct RunResult {
  uint64_t hash = 0;
  int64_t touching = 0;  // contacts with overlap, summed over samples every 10 steps
  int64_t sliding = 0;   // of those, contacts at the Coulomb limit
  int64_t n_rebuilds = 0;
  int64_t parallel_contact_steps = 0;  // steps whose contact pass had > kMinParallel entries
  size_t min_particles = SIZE_MAX;     // fewest particles seen (gather, kicks, neighbour build)
  int threads = 0;                     // OpenMP threads the run had
};

// perturb: change particle 0's x-velocity by 1e-9 relative before the run (a one-ulp change can
// be rounded away again in v += dt/2 a, so it would not prove anything)
RunResult run_pour(int threads, int64_t n_steps, bool perturb = false, bool periodic = false) {
  set_threads(threads);
  Pour pour(periodic);
  if (perturb) {
    pour.sim.state.particles.v[0].x *= 1.0 + 1e-9;
  }
  RunResult r;
  const Contacts& cs = pour.sim.state.contacts;
  for (int64_t s = 0; s < n_steps; ++s) {
    pour.sim.run(1);
    r.parallel_contact_steps += cs.size() > static_cast<size_t>(kMinParallel) ? 1 : 0;
    r.min_particles = std::min(r.min_particles, pour.sim.state.particles.size());
    if (s % 10 != 9) continue;
    for (size_t k = 0; k < cs.size(); ++k) {
      r.touching += cs.delta[k] > 0.0 ? 1 : 0;
      r.sliding += cs.delta[k] > 0.0 && cs.history[k].is_sliding ? 1 : 0;
    }
  }
  r.hash = state_hash(pour.sim.state);
  r.threads = max_threads();
  r.n_rebuilds = pour.sim.ws.n_rebuilds;
  return r;
}

// 1 thread against 2 and 3 threads, from identical starts: the hash of positions, velocities
// and angular velocities is equal (exact: bit-identical states); a rerun repeats it. 400 steps
// (~4 ms of falling, collisions among the spheres and with the walls, several list rebuilds).
TEST(Determinism, ThreadCountIndependent) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP: there is one thread only, so thread-count independence "
                  "cannot be tested (reruns are still compared by the other tests)";
#endif
  const int saved = max_threads();
  const int64_t n_steps = 400;
  const uint64_t h_start = [] {
    set_threads(1);
    Pour p;
    return state_hash(p.sim.state);
  }();
  const RunResult one = run_pour(1, n_steps);
  const RunResult two = run_pour(2, n_steps);
  const RunResult three = run_pour(3, n_steps);
  const RunResult one_again = run_pour(1, n_steps);
  const RunResult two_again = run_pour(2, n_steps);
  const RunResult nudged = run_pour(1, n_steps, true);
  set_threads(saved);
  EXPECT_EQ(two.hash, one.hash);
  EXPECT_EQ(three.hash, one.hash);
  EXPECT_EQ(one_again.hash, one.hash);
  EXPECT_EQ(two_again.hash, two.hash);
  // a 1e-9 relative change of one initial velocity changes the final hash: the comparison can
  // fail
  EXPECT_NE(nudged.hash, one.hash);
  // the run did something: the state changed, contacts were touching, the list was rebuilt
  EXPECT_NE(one.hash, h_start);
  // the parallel branches were taken (read from the run, not from the set-up): the gather, the
  // kicks and the neighbour build loop over the particles, in parallel above kMinParallel, at
  // every step; the contact pass loops over the contact list, which passes kMinParallel once the
  // falling spheres have closed up (at the start the lattice neighbours are beyond the skin):
  // required for at least half of the steps
  std::printf("[ measured ] contact pass parallel in %lld of %lld steps\n",
              static_cast<long long>(one.parallel_contact_steps), static_cast<long long>(n_steps));
  EXPECT_GE(2 * one.parallel_contact_steps, n_steps);
  EXPECT_GT(one.min_particles, static_cast<size_t>(kMinParallel));
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(three.threads, 3);
  EXPECT_GT(one.touching, 500);
  EXPECT_GT(one.sliding, 100);
  EXPECT_GT(one.n_rebuilds, 1);
  EXPECT_EQ(two.touching, one.touching);
  EXPECT_EQ(two.sliding, one.sliding);
  EXPECT_EQ(two.n_rebuilds, one.n_rebuilds);
}

// The pour in a box periodic in x and y (wrapped cells, minimum-image contacts through the
// faces): 1 thread against 2 and 3, 300 steps, bit-identical; the walled pour differs.
TEST(Determinism, PeriodicThreadCountIndependent) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP: one thread only";
#endif
  const int saved = max_threads();
  const int64_t n_steps = 300;
  const RunResult one = run_pour(1, n_steps, false, true);
  const RunResult two = run_pour(2, n_steps, false, true);
  const RunResult three = run_pour(3, n_steps, false, true);
  const RunResult walled = run_pour(1, n_steps, false, false);
  set_threads(saved);
  EXPECT_EQ(two.hash, one.hash);
  EXPECT_EQ(three.hash, one.hash);
  EXPECT_NE(walled.hash, one.hash);  // the faces made a difference
  EXPECT_GT(one.touching, 400);       // measured 492
  EXPECT_EQ(two.touching, one.touching);
  EXPECT_EQ(three.sliding, one.sliding);
  EXPECT_GE(2 * one.parallel_contact_steps, n_steps);
}

}  // namespace
}  // namespace sg::test
