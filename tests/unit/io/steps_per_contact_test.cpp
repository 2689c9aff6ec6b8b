// time.step: auto from steps_per_contact at impact_speed: the step is the Hertz contact time over
// N, checked against the engine itself (an elastic head-on impact at that speed lasts N steps),
// reported in the summary; and the key's refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {
namespace {

std::string two_spheres(const std::string& time) {
  return "time: " + time + R"(
gravity: [0, 0, 0]
materials:
  alumina: {density: 3827, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 1.0
particles:
  - {material: alumina, radius: 0.75 mm, position: [-0.8 mm, 0, 0], velocity: [0.25, 0, 0]}
  - {material: alumina, radius: 0.75 mm, position: [0.8 mm, 0, 0], velocity: [-0.25, 0, 0]}
)";
}

TEST(StepsPerContact, StepIsTheHertzContactTimeOverN) {
  const Case c = load_case_text(
      two_spheres("{end: 2 ms, step: auto, steps_per_contact: 40, impact_speed: 0.5 m/s}"),
      "c.yaml", ".");
  // CASE.md of the peers: R* = 0.375 mm, m* = 3.381e-6 kg, E* = 1.0989e7 Pa at 0.5 m/s:
  // delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^0.4 = 2.681e-5 m, t_c = 2.9432 delta_max / v
  EXPECT_NEAR(c.model.contact_time, 1.578e-4, 0.002e-4);
  EXPECT_DOUBLE_EQ(c.model.dt, c.model.contact_time / 40.0);
  EXPECT_DOUBLE_EQ(c.model.impact_speed, 0.5);
}

TEST(StepsPerContact, TheEngineResolvesTheImpactInNSteps) {
  Case c = load_case_text(
      two_spheres("{end: 2 ms, step: auto, steps_per_contact: 40, impact_speed: 0.5 m/s}"),
      "c.yaml", ".");
  Workspace ws;
  initialize(c.model, c.state, ws);
  int touching = 0;
  // 0.1 mm gap closing at 0.5 m/s: 51 steps, then 40 in contact; 400 leave them well apart
  for (int s = 0; s < 400; ++s) {
    step(c.model, c.state, ws);
    const Contacts& cs = c.state.contacts;
    for (size_t k = 0; k < cs.size(); ++k) touching += cs.delta[k] > 0.0;
  }
  // the elastic contact (e = 1) lasts t_c: N steps, to within the step at each end
  EXPECT_NEAR(touching, 40, 1.5);
  EXPECT_NEAR(c.state.particles.v[0].x, -0.25, 0.25 * 0.01);  // elastic: the speed comes back
}

TEST(StepsPerContact, Refusals) {
  auto fails = [](const std::string& time, const std::string& what) {
    try {
      load_case_text(two_spheres(time), "c.yaml", ".");
      ADD_FAILURE() << "accepted " << time;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), 1) << e.what();
    }
  };
  fails("{end: 2 ms, step: auto, steps_per_contact: 40}", "required with steps_per_contact");
  fails("{end: 2 ms, step: 1e-6, steps_per_contact: 40, impact_speed: 1}", "goes with step: auto");
  fails("{end: 2 ms, steps_per_contact: 40, rayleigh_fraction: 0.1, impact_speed: 1}",
        "either steps_per_contact or rayleigh_fraction");
  fails("{end: 2 ms, steps_per_contact: 0.5, impact_speed: 1}", "must be >= 1");
  fails("{end: 2 ms, steps_per_contact: 40, impact_speed: -1}", "must be > 0");
  fails("{end: 2 ms, steps_per_contact: 1, impact_speed: 0.001}", "above the Rayleigh time");
}

}  // namespace
}  // namespace sg
