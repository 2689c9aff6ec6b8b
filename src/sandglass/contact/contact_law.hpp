#pragma once
// The one contact law used for every pair: particle-particle and particle-wall alike.
// Normal (hertz.hpp) + tangential (mindlin.hpp) + rolling (rolling.hpp) + adhesion (adhesion.hpp).
// Sub-models are picked per material pair by the ids in PairParams; dispatch is a switch, uniform
// per pair. Everything here is POD and allocation-free so a CUDA kernel can include it unchanged.
#include "sandglass/contact/adhesion.hpp"
#include "sandglass/contact/hertz.hpp"
#include "sandglass/contact/mindlin.hpp"
#include "sandglass/contact/rolling.hpp"

namespace sg::contact {

// Parameters of one material pair, resolved at set-up (model/model.cpp).
struct PairParams {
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
  double f_adh = 0.0;        // adhesion force over weight (-)
  double delta_adh = 0.0;    // largest gap with adhesion (m)
  double g_adh = 0.0;        // g of Eq. (1) (m/s^2)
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

// Per-contact history, carried across neighbour-list rebuilds.
struct ContactHistory {
  Vec3 xi;      // tangential spring elongation (m)
  Vec3 m_roll;  // Type C rolling spring torque (N m)
  int is_sliding = 0;
};

struct ContactResult {
  Vec3 force;             // total force on i (N); j gets -force
  Vec3 F_t;               // tangential part of force (N)
  Vec3 torque_roll;       // rolling torque on i (N m); j gets -torque_roll
  double F_normal = 0.0;  // net signed normal force, + repulsive, adhesion included (N)
};

SG_HD inline ContactResult evaluate_contact(const PairParams& p, const ContactInput& c,
                                            ContactHistory& h) {
  ContactResult r;
  double F_adh = 0.0;
  if (p.adhesion == AdhesionModel::constant)
    F_adh = adhesion_constant(p.f_adh, c.g_adh, c.m_min, p.delta_adh, c.delta);
  if (c.delta <= 0.0) {
    h = ContactHistory{};
    r.F_normal = -F_adh;
    r.force = r.F_normal * c.n;
    return r;
  }
  const double v_n = dot(c.v, c.n);
  const HertzResult hz = hertz_normal(p.E_star, c.R_star, c.m_star, p.gamma_n, c.delta, v_n);
  const Vec3 v_t_step = tangential(c.v_step, c.n);
  const Vec3 v_t = tangential(c.v, c.n);
  r.F_t = mindlin_tangential(p.G_star, c.R_star, c.m_star, p.gamma_t, p.mu_s, p.mu_d, c.delta,
                             hz.F_c, c.n, v_t_step, v_t, c.dt, h.xi, h.is_sliding)
              .F_t;
  r.F_normal = hz.F_c - F_adh;
  r.force = r.F_normal * c.n + r.F_t;
  const double R_r = c.R_roll > 0.0 ? c.R_roll : c.R_star;
  switch (p.rolling) {
    case RollingModel::none:
      break;
    case RollingModel::type_a:
      r.torque_roll = rolling_type_a(p.mu_r, R_r, hz.F_c, c.I_s, tangential(c.w, c.n), c.dt);
      break;
    case RollingModel::type_c:
      r.torque_roll =
          rolling_type_c(p.mu_r, p.eta_r, R_r, hz.F_c, hz.S_n, c.I_r, c.n,
                         tangential(c.w_step, c.n), tangential(c.w, c.n), c.dt, h.m_roll);
      break;
  }
  return r;
}

}  // namespace sg::contact
