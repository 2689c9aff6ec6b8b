#pragma once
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
#include "sandglass/core/constants.hpp"
#include "sandglass/core/hd.hpp"

namespace sg::contact {

enum class AdhesionModel : int { none = 0, constant = 1, linear_gravity = 2 };

inline constexpr double kAdhesionG0 = kG0;  // m/s^2, the G unit of linear_gravity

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

}  // namespace sg::contact
