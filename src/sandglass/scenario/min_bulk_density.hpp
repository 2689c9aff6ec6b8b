#pragma once
// Minimum bulk density by the funnel method of JIS A 1224 (scenario: {type: min_bulk_density}).
//
// Expansion (YAML -> YAML, before the case is parsed): a cylindrical mould (analytic floor disc
// and wall) and a funnel (nozzle tube, cone, reservoir tube) whose nozzle starts on the mould's
// floor, filled from a loose lattice in the reservoir; once the funnel is full it is lifted at a
// constant speed slow enough that the nozzle's outflow (a Beverloo estimate) outruns it, so the
// nozzle outlet stays buried at the apex of the growing heap and the grains are laid down rather
// than dropped; it stops `overfill` above the rim, enough for the heap to cover the whole mould,
// and the run ends after a settling time. What spills over the rim falls past the floor disc and
// leaves the run (domain sink).
//
// Strike-off without impact: nothing touches the bed; the analysis counts each sphere with the
// part of its volume below the rim plane (a spherical cap), so the mould content is exactly what
// a perfect straightedge at the rim would leave, without disturbing the bed underneath.
//
// Results: bulk_density_g_per_cm3 = mass in the mould below the rim / mould volume, and
// packing_fraction = solid volume there / mould volume (plus the same in a core away from the
// floor, wall and rim, and the inputs). Writes mould_profile.csv (packing fraction per height).
#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/scenario/scenario_results.hpp"
#include "sandglass/state/state.hpp"

namespace sg::scenario {

// The complete plain case for a case whose `scenario` block has type min_bulk_density.
YAML::Node expand_min_bulk_density(const caseio::Reader& rd, const YAML::Node& root);

// A vertical cylinder: floor centre, radius, height.
struct Mould {
  Vec3 base;
  double radius = 0.0, height = 0.0;
};

// Fraction of a sphere's volume below the plane at signed height s above its centre
// (0 for s <= -r, 1 for s >= r).
double sphere_fraction_below(double s, double r);

struct MouldContent {
  double mass = 0.0;          // kg, each sphere weighted by its part between floor and rim
  double solid_volume = 0.0;  // m^3
  double volume = 0.0;        // the region's volume (m^3)
  size_t particles = 0;       // spheres with some volume counted
};

// Spheres whose centres lie inside the radius count with the part of their volume between the
// planes z0 and z1 (relative to the mould's floor): exact in height, by centre across the radius.
MouldContent mould_content(const Particles& p, const Mould& mould, double radius, double z0,
                           double z1);

// The analysis: reads `analysis: {type: min_bulk_density, ...}` (written by the expansion; the
// user may write it too) and evaluates the final state. initial_mass: all the mass the case
// started with (kg). Writes out_dir/mould_profile.csv when out_dir is not empty.
ScenarioResults analyse_min_bulk_density(const caseio::Reader& rd, const YAML::Node& analysis,
                                         const State& final_state, double initial_mass,
                                         const std::string& out_dir);

}  // namespace sg::scenario
