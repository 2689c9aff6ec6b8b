// Walls with a prescribed motion (motion/schedule.hpp) against rigid-body solutions.
//
// The contact sees the wall's material velocity at the contact point, v_wall(x_c) = v_lin +
// omega x (x_c - pivot) (integrate/step.cpp: the mid-step twist moves the springs, the current
// twist feeds the dashpots), so a moving wall drags a sphere through friction like a belt or a
// turntable.
//
// Scenes: alumina spheres (Table 1 of the reference paper: rho = 3827 kg/m^3, E = 20 MPa,
// nu = 0.3), R = 1 mm, dt = 0.2 T_R (Sim default, 15.1 us). Every check compares with an analytic
// value; each tolerance is stated beside its assertion with the reason for its size. Measured
// values (Release, this engine) are quoted as "measured".
//
// RotatingBoxCornerContactsStick and TurntableOrbitRadiusStaysConstant guard the spring
// kinematics of a rotating wall: the wall's mid-step velocity is taken at the mid-step contact
// point x_c - (dt/2) v(n+1/2). Taken at the end-of-step contact point instead, it differs from
// the velocity of the material point the sphere touched by (dt/2) omega x v, a spurious slip of
// Omega^2 r dt / 2, first order in dt, and both tests fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "sandglass/run/load_case.hpp"
#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

constexpr double kR = 1.0e-3;  // sphere radius (m)
constexpr double kG = 9.81;    // gravity (m/s^2)
constexpr double kPi = std::numbers::pi;

void single_thread() {
#ifdef _OPENMP
  // a handful of particles: threads only add fork/join waits (results do not depend on them)
  omp_set_num_threads(1);
#endif
}

// Overlap at which the Hertz force (4/3) E* sqrt(R*) delta^1.5 equals F.
double hertz_overlap(double E_star, double R_star, double F) {
  return std::pow(F / ((4.0 / 3.0) * E_star * std::sqrt(R_star)), 2.0 / 3.0);
}

double sphere_mass() { return 4.0 / 3.0 * kPi * kR * kR * kR * alumina().density; }

// E* of alumina against alumina: E / (2 (1 - nu^2)).
double alumina_E_star() {
  const Material a = alumina();
  return a.youngs_modulus / (2.0 * (1.0 - a.poisson_ratio * a.poisson_ratio));
}

// Index of the contact (i, j) in the current list, or -1.
int find_contact(const State& s, int i, int j) {
  for (size_t k = 0; k < s.contacts.size(); ++k)
    if (s.contacts.i[k] == i && s.contacts.j[k] == j) return static_cast<int>(k);
  return -1;
}

int add_wall(Sim& sim, int mat, Vec3 point, Vec3 normal, const motion::Schedule& schedule) {
  Wall w;
  w.material = mat;
  w.point = point;
  w.normal = normal / norm(normal);
  w.motion = schedule;
  sim.model.walls.push_back(w);
  return static_cast<int>(sim.model.walls.size()) - 1;
}

// ---------------------------------------------------------------------------------------------
// (1) Belt: the floor z = 0 translates along +x under a sphere at rest (mu = 0.5, gravity -z):
// at rest until t1, then V = 0.1 m/s (a sudden start), then a linear ramp down to rest over
// [t2, t3], then at rest.
//
// Friction acts at the contact point only, at the lever arm r = R - delta/2 (step.cpp), so
//   m dv_x/dt = F,  I dw_y/dt = -r F   =>   J = m r v_x + I w_y is constant (= 0 from rest)
// whatever the floor does (angular momentum about the contact line). Velocity Verlet keeps J
// exactly: both half kicks use the same F. Rolling without slip on a belt of speed V(t) is
// v_x - r w_y = V, hence
//   v_x = k V,  w_y = -m r v_x / I,  k = 1 / (1 + m r^2 / I);  r = R: v_x = (2/7) V, w_y = -(5/7) V/R
// (the sphere spins backwards and moves at 2/7 of the belt speed, not with the belt).
// Sudden start: sliding at a = mu_d g until the slip v_x - r w_y reaches V, at
// t* = k V / (mu_d g) = 2 V / (7 mu_d g); then it rolls against the belt and friction does no
// work (F_t -> 0). When the floor stops the sphere does NOT keep rolling: J = 0 and rolling on a
// floor at rest (v_x = r w_y) force v_x = w_y = 0. The ramp-down needs the friction
// k m A = 0.29 m (5 m/s^2) < mu m g, so the sphere rolls without slip at v_x = k V(t) throughout
// and ends at rest together with the floor.
TEST(MovingWalls, BeltDragsSphereToTwoSeventhsAndStopsWithIt) {
  single_thread();
  const double V = 0.1, mu = 0.5;
  const double t1 = 1.0e-3;        // belt starts (s)
  const double t2 = t1 + 30.0e-3;  // ramp-down starts (s)
  const double t3 = t2 + 20.0e-3;  // belt at rest again (s)
  const double t_end = t3 + 20.0e-3;
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0.0, 0.0, -kG};
  sim.set_interactions({interaction(mat, mat, 0.5, mu)});
  add_wall(sim, mat, {0, 0, 0}, {0, 0, 1},
           motion::make_schedule(
               {motion::Segment::translate(t1, t2, {V, 0, 0}, motion::Frame::world),
                motion::Segment::ramp(t2, t3, {V, 0, 0}, {0, 0, 0}, motion::Frame::world)}));
  const double delta0 = hertz_overlap(alumina_E_star(), kR, sphere_mass() * kG);
  sim.add_particle(mat, kR, {0.0, 0.0, kR - delta0});  // at the static overlap: no transient
  sim.init();
  const Particles& p = sim.state.particles;
  const Contacts& cs = sim.state.contacts;
  const double m = p.mass[0], I = p.inertia[0], dt = sim.model.dt;
  auto belt = [&](double t) {
    if (t < t1 || t >= t3) return 0.0;
    if (t < t2) return V;
    return V * (1.0 - (t - t2) / (t3 - t2));
  };
  const double r = kR - 0.5 * delta0;
  const double k_roll = 1.0 / (1.0 + m * r * r / I);
  const double t_star = k_roll * V / (mu * kG);
  // the lever arm shifts 2/7 by 3.5e-4 here; the checks below use k_roll
  EXPECT_NEAR(k_roll, 2.0 / 7.0, 5e-4);

  double worst_J = 0.0, worst_slide = 0.0, worst_ramp = 0.0, worst_plane = 0.0;
  double v_roll = 0.0, w_roll = 0.0, Ft_roll = 1.0;
  while (sim.state.time < t_end) {
    sim.run(1);
    const double t = sim.state.time;
    const int k = find_contact(sim.state, 0, -1);
    ASSERT_GE(k, 0) << "t = " << t;
    ASSERT_GT(cs.delta[k], 0.0) << "lost contact at t = " << t;
    const double rr = kR - 0.5 * cs.delta[k];
    worst_J = std::max(worst_J, std::fabs(m * rr * p.v[0].x + I * p.w[0].y) / (m * kR * V));
    worst_plane = std::max({worst_plane, std::fabs(p.v[0].y) / V, std::fabs(p.w[0].x) * kR / V,
                            std::fabs(p.w[0].z) * kR / V});
    // sliding phase, away from its end (where the dashpot lets the contact stick early)
    if (t > t1 && t < t1 + 0.8 * t_star) {
      EXPECT_EQ(cs.history[k].is_sliding, 1) << "t = " << t;
      worst_slide = std::max(worst_slide, std::fabs(p.v[0].x - mu * kG * (t - t1)) / (mu * kG * dt));
    }
    // second half of the ramp-down, after the transient of its start (10 ms = 15 periods of the
    // tangential contact oscillation, damping ratio ~0.37)
    if (t > 0.5 * (t2 + t3) && t < t3)
      worst_ramp = std::max(worst_ramp, std::fabs(p.v[0].x - k_roll * belt(t)) / V);
    if (t < t2 && t + dt >= t2) {  // last step before the ramp: 24 ms of rolling on the belt
      v_roll = p.v[0].x;
      w_roll = p.w[0].y;
      Ft_roll = cs.F_t[k];
    }
  }
  // J: 1e-12 of m R V. Velocity Verlet conserves it exactly up to rounding (~1e-16 per step over
  // 4,700 steps) and the lever arm moves with delta only, which stays at its static value since
  // friction does not load the normal direction. Measured 7.9e-15.
  EXPECT_LT(worst_J, 1e-12);
  // Motion in the x-z plane only: exactly zero (nothing has a y component).
  EXPECT_EQ(worst_plane, 0.0);
  // Sliding: v_x = mu g (t - t1). Constant force is exact in velocity Verlet; the only error is the
  // onset at the first step at or after t1 with a half kick, |error| <= mu g dt / 2. Measured 0.46.
  EXPECT_LE(worst_slide, 0.5 + 1e-9);
  // Rolling against the belt: v_x = k V, w_y = -m r k V / I, within 1e-9 V. The stick transient has
  // decayed by ~e^-80 in 36 periods; what remains is rounding. Measured 2e-15 (0.285813608264 V;
  // 2/7 = 0.285714285714).
  EXPECT_NEAR(v_roll / V, k_roll, 1e-9);
  EXPECT_NEAR(w_roll * kR / V, -m * r * k_roll / I * kR, 1e-9);
  // No friction work while rolling: F_t below 1e-9 of mu m g (measured 4e-14 of it).
  EXPECT_LT(Ft_roll, 1e-9 * mu * m * kG);
  // Ramp-down: rolling without slip at k V(t), within 1e-9 V (measured 6e-15).
  EXPECT_LT(worst_ramp, 1e-9);
  // Ends at rest with the floor: |v| and R |w| below 1e-9 V (measured 9e-16 and 6e-16 m/s).
  EXPECT_LT(norm(p.v[0]), 1e-9 * V);
  EXPECT_LT(norm(p.w[0]) * kR, 1e-9 * V);
}

// ---------------------------------------------------------------------------------------------
// (2) Rotating box: the six planes of the cube [-L, L]^3 (L = 5 mm) share one `spin` schedule,
// Omega = 20 rad/s about z through the centre, from t = 0. Spheres start at rest.
struct BoxScene {
  Sim sim;
  double Omega = 0.0;
  BoxScene(double L, double omega, Vec3 gravity, double mu, const std::vector<Vec3>& at)
      : Omega(omega) {
    single_thread();
    const int mat = sim.add_material(alumina());
    sim.model.gravity = gravity;
    sim.set_interactions({interaction(mat, mat, 0.5, mu)});
    const motion::Schedule spin =
        motion::make_schedule({motion::Segment::spin(0.0, 1e9, {0, 0, 1}, {0, 0, 0}, Omega)});
    add_wall(sim, mat, {0, 0, -L}, {0, 0, 1}, spin);  // wall 0: floor
    add_wall(sim, mat, {0, 0, L}, {0, 0, -1}, spin);
    add_wall(sim, mat, {-L, 0, 0}, {1, 0, 0}, spin);
    add_wall(sim, mat, {L, 0, 0}, {-1, 0, 0}, spin);
    add_wall(sim, mat, {0, -L, 0}, {0, 1, 0}, spin);
    add_wall(sim, mat, {0, L, 0}, {0, -1, 0}, spin);
    for (Vec3 q : at) sim.add_particle(mat, kR, q);
    sim.init();
  }
  int n() const { return static_cast<int>(sim.state.particles.size()); }
  // angular velocity about the axis of particle q: (r_perp x v)_z / |r_perp|^2
  double orbit_rate(int q) const {
    const Particles& p = sim.state.particles;
    const Vec3 rp{p.x[q].x, p.x[q].y, 0.0};
    return cross(rp, p.v[q]).z / norm2(rp);
  }
  double radius(int q) const {
    return std::hypot(sim.state.particles.x[q].x, sim.state.particles.x[q].y);
  }
};

constexpr double kBoxL = 5.0e-3;    // half side (m)
constexpr double kBoxOmega = 20.0;  // rad/s

// (2a) Gravity along the axis, eight spheres on the floor at 2.5-3.5 mm from the axis. The floor
// is a turntable: a sphere rolling without slip on a turntable obeys
//   (1 + m r^2 / I) dv/dt = Omega z x v   =>   it circles at Omega k, k = 1 / (1 + m r^2 / I) = 2/7,
// never at Omega (the classic ball on a turntable; r = R - delta/2 as in (1)). Started at rest it
// slides for k Omega r_q / (mu g) < 5 ms, then rolls on a circle about the axis itself, so it never
// reaches the side walls, and its spin about z stays 0 (no torsional friction in the model).
// The box carries such spheres along only when something stops the rolling: see (2c).
std::vector<Vec3> floor_spheres() {
  const double z0 = -kBoxL + kR - hertz_overlap(alumina_E_star(), kR, sphere_mass() * kG);
  const double a = 2.5e-3;
  std::vector<Vec3> at;
  for (Vec3 q : {Vec3{a, a, 0}, Vec3{-a, a, 0}, Vec3{-a, -a, 0}, Vec3{a, -a, 0}, Vec3{a, 0, 0},
                 Vec3{0, a, 0}, Vec3{-a, 0, 0}, Vec3{0, -a, 0}})
    at.push_back({q.x, q.y, z0});
  return at;
}

TEST(MovingWalls, TurntableSpheresOrbitAtTwoSevenths) {
  BoxScene sc(kBoxL, kBoxOmega, {0, 0, -kG}, 0.5, floor_spheres());
  Sim& sim = sc.sim;
  const Particles& p = sim.state.particles;
  const double delta0 = hertz_overlap(alumina_E_star(), kR, p.mass[0] * kG);
  const double r = kR - 0.5 * delta0;
  const double k_roll = 1.0 / (1.0 + p.mass[0] * r * r / p.inertia[0]);
  double worst_rate = 0.0, worst_wz = 0.0;
  int foreign = 0;
  while (sim.state.time < 0.5) {
    sim.run(1);
    if (sim.state.time < 0.02) continue;  // slip phase and its stick transient
    for (int q = 0; q < sc.n(); ++q) {
      worst_rate = std::max(worst_rate, std::fabs(sc.orbit_rate(q) / (k_roll * kBoxOmega) - 1.0));
      worst_wz = std::max(worst_wz, std::fabs(p.w[q].z));
    }
    const Contacts& cs = sim.state.contacts;
    for (size_t k = 0; k < cs.size(); ++k)
      if (cs.is_active[k] && cs.j[k] != -1) ++foreign;  // anything but the floor
  }
  // Orbit rate k Omega within 1e-5: the tangential spring holding the centripetal force,
  // m (k Omega)^2 r_q / S_t ~ 3e-9 m, shifts the contact by ~1e-6 of r_q. Measured 3.9e-7.
  EXPECT_LT(worst_rate, 1e-5);
  // Spin about the axis: exactly 0 (the floor's omega is along its normal, which has no lever).
  EXPECT_EQ(worst_wz, 0.0);
  // The spheres touch the floor only.
  EXPECT_EQ(foreign, 0);
}

// (2b) Same scene: a rolling sphere's orbit is a fixed circle, so its distance from the axis stays
// constant once it rolls. Tolerance 1e-8 m (1e-5 R): the compliance of the contact moves the
// centre by ~3e-9 m once (constant, not growing); velocity Verlet keeps circles to O(dt^2).
// With the wall velocity taken at the end-of-step contact point (see the header) the orbit shrank
// at a constant 8.7e-7 m/s (dt = 15.1 us; 4.4e-7 m/s at half the step): a rolling sphere follows
// 2/7 of the spurious slip, (2/7)(dt/2) Omega (k Omega r_q) = 8.7e-7 m/s at r_q = 3.5 mm.
TEST(MovingWalls, TurntableOrbitRadiusStaysConstant) {
  BoxScene sc(kBoxL, kBoxOmega, {0, 0, -kG}, 0.5, floor_spheres());
  Sim& sim = sc.sim;
  while (sim.state.time < 0.02) sim.run(1);  // slip phase and its stick transient
  std::vector<double> r_ref(sc.n());
  for (int q = 0; q < sc.n(); ++q) r_ref[q] = sc.radius(q);
  double worst = 0.0;
  while (sim.state.time < 0.5) {
    sim.run(1);
    for (int q = 0; q < sc.n(); ++q) worst = std::max(worst, std::fabs(sc.radius(q) - r_ref[q]));
  }
  EXPECT_LT(worst, 1e-8) << "orbit radius drifted by " << worst << " m in 0.48 s";
}

// (2c) No gravity; eight spheres start at rest near the vertical edges (3.8 mm, 3.8 mm from the
// axis, z = +-2.5 mm), outside the circle of radius L the side walls keep clear of, so the
// turning walls sweep into them. They are knocked about, thrown into the corners by the
// co-rotation and come to rest relative to the box: a rigid co-rotation, in which each sphere
// circles at Omega and spins at Omega about z.
std::vector<Vec3> corner_spheres() {
  const double c = 3.8e-3;
  std::vector<Vec3> at;
  for (double z : {-2.5e-3, 2.5e-3})
    for (Vec3 q : {Vec3{c, c, z}, Vec3{-c, c, z}, Vec3{-c, -c, z}, Vec3{c, -c, z}}) at.push_back(q);
  return at;
}

TEST(MovingWalls, RotatingBoxCarriesParticlesAlong) {
  BoxScene sc(kBoxL, kBoxOmega, {0, 0, 0}, 0.5, corner_spheres());
  Sim& sim = sc.sim;
  while (sim.state.time < 0.5) sim.run(1);  // 1.6 turns; at rest in the box after ~0.15 s
  double mean = 0.0, worst = 0.0;
  for (int q = 0; q < sc.n(); ++q) {
    const double om = sc.orbit_rate(q) / kBoxOmega;
    mean += om / sc.n();
    worst = std::max(worst, std::fabs(om - 1.0));
  }
  // Mean and each orbit rate within 1e-6 of Omega: velocity Verlet's phase error on the circle is
  // O((Omega dt)^2) ~ 1e-7 (measured 1.5e-8 for every sphere, 3.8e-9 at half the step).
  EXPECT_NEAR(mean, 1.0, 1e-6);
  EXPECT_LT(worst, 1e-6);
  // each sphere sits in a corner: on the diagonal, at sqrt(2) (L - R) from the axis within the
  // overlap (~1e-7 m)
  for (int q = 0; q < sc.n(); ++q)
    EXPECT_NEAR(sc.radius(q), std::sqrt(2.0) * (kBoxL - kR), 1e-6) << "sphere " << q;
}

// (2d) Same end state: in a rigid co-rotation the sphere's material point at each contact moves
// with the wall's, so the contacts stick (nothing asks for a tangential force) and the spin w_z
// equals Omega. Tolerances: no contact sliding; |w_z / Omega - 1| <= 1e-6 (the O((Omega dt)^2)
// of (2c)).
// With the wall velocity taken at the end-of-step contact point both wall contacts of every
// sphere slid at F_t = mu F_n for good and w_z / Omega - 1 = -1.9e-6 (a relative velocity of
// Omega^2 r dt / (2 sqrt 2) = 1.21e-5 m/s at r = 5.66 mm); at the mid-step contact point the
// spring sees 3.7e-8 m/s, the sphere's real slip.
TEST(MovingWalls, RotatingBoxCornerContactsStick) {
  BoxScene sc(kBoxL, kBoxOmega, {0, 0, 0}, 0.5, corner_spheres());
  Sim& sim = sc.sim;
  while (sim.state.time < 0.5) sim.run(1);
  const Contacts& cs = sim.state.contacts;
  int touching = 0, sliding = 0;
  for (size_t k = 0; k < cs.size(); ++k) {
    if (cs.delta[k] <= 0.0) continue;
    ++touching;
    sliding += cs.history[k].is_sliding;
  }
  EXPECT_EQ(touching, 2 * sc.n());  // two side walls per sphere
  EXPECT_EQ(sliding, 0) << sliding << " of " << touching << " contacts slide";
  double worst_w = 0.0;
  for (int q = 0; q < sc.n(); ++q)
    worst_w = std::max(worst_w, std::fabs(sim.state.particles.w[q].z / kBoxOmega - 1.0));
  EXPECT_LT(worst_w, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// (3) Flip: hold, rotate by 180 deg (smootherstep), hold.

// (3a) Kinematics, from a case file with `angle: 180 deg`: the plane z = 0 (normal +z) turned by
// pi about x through the pivot p = (0, 1, -2) mm becomes the plane through
// p + R_x(pi) (0 - p) = (0, 2, -4) mm with normal -z; at mid-flip the angle is exactly pi/2
// (h(1/2) = 1/2), the normal is -y and the angular velocity is pi h'(1/2) / T = (15/8) pi / T.
// Exact to 1e-12 (Rodrigues with cos(pi) = -1 and sin(pi) = 1.2e-16, and 180 (pi/180) = pi to an
// ulp).
TEST(MovingWalls, FlipFromCaseFileEndsOnTheMirroredPlane) {
  const std::string text = R"(time: {end: 0.3, step: auto}
gravity: [0, 0, 0]
materials:
  alumina: {density: 3827, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 1.0}
particles:
  - {material: alumina, radius: 1 mm, position: [0, 0, 5 mm]}
walls:
  - type: plane
    material: alumina
    point: [0, 0, 0]
    normal: [0, 0, 1]
    motion:
      - {type: hold, start: 0, end: 10 ms}
      - {type: rotate, start: 10 ms, end: 210 ms, axis: [2, 0, 0], pivot: [0, 1 mm, -2 mm],
         angle: 180 deg, profile: smootherstep}
      - {type: hold, start: 210 ms, end: 300 ms}
)";
  const Case c = load_case_text(text, "flip.yaml", ".");
  ASSERT_EQ(c.model.walls.size(), 1u);
  const Wall& w = c.model.walls[0];
  ASSERT_TRUE(w.is_moving());
  const double T = 0.2;
  for (double t : {0.21, 0.25, 0.3, 1.0}) {
    const WallFrame f = wall_frame(w, t);
    EXPECT_NEAR(f.normal.x, 0.0, 1e-12);
    EXPECT_NEAR(f.normal.y, 0.0, 1e-12);
    EXPECT_NEAR(f.normal.z, -1.0, 1e-12);
    EXPECT_NEAR(f.point.x, 0.0, 1e-12);
    EXPECT_NEAR(f.point.y, 2e-3, 1e-12);
    EXPECT_NEAR(f.point.z, -4e-3, 1e-12);
    EXPECT_EQ(norm(f.twist.omega), 0.0);  // held after the flip
    EXPECT_EQ(norm(f.twist.velocity), 0.0);
  }
  const WallFrame mid = wall_frame(w, 0.11);
  EXPECT_NEAR(mid.normal.y, -1.0, 1e-12);
  EXPECT_NEAR(mid.normal.z, 0.0, 1e-12);
  EXPECT_NEAR(mid.twist.omega.x, 15.0 / 8.0 * kPi / T, 1e-12 * kPi / T);
  EXPECT_NEAR(mid.twist.omega.y, 0.0, 0.0);
  // the pivot is a fixed point of the motion: its velocity is zero
  EXPECT_NEAR(norm(motion::velocity_of(mid.twist, {0, 1e-3, -2e-3})), 0.0, 1e-15);
  // before the flip the wall is where the case put it
  const WallFrame before = wall_frame(w, 0.005);
  EXPECT_EQ(before.normal.z, 1.0);
  EXPECT_EQ(before.point.z, 0.0);
  // and the same schedule built in code gives the same poses (180 deg vs pi: an ulp)
  const motion::Schedule code = motion::make_schedule(
      {motion::Segment::rotate(0.01, 0.21, {1, 0, 0}, {0, 1e-3, -2e-3}, kPi)});
  for (double t = 0.0; t <= 0.3; t += 0.0125) {
    const motion::Pose a = motion::pose_at(w.motion, t), b = motion::pose_at(code, t);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.rotation.m[i][j], b.rotation.m[i][j], 1e-15);
    EXPECT_NEAR(norm(a.translation - b.translation), 0.0, 1e-17);
  }
}

// (3b) A sphere glued to the plate (adhesion f = 2 with g0, no lab gravity; mu = 0.5; Type C
// rolling mu_r = 0.5) rides a 180 deg flip about an in-plane axis through the contact point:
// it must move as a point of the plate, x(t) = P(t) x0, keep touching and end below the flipped
// plate at (0, 0, -(R - delta_eq)), spinning with the plate meanwhile.
// Quasi-static loads (T = 0.2 s >> contact period ~1 ms), per unit mass: centripetal Omega^2 r
// (normal, peak 0.87 m/s^2 against the 19.6 m/s^2 of adhesion), tangential dOmega/dt r, and the
// rolling torque (7/5) m R^2 dOmega/dt that turns the sphere with the plate (friction alone
// would turn it the other way). Their static deflections bound the deviation from P(t) x0.
TEST(MovingWalls, GluedSphereRidesAFlip) {
  single_thread();
  const double f_adh = 2.0, mu = 0.5, mu_r = 0.5;
  const double ta = 5.0e-3, T = 0.2, tb = ta + T, t_end = tb + 0.05;
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0.0, 0.0, 0.0};
  InteractionDef d = interaction(mat, mat, 0.5, mu);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = mu_r;
  d.adhesion = contact::AdhesionModel::constant;
  d.adhesion_params.f_adh = f_adh;
  d.adhesion_distance = 1e-8;
  d.adhesion_gravity_earth = true;
  sim.set_interactions({d});
  const motion::Schedule flip =
      motion::make_schedule({motion::Segment::rotate(ta, tb, {1, 0, 0}, {0, 0, 0}, kPi)});
  add_wall(sim, mat, {0, 0, 0}, {0, 0, 1}, flip);
  const double E_star = sim.model.pair(mat, mat).E_star;
  const double m = sphere_mass();
  const double F_adh = f_adh * m * kG0;
  const double delta_eq = hertz_overlap(E_star, kR, F_adh);
  const Vec3 x0{0.0, 0.0, kR - delta_eq};
  sim.add_particle(mat, kR, x0);
  sim.init();
  const Particles& p = sim.state.particles;

  // peak loads and the static deflections they cause
  const double arm = kR - delta_eq;                   // pivot to centre (m)
  const double om_peak = kPi * (15.0 / 8.0) / T;      // h'(1/2) = 15/8
  const double alpha_peak = kPi * (10.0 / std::sqrt(3.0)) / (T * T);  // max h'' = 10/sqrt(3)
  const double a_eq = std::sqrt(kR * delta_eq);
  const double S_n = 2.0 * E_star * a_eq;
  const double S_t = 8.0 * sim.model.pair(mat, mat).G_star * a_eq;
  const double k_r = 2.25 * S_n * mu_r * mu_r * kR * kR;
  const double bound = m * om_peak * om_peak * arm / S_n + m * alpha_peak * arm / S_t +
                       kR * (1.4 * m * kR * kR * alpha_peak) / k_r;
  // normal force at the peak rate: F_c = F_adh - m Omega^2 arm (centripetal towards the plate)
  const double dmin_exp = std::pow(1.0 - m * om_peak * om_peak * arm / F_adh, 2.0 / 3.0);

  double dev = 0.0, dw = 0.0, dmin = 2.0, dmax = 0.0;
  while (sim.state.time < t_end) {
    sim.run(1);
    const double t = sim.state.time;
    const int k = find_contact(sim.state, 0, -1);
    ASSERT_GE(k, 0) << "t = " << t;
    const double dl = sim.state.contacts.delta[k] / delta_eq;
    ASSERT_GT(dl, 0.0) << "lost contact at t = " << t;
    dmin = std::min(dmin, dl);
    dmax = std::max(dmax, dl);
    dev = std::max(dev, norm(p.x[0] - motion::apply(motion::pose_at(flip, t), x0)));
    dw = std::max(dw, norm(p.w[0] - motion::angular_velocity_at(flip, t)) / om_peak);
  }
  // Deviation from the rigid carriage: within 1.5 x the sum of the static deflections (6.7e-8 m;
  // the 1.5 covers the stiffness drop with delta, -2 %, and the transients of the smooth loads).
  // Measured 4.5e-8 m (4.5e-5 R).
  EXPECT_LT(dev, 1.5 * bound) << "bound " << bound;
  // Spin follows the plate's: |w - Omega| within 1e-3 of the peak rate (the rolling spring's
  // angle, M / k_r ~ 3e-5 rad, changes over ~T/4). Measured 7.6e-5.
  EXPECT_LT(dw, 1e-3);
  // Keeps touching: the overlap dips to delta_eq (1 - m Omega_peak^2 arm / F_adh)^(2/3) = 0.9703
  // delta_eq at the peak rate, within 1e-4 (quasi-static), and never exceeds delta_eq by more than
  // 1e-5: the load changes over T/4 = 50 ms, ~50 contact periods, so the dynamic overshoot is
  // <~ (1/50)^2 of the 4.4 % load change (2e-5 in force, 1.2e-5 in delta).
  // Measured 0.970313 and 1 + 1.8e-9.
  EXPECT_NEAR(dmin, dmin_exp, 1e-4);
  EXPECT_LT(dmax, 1.0 + 1e-5) << std::scientific << dmax - 1.0;
  // End: below the flipped plate, at R_x(pi) x0 = (0, 0, -(R - delta_eq)), within 1e-8 m (the loads
  // are gone, what is left is the hysteresis of the springs). Measured 7.5e-10 m.
  EXPECT_LT(norm(p.x[0] - Vec3{0.0, 0.0, -(kR - delta_eq)}), 1e-8);
  EXPECT_LT(norm(p.w[0]), 1e-9 * om_peak);  // measured 5e-19 rad/s
  const WallFrame wf = wall_frame(sim.model.walls[0], t_end);
  EXPECT_NEAR(wf.normal.z, -1.0, 1e-12);
}

// (3c) A sphere at rest on a plane spinning about its normal through the contact point: the wall's
// material velocity at the contact point is omega x (x_c - pivot) = 0 and its omega has no
// tangential part, so nothing changes: the sphere stays at rest, touching, with F_t = 0.
TEST(MovingWalls, SphereOnTheSpinAxisStaysPut) {
  single_thread();
  Sim sim;
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0.0, 0.0, -kG};
  InteractionDef d = interaction(mat, mat, 0.5, 0.5);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.1;
  sim.set_interactions({d});
  add_wall(sim, mat, {0, 0, 0}, {0, 0, 1},
           motion::make_schedule({motion::Segment::spin(1e-3, 1.0, {0, 0, 1}, {0, 0, 0}, 50.0)}));
  const double delta0 = hertz_overlap(alumina_E_star(), kR, sphere_mass() * kG);
  const Vec3 x0{0.0, 0.0, kR - delta0};
  sim.add_particle(mat, kR, x0);
  sim.init();
  double worst_Ft = 0.0, worst_delta = 0.0;
  while (sim.state.time < 20e-3) {  // 1 rad/ms: 3 turns
    sim.run(1);
    const int k = find_contact(sim.state, 0, -1);
    ASSERT_GE(k, 0);
    worst_Ft = std::max(worst_Ft, sim.state.contacts.F_t[k]);
    worst_delta = std::max(worst_delta, std::fabs(sim.state.contacts.delta[k] / delta0 - 1.0));
  }
  const Particles& p = sim.state.particles;
  // exactly: x, y, v_x, v_y and w stay 0 (every tangential input is a cross product of parallel
  // vectors); z and delta only see the rounding of the turning normal, cos + (1 - cos) = 1 +- ulp
  EXPECT_EQ(worst_Ft, 0.0);
  EXPECT_EQ(p.x[0].x, 0.0);
  EXPECT_EQ(p.x[0].y, 0.0);
  EXPECT_EQ(norm(p.w[0]), 0.0);
  EXPECT_LT(worst_delta, 1e-9);
  EXPECT_LT(std::fabs(p.v[0].z), 1e-12);
}

}  // namespace
}  // namespace sg::test
