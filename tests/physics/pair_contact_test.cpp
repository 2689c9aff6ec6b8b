// Contacts between two free, unequal spheres and the loads a wall reports:
//  - rolling resistance between spheres of radii 1 and 0.5 mm (Type A and Type C): the torque
//    uses R* = R_i R_j / (R_i + R_j), acts on both spheres with opposite signs, and the relative
//    rotation follows the pair's spin inertia 1/I = 1/I_i + 1/I_j (pure torques turn the spins);
//  - angular momentum of a frictional, oblique, spinning pair collision (tangential force at the
//    common contact point, rolling torques equal and opposite): conserved to rounding;
//  - walls.csv torque of a sphere resting off-centre on a floor: r x F with F = -m g (the weight).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"
#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

void one_thread() {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
}

constexpr double kRi = 1.0e-3, kRj = 0.5e-3;

// Two alumina spheres along x, touching, held together without gravity by constant adhesion
// (f_adh = 5, g = 9.80665 m/s^2: F_adh = 5 m_j g), frictionless (only the rolling torque acts on
// the spins), rolling model `model` with mu_r = 0.2 (Type C undamped: eta_r = 0). They start at
// the overlap where Hertz balances the adhesion, so the normal force is steady:
// F_c = F_adh. Sphere i spins at w0 about +y, j at rest: relative rolling w_r = w0 about y.
struct Pair {
  Sim sim;
  double F_c = 0.0, R_star = 0.0, I_i = 0.0, I_j = 0.0, E_star = 0.0;
  Pair(contact::RollingModel model, double w0) {
    one_thread();
    const int a = sim.add_material(alumina());
    sim.model.gravity = {0, 0, 0};
    InteractionDef d = interaction(a, a, 0.5, 0.0);
    d.rolling = model;
    d.rolling_coefficient = 0.2;
    d.rolling_damping = 0.0;
    d.adhesion = contact::AdhesionModel::constant;
    d.adhesion_params.f_adh = 5.0;
    d.adhesion_distance = 1e-6;
    d.adhesion_gravity_earth = true;  // g = 9.80665 m/s^2 (the case has no gravity)
    sim.set_interactions({d});
    E_star = sim.model.pair(a, a).E_star;
    R_star = kRi * kRj / (kRi + kRj);
    const double m_j = 4.0 / 3.0 * M_PI * kRj * kRj * kRj * alumina().density;
    F_c = 5.0 * m_j * kG0;
    const double delta = std::pow(3.0 * F_c / (4.0 * E_star * std::sqrt(R_star)), 2.0 / 3.0);
    sim.add_particle(a, kRi, {0, 0, 0}, {}, {0, w0, 0});
    sim.add_particle(a, kRj, {kRi + kRj - delta, 0, 0});
    sim.init();
    I_i = sim.state.particles.inertia[0];
    I_j = sim.state.particles.inertia[1];
  }
};

// Type A: M = mu_r R* F_c on i against its relative rolling, the opposite on j, until the
// relative rolling stops at t = w0 / (M (1/I_i + 1/I_j)); then both spin at the common rate
// I_i w0 / (I_i + I_j) (angular momentum). Checked: each sphere's angular deceleration within
// 1e-6 (the normal force is steady to ~1e-9), the time the relative rolling falls below 1e-3 w0
// within 8 steps after the analytic stop (the stop limit I_s |w_r| / (2 dt) takes over once
// |w_r| < 2 M dt / I_s and the rest decays geometrically, about halving each step: measured 5.7
// steps), the final spins within 1e-6, the total spin angular momentum to 1e-12.
TEST(PairRolling, TypeABetweenUnequalSpheres) {
  const double w0 = 20.0;
  Pair p(contact::RollingModel::type_a, w0);
  const double M = 0.2 * p.R_star * p.F_c;
  const double t_stop = w0 / (M * (1.0 / p.I_i + 1.0 / p.I_j));
  const Particles& q = p.sim.state.particles;
  const double L0 = p.I_i * q.w[0].y + p.I_j * q.w[1].y;
  // deceleration over the first half of the stop time
  const double t_half = 0.5 * t_stop;
  while (p.sim.state.time < t_half) p.sim.run(1);
  const double t1 = p.sim.state.time;
  const double a_i = (q.w[0].y - w0) / t1, a_j = q.w[1].y / t1;
  double t_seen = -1.0;
  while (p.sim.state.time < 1.5 * t_stop) {
    p.sim.run(1);
    if (t_seen < 0.0 && std::fabs(q.w[0].y - q.w[1].y) < 1e-3 * w0) t_seen = p.sim.state.time;
  }
  const double w_end = p.I_i * w0 / (p.I_i + p.I_j);
  const double L1 = p.I_i * q.w[0].y + p.I_j * q.w[1].y;
  std::printf(
      "[ measured ] type A pair: dw_i/dt %.9g (exp %.9g), dw_j/dt %.9g (exp %.9g), stop "
      "%.6g s (exp %.6g s), spins %.9g %.9g (exp %.9g), L drift %.2g\n",
      a_i, -M / p.I_i, a_j, M / p.I_j, t_seen, t_stop, q.w[0].y, q.w[1].y, w_end, L1 / L0 - 1.0);
  EXPECT_NEAR(a_i / (-M / p.I_i), 1.0, 1e-6);
  EXPECT_NEAR(a_j / (M / p.I_j), 1.0, 1e-6);
  EXPECT_GT(t_seen, t_stop - 1.01 * p.sim.model.dt);
  EXPECT_LT(t_seen, t_stop + 8.0 * p.sim.model.dt);
  EXPECT_NEAR(q.w[0].y / w_end, 1.0, 1e-6);
  EXPECT_NEAR(q.w[1].y / w_end, 1.0, 1e-6);
  EXPECT_NEAR(L1 / L0, 1.0, 1e-12);
}

// Type C, undamped, amplitude below the cap: the relative rotation theta_r = int w_r dt
// oscillates harmonically with omega = sqrt(k_r (1/I_i + 1/I_j)), k_r = 2.25 S_n mu_r^2 R*^2,
// S_n = 2 E* sqrt(R* delta). Checked: the period from the zero crossings of w_r within 1e-3
// (velocity Verlet's phase error (omega dt)^2 / 24 is ~1e-5 here; the crossings are
// interpolated), the torque on j the opposite of that on i at every step (to rounding).
TEST(PairRolling, TypeCBetweenUnequalSpheres) {
  Pair p0(contact::RollingModel::type_c, 0.0);
  const double delta = std::pow(3.0 * p0.F_c / (4.0 * p0.E_star * std::sqrt(p0.R_star)), 2.0 / 3.0);
  const double S_n = 2.0 * p0.E_star * std::sqrt(p0.R_star * delta);
  const double k_r = 2.25 * S_n * 0.04 * p0.R_star * p0.R_star;
  const double omega = std::sqrt(k_r * (1.0 / p0.I_i + 1.0 / p0.I_j));
  // amplitude a quarter of the cap: theta_max = w0 / omega = 0.25 mu_r R* F_c / k_r
  const double w0 = 0.25 * 0.2 * p0.R_star * p0.F_c / k_r * omega;
  Pair p(contact::RollingModel::type_c, w0);
  const Particles& q = p.sim.state.particles;
  const double T = 2.0 * M_PI / omega;
  std::vector<double> crossings;
  double prev = q.w[0].y - q.w[1].y, worst_pair = 0.0, t_prev = 0.0;
  while (p.sim.state.time < 5.2 * T) {
    p.sim.run(1);
    const double wr = q.w[0].y - q.w[1].y;
    if (prev > 0.0 && wr <= 0.0)  // downward crossing, linear interpolation
      crossings.push_back(t_prev + p.sim.model.dt * prev / (prev - wr));
    prev = wr;
    t_prev = p.sim.state.time;
    worst_pair = std::max(worst_pair, std::fabs(q.torque[0].y + q.torque[1].y) /
                                          std::max(1e-300, std::fabs(q.torque[0].y)));
  }
  ASSERT_GE(crossings.size(), 4u);
  const double T_meas =
      (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  std::printf(
      "[ measured ] type C pair: period %.9g s (exp %.9g s, rel %.2g, %.0f steps per "
      "period), torque_i + torque_j %.2g of torque_i\n",
      T_meas, T, T_meas / T - 1.0, T / p.sim.model.dt, worst_pair);
  EXPECT_NEAR(T_meas / T, 1.0, 1e-3);
  EXPECT_LT(worst_pair, 1e-12);
}

// Total angular momentum about the origin, sum m x x v + I w.
Vec3 angular_momentum(const Particles& p) {
  Vec3 L{};
  for (size_t q = 0; q < p.size(); ++q)
    L += p.mass[q] * cross(p.x[q], p.v[q]) + p.inertia[q] * p.w[q];
  return L;
}

// Frictional (mu = 0.5, e = 0.5, Type C rolling mu_r = 0.1) oblique collision of spheres of
// radii 1 and 0.5 mm with spins, offset so the impact is 40 degrees off-centre: every force acts
// at the common contact point (x_i - r_i n = x_j + r_j n) and the rolling torques are opposite,
// so sum x x F + tau = 0 at each evaluation and velocity Verlet conserves the total angular
// momentum exactly, up to rounding. Tolerance 1e-12 of the largest of the orbital and spin
// momenta; the spins and orbits change by order one (checked), so the exchange was real.
TEST(PairCollision, AngularMomentumConservedInFrictionalObliqueImpact) {
  one_thread();
  Sim sim;
  const int a = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  InteractionDef d = interaction(a, a, 0.5, 0.5);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.1;
  sim.set_interactions({d});
  const double b = (kRi + kRj) * std::sin(40.0 * M_PI / 180.0);
  sim.add_particle(a, kRi, {0, 0, 0}, {0.2, 0, 0}, {10, -30, 50});
  sim.add_particle(a, kRj, {2.5e-3, b, 0.3e-3}, {-0.3, 0, 0}, {-40, 0, 20});
  sim.init();
  const Particles& p = sim.state.particles;
  const Vec3 L0 = angular_momentum(p);
  const Vec3 w0 = p.w[0];
  const double scale = std::max(norm(L0), p.inertia[0] * norm(w0));
  double worst = 0.0;
  int touching = 0;
  for (int s = 0; s < 3000; ++s) {
    sim.run(1);
    worst = std::max(worst, norm(angular_momentum(p) - L0) / scale);
    touching += sim.state.contacts.size() > 0 && sim.state.contacts.delta[0] > 0.0;
  }
  std::printf(
      "[ measured ] oblique pair: |L - L0| / L %.2g over %d contact steps; spin of i "
      "changed by %.3g rad/s\n",
      worst, touching, norm(p.w[0] - w0));
  EXPECT_GT(touching, 5);
  EXPECT_GT(norm(p.w[0] - w0), 1.0);
  EXPECT_LT(worst, 1e-12);
}

// A sphere (R = 1 mm) resting at (3, -2) mm on the floor z = 0 (point at the origin): the floor's
// load in walls.csv is F = (0, 0, -m g) and, about the floor's reference point, the torque
// r x F = (x, y, z) x (0, 0, -m g) = (-m g y, m g x, 0) (the arm's z is parallel to F). Through a
// run of the case and the CSV file (14 significant digits), within 1e-9 relative (the sphere is
// settled; the CSV rounding is 1e-14).
TEST(WallLoads, TorqueOfOffCentreSphereIsRCrossWeight) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("sg_wall_torque_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string text = R"(time: {end: 0.02, step: 5.0e-6}
gravity: [0, 0, -9.81]
materials:
  a: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [a, a], restitution: 0.3, static_friction: 0.5}
particles:
  - {material: a, radius: 1.0e-3, position: [3.0e-3, -2.0e-3, 0.999e-3]}
walls:
  - {type: plane, material: a, point: [0, 0, 0], normal: [0, 0, 1]}
output: {interval: 0.01, vtk: false, particles_csv: false, contacts_csv: false}
checkpoint: {enabled: false}
)";
  Case c = load_case_text(text, "torque.yaml", dir.string());
  RunOptions o;
  o.out_dir = dir.string();
  o.progress = false;
  run_case(c, o);
  std::ifstream in(dir / "walls.csv");
  std::string line, last;
  while (std::getline(in, line)) last = line;
  std::stringstream ss(last);
  double v[11];
  for (double& x : v) {
    std::string cell;
    std::getline(ss, cell, ',');
    x = std::stod(cell);
  }
  const double m = 4.0 / 3.0 * M_PI * 1e-9 * 3827.0, W = m * 9.81;
  std::printf(
      "[ measured ] walls.csv: F = (%.6g, %.6g, %.6g) N, torque = (%.9g, %.9g, %.9g) N m, "
      "expected (%.9g, %.9g, 0)\n",
      v[2], v[3], v[4], v[5], v[6], v[7], W * 2.0e-3, W * 3.0e-3);
  EXPECT_NEAR(v[4] / -W, 1.0, 1e-9);
  EXPECT_NEAR(v[5] / (W * 2.0e-3), 1.0, 1e-9);  // -m g y with y = -2 mm
  EXPECT_NEAR(v[6] / (W * 3.0e-3), 1.0, 1e-9);  // m g x
  EXPECT_NEAR(v[7], 0.0, 1e-12 * W * 3.0e-3);
  EXPECT_NEAR(v[2], 0.0, 1e-12 * W);
  EXPECT_NEAR(v[3], 0.0, 1e-12 * W);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sg::test
