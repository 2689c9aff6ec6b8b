#include "sandglass/model/restitution.hpp"

#include <cmath>
#include <numbers>

namespace sg {
namespace {

// Dimensionless impact: m* = 1, (4/3) E* sqrt(R*) = 1, closing speed 1. Then
// S_n = 2 E* sqrt(R* x) = 1.5 sqrt(x), and the dashpot is gamma sqrt(1.5) x^(1/4) x'.
double accel(double x, double v, double c) {
  if (x <= 0.0) return 0.0;
  const double sx = std::sqrt(x);
  const double f = x * sx + c * std::sqrt(sx) * v;  // x^(3/2) + c x^(1/4) v
  return f > 0.0 ? -f : 0.0;
}

}  // namespace

double restitution_for_normal_damping(double gamma_n) {
  const double c = gamma_n * std::sqrt(1.5);
  // contact time of the undamped impact is 2.94328 (15/16)^(2/5) = 2.8. RK4 at 2e-4 gives e to
  // about 5e-7 (the x^(1/4) dashpot at first touch limits the order to ~1.25; checked against a
  // step of 2.5e-5), far inside the 0.005 the calibration must meet.
  const double dt = 2.0e-4;
  double x = 0.0, v = 1.0;
  for (int step = 0; step < 10000000; ++step) {
    const double k1x = v, k1v = accel(x, v, c);
    const double k2x = v + 0.5 * dt * k1v, k2v = accel(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v, c);
    const double k3x = v + 0.5 * dt * k2v, k3v = accel(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v, c);
    const double k4x = v + dt * k3v, k4v = accel(x + dt * k3x, v + dt * k3v, c);
    const double x1 = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double v1 = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    // separation: overlap back to zero, or the clamped force reaches zero while opening
    const bool released = v1 < 0.0 && (x1 <= 0.0 || accel(x1, v1, c) == 0.0);
    if (released) {
      // the force is zero beyond this point, so the speed stays what it is at release
      return -v1;
    }
    x = x1;
    v = v1;
  }
  return 0.0;  // never released: fully damped
}

double normal_damping_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  // bracket, then the Illinois variant of regula falsi on e(gamma) - e: e falls monotonically
  // with gamma, and about ten forward solves reach 1e-10
  double lo = 0.0, hi = 1.0;
  double f_lo = 1.0 - e, f_hi = restitution_for_normal_damping(hi) - e;
  while (f_hi > 0.0) {
    lo = hi;
    f_lo = f_hi;
    hi *= 2.0;
    f_hi = restitution_for_normal_damping(hi) - e;
  }
  int side = 0;
  double x = hi;
  for (int it = 0; it < 100 && hi - lo > 1e-10 * hi; ++it) {
    x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double f = restitution_for_normal_damping(x) - e;
    if (f == 0.0) return x;
    if (f > 0.0) {
      lo = x;
      f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = x;
      f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return x;
}

double tangential_damping_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  const double ln_e = std::log(e);
  const double beta = ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
  return 2.0 * std::sqrt(5.0 / 6.0) * std::fabs(beta);
}

}  // namespace sg
