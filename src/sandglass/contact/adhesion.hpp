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
//
// Adhesion with contact memory, `overlap_history` (beyond the paper: its open question, a law
// for both static and dynamic behaviour; docs/case-format.md):
//   F_adh = f_adh g min(m_i, m_j) + kappa E* R*^(2-p) delta_max^p   while s <= delta_adh, else 0
// with delta_max the largest overlap the contact has reached since it formed (ContactHistory::
// delta_max; reset when the gap exceeds delta_adh), kappa (`coefficient`, -) and p (`exponent`,
// default 1). The pull-off force grows with the largest overlap, as in the elasto-plastic
// adhesive models of Luding (Granular Matter 10, 2008) and of Thakur, Morrissey, Sun, Chen and
// Ooi (EEPA, Granular Matter 16, 2014); static overlaps grow as G^(2/3) and impact overlaps as
// v^(4/5), so this adhesion grows with gravity and with speed. The first term is the constant
// law's and keeps its potential; the memory term has none (its force depends on the path):
// its work goes to the energy ledger's `dissipated` (hysteretic_force), so that a loading and
// unloading cycle books its hysteresis, kappa E* R* delta_max (delta_max / 2 + delta_adh) at
// p = 1, as dissipated.
#include <cmath>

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
  SG_HD static double potential(const Params& p, const AdhesionInput& in, const ContactHistory& h) {
    return constant_force_potential(force(p, in, h), in);
  }
  SG_HD static double stiffness(const Params&, const AdhesionInput&, const ContactHistory&) {
    return 0.0;
  }
  SG_FORCE_INLINE SG_HD static double hysteretic_force(const Params&, const AdhesionInput&,
                                                       const ContactHistory&) {
    return 0.0;
  }
  // f_adh g m_min grows as k^3 with the mass by itself: the bond rule keeps f_adh, the stress
  // rule takes 1 / k of it
  SG_HD static void coarse_grain(Params& p, double k, bool stress_rule) {
    p.f_adh *= stress_rule ? 1.0 / k : 1.0;
  }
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
  SG_HD static double potential(const Params& p, const AdhesionInput& in, const ContactHistory& h) {
    return constant_force_potential(force(p, in, h), in);
  }
  SG_HD static double stiffness(const Params&, const AdhesionInput&, const ContactHistory&) {
    return 0.0;
  }
  SG_FORCE_INLINE SG_HD static double hysteretic_force(const Params&, const AdhesionInput&,
                                                       const ContactHistory&) {
    return 0.0;
  }
  // with a reference mass the force follows the beads' mass (k^3 by itself: 1 under the bond
  // rule, 1 / k under the stress rule); without, it is the real pair's force in newtons (k^3
  // under the bond rule, k^2 under the stress rule)
  SG_HD static void coarse_grain(Params& p, double k, bool stress_rule) {
    const double by_mass = stress_rule ? 1.0 / k : 1.0;
    const double stated = stress_rule ? k * k : k * k * k;
    const double f = p.m_ref_adh > 0.0 ? by_mass : stated;
    p.a_adh *= f;
    p.b_adh *= f;
  }
};

struct OverlapHistoryAdhesion {
  struct Params {
    double f_hist = 0.0;      // the constant term's adhesion force over weight (-)
    double kappa_hist = 0.0;  // the memory term's coefficient (-)
    double p_hist = 1.0;      // the memory term's exponent (-), > 0
  };
  // the memory term kappa E* R*^(2-p) delta_max^p (N), 0 out of reach
  SG_FORCE_INLINE SG_HD static double memory_force(const Params& p, const AdhesionInput& in,
                                                   const ContactHistory& h) {
    const double dm = h.delta_max;
    const double R = in.R_star;
    const double shape =
        p.p_hist == 1.0 ? R * dm : std::pow(R, 2.0 - p.p_hist) * std::pow(dm, p.p_hist);
    return -in.delta > in.delta_adh ? 0.0 : p.kappa_hist * in.E_star * shape;
  }
  // delta_max follows the overlap up, and goes back to 0 when the gap passes delta_adh
  SG_FORCE_INLINE SG_HD static void update(const Params&, const AdhesionInput& in,
                                           ContactHistory& h) {
    const float d = static_cast<float>(in.delta);
    const float grown = d > h.delta_max ? d : h.delta_max;
    h.delta_max = -in.delta > in.delta_adh ? 0.0f : grown;
  }
  SG_FORCE_INLINE SG_HD static double force(const Params& p, const AdhesionInput& in,
                                            const ContactHistory& h) {
    return adhesion_constant(p.f_hist, in.g, in.m_min, in.delta_adh, in.delta) +
           memory_force(p, in, h);
  }
  // the constant term's potential; the memory term has none (hysteretic_force)
  SG_HD static double potential(const Params& p, const AdhesionInput& in, const ContactHistory&) {
    return constant_force_potential(
        adhesion_constant(p.f_hist, in.g, in.m_min, in.delta_adh, in.delta), in);
  }
  SG_FORCE_INLINE SG_HD static double hysteretic_force(const Params& p, const AdhesionInput& in,
                                                       const ContactHistory& h) {
    return memory_force(p, in, h);
  }
  // on the loading curve (delta at delta_max) the memory term rises with the overlap:
  // p kappa E* R*^(2-p) delta^(p-1); below it the force is constant
  SG_HD static double stiffness(const Params& p, const AdhesionInput& in, const ContactHistory& h) {
    const bool loading = in.delta > 0.0 && static_cast<float>(in.delta) >= h.delta_max;
    if (!loading) return 0.0;
    return p.p_hist * p.kappa_hist * in.E_star * std::pow(in.R_star, 2.0 - p.p_hist) *
           std::pow(in.delta, p.p_hist - 1.0);
  }
  // The constant term as the constant law's. The memory term at a given delta / R* grows as k^2
  // by itself (E* R*^(2-p) delta^p with R* and delta both k times larger: beads under the
  // stress rule's k^2 forces, or striking at the same speed, overlap k times more), so the
  // stress rule keeps kappa and the bond rule (k^3) takes k times it.
  SG_HD static void coarse_grain(Params& p, double k, bool stress_rule) {
    p.f_hist *= stress_rule ? 1.0 / k : 1.0;
    p.kappa_hist *= stress_rule ? 1.0 : k;
  }
};

}  // namespace sg::contact
