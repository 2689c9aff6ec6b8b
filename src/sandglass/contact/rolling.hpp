#pragma once
// Rolling resistance after Ai, Chen, Rotter & Ooi, Powder Technol. 206 (2011) 269.
// Rolling radius R_r = R* (R for a wall). Relative rolling velocity w_r = w_i - w_j projected on
// the tangent plane (rad/s); no radius weighting. Torques are on particle i; j gets the opposite.
//   Type A: M_r = -mu_r R_r F_c w_r/|w_r|  (eq. 10), with a stop limit
//           |M_r| <= I_s |w_r| / (2 dt), I_s = 1/(1/I_i + 1/I_j) (I_i for a wall): the torque
//           turns the spheres' own spin (inertia I, not I + m R^2), and velocity Verlet applies
//           it in two half kicks, so this is the torque that would end a free relative spin
//           within the step instead of reversing it (the chatter at rest the paper reports). A
//           sphere rolling on a plane has its spin tied to its translation by the tangential
//           spring, so the limit acts over the last few steps of the roll (about 6 at 0.2 T_R)
//           rather than one (tests/physics/rolling_resistance_test.cpp).
//   Type C: M_k <- rot(M_k) - k_r w_r dt,  k_r = 2.25 S_n mu_r^2 R_r^2   (eqs. 13-14)
//           |M_k| <= mu_r R_r F_c                                       (eq. 15)
//           M_d = -eta_r 2 sqrt(I_r k_r) w_r, only while |M_k| is below its cap  (eqs. 16-18, f =
//           0)
//   I_r = 1/sum over the pair of 1/(I + m R^2)  (kg m^2).
// F_c is the repulsive normal force (N); S_n the Hertz tangent stiffness (N/m).
#include <cmath>

#include "sandglass/core/vec3.hpp"

namespace sg::contact {

// (The models' ids and names: contact/laws.hpp.)
// (Both laws are written without branches, so that a loop over contacts vectorises: every
// outcome is computed and one selected; an unused one may divide by zero.)
SG_FORCE_INLINE SG_HD inline Vec3 rolling_type_a(double mu_r, double R_r, double F_c, double I_s,
                                                 Vec3 w_r, double dt) {
  const double w_len = norm(w_r);
  double M = mu_r * R_r * F_c;
  const double M_stop = 0.5 * I_s * w_len / dt;
  M = M > M_stop ? M_stop : M;
  const double scale = -M / w_len;
  return select(w_len > 0.0, scale * w_r, Vec3{});
}

SG_FORCE_INLINE SG_HD inline Vec3 rolling_type_c(double mu_r, double eta_r, double R_r, double F_c,
                                                 double S_n, double I_r, Vec3 n, Vec3 w_r_step,
                                                 Vec3 w_r, double dt, Vec3& m_k) {
  const double m_len2 = norm2(m_k);
  Vec3 m_t = tangential(m_k, n);
  const double m_t_len2 = norm2(m_t);
  const double keep_len = std::sqrt(m_len2 / m_t_len2);  // (unused when m_t is zero)
  m_k = select(m_t_len2 > 0.0, keep_len * m_t, Vec3{});

  const double k_r = 2.25 * S_n * mu_r * mu_r * R_r * R_r;
  m_k -= (k_r * dt) * w_r_step;
  const double M_cap = mu_r * R_r * F_c;
  const double len2 = norm2(m_k);
  const bool capped = len2 >= M_cap * M_cap;
  const double len = std::sqrt(len2);
  const double to_cap = M_cap / len;
  const Vec3 m_capped = select(len > 0.0, to_cap * m_k, Vec3{});
  const double C_r = eta_r * 2.0 * std::sqrt(I_r * k_r);
  const Vec3 damped = m_k - C_r * w_r;
  m_k = select(capped, m_capped, m_k);
  return select(capped, m_capped, damped);
}

}  // namespace sg::contact
