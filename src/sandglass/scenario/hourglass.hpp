#pragma once
// The hourglass scenario (`scenario: {type: hourglass, ...}`), after the ISS hourglass of the
// reference: the parametric hourglass wall (geometry/hourglass.hpp) with `mass` of beads poured
// into one chamber, settled, flipped by 180 degrees in `flip_duration` and discharged; gravity
// `g_level` G uniform along -z or from a centrifuge frame. docs/scenarios.md describes the keys,
// the phases, and the definitions of the results (Eq. 2 of the reference and the heap fit).
#include <string>
#include <vector>

#include "sandglass/motion/schedule.hpp"
#include "sandglass/scenario/fit.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario::hourglass {

void expand(const caseio::Reader& rd, YAML::Node& root, const YAML::Node& scen);
void check_analysis(const caseio::Reader& rd, const YAML::Node& analysis);
void analyze(const YAML::Node& analysis, const Case& c, const std::string& dir, RunSummary& s);

// ---- the flow analysis, pure (tested on synthetic curves)

struct FlowInput {
  std::vector<double> t;        // probe times (s), increasing
  std::vector<double> upper_g;  // mass in the upper part (the chamber filled at the start) (g)
  double total_mass_g = 0.0;    // m of Eq. 2
  double t0 = 0.0;              // s: hourglass axis perpendicular to gravity during the flip
  double flip_start = 0.0;      // s: samples before it are not part of the discharge
  double tolerance_g = 0.0;     // half the smallest bead mass (g)
};

struct FlowResult {
  double te = kNaN;                   // s
  double rate_g_per_s = kNaN;         // Eq. 2: m / (te - t0)
  double steady_rate_g_per_s = kNaN;  // slope of the discharged mass, 20 % .. 80 %
  double steady_r2 = kNaN;
  double discharged_g = 0.0;         // upper at the flip start - upper at the end
  double discharged_fraction = 0.0;  // discharged / total
  bool emptied = false;              // upper within tolerance of 0 at the end
};

// te = the first sample time (at or after flip_start) from which the upper mass stays within
// tolerance_g of its last value: the moment the upper part emptied, or the flow stopped.
FlowResult analyze_flow(const FlowInput& in);

// The time in [start, end] at which a rotation by `angle` with this profile has turned by
// `target` (radians), by bisection on the monotonic profile.
double time_of_angle(motion::Profile profile, double start, double end, double angle,
                     double target);

}  // namespace sg::scenario::hourglass
