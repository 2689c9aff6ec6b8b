#pragma once
// The run driver: initial state -> steps -> records at t = 0, every interval, and at the end;
// checkpoints every checkpoint interval and when asked to stop (SIGINT / SIGTERM).
#include <csignal>
#include <functional>
#include <string>

#include "sandglass/io/case_file.hpp"
#include "sandglass/io/output.hpp"

namespace sg {

struct RunOptions {
  std::string out_dir;   // overrides the case's output.directory when not empty
  int threads = 0;       // 0: OpenMP default
  // Let the run drop to one thread while that is faster (another job holds a core) and come back
  // (run/thread_governor.hpp); the numbers are the same either way. Off with the environment
  // variable SANDGLASS_ADAPTIVE_THREADS=0.
  bool adaptive_threads = true;
  // Tests: switch between one thread and `threads` every this many 64-step windows instead
  // (0: the governor decides), to show that a change of thread count mid-run changes no number.
  int alternate_threads = 0;
  bool progress = true;  // progress line on stderr when it is a terminal
  // set (by a signal handler) to make the run write a checkpoint and return "interrupted"
  const volatile std::sig_atomic_t* stop = nullptr;
  // called when a run completes, after its CSV files are closed and before summary.json is
  // written: an analysis (scenario/) reads the final state in c and the files in dir and adds
  // its results to the summary. An exception from it fails the run (status "failed").
  std::function<void(const Case& c, const std::string& dir, RunSummary& summary)> analyze;
};

// Name of the checkpoint file inside the output directory.
inline constexpr const char* kCheckpointFile = "checkpoint.bin";

// Runs the case to its end time (or the end of its last phase), writing outputs; c.state is the
// final state afterwards. Throws RunError on an unstable run (after
// writing summary.json with status "failed"; the last checkpoint is the last good state).
RunSummary run_case(Case& c, const RunOptions& options);

// Continue the run whose outputs are in directory dir from its checkpoint. If case_file is not
// empty, it must be the case the checkpoint was made from (its text, or its expansion with the
// given --set overrides).
RunSummary resume_run(const std::string& dir, const std::string& case_file,
                      const RunOptions& options, const std::vector<Override>& overrides = {});

// Output directory of a case: options.out_dir, else output.directory relative to the case folder.
std::string output_directory(const Case& c, const RunOptions& options);

}  // namespace sg
