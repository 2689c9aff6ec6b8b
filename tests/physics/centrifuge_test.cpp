// Centrifuge: the case runs in a frame rotating about an axis (motion/rotating_frame.hpp). The
// force gather adds the fictitious accelerations to gravity,
//   a = -omega x (omega x r) - 2 omega x v - domega/dt x r,   r = x - centre,
// (v: the predicted velocity of the dashpots), and constant adhesion with `gravity: case` uses the
// local artificial gravity |g_lab + centrifugal| at the contact point x_c = x - (R - delta/2) n.
//
// Scenes: alumina spheres (rho = 3827 kg/m^3, E = 20 MPa, nu = 0.3), R = 1 mm, no lab gravity,
// dt = 0.2 T_R unless stated. A sphere resting on a flat wall of the rotor sits on a ridge of the
// centrifugal potential (its tangential component Omega^2 y grows away from y = 0), so a freely
// rolling sphere is unstable there (growth rate sqrt(5/7) Omega); the Coriolis force of the
// settling oscillation starts it rolling. The contact scenes therefore have Type C rolling
// resistance (mu_r = 0.1), which holds the sphere without touching the normal balance.
//
// FreeParticleAcrossSpinUpKinksIsSecondOrder guards the Euler term across the kinks of omega(t):
// sampled at the step nodes as a step function of time, each kink costs a velocity error of
// (dt/2) (domega/dt) r, first order in dt; the engine uses the rate averaged over
// [t - dt/2, t + dt/2] (one-sided at t = 0), which is second order (1.49e-6 and 3.73e-7 m at
// dt = 2e-4 and 1e-4 s, ratio 4.00).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "sandglass/run/load_case.hpp"
#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

constexpr double kR = 1.0e-3;  // sphere radius (m)
constexpr double kPi = std::numbers::pi;

void single_thread() {
#ifdef _OPENMP
  // one particle: threads only add fork/join waits (results do not depend on them)
  omp_set_num_threads(1);
#endif
}

int find_contact(const State& s, int i, int j) {
  for (size_t k = 0; k < s.contacts.size(); ++k)
    if (s.contacts.i[k] == i && s.contacts.j[k] == j) return static_cast<int>(k);
  return -1;
}

// Overlap where the Hertz force balances load(delta), a load that depends weakly on delta (the
// centre and the contact point move with it): fixed point, contracting by ~delta/r ~ 1e-5 per pass.
template <class Load>
double equilibrium_overlap(double E_star, Load load) {
  double d = 0.0;
  for (int it = 0; it < 50; ++it)
    d = std::pow(load(d) / ((4.0 / 3.0) * E_star * std::sqrt(kR)), 2.0 / 3.0);
  return d;
}

// A fixed plane wall (fields set by name: Wall grows members).
void add_plane(Sim& sim, int mat, Vec3 point, Vec3 normal) {
  Wall w;
  w.material = mat;
  w.point = point;
  w.normal = normal / norm(normal);
  sim.model.walls.push_back(w);
}

InteractionDef rotor_contact(int mat) {
  InteractionDef d = interaction(mat, mat, 0.2, 0.5);  // strong damping: settles in ~20 periods
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.1;
  return d;
}

constexpr double kRadius = 0.1;  // distance of the sphere from the axis (m)
constexpr double kGLevel = 10.0;

// ---------------------------------------------------------------------------------------------
// (4a) A sphere at r0 = 0.1 m from the axis against the rotor's outer wall (the plane x = r0 + R,
// normal -x towards the axis), Omega = sqrt(10 g0 / r0) = 31.3 rad/s about z, no lab gravity.
// At rest in the frame only the centrifugal force loads it, m Omega^2 x at its centre
// x = r0 + delta, so F_e(delta) = (4/3) E* sqrt(R) delta^1.5 = m Omega^2 (r0 + delta).
TEST(Centrifuge, SphereOnTheOuterWallCarriesTheCentrifugalLoad) {
  single_thread();
  const double W = motion::omega_for_g_level(kGLevel, kRadius);
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  sim.model.has_frame = true;  // before the interactions: `case` adhesion would read it
  sim.model.frame = motion::constant_frame({0, 0, 1}, {0, 0, 0}, W);
  sim.set_interactions({rotor_contact(mat)});
  add_plane(sim, mat, {kRadius + kR, 0, 0}, {-1, 0, 0});
  sim.add_particle(mat, kR, {kRadius, 0, 0});  // touching, at rest in the frame
  sim.init();
  const double m = sim.state.particles.mass[0];
  const double E_star = sim.model.pair(mat, mat).E_star;
  const double d_eq =
      equilibrium_overlap(E_star, [&](double d) { return m * W * W * (kRadius + d); });
  sim.run(static_cast<int64_t>(40e-3 / sim.model.dt));  // ~50 contact periods
  const int k = find_contact(sim.state, 0, -1);
  ASSERT_GE(k, 0);
  const Vec3 x = sim.state.particles.x[0];
  // Tolerance 1e-6 relative (brief): the settling leaves ~1e-10 after 40 ms (measured 1.0e-10 for
  // delta and for the force); the rounding of delta = R - (x_wall - x) at x = 0.1 m is 1e-11.
  EXPECT_NEAR(sim.state.contacts.delta[k] / d_eq, 1.0, 1e-6) << "delta_eq = " << d_eq;
  EXPECT_NEAR(sim.state.contacts.F_normal[k] / (m * W * W * x.x), 1.0, 1e-6);
  // The load is ~10 m g0 (10 G at r0; F_e / (10 m g0) = 1 + delta / r0 = 1 + 2e-5).
  EXPECT_NEAR(sim.state.contacts.F_normal[k] / (kGLevel * m * kG0), 1.0, 1e-4);
  EXPECT_LT(norm(sim.state.particles.v[0]), 1e-6);  // at rest in the frame (measured 1.5e-10 m/s)
}

// (4b) The same rotor from a case file, with the speed given as `g_level: 10, radius: 0.1`:
// Omega = sqrt(G g0 / r) (to rounding), and the sphere settles at the overlap where
// F_e = m Omega^2 x = G m g0 (x / r).
TEST(Centrifuge, GLevelAndRadiusFromTheCaseFile) {
  single_thread();
  const std::string text = R"(time: {end: 0.04, step: auto}
gravity: [0, 0, 0]
frame: {type: centrifuge, axis: [0, 0, 2], centre: [0, 0, 0], g_level: 10, radius: 0.1}
materials:
  alumina: {density: 3827, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.2
    static_friction: 0.5
    rolling: {model: type_c, coefficient: 0.1}
particles:
  - {material: alumina, radius: 1 mm, position: [0.1, 0, 0]}
walls:
  - {type: plane, material: alumina, point: [0.101, 0, 0], normal: [-1, 0, 0]}
)";
  Case c = load_case_text(text, "rotor.yaml", ".");
  const Model& model = c.model;
  ASSERT_TRUE(model.has_frame);
  const double W = std::sqrt(kGLevel * kG0 / kRadius);
  EXPECT_NEAR(model.frame.omega0, W, 1e-15 * W);
  EXPECT_NEAR(model.frame.omega1, W, 1e-15 * W);
  EXPECT_EQ(model.frame.t0, model.frame.t1);  // no spin-up: constant speed
  EXPECT_NEAR(norm(model.frame.axis - Vec3{0, 0, 1}), 0.0, 1e-15);  // normalised
  EXPECT_EQ(norm(model.frame.centre), 0.0);
  Workspace ws;
  initialize(model, c.state, ws);
  while (c.state.time < model.t_end) step(model, c.state, ws);
  const double m = c.state.particles.mass[0];
  const double E_star = model.pair(0, 0).E_star;
  const double d_eq = equilibrium_overlap(
      E_star, [&](double d) { return kGLevel * m * kG0 * (kRadius + d) / kRadius; });
  const int k = find_contact(c.state, 0, -1);
  ASSERT_GE(k, 0);
  // 1e-6 relative, as in (4a) (measured 1e-10).
  EXPECT_NEAR(c.state.contacts.delta[k] / d_eq, 1.0, 1e-6) << "delta_eq = " << d_eq;
}

// ---------------------------------------------------------------------------------------------
// (5) A free particle (no walls, no gravity) integrated in the rotating frame must follow the
// inertial straight line mapped into the frame, x_rot(t) = c + R(-theta(t)) (x0 + v0 t - c)
// (motion::to_frame_position). The frame has a tilted axis and an off-axis centre.
//
// Error of velocity Verlet here: second order, growing as T^2. The frame equations
// x'' = -2 Omega x x' - Omega x (Omega x x) have the double eigenvalue -i Omega in the plane of
// rotation (their solutions are (a + b t) e^(-i Omega t), the mapped line), so the O((Omega dt)^2)
// error of the step's rotation rate acts on a term that grows as t:
//   |x - x_exact| <= (Omega dt)^2 (Omega T)^2 |y|max,   |y| = distance from the centre
// (constant 1; measured 0.15-0.18 for Omega = 10-20 rad/s, T = 0.2-1.2 s), and we check the order
// by halving dt: ratio 4 +- 0.2.
const Vec3 kAxis = Vec3{0.1, -0.2, 1.0} / norm(Vec3{0.1, -0.2, 1.0});
const Vec3 kCentre{0.01, -0.02, 0.0};
const Vec3 kX0{0.05, 0.01, 0.02};    // inertial start (m), where the frames coincide (t = 0)
const Vec3 kV0{-0.05, 0.1, 0.02};    // inertial velocity (m/s)

struct FreeRun {
  double error = 0.0;  // max |x - x_exact| over the steps with t <= t_check (m)
  double bound = 0.0;  // (Omega_max dt)^2 (Omega_max t_check)^2 max |x_exact - c| (m)
};

FreeRun free_particle(const motion::RotatingFrame& f, double dt, double t_check) {
  single_thread();
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  sim.model.has_frame = true;
  sim.model.frame = f;
  sim.set_interactions({interaction(mat, mat, 1.0)});
  sim.add_particle(mat, kR, motion::to_frame_position(f, 0.0, kX0),
                   motion::to_frame_velocity(f, 0.0, kX0, kV0));
  sim.dt_override = dt;
  sim.init();
  FreeRun r;
  double y_max = 0.0;
  const int64_t n = std::llround(t_check / dt);
  for (int64_t s = 1; s <= n; ++s) {
    sim.run(1);
    const double t = sim.state.time;
    const Vec3 exact = motion::to_frame_position(f, t, kX0 + t * kV0);
    r.error = std::max(r.error, norm(sim.state.particles.x[0] - exact));
    y_max = std::max(y_max, norm(exact - f.centre));
  }
  const double w = std::max(std::fabs(f.omega0), std::fabs(f.omega1));
  r.bound = (w * dt) * (w * dt) * (w * t_check) * (w * t_check) * y_max;
  return r;
}

constexpr double kDt1 = 2.0e-4, kDt2 = 1.0e-4;  // s

// (5a) Constant Omega = 10 rad/s, 0.6 s (1 turn). Measured: 2.11e-6 and 5.28e-7 m (0.15 of the
// bound), ratio 4.00.
TEST(Centrifuge, FreeParticleFollowsTheMappedStraightLine) {
  const motion::RotatingFrame f = motion::constant_frame(kAxis, kCentre, 10.0);
  const FreeRun a = free_particle(f, kDt1, 0.6), b = free_particle(f, kDt2, 0.6);
  EXPECT_LT(a.error, a.bound);
  EXPECT_LT(b.error, b.bound);
  EXPECT_NEAR(a.error / b.error, 4.0, 0.2) << a.error << " " << b.error;
}

// The spin-up frame of a case file: `omega: 10 rad/s, spin_up: {from, start, end}`.
motion::RotatingFrame case_frame(const std::string& spin_up) {
  const std::string text =
      "time: {end: 0.6, step: auto}\ngravity: [0, 0, 0]\n"
      "frame: {type: centrifuge, axis: [0.1, -0.2, 1.0], centre: [0.01, -0.02, 0], "
      "omega: 10 rad/s, spin_up: " + spin_up + "}\n"
      "materials:\n  alumina: {density: 3827, youngs_modulus: 20 MPa, poisson_ratio: 0.3}\n"
      "interactions:\n  - {materials: [alumina, alumina], restitution: 1.0}\n"
      "particles:\n  - {material: alumina, radius: 1 mm, position: [0.05, 0.01, 0.02]}\n";
  const Case c = load_case_text(text, "spin_up.yaml", ".");
  EXPECT_TRUE(c.model.has_frame);
  EXPECT_NEAR(norm(c.model.frame.axis - kAxis), 0.0, 1e-15);
  return c.model.frame;
}

// (5b) During a spin-up from rest at t = 0 (`spin_up: {start: 0, end: 0.3 s}`, `from` defaults to
// 0): the Euler term -domega/dt x r acts from the first step, and up to the end of the ramp the
// error is second order. Measured: 1.17e-7 and 2.93e-8 m (0.05 of the bound), ratio 4.00.
TEST(Centrifuge, FreeParticleDuringASpinUp) {
  const motion::RotatingFrame f = case_frame("{start: 0, end: 0.3 s}");
  EXPECT_EQ(f.omega0, 0.0);
  EXPECT_EQ(f.omega1, 10.0);
  EXPECT_EQ(f.t0, 0.0);
  EXPECT_EQ(f.t1, 0.3);
  const FreeRun a = free_particle(f, kDt1, 0.3), b = free_particle(f, kDt2, 0.3);
  EXPECT_LT(a.error, a.bound);
  EXPECT_LT(b.error, b.bound);
  EXPECT_NEAR(a.error / b.error, 4.0, 0.2) << a.error << " " << b.error;
}

// (5c) A spin-up from 2 to 10 rad/s over [0.1, 0.3] s, then constant, run to 0.6 s: the same
// second-order bound and ratio must hold across the kinks of omega(t).
// With the rate sampled at the step nodes this measured 1.91e-4 and 9.51e-5 m (14 and 27 x the
// bound), ratio 2.0, first order: the Euler acceleration jumps at t0 and t1, so the trapezoid of
// velocity Verlet credits an extra (dt/2) (domega/dt) r from the first node at or after t0 until
// the node at t1, a position error ~ (dt/2) (domega/dt) r (t1 - t0) that then turns with the
// frame; its sign depends on whether the accumulated time lands just below or above t0 and t1.
TEST(Centrifuge, FreeParticleAcrossSpinUpKinksIsSecondOrder) {
  const motion::RotatingFrame f = case_frame("{from: 2 rad/s, start: 0.1 s, end: 0.3 s}");
  EXPECT_EQ(f.omega0, 2.0);
  EXPECT_EQ(f.t0, 0.1);
  const FreeRun a = free_particle(f, kDt1, 0.6), b = free_particle(f, kDt2, 0.6);
  EXPECT_LT(a.error, a.bound);
  EXPECT_LT(b.error, b.bound);
  EXPECT_NEAR(a.error / b.error, 4.0, 0.2) << a.error << " " << b.error;
}

// ---------------------------------------------------------------------------------------------
// (6) Constant adhesion with `gravity: case` in the rotor, no lab gravity: g of Eq. (1) is the
// local centrifugal acceleration Omega^2 x_c at the contact point. A sphere (centre at r0 = 0.1 m)
// hangs from a "ceiling": the plane x = x_w = r0 - R between it and the axis, normal +x
// (outwards). With the centre at x = x_w + R - delta and the contact point at
// x_c = x - (R - delta/2) = x_w - delta/2, the wall balances
//   F_e(delta) = f m Omega^2 (x_w - delta/2) - m Omega^2 (x_w + R - delta)
// = (f - 1) m Omega^2 r_centre - f m Omega^2 (R - delta/2): the (f - 1) m Omega^2 r of a uniform
// field, less the adhesion lost because g is smaller at the contact point than at the centre
// (3 % in force here; the uniform-field formula would put delta 2 % too deep, 1.422 vs 1.394 um).
// f = 1.5: it hangs; f = 0.5: the net pull outwards, ~(1 - f) m Omega^2 r, tears it off and it
// flies off on the inertial straight line.
struct CeilingScene {
  Sim sim;
  int mat = -1;
  double W = 0.0, x_w = 0.0;
  CeilingScene(double f_adh, double delta_adh) {
    single_thread();
    W = motion::omega_for_g_level(kGLevel, kRadius);
    x_w = kRadius - kR;
    mat = sim.add_material(alumina());
    sim.model.gravity = {0, 0, 0};
    sim.model.has_frame = true;  // before the interactions: `case` adhesion reads it
    sim.model.frame = motion::constant_frame({0, 0, 1}, {0, 0, 0}, W);
    InteractionDef d = rotor_contact(mat);
    d.adhesion = contact::AdhesionModel::constant;
    d.adhesion_params.f_adh = f_adh;
    d.adhesion_distance = delta_adh;
    d.adhesion_gravity_earth = false;  // gravity: case
    sim.set_interactions({d});
    add_plane(sim, mat, {x_w, 0, 0}, {1, 0, 0});
    sim.add_particle(mat, kR, {kRadius, 0, 0});  // touching (delta = 0), at rest in the frame
    sim.init();
  }
};

TEST(Centrifuge, CaseAdhesionHoldsASphereUnderTheCeiling) {
  const double f = 1.5, delta_adh = 1e-8;
  CeilingScene sc(f, delta_adh);
  Sim& sim = sc.sim;
  ASSERT_EQ(sim.model.pair(sc.mat, sc.mat).g_adh_local, 1);
  const double m = sim.state.particles.mass[0], W = sc.W, x_w = sc.x_w;
  const double E_star = sim.model.pair(sc.mat, sc.mat).E_star;
  const double d_eq = equilibrium_overlap(E_star, [&](double d) {
    return f * m * W * W * (x_w - 0.5 * d) - m * W * W * (x_w + kR - d);
  });
  double gap_max = -1.0;
  while (sim.state.time < 40e-3) {
    sim.run(1);
    gap_max = std::max(gap_max, sim.state.particles.x[0].x - (x_w + kR));
  }
  const int k = find_contact(sim.state, 0, -1);
  ASSERT_GE(k, 0);
  const Vec3 x = sim.state.particles.x[0];
  // Overlap within 1e-6 relative (brief), as in (4a). Measured 1.5e-9.
  EXPECT_NEAR(sim.state.contacts.delta[k] / d_eq, 1.0, 1e-6) << "delta_eq = " << d_eq;
  // The net normal force (Hertz - adhesion) holds the centrifugal load of the centre:
  // F_normal = -m Omega^2 x within 1e-6 relative. Measured 1.1e-9.
  EXPECT_NEAR(sim.state.contacts.F_normal[k] / (-m * W * W * x.x), 1.0, 1e-6);
  // It never left: the gap stayed within the adhesion range (it starts at 0, the widest a damped
  // motion from rest towards the wall reaches).
  EXPECT_LE(gap_max, delta_adh);
}

TEST(Centrifuge, CaseAdhesionReleasesASphereWhenTooWeak) {
  const double f = 0.5, delta_adh = 1e-8;
  CeilingScene sc(f, delta_adh);
  Sim& sim = sc.sim;
  ASSERT_EQ(sim.model.pair(sc.mat, sc.mat).g_adh_local, 1);
  const Particles& p = sim.state.particles;
  const double m = p.mass[0], W = sc.W, x_w = sc.x_w, dt = sim.model.dt;
  // First evaluation, delta = 0: centrifugal m Omega^2 (x_w + R) at the centre, adhesion
  // f m Omega^2 x_w at the contact point x_c = x_w, no Hertz force: exact to rounding (1e-14).
  const double fx = m * W * W * (x_w + kR) - f * m * W * W * x_w;
  EXPECT_NEAR(p.f[0].x / fx, 1.0, 1e-14);
  EXPECT_EQ(p.f[0].y, 0.0);
  EXPECT_EQ(p.f[0].z, 0.0);
  const double t_end = 10e-3;
  while (sim.state.time < t_end) sim.run(1);
  const double t = sim.state.time;
  // It left: after 10 ms it is far beyond the adhesion range (free flight: ~4.8 mm).
  EXPECT_GT(p.x[0].x - (x_w + kR), 0.1 * kR);
  // Free flight in the frame: the inertial straight line at the rotor speed, r(t) = r0
  // sqrt(1 + (Omega t)^2). The adhesive phase (gap <= delta_adh) lasts
  // t_a = sqrt(2 delta_adh / ((1 - f) Omega^2 x_w)) = 20 us; its impulse, at most
  // f Omega^2 x_w (t_a + dt) per unit mass, shifts r by no more than that times t.
  const double t_a = std::sqrt(2.0 * delta_adh / ((1.0 - f) * W * W * x_w));
  const double r_free = kRadius * std::sqrt(1.0 + W * W * t * t);
  const double r = std::hypot(p.x[0].x, p.x[0].y);
  EXPECT_NEAR(r, r_free, f * W * W * x_w * (t_a + dt) * t);  // measured 1.0e-5 m of 1.7e-5 m
}

}  // namespace
}  // namespace sg::test
