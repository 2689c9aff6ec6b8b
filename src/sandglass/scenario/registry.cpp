// The table of scenario types: one line per scenario (its file in this folder).
#include "sandglass/scenario/hourglass.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario {

std::vector<ScenarioType>& scenario_types() {
  static std::vector<ScenarioType> table = {
      {"hourglass", hourglass::expand, hourglass::check_analysis, hourglass::analyze},
  };
  return table;
}

}  // namespace sg::scenario
