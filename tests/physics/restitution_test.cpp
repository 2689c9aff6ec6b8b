// Coefficient of restitution of a head-on impact measured in the engine against the input e.
// Alumina of the reference paper (E = 20 MPa, nu = 0.3, rho = 3827 kg/m^3, R = 1.29e-4 m), no
// gravity, no friction. e_measured = -(normal relative velocity after) / (before), read once the
// contact has ended (the clamped force F_c = max(0, F_e + F_d) is zero from the release on, so the
// velocities are constant from then).
//
// Analytic reference: the Tsuji dashpot with gamma_n solved for the clamped rule
// (model/restitution.cpp) gives e independent of the impact speed, mass and stiffness, so the
// measured e must equal the input e at every speed, for a pair and for a sphere on a wall.
// The contact time that sets the step is the elastic one, t_c = 2.94328 delta_max / v with
// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (contact-models.md); damping shortens it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <tuple>

#include "support/scene.hpp"

namespace sg::test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.29e-4;  // m

enum class Target { pair, wall };

// Elastic contact time (s) of the impact at closing speed v.
double contact_time(const Material& m, Target t, double v) {
  const double E_pair = 1.0 / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus);
  const double mass = m.density * 4.0 / 3.0 * kPi * kR * kR * kR;
  // both targets are alumina, so E* is the same; a pair halves R* and m*
  const double R_s = t == Target::pair ? 0.5 * kR : kR;
  const double m_s = t == Target::pair ? 0.5 * mass : mass;
  const double d_max = std::pow(15.0 * m_s * v * v / (16.0 * E_pair * std::sqrt(R_s)), 0.4);
  return 2.94328 * d_max / v;
}

// The model with alumina and one alumina-alumina interaction of restitution e (used for the wall
// too). Solving gamma_n takes a fraction of a second, so each e is resolved once and copied.
const Model& alumina_model(double e) {
  static std::map<double, Model> cache;
  auto it = cache.find(e);
  if (it == cache.end()) {
    Sim sim;
    const int mt = sim.add_material(alumina());
    sim.set_interactions({interaction(mt, mt, e)});
    it = cache.emplace(e, sim.model).first;
  }
  return it->second;
}

// Runs one impact at closing speed v and returns the measured restitution.
// dt <= 0: the default step, 0.2 Rayleigh times (Sim::rayleigh_fraction).
double measure_restitution(double e, double v, Target target, double dt) {
  Sim sim;
  sim.model = alumina_model(e);
  const int mt = 0;
  const double t_c = contact_time(alumina(), target, v);
  if (target == Target::pair) {
    sim.add_particle(mt, kR, {-kR - 0.01 * kR, 0.0, 0.0}, {0.5 * v, 0.0, 0.0});
    sim.add_particle(mt, kR, {kR + 0.01 * kR, 0.0, 0.0}, {-0.5 * v, 0.0, 0.0});
  } else {
    sim.add_plane(mt, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0});
    sim.add_particle(mt, kR, {kR + 0.02 * kR, 0.0, 0.0}, {-v, 0.0, 0.0});
  }
  sim.dt_override = dt;
  sim.init();
  const Particles& p = sim.state.particles;
  auto overlap = [&] {
    return target == Target::pair ? 2.0 * kR - norm(p.x[0] - p.x[1]) : kR - p.x[0].x;
  };
  auto closing = [&] { return target == Target::pair ? p.v[0].x - p.v[1].x : -p.v[0].x; };
  // run up to the end of the contact: overlap back below zero after it was positive; time for
  // the approach (0.02 R at v) plus 20 elastic contact times is far more than enough
  const double t_max = 0.02 * kR / v + 20.0 * t_c;
  bool touched = false;
  while (sim.state.time < t_max) {
    sim.run(1);
    const double d = overlap();
    if (d > 0.0) touched = true;
    if (touched && d < 0.0) break;
  }
  EXPECT_TRUE(touched) << "no contact";
  EXPECT_LT(overlap(), 0.0) << "contact did not end";
  return -closing() / v;
}

// ---------------------------------------------------------------------------------------------
// Resolved step: dt = t_c / 50 of the elastic contact at the test speed.

using Param = std::tuple<double, double, Target>;  // e, closing speed (m/s), target

class RestitutionResolved : public ::testing::TestWithParam<Param> {};

TEST_P(RestitutionResolved, MatchesInput) {
  const auto [e, v, target] = GetParam();
  const double dt = contact_time(alumina(), target, v) / 50.0;
  const double e_meas = measure_restitution(e, v, target, dt);
  std::printf("[ resolved ] %s e = %.2f v = %.2f m/s: measured %.6f, error %+.2e\n",
              target == Target::pair ? "pair" : "wall", e, v, e_meas, e_meas - e);
  RecordProperty("e_measured", std::to_string(e_meas));
  // +-0.005 absolute, the requirement. Not loosened: at 50 steps per contact the discretisation
  // error (dominated by the non-smooth start of the contact, where F_d ~ delta^(1/4) rises
  // steeply, and by the release step of the clamped force) is a few 1e-3 at most and falls
  // roughly in proportion to dt.
  EXPECT_NEAR(e_meas, e, 0.005);
}

std::string case_name(const ::testing::TestParamInfo<Param>& param_info) {
  const double e = std::get<0>(param_info.param), v = std::get<1>(param_info.param);
  std::string s = std::get<2>(param_info.param) == Target::pair ? "pair" : "wall";
  s += "_e" + std::to_string(static_cast<int>(std::lround(e * 100.0)));
  s += "_v" + std::to_string(static_cast<int>(std::lround(v * 100.0))) + "cm_s";
  return s;
}

INSTANTIATE_TEST_SUITE_P(Alumina, RestitutionResolved,
                         ::testing::Combine(::testing::Values(0.1, 0.2, 0.3, 0.38, 0.5, 0.7, 0.9,
                                                              0.98),
                                            ::testing::Values(0.01, 0.1, 1.0),
                                            ::testing::Values(Target::pair, Target::wall)),
                         case_name);

// ---------------------------------------------------------------------------------------------
// Default step, 0.2 Rayleigh times (T_R = 9.77e-6 s here): the elastic contact then spans only
// about 12 (pair, 1 m/s) to 35 (wall, 0.01 m/s) steps, fewer than the 50 used above, so the
// +-0.005 of the resolved step does not hold. What the docs promise for the default step
// (ARCHITECTURE.md, integrate/step.hpp, docs/case-format.md) is asserted: |e - e_input| <= 0.01
// for alumina at 0.01 to 1 m/s, pair and wall, e in [0.1, 0.98]; and what holds for any stable
// step: the dashpot dissipates, so 0 < e_measured < 1, and a larger input e (less damping) gives
// a larger measured e at the same speed and target. Measured: |error| <= 3.3e-3 at 0.01 and
// 0.1 m/s (19 to 35 steps), up to 9.87e-3 at 1 m/s (pair, e = 0.5, 12 steps).
TEST(RestitutionDefaultStep, ErrorWithinDocumentedBound) {
  const double es[] = {0.1, 0.2, 0.3, 0.38, 0.5, 0.7, 0.9, 0.98};
  double worst = 0.0;
  std::string worst_case;
  for (Target target : {Target::pair, Target::wall}) {
    for (double v : {0.01, 0.1, 1.0}) {
      const double dt0 = 0.2 * rayleigh_time(alumina(), kR);
      const double steps = contact_time(alumina(), target, v) / dt0;
      double prev = 0.0;
      for (double e : es) {
        const double e_meas = measure_restitution(e, v, target, 0.0);
        const char* name = target == Target::pair ? "pair" : "wall";
        std::printf(
            "[ default dt ] %s e = %.2f v = %.2f m/s (%.1f steps per contact): measured "
            "%.6f, error %+.2e\n",
            name, e, v, steps, e_meas, e_meas - e);
        if (std::fabs(e_meas - e) > worst) {
          worst = std::fabs(e_meas - e);
          worst_case = std::string(name) + " e=" + std::to_string(e) + " v=" + std::to_string(v);
        }
        EXPECT_LE(std::fabs(e_meas - e), 0.01) << name << " e = " << e << " v = " << v;
        EXPECT_GT(e_meas, 0.0) << name << " e = " << e << " v = " << v;
        EXPECT_LT(e_meas, 1.0) << name << " e = " << e << " v = " << v;
        EXPECT_GT(e_meas, prev) << name << " e = " << e << " v = " << v;
        prev = e_meas;
      }
    }
  }
  std::printf("[ default dt ] largest |error| %.3e (%s)\n", worst, worst_case.c_str());
  RecordProperty("largest_abs_error", std::to_string(worst));
  RecordProperty("largest_abs_error_case", worst_case);
}

}  // namespace
}  // namespace sg::test
