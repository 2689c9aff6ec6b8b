#pragma once
// What a scenario's analysis adds to summary.json: flat named numbers (units in the names),
// texts, and warnings.
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace sg::scenario {

struct ScenarioResults {
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::pair<std::string, std::string>> texts;
  std::vector<std::string> warnings;
  void add(const std::string& name, double value) { numbers.emplace_back(name, value); }
  double get(const std::string& name) const {
    for (const auto& [k, v] : numbers)
      if (k == name) return v;
    return std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace sg::scenario
