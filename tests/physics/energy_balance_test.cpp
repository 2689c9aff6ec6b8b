// The energy balance of energy.csv (integrate/step.cpp: account_energy; State::energy):
//   balance = kinetic + gravitational + elastic + dissipated - external_work - (value at t = 0)
// with elastic = Hertz + tangential and rolling springs (+ adhesion potential), dissipated = the
// time integral of each contact's dissipative power (F_e - F_c) v_n - F_t . v_t - M_r . w_r plus
// the spring energy the tangential and rolling springs release, and external work = the power of
// moving walls on the particles (F . v_wall + M_r . omega_wall) and of the rotating frame.
// Velocity Verlet changes the kinetic energy by the trapezoid of the force power up to a
// telescoping term (dt^2/8) |F|^2/m, and the ledger integrates its powers by the trapezoid rule, so
// the balance closes to O(dt^2): it tests that the contact forces and torques are consistent with
// the kinematics they are computed from (lever arms, the relative velocity, the Hertz force as
// the gradient of its energy, the wall velocity) and that no mechanism is left out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

struct Lcg {
  uint64_t s = 777;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }
};

struct Balance {
  double worst = 0.0;       // largest |balance| over the run (J)
  double dissipated = 0.0;  // at the end (J)
  double external = 0.0;    // |external work| at the end (J)
  double kinetic0 = 0.0;
  double rolling = 0.0;  // largest |rolling torque| seen (N m), to show the mechanism acted
  int64_t sliding = 0;   // contact-steps at the Coulomb limit
};

// 27 alumina spheres (R = 1 mm) on a jittered 3 x 3 x 3 lattice, random velocities up to
// 0.3 m/s and spins up to 300 rad/s, poured onto a floor under gravity: e = 0.5, mu = 0.5,
// rolling resistance `model` with mu_r = 0.1, for 60 ms (impacts, sliding, rolling, the pile
// spreading and slowing). dt = fraction x T_R.
enum class Drive { none, belt, centrifuge };

Balance pour(double fraction, contact::RollingModel model, Drive drive = Drive::none) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Sim sim;
  const int a = sim.add_material(alumina());
  sim.model.gravity = {0, 0, -9.81};
  InteractionDef d = interaction(a, a, 0.5, 0.5);
  d.rolling = model;
  d.rolling_coefficient = 0.1;
  sim.set_interactions({d});
  // belt: the floor translates along itself at 0.2 m/s; centrifuge: the case runs in a frame
  // spun up about the vertical through (2.4, 2.4, 0) mm from 0 to 30 rad/s over the 60 ms
  sim.add_plane(a, {0, 0, 0}, {0, 0, 1}, drive == Drive::belt ? Vec3{0.2, 0, 0} : Vec3{});
  if (drive == Drive::centrifuge) {
    sim.model.has_frame = true;
    sim.model.frame = motion::spin_up_frame({0, 0, 1}, {2.4e-3, 2.4e-3, 0}, 0.0, 30.0, 0.0, 0.06);
  }
  Lcg rng;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        sim.add_particle(a, 1e-3,
                         {2.4e-3 * i + 1e-4 * rng.next(), 2.4e-3 * j + 1e-4 * rng.next(),
                          1.5e-3 + 2.4e-3 * k + 1e-4 * rng.next()},
                         {0.3 * rng.next(), 0.3 * rng.next(), 0.3 * rng.next()},
                         {300 * rng.next(), 300 * rng.next(), 300 * rng.next()});
  sim.rayleigh_fraction = fraction;
  sim.init();
  Balance b;
  b.kinetic0 = energies(sim.model, sim.state).kinetic;
  const int64_t n = static_cast<int64_t>(std::llround(0.06 / sim.model.dt));
  for (int64_t s = 0; s < n; ++s) {
    sim.run(1);
    b.worst = std::max(b.worst, std::fabs(energy_balance(sim.model, sim.state)));
    const Contacts& cs = sim.state.contacts;
    for (size_t k = 0; k < cs.size(); ++k)
      b.sliding += cs.delta[k] > 0.0 && cs.history[k].is_sliding ? 1 : 0;
  }
  b.dissipated = sim.state.energy.dissipated;
  b.external = std::fabs(sim.state.energy.external_work);
  return b;
}

// Tolerance: |balance| <= 1e-3 of the energy dissipated (at the end; the worst over every step),
// at 0.05 and 0.025 T_R (at 0.1 T_R it is 2e-3); and second order: the worst balance at half the
// step is a quarter, within [0.15, 0.4] (2^-2 = 0.25, with room for the random walk of the
// contact events' errors).
void check_pour(contact::RollingModel model, const char* name, Drive drive = Drive::none) {
  const Balance a = pour(0.05, model, drive), b = pour(0.025, model, drive);
  const double scale_a = a.dissipated + a.external, scale_b = b.dissipated + b.external;
  std::printf(
      "[ measured ] %s: dissipated %.6g J, external work %.6g J, kinetic at the start "
      "%.6g J; worst |balance| %.3g J (%.3g of dissipated + |external|) at 0.05 T_R, "
      "%.3g J (%.3g) at 0.025 T_R, ratio %.3f; sliding contact-steps %lld\n",
      name, a.dissipated, a.external, a.kinetic0, a.worst, a.worst / scale_a, b.worst,
      b.worst / scale_b, b.worst / a.worst, static_cast<long long>(a.sliding));
  EXPECT_GT(a.dissipated, 0.5 * a.kinetic0);  // the pour dissipates most of what it has
  EXPECT_GT(a.sliding, 100);                  // friction slid
  if (drive == Drive::none) {
    EXPECT_EQ(a.external, 0.0);  // nothing moves
  } else {
    // the drive did work, 100 x the balance tolerance: leaving it out would fail the balance
    EXPECT_GT(a.external, 0.1 * a.kinetic0);
  }
  EXPECT_LT(a.worst, 1e-3 * scale_a);
  EXPECT_LT(b.worst, 1e-3 * scale_b);
  EXPECT_GT(b.worst / a.worst, 0.15);
  EXPECT_LT(b.worst / a.worst, 0.4);
}

TEST(EnergyBalance, FrictionalDampedPourTypeC) {
  check_pour(contact::RollingModel::type_c, "pour, type C");
}
TEST(EnergyBalance, FrictionalDampedPourTypeA) {
  check_pour(contact::RollingModel::type_a, "pour, type A");
}
// External work: the same pour onto a belt (the moving floor drags the spheres through friction
// and rolling resistance) and in a spinning-up centrifuge frame (centrifugal, Coriolis and Euler
// forces).
TEST(EnergyBalance, PourOntoBeltClosesWithWallWork) {
  check_pour(contact::RollingModel::type_c, "belt, type C", Drive::belt);
}
TEST(EnergyBalance, PourInSpinningFrameClosesWithFrameWork) {
  check_pour(contact::RollingModel::type_c, "centrifuge, type C", Drive::centrifuge);
}

}  // namespace
}  // namespace sg::test
