#pragma once
// Test support for the heap scenarios: expand a scenario case, run the plain case it becomes and
// apply its analysis to the final state (what `sandglass run` does once scenario dispatch is
// wired; kept here so the physics tests do not depend on the CLI).
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/scenario/min_bulk_density.hpp"
#include "sandglass/scenario/repose.hpp"

namespace sg::testing {

struct HeapRun {
  scenario::ScenarioResults results;
  RunSummary summary;
};

inline YAML::Node expand_heap_scenario(const std::string& text, const std::string& name) {
  const YAML::Node root = YAML::Load(text);
  caseio::Reader rd(name);
  const std::string type = rd.text(root["scenario"], "scenario", "type");
  return type == "repose" ? scenario::expand_repose(rd, root)
                          : scenario::expand_min_bulk_density(rd, root);
}

// out_dir empty: no output files (outputs switched off).
inline HeapRun run_heap_scenario(const std::string& text, const std::string& name,
                                 const std::string& out_dir, int threads = 1) {
  YAML::Node plain = expand_heap_scenario(text, name);
  const YAML::Node analysis = YAML::Clone(plain["analysis"]);
  plain.remove("analysis");
  if (out_dir.empty()) {
    plain["output"]["vtk"] = false;
    plain["output"]["particles_csv"] = false;
    plain["output"]["contacts_csv"] = false;
    plain["output"]["walls_csv"] = false;
    plain["checkpoint"]["enabled"] = false;
  }
  YAML::Emitter em;
  em << plain;
  Case c = load_case_text(em.c_str(), name + " (expanded)", ".");
  double mass0 = 0.0;
  for (double m : c.state.particles.mass) mass0 += m;
  namespace fs = std::filesystem;
  const fs::path scratch =
      fs::temp_directory_path() / ("sandglass_heap_" + std::to_string(::getpid()));
  RunOptions ro;
  ro.out_dir = out_dir.empty() ? scratch.string() : out_dir;
  ro.threads = threads;
  ro.progress = false;
  HeapRun r;
  r.summary = run_case(c, ro);
  if (out_dir.empty()) {
    std::error_code ec;
    fs::remove_all(scratch, ec);
  }
  caseio::Reader rd(name + " (expanded)");
  const std::string type = analysis["type"].as<std::string>();
  r.results = type == "repose"
                  ? scenario::analyse_repose(rd, analysis, c.state, mass0, out_dir)
                  : scenario::analyse_min_bulk_density(rd, analysis, c.state, mass0, out_dir);
  return r;
}

}  // namespace sg::testing
