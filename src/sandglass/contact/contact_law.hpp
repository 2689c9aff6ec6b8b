#pragma once
// The one contact law used for every pair: particle-particle and particle-wall alike.
// Normal (hertz.hpp) + tangential (mindlin.hpp) + rolling (rolling.hpp) + adhesion (adhesion.hpp).
// Sub-models are picked per material pair by the ids in PairParams, from the table of
// contact/laws.hpp; dispatch is a switch, uniform per pair. Everything here is POD and
// allocation-free so a CUDA kernel can include it unchanged.
#include "sandglass/contact/hertz.hpp"
#include "sandglass/contact/history.hpp"
#include "sandglass/contact/laws.hpp"
#include "sandglass/contact/mindlin.hpp"
#include "sandglass/contact/rolling.hpp"

namespace sg::contact {

// Parameters of one material pair, resolved at set-up (model/model.cpp). The adhesion laws' own
// parameters (f_adh; a_adh, b_adh, m_ref_adh; ...) come from AdhesionParams (contact/laws.hpp).
struct PairParams : AdhesionParams {
  double E_star = 0.0;   // effective Young's modulus (Pa)
  double G_star = 0.0;   // effective shear modulus (Pa)
  double gamma_n = 0.0;  // normal damping factor (-), solved from restitution
  double gamma_t = 0.0;  // tangential damping factor (-)
  double mu_s = 0.0;     // static friction (-)
  double mu_d = 0.0;     // dynamic friction (-)
  RollingModel rolling = RollingModel::none;
  double mu_r = 0.0;   // rolling resistance coefficient (-)
  double eta_r = 0.3;  // Type C viscous damping ratio (-)
  AdhesionModel adhesion = AdhesionModel::none;
  double delta_adh = 0.0;    // largest gap with adhesion (m)
  double g_adh = 0.0;        // g of the adhesion law (m/s^2)
  int g_adh_local = 0;       // 1: g is the local artificial gravity at the contact (centrifuge)
  double restitution = 1.0;  // input e, kept for reports
};

// Geometry and kinematics of one contact, built by the caller.
struct ContactInput {
  Vec3 n;              // unit normal, pointing from the partner to particle i
  double delta = 0.0;  // overlap (m); negative is a gap
  double R_star = 0.0, m_star = 0.0;
  double R_roll = 0.0;  // rolling radius (m); 0: R_star (a wall: the particle's radius)
  double m_min = 0.0;   // mass in Eq. (1): min(m_i, m_j), or m_i against a wall (kg)
  double I_r = 0.0;     // rolling inertia 1/sum 1/(I + m R^2) (kg m^2)
  double I_s = 0.0;     // spin inertia 1/sum 1/I (kg m^2)
  double g_adh = 0.0;   // g of the adhesion law at this contact (m/s^2)
  Vec3 v_step;          // contact-point relative velocity over the step (moves springs)
  Vec3 v;               // contact-point relative velocity at the evaluation time (damping)
  Vec3 w_step;          // relative angular velocity over the step
  Vec3 w;               // relative angular velocity at the evaluation time
  double dt = 0.0;
};

struct ContactResult {
  Vec3 force;             // total force on i (N); j gets -force
  Vec3 F_t;               // tangential part of force (N)
  Vec3 torque_roll;       // rolling torque on i (N m); j gets -torque_roll
  double F_normal = 0.0;  // net signed normal force, + repulsive, adhesion included (N)
  // Energy bookkeeping (integrate/step.cpp: energy.csv). power: the rate at which the contact
  // takes energy from the particles beyond the elastic normal spring and adhesion's potential
  // (W),
  //   (F_e - F_c) v_n - F_t . v_t - M_r . w_r + F_hyst v_n,
  // at the evaluation velocities: normal damping (with the clamp), tangential and rolling forces,
  // and the adhesion that has no potential (the law's hysteretic_force, contact/laws.hpp; in a
  // gap the last term alone).
  // released: the drop of the springs' stored energy over this evaluation, e_spring before minus
  // after (J). Dissipated over a step = the time integral of power + released: what the
  // tangential and rolling forces take and their springs do not keep (damping, sliding and
  // rolling friction, and the spring energy lost as S_t and k_r follow the contact radius).
  double power = 0.0;
  double released = 0.0;
};

// The law for a rolling model known at compile time. Written without branches (both the touching
// and the gap outcome are computed, then one is selected), so that a loop over a batch of contacts
// vectorises (integrate/pair_batch.hpp); the unused outcome may hold NaN or infinity.
template <RollingModel kRolling, AdhesionModel kAdhesion>
SG_FORCE_INLINE SG_HD inline ContactResult evaluate_contact_as(const PairParams& p,
                                                               const ContactInput& c,
                                                               ContactHistory& h) {
  // adhesion (contact/laws.hpp): the law's own history is its to keep, before the springs'
  double F_adh = 0.0, F_hyst = 0.0;
  if constexpr (kAdhesion != AdhesionModel::none) {
    using Law = AdhesionLaw<kAdhesion>;
    const AdhesionInput in{c.delta, p.delta_adh, c.g_adh, c.m_min, c.R_star, p.E_star};
    Law::update(p, in, h);
    F_adh = Law::force(p, in, h);
    F_hyst = Law::hysteretic_force(p, in, h);
  }
  const double e_before = h.e_spring;

  // touching (delta > 0): Hertz + Mindlin + rolling, on a copy of the history
  ContactHistory t = h;
  ContactResult r;
  const double v_n = dot(c.v, c.n);
  const HertzResult hz = hertz_normal(p.E_star, c.R_star, c.m_star, p.gamma_n, c.delta, v_n);
  const Vec3 v_t_step = tangential(c.v_step, c.n);
  const Vec3 v_t = tangential(c.v, c.n);
  r.F_t = mindlin_tangential(p.G_star, c.R_star, c.m_star, p.gamma_t, p.mu_s, p.mu_d, c.delta,
                             hz.F_c, c.n, v_t_step, v_t, c.dt, t.xi, t.is_sliding)
              .F_t;
  r.F_normal = hz.F_c - F_adh;
  r.force = r.F_normal * c.n + r.F_t;
  const double S_t = 8.0 * p.G_star * std::sqrt(c.R_star * c.delta);
  double e_after = 0.5 * S_t * norm2(t.xi);
  const Vec3 w_r = tangential(c.w, c.n);
  const double R_r = c.R_roll > 0.0 ? c.R_roll : c.R_star;
  if constexpr (kRolling == RollingModel::type_a) {
    r.torque_roll = rolling_type_a(p.mu_r, R_r, hz.F_c, c.I_s, w_r, c.dt);
  } else if constexpr (kRolling == RollingModel::type_c) {
    r.torque_roll = rolling_type_c(p.mu_r, p.eta_r, R_r, hz.F_c, hz.S_n, c.I_r, c.n,
                                   tangential(c.w_step, c.n), w_r, c.dt, t.m_roll);
    const double k_r = 2.25 * hz.S_n * p.mu_r * p.mu_r * R_r * R_r;
    const double e_roll = 0.5 * norm2(t.m_roll) / k_r;
    e_after += k_r > 0.0 ? e_roll : 0.0;
  }
  t.e_spring = e_after;
  r.released = e_before - e_after;
  const double p_hyst = F_hyst * v_n;
  r.power = (hz.F_e - hz.F_c) * v_n - dot(r.F_t, v_t) - dot(r.torque_roll, w_r) + p_hyst;

  // a gap (delta <= 0): adhesion only, the springs let go
  const bool touches = c.delta > 0.0;
  const double F_gap = -F_adh;
  h.xi = select(touches, t.xi, Vec3{});
  h.m_roll = select(touches, t.m_roll, Vec3{});
  h.is_sliding = touches ? t.is_sliding : 0;
  h.e_spring = touches ? t.e_spring : 0.0;
  r.force = select(touches, r.force, F_gap * c.n);
  r.F_t = select(touches, r.F_t, Vec3{});
  r.torque_roll = select(touches, r.torque_roll, Vec3{});
  r.F_normal = touches ? r.F_normal : F_gap;
  r.power = touches ? r.power : p_hyst;
  r.released = touches ? r.released : e_before;
  return r;
}

// Calls f.template operator()<R, A>() for the pair's rolling model R and adhesion model A.
template <class F>
SG_HD inline decltype(auto) with_models(const PairParams& p, F&& f) {
  return with_rolling(p.rolling, [&]<RollingModel R>() -> decltype(auto) {
    return with_adhesion(p.adhesion, [&]<AdhesionModel A>() -> decltype(auto) {
      return f.template operator()<R, A>();
    });
  });
}

SG_HD inline ContactResult evaluate_contact(const PairParams& p, const ContactInput& c,
                                            ContactHistory& h) {
  return with_models(
      p, [&]<RollingModel R, AdhesionModel A>() { return evaluate_contact_as<R, A>(p, c, h); });
}

}  // namespace sg::contact
