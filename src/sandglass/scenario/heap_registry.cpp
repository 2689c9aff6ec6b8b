// The minimum bulk density and repose scenarios in the table of scenario types: thin adapters
// from the framework's expand / check_analysis / analyze to the scenarios' own functions
// (min_bulk_density.cpp, repose.cpp).
#include "sandglass/scenario/heap_registry.hpp"

#include <cstdio>

#include "sandglass/io/output.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/scenario/min_bulk_density.hpp"
#include "sandglass/scenario/repose.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario {
namespace {

using caseio::Reader;
using Expand = YAML::Node (*)(const Reader&, const YAML::Node&);
using Analyse = ScenarioResults (*)(const Reader&, const YAML::Node&, const State&, double,
                                    const std::string&);

// The expansion's sections into the user's root, and the scenario's coarse grain into its
// adhesion blocks (a real bead's adhesion, scaled by its coarse_grain_rule).
void merge_into(const Reader& rd, YAML::Node& root, const YAML::Node& out) {
  const double k =
      rd.number_or(root["scenario"], "scenario", "coarse_grain", sg::Dim::none, 1.0);
  check_adhesion_coarse_grain(rd, root, k);  // on the user's nodes: their lines
  for (const auto& kv : out) root[kv.first.Scalar()] = kv.second;
  coarse_grain_adhesion(rd, root, k);
}

// The analysis keys are checked by running the analysis on an empty state (it reads its keys
// first and finds nothing to measure).
void check_with(Analyse analyse, const Reader& rd, const YAML::Node& a) {
  YAML::Node b = YAML::Clone(a);
  b.remove("plot");
  const State empty;
  (void)analyse(rd, b, empty, 0.0, "");
}

void analyze_with(Analyse analyse, const YAML::Node& a, const Case& c, const std::string& dir,
                  RunSummary& s) {
  const Reader rd(c.file);
  const bool plot = rd.flag_or(a, "analysis", "plot", true);
  YAML::Node b = YAML::Clone(a);
  b.remove("plot");
  const Case c0 = load_case_text(c.text, c.file, c.base_dir);  // the mass before the sink
  double m0 = 0.0;
  for (double m : c0.state.particles.mass) m0 += m;
  const ScenarioResults r = analyse(rd, b, c.state, m0, dir);
  for (const auto& kv : r.numbers) s.results.push_back(kv);
  for (const auto& kv : r.texts) s.result_texts.push_back(kv);
  for (const std::string& w : r.warnings) {
    s.warnings.push_back(w);
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  }
  if (plot) run_plot_script("plot_heap.py", dir, s);
}

}  // namespace

namespace min_bulk_density {
void expand(const Reader& rd, YAML::Node& root, const YAML::Node&) {
  merge_into(rd, root, expand_min_bulk_density(rd, root));
}
void check_analysis(const Reader& rd, const YAML::Node& a) {
  check_with(analyse_min_bulk_density, rd, a);
}
void analyze(const YAML::Node& a, const Case& c, const std::string& dir, RunSummary& s) {
  analyze_with(analyse_min_bulk_density, a, c, dir, s);
}
}  // namespace min_bulk_density

namespace repose {
void expand(const Reader& rd, YAML::Node& root, const YAML::Node&) {
  merge_into(rd, root, expand_repose(rd, root));
}
void check_analysis(const Reader& rd, const YAML::Node& a) {
  check_with(analyse_repose, rd, a);
}
void analyze(const YAML::Node& a, const Case& c, const std::string& dir, RunSummary& s) {
  analyze_with(analyse_repose, a, c, dir, s);
}
}  // namespace repose

}  // namespace sg::scenario
