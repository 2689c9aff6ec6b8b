#pragma once
// A synthetic stand-in for the hourglass scenario, for the study's tests: the mass flow rate as
// a known smooth function of the gravity level G and the adhesion fraction f,
//   v(G, f) = 15.41 G^0.5836 (f*(G) / f)^0.3 (1 + noise u),   u in [-1, 1] from (G, f, seed),
// decreasing in f and equal to the paper's law (Eq. 3) at f = f*(G), where f*(G) is the fraction
// whose force F = f G g0 m_min follows the paper's Eq. 4, F = 7.31 uN G + 0.09 uN, for the
// smallest bead (222 um) at coarse grain 6. A study that calibrates f to the law must therefore
// find a = 7.31 uN and b = 0.09 uN (to within its tolerance).
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

namespace sg::test {

struct SyntheticHourglass {
  double alpha = 15.41, beta = 0.0836;  // Eq. 3 (g/s)
  double a = 7.31e-6, b = 0.09e-6;      // Eq. 4 (N)
  double coarse_grain = 6.0;
  double density = 3827.0, diameter = 222e-6;
  double exponent = 0.3;  // sensitivity of v to f
  double noise = 0.0;     // relative amplitude

  double m_min() const {
    const double d = diameter * coarse_grain;
    return density * std::numbers::pi / 6.0 * d * d * d;
  }
  double f_star(double G) const { return (a * G + b) / (G * 9.80665 * m_min()); }
  double law(double G) const { return alpha * std::pow(G, beta + 0.5); }
  // deterministic pseudo-random number in [-1, 1] from the inputs (FNV-1a of their bits)
  static double unit(double G, double f, int seed) {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&](const void* p, size_t n) {
      const auto* c = static_cast<const unsigned char*>(p);
      for (size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
    };
    mix(&G, sizeof G);
    mix(&f, sizeof f);
    mix(&seed, sizeof seed);
    return static_cast<double>(h >> 11) / static_cast<double>(1ull << 53) * 2.0 - 1.0;
  }
  double rate(double G, double f, int seed) const {
    return law(G) * std::pow(f_star(G) / f, exponent) * (1.0 + noise * unit(G, f, seed));
  }
  // F = (a' G + b') min(m1, m2) / m_ref: the fraction it amounts to for the smallest pair
  double rate_linear(double G, double la, double lb, double m_ref, int seed) const {
    const double F = (la * G + lb) * (m_ref > 0.0 ? m_min() / m_ref : 1.0);
    return rate(G, F / (G * 9.80665 * m_min()), seed);
  }
};

}  // namespace sg::test
