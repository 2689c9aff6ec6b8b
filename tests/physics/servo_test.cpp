// Servo-controlled wall: a lid moves along its normal until the particle bed below pushes back
// with the target force, and holds it.
#include <gtest/gtest.h>

#include <cmath>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "support/scene.hpp"

namespace sg::test {
namespace {

struct Bed {
  Sim sim;
  int lid = -1;
  double weight = 0.0;
  Bed(double target_over_weight, double max_speed) {
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    const int a = sim.add_material(alumina());
    sim.model.gravity = {0, 0, -9.81};
    sim.set_interactions({interaction(a, a, 0.3, 0.3)});
    const double R = 1e-3, s = 2.05e-3, L = 5 * s;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i)
          sim.add_particle(a, R, {(i + 0.5) * s, (j + 0.5) * s, R + k * s + 1e-5});
    sim.add_plane(a, {0, 0, 0}, {0, 0, 1});
    sim.add_plane(a, {0, 0, 0}, {1, 0, 0});
    sim.add_plane(a, {L, 0, 0}, {-1, 0, 0});
    sim.add_plane(a, {0, 0, 0}, {0, 1, 0});
    sim.add_plane(a, {0, L, 0}, {0, -1, 0});
    lid = sim.add_plane(a, {0, 0, 4 * s + 0.5e-3}, {0, 0, -1});
    for (double m : sim.state.particles.mass) weight += m * 9.81;
    Wall& w = sim.model.walls[lid];
    w.has_servo = true;
    w.servo_force = target_over_weight * weight;
    w.servo_max_speed = max_speed;
    sim.init();
  }
  // the particles' push on the lid and on the floor (N)
  // the lid's normal is -z, so the particles push it along +z
  double lid_push() const { return wall_loads(sim.model, sim.state, sim.ws)[lid].force.z; }
  double floor_push() const { return -wall_loads(sim.model, sim.state, sim.ws)[0].force.z; }
};

// Target 10 x the bed's weight (100 spheres, friction 0.3, default relaxation 0.02): after the
// lid has come down and the bed has settled, the lid force is the target within 1 % (the servo's
// steady state is exact for a static bed; 1 % allows for creep) and the floor carries at most
// target + weight + 2 % (side walls may take some load by friction: one-sided). Measured: lid
// error 6e-13, floor = target + weight to 1e-4.
TEST(Servo, HoldsTargetForceOnABed) {
  Bed b(10.0, 0.05);
  b.sim.run(40000);  // 0.3 s
  const double target = b.sim.model.walls[b.lid].servo_force;
  const double push = b.lid_push();
  std::printf("[ measured ] servo: lid %.6g N, target %.6g N, error %.3g %%; floor %.6g N\n", push,
              target, 100.0 * (push - target) / target, b.floor_push());
  EXPECT_NEAR(push, target, 0.01 * target);
  EXPECT_LT(b.floor_push(), 1.02 * (target + b.weight));
  EXPECT_GT(b.floor_push(), 0.5 * (target + b.weight));
  EXPECT_LT(std::fabs(b.sim.state.wall_offset_rate[b.lid]), 1e-3);
}

// A servo too slow to get there in the time: the lid is still far from the target (this is the
// case the run summary warns about).
TEST(Servo, TooSlowDoesNotReachTarget) {
  Bed b(10.0, 1e-4);
  b.sim.run(4000);
  EXPECT_LT(b.lid_push(), 0.5 * b.sim.model.walls[b.lid].servo_force);
  EXPECT_DOUBLE_EQ(std::fabs(b.sim.state.wall_offset_rate[b.lid]), 1e-4);
}

}  // namespace
}  // namespace sg::test
