// The table of scenario types: one line per scenario (its file in this folder).
#include "sandglass/scenario/direct_shear.hpp"
#include "sandglass/scenario/heap_registry.hpp"
#include "sandglass/scenario/hourglass.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario {

std::vector<ScenarioType>& scenario_types() {
  static std::vector<ScenarioType> table = {
      {"hourglass", hourglass::expand, hourglass::check_analysis, hourglass::analyze},
      {"min_bulk_density", min_bulk_density::expand, min_bulk_density::check_analysis,
       min_bulk_density::analyze},
      {"repose", repose::expand, repose::check_analysis, repose::analyze},
      // several plain cases, one per sub-directory (scenario/multi_run.hpp)
      {"direct_shear", nullptr, nullptr, nullptr, &kDirectShearRuns},
  };
  return table;
}

}  // namespace sg::scenario
