#pragma once
// Normal contact: Hertzian spring with a Tsuji-type dashpot.
//   F_e = (4/3) E* sqrt(R*) delta^(3/2)                 (Hertz 1882; Johnson 1985 eq. 4.22)
//   S_n = dF_e/d(delta) = 2 E* a,   a = sqrt(R* delta)   (tangent stiffness, N/m)
//   F_d = -gamma_n sqrt(m* S_n) v_n                        (Tsuji et al., Powder Technol. 71 (1992)
//   239)
// with v_n the normal relative velocity (m/s, positive when the contact opens). Because
// sqrt(S_n) ~ delta^(1/4), the restitution depends on gamma_n only, not on the impact speed.
// End-of-contact rule: the repulsive contact force F_c = max(0, F_e + F_d) is clamped at zero,
// so the dashpot never pulls; gamma_n is solved for that rule (model/restitution.cpp).
#include <cmath>

#include "sandglass/core/hd.hpp"

namespace sg::contact {

struct HertzResult {
  double S_n = 0.0;  // tangent stiffness 2 E* a (N/m)
  double F_c = 0.0;  // repulsive contact force, elastic plus damping, >= 0 (N)
  double F_e = 0.0;  // elastic part (N)
};

// delta > 0 overlap (m), v_n normal velocity (m/s, > 0 opening).
SG_FORCE_INLINE SG_HD inline HertzResult hertz_normal(double E_star, double R_star, double m_star,
                                                      double gamma_n, double delta, double v_n) {
  HertzResult r;
  const double a = std::sqrt(R_star * delta);
  r.S_n = 2.0 * E_star * a;
  const double F_e = (4.0 / 3.0) * E_star * a * delta;
  const double F_d = -gamma_n * std::sqrt(m_star * r.S_n) * v_n;
  r.F_e = F_e;
  r.F_c = F_e + F_d > 0.0 ? F_e + F_d : 0.0;
  return r;
}

// Duration of an elastic Hertz impact at normal speed v (m/s): t_c = 2.9432 delta_max / v with
// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, sec. 11.4); the dashpot
// lengthens a real contact a little (e = 0.38: by ~15 %), so this is the shortest (s).
SG_HD inline double hertz_contact_time(double E_star, double R_star, double m_star, double v) {
  const double delta_max =
      std::pow(15.0 * m_star * v * v / (16.0 * E_star * std::sqrt(R_star)), 0.4);
  return 2.9432 * delta_max / v;
}

// Elastic energy stored in a Hertz contact, (8/15) E* sqrt(R*) delta^(5/2) (J).
SG_HD inline double hertz_energy(double E_star, double R_star, double delta) {
  return delta > 0.0 ? (8.0 / 15.0) * E_star * std::sqrt(R_star) * std::pow(delta, 2.5) : 0.0;
}

}  // namespace sg::contact
