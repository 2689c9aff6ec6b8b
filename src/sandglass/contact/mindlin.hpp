#pragma once
// Tangential contact: Mindlin-Deresiewicz, "no-slip" incremental variant
// (Di Renzo & Di Maio, Chem. Eng. Sci. 59 (2004) 525), with a Coulomb limit.
//   S_t = 8 G* a,  a = sqrt(R* delta)                                  (N/m)
//   xi <- rot(xi) + v_t dt          spring elongation (m), kept in the current tangent plane
//   F_t = -S_t xi - gamma_t sqrt(m* S_t) v_t                           (N)
//   |F_t| <= mu F_c: mu = mu_s while the contact sticks, mu_d once it slides.
// Loading and unloading share the same rule: the force is S_t(a) times the stored elongation,
// so the spring softens as the contact shrinks (F_t falls with a on unloading) and the elongation
// is never rescaled by hand. F_c is the repulsive normal force (elastic plus damping, >= 0):
// adhesion never adds friction, so a contact held only by adhesion slides freely.
// When the limit is hit, F_t = mu_d F_c along the trial force and xi = -F_t/S_t.
#include "sandglass/core/vec3.hpp"

namespace sg::contact {

struct TangentialResult {
  Vec3 F_t;  // tangential force on particle i (N)
};

// xi and is_sliding are the contact's history, updated in place.
// v_t_step: tangential velocity over the step (moves the spring); v_t: velocity for damping.
SG_HD inline TangentialResult mindlin_tangential(double G_star, double R_star, double m_star,
                                                 double gamma_t, double mu_s, double mu_d,
                                                 double delta, double F_c, Vec3 n, Vec3 v_t_step,
                                                 Vec3 v_t, double dt, Vec3& xi, int& is_sliding) {
  TangentialResult r;
  // rotate the old elongation into the current tangent plane, keeping its length
  // (lengths compared and rescaled as squares: one square root instead of two or three)
  const double xi_len2 = norm2(xi);
  Vec3 xi_t = tangential(xi, n);
  const double xi_t_len2 = norm2(xi_t);
  xi = xi_t_len2 > 0.0 ? std::sqrt(xi_len2 / xi_t_len2) * xi_t : Vec3{};
  xi += dt * v_t_step;

  const double S_t = 8.0 * G_star * std::sqrt(R_star * delta);
  const Vec3 trial = -S_t * xi - gamma_t * std::sqrt(m_star * S_t) * v_t;
  const double trial_len2 = norm2(trial);
  const double cap = (is_sliding ? mu_d : mu_s) * F_c;
  if (trial_len2 > cap * cap) {
    is_sliding = 1;
    const double trial_len = std::sqrt(trial_len2);
    r.F_t = trial_len > 0.0 ? (mu_d * F_c / trial_len) * trial : Vec3{};
    xi = S_t > 0.0 ? (-1.0 / S_t) * r.F_t : Vec3{};
  } else {
    is_sliding = 0;
    r.F_t = trial;
  }
  return r;
}

}  // namespace sg::contact
