#pragma once
// The run driver: initial state -> steps -> records at t = 0, every interval, and at the end.
#include <string>

#include "sandglass/io/case_file.hpp"
#include "sandglass/io/output.hpp"

namespace sg {

struct RunOptions {
  std::string out_dir;  // overrides the case's output.directory when not empty
  int threads = 0;      // 0: OpenMP default
  bool progress = true; // progress line on stderr when it is a terminal
};

// Runs the case to its end time, writing outputs. Throws RunError on an unstable run (after
// writing summary.json with status "failed").
RunSummary run_case(Case& c, const RunOptions& options);

// Output directory of a case: options.out_dir, else output.directory relative to the case folder.
std::string output_directory(const Case& c, const RunOptions& options);

}  // namespace sg
