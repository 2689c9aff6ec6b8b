// The minimum bulk density scenario (JIS A 1224 funnel method) with Table 1 alumina at k = 6,
// against the reference's measurement (label heavy: about a minute of one core, run by the
// release suite, left out of the sanitizer one).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "support/heap_run.hpp"

namespace sg {
namespace {

// The example's case (examples/min_bulk_density) in a smaller mould: 20 mm across and 14 mm deep
// (13 mean diameters across at k = 6), the nozzle 12 mm wide and 24 mm long.
const std::string kCase = R"(scenario:
  type: min_bulk_density
  material: alumina
  wall_material: glass
  coarse_grain: 6
  seed: 1
  mould_diameter: 20 mm
  mould_height: 14 mm
  nozzle_diameter: 12 mm
  nozzle_length: 24 mm
time: {step: auto, rayleigh_fraction: 0.2}
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.015, distance: 10 nm, gravity: case}
  - materials: [alumina, glass]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
)";

// Band: the reference's measured minimum bulk density, 2.116 g/cm3 (its Table 1 simulation gave
// 2.152), +- 5 %. Measured with this case (2026-12-24, one thread): 2.165 g/cm3, packing
// fraction 0.566, core 2.268 g/cm3 (0.593), 1,463 beads in the mould; the example's 24 mm mould
// gives 2.184 (3.2 % above the measurement), and a 16-20 mm mould with a 9 mm nozzle 2.146-2.184.
// The 5 % covers the mould's wall effect at 13 diameters across and the scatter of one pour; a
// packing fraction outside 0.525-0.581 (a frictional random loose packing lies near 0.55-0.60)
// fails.
TEST(MinBulkDensity, Table1BeadsPackAtTheMeasuredDensity) {
  const testing::HeapRun r = testing::run_heap_scenario(kCase, "min_bulk_density.yaml", "");
  const scenario::ScenarioResults& s = r.results;
  const double rho = s.get("bulk_density_g_per_cm3"), phi = s.get("packing_fraction");
  const double rho_core = s.get("core_bulk_density_g_per_cm3");
  const double phi_core = s.get("core_packing_fraction");
  std::printf(
      "bulk density %.4f g/cm3 (packing fraction %.4f), core %.4f g/cm3 (%.4f); %g beads, "
      "%.3f g in the mould; heap %.2f mm over the rim\n",
      rho, phi, rho_core, phi_core, s.get("mould_particles"), s.get("mould_mass_g"),
      s.get("rim_cover_mm"));
  EXPECT_NEAR(rho, 2.116, 0.05 * 2.116);
  // the keys agree with each other: one material, so density = packing fraction x 3.827 g/cm3,
  // in the whole mould and in the core; the mould's volume is pi R^2 H
  EXPECT_NEAR(rho, 3.827 * phi, 1e-9);
  EXPECT_NEAR(rho_core, 3.827 * phi_core, 1e-9);
  EXPECT_NEAR(s.get("mould_volume_cm3"), std::numbers::pi * 1.0 * 1.0 * 1.4, 1e-9);
  EXPECT_NEAR(s.get("mould_mass_g") / s.get("mould_volume_cm3"), rho, 1e-9);
  // the wall loosens the packing next to it: the core (three largest diameters from the floor,
  // the wall and the rim) is not looser than the whole mould, and no denser than random close
  // packing
  EXPECT_GE(phi_core, phi - 0.005);
  EXPECT_LT(phi_core, 0.64);
  // the heap covered the rim all round, so the strike-off left a full mould
  EXPECT_GT(s.get("rim_cover_mm"), 0.0);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_GT(s.get("mould_particles"), 1000.0);
}

}  // namespace
}  // namespace sg
