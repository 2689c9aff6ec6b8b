// The table of scenario types (scenario/registry.cpp) and its adapters: an `analysis:` block of
// each heap type, read and checked when the case is loaded, run through run_analysis (the path of
// every run) on a final state of known answer, gives that answer, the inputs' mass and the
// analysis's version in the summary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "sandglass/io/output.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// One bead (its mass is the inputs' mass the adapters report) and the analysis block.
Case case_with(const std::string& analysis) {
  const std::string text = R"(time: {end: 1 ms, step: 1e-6 s}
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34, dynamic_friction: 0.34}
particles:
  - {material: alumina, radius: 1 mm, position: [0, 0, 0.05]}
analysis: )" + analysis + "\n";
  return load_case_text(text, "registry.yaml", ".");
}

double result(const RunSummary& s, const std::string& k) {
  for (const auto& [key, v] : s.results)
    if (key == k) return v;
  return NAN;
}

std::string scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("sg_registry_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

TEST(ScenarioRegistry, EveryTypeIsInTheTableOnce) {
  for (const char* name : {"hourglass", "min_bulk_density", "repose", "direct_shear"}) {
    const ScenarioType* t = find_type(name);
    ASSERT_NE(t, nullptr) << name;
    // a one-case type has the three, a multi-run type none of them
    EXPECT_EQ(t->expand != nullptr, t->multi_run == nullptr) << name;
    EXPECT_EQ(t->analyze != nullptr, t->multi_run == nullptr) << name;
    if (t->analyze) {
      EXPECT_GE(t->analysis_version, 1) << name;
    }
  }
  EXPECT_EQ(find_type("no_such"), nullptr);
}

TEST(ScenarioRegistry, MinBulkDensityAdapterMeasuresAColumnInItsTube) {
  // 30 touching spheres stacked in the tube they fit: packing fraction 2/3 exactly
  const double d = 1.5e-3;
  Case c = case_with(
      "{type: min_bulk_density, mould: {base: [0, 0, 0], radius: 0.00075, height: 0.015}, "
      "plot: false}");
  Particles p;
  for (int k = 0; k < 30; ++k) p.add(0, 0.5 * d, 3827.0, {0, 0, 0.5 * d + k * d}, {}, {});
  c.state.particles = p;
  RunSummary s;
  const std::string dir = scratch("mould");
  run_analysis(c, dir, s);
  EXPECT_NEAR(result(s, "packing_fraction"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(result(s, "bulk_density_g_per_cm3"), 3.827 * 2.0 / 3.0, 1e-9);
  // the inputs' mass: the case's one bead of 1 mm radius, reloaded from the case's text
  EXPECT_NEAR(result(s, "total_mass_g"), 3827.0 * 4.0 / 3.0 * kPi * 1e-9 * 1e3, 1e-12);
  EXPECT_EQ(result(s, "analysis_version"), find_type("min_bulk_density")->analysis_version);
  EXPECT_TRUE(fs::exists(dir + "/mould_profile.csv"));
  fs::remove_all(dir);
}

TEST(ScenarioRegistry, ReposeAdapterMeasuresAConeOfKnownAngle) {
  // a cone of 28 degrees made of a layer of surface spheres on the floor
  const double t = std::tan(28.0 * kPi / 180.0), rad = 0.1e-3, H = 10e-3, Rb = H / t;
  Case c = case_with("{type: repose, base: [0, 0, 0], extent: " + std::to_string(Rb) +
                     ", bin_width: 0.376 mm, apex_margin: 1 mm, toe_fraction: 0.15, plot: false}");
  Particles p;
  for (double px = -Rb; px <= Rb; px += 0.2e-3)
    for (double py = -Rb; py <= Rb; py += 0.2e-3) {
      const double rho = std::sqrt(px * px + py * py);
      if (rho <= Rb) p.add(0, rad, 3827.0, {px, py, H - t * rho - rad}, {}, {});
    }
  c.state.particles = p;
  RunSummary s;
  const std::string dir = scratch("repose");
  run_analysis(c, dir, s);
  // bins 0.376 mm wide sample the lattice of tops at 0.2 mm: within 0.5 degree
  EXPECT_NEAR(result(s, "angle_of_repose_deg"), 28.0, 0.5);
  EXPECT_EQ(result(s, "analysis_version"), find_type("repose")->analysis_version);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sg::scenario
