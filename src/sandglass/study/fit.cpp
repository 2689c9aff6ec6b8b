#include "sandglass/study/fit.hpp"

#include <cmath>

namespace sg::study {

PowerFit fit_power_law(const std::vector<double>& G, const std::vector<double>& v) {
  std::vector<double> lx, ly;
  for (size_t k = 0; k < G.size() && k < v.size(); ++k)
    if (G[k] > 0.0 && v[k] > 0.0) {
      lx.push_back(std::log(G[k]));
      ly.push_back(std::log(v[k]));
    }
  PowerFit p;
  const LineFit f = fit_line(lx, ly);
  if (!f.ok) return p;
  p.alpha = std::exp(f.intercept);
  p.beta = f.slope - 0.5;
  p.r2 = f.r2;
  p.beta_se = f.slope_se;
  p.alpha_se = p.alpha * f.intercept_se;
  p.ok = true;
  return p;
}

double eq5_force(double a, double alpha, double beta, double v_m, double G) {
  const double r = v_m / alpha;
  return a * r * r * std::pow(G, -2.0 * beta);
}

}  // namespace sg::study
