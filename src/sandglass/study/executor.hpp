#pragma once
// Running the study's cases. A run is one scenario case with `--set` overrides; its identity is
// the FNV-1a 64 hash of its complete expanded case text (`sandglass expand`), so a run is never
// made twice: it lives in OUT/runs/KEY/ (case.yaml, summary.json, outputs, log.txt) and a
// summary.json whose status is completed or failed is reused as it is.
//
// Executor is the study's only way to get results: ProcessExecutor runs child processes
// (`sandglass run OUT/runs/KEY/case.yaml --out OUT/runs/KEY --threads 1 --quiet`) on a pool of
// workers, shared between MPI ranks when there are several; tests use a synthetic executor.
#include <sys/types.h>

#include <csignal>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sandglass/run/child.hpp"
#include "sandglass/study/study_file.hpp"

namespace sg::study {

struct RunRequest {
  std::vector<Override> sets;  // applied after the study's own `set`
  std::string label;           // for progress and reports, e.g. "sweep G=0.17"
  double cost = 0.0;           // relative cost estimate (0: unknown): a batch starts the
                               // costliest runs first, so that a long one does not end it alone
  // another scenario case than the executor's (the gravity study's static tests): its sets
  // alone apply, not the study's own `set`, which belongs to the executor's case
  std::string case_path = {};
};

struct RunResult {
  std::string key;                       // 16 hex digits
  std::string dir;                       // OUT/runs/KEY
  std::string status;                    // completed | failed
  std::string message;                   // why it failed
  std::map<std::string, double> values;  // numeric top-level keys of summary.json
  double wall_seconds = 0.0;
  bool reused = false;  // found finished on disk, not run now
  std::optional<double> get(const std::string& k) const;
  bool ok() const { return status == "completed"; }
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Results in the order of the batch. Throws InputError for a request the engine refuses as
  // bad input (a bad --set path or value), StudyInterrupted when stopped by a signal.
  virtual std::vector<RunResult> execute(const std::vector<RunRequest>& batch) = 0;
  // Particle count and a cost estimate of one request (dry run); default: unknown.
  virtual void set_expected_total(int total) { (void)total; }
  virtual int runs_made() const { return 0; }
  virtual int runs_reused() const { return 0; }
  // Reused runs whose results came from an older analysis: re-analysed from their final state
  // (run/reanalyse.hpp), or, without one (a run kept without its checkpoint), reused as stale.
  virtual int runs_reanalysed() const { return 0; }
  virtual int runs_stale() const { return 0; }
};

struct StudyInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// FNV-1a 64 of the text as 16 lower-case hex digits.
std::string run_key(const std::string& expanded_case_text);

// summary.json of a finished run in dir, if any (status completed or failed).
std::optional<RunResult> read_finished_run(const std::string& dir);

// A finished run read back: when it completed with the results of an older analysis than this
// engine's, re-analyse it from its final state (true) if its checkpoint is there; stale is set
// when it is not (the results stay as they were).
bool refresh_analysis(RunResult& r, bool& stale);

struct ProcessOptions {
  std::string engine;     // the sandglass binary (default /proc/self/exe)
  std::string case_path;  // scenario case file
  std::vector<Override> base_sets;
  std::string out_dir;  // OUT; runs go to OUT/runs/KEY
  int workers = 1;      // concurrent child runs on this rank
  const volatile std::sig_atomic_t* stop = nullptr;
  bool live = false;   // live progress line (stderr is a terminal)
  bool quiet = false;  // no progress at all
  int rank = 0, nranks = 1;
};

// The path of the running executable (/proc/self/exe).
std::string self_executable();

// Child processes are started with sg::spawn (run/child.hpp), the engine's one way to start one.

// Run args to their end: their stdout, then their stderr, as one text; the exit code in code
// (128 + the signal when a signal ended it).
std::string run_child(const std::vector<std::string>& args, int& code);

// Run `engine expand CASE --set ...` and return its stdout; throws InputError on exit code 2.
std::string expand_case(const std::string& engine, const std::string& case_path,
                        const std::vector<Override>& sets);

// The InputError an engine printed (its last line `error: FILE[:LINE]: key 'KEY': REASON`, whole),
// or nullopt where no line has that form.
std::optional<InputError> parse_engine_error(const std::string& output);

// `engine VERB CASE --set ...` exited with `code` after printing `output`: exit code 2 throws the
// engine's InputError (one about the case file itself with the overrides appended, since they may
// be what made it bad), any other a RunError with the engine's last error line.
[[noreturn]] void engine_failed(const std::string& engine, const std::string& verb,
                                const std::string& case_path, const std::vector<Override>& sets,
                                int code, const std::string& output);

std::unique_ptr<Executor> make_process_executor(const ProcessOptions& options);

// Exchange one string per rank among all MPI ranks (identity without MPI).
std::vector<std::string> allgather_strings(const std::string& mine);
// MPI rank and size (0, 1 without MPI); init_mpi_if_launched starts MPI when the process was
// started by mpirun (and returns true), finalize_mpi ends it.
bool init_mpi_if_launched();
void finalize_mpi();
int mpi_rank();
int mpi_size();

}  // namespace sg::study
