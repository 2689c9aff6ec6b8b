#include "sandglass/scenario/heap_inputs.hpp"

#include <cmath>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/sphere.hpp"
#include "sandglass/insert/lattice.hpp"
#include "sandglass/scenario/inputs.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario::heap {

using caseio::is_map;
using caseio::is_seq;
using caseio::Reader;
using caseio::require;

HeapInputs read_heap_inputs(const Reader& rd, const YAML::Node& root, const YAML::Node& scen,
                            const std::string& type, const char* walls_why) {
  refuse_keys(rd, root, type,
              {{"walls", walls_why},
               {"fill", "the scenario fills the cylinder itself (scenario.mass)"},
               {"particles", "the scenario fills the cylinder itself (scenario.mass)"},
               {"insert", "the scenario fills the cylinder itself (scenario.mass)"},
               {"domain", "the scenario sets its own domain"},
               {"analysis", "the scenario writes its own analysis"}});
  HeapInputs in;
  in.material = read_material(rd, root, scen, "material", 0, type);
  in.wall_material = read_material(rd, root, scen, "wall_material", 1, type);
  in.particle_density = material_density(rd, root, in.material);
  const GravityLevel gl = read_g_level(rd, root, scen, type);
  in.g_level = gl.g_level;
  in.g = gl.g;
  in.coarse_grain = rd.number_or(scen, "scenario", "coarse_grain", Dim::none, 1.0);
  require(rd, std::isfinite(in.coarse_grain) && in.coarse_grain >= 1.0, scen["coarse_grain"],
          "scenario.coarse_grain", "must be >= 1 (diameters are multiplied by it)");
  in.seed = rd.integer_or(scen, "scenario", "seed", 1);
  const insert::SizeDistribution sizes = read_sizes(rd, scen);
  const std::vector<double>& d = sizes.diameters;
  const std::vector<double>& w = sizes.mass_fractions;
  double inv = 0.0, mean_d = 0.0;
  for (size_t k = 0; k < d.size(); ++k) {
    in.radii.push_back(0.5 * d[k] * in.coarse_grain);
    in.mass_fractions.push_back(w[k]);
    in.max_radius = std::fmax(in.max_radius, in.radii.back());
    const double m = sphere_mass(in.particle_density, in.radii.back());
    inv += w[k] / m;  // particles per kg of this size
    mean_d += w[k] * 2.0 * in.radii.back();
  }
  in.mean_mass = 1.0 / inv;
  in.mean_diameter = mean_d;
  return in;
}

YAML::Node copy_without_scenario(const YAML::Node& root) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : root)
    if (kv.first.Scalar() != "scenario") out[kv.first.Scalar()] = YAML::Clone(kv.second);
  return out;
}

double fill_spacing(const HeapInputs& in) {
  return 2.0 * in.max_radius * 1.06;
}

int64_t fill_capacity(const HeapInputs& in, Vec3 lo, Vec3 hi) {
  const double s = fill_spacing(in), jit = 0.02 * in.max_radius;
  auto sites = [&](double a, double b) {
    const double n = insert::lattice_sites(b - a, in.max_radius, jit, s);
    return n > 0.0 ? static_cast<int64_t>(n) : int64_t{0};
  };
  return sites(lo.x, hi.x) * sites(lo.y, hi.y) * sites(lo.z, hi.z);
}

YAML::Node fill_node(const HeapInputs& in, Vec3 lo, Vec3 hi, int64_t count) {
  YAML::Node f(YAML::NodeType::Map);
  f["material"] = in.material;
  f["radii"] = list_node(in.radii);
  f["mass_fractions"] = list_node(in.mass_fractions);
  f["min"] = vec3_node(lo);
  f["max"] = vec3_node(hi);
  f["spacing"] = number_node(fill_spacing(in));
  f["jitter"] = number_node(0.02 * in.max_radius);
  f["seed"] = in.seed;
  f["count"] = count;
  return f;
}

void merge_time_output(YAML::Node& out, const YAML::Node& root, double t_end,
                       double output_interval) {
  YAML::Node t = is_map(root["time"]) ? YAML::Clone(root["time"]) : YAML::Node(YAML::NodeType::Map);
  if (!t["end"].IsDefined()) t["end"] = t_end;
  if (!t["step"].IsDefined()) t["step"] = "auto";
  out["time"] = t;
  YAML::Node o =
      is_map(root["output"]) ? YAML::Clone(root["output"]) : YAML::Node(YAML::NodeType::Map);
  if (!o["interval"].IsDefined()) o["interval"] = output_interval;
  if (!o["particles_csv"].IsDefined()) o["particles_csv"] = false;
  if (!o["contacts_csv"].IsDefined()) o["contacts_csv"] = false;
  if (!o["vtk"].IsDefined()) o["vtk"] = true;
  out["output"] = o;
}

}  // namespace sg::scenario::heap
