#pragma once
// The time step (the case's `time:` block; io/case_settings.cpp reads its keys and reports their
// errors): a given step, a fraction of the smallest particle's Rayleigh time (the default, 0.2 of
// it), or the shortest Hertz contact time of the fastest stated impact over a number of steps.
#include <limits>

#include "sandglass/model/model.hpp"
#include "sandglass/state/state.hpp"

namespace sg {

enum class StepRule { given, rayleigh_fraction, steps_per_contact };

// The time scales a step is chosen from, over particles p (every size and material the run will
// hold; materials and interactions of the model resolved).
struct TimeScales {
  double rayleigh = std::numeric_limits<double>::infinity();  // the smallest Rayleigh time (s)
  // the shortest Hertz contact time at the impact speed over the pairs of each material's
  // smallest particle against each's smallest (s); infinite without an impact speed
  double contact = std::numeric_limits<double>::infinity();
};
TimeScales time_scales(const Model& model, const Particles& p, double impact_speed);

// The step (s) of a rule: `value` itself (given), value x the Rayleigh time (rayleigh_fraction),
// or the contact time / value (steps_per_contact).
double time_step(StepRule rule, double value, const TimeScales& s);

}  // namespace sg
