#pragma once
// Constant adhesion, Eq. (1) of the reference paper (../shared/reference):
//   F_adh = f_adh g min(m_i, m_j)   while the surface gap s <= delta_adh,   else 0      (N)
// attractive along the normal; overlapping contacts (s < 0) included. Against a wall the
// particle's own mass. g (m/s^2) is resolved at set-up: |gravity| of the case or 9.80665.
#include "sandglass/core/hd.hpp"

namespace sg::contact {

enum class AdhesionModel : int { none = 0, constant = 1 };

// delta: overlap (m), negative for a gap. Returns the magnitude of the attraction (N).
SG_HD inline double adhesion_constant(double f_adh, double g, double m_min, double delta_adh,
                                      double delta) {
  return -delta <= delta_adh ? f_adh * g * m_min : 0.0;
}

}  // namespace sg::contact
