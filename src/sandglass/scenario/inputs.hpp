#pragma once
// The keys every scenario reads the same way: the bead sizes (Table 1 of the reference by
// default, one reader with one set of limits), the materials it names from the case's
// `materials:`, and the refusal of keys the scenario writes itself. Internal to scenario/; with it
// come scenario.hpp's YAML builders (number_node, vec3_node, list_node, flow_map).
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <string>
#include <utility>

#include "sandglass/core/constants.hpp"
#include "sandglass/insert/insert.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario {

// Table 1 of the reference (alumina beads): 222, 258 and 294 um at 27.4, 45.2 and 27.4 % by mass
// (the three representative sizes of its Gaussian distribution). The default of every scenario.
insert::SizeDistribution table1_sizes();

// scenario.diameters and scenario.mass_fractions (lengths, and fractions by mass), before coarse
// graining. Both or neither (neither: table1_sizes()); as many fractions as diameters, at least
// one; each diameter finite and > 0, each fraction finite and >= 0, the fractions summing to 1
// within 1e-6. InputError at the offending entry's file:line:key.
insert::SizeDistribution read_sizes(const caseio::Reader& rd, const YAML::Node& scen);

// The name of a material of the case that scenario.<key> gives (InputError when the case has no
// such material), or, without the key, the case's material number `fallback` (0-based, the last
// one if there are fewer). InputError when the case has no materials: `type` names the scenario.
std::string read_material(const caseio::Reader& rd, const YAML::Node& root, const YAML::Node& scen,
                          const char* key, size_t fallback, const std::string& type);

// materials.<name>.density (kg/m^3, > 0).
double material_density(const caseio::Reader& rd, const YAML::Node& root, const std::string& name);

// The gravity level of a scenario that runs under vertical gravity: scenario.g_level (G, > 0), or
// the case's own `gravity` (along -z; g_level = |gravity| / g0), not both (InputError naming
// both lines); neither: 1 G.
struct GravityLevel {
  double g_level = 1.0;       // G
  double g = kG0;             // |gravity| (m/s^2): the case's, or g_level g0
  bool from_gravity = false;  // the case's `gravity` gave it
};
GravityLevel read_g_level(const caseio::Reader& rd, const YAML::Node& root, const YAML::Node& scen,
                          const std::string& type);

// The case keys the scenario writes itself, each with why: one given by the user is refused at
// its file:line ("not allowed with scenario type T: why").
void refuse_keys(const caseio::Reader& rd, const YAML::Node& root, const std::string& type,
                 std::initializer_list<std::pair<const char*, const char*>> keys);

}  // namespace sg::scenario
