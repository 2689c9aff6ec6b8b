#pragma once
// Servo walls (Wall::has_servo): once a step, each moves along its normal towards its target
// force; the gain is relaxation / (dt x the summed Hertz stiffness of its contacts), stable for
// any stiffness. The offset and its rate live in State (wall_offset, wall_offset_rate).
#include "sandglass/model/model.hpp"
#include "sandglass/state/state.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {

void update_servos(const Model& model, State& state, const Workspace& ws);

}  // namespace sg
