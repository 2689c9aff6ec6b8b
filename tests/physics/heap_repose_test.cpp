// The repose scenario's physics: a heap of frictionless beads slumps nearly flat while the same
// beads with friction and rolling resistance stand at a real angle of repose. Default suite: 150
// large soft beads (seconds); the `long` version repeats it with Table 1 alumina at k = 6.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/heap_run.hpp"

namespace sg {
namespace {

std::string heap_case(bool friction, const std::string& beads, const std::string& extra) {
  const std::string mu = friction ? "0.5" : "0.0";
  const std::string rolling =
      friction ? "{model: type_c, coefficient: 0.13, damping: 0.3}" : "{model: none}";
  return "scenario: {type: repose, material: beads, wall_material: steel, seed: 2, " + extra +
         "}\n"
         "materials:\n"
         "  beads: " +
         beads +
         "\n"
         "  steel: {density: 7800, youngs_modulus: 5.0e6, poisson_ratio: 0.3}\n"
         "interactions:\n"
         "  - {materials: [beads, beads], restitution: 0.4, static_friction: " +
         mu + ", dynamic_friction: " + mu + ", rolling: " + rolling +
         "}\n"
         "  - {materials: [beads, steel], restitution: 0.3, static_friction: " +
         mu + ", dynamic_friction: " + mu + ", rolling: " + rolling + "}\n";
}

void expect_friction_makes_the_heap(const std::string& beads, const std::string& extra,
                                    double min_frictional_deg) {
  const auto rough = testing::run_heap_scenario(heap_case(true, beads, extra), "rough.yaml", "");
  const auto smooth = testing::run_heap_scenario(heap_case(false, beads, extra), "smooth.yaml", "");
  const double a = rough.results.get("angle_of_repose_deg");
  const double b = smooth.results.get("angle_of_repose_deg");
  std::printf(
      "angle of repose: frictional %.2f deg (left %.2f right %.2f front %.2f back %.2f), "
      "frictionless %.2f deg; %zu and %zu beads left\n",
      a, rough.results.get("angle_of_repose_left_deg"),
      rough.results.get("angle_of_repose_right_deg"),
      rough.results.get("angle_of_repose_front_deg"), rough.results.get("angle_of_repose_back_deg"),
      b, rough.summary.n_particles, smooth.summary.n_particles);
  EXPECT_EQ(rough.summary.status, "completed");
  EXPECT_EQ(smooth.summary.status, "completed");
  // friction and rolling resistance hold a heap up: a real angle ...
  EXPECT_GT(a, min_frictional_deg);
  // ... frictionless spheres spread out nearly flat: much smaller (NaN fails this too)
  EXPECT_LT(b, 0.3 * a);
  EXPECT_LT(b, 3.0);
  // the frictional heap keeps its beads on the disc; the frictionless one runs off it
  EXPECT_GT(rough.summary.n_particles, smooth.summary.n_particles);
}

#ifndef SANDGLASS_LONG_TESTS
TEST(ReposeScenario, FrictionlessHeapIsFarFlatterThanFrictional) {
  // 150 beads 2 and 2.4 mm, soft (5 MPa) for a large time step, a 12 mm tube on a 60 mm disc
  expect_friction_makes_the_heap(
      "{density: 2500, youngs_modulus: 5.0e6, poisson_ratio: 0.3}",
      "diameters: [2 mm, 2.4 mm], mass_fractions: [0.5, 0.5], cylinder_diameter: 12 mm, "
      "base_diameter: 60 mm, mass: 2.1 g, lift_speed: 40 mm/s",
      8.0);  // a heap 5 beads high: 11.3 deg measured (15.8 for Table 1 beads at this size)
}

#else
TEST(ReposeScenarioLong, FrictionlessHeapIsFarFlatterThanFrictionalTable1) {
  // Table 1 alumina beads at k = 6 (diameters 1.3-1.8 mm), 5 g from a 16 mm tube
  expect_friction_makes_the_heap(
      "{density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}",
      "coarse_grain: 6, cylinder_diameter: 16 mm, base_diameter: 70 mm, mass: 5 g, "
      "lift_speed: 20 mm/s",
      12.0);
}
#endif

}  // namespace
}  // namespace sg
