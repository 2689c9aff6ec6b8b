#pragma once
// Effective pair properties (Johnson, Contact Mechanics, 1985, ch. 4 and 7).
//   1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j               [Pa]
//   1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j, G = E/(2(1+nu))  [Pa]
//   R* = R_i R_j/(R_i + R_j), m* = m_i m_j/(m_i + m_j); a wall has infinite R and m.
#include "sandglass/core/hd.hpp"

namespace sg::contact {

SG_HD inline double effective_youngs(double E_i, double nu_i, double E_j, double nu_j) {
  return 1.0 / ((1.0 - nu_i * nu_i) / E_i + (1.0 - nu_j * nu_j) / E_j);
}

SG_HD inline double effective_shear(double E_i, double nu_i, double E_j, double nu_j) {
  const double G_i = E_i / (2.0 * (1.0 + nu_i));
  const double G_j = E_j / (2.0 * (1.0 + nu_j));
  return 1.0 / ((2.0 - nu_i) / G_i + (2.0 - nu_j) / G_j);
}

// Harmonic combination a b/(a + b); pass b <= 0 for an infinite partner (a wall).
SG_HD inline double harmonic(double a, double b) {
  return b > 0.0 ? a * b / (a + b) : a;
}

}  // namespace sg::contact
