#pragma once
// `sandglass run CASE.yaml`: a plain case, a one-case scenario, or a multi-run scenario (direct
// shear, whose driver runs its sub-cases) from one file, as the command line and the Python
// module both run it.
#include <string>
#include <vector>

#include "sandglass/io/overrides.hpp"
#include "sandglass/run/runner.hpp"

namespace sg {

struct FileRunResult {
  std::string directory;  // where summary.json is
  std::string status;     // completed | interrupted | failed
  RunSummary summary;     // of a single run (a multi-run's is in directory/summary.json)
  bool multi = false;
};

// Run the case file at path (the built-in default case when path is empty; its outputs then go
// to out/default unless options.out_dir says otherwise). With announce, a line naming the run
// (and what insert blocks placed) goes to stderr first. Throws InputError for bad input and
// RunError when a guard stops a single run.
FileRunResult run_file(const std::string& path, const std::vector<Override>& overrides,
                       RunOptions options, bool announce);

}  // namespace sg
