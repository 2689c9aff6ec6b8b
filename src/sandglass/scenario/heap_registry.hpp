#pragma once
// Framework entry points of the min_bulk_density and repose scenarios (registry.cpp).
#include <yaml-cpp/yaml.h>

#include <string>

#include "sandglass/io/yaml_reader.hpp"

namespace sg {
struct Case;
struct RunSummary;
}  // namespace sg

namespace sg::scenario {
namespace min_bulk_density {
void expand(const caseio::Reader& rd, YAML::Node& root, const YAML::Node& scen);
void check_analysis(const caseio::Reader& rd, const YAML::Node& analysis);
void analyze(const YAML::Node& analysis, const Case& c, const std::string& dir, RunSummary& s);
}  // namespace min_bulk_density
namespace repose {
void expand(const caseio::Reader& rd, YAML::Node& root, const YAML::Node& scen);
void check_analysis(const caseio::Reader& rd, const YAML::Node& analysis);
void analyze(const YAML::Node& analysis, const Case& c, const std::string& dir, RunSummary& s);
}  // namespace repose
}  // namespace sg::scenario
