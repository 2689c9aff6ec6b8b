// Adhesion with contact memory, `overlap_history` (contact/adhesion.hpp):
//   F_adh = f g min(m_i, m_j) + kappa E* R*^(2-p) delta_max^p   while the gap s <= delta_adh,
// delta_max the largest overlap the contact has reached since it formed. Checked against the
// closed forms of an elastic (e = 1), frictionless head-on impact and of a bead loaded and
// unloaded quasi-statically (p = 1 throughout):
//   approach  (1/2) m* v^2 + F0 (dm + delta_adh) + kappa E* R* dm^2 / 2 = (8/15) E* sqrt(R*)
//   dm^(5/2)
//             (the Hertz energy at the largest overlap dm takes the kinetic energy and the work of
//             both terms: the memory term grows with the overlap on the way in)
//   exit      (1/2) m* v_out^2 = (1/2) m* v^2 - kappa E* R* dm (dm / 2 + delta_adh)
//             (on the way out the memory term stays at kappa E* R* dm down to the reach: the
//             hysteresis, W = kappa E* R* dm (dm / 2 + delta_adh), is what the pair loses)
// so the pair is captured below the sticking speed v* where (1/2) m* v*^2 = W(dm(v*)) and
// rebounds above it. Alumina spheres of Table 1 (E = 2e7 Pa, nu = 0.3), radius 1 mm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "support/scene.hpp"

namespace sg::test {
namespace {

constexpr double kR = 1.0e-3;         // sphere radius (m)
constexpr double kDeltaAdh = 1.0e-7;  // adhesion reach (m)
constexpr double kKappa = 0.1;        // memory coefficient (-)
constexpr double kFraction = 0.5;     // constant term, in weights at g0 (-)

InteractionDef memory_adhesion(int mat, double e, double kappa, double f) {
  InteractionDef d = interaction(mat, mat, e);
  d.adhesion = contact::AdhesionModel::overlap_history;
  d.adhesion_params.f_hist = f;
  d.adhesion_params.kappa_hist = kappa;
  d.adhesion_params.p_hist = 1.0;
  d.adhesion_distance = kDeltaAdh;
  d.adhesion_gravity_earth = true;
  return d;
}

// The closed forms of the head-on impact above, for closing speed v.
struct Impact {
  double E, R, m_star, F0;  // E*, R*, m*, the constant term (N)
  double kappa = kKappa;
  double hertz_energy(double d) const { return 8.0 / 15.0 * E * std::sqrt(R) * std::pow(d, 2.5); }
  double largest_overlap(double v) const {  // bisection of the approach balance
    double lo = 0.0, hi = R;
    for (int it = 0; it < 200; ++it) {
      const double d = 0.5 * (lo + hi);
      const double in = 0.5 * m_star * v * v + F0 * (d + kDeltaAdh) + 0.5 * kappa * E * R * d * d;
      (hertz_energy(d) < in ? lo : hi) = d;
    }
    return 0.5 * (lo + hi);
  }
  double hysteresis(double v) const {
    const double d = largest_overlap(v);
    return kappa * E * R * d * (0.5 * d + kDeltaAdh);
  }
  double sticking_speed() const {  // (1/2) m* v^2 = W: below it the pair is captured
    double lo = 1e-6, hi = 10.0;
    for (int it = 0; it < 200; ++it) {
      const double v = std::sqrt(lo * hi);
      (0.5 * m_star * v * v < hysteresis(v) ? lo : hi) = v;
    }
    return std::sqrt(lo * hi);
  }
};

// Two equal spheres closing head-on at speed v along x from a gap of 2 um, e = 1, no friction,
// no gravity.
struct HeadOn {
  Sim sim;
  int mat = -1;
  Impact law{};
  explicit HeadOn(double v, double kappa = kKappa) {
    mat = sim.add_material(alumina());
    sim.model.gravity = {0, 0, 0};
    sim.set_interactions({memory_adhesion(mat, 1.0, kappa, kFraction)});
    sim.add_particle(mat, kR, {0, 0, 0}, {0.5 * v, 0, 0});
    sim.add_particle(mat, kR, {2.0 * kR + 2e-6, 0, 0}, {-0.5 * v, 0, 0});
    const double m = sim.state.particles.mass[0];
    law = {sim.model.pair(mat, mat).E_star, 0.5 * kR, 0.5 * m, kFraction * kG0 * m, kappa};
    // dt = t_c / 2000 (t_c = 2.94 dm / v): velocity Verlet's error in dm is ~(pi / 2000)^2, and
    // the step at the reach's edge costs at most (F0 + F_m) v dt of work (bounded below)
    sim.dt_override = 2.94328 * law.largest_overlap(v) / v / 2000.0;
    sim.init();
  }
  double gap() const {
    const Particles& p = sim.state.particles;
    return norm(p.x[1] - p.x[0]) - 2.0 * kR;
  }
};

int find_pair(const State& s) {
  for (size_t k = 0; k < s.contacts.size(); ++k)
    if (s.contacts.i[k] == 0 && s.contacts.j[k] == 1) return static_cast<int>(k);
  return -1;
}

struct ImpactRun {
  double dm_geometry = 0.0;  // largest overlap from the positions (m)
  double dm_history = 0.0;   // ContactHistory::delta_max after the largest overlap (m)
  double worst_pull = 0.0;   // worst |force - law| / law in the gap on the way out (-)
  int pull_steps = 0;        // steps seen in the gap on the way out
  double gap_after = -1.0;   // largest gap after the first contact (m)
  double v_out = 0.0;        // relative speed at the end (m/s), + separating
};

ImpactRun run_impact(HeadOn& h, double t_end) {
  ImpactRun r;
  Sim& sim = h.sim;
  const Particles& p = sim.state.particles;
  bool touched = false;
  while (sim.state.time < t_end) {
    sim.run(1);
    const double s = h.gap();
    touched = touched || s < 0.0;
    r.dm_geometry = std::max(r.dm_geometry, -s);
    const int k = find_pair(sim.state);
    if (k >= 0 && sim.state.contacts.history[k].delta_max > 0.0f)
      r.dm_history = sim.state.contacts.history[k].delta_max;
    if (!touched) continue;
    r.gap_after = std::max(r.gap_after, s);
    // in the gap within reach after the impact the force is the law's pull-off force, exactly
    if (k >= 0 && s > 0.0 && s < 0.9 * kDeltaAdh && r.gap_after == s) {
      const double dm = sim.state.contacts.history[k].delta_max;
      const double law = h.law.F0 + kKappa * h.law.E * h.law.R * dm;
      r.worst_pull = std::max(r.worst_pull, std::fabs(norm(p.f[0]) - law) / law);
      ++r.pull_steps;
    }
  }
  r.v_out = p.v[1].x - p.v[0].x;
  return r;
}

// The largest overlap is Hertz's with the adhesion's work, it is what the history keeps, and the
// pair separates against exactly F0 + kappa E* R* delta_max, losing the hysteresis.
TEST(OverlapHistoryAdhesion, HeadOnImpactReachesTheOverlapOfTheBalanceAndLosesTheHysteresis) {
  HeadOn probe(1.0);
  const double v_star = probe.law.sticking_speed();
  const double v = 2.0 * v_star;
  HeadOn h(v);
  const double dm = h.law.largest_overlap(v);
  const double t_c = 2.94328 * dm / v;
  const ImpactRun r = run_impact(h, 2e-6 / v + 3.0 * t_c);
  const double W = h.law.hysteresis(v), KE = 0.5 * h.law.m_star * v * v;
  std::printf(
      "[ measured ] v* = %.5g m/s; at v = %.5g m/s: dm %.6g m (balance %.6g, history "
      "%.6g), v_out %.6g m/s (balance %.6g), W / KE = %.4f, pull-off steps %d\n",
      v_star, v, r.dm_geometry, dm, r.dm_history, r.v_out,
      std::sqrt(v * v - 2.0 * W / h.law.m_star), W / KE, r.pull_steps);
  // the memory term is no perturbation: it takes a good share of the kinetic energy
  EXPECT_GT(W / KE, 0.5);
  // 1e-4: Verlet's (pi / 2000)^2 ~ 2.5e-6 on the extremum, and the peak sampled at steps misses
  // it by (pi / 2000)^2 / 8; 1e-4 still tells an adhesion-free Hertz dm (15 % smaller here)
  EXPECT_NEAR(r.dm_geometry / dm, 1.0, 1e-4);
  // the history keeps the largest overlap the contact law saw, in single precision (6e-8)
  EXPECT_NEAR(r.dm_history / r.dm_geometry, 1.0, 2e-7);
  // the pull-off force in the gap: the law's value with the kept delta_max, to rounding
  EXPECT_GT(r.pull_steps, 0);
  EXPECT_LT(r.worst_pull, 1e-12);
  // The exit speed: (1/2) m* v_out^2 = (1/2) m* v^2 - W. Tolerance: the force steps at the reach's
  // edge twice (in and out), each costing at most (F0 + F_m) |d s| of work, |d s| <= v dt; with
  // F_m = kappa E* R* dm; plus 2 dm errors of 1e-4 in W.
  const double F_m = h.law.F0 + kKappa * h.law.E * h.law.R * dm;
  const double dE = 2.0 * F_m * v * h.sim.model.dt + 2e-4 * W;
  const double v_out2 = v * v - 2.0 * W / h.law.m_star;
  EXPECT_NEAR(r.v_out * r.v_out, v_out2, 2.0 * dE / h.law.m_star);
  EXPECT_GT(r.v_out, 0.0);
}

// Capture below the sticking speed the energy balance predicts, rebound above it (within 10 %).
TEST(OverlapHistoryAdhesion, CapturedBelowTheStickingSpeedReboundsAbove) {
  const double v_star = HeadOn(1.0).law.sticking_speed();
  for (double factor : {0.9, 1.1}) {
    HeadOn h(factor * v_star);
    const double v = factor * v_star;
    const double t_c = 2.94328 * h.law.largest_overlap(v) / v;
    const ImpactRun r = run_impact(h, 2e-6 / v + 6.0 * t_c);
    std::printf(
        "[ measured ] v = %.2f v*: largest gap after the impact %.4g m (reach %.3g m), "
        "v_out %.4g m/s\n",
        factor, r.gap_after, kDeltaAdh, r.v_out);
    if (factor < 1.0) {
      EXPECT_LE(r.gap_after, kDeltaAdh) << "captured below v*";
    } else {
      EXPECT_GT(r.gap_after, 10.0 * kDeltaAdh) << "rebounds above v*";
      EXPECT_GT(r.v_out, 0.0);
    }
  }
  // without the memory term the same pair rebounds at 0.9 v* nearly as fast as it came: the
  // constant term alone binds F0 delta_adh, 1e-5 of its kinetic energy
  const double v = 0.9 * v_star;
  HeadOn h(v, 0.0);
  const double t_c = 2.94328 * h.law.largest_overlap(v) / v;
  const ImpactRun r = run_impact(h, 2e-6 / v + 3.0 * t_c);
  EXPECT_NEAR(r.v_out / v, 1.0, 1e-3);
}

// A bead on a floor, loaded quasi-statically by gravity ramped up to g and back to 0, keeps the
// adhesion of its loaded overlap: under load F_hertz(d) = m g + kappa E* R d (d = delta_max); after
// the unload F_hertz(d_u) = kappa E* R delta_max, the memory of the load, not of d_u.
TEST(OverlapHistoryAdhesion, ARestingBeadKeepsTheAdhesionOfItsStaticOverlap) {
  constexpr double kKappaStatic = 0.005;  // the bead's own pull-in (3 kappa / 4)^2 R = 14 nm
  constexpr double kG = 9.81;
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  sim.set_interactions({memory_adhesion(mat, 0.2, kKappaStatic, 0.0)});
  sim.add_plane(mat, {0, 0, 0}, {0, 0, 1});
  sim.add_particle(mat, kR, {0, 0, kR});
  sim.init();
  const double m = sim.state.particles.mass[0];
  const double E = sim.model.pair(mat, mat).E_star;
  const double C = kKappaStatic * E * kR;  // the memory term per metre of delta_max (N/m)
  const auto hertz = [&](double d) { return 4.0 / 3.0 * E * std::sqrt(kR) * std::pow(d, 1.5); };
  const auto root = [&](double rhs0, double slope) {  // hertz(d) = rhs0 + slope d
    double lo = 0.0, hi = 1e-4;
    for (int it = 0; it < 200; ++it) {
      const double d = 0.5 * (lo + hi);
      (hertz(d) < rhs0 + slope * d ? lo : hi) = d;
    }
    return 0.5 * (lo + hi);
  };
  const double d_load = root(m * kG, C);
  // the contact's period at the loaded overlap, 2 pi sqrt(m / (2 E* sqrt(R d)))
  const double period = 2.0 * std::numbers::pi * std::sqrt(m / (2.0 * E * std::sqrt(kR * d_load)));
  const int64_t ramp = static_cast<int64_t>(200.0 * period / sim.model.dt);
  const int64_t hold = static_cast<int64_t>(40.0 * period / sim.model.dt);
  const auto ramp_to = [&](double g0, double g1) {  // a smooth (1 - cos) ramp, then a hold
    for (int64_t s = 0; s < ramp + hold; ++s) {
      const double u = std::min(1.0, static_cast<double>(s) / static_cast<double>(ramp));
      const double g = g0 + (g1 - g0) * 0.5 * (1.0 - std::cos(std::numbers::pi * u));
      sim.model.gravity = {0, 0, -g};
      sim.run(1);
    }
  };
  ramp_to(0.0, kG);
  const Contacts& cs = sim.state.contacts;
  ASSERT_EQ(cs.size(), 1u);
  const double d1 = cs.delta[0], dm1 = cs.history[0].delta_max;
  ramp_to(kG, 0.0);
  const double d2 = cs.delta[0], dm2 = cs.history[0].delta_max;
  const double d_unload = root(C * dm2, 0.0);
  std::printf(
      "[ measured ] loaded: overlap %.6g m (balance %.6g), delta_max %.6g; unloaded: "
      "overlap %.6g m (balance with the kept delta_max %.6g), delta_max %.6g\n",
      d1, d_load, dm1, d2, d_unload, dm2);
  // Under load: the quasi-static overlap within 1e-3 (the ramp's lag over 200 periods and the
  // damped overshoot of the first contact, both far below), and delta_max is that overlap.
  EXPECT_NEAR(d1 / d_load, 1.0, 1e-3);
  EXPECT_NEAR(dm1 / d1, 1.0, 1e-3);
  // Unloaded: delta_max kept from the load, and the bead rests where Hertz balances the memory
  // term of the loaded overlap (1e-6: the settled oscillation and single precision of delta_max).
  EXPECT_EQ(dm2, dm1);
  EXPECT_NEAR(d2 / d_unload, 1.0, 1e-6);
  // far from what its own overlap would give: the memory is what holds it
  EXPECT_LT(d2, 0.9 * d1);
  EXPECT_GT(d2, 1.5 * root(0.0, C));
  EXPECT_NEAR(cs.F_normal[0] / (m * kG), 0.0, 1e-6);  // at rest, no load: the net force is 0
}

}  // namespace
}  // namespace sg::test
