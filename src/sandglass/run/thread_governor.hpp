#pragma once
// The thread count of a run, chosen between steps by measurement. A run's numbers do not depend
// on its thread count (the force sums are per block and per particle: thread_determinism_test),
// so the count may change at any step. On a machine where another job holds a core, OpenMP
// threads wait for each other at every barrier of a step (four or more per step), and two
// threads can run slower than one (measured: 7.3 s against 4.1 s); a quiet machine wants them all.
//
// The governor watches each window of 64 steps: its wall time and the CPU time the process got.
// Threads that get their cores use about T seconds of CPU per second (they spin at barriers);
// markedly less (below 0.8 T) means another job takes their cores. After kFirstInterval such
// windows in a row it probes: a short run with one thread, kept if its time per step is below
// 0.9 times the T threads' (the probe's first window settles, its second counts). On one thread
// it probes T now and then (every kFirstInterval windows, doubling while one thread stays the
// better, up to kMaxIntervalOne) to notice a machine that became free. A quiet machine is never
// probed: the governor costs it two clock reads per 64 steps.
//
// Pure logic on measured times (testable without threads); the run applies the count it returns
// with omp_set_num_threads before its next steps.
#include <cstdint>

namespace sg {

class ThreadGovernor {
 public:
  static constexpr int kWindowSteps = 64;      // steps per measured window
  static constexpr int kFirstInterval = 16;    // windows before a probe
  static constexpr int kMaxInterval = 2048;    // on T threads, after probes that kept T
  static constexpr int kMaxIntervalOne = 256;  // on one thread (~16,000 steps)
  static constexpr int kProbeWindows = 2;      // the first settles, the second counts
  static constexpr double kBetter = 0.9;       // the other count must take < 0.9 x the time
  static constexpr double kStarved = 0.8;      // CPU below 0.8 T x wall time: cores taken

  // max_threads: the run's requested count (1: the governor never changes anything).
  explicit ThreadGovernor(int max_threads);

  // The count to run the next window with.
  int threads() const { return current_; }
  // A window of `steps` steps took `seconds` of wall time and `cpu_seconds` of the process's CPU
  // time (< 0: not known, then T threads are probed periodically as one is) with threads()
  // threads; returns the count for the next window.
  int window(int steps, double seconds, double cpu_seconds);

  int switches() const { return switches_; }  // how often the count changed for good
  int probes() const { return probes_; }
  int64_t steps_at_one() const { return steps_at_one_; }  // steps run with one thread

 private:
  void start_probe();
  int max_ = 1, chosen_ = 1, current_ = 1;
  int interval_ = kFirstInterval, count_ = 0;  // windows counted towards the next probe
  int probe_left_ = 0;                         // windows of the probe still to run
  double chosen_per_step_ = 0.0;               // the chosen count's last window, s per step
  int switches_ = 0, probes_ = 0;
  int64_t steps_at_one_ = 0;
};

}  // namespace sg
