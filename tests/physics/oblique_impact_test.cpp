// Oblique impact of a sphere on a wall (Maw, Barber & Fawcett, Wear 38 (1976) 101; Di Renzo &
// Di Maio, Chem. Eng. Sci. 59 (2004) 525, Figs. 6-9; Thornton, Cummins & Cleary, Powder Technol.
// 210 (2011) 189). Alumina sphere, R = 1 mm, no spin, speed 0.02 m/s at incidence theta from the
// normal, mu = 0.3, e = 0.5, no gravity, dt = 0.05 T_R (~70 steps per contact; the peak overlap,
// 3 um = 3e-3 R, keeps the torque arm R - delta/2 within 1.5e-3 of R).
// Normalised (rigid-body impulse form): Psi1 = tan(theta) / (mu (1 + e_n)) and
// Psi2 = (v_t' - R w') / (mu (1 + e_n) V_n), the contact point's tangential velocity after the
// impact (e_n the measured normal restitution, so the normal model's error does not enter).
//  - Gross sliding (Psi1 >= 7/2: the contact slides throughout, F_t = mu F_c at every step): the
//    curves of MBF and Di Renzo are the exact line Psi2 = Psi1 - 7/2, with
//    v_t' = V_t - mu (1 + e_n) V_n and w' R = (5/2) mu (1 + e_n) V_n. Tolerance 5e-3 relative on
//    the tangential impulse and the spin (the tangential spring sticks for the first steps of the
//    contact, a microslip phase; the torque arm is R - delta/2, 1e-3 shorter than R).
//  - Every angle: the tangential impulse is within the Coulomb bound mu (1 + e_n) m V_n, and the
//    spin is (5/2) (R - delta/2) / R^2 times the tangential velocity change (the angular impulse
//    about the centre): 5e-3.
//  - Below gross sliding the tangential compliance reverses the contact point's tangential
//    velocity over part of the range (Psi2 < 0), the feature of the MBF curves that the
//    rigid-body model (Psi2 = 0 once it sticks) misses: asserted as min Psi2 < -0.2 over the
//    sweep (measured -0.70 at Psi1 = 2.0 for e = 1, -0.40 at Psi1 = 2.6 for e = 0.5). The MBF
//    elastic curve itself is numerical and not tabulated here, so the sticking range is not
//    compared point by point; the measured values are printed. (At Psi1 < 0.7 the elastic
//    sphere's tangential spring completes about a full oscillation during the contact and
//    Psi2 ~ +Psi1; with e = 0.5 the tangential dashpot damps that, Psi2 = +0.006 to +0.037.)
// (MBF and Thornton normalise the angle with an extra factor 2 (1 - nu) / (2 - nu) = 0.82 for
// nu = 0.3; the rigid-body form above keeps the sliding line at slope 1.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg::test {
namespace {

struct Rebound {
  double e_n = 0.0, dv_t = 0.0, w = 0.0, v_t = 0.0, delta_max = 0.0;
  double V_n = 0.0, V_t = 0.0;
};

Rebound impact(double theta_deg, double mu, double e) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Sim sim;
  const int a = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  sim.set_interactions({interaction(a, a, e, mu)});
  sim.add_plane(a, {0, 0, 0}, {0, 0, 1});
  const double V = 0.02, th = theta_deg * M_PI / 180.0;
  Rebound r;
  r.V_n = V * std::cos(th);
  r.V_t = V * std::sin(th);
  sim.add_particle(a, 1e-3, {0, 0, 1e-3 + 2e-6}, {r.V_t, 0, -r.V_n});
  sim.rayleigh_fraction = 0.05;
  sim.init();
  const Particles& p = sim.state.particles;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    sim.run(1);
    const double delta = 1e-3 - p.x[0].z;
    r.delta_max = std::max(r.delta_max, delta);
    if (delta > 0.0) touched = true;
    if (touched && delta < -1e-6) break;  // clear of the wall
  }
  r.e_n = p.v[0].z / r.V_n;
  r.v_t = p.v[0].x;
  r.dv_t = r.V_t - p.v[0].x;
  r.w = p.w[0].y;
  return r;
}

void sweep(double e) {
  const double mu = 0.3, R = 1e-3;
  double worst_slide = 0.0, worst_spin = 0.0, min_psi2 = 1e300;
  int n_slide = 0;
  for (double theta : {2.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 85.0}) {
    const Rebound r = impact(theta, mu, e);
    const double J = mu * (1.0 + r.e_n) * r.V_n;  // Coulomb bound of the tangential velocity change
    const double psi1 = std::tan(theta * M_PI / 180.0) / (mu * (1.0 + r.e_n));
    const double psi2 = (r.v_t - R * r.w) / J;
    const double spin_ratio = r.w * R / (2.5 * (R - 0.5 * r.delta_max) / R * r.dv_t);
    const bool sliding = psi1 >= 3.5 * 1.05;
    double slide_err = 0.0;
    if (sliding) {
      slide_err = std::max(std::fabs(r.dv_t / J - 1.0), std::fabs(r.w * R / (2.5 * J) - 1.0));
      worst_slide = std::max(worst_slide, slide_err);
      ++n_slide;
      EXPECT_NEAR(r.dv_t / J, 1.0, 5e-3) << theta;
      EXPECT_NEAR(r.w * R / (2.5 * J), 1.0, 5e-3) << theta;
      EXPECT_NEAR(psi2, psi1 - 3.5, 5e-3 * psi1) << theta;
    }
    worst_spin = std::max(worst_spin, std::fabs(spin_ratio - 1.0));
    std::printf(
        "[ measured ] e = %.1f, theta %4.1f deg: e_n %.4f, Psi1 %.4f, Psi2 %+.4f (sliding line "
        "%+.4f), dv_t / bound %.5f, w R / (5/2 dv_t) - 1 = %+.2e%s\n",
        e, theta, r.e_n, psi1, psi2, psi1 - 3.5, r.dv_t / J, spin_ratio - 1.0,
        sliding ? "  [gross sliding]" : "");
    EXPECT_LE(r.dv_t, J * (1.0 + 1e-9)) << theta;
    EXPECT_GT(r.dv_t, 0.0) << theta;
    EXPECT_NEAR(spin_ratio, 1.0, 5e-3) << theta;
    min_psi2 = std::min(min_psi2, psi2);
  }
  std::printf(
      "[ measured ] e = %.1f, gross sliding: %d angles, worst relative error %.2e; spin vs "
      "tangential impulse: worst %.2e\n",
      e, n_slide, worst_slide, worst_spin);
  EXPECT_GE(n_slide, 3);
  EXPECT_LT(min_psi2, -0.2) << "no tangential reversal below gross sliding";
}

TEST(ObliqueImpact, ElasticSpheresAgainstAnalyticCurves) {
  sweep(1.0);
}
TEST(ObliqueImpact, DampedSpheresAgainstAnalyticCurves) {
  sweep(0.5);
}

}  // namespace
}  // namespace sg::test
