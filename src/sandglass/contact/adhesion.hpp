#pragma once
// Adhesion laws, each a struct of pure inline functions listed in the sub-model table
// (contact/laws.hpp), which says what every law provides.
//
// Constant adhesion, Eq. (1) of the reference paper (../shared/reference):
//   F_adh = f_adh g min(m_i, m_j)   while the surface gap s <= delta_adh,   else 0      (N)
// attractive along the normal; overlapping contacts (s < 0) included. Against a wall the
// particle's own mass. g (m/s^2) is resolved at set-up: |gravity| of the case or 9.80665.
//
// Gravity-dependent adhesion (beyond the paper: its Eq. 4 used as a contact law):
//   F_adh = (a G + b) [min(m_i, m_j) / m_ref]   while s <= delta_adh,   else 0      (N)
// with G = g / 9.80665 the local gravity in units of g0 (|gravity|, or in the centrifuge frame
// the local artificial gravity at the contact); the bracket only when a reference mass m_ref is
// given (then every pair gets the force the constant model gives it when f_adh G g0 m_ref =
// a G + b; without it every pair gets a G + b).
//
// Both forces are constant over delta >= -delta_adh, so their potential is linear there:
//   U = -F_adh (delta + delta_adh)   (J, <= 0),   and dF_adh/d delta = 0 (no stiffness).
#include "sandglass/contact/history.hpp"
#include "sandglass/core/constants.hpp"
#include "sandglass/core/hd.hpp"

namespace sg::contact {

inline constexpr double kAdhesionG0 = kG0;  // m/s^2, the G unit of linear_gravity

// What an adhesion law sees of one contact (the contact law, wall/servo.cpp and the energy
// ledger of integrate/step.cpp build it alike).
struct AdhesionInput {
  double delta = 0.0;      // overlap (m), negative for a gap
  double delta_adh = 0.0;  // largest gap with adhesion (m)
  double g = 0.0;          // g of the law at this contact (m/s^2)
  double m_min = 0.0;      // min(m_i, m_j), or m_i against a wall (kg)
  double R_star = 0.0;     // effective radius (m)
  double E_star = 0.0;     // effective Young's modulus (Pa)
};

// delta: overlap (m), negative for a gap. Returns the magnitude of the attraction (N).
SG_FORCE_INLINE SG_HD inline double adhesion_constant(double f_adh, double g, double m_min,
                                                      double delta_adh, double delta) {
  return -delta <= delta_adh ? f_adh * g * m_min : 0.0;
}

// a, b (N); g local gravity (m/s^2); m_ref (kg), 0 for none.
SG_FORCE_INLINE SG_HD inline double adhesion_linear_gravity(double a, double b, double m_ref,
                                                            double g, double m_min,
                                                            double delta_adh, double delta) {
  // (without branches: integrate/pair_batch.hpp vectorises the law; unused values may be inf)
  const double F = a * (g / kAdhesionG0) + b;
  const double scaled = F * (m_min / m_ref);
  const double F_m = m_ref > 0.0 ? scaled : F;
  return -delta > delta_adh ? 0.0 : F_m;
}

// The potential of a force F constant over delta >= -delta_adh (J).
SG_FORCE_INLINE SG_HD inline double constant_force_potential(double F, const AdhesionInput& in) {
  return -in.delta > in.delta_adh ? 0.0 : -F * (in.delta + in.delta_adh);
}

struct ConstantAdhesion {
  struct Params {
    double f_adh = 0.0;  // adhesion force over weight (-)
  };
  SG_FORCE_INLINE SG_HD static void update(const Params&, const AdhesionInput&, ContactHistory&) {}
  SG_FORCE_INLINE SG_HD static double force(const Params& p, const AdhesionInput& in,
                                            const ContactHistory&) {
    return adhesion_constant(p.f_adh, in.g, in.m_min, in.delta_adh, in.delta);
  }
  SG_HD static double potential(const Params& p, const AdhesionInput& in,
                                const ContactHistory& h) {
    return constant_force_potential(force(p, in, h), in);
  }
  SG_HD static double stiffness(const Params&, const AdhesionInput&, const ContactHistory&) {
    return 0.0;
  }
  SG_HD static bool scales_with_mass(const Params&) { return true; }
  SG_HD static void coarse_grain(Params& p, double k) { p.f_adh *= k; }
};

struct LinearGravityAdhesion {
  struct Params {
    double a_adh = 0.0, b_adh = 0.0;  // F = a G + b (N)
    double m_ref_adh = 0.0;           // reference mass (kg); 0: none
  };
  SG_FORCE_INLINE SG_HD static void update(const Params&, const AdhesionInput&, ContactHistory&) {}
  SG_FORCE_INLINE SG_HD static double force(const Params& p, const AdhesionInput& in,
                                            const ContactHistory&) {
    return adhesion_linear_gravity(p.a_adh, p.b_adh, p.m_ref_adh, in.g, in.m_min, in.delta_adh,
                                   in.delta);
  }
  SG_HD static double potential(const Params& p, const AdhesionInput& in,
                                const ContactHistory& h) {
    return constant_force_potential(force(p, in, h), in);
  }
  SG_HD static double stiffness(const Params&, const AdhesionInput&, const ContactHistory&) {
    return 0.0;
  }
  // with a reference mass the force follows the beads' mass; without, it is stated in newtons
  SG_HD static bool scales_with_mass(const Params& p) { return p.m_ref_adh > 0.0; }
  SG_HD static void coarse_grain(Params& p, double k) {
    p.a_adh *= k;
    p.b_adh *= k;
  }
};

}  // namespace sg::contact
