#pragma once
// Scenarios: lab tests as one-block cases.
//
// A case with `scenario: {type: T, ...}` is an ordinary case whose missing parts the scenario
// writes: expansion is a YAML -> YAML transform (after the --set overrides, before parsing) that
// adds walls, insert, phases, probes, time and output defaults and an `analysis:` block, keeps
// every core key the user gave, and removes `scenario:`. `sandglass expand` prints the result,
// which is a plain case that runs the same way.
//
// After a completed run, an `analysis: {type: T, ...}` block (from the expansion, or written by
// hand) calls the type's analysis: it reads the run's outputs (probes.csv, the phases, the final
// state), adds named results to summary.json (RunSummary::results) and writes its CSV and PNG.
//
// One file per scenario in this folder; the table of types is in registry.cpp.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/io/yaml_reader.hpp"

namespace sg {
struct Case;
struct RunSummary;
struct RunOptions;
}  // namespace sg

namespace sg::scenario {

// A multi-run scenario (direct_shear): no single case but a plan of plain sub-runs (each in its
// own sub-directory), run by the type's driver. `rd` reads the user's file (its --set origins
// included), root is the tree after the overrides, base_dir the case file's folder.
struct MultiRunOutcome {
  std::string status = "completed";
  double wall_seconds = 0.0;
};
struct MultiRun {
  // every scenario key and every sub-case checked (InputError file:line:key or --set PATH)
  void (*check)(const caseio::Reader& rd, const YAML::Node& root, const std::string& base_dir);
  // the plain sub-cases, as a YAML stream (one document per sub-run, a comment naming it)
  std::string (*expand)(const caseio::Reader& rd, const YAML::Node& root,
                        const std::string& base_dir);
  // the output directory (output.directory relative to base_dir, default out)
  std::string (*out_dir)(const YAML::Node& root, const std::string& base_dir);
  MultiRunOutcome (*run)(const caseio::Reader& rd, const YAML::Node& root,
                         const std::string& base_dir, const std::string& out_dir,
                         const RunOptions& options);
};

struct ScenarioType {
  const char* name = "";
  // Complete root (a mapping: the user's keys, `scenario` among them) into a plain case. `scen`
  // is root["scenario"], a mapping with `type`; check its keys with rd (file:line:key errors).
  // The caller removes `scenario` afterwards. nullptr: the type has no scenario block.
  void (*expand)(const caseio::Reader& rd, YAML::Node& root, const YAML::Node& scen) = nullptr;
  // Check an `analysis:` block of this type at load time. nullptr: no analysis.
  void (*check_analysis)(const caseio::Reader& rd, const YAML::Node& analysis) = nullptr;
  // After a completed run: results into s, the type's CSV (and PNG) into dir. Errors thrown here
  // become warnings of the run (the run itself is done).
  void (*analyze)(const YAML::Node& analysis, const Case& c, const std::string& dir,
                  RunSummary& s) = nullptr;
  // A multi-run type has only this (expand, check_analysis and analyze are nullptr): the case
  // file is read by open_multi_run (multi_run.hpp), not by load_case_file.
  const MultiRun* multi_run = nullptr;
  // The version of `analyze`, written to summary.json as analysis_version. Raise it when a change
  // to the analysis changes its numbers (a heap fit, a rate's definition): a study then
  // re-analyses its stored runs of an older version from their final state (run/reanalyse.hpp)
  // instead of reusing stale results.
  int analysis_version = 0;
};

// The table of scenario types (registry.cpp). Mutable so that tests can add a type.
std::vector<ScenarioType>& scenario_types();
const ScenarioType* find_type(const std::string& name);

// Expand root["scenario"] in place (InputError for a bad block, naming file, line and key).
void expand_scenario(const caseio::Reader& rd, YAML::Node& root);

// The adhesion blocks of root's interactions state the real bead's adhesion: every one that has a
// model gets the scenario's coarse grain k as its `coarse_grain`, and its `coarse_grain_rule`
// (bond by default) scales the force for the coarse beads (model/model.hpp). An adhesion block
// that gives its own coarse_grain must give k (InputError at its file:line:key). The check
// alone, without setting anything: check_adhesion_coarse_grain.
void coarse_grain_adhesion(const caseio::Reader& rd, YAML::Node& root, double k);
void check_adhesion_coarse_grain(const caseio::Reader& rd, const YAML::Node& root, double k);

// Check root["analysis"] if present (type known, its keys valid).
void check_analysis(const caseio::Reader& rd, const YAML::Node& root);

// The analysis of a completed run of c (no-op without `analysis:`), results into s.
void run_analysis(const Case& c, const std::string& dir, RunSummary& s);

// ---- helpers for the scenarios' expansions and analyses

// A number as YAML text that reads back to the same double (shortest round trip), in SI.
YAML::Node number_node(double v);
// [x, y, z] in flow style.
YAML::Node vec3_node(Vec3 v);
YAML::Node list_node(const std::vector<double>& v);
// A mapping in flow style ({a: 1, b: 2}), for short generated entries.
YAML::Node flow_map();

// Refuse a user's key that the scenario writes itself: InputError at root[key] saying why.
void refuse_key(const caseio::Reader& rd, const YAML::Node& root, const char* key,
                const std::string& type, const std::string& why);

// Run the plotting script scripts/<script> (compiled in) on dir through run_plot
// (run/plot.hpp); when it draws nothing (python3 or matplotlib missing, a script error) add a
// warning to s and go on. args: more arguments after dir (numbers, say).
void run_plot_script(const std::string& script, const std::string& dir, RunSummary& s,
                     const std::vector<std::string>& args = {});

// probes.csv (time,probe,value) of a run: the time series of one probe, in file order.
struct Series {
  std::vector<double> t, v;
};
// All rows of the probe named `name` (probes.csv, or probes.csv.part of an unfinished run); empty
// if the file or the probe is missing.
Series read_probe(const std::string& dir, const std::string& name);

// Start and end (s) of the phase called name, from the run's phases.csv; false if not found.
bool read_phase(const std::string& dir, const std::string& name, double& start, double& end);

}  // namespace sg::scenario
