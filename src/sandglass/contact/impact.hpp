#pragma once
// Closed forms of an elastic (e = 1), frictionless head-on impact under an adhesion with contact
// memory (adhesion.hpp: OverlapHistoryAdhesion), for analysis and reports; host code.
//   approach: (1/2) m* v^2 + F0 (d + delta_adh) + kappa E* R*^(2-p) d^(p+1) / (p + 1)
//             = (8/15) E* sqrt(R*) d^(5/2)
// (the Hertz energy at the largest overlap d takes the kinetic energy and the work of both terms
// on the way in: the memory term grows with the overlap while loading). Without adhesion d is
// Hertz's (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, sec. 11.4).
#include <cmath>

namespace sg::contact {

struct ImpactPair {
  double E_star = 0.0, R_star = 0.0, m_star = 0.0;  // Pa, m, kg
  double F0 = 0.0;                                  // the constant term (N)
  double kappa = 0.0, p = 1.0;                      // the memory term
  double delta_adh = 0.0;                           // m
  double memory_force(double d) const {  // kappa E* R*^(2-p) d^p (N)
    return kappa * E_star * std::pow(R_star, 2.0 - p) * std::pow(d, p);
  }
};

// The largest overlap at closing speed v (m/s), by bisection of the balance above (m).
inline double impact_overlap(const ImpactPair& q, double v) {
  const auto excess = [&](double d) {
    return (8.0 / 15.0) * q.E_star * std::sqrt(q.R_star) * std::pow(d, 2.5) -
           (0.5 * q.m_star * v * v + q.F0 * (d + q.delta_adh) + q.memory_force(d) * d / (q.p + 1.0));
  };
  double lo = 0.0, hi = q.R_star;
  while (excess(hi) < 0.0 && hi < 1e3 * q.R_star) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double d = 0.5 * (lo + hi);
    (excess(d) < 0.0 ? lo : hi) = d;
  }
  return 0.5 * (lo + hi);
}

// The closing speed (m/s) above which the memory term after the impact is at least F (N): the
// speed whose largest overlap d has kappa E* R*^(2-p) d^p = F; 0 when the adhesion alone pulls
// the pair in that far (a pair touching at rest overshoots to (15 kappa / 16)^2 R* at p = 1,
// without F0), NaN when kappa is 0.
inline double memory_boundary_speed(const ImpactPair& q, double F) {
  if (!(q.kappa > 0.0)) return std::nan("");
  if (q.memory_force(impact_overlap(q, 0.0)) >= F) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (q.memory_force(impact_overlap(q, hi)) < F && hi < 1e6) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double v = 0.5 * (lo + hi);
    (q.memory_force(impact_overlap(q, v)) < F ? lo : hi) = v;
  }
  return 0.5 * (lo + hi);
}

}  // namespace sg::contact
