#include "sandglass/phase/phase.hpp"

#include <algorithm>
#include <cmath>

namespace sg::phase {

std::optional<double> PhaseDef::known_length(double start_time) const {
  if (duration >= 0.0) return duration;
  if (until == Until::time) return std::max(0.0, until_time - start_time);
  return std::nullopt;
}

const char* reason_name(EndReason r) {
  switch (r) {
    case EndReason::none:
      return "unfinished";
    case EndReason::duration:
      return "duration";
    case EndReason::time:
      return "time";
    case EndReason::settled:
      return "settled";
    case EndReason::probe_below:
      return "probe_below";
    case EndReason::probe_steady:
      return "probe_steady";
    case EndReason::max_duration:
      return "max_duration";
    case EndReason::time_end:
      return "time_end";
  }
  return "?";
}

int64_t steps_for(double seconds, double dt) {
  return std::max<int64_t>(0, static_cast<int64_t>(std::llround(seconds / dt)));
}

void start_phase(Progress& pr, int64_t step, double time) {
  Span s;
  s.start_step = step;
  s.start_s = time;
  pr.spans.push_back(s);
  pr.since_step = -1;
  pr.reference = 0.0;
}

std::optional<EndReason> static_end(const PhaseDef& def, const Span& span, int64_t step,
                                    double dt) {
  const int64_t elapsed = step - span.start_step;
  if (def.duration >= 0.0 && elapsed >= steps_for(def.duration, dt)) return EndReason::duration;
  if (def.until == Until::time && step >= steps_for(def.until_time, dt)) return EndReason::time;
  if (def.max_duration >= 0.0 && elapsed >= steps_for(def.max_duration, dt))
    return EndReason::max_duration;
  return std::nullopt;
}

std::optional<EndReason> advance(const PhaseDef& def, Progress& pr, int64_t step, double dt,
                                 const Observation& obs) {
  const int64_t hold = steps_for(def.hold, dt);
  switch (def.until) {
    case Until::settled:
      if (obs.ke_per_particle < def.ke_per_particle) {
        if (pr.since_step < 0) pr.since_step = step;
        if (step - pr.since_step >= hold) return EndReason::settled;
      } else {
        pr.since_step = -1;
      }
      break;
    case Until::probe_below:
      if (obs.has_probe) {
        if (obs.probe_value < def.below) {
          if (pr.since_step < 0) pr.since_step = step;
          if (step - pr.since_step >= hold) return EndReason::probe_below;
        } else {
          pr.since_step = -1;
        }
      }
      break;
    case Until::probe_steady:
      if (obs.has_probe) {
        if (pr.since_step < 0 || !(std::fabs(obs.probe_value - pr.reference) <= def.tolerance)) {
          pr.since_step = step;  // a new reference
          pr.reference = obs.probe_value;
        } else if (step - pr.since_step >= hold) {
          return EndReason::probe_steady;
        }
      }
      break;
    case Until::none:
    case Until::time:
      break;
  }
  return static_end(def, pr.spans.back(), step, dt);
}

void end_phase(Progress& pr, int64_t step, double time, EndReason reason) {
  Span& s = pr.spans.back();
  s.end_step = step;
  s.end_s = time;
  s.reason = reason;
  ++pr.index;
  pr.since_step = -1;
  pr.reference = 0.0;
}

}  // namespace sg::phase
