#pragma once
// The least-squares line, defined once: the heap flanks' angle of repose, the hourglass's steady
// rate, the study's F = a G + b (Eq. 4 of the reference) and its power law in log-log form.
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace sg {

struct LineFit {
  double slope = std::numeric_limits<double>::quiet_NaN();
  double intercept = std::numeric_limits<double>::quiet_NaN();
  // coefficient of determination, 1 - SS_res / SS_tot (1 when every point lies on the line)
  double r2 = std::numeric_limits<double>::quiet_NaN();
  // standard errors, from the residual variance (0 with two points)
  double slope_se = 0.0, intercept_se = 0.0;
  size_t n = 0;     // points used
  bool ok = false;  // false with fewer than two points or all x equal (slope etc. NaN)
};

// Least squares y = intercept + slope x through (x[k], y[k]); w (optional, the same size) are
// weights 1 / sigma^2, scaled by the residual variance for the standard errors.
inline LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& w = {}) {
  LineFit f;
  const size_t n = x.size() < y.size() ? x.size() : y.size();
  f.n = n;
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
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss_res = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double r = y[k] - (f.slope * x[k] + f.intercept);
    ss_res += weight(k) * r * r;
  }
  f.r2 = syy > 0.0 ? 1.0 - ss_res / syy : 1.0;
  if (n > 2) {
    const double s2 = ss_res / static_cast<double>(n - 2);
    f.slope_se = std::sqrt(s2 / sxx);
    f.intercept_se = std::sqrt(s2 * (1.0 / sw + mx * mx / sxx));
  }
  f.ok = true;
  return f;
}

}  // namespace sg
