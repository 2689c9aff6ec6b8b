// The hourglass scenario's discharge without adhesion scales as sqrt(g): Beverloo's law
// W = C rho_b sqrt(g) L (D - k d)^1.5 for a slot. The case is made dimensionally similar across
// gravity levels (every time of the scenario, the flip included, scales as 1/sqrt(g)), so only the
// contact stiffness (overlaps of order (rho g d / E)^(2/3), 1e-3 of a diameter) and the chaos of
// the flow differ; the tolerance is derived from the run-to-run scatter over seeds (see below).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "sandglass/io/output.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

// A small hourglass (16 mm wide, 40 mm long, 6.5 mm thick slab, 8 mm throat: 4.2 and 5.2 bead
// diameters, the default study's proportions) with 2 g of Table 1 beads at 6x (about 290 beads),
// no adhesion: the hopper above the throat starts filled after the flip.
const std::string kSmall = R"(materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34, dynamic_friction: 0.34,
     rolling: {model: type_c, coefficient: 0.13, damping: 0.3}}
  - {materials: [alumina, glass], restitution: 0.3, static_friction: 0.33, dynamic_friction: 0.33,
     rolling: {model: type_c, coefficient: 0.13, damping: 0.3}}
scenario:
  type: hourglass
  coarse_grain: 6
  mass: 2 g
  chamber_width: 16 mm
  total_length: 40 mm
  throat_width: 8 mm
  thickness: 6.5 mm
  plot: false
output: {vtk: false, walls_csv: false}
checkpoint: {enabled: false}
)";

struct Rates {
  double eq2 = 0.0, steady = 0.0, r2 = 0.0, fraction = 0.0;
  double seed = -1.0;  // the seed the run reports it used
};

Rates run_at(double G, int seed) {
  const double s = std::sqrt(G);
  std::vector<Override> o = {
      parse_override("scenario.g_level=" + std::to_string(G)),
      parse_override("scenario.seed=" + std::to_string(seed)),
      parse_override("scenario.flip_duration=" + std::to_string(0.1 / s)),
      // the fill of the runs the tolerance below was measured with (the default is shorter now)
      parse_override("scenario.fill_time=" + std::to_string(0.25 / s)),
  };
  Case c = load_case_text(kSmall, "small_hourglass.yaml", ".", o);
  RunOptions opt;
  opt.progress = false;
  // one folder per process: another checkout's suite may run this test at the same time
  opt.out_dir =
      (fs::temp_directory_path() / ("sg_hourglass_" + std::to_string(G) + "_" +
                                    std::to_string(seed) + "_" + std::to_string(getpid())))
          .string();
  const RunSummary sum = run_case(c, opt);
  Rates r;
  for (const auto& [k, v] : sum.results) {
    if (k == "mass_flow_rate_g_per_s") r.eq2 = v;
    if (k == "steady_mass_flow_rate_g_per_s") r.steady = v;
    if (k == "steady_r2") r.r2 = v;
    if (k == "discharged_fraction") r.fraction = v;
    if (k == "seed") r.seed = v;
  }
  fs::remove_all(opt.out_dir);
  return r;
}

// Tolerance, from the run-to-run scatter (4 seeds per level, this case, 2026-12-18): Eq. 2's rate
// 10.58 / 10.81 / 10.81 / 11.42 g/s at 1 G (mean 10.91, sd 3.3 %) and 5.671 / 5.485 / 5.546 /
// 5.199 g/s at 0.25 G (mean 5.475, sd 3.7 %): ratio of the means 1.992. With two seeds per level
// the ratio's sd is sqrt(3.3^2 + 3.7^2) / sqrt(2) = 3.5 % (0.07); the tolerance is 3 sd, 0.21.
// (Contact stiffness is the one thing not similar between the levels, E / (rho g d) differs 4x;
// the 4-seed ratio shows no effect of it beyond the scatter.) A rate going as g^0.4 (ratio 1.74)
// or g^0.6 (2.30) fails. The steady (20-80 %) rate is printed, not asserted: its line is less
// linear (R^2 down to 0.97) and it scatters more (sd 8 % at 1 G).
TEST(HourglassFlow, RateScalesAsSqrtG) {
  double one = 0.0, quarter = 0.0, one_s = 0.0, quarter_s = 0.0;
  std::vector<Rates> at_one, at_quarter;
  for (int seed : {1, 2}) {
    const Rates a = run_at(1.0, seed), b = run_at(0.25, seed);
    at_one.push_back(a);
    at_quarter.push_back(b);
    EXPECT_EQ(a.seed, seed);
    EXPECT_EQ(b.seed, seed);
    EXPECT_GT(a.fraction, 0.99) << "seed " << seed;
    EXPECT_GT(b.fraction, 0.99) << "seed " << seed;
    one += 0.5 * a.eq2;
    quarter += 0.5 * b.eq2;
    one_s += 0.5 * a.steady;
    quarter_s += 0.5 * b.steady;
    std::printf("seed %d: Eq. 2 %.4g g/s (1 G), %.4g g/s (0.25 G); steady %.4g, %.4g g/s\n", seed,
                a.eq2, b.eq2, a.steady, b.steady);
  }
  // two seeds, not one run twice: the beads are placed differently, so the steady rate (a line
  // fitted to every sample from 20 to 80 % discharged) differs. Eq. 2's rate may not: the same
  // mass leaves, and te is a sample time, so two runs can end on the same sample (both seeds give
  // 10.81 g/s at 1 G)
  EXPECT_NE(at_one[0].steady, at_one[1].steady);
  EXPECT_NE(at_quarter[0].steady, at_quarter[1].steady);
  // sqrt(1 / 0.25) = 2
  const double ratio = one / quarter, ratio_steady = one_s / quarter_s;
  RecordProperty("ratio_eq2", std::to_string(ratio));
  RecordProperty("ratio_steady", std::to_string(ratio_steady));
  std::printf("Eq. 2: %.4g / %.4g g/s = %.4f (sqrt 4 = 2); steady: %.4f\n", one, quarter, ratio,
              ratio_steady);
  EXPECT_NEAR(ratio, 2.0, 0.21);
}

}  // namespace
}  // namespace sg
