#include "sandglass/study/fit.hpp"

#include <cmath>

namespace sg::study {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& w) {
  LineFit f;
  const size_t n = x.size() < y.size() ? x.size() : y.size();
  f.n = static_cast<int>(n);
  if (n < 2) return f;
  auto weight = [&](size_t k) { return w.size() == n ? w[k] : 1.0; };
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (size_t k = 0; k < n; ++k) {
    sw += weight(k);
    sx += weight(k) * x[k];
    sy += weight(k) * y[k];
  }
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double dx = x[k] - mx, dy = y[k] - my;
    sxx += weight(k) * dx * dx;
    sxy += weight(k) * dx * dy;
    syy += weight(k) * dy * dy;
  }
  if (!(sxx > 0.0)) return f;
  f.a = sxy / sxx;
  f.b = my - f.a * mx;
  double ss_res = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double r = y[k] - (f.a * x[k] + f.b);
    ss_res += weight(k) * r * r;
  }
  f.r2 = syy > 0.0 ? 1.0 - ss_res / syy : 1.0;
  if (n > 2) {  // weights scaled by the residual variance (weighted least squares)
    const double s2 = ss_res / static_cast<double>(n - 2);
    f.a_se = std::sqrt(s2 / sxx);
    f.b_se = std::sqrt(s2 * (1.0 / sw + mx * mx / sxx));
  }
  f.ok = true;
  return f;
}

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
  p.alpha = std::exp(f.b);
  p.beta = f.a - 0.5;
  p.r2 = f.r2;
  p.beta_se = f.a_se;
  p.alpha_se = p.alpha * f.b_se;
  p.ok = true;
  return p;
}

double eq5_force(double a, double alpha, double beta, double v_m, double G) {
  const double r = v_m / alpha;
  return a * r * r * std::pow(G, -2.0 * beta);
}

}  // namespace sg::study
