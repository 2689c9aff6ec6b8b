// Direct shear scenario, physics (label long: the full runs; the default suite's cheaper version
// is direct_shear_test.cpp): sheared at the same normal stress, a dense packing has the higher
// peak strength, dilates, and ends at the same residual stress ratio as a loose one.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/scenario/direct_shear.hpp"

namespace sg::scenario {
namespace {

namespace fs = std::filesystem;

// A small box of Table 1 beads at k = 6 (d = 1.548 mm): 10 x 12 diameters, 9 deep (1,331
// beads); extra gives the normal stress and the shear keys. At 6 diameters wide (~650 beads) the
// residual stress fluctuated so much that the tolerance below came out at 0.284 (above the 0.25
// that makes the comparison mean something); twice the width halves the variance of the mean
// stress on the shear plane: 0.128 measured (2026-12-18).
std::string small_case(const std::string& extra) {
  return R"(scenario:
  type: direct_shear
  packing: [dense, loose]
  coarse_grain: 6
  box_length: 15.5 mm
  box_width: 18.6 mm
  height: 14 mm
)" + extra +
         R"(materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
  - materials: [alumina, steel]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
output: {vtk: false}
)";
}

YAML::Node summary(const std::string& dir) {
  return YAML::LoadFile(dir + "/summary.json");  // JSON is YAML
}

// Label long (65 s on a free core): both packings sheared at 5 kPa to 45 % of the box length.
// Measured 2026-12-18: peaks dense 7,332 Pa (tau/sigma 0.746), loose 3,437 Pa (0.711); residual
// tau/sigma dense 0.598, loose 0.707 (difference 0.109, tolerance 0.128); dilation dense
// +0.66 mm, loose -0.58 mm.
TEST(DirectShearLong, DenseHasTheHigherPeakAndTheSameResidual) {
  // one folder per process: another checkout's suite may run this test at the same time
  const std::string dir =
      (fs::temp_directory_path() / ("sg_direct_shear_long_" + std::to_string(getpid()))).string();
  fs::remove_all(dir);
  const YAML::Node root = YAML::Load(small_case(
      "  normal_stress: 5 kPa\n  shear_displacement: 6.9 mm\n  inertial_number: 2e-3\n"));
  RunOptions o;
  o.progress = false;
  ASSERT_EQ(run_direct_shear(root, "small.yaml", dir, o).status, "completed");
  const YAML::Node runs = summary(dir)["runs"];
  ASSERT_EQ(runs.size(), 2u);
  const YAML::Node d = runs[0]["packing"].as<std::string>() == "dense" ? runs[0] : runs[1];
  const YAML::Node l = runs[0]["packing"].as<std::string>() == "dense" ? runs[1] : runs[0];
  auto num = [](const YAML::Node& r, const char* k) { return r[k].as<double>(); };
  const double peak_d = num(d, "peak_shear_strength_pa"), peak_l = num(l, "peak_shear_strength_pa");
  // stress ratios on the shear plane (its normal stress differs between the two: the box walls
  // pull a dilating packing down and hold a contracting one up by friction)
  const double mu_peak_d = peak_d / num(d, "peak_normal_stress_pa");
  const double mu_peak_l = peak_l / num(l, "peak_normal_stress_pa");
  const double mu_res_d =
      num(d, "residual_shear_strength_pa") / num(d, "residual_normal_stress_pa");
  const double mu_res_l =
      num(l, "residual_shear_strength_pa") / num(l, "residual_normal_stress_pa");
  std::printf(
      "peak: dense %.0f Pa (tau/sigma %.3f), loose %.0f Pa (%.3f); residual tau/sigma: "
      "dense %.3f, loose %.3f; dilation: dense %.3g m, loose %.3g m\n",
      peak_d, mu_peak_d, peak_l, mu_peak_l, mu_res_d, mu_res_l, num(d, "dilation_m"),
      num(l, "dilation_m"));
  // same lid stress: the dense packing is stronger at its peak, by more than its scatter
  EXPECT_GT(peak_d, peak_l + 2.0 * num(d, "residual_std_pa"));
  EXPECT_GT(mu_peak_d, mu_peak_l);
  // dense dilates, loose contracts
  EXPECT_GT(num(d, "dilation_m"), 0.0);
  EXPECT_LT(num(l, "dilation_m"), num(d, "dilation_m"));
  // residual: the same stress ratio within twice the combined standard error of the two means.
  // The stress fluctuates over about a mean diameter of displacement (1.548 mm), so the residual
  // window (the last 25 %, 1.7 mm) holds about one independent sample: the standard error is
  // the fluctuation's standard deviation itself (relative to the normal stress).
  const double se_d = num(d, "residual_std_pa") / num(d, "residual_normal_stress_pa");
  const double se_l = num(l, "residual_std_pa") / num(l, "residual_normal_stress_pa");
  const double tol = 2.0 * std::sqrt(se_d * se_d + se_l * se_l);
  std::printf("residual ratio difference %.3f, tolerance %.3f\n", std::fabs(mu_res_d - mu_res_l),
              tol);
  EXPECT_LT(std::fabs(mu_res_d - mu_res_l), tol);
  EXPECT_LT(tol, 0.25);  // the comparison means something
  for (double mu : {mu_res_d, mu_res_l}) {
    EXPECT_GT(mu, 0.3);
    EXPECT_LT(mu, 0.8);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sg::scenario
