#pragma once
// Angle of repose (scenario: {type: repose}): a heap formed by lifting a cylinder on a rough disc.
//
// Expansion (YAML -> YAML): a loose lattice falls into an open tube standing on a disc, settles,
// and the tube is lifted at a constant speed (`lift_speed`) until it clears the beads; the beads
// slump into a heap and settle. The disc is rough by friction: a base material made for the
// scenario (a copy of the wall material) whose interaction with the beads is the user's
// bead-wall interaction with static and dynamic friction set to `base_friction` (default 1), so
// the bottom layer cannot slide out; `base_material` names a material of the user's instead.
// Beads that roll off the disc's edge fall out of the run (domain sink).
//
// Analysis: the heap seen from the side along x and along y (surface = highest bead top per bin
// one mean diameter wide), each flank fitted by the same least-squares line as the hourglass
// (heap_angle.hpp), leaving out the toe (surface below `toe_fraction` of the apex height) and the
// apex (within `apex_margin`); angle_of_repose_left/right_deg from the x view, _front/_back_deg
// from the y view, angle_of_repose_deg their mean. Writes heap_profile.csv.
#include <yaml-cpp/yaml.h>

#include <string>

#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/scenario/scenario_results.hpp"
#include "sandglass/state/state.hpp"

namespace sg::scenario {

YAML::Node expand_repose(const caseio::Reader& rd, const YAML::Node& root);

ScenarioResults analyse_repose(const caseio::Reader& rd, const YAML::Node& analysis,
                               const State& final_state, double initial_mass,
                               const std::string& out_dir);

}  // namespace sg::scenario
