#pragma once
// Phases of a run: a list of named stretches, each ending on a condition or at its max_duration.
// The definitions come from the case file (io/case_phases.cpp); the Progress is run state (it is
// in the checkpoint), and advance() decides after each step whether the current phase ends.
//
// Conditions (all counted in whole steps, so a run is deterministic and resumes bit-identically):
//   duration d            ends at the step nearest start + d: start_step + round(d / dt)
//   until time T          ends at the step nearest the absolute time T (at its start if past)
//   until settled         kinetic energy (translation + rotation) per particle below a threshold
//                         at every step for `for`: ends at the first step s with the energy
//                         below at every step since s0 and (s - s0) >= round(for / dt)
//   until probe below     the probe's value (checked every probe interval) below X at every check
//                         for `for`, counted in steps like settled
//   until probe steady    the probe's value within +-tolerance of a reference for `for`; the
//                         reference is the value at the check that last broke the band
//   max_duration m        ends at start_step + round(m / dt) when the condition has not been met
//                         (end reason "max_duration", a warning in summary.json)
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sg::phase {

enum class Until : int32_t { none = 0, time = 1, settled = 2, probe_below = 3, probe_steady = 4 };

struct PhaseDef {
  std::string name;
  double duration = -1.0;  // s; >= 0 when the phase ends after a duration
  Until until = Until::none;
  double until_time = 0.0;       // s, absolute (until time)
  double ke_per_particle = 0.0;  // J (until settled)
  double hold = 0.0;             // s: the `for` of settled / probe conditions
  std::string probe;             // until probe: its name ...
  int probe_index = -1;          // ... and index in Case::probes
  double below = 0.0;            // until probe below: threshold (the probe's unit)
  double tolerance = 0.0;        // until probe steady: band half width (the probe's unit)
  double max_duration = -1.0;    // s; < 0: none
  // the phase's length when it is known at its start (duration, or until time - start)
  std::optional<double> known_length(double start_time) const;
};

enum class EndReason : int32_t {
  none = 0,  // not ended (the run stopped during it)
  duration = 1,
  time = 2,
  settled = 3,
  probe_below = 4,
  probe_steady = 5,
  max_duration = 6,
  time_end = 7,  // the run reached time.end during the phase
};
const char* reason_name(EndReason r);

// Start and end of one phase (plain data: it goes into checkpoints as is).
struct Span {
  int64_t start_step = 0;
  int64_t end_step = -1;
  double start_s = 0.0;
  double end_s = 0.0;
  EndReason reason = EndReason::none;
};

// Where the run stands in its phases. spans[k] for every phase that started; index is the
// current phase (== number of phases when all ended).
struct Progress {
  int32_t index = 0;
  int64_t since_step = -1;  // settled / below: first step of the current run of steps meeting
                            // the condition (-1: none); steady: step of the reference value
  double reference = 0.0;   // steady: the reference value
  std::vector<Span> spans;
  bool finished(size_t n_phases) const { return static_cast<size_t>(index) >= n_phases; }
};

// What the runner observed after a step, for the current phase's condition.
struct Observation {
  double ke_per_particle = 0.0;  // J, when the condition is settled
  bool has_probe = false;        // the probe was evaluated at this step
  double probe_value = 0.0;
};

// Whole steps nearest a time span.
int64_t steps_for(double seconds, double dt);

// Start phase `index` at (step, time): appends its span and resets the timers.
void start_phase(Progress& pr, int64_t step, double time);

// The reason the current phase ends at this step, judged without an observation (duration, time,
// max_duration): used at the start of a phase and after every step.
std::optional<EndReason> static_end(const PhaseDef& def, const Span& span, int64_t step, double dt);

// After step `step`: updates the timers with the observation and returns the end reason if the
// current phase ends at this step.
std::optional<EndReason> advance(const PhaseDef& def, Progress& pr, int64_t step, double dt,
                                 const Observation& obs);

// End the current phase at (step, time) and move to the next one (not started yet).
void end_phase(Progress& pr, int64_t step, double time, EndReason reason);

}  // namespace sg::phase
