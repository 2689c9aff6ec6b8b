// The table of scenario types: one line per scenario (its file in this folder).
#include "sandglass/scenario/direct_shear.hpp"
#include "sandglass/scenario/heap_registry.hpp"
#include "sandglass/scenario/hourglass.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario {

std::vector<ScenarioType>& scenario_types() {
  static std::vector<ScenarioType> table = {
      {.name = "hourglass",
       .expand = hourglass::expand,
       .check_analysis = hourglass::check_analysis,
       .analyze = hourglass::analyze,
       .analysis_version = 1},
      {.name = "min_bulk_density",
       .expand = min_bulk_density::expand,
       .check_analysis = min_bulk_density::check_analysis,
       .analyze = min_bulk_density::analyze,
       .analysis_version = 1},
      {.name = "repose",
       .expand = repose::expand,
       .check_analysis = repose::check_analysis,
       .analyze = repose::analyze,
       .analysis_version = 1},
      // several plain cases, one per sub-directory (scenario/multi_run.hpp)
      {.name = "direct_shear", .multi_run = &kDirectShearRuns},
  };
  return table;
}

}  // namespace sg::scenario
