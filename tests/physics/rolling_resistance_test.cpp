// Rolling resistance (Ai, Chen, Rotter & Ooi, Powder Technol. 206 (2011) 269) of a sphere on a
// plane, against the rigid-body solutions. The plane is z = 0 with gravity tilted by theta:
// g = g0 (sin th, 0, -cos th); the sphere moves along +x and rolls about +y. On a wall the
// rolling radius is R and the rolling inertia I_r = I + m R^2 = (7/5) m R^2.
// A rolling sphere (no slip, static friction high enough) under a constant resisting torque
// mu_r R F_c, F_c = m g0 cos th, accelerates at
//   a = (5/7) g0 (sin th - mu_r cos th)          (level plane: a = -(5/7) mu_r g0),
// stops from v0 after the distance v0^2 / (2 |a|), and is held on an incline while
// tan th <= mu_r (Type C: the spring torque balances m g0 sin th R below its cap mu_r R F_c).
// The sphere starts at the Hertz static overlap of its normal load, so the normal force is steady.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

constexpr double kG0 = 9.81;        // m/s^2
constexpr double kRadius = 1.0e-3;  // m
constexpr double kMuR = 0.13;       // rolling resistance coefficient
constexpr double kMuS = 0.5;        // static = dynamic friction, above every tan th used here

struct Sample {
  double t = 0.0;
  double x = 0.0;  // centre position along the slope (m)
  double v = 0.0;  // velocity along the slope (m/s)
  double w = 0.0;  // angular velocity about +y (rad/s)
};

// Hertz overlap that carries the normal load F between a sphere and a wall of the same material:
// F = (4/3) E* sqrt(R) delta^(3/2), 1/E* = 2 (1 - nu^2) / E.
double static_overlap(const Material& mat, double R, double F) {
  const double E_star = mat.youngs_modulus / (2.0 * (1.0 - mat.poisson_ratio * mat.poisson_ratio));
  return std::pow(3.0 * F / (4.0 * E_star * std::sqrt(R)), 2.0 / 3.0);
}

double sphere_mass(const Material& mat, double R) {
  return 4.0 / 3.0 * std::numbers::pi * R * R * R * mat.density;
}

// One alumina sphere on the plane z = 0, gravity tilted by theta (rad), at the static overlap,
// with velocity v0 along x and w0 = v0 / R about y (rolling without slip).
void build(Sim& sim, double theta, contact::RollingModel model, double v0 = 0.0) {
#ifdef _OPENMP
  // One particle: threads only add fork/join waits, which dominate on busy cores (results do not
  // depend on the thread count).
  omp_set_num_threads(1);
#endif
  const Material mat = alumina();
  const int m = sim.add_material(mat);
  sim.model.gravity = {kG0 * std::sin(theta), 0.0, -kG0 * std::cos(theta)};
  InteractionDef def = interaction(m, m, 0.5, kMuS, kMuS);
  def.rolling = model;
  def.rolling_coefficient = kMuR;
  sim.set_interactions({def});
  const double delta0 =
      static_overlap(mat, kRadius, sphere_mass(mat, kRadius) * kG0 * std::cos(theta));
  sim.add_particle(m, kRadius, {0.0, 0.0, kRadius - delta0}, {v0, 0.0, 0.0},
                   {0.0, v0 / kRadius, 0.0});
  sim.add_plane(m, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  sim.init();
}

std::vector<Sample> run_until(Sim& sim, double t_end) {
  std::vector<Sample> out;
  const Particles& p = sim.state.particles;
  while (sim.state.time < t_end) {
    sim.run(1);
    out.push_back({sim.state.time, p.x[0].x, p.v[0].x, p.w[0].y});
  }
  return out;
}

// Least-squares slope of field(t) over samples with t0 <= t <= t1.
double slope(const std::vector<Sample>& s, double t0, double t1, double Sample::*field) {
  double n = 0.0, st = 0.0, sy = 0.0, stt = 0.0, sty = 0.0;
  for (const Sample& q : s) {
    if (q.t < t0 || q.t > t1) continue;
    const double y = q.*field;
    n += 1.0;
    st += q.t;
    sy += y;
    stt += q.t * q.t;
    sty += q.t * y;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

double rel_err(double measured, double expected) {
  return std::abs(measured - expected) / std::abs(expected);
}

// Largest |field| over samples with t >= t0.
double max_abs_after(const std::vector<Sample>& s, double t0, double Sample::*field) {
  double m = 0.0;
  for (const Sample& q : s)
    if (q.t >= t0) m = std::max(m, std::abs(q.*field));
  return m;
}

// Type C quantities for the sphere on the wall: k_r = 2.25 S_n mu_r^2 R^2 with S_n = 2 E* a at
// the static overlap; theta_cap = mu_r R F_c / k_r is the rotation that loads the spring to its
// cap.
struct TypeC {
  double k_r = 0.0, M_cap = 0.0, theta_cap = 0.0, I_r = 0.0;
};
TypeC type_c_constants(double theta) {
  const Material mat = alumina();
  const double m = sphere_mass(mat, kRadius);
  const double F_c = m * kG0 * std::cos(theta);
  const double E_star = mat.youngs_modulus / (2.0 * (1.0 - mat.poisson_ratio * mat.poisson_ratio));
  const double S_n = 2.0 * E_star * std::sqrt(kRadius * static_overlap(mat, kRadius, F_c));
  TypeC c;
  c.k_r = 2.25 * S_n * kMuR * kMuR * kRadius * kRadius;
  c.M_cap = kMuR * kRadius * F_c;
  c.theta_cap = c.M_cap / c.k_r;
  c.I_r = 1.4 * m * kRadius * kRadius;
  return c;
}

// Type A on a level plane: v0 = 0.1 m/s, w0 = v0 / R. Deceleration (5/7) mu_r g0, stopping
// distance v0^2 / (2 a) = 5.49 mm at t = v0 / a = 0.110 s.
TEST(RollingResistance, TypeADecelerationAndStoppingDistance) {
  const double v0 = 0.1;
  Sim sim;
  build(sim, 0.0, contact::RollingModel::type_a, v0);
  const double a_exp = 5.0 / 7.0 * kMuR * kG0;
  const double t_stop = v0 / a_exp, d_exp = v0 * v0 / (2.0 * a_exp);
  const std::vector<Sample> s = run_until(sim, t_stop + 0.01);

  const double a = -slope(s, 0.005, 0.9 * t_stop, &Sample::v);
  const double d = s.back().x;
  // tolerances: 1 % on the deceleration and on the stopping distance
  EXPECT_LT(rel_err(a, a_exp), 0.01) << "a = " << a << ", expected " << a_exp;
  EXPECT_LT(rel_err(d, d_exp), 0.01) << "stopped after " << d << " m, expected " << d_exp;
  std::printf("[type A] a = %.6f (exp %.6f, err %.2e), d = %.6e (exp %.6e, err %.2e)\n", a, a_exp,
              rel_err(a, a_exp), d, d_exp, rel_err(d, d_exp));
}

// Type A stop limit |M_r| <= I_s |w_r| / (2 dt) (contact/rolling.hpp): it acts only over the last
// few steps of the roll, so the stopping distance must not depend on dt. The same roll as above
// at 0.2, 0.14 and 0.1 T_R: each distance within 1 % of v0^2 / (2 a), and the three within
// 2e-3 of each other (measured 7e-7: velocity Verlet's O(dt^2) on a constant deceleration, the
// tangential spring's start-up transient and the last steps' partial stop).
TEST(RollingResistance, TypeAStoppingDistanceDoesNotDependOnDt) {
  const double v0 = 0.1;
  const double a_exp = 5.0 / 7.0 * kMuR * kG0;
  const double t_stop = v0 / a_exp, d_exp = v0 * v0 / (2.0 * a_exp);
  double d[3];
  const double fractions[3] = {0.2, 0.14, 0.1};
  for (int k = 0; k < 3; ++k) {
    Sim sim;
    sim.rayleigh_fraction = fractions[k];
    build(sim, 0.0, contact::RollingModel::type_a, v0);
    const std::vector<Sample> s = run_until(sim, t_stop + 0.01);
    d[k] = s.back().x;
    EXPECT_LT(rel_err(d[k], d_exp), 0.01) << "dt = " << fractions[k] << " T_R";
  }
  const double spread = (std::max({d[0], d[1], d[2]}) - std::min({d[0], d[1], d[2]})) / d_exp;
  std::printf(
      "[type A] stop distance %.9g / %.9g / %.9g m at 0.2 / 0.14 / 0.1 T_R (exp %.9g), "
      "spread %.2e\n",
      d[0], d[1], d[2], d_exp, spread);
  EXPECT_LT(spread, 2e-3);
}

// Type A, same roll: once stopped the sphere stays at rest (rigid body: v = w = 0; the torque
// limit |M_r| <= I_s |w_r| / (2 dt) exists to stop the rolling instead of reversing it). The
// tangential dashpot damps any left-over motion within ~0.1 ms, so 40 ms after the analytic stop
// the speed must be below 1e-6 v0 (0.1 um/s) for the rest of a 20 ms window.
// This guards the inertia of the stop limit: with I_r = (7/5) m R^2 in place of the spin inertia
// I = (2/5) m R^2 that the torque turns, the limit over-stops; torque and tangential force then
// flip sign every step and the sphere drifts at a constant ~4e-6 m/s (dt = 0.2 T_R).
TEST(RollingResistance, TypeAStaysAtRestAfterStop) {
  const double v0 = 0.1;
  Sim sim;
  build(sim, 0.0, contact::RollingModel::type_a, v0);
  const double a_exp = 5.0 / 7.0 * kMuR * kG0;
  const double t_stop = v0 / a_exp;
  const std::vector<Sample> s = run_until(sim, t_stop + 0.06);

  const double v_res = max_abs_after(s, t_stop + 0.04, &Sample::v);
  const double w_res = max_abs_after(s, t_stop + 0.04, &Sample::w) * kRadius;
  double x_40 = 0.0;
  for (const Sample& q : s)
    if (q.t <= t_stop + 0.04) x_40 = q.x;
  const double drift = s.back().x - x_40;
  // tolerance: 1e-6 v0 on |v| and |w| R
  EXPECT_LT(v_res, 1e-6 * v0) << "residual |v| = " << v_res << " m/s; drift " << drift
                              << " m in the last 20 ms";
  EXPECT_LT(w_res, 1e-6 * v0) << "residual |w| R = " << w_res << " m/s";
  std::printf("[type A rest] residual |v| %.3e, |w|R %.3e m/s, drift %.3e m in 20 ms\n", v_res,
              w_res, drift);
}

// Type C on a level plane, a small roll v0 = 0.5 R theta_cap sqrt(k_r / I_r): its kinetic
// energy (1/2) I_r w0^2 is a quarter of the spring energy at the cap, so the contact stays
// elastic. Energy bounds the excursion: the rolling spring's angle by w0 sqrt(I_r / k_r), the
// tangential spring by v0 sqrt(m_eff / S_t) with m_eff = I_r / R^2 (all the kinetic energy).
// Both springs relax at rest, so the sphere returns to its start; after 10 decay times
// 1/(eta_r sqrt(k_r/I_r)) its speed is below 1e-4 v0 and its position within 1e-3 of the bound.
TEST(RollingResistance, TypeCSmallRollSettlesAtRest) {
  const TypeC c = type_c_constants(0.0);
  const double omega_r = std::sqrt(c.k_r / c.I_r);
  const double v0 = 0.5 * kRadius * c.theta_cap * omega_r;
  const Material mat = alumina();
  const double m = sphere_mass(mat, kRadius);
  const double G_star =
      mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio)) / (2.0 * (2.0 - mat.poisson_ratio));
  const double S_t = 8.0 * G_star * std::sqrt(kRadius * static_overlap(mat, kRadius, m * kG0));
  Sim sim;
  build(sim, 0.0, contact::RollingModel::type_c, v0);
  const double t_decay = 1.0 / (0.3 * omega_r);
  const std::vector<Sample> s = run_until(sim, 12.0 * t_decay);

  const double bound =
      kRadius * (v0 / kRadius) / omega_r + v0 * std::sqrt(c.I_r / (kRadius * kRadius) / S_t);
  const double x_max = max_abs_after(s, 0.0, &Sample::x);
  EXPECT_LT(x_max, bound) << "excursion " << x_max << " m, energy bound " << bound;
  const double v_res = max_abs_after(s, 10.0 * t_decay, &Sample::v);
  const double w_res = max_abs_after(s, 10.0 * t_decay, &Sample::w) * kRadius;
  const double x_end = std::abs(s.back().x);
  // tolerances: 1e-4 v0 on the residual speeds, 1e-3 of the bound on the rest position
  EXPECT_LT(v_res, 1e-4 * v0) << "residual |v| = " << v_res;
  EXPECT_LT(w_res, 1e-4 * v0) << "residual |w| R = " << w_res;
  EXPECT_LT(x_end, 1e-3 * bound) << "rests at " << s.back().x << " m from its start";
  std::printf(
      "[type C small] v0 %.3e, excursion %.3e m (bound %.3e), rest at %.2e m, "
      "residual |v| %.2e |w|R %.2e m/s\n",
      v0, x_max, bound, s.back().x, v_res, w_res);
}

// Type C on a level plane, v0 = 0.05 m/s: the spring reaches its cap after theta_cap, then the
// sphere decelerates at (5/7) mu_r g0 as under Type A. While the spring loads (below its cap) the
// dashpot acts too (Ai et al. eqs. 16-18): it removes the angular impulse C_r theta_cap whatever
// the speed, and the spring adds (1/2) M_cap theta_cap / w0, so the plastic phase starts from
//   v1 = v0 - R (C_r theta_cap + M_cap theta_cap / (2 w0)) / I_r.
// The spring relaxes at rest (the sphere rolls back theta_cap), so the rest position is the
// plastic rotation only: d = v1^2 / (2 a). After 10 decay times the speed is below 1e-4 v0.
TEST(RollingResistance, TypeCRollStopsAndSettles) {
  const double v0 = 0.05, w0 = v0 / kRadius;
  const TypeC c = type_c_constants(0.0);
  Sim sim;
  build(sim, 0.0, contact::RollingModel::type_c, v0);
  const double a_exp = 5.0 / 7.0 * kMuR * kG0;
  const double C_r = 0.3 * 2.0 * std::sqrt(c.I_r * c.k_r);
  const double dv_exp = kRadius * (C_r * c.theta_cap + 0.5 * c.M_cap * c.theta_cap / w0) / c.I_r;
  const double v1 = v0 - dv_exp;
  const double t_stop = v1 / a_exp, d_exp = v1 * v1 / (2.0 * a_exp);
  const double t_decay = 1.0 / (0.3 * std::sqrt(c.k_r / c.I_r));
  const std::vector<Sample> s = run_until(sim, t_stop + 12.0 * t_decay);

  const double a = -slope(s, 0.005, 0.9 * t_stop, &Sample::v);
  // velocity loss while loading: the plastic-phase line v(t) = v1 - a t extrapolated to t = 0
  double v_fit = 0.0, n = 0.0;
  for (const Sample& q : s) {
    if (q.t < 0.005 || q.t > 0.9 * t_stop) continue;
    v_fit += q.v + a * q.t;
    n += 1.0;
  }
  const double dv = v0 - v_fit / n;
  const double d = s.back().x;
  // tolerances: 1 % on the deceleration, 5 % on the loading loss (it happens in ~1.5 steps),
  // 1 % on the rest position
  EXPECT_LT(rel_err(a, a_exp), 0.01) << "a = " << a << ", expected " << a_exp;
  EXPECT_LT(rel_err(dv, dv_exp), 0.05) << "loading loss " << dv << " m/s, expected " << dv_exp;
  EXPECT_LT(rel_err(d, d_exp), 0.01) << "rests after " << d << " m, expected " << d_exp;
  const double t_rest = t_stop + 10.0 * t_decay;
  const double v_res = max_abs_after(s, t_rest, &Sample::v);
  const double w_res = max_abs_after(s, t_rest, &Sample::w) * kRadius;
  EXPECT_LT(v_res, 1e-4 * v0) << "residual |v| = " << v_res;
  EXPECT_LT(w_res, 1e-4 * v0) << "residual |w| R = " << w_res;
  std::printf(
      "[type C level] a = %.6f (exp %.6f, err %.2e), loss %.4e (exp %.4e, err %.2e), "
      "d = %.6e (exp %.6e, err %.2e; v0^2/2a = %.6e), residual |v| %.2e |w|R %.2e\n",
      a, a_exp, rel_err(a, a_exp), dv, dv_exp, rel_err(dv, dv_exp), d, d_exp, rel_err(d, d_exp),
      v0 * v0 / (2.0 * a_exp), v_res, w_res);
}

// Type C on an incline with tan th = 0.8 mu_r, from rest: held. Released from a relaxed spring the
// sphere swings at most theta_cap / (2 (1 - tan th / mu_r)) = 2.5 theta_cap (energy balance
// with the spring loading to its cap and then slipping at constant torque; the dashpot only
// lowers it), plus the tangential spring's elastic shift of at most 2 m g0 sin th / S_t. It then
// stays: no creep, spring torque = m g0 sin th R (the friction torque it balances), below the cap.
TEST(RollingResistance, TypeCHoldsOnInclineBelowMuR) {
  const double theta = std::atan(0.8 * kMuR);
  const TypeC c = type_c_constants(theta);
  const Material mat = alumina();
  const double m = sphere_mass(mat, kRadius);
  const double G_star =
      mat.youngs_modulus / (2.0 * (1.0 + mat.poisson_ratio)) / (2.0 * (2.0 - mat.poisson_ratio));
  const double S_t =
      8.0 * G_star * std::sqrt(kRadius * static_overlap(mat, kRadius, m * kG0 * std::cos(theta)));
  Sim sim;
  build(sim, theta, contact::RollingModel::type_c);
  const std::vector<Sample> s = run_until(sim, 0.1);

  const double bound = 2.5 * kRadius * c.theta_cap + 2.0 * m * kG0 * std::sin(theta) / S_t;
  double x_max = 0.0;
  for (const Sample& q : s) x_max = std::max(x_max, std::abs(q.x));
  EXPECT_LT(x_max, bound) << "moved " << x_max << " m down the slope, bound " << bound;
  // no creep over the last 50 ms: below 1e-3 of R theta_cap
  double x_mid = 0.0;
  for (const Sample& q : s)
    if (q.t <= 0.05) x_mid = q.x;
  const double creep = std::abs(s.back().x - x_mid);
  EXPECT_LT(creep, 1e-3 * kRadius * c.theta_cap) << "crept " << creep << " m in 50 ms";
  // the held spring torque balances the friction torque m g0 sin th R to 1 %
  const Contacts& cs = sim.state.contacts;
  double M_k = -1.0;
  for (size_t k = 0; k < cs.size(); ++k)
    if (cs.j[k] < 0 && cs.delta[k] > 0.0) M_k = norm(cs.history[k].m_roll);
  const double M_exp = m * kG0 * std::sin(theta) * kRadius;
  EXPECT_LT(rel_err(M_k, M_exp), 0.01) << "spring torque " << M_k << ", expected " << M_exp;
  EXPECT_LT(M_k, c.M_cap);
  std::printf("[type C hold] max shift %.3e m (bound %.3e), creep %.2e m, M_k err %.2e\n", x_max,
              bound, creep, rel_err(M_k, M_exp));
}

// Type C on an incline with tan th = 1.2 mu_r: the spring sits at its cap and the sphere rolls
// away at a = (5/7) g0 (sin th - mu_r cos th).
TEST(RollingResistance, TypeCRollsAwayAboveMuR) {
  const double theta = std::atan(1.2 * kMuR);
  Sim sim;
  build(sim, theta, contact::RollingModel::type_c);
  const std::vector<Sample> s = run_until(sim, 0.2);

  const double a_exp = 5.0 / 7.0 * kG0 * (std::sin(theta) - kMuR * std::cos(theta));
  const double a = slope(s, 0.02, 0.2, &Sample::v);
  const double alpha = slope(s, 0.02, 0.2, &Sample::w);
  // tolerances: 1 % on the acceleration and on alpha R
  EXPECT_LT(rel_err(a, a_exp), 0.01) << "a = " << a << ", expected " << a_exp;
  EXPECT_LT(rel_err(alpha * kRadius, a_exp), 0.01) << "alpha R = " << alpha * kRadius;
  std::printf("[type C roll] a = %.6f (exp %.6f, err %.2e), alpha R err %.2e\n", a, a_exp,
              rel_err(a, a_exp), rel_err(alpha * kRadius, a_exp));
}

}  // namespace
}  // namespace sg::test
