// Particles leaving a domain with `outside: remove` are taken out of the run: the others go on
// exactly as if the removed ones had never been there, and keep their ids.
#include <gtest/gtest.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sandglass/geometry/primitives.hpp"
#include "support/scene.hpp"

namespace sg::test {
namespace {

// Two spheres resting in frictional contact on a floor, and (optionally) a third one falling
// through a hole region far away, out of the domain's bottom.
Sim scene(bool with_faller) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Sim sim;
  const int a = sim.add_material(alumina());
  sim.model.gravity = {0.5, 0, -9.81};  // a sideways pull keeps the pair's friction loaded
  sim.set_interactions({interaction(a, a, 0.5, 0.5)});
  sim.model.has_domain = true;
  sim.model.remove_outside_domain = true;
  sim.model.domain_min = {-0.05, -0.05, -0.01};
  sim.model.domain_max = {0.05, 0.05, 0.05};
  if (with_faller) sim.add_particle(a, 1e-3, {0.03, 0, 2e-3});  // id 0, beside the floor
  sim.add_particle(a, 1e-3, {0, 0, 1e-3});
  sim.add_particle(a, 1e-3, {2e-3, 0, 1e-3});
  // a finite floor: a 10 mm square slab under the pair only (a mesh box)
  sim.model.meshes.push_back(geometry::make_box({-5e-3, -5e-3, -1e-3}, {5e-3, 5e-3, 0.0}));
  Wall floor;
  floor.material = a;
  floor.mesh = 0;
  sim.model.walls.push_back(floor);
  return sim;
}

TEST(Sink, RemovedParticleLeavesTheOthersUntouched) {
  Sim with = scene(true), without = scene(false);
  with.init();
  without.init();
  const int64_t n_steps = 6000;  // 0.09 s: the faller drops 12 mm, past the domain's bottom
  for (int64_t s = 0; s < n_steps; ++s) {
    step(with.model, with.state, with.ws);
    step(without.model, without.state, without.ws);
  }
  ASSERT_EQ(with.state.particles.size(), 2u);
  EXPECT_EQ(with.state.n_removed, 1);
  EXPECT_EQ(with.state.particles.id[0], 1);  // ids stay those of the case
  EXPECT_EQ(with.state.particles.id[1], 2);
  for (int q = 0; q < 2; ++q) {  // bit-identical to the run without the faller
    EXPECT_EQ(with.state.particles.x[q].x, without.state.particles.x[q].x);
    EXPECT_EQ(with.state.particles.x[q].z, without.state.particles.x[q].z);
    EXPECT_EQ(with.state.particles.v[q].x, without.state.particles.v[q].x);
    EXPECT_EQ(with.state.particles.w[q].y, without.state.particles.w[q].y);
  }
}

}  // namespace
}  // namespace sg::test
