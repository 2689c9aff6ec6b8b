#pragma once
// Test support for the direct shear physics tests: a small box of Table 1 alumina at k = 6
// (mean d = 1.548 mm) between steel walls, and one dense and one loose packing sheared in it.
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "sandglass/scenario/direct_shear.hpp"

namespace sg::testing {

// 15.5 mm long (10 mean diameters), `width` wide, 14 mm high; extra: more scenario keys, each
// line indented by two spaces.
inline std::string shear_box_case(const std::string& width, const std::string& extra) {
  return R"(scenario:
  type: direct_shear
  packing: [dense, loose]
  coarse_grain: 6
  box_length: 15.5 mm
  box_width: )" + width +
         R"(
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

// What the dense and the loose run of one seed give, at the same lid stress.
struct Packings {
  double peak_d = 0.0, peak_l = 0.0;          // Pa: peak shear stress
  double mu_peak_d = 0.0, mu_peak_l = 0.0;    // peak shear stress / normal stress there
  double mu_res_d = 0.0, mu_res_l = 0.0;      // residual shear stress / normal stress
  double dil_d = 0.0, dil_l = 0.0;            // m: lid travel up during the shear
  bool completed = false;
};

// Both packings sheared at 5 kPa to 6.9 mm (45 % of the box), inertial number 2e-3, one thread.
inline Packings shear_both(const std::string& width, int seed) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / ("sg_direct_shear_" + std::to_string(seed) +
                                                        "_" + std::to_string(::getpid())))
                              .string();
  fs::remove_all(dir);
  const YAML::Node root = YAML::Load(shear_box_case(
      width, "  normal_stress: 5 kPa\n  shear_displacement: 6.9 mm\n  inertial_number: 2e-3\n"
             "  seed: " +
                 std::to_string(seed) + "\n"));
  RunOptions o;
  o.progress = false;
  o.threads = 1;
  Packings p;
  p.completed = scenario::run_direct_shear(root, "small.yaml", dir, o).status == "completed";
  const YAML::Node runs = YAML::LoadFile(dir + "/summary.json")["runs"];  // JSON is YAML
  int seen = 0;
  for (const YAML::Node& r : runs) {
    const bool dense = r["packing"].as<std::string>() == "dense";
    auto num = [&](const char* k) { return r[k].as<double>(); };
    (dense ? p.peak_d : p.peak_l) = num("peak_shear_strength_pa");
    (dense ? p.mu_peak_d : p.mu_peak_l) =
        num("peak_shear_strength_pa") / num("peak_normal_stress_pa");
    (dense ? p.mu_res_d : p.mu_res_l) =
        num("residual_shear_strength_pa") / num("residual_normal_stress_pa");
    (dense ? p.dil_d : p.dil_l) = num("dilation_m");
    seen |= dense ? 1 : 2;
  }
  p.completed = p.completed && seen == 3;
  fs::remove_all(dir);
  return p;
}

}  // namespace sg::testing
