#pragma once
// A run that advances on demand: the step loop of `sandglass run`. run_case drives one to its end
// in one call; the Python module (python/) steps one from Python. Records, probes, phases,
// pours, checkpoints and the stop flag behave the same whoever drives it and however the steps
// are cut into calls, so a run advanced in pieces gives the bits of one advanced at once.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sandglass/io/case_file.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/run/thread_governor.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {

class Simulation {
 public:
  // A fresh run of c (c must outlive the Simulation; c.state is the live state): the
  // start-overlap check, a checkpoint left in the output directory removed, phase 0 started, the
  // forces of the initial state and the record at t = 0 written.
  Simulation(Case& c, const RunOptions& options);
  // Continue the run whose outputs are in dir from its checkpoint (the Simulation owns the case
  // it reads from there). If case_file is not empty it must be the case the checkpoint was made
  // from (its text, or its expansion with the overrides).
  static std::unique_ptr<Simulation> resume(const std::string& dir, const std::string& case_file,
                                            const RunOptions& options,
                                            const std::vector<Override>& overrides = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // The end time, or the end of the last phase, is reached.
  bool done() const;
  // Advance by at most n steps, fewer at the end of the run or when *options.stop is set: then a
  // checkpoint is written, summary.json says "interrupted", interrupted() is true and the steps
  // taken are returned (a later call continues). Throws RunError on an unstable run, after
  // writing summary.json with status "failed".
  int64_t advance(int64_t n);
  // Advance until the time reaches t (the first step at or past t - dt/2), or the run ends.
  int64_t advance_to(double t);
  bool interrupted() const { return interrupted_; }
  // Close the run (once): the end-of-run warnings, the CSV files under their final names, the
  // final checkpoint, the case's analysis, summary.json "completed". Before the end the run is
  // closed where it stands (time.end not reached; the summary says so in `message`).
  RunSummary finish();
  bool finished() const { return finished_; }

  // The checkpoint of the current state, in the output directory.
  void write_checkpoint();
  // Replace the velocities (or angular velocities) of the particles in memory order; the change
  // of kinetic energy is booked as external work, so the energy balance stays closed.
  void set_velocities(const std::vector<Vec3>& v);
  void set_angular_velocities(const std::vector<Vec3>& w);
  // Replace the positions (memory order): the neighbour list is rebuilt (contact histories kept)
  // and the forces re-evaluated with the springs held; the change of total energy is booked as
  // external work. Throws RunError when the new positions overlap beyond the guard.
  void set_positions(const std::vector<Vec3>& x);

  const Case& case_def() const { return *c_; }
  const Model& model() const { return c_->model; }
  const State& state() const { return c_->state; }
  // Force and torque of the particles on each wall (case-file order) at the current state.
  std::vector<WallLoad> wall_loads() const;
  const std::string& directory() const;
  int threads() const { return threads_; }
  // The summary as it stands (filled by finish() or an interruption).
  const RunSummary& summary() const { return summary_; }

 private:
  Simulation(std::unique_ptr<Case> owned, Case& c, const RunOptions& options,
             const OutputPosition* resume);
  void set_threads() const;
  void set_kinetic_field(std::vector<Vec3> Particles::*field, const std::vector<Vec3>& v,
                         const char* what);
  void step_once();
  void start_phases();
  void record_probes(bool all);
  const std::vector<WallLoad>& current_loads();
  void progress_line(int64_t s);
  void close(const char* status, const std::string& message);

  std::unique_ptr<Case> owned_;  // the case of a resumed run
  Case* c_;
  RunOptions options_;
  Workspace ws_;
  std::unique_ptr<OutputWriter> writer_;
  phase::Progress pr_;
  RunSummary summary_;
  int threads_ = 1;
  ThreadGovernor governor_{1};
  int64_t windows_ = 0;    // 64-step windows run (for alternate_threads)
  double cpu_mark_ = -1.0;  // the process's CPU time at the last window's end (s)
  void pace_threads(double window_seconds);
  int64_t n_steps_ = 0, record_every_ = 1, ckpt_every_ = 1;
  std::vector<int64_t> probe_every_;
  bool show_ = false;
  double seconds_ = 0.0;  // wall time spent in the constructor and in advance()
  double last_print_ = -1.0;
  int64_t step0_ = 0;
  double particle_steps_ = 0.0;
  // a resumed run's earlier segments: their wall time and particle-steps, from the summary.json
  // the last one wrote when a signal stopped it at the checkpoint's step (0 when none did)
  double seconds_before_ = 0.0, particle_steps_before_ = 0.0;
  std::vector<WallLoad> loads_;
  bool have_loads_ = false;
  std::vector<probe::Row> rows_;
  bool interrupted_ = false;
  bool finished_ = false;
};

}  // namespace sg
