// The energy ledger of energy.csv (integrate/step.cpp: account_energy, energy_balance) wherever
// docs/case-format.md claims it closes, beyond the frictional pours of energy_balance_test.cpp:
// cohesive contacts (constant and linear_gravity adhesion), a domain sink, a servo wall, a moving
// mesh wall (a closed box flipped like an hourglass) and analytic frustum walls (a static cone
// under a spinning cylinder).
//
// Each scene runs at dt = 0.05 and 0.025 T_R (the Rayleigh time of a 1 mm alumina sphere) and
// records the largest |balance| over the run. Velocity Verlet with the ledger's trapezoid rule
// closes to O(dt^2) (energy_balance_test.cpp), so:
//   - second order: worst(dt/2) / worst(dt) within [0.15, 0.4]. 2^-2 = 0.25; the room is for the
//     random walk of the contact events' errors (measured 0.22 to 0.25 here). A missing or
//     mistimed term whose error per event is O(dt) gives 0.5 (the servo and the sink before
//     their fixes: 0.53 and 0.50) and an O(1) one about 1 (the stale adhesion potential of
//     never-evaluated candidates: 0.93).
//   - closed at dt/2: worst |balance| <= 3e-4 of (dissipated + |external work|), the energy that
//     went through the ledger (measured 2e-5 to 1.1e-4 at 0.025 T_R; energy_balance_test's pour
//     has 1e-3 as its bound at 0.05 T_R).
// Not second order, for a stated reason: an adhesive contact entering or leaving the adhesion
// reach (the law is a step in force there: AdhesionReachEdgeCostsAtMostHalfTheStepsWork shows
// what holds), and a particle removed by a sink while it still touches another (its contacts'
// last half step of power and force stays in the ledger and in the partner's kick: O(dt) each
// time; the scenes here remove particles in free fall, where the booking is exact).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "sandglass/geometry/primitives.hpp"
#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Lcg {
  uint64_t s = 777;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }
};

// 27 spheres on a 3 x 3 x 3 lattice of pitch `pitch` from `origin`, each moved by up to
// x_jitter per axis, radius R (1 +- r_jitter), velocities up to v and spins up to w per axis.
void lattice(Sim& sim, int mat, Vec3 origin, double pitch, double R, double v, double w,
             double r_jitter = 0.0, double x_jitter = 1e-4) {
  Lcg rng;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const Vec3 x = origin + Vec3{pitch * i + x_jitter * rng.next(),
                                     pitch * j + x_jitter * rng.next(),
                                     pitch * k + x_jitter * rng.next()};
        sim.add_particle(mat, R * (1.0 + r_jitter * rng.next()), x,
                         {v * rng.next(), v * rng.next(), v * rng.next()},
                         {w * rng.next(), w * rng.next(), w * rng.next()});
      }
}

// e = 0.5, mu = 0.5, Type C rolling resistance mu_r = 0.1: damping, sliding and rolling in play.
InteractionDef frictional(int a) {
  InteractionDef d = interaction(a, a, 0.5, 0.5);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.1;
  return d;
}

// What a run did: the worst |balance| and the ledger's totals, and what the scene's watch saw.
struct Ledger {
  double worst = 0.0, dissipated = 0.0, external = 0.0, kinetic0 = 0.0;
  int64_t steps = 0;
  double seen[4] = {0, 0, 0, 0};  // the scene's own observations (its watch says which)
  double scale() const { return dissipated + external; }
};

using Make = std::function<Sim()>;
using Watch = std::function<void(const Sim&, Ledger&)>;

Ledger run_ledger(const Make& make, double fraction, double duration, const Watch& watch) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Sim sim = make();
  sim.rayleigh_fraction = fraction;
  sim.init();
  Ledger b;
  b.kinetic0 = energies(sim.model, sim.state).kinetic;
  b.steps = static_cast<int64_t>(std::llround(duration / sim.model.dt));
  for (int64_t s = 0; s < b.steps; ++s) {
    sim.run(1);
    b.worst = std::max(b.worst, std::fabs(energy_balance(sim.model, sim.state)));
    if (watch) watch(sim, b);
  }
  b.dissipated = sim.state.energy.dissipated;
  b.external = std::fabs(sim.state.energy.external_work);
  return b;
}

// The scene at 0.05 and 0.025 T_R: second order and closed (see the top); returns the coarse
// and the fine run for the scene's own checks.
std::pair<Ledger, Ledger> check_second_order(const char* name, const Make& make, double duration,
                                             const Watch& watch = {}) {
  const Ledger a = run_ledger(make, 0.05, duration, watch);
  const Ledger b = run_ledger(make, 0.025, duration, watch);
  std::printf(
      "[ measured ] %s: %lld steps; dissipated %.4g J, |external work| %.4g J, kinetic at the "
      "start %.4g J; worst |balance| %.3g J (%.3g of the scale) at 0.05 T_R, %.3g J (%.3g) at "
      "0.025 T_R, ratio %.3f; seen %.4g %.4g %.4g %.4g\n",
      name, static_cast<long long>(a.steps), a.dissipated, a.external, a.kinetic0, a.worst,
      a.worst / a.scale(), b.worst, b.worst / b.scale(), b.worst / a.worst, a.seen[0], a.seen[1],
      a.seen[2], a.seen[3]);
  EXPECT_GT(a.dissipated, 0.0);
  EXPECT_GT(b.worst / a.worst, 0.15) << name;
  EXPECT_LT(b.worst / a.worst, 0.4) << name;
  EXPECT_LT(b.worst, 3e-4 * b.scale()) << name;
  return {a, b};
}

// ---------------------------------------------------------------- cohesive contacts

// A cohesive cluster without gravity (the adhesion's g is Earth's): 27 spheres of radius
// 1 mm +- 0.2 % (so min(m_i, m_j) differs from pair to pair) on a lattice of pitch 1.998 mm, so
// each of the 54 neighbour pairs starts in contact (up to 6 um of overlap) or within 4 um of it,
// well inside the adhesion reach (0.1 mm); 2 cm/s and 20 rad/s of random motion. The adhesion
// (10 weights, 1.6e-3 N; linear_gravity: a G + b with a = 1.2 mN, b = 0.4 mN at the reference
// mass of a 1 mm sphere) binds each contact by F_adh delta_adh = 1.6e-7 J, 15 times a sphere's
// kinetic energy: the cluster rings, slides and rolls, and no contact leaves the reach (where
// the force jumps: see AdhesionReachEdgeCostsAtMostHalfTheStepsWork). So the adhesion potential
// -F_adh (delta + delta_adh) is in play over the whole run.
Make cluster(contact::AdhesionModel model) {
  return [model] {
    Sim sim;
    const int a = sim.add_material(alumina());
    sim.model.gravity = {0, 0, 0};
    InteractionDef d = frictional(a);
    d.adhesion = model;
    d.adhesion_params.f_adh = 10.0;
    d.adhesion_distance = 1e-4;
    d.adhesion_gravity_earth = true;
    d.adhesion_params.a_adh = 1.2e-3;
    d.adhesion_params.b_adh = 0.4e-3;
    d.adhesion_params.m_ref_adh = 4.0 / 3.0 * kPi * 1e-9 * alumina().density;
    // overlap_history: the constant term as above, and a memory term of ~0.4 mN at 6 um
    d.adhesion_params.f_hist = 10.0;
    d.adhesion_params.kappa_hist = 0.02;
    sim.set_interactions({d});
    lattice(sim, a, {0, 0, 0}, 1.998e-3, 1e-3, 0.02, 20.0, 0.002, 1e-6);
    return sim;
  };
}

// seen: [0] fewest and [1] most active contacts over the run, [2] the adhesion potential at the
// end (J), [3] sliding contact-steps
void watch_cluster(const Sim& sim, Ledger& b) {
  const Contacts& cs = sim.state.contacts;
  double n_active = 0.0, sliding = 0.0;
  for (size_t k = 0; k < cs.size(); ++k) {
    n_active += cs.is_active[k] ? 1 : 0;
    sliding += cs.delta[k] > 0.0 && cs.history[k].is_sliding ? 1 : 0;
  }
  b.seen[0] = b.seen[1] > 0.0 ? std::min(b.seen[0], n_active) : n_active;  // (first call: 0)
  b.seen[1] = std::max(b.seen[1], n_active);
  b.seen[2] = energies(sim.model, sim.state).adhesion;
  b.seen[3] += sliding;
}

void check_cluster(contact::AdhesionModel model, const char* name) {
  const auto [a, b] = check_second_order(name, cluster(model), 0.03, watch_cluster);
  EXPECT_EQ(a.seen[0], 54.0);  // every neighbour pair within reach all along, no other
  EXPECT_EQ(a.seen[1], 54.0);
  EXPECT_LT(a.seen[2], -100.0 * a.worst);  // the adhesion potential, far above the balance
  EXPECT_GT(a.seen[3], 100.0);             // friction slid
  EXPECT_EQ(a.external, 0.0);
}

TEST(EnergyLedger, CohesiveClusterConstantAdhesion) {
  check_cluster(contact::AdhesionModel::constant, "cohesive cluster, constant adhesion");
}
TEST(EnergyLedger, CohesiveClusterLinearGravityAdhesion) {
  check_cluster(contact::AdhesionModel::linear_gravity, "cohesive cluster, linear_gravity");
}
// the memory term has no potential: its work goes to dissipated (ContactResult::power)
TEST(EnergyLedger, CohesiveClusterOverlapHistoryAdhesion) {
  check_cluster(contact::AdhesionModel::overlap_history, "cohesive cluster, overlap_history");
}

// An adhesive pour: energy_balance_test's 27 spheres (radius 1 mm +- 10 %, 0.3 m/s, 300 rad/s)
// onto a floor, now sticky: constant adhesion of 2 weights (linear_gravity: a G + b with
// a = 0.3 mN, b = 0.05 mN, no reference mass: the same force for every pair) within 10 um.
// Contacts form, stick and part; new neighbour candidates appear out of reach at every rebuild.
// (Before the fix in energies_of, each candidate never evaluated kept delta = 0 and counted an
// adhesion potential -F_adh delta_adh: worst |balance| 3.3e-3 of the scale, ratio 0.93.)
// Entering and leaving the reach costs a first-order error (see the test after this one); here
// it is small beside the O(dt^2) of the impacts at these steps (from 0.025 to 0.0125 T_R the
// ratio is 0.28 and 0.29: the first-order part shows through as the step shrinks).
Make adhesive_pour(contact::AdhesionModel model) {
  return [model] {
    Sim sim;
    const int a = sim.add_material(alumina());
    sim.model.gravity = {0, 0, -9.81};
    InteractionDef d = frictional(a);
    d.adhesion = model;
    d.adhesion_params.f_adh = 2.0;
    d.adhesion_distance = 1e-5;
    d.adhesion_params.a_adh = 0.3e-3;
    d.adhesion_params.b_adh = 0.05e-3;
    d.adhesion_params.f_hist = 2.0;
    d.adhesion_params.kappa_hist = 0.002;
    sim.set_interactions({d});
    sim.add_plane(a, {0, 0, 0}, {0, 0, 1});
    lattice(sim, a, {0, 0, 1.5e-3}, 2.4e-3, 1e-3, 0.3, 300.0, 0.1);
    return sim;
  };
}

// seen: [0] contact-steps held by adhesion alone (a gap within reach), [1] the adhesion
// potential at the end (J)
void watch_adhesive_pour(const Sim& sim, Ledger& b) {
  const Contacts& cs = sim.state.contacts;
  for (size_t k = 0; k < cs.size(); ++k) b.seen[0] += cs.is_active[k] && cs.delta[k] <= 0.0;
  b.seen[1] = energies(sim.model, sim.state).adhesion;
}

void check_adhesive_pour(contact::AdhesionModel model, const char* name) {
  const auto [a, b] = check_second_order(name, adhesive_pour(model), 0.06, watch_adhesive_pour);
  EXPECT_GT(a.seen[0], 1000.0);           // gaps held by adhesion
  EXPECT_LT(a.seen[1], -10.0 * b.worst);  // stuck contacts at the end
}

TEST(EnergyLedger, AdhesivePourConstantAdhesion) {
  check_adhesive_pour(contact::AdhesionModel::constant, "adhesive pour, constant");
}
TEST(EnergyLedger, AdhesivePourLinearGravityAdhesion) {
  check_adhesive_pour(contact::AdhesionModel::linear_gravity, "adhesive pour, linear_gravity");
}
TEST(EnergyLedger, AdhesivePourOverlapHistoryAdhesion) {
  check_adhesive_pour(contact::AdhesionModel::overlap_history, "adhesive pour, overlap_history");
}

// What holds where the adhesion starts or stops: the law is a step, F_adh within the gap
// delta_adh and 0 beyond, and a step's trapezoid of a step function misses the work across the
// jump by (1/2 - theta) F_adh |d delta| (theta: where in the step's motion d delta the edge lies).
// So each step whose contact crosses the edge moves the balance by at most
// F_adh |d delta| / 2 = F_adh |v_n| dt / 2: first order in dt, of zero mean, and nothing the
// ledger leaves out. One sphere (1 mm) falls at 0.1 m/s onto an adhesive floor (2 weights
// within 10 um; the rebound, e = 0.9, escapes it) and bounces in and out of the reach for 60 ms.
// Checked: in every step that crosses the edge, |change of balance| <= F_adh |d delta| / 2
// (x (1 + 1e-9), rounding); in every step in flight (a gap before and after, no crossing), where
// gravity and a constant adhesion force are all there is and velocity Verlet is exact, the
// balance stays within 1e-4 of the smallest such bound (measured: rounding, 1e-22 J).
void check_reach_edge(contact::AdhesionModel model, double fraction) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Sim sim;
  const int a = sim.add_material(alumina());
  sim.model.gravity = {0, 0, -9.81};
  InteractionDef d = interaction(a, a, 0.9, 0.0);
  d.adhesion = model;
  d.adhesion_params.f_adh = 2.0;
  d.adhesion_distance = 1e-5;
  d.adhesion_params.a_adh = 0.3e-3;
  d.adhesion_params.b_adh = 0.0;
  d.adhesion_params.m_ref_adh = 4.0 / 3.0 * kPi * 1e-9 * alumina().density;
  sim.set_interactions({d});
  sim.add_plane(a, {0, 0, 0}, {0, 0, 1});
  sim.add_particle(a, 1e-3, {0, 0, 1.05e-3}, {0, 0, -0.1});
  sim.rayleigh_fraction = fraction;
  sim.init();
  const contact::PairParams& pp = sim.model.pair(a, a);
  const double m = sim.state.particles.mass[0];
  const double F_adh = model == contact::AdhesionModel::constant
                           ? pp.f_adh * pp.g_adh * m
                           : contact::adhesion_linear_gravity(pp.a_adh, pp.b_adh, pp.m_ref_adh,
                                                              pp.g_adh, m, pp.delta_adh, 0.0);
  const auto overlap = [&] {
    const Contacts& cs = sim.state.contacts;
    for (size_t k = 0; k < cs.size(); ++k)
      if (cs.j[k] == -1) return cs.delta[k];
    return -1.0;  // not a candidate: far out of reach
  };
  double balance = energy_balance(sim.model, sim.state), delta = overlap();
  int crossings = 0;
  double worst_ratio = 0.0, quiet = 0.0, smallest_bound = 1e300, jumps = 0.0, bounds = 0.0;
  while (sim.state.time < 0.06) {
    sim.run(1);
    const double b = energy_balance(sim.model, sim.state), dl = overlap();
    if ((delta >= -pp.delta_adh) != (dl >= -pp.delta_adh)) {
      const double bound = 0.5 * F_adh * std::fabs(dl - delta);
      ++crossings;
      worst_ratio = std::max(worst_ratio, std::fabs(b - balance) / bound);
      smallest_bound = std::min(smallest_bound, bound);
      jumps += std::fabs(b - balance);
      bounds += bound;
    } else if (delta < 0.0 && dl < 0.0) {
      quiet = std::max(quiet, std::fabs(b - balance));
    }
    balance = b;
    delta = dl;
  }
  std::printf(
      "[ measured ] reach edge at %.3g T_R: %d crossings, worst jump %.4f of F_adh |d delta| / "
      "2, the jumps add up to %.3g of the bounds (%.3g J); steps in flight move the balance by "
      "at most %.3g J (the smallest bound %.3g J)\n",
      fraction, crossings, worst_ratio, jumps / bounds, bounds, quiet, smallest_bound);
  EXPECT_GE(crossings, 6);  // in and out, three bounces at least
  EXPECT_LE(worst_ratio, 1.0 + 1e-9);
  EXPECT_LE(quiet, 1e-4 * smallest_bound);
}

TEST(EnergyLedger, AdhesionReachEdgeCostsAtMostHalfTheStepsWork) {
  check_reach_edge(contact::AdhesionModel::constant, 0.05);
  check_reach_edge(contact::AdhesionModel::constant, 0.025);
  check_reach_edge(contact::AdhesionModel::linear_gravity, 0.05);
}

// ---------------------------------------------------------------- a sink

// The pour onto a finite slab (a mesh box, 10 mm square) pulled sideways (gravity 3 m/s^2 along
// x): the spheres slide and roll off its edge and leave the domain 4 mm below it, in free fall.
// Their energy leaves with them as external work.
Make slab_sink() {
  return [] {
    Sim sim;
    const int a = sim.add_material(alumina());
    sim.model.gravity = {3.0, 0, -9.81};
    sim.set_interactions({frictional(a)});
    sim.model.meshes.push_back(geometry::make_box({-2e-3, -2e-3, -1e-3}, {8e-3, 8e-3, 0.0}));
    Wall floor;
    floor.material = a;
    floor.mesh = 0;
    sim.model.walls.push_back(floor);
    sim.model.has_domain = true;
    sim.model.remove_outside_domain = true;
    sim.model.domain_min = {-0.05, -0.05, -4e-3};
    sim.model.domain_max = {0.05, 0.05, 0.05};
    lattice(sim, a, {0, 0, 1.5e-3}, 2.4e-3, 1e-3, 0.3, 300.0);
    return sim;
  };
}

TEST(EnergyLedger, SinkRemovingParticles) {
  const auto [a, b] = check_second_order("sink", slab_sink(), 0.06, [](const Sim& sim, Ledger& l) {
    l.seen[0] = static_cast<double>(sim.state.n_removed);
  });
  EXPECT_GE(a.seen[0], 5.0);  // measured 6 (by 60 ms)
  EXPECT_EQ(a.seen[0], b.seen[0]);
  EXPECT_GT(a.external, 0.1 * a.kinetic0);  // what the removed carried out
}

// The sink books what leaves as the ledger last counted it: the particle at the start of the
// step (v(n) = v(n+1/2) - dt/2 f/m, x(n) = x(n+1) - dt v(n+1/2)). 27 spheres in free fall
// (gravity with a sideways part, spinning) through the domain's bottom: velocity Verlet is exact
// for a constant force, so the balance is zero to rounding before, during and after the
// removals: <= 1e-12 of the energy carried out (measured 7e-13, 1.6e-17 J). Booking v(n+1/2)
// and x(n+1) instead, as before the fix, left dt/2 f.v(n) a particle: 1.3e-4 of it at 0.05 T_R,
// 0.65e-4 at 0.025 (first order).
TEST(EnergyLedger, SinkBooksWhatLeavesAsTheLedgerLastSawIt) {
  for (double fraction : {0.05, 0.025}) {
    const Ledger l = run_ledger(
        [] {
          Sim sim;
          const int a = sim.add_material(alumina());
          sim.model.gravity = {1.0, 0, -9.81};
          sim.set_interactions({frictional(a)});
          sim.model.has_domain = true;
          sim.model.remove_outside_domain = true;
          sim.model.domain_min = {-0.05, -0.05, -4e-3};
          sim.model.domain_max = {0.05, 0.05, 0.05};
          lattice(sim, a, {0, 0, 1.5e-3}, 2.4e-3, 1e-3, 0.0, 300.0);
          return sim;
        },
        fraction, 0.06,
        [](const Sim& sim, Ledger& b) { b.seen[0] = static_cast<double>(sim.state.n_removed); });
    std::printf("[ measured ] free fall through a sink at %.3g T_R: %g removed, worst |balance| "
                "%.3g J of %.4g J carried out\n",
                fraction, l.seen[0], l.worst, l.external);
    EXPECT_EQ(l.seen[0], 27.0);
    EXPECT_LT(l.worst, 1e-12 * l.external);
  }
}

// ---------------------------------------------------------------- a servo wall

// 27 spheres in a box of planes under a servo lid (a plane at z = 8 mm facing down, target
// 0.2 N = 48 weights of the bed, a fixed gain of 0.5 m/(s N), at most 0.1 m/s): the lid comes
// down at 0.1 m/s, meets the bed and presses it to the target. A fixed gain keeps the servo's
// law the same at both steps (the default gain is relaxation / (dt K): a servo that corrects a
// fixed fraction per step is another law at another dt). Its response time 1 / (gain K), K ~
// 2e4 N/m, is ~1e-4 s, 25 steps or more.
// Before the fix in update_servos the ledger took the lid's power and the dashpots' at the start
// of each step at the rate of the step before: ratio 0.53, a first-order dt/2 (F_e - F_adh) dr
// per change dr of the rate.
TEST(EnergyLedger, ServoWall) {
  const auto [a, b] = check_second_order(
      "servo",
      [] {
        Sim sim;
        const int mat = sim.add_material(alumina());
        sim.model.gravity = {0, 0, -9.81};
        sim.set_interactions({frictional(mat)});
        sim.add_plane(mat, {0, 0, 0}, {0, 0, 1});
        sim.add_plane(mat, {-1.2e-3, 0, 0}, {1, 0, 0});
        sim.add_plane(mat, {6.0e-3, 0, 0}, {-1, 0, 0});
        sim.add_plane(mat, {0, -1.2e-3, 0}, {0, 1, 0});
        sim.add_plane(mat, {0, 6.0e-3, 0}, {0, -1, 0});
        const int lid = sim.add_plane(mat, {0, 0, 8e-3}, {0, 0, -1});
        Wall& w = sim.model.walls[lid];
        w.has_servo = true;
        w.servo_force = 0.2;
        w.servo_gain = 0.5;
        w.servo_max_speed = 0.1;
        lattice(sim, mat, {0, 0, 1.2e-3}, 2.2e-3, 1e-3, 0.1, 100.0);
        return sim;
      },
      0.06,
      [](const Sim& sim, Ledger& l) {
        // [0] the lid's push at the end (N), [1] its offset (m), [2] steps below max speed
        double push = 0.0;
        const Contacts& cs = sim.state.contacts;
        for (size_t k = 0; k < cs.size(); ++k)
          if (cs.j[k] == -6) push += dot(sim.ws.kept_force[sim.ws.slot[k]], Vec3{0, 0, -1});
        l.seen[0] = push;
        l.seen[1] = sim.state.wall_offset[5];
        l.seen[2] += std::fabs(sim.state.wall_offset_rate[5]) < 0.1 ? 1 : 0;
      });
  EXPECT_NEAR(a.seen[0], 0.2, 0.02);        // on target at the end
  EXPECT_GT(a.seen[2], 0.5 * static_cast<double>(a.steps));  // controlled, not at max_speed
  EXPECT_GT(a.external, 1.0 * a.kinetic0);  // the lid's work
}

// ---------------------------------------------------------------- a moving mesh wall

// An hourglass-like flip: 27 spheres in a closed mesh box (8 x 8 x 8.5 mm, 12 triangles) that
// turns over, pi about a horizontal axis through its centre (smootherstep, from 5 to 40 ms):
// the spheres ride up the walls, slide and tumble across faces, edges and corners to the new
// floor. The box's work on them goes into external work.
TEST(EnergyLedger, FlippingMeshBox) {
  const auto [a, b] = check_second_order(
      "mesh box flip",
      [] {
        Sim sim;
        const int mat = sim.add_material(alumina());
        sim.model.gravity = {0, 0, -9.81};
        sim.set_interactions({frictional(mat)});
        sim.model.meshes.push_back(
            geometry::make_box({-1.5e-3, -1.5e-3, -0.5e-3}, {6.5e-3, 6.5e-3, 8e-3}));
        Wall box;
        box.material = mat;
        box.mesh = 0;
        box.motion = motion::make_schedule(
            {motion::Segment::rotate(0.005, 0.040, {1, 0, 0}, {2.5e-3, 2.5e-3, 3.75e-3}, kPi)});
        sim.model.walls.push_back(box);
        lattice(sim, mat, {0, 0, 1.0e-3}, 2.4e-3, 1e-3, 0.1, 100.0);
        return sim;
      },
      0.06,
      [](const Sim& sim, Ledger& l) {
        // [0] the mean height of the spheres at the end (the box turned about z = 3.75 mm: its
        // old floor is at z = 8 mm, its old lid, the new floor, at z = -0.5 mm); [1] particle-
        // steps touching the box at two or more distinct points (edges, corners)
        double z = 0.0;
        for (const Vec3& x : sim.state.particles.x) z += x.z / 27.0;
        l.seen[0] = z;
        for (const MeshSlots& m : sim.state.mesh_slots) l.seen[1] += m.n >= 2;
      });
  EXPECT_GT(a.external, 1.0 * a.kinetic0);  // the box lifted and turned them
  // they slid and fell to the new floor rather than riding the old one over (to z ~ 7 mm)
  EXPECT_LT(a.seen[0], 4.0e-3);
}

// ---------------------------------------------------------------- frustum walls

// The pour into a funnel of analytic surfaces: a static cone (r 2 mm at z = 0 to 5.5 mm at
// z = 4 mm, over a floor) under a cylinder (r 5.5 mm, z 4 to 20 mm) spinning about its axis at
// 30 rad/s (0.165 m/s at its face, from t = 0 on: no start-up jump): contacts inside a concave
// cone and cylinder (R* = sqrt(R R'') of the curved walls), the spinning face's friction doing
// work.
TEST(EnergyLedger, FrustumWalls) {
  const auto [a, b] = check_second_order(
      "frustum walls",
      [] {
        Sim sim;
        const int mat = sim.add_material(alumina());
        sim.model.gravity = {0, 0, -9.81};
        sim.set_interactions({frictional(mat)});
        sim.add_plane(mat, {0, 0, 0}, {0, 0, 1});
        Wall cone;
        cone.material = mat;
        cone.is_frustum = true;
        cone.point = {0, 0, 0};
        cone.normal = {0, 0, 1};
        cone.r0 = 2e-3, cone.z0 = 0.0, cone.r1 = 5.5e-3, cone.z1 = 4e-3;
        sim.model.walls.push_back(cone);
        Wall cylinder = cone;
        cylinder.r0 = cylinder.r1 = 5.5e-3, cylinder.z0 = 4e-3, cylinder.z1 = 20e-3;
        cylinder.motion = motion::make_schedule(
            {motion::Segment::spin(0.0, 1e9, {0, 0, 1}, {0, 0, 0}, 30.0, motion::Frame::world)});
        sim.model.walls.push_back(cylinder);
        lattice(sim, mat, {-2.4e-3, -2.4e-3, 6e-3}, 2.4e-3, 1e-3, 0.3, 300.0);
        return sim;
      },
      0.06,
      [](const Sim& sim, Ledger& l) {
        // contact-steps touching [0] the cone, [1] the cylinder
        const Contacts& cs = sim.state.contacts;
        for (size_t k = 0; k < cs.size(); ++k) {
          if (cs.delta[k] <= 0.0) continue;
          l.seen[0] += cs.j[k] == -2 ? 1 : 0;
          l.seen[1] += cs.j[k] == -3 ? 1 : 0;
        }
      });
  EXPECT_GT(a.seen[0], 1000.0);  // resting on the cone
  EXPECT_GT(a.seen[1], 100.0);   // rubbing the spinning cylinder
  EXPECT_GT(a.external, 0.01 * a.kinetic0);
}

}  // namespace
}  // namespace sg::test
