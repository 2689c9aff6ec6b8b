#include "sandglass/run/thread_governor.hpp"

#include <algorithm>

namespace sg {

ThreadGovernor::ThreadGovernor(int max_threads)
    : max_(std::max(1, max_threads)), chosen_(max_), current_(max_) {}

void ThreadGovernor::start_probe() {
  current_ = chosen_ == 1 ? max_ : 1;
  probe_left_ = kProbeWindows;
  count_ = 0;
  ++probes_;
}

int ThreadGovernor::window(int steps, double seconds, double cpu_seconds) {
  if (current_ == 1) steps_at_one_ += steps;
  if (max_ == 1 || steps <= 0 || !(seconds > 0.0)) return current_;
  const double per_step = seconds / steps;
  if (probe_left_ > 0) {                         // a window of the other count
    if (--probe_left_ > 0) return current_;      // the first one settles (caches, wake-ups)
    if (per_step < kBetter * chosen_per_step_) {  // the other count is faster: keep it
      chosen_ = current_;
      ++switches_;
      interval_ = kFirstInterval;
    } else {  // the choice stands: probe less often
      current_ = chosen_;
      interval_ = std::min(chosen_ == 1 ? kMaxIntervalOne : kMaxInterval, 2 * interval_);
    }
    count_ = 0;
    chosen_per_step_ = per_step;  // (replaced by the chosen count's next window)
    return current_;
  }
  chosen_per_step_ = per_step;
  if (chosen_ > 1 && cpu_seconds >= 0.0) {
    // on T threads: count only the windows whose threads did not get their cores
    if (cpu_seconds >= kStarved * chosen_ * seconds) {
      count_ = 0;
      return current_;
    }
  }
  if (++count_ >= interval_) start_probe();
  return current_;
}

}  // namespace sg
