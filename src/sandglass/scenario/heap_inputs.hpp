#pragma once
// Keys shared by the heap-forming scenarios (min_bulk_density, repose): the particle and wall
// materials, gravity by g_level, the size distribution with its coarse-grain factor, the seed;
// the fill block and the time and output blocks of their expansions. Internal to scenario/.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/model/model.hpp"

namespace sg::scenario::heap {

struct HeapInputs {
  std::string material, wall_material;  // names in the case's materials
  double particle_density = 0.0;        // kg/m^3
  double g_level = 1.0;                 // G
  double g = kG0;                       // |gravity| (m/s^2)
  std::vector<double> radii;            // after coarse graining (m)
  std::vector<double> mass_fractions;
  double coarse_grain = 1.0;
  int64_t seed = 1;
  double mean_mass = 0.0;  // mean particle mass of the distribution (kg, by number)
  double max_radius = 0.0, mean_diameter = 0.0;  // mass-weighted mean diameter (m)
};

// Reads scenario.{material, wall_material, g_level, diameters, mass_fractions, coarse_grain,
// seed} against the case's materials and gravity (gravity given together with g_level is
// refused; gravity alone sets g_level = |gravity| / g_E; neither: 1 G along -z).
// `type` names the scenario in messages. The common readers are scenario/inputs.hpp's. The keys
// a heap scenario writes itself are refused first (walls_why: what it builds instead).
HeapInputs read_heap_inputs(const caseio::Reader& rd, const YAML::Node& root,
                            const YAML::Node& scen, const std::string& type, const char* walls_why);

// A copy of the case without `scenario`, for the expansion to complete.
YAML::Node copy_without_scenario(const YAML::Node& root);

// A `fill:` block with the distribution in the box [lo, hi] of at most `count` particles.
YAML::Node fill_node(const HeapInputs& in, Vec3 lo, Vec3 hi, int64_t count);
// Lattice sites a fill_node box holds (the same rule as the case parser's fill).
int64_t fill_capacity(const HeapInputs& in, Vec3 lo, Vec3 hi);
double fill_spacing(const HeapInputs& in);

// time, output and checkpoint blocks: the user's keys win, the scenario fills in the rest.
void merge_time_output(YAML::Node& out, const YAML::Node& root, double t_end,
                       double output_interval);

}  // namespace sg::scenario::heap
