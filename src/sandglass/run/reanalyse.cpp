#include "sandglass/run/reanalyse.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sandglass/core/error.hpp"
#include "sandglass/io/checkpoint.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg {

namespace {

std::string scenario_of(const RunSummary& s) {
  for (const auto& [k, v] : s.result_texts)
    if (k == "scenario") return v;
  return "";
}

}  // namespace

int current_analysis_version(const RunSummary& s) {
  const scenario::ScenarioType* t = scenario::find_type(scenario_of(s));
  return t && t->analyze ? t->analysis_version : -1;
}

int stored_analysis_version(const RunSummary& s) {
  for (const auto& [k, v] : s.results)
    if (k == "analysis_version" && std::isfinite(v)) return static_cast<int>(v);
  return 0;
}

RunSummary reanalyse_run(const std::string& dir) {
  RunSummary s = read_summary(dir);
  if (s.status != "completed")
    throw RunError(dir + "/summary.json: the run's status is " + s.status +
                   "; only a completed run is re-analysed");
  Checkpoint k = read_checkpoint(dir + "/" + kCheckpointFile);
  Case c = load_case_text(k.case_text, k.case_name, k.base_dir);
  c.state = std::move(k.state);
  if (!c.analysis.IsDefined() || !c.analysis.IsMap())
    throw RunError(dir + ": the run's case has no analysis block; nothing to re-analyse");
  const std::string type = c.analysis["type"].Scalar();
  // what the old analysis wrote: its results and its warnings (each begins with its type)
  s.results.clear();
  s.result_texts.clear();
  std::erase_if(s.warnings, [&](const std::string& w) {
    return w.starts_with(type + ": ") || w.starts_with("analysis " + type + " failed");
  });
  scenario::run_analysis(c, dir, s);
  write_summary(dir, s);
  return s;
}

}  // namespace sg
