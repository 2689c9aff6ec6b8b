#pragma once
// Re-running a finished run's analysis without re-running its steps: the `analysis:` block of
// the case is applied again to the final state in the run's checkpoint and to the time series
// the run wrote (probes.csv, phases.csv), and summary.json is rewritten with the new results
// and the analysis_version of the code that made them (scenario.hpp, ScenarioType). A study
// does this for each stored run whose analysis is older than the engine's, so a changed heap fit
// or rate definition cannot hide in its cache.
#include <string>

#include "sandglass/io/output.hpp"

namespace sg {

// The analysis_version this engine writes for the run in dir: that of the scenario type named
// by its summary.json ("scenario"); -1 when the run has no analysis of a known type (nothing to
// re-analyse).
int current_analysis_version(const RunSummary& s);

// The version the stored run's results come from (0 when summary.json has none: written before
// analyses were versioned).
int stored_analysis_version(const RunSummary& s);

// Re-analyse the completed run in dir (its checkpoint.bin is the final state): the results and
// the analysis's warnings of summary.json are replaced, everything else is kept. Returns the new
// summary. Throws RunError when dir holds no completed run with a final checkpoint.
RunSummary reanalyse_run(const std::string& dir);

}  // namespace sg
