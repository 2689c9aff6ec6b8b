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
    // the side walls are frictionless (their own material), so they carry no vertical load and
    // the floor's reaction minus the bed's weight is an independent measure of the lid's load
    Material side_mat = alumina();
    side_mat.name = "side";
    const int side = sim.add_material(side_mat);
    sim.model.gravity = {0, 0, -9.81};
    sim.set_interactions({interaction(a, a, 0.3, 0.3), interaction(a, side, 0.3, 0.0),
                          interaction(side, side, 0.3, 0.0)});
    const double R = 1e-3, s = 2.05e-3, L = 5 * s;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i)
          sim.add_particle(a, R, {(i + 0.5) * s, (j + 0.5) * s, R + k * s + 1e-5});
    sim.add_plane(a, {0, 0, 0}, {0, 0, 1});
    sim.add_plane(side, {0, 0, 0}, {1, 0, 0});
    sim.add_plane(side, {L, 0, 0}, {-1, 0, 0});
    sim.add_plane(side, {0, 0, 0}, {0, 1, 0});
    sim.add_plane(side, {0, L, 0}, {0, -1, 0});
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
  double lid_push() const {
    return wall_loads(sim.model, sim.state, sim.ws)[lid].force.z;
  }
  double floor_push() const {
    return -wall_loads(sim.model, sim.state, sim.ws)[0].force.z;
  }
  // the vertical load of the four side walls (zero when frictionless) and the bed's net vertical
  // force sum m a_z (its residual motion)
  double sides_z() const {
    const std::vector<WallLoad> l = wall_loads(sim.model, sim.state, sim.ws);
    return l[1].force.z + l[2].force.z + l[3].force.z + l[4].force.z;
  }
  double net_z() const {
    double s = 0.0;
    for (const Vec3& f : sim.state.particles.f) s += f.z;
    return s;
  }
};

// Target 10 x the bed's weight (100 spheres, friction 0.3 among them and with floor and lid,
// frictionless side walls, default relaxation 0.02). After the lid has come down and the bed has
// settled, the load on the lid is checked by a path the servo does not use: the floor's reaction
// minus the bed's weight (vertical balance of the bed: floor - weight - lid = sum m a_z, and the
// frictionless sides carry nothing vertical). Tolerance 1e-9 of the target: the settled bed is
// static to rounding (measured: sum m a_z = 0, floor - weight = target to 6e-13); the lid's own
// reading, which the servo regulates, must equal the target to 1e-6 (its steady state is exact
// for a static bed).
TEST(Servo, HoldsTargetForceOnABed) {
  Bed b(10.0, 0.05);
  b.sim.run(40000);  // 0.3 s
  const double target = b.sim.model.walls[b.lid].servo_force;
  const double push = b.lid_push();
  const double from_floor = b.floor_push() - b.weight;
  std::printf(
      "[ measured ] servo: lid %.9g N, target %.9g N, floor - weight %.9g N (rel %.3g), "
      "sides %.3g N, sum m a_z %.3g N\n",
      push, target, from_floor, from_floor / target - 1.0, b.sides_z(), b.net_z());
  EXPECT_EQ(b.sides_z(), 0.0);
  EXPECT_NEAR(from_floor, target, 1e-9 * target);
  EXPECT_NEAR(push, target, 1e-6 * target);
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
