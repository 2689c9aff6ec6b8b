// Coulomb friction of a sphere on an incline, against the rigid-body solutions.
// The incline is the plane z = 0 with gravity tilted by theta: g = g0 (sin th, 0, -cos th), so the
// sphere moves along +x and rolls about +y (rolling without slip: v_x = w_y R).
//   sliding (mu_d < (2/7) tan th):  a = g0 (sin th - mu_d cos th),
//                                   dw/dt = (5/2) mu_d g0 cos th / R
//   rolling (mu_s >= (2/7) tan th): a = (5/7) g0 sin th, w = v / R
//   sliding to rolling on a level plane (v0, w = 0): a = -mu_d g0 until t* = 2 v0 / (7 mu_d g0),
//   then v = (5/7) v0 (angular momentum about the contact point is conserved).
// The sphere starts at the Hertz static overlap of the normal load m g0 cos th, so the normal
// force is steady from the first step. Accelerations are least-squares slopes of v(t) and w(t)
// over a window that starts after the tangential-spring transient (a few contact periods).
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

struct Sample {
  double t = 0.0;
  double x = 0.0;  // centre position along the slope (m)
  double v = 0.0;  // velocity along the slope (m/s)
  double w = 0.0;  // angular velocity about +y (rad/s)
  int sliding = 0;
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

// One alumina sphere on the plane z = 0 under gravity tilted by theta (rad), placed at the static
// overlap with velocity v0 along x and angular velocity w0 about y.
void build_incline(Sim& sim, double theta, double e, double mu_s, double mu_d, double v0 = 0.0,
                   double w0 = 0.0) {
#ifdef _OPENMP
  // One particle: threads only add fork/join waits, which dominate on busy cores (results do not
  // depend on the thread count).
  omp_set_num_threads(1);
#endif
  const Material mat = alumina();
  const int m = sim.add_material(mat);
  sim.model.gravity = {kG0 * std::sin(theta), 0.0, -kG0 * std::cos(theta)};
  sim.set_interactions({interaction(m, m, e, mu_s, mu_d)});
  const double delta0 =
      static_overlap(mat, kRadius, sphere_mass(mat, kRadius) * kG0 * std::cos(theta));
  sim.add_particle(m, kRadius, {0.0, 0.0, kRadius - delta0}, {v0, 0.0, 0.0}, {0.0, w0, 0.0});
  sim.add_plane(m, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  sim.init();
}

int contact_sliding(const Sim& sim) {
  const Contacts& c = sim.state.contacts;
  for (size_t k = 0; k < c.size(); ++k)
    if (c.j[k] < 0 && c.delta[k] > 0.0) return c.history[k].is_sliding;
  return -1;  // no contact
}

std::vector<Sample> run_until(Sim& sim, double t_end) {
  std::vector<Sample> out;
  const Particles& p = sim.state.particles;
  while (sim.state.time < t_end) {
    sim.run(1);
    out.push_back({sim.state.time, p.x[0].x, p.v[0].x, p.w[0].y, contact_sliding(sim)});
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

// (1) mu_s = mu_d = 0.1 < (2/7) tan 30 deg = 0.165: the sphere slides from the start.
TEST(CoulombIncline, SlidingAccelerationAndSpinUp) {
  const double theta = std::numbers::pi / 6.0, mu = 0.1;
  ASSERT_LT(mu, 2.0 / 7.0 * std::tan(theta));
  Sim sim;
  build_incline(sim, theta, 0.5, mu, mu);
  const std::vector<Sample> s = run_until(sim, 0.1);

  const double a_exp = kG0 * (std::sin(theta) - mu * std::cos(theta));
  const double alpha_exp = 2.5 * mu * kG0 * std::cos(theta) / kRadius;
  const double a = slope(s, 0.01, 0.1, &Sample::v);
  const double alpha = slope(s, 0.01, 0.1, &Sample::w);
  // tolerance: 1 % on both (lever arm R - delta/2 and the normal-force noise are ~1e-4)
  EXPECT_LT(rel_err(a, a_exp), 0.01) << "a = " << a << ", expected " << a_exp;
  EXPECT_LT(rel_err(alpha, alpha_exp), 0.01) << "alpha = " << alpha << ", expected " << alpha_exp;
  // slip velocity v - w R grows at g0 (sin th - (7/2) mu cos th); the contact stays sliding
  for (const Sample& q : s) {
    if (q.t < 0.01) continue;
    ASSERT_EQ(q.sliding, 1) << "contact stuck at t = " << q.t;
  }
  const Sample& last = s.back();
  const double slip_exp = kG0 * (std::sin(theta) - 3.5 * mu * std::cos(theta)) * last.t;
  EXPECT_LT(rel_err(last.v - last.w * kRadius, slip_exp), 0.01)
      << "slip " << last.v - last.w * kRadius << ", expected " << slip_exp;
  std::printf("[sliding] a = %.6f (exp %.6f, err %.2e), alpha = %.4f (exp %.4f, err %.2e)\n", a,
              a_exp, rel_err(a, a_exp), alpha, alpha_exp, rel_err(alpha, alpha_exp));
}

// (2) mu_s = mu_d = 0.5 >= (2/7) tan 30 deg: rolling without slip.
TEST(CoulombIncline, RollingWithoutSlip) {
  const double theta = std::numbers::pi / 6.0, mu = 0.5;
  ASSERT_GE(mu, 2.0 / 7.0 * std::tan(theta));
  Sim sim;
  build_incline(sim, theta, 0.5, mu, mu);
  const std::vector<Sample> s = run_until(sim, 0.1);

  const double a_exp = 5.0 / 7.0 * kG0 * std::sin(theta);
  const double a = slope(s, 0.01, 0.1, &Sample::v);
  const double alpha = slope(s, 0.01, 0.1, &Sample::w);
  // tolerance: 1 % on the acceleration, 1 % on the angular acceleration against a / R
  EXPECT_LT(rel_err(a, a_exp), 0.01) << "a = " << a << ", expected " << a_exp;
  EXPECT_LT(rel_err(alpha * kRadius, a_exp), 0.01) << "alpha R = " << alpha * kRadius;
  // w = v / R within 1 % over the window; the contact never slides
  double worst = 0.0;
  for (const Sample& q : s) {
    if (q.t < 0.01) continue;
    ASSERT_EQ(q.sliding, 0) << "contact slid at t = " << q.t;
    worst = std::max(worst, rel_err(q.w * kRadius, q.v));
  }
  EXPECT_LT(worst, 0.01) << "worst |w R - v| / v = " << worst;
  std::printf("[rolling] a = %.6f (exp %.6f, err %.2e), alpha R err %.2e, worst wR/v err %.2e\n", a,
              a_exp, rel_err(a, a_exp), rel_err(alpha * kRadius, a_exp), worst);
}

// (3) mu_d = 0.1 < (2/7) tan th < mu_s = 0.5. From rest the static limit mu_s holds: it rolls.
// Once sliding (started with backspin) the dynamic limit mu_d acts: a = g0 (sin - mu_d cos),
// not g0 (sin - mu_s cos), and the sphere keeps sliding because mu_d is below the rolling need.
TEST(CoulombIncline, StaticHoldsRollingDynamicActsWhenSliding) {
  const double theta = std::numbers::pi / 6.0, mu_s = 0.5, mu_d = 0.1;
  ASSERT_LT(mu_d, 2.0 / 7.0 * std::tan(theta));
  ASSERT_GE(mu_s, 2.0 / 7.0 * std::tan(theta));
  {
    Sim sim;
    build_incline(sim, theta, 0.5, mu_s, mu_d);
    const std::vector<Sample> s = run_until(sim, 0.1);
    const double a_exp = 5.0 / 7.0 * kG0 * std::sin(theta);
    const double a = slope(s, 0.01, 0.1, &Sample::v);
    // tolerance 1 %
    EXPECT_LT(rel_err(a, a_exp), 0.01) << "from rest: a = " << a << ", rolling " << a_exp;
    for (const Sample& q : s) {
      if (q.t < 0.01) continue;
      ASSERT_EQ(q.sliding, 0) << "contact slid at t = " << q.t;
    }
    std::printf("[mu_s>mu_d, rest] a = %.6f (exp %.6f, err %.2e)\n", a, a_exp, rel_err(a, a_exp));
  }
  {
    Sim sim;
    const double w0 = -0.05 / kRadius;  // backspin: contact point slips at +0.05 m/s
    build_incline(sim, theta, 0.5, mu_s, mu_d, 0.0, w0);
    const std::vector<Sample> s = run_until(sim, 0.1);
    const double a_exp = kG0 * (std::sin(theta) - mu_d * std::cos(theta));
    const double alpha_exp = 2.5 * mu_d * kG0 * std::cos(theta) / kRadius;
    const double a = slope(s, 0.01, 0.1, &Sample::v);
    const double alpha = slope(s, 0.01, 0.1, &Sample::w);
    // tolerance 1 %; with mu_s the answer would be 0.657 m/s^2 instead of 4.05
    EXPECT_LT(rel_err(a, a_exp), 0.01) << "sliding: a = " << a << ", expected " << a_exp;
    EXPECT_LT(rel_err(alpha, alpha_exp), 0.01) << "alpha = " << alpha << ", exp " << alpha_exp;
    for (const Sample& q : s) {
      if (q.t < 0.01) continue;
      ASSERT_EQ(q.sliding, 1) << "contact stuck at t = " << q.t;
    }
    std::printf("[mu_s>mu_d, backspin] a = %.6f (exp %.6f, err %.2e), alpha err %.2e\n", a, a_exp,
                rel_err(a, a_exp), rel_err(alpha, alpha_exp));
  }
}

// (3b) Level plane, v0 = 0.1 m/s, no spin, mu_d = 0.2 < mu_s = 0.5: slides at -mu_d g0 until
// t* = 2 v0 / (7 mu_d g0), then rolls at (5/7) v0.
TEST(CoulombIncline, SlidingToRollingOnLevelPlane) {
  const double mu_s = 0.5, mu_d = 0.2, v0 = 0.1;
  Sim sim;
  build_incline(sim, 0.0, 0.5, mu_s, mu_d, v0, 0.0);
  const std::vector<Sample> s = run_until(sim, 0.05);

  const double t_star = 2.0 * v0 / (7.0 * mu_d * kG0);
  const double a_exp = -mu_d * kG0;
  const double a = slope(s, 0.1 * t_star, 0.9 * t_star, &Sample::v);
  double t_stick = -1.0;
  for (const Sample& q : s)
    if (q.t > 0.1 * t_star && q.sliding == 0) {
      t_stick = q.t;
      break;
    }
  const Sample& last = s.back();
  // tolerances: 1 % on the sliding deceleration, 2 % on t*, 0.5 % on the final v and on w R = v
  EXPECT_LT(rel_err(a, a_exp), 0.01) << "a = " << a << ", expected " << a_exp;
  EXPECT_LT(rel_err(t_stick, t_star), 0.02) << "stuck at " << t_stick << ", expected " << t_star;
  EXPECT_LT(rel_err(last.v, 5.0 / 7.0 * v0), 0.005) << "final v = " << last.v;
  EXPECT_LT(rel_err(last.w * kRadius, last.v), 0.005) << "final w R = " << last.w * kRadius;
  std::printf(
      "[level] a = %.6f (exp %.6f, err %.2e), t* = %.6f (exp %.6f, err %.2e), "
      "v_end err %.2e, wR/v err %.2e\n",
      a, a_exp, rel_err(a, a_exp), t_stick, t_star, rel_err(t_stick, t_star),
      rel_err(last.v, 5.0 / 7.0 * v0), rel_err(last.w * kRadius, last.v));
}

}  // namespace
}  // namespace sg::test
