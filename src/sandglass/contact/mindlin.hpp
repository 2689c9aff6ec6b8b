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
SG_FORCE_INLINE SG_HD inline TangentialResult mindlin_tangential(double G_star, double R_star,
                                                                 double m_star, double gamma_t,
                                                                 double mu_s, double mu_d,
                                                                 double delta, double F_c, Vec3 n,
                                                                 Vec3 v_t_step, Vec3 v_t, double dt,
                                                                 Vec3& xi, int& is_sliding) {
  TangentialResult r;
  // rotate the old elongation into the current tangent plane, keeping its length
  // (lengths compared and rescaled as squares: one square root instead of two or three)
  const double xi_len2 = norm2(xi);
  Vec3 xi_t = tangential(xi, n);
  const double xi_t_len2 = norm2(xi_t);
  const double keep_len = std::sqrt(xi_len2 / xi_t_len2);  // (unused when xi_t is zero)
  xi = select(xi_t_len2 > 0.0, keep_len * xi_t, Vec3{});
  xi += dt * v_t_step;

  const double S_t = 8.0 * G_star * std::sqrt(R_star * delta);
  const Vec3 trial = -S_t * xi - gamma_t * std::sqrt(m_star * S_t) * v_t;
  const double trial_len2 = norm2(trial);
  const double cap = (is_sliding ? mu_d : mu_s) * F_c;
  // without branches, so that a loop over contacts vectorises (integrate/pair_batch.hpp): both
  // outcomes are computed, then one is selected (the unused one may divide by zero)
  const bool slides = trial_len2 > cap * cap;
  const double trial_len = std::sqrt(trial_len2);
  const double to_cap = mu_d * F_c / trial_len;
  const double inv_S_t = -1.0 / S_t;
  const Vec3 capped = select(trial_len > 0.0, to_cap * trial, Vec3{});
  const Vec3 xi_capped = select(S_t > 0.0, inv_S_t * capped, Vec3{});
  r.F_t = select(slides, capped, trial);
  xi = select(slides, xi_capped, xi);
  is_sliding = slides ? 1 : 0;
  return r;
}

}  // namespace sg::contact
