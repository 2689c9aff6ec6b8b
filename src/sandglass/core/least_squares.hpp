#pragma once
// Weighted least squares, defined once: a polynomial of degree 0 to 2 with the covariance of its
// coefficients (the laws study's response surface), and the straight line built on it (the heap
// flanks' angle of repose, the hourglass's steady rate, the study's F = a G + b of Eq. 4 of the
// reference and its power law in log-log form).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace sg {

// y(x) = c0 + c1 t + c2 t^2 in t = (x - x0) / h, centred and scaled on the points' span for
// conditioning. cov is (X^T W X)^-1: the coefficients' covariance when the weights are
// 1 / sigma^2 of known sigma (scale it by chi2 / (n - deg - 1) when they are only relative).
struct PolyFit {
  int deg = 0;
  double x0 = 0.0, h = 1.0;
  double c[3] = {0.0, 0.0, 0.0};
  double cov[3][3] = {};
  double chi2 = 0.0;  // sum of w (y - fit)^2
  size_t n = 0;       // points used
  bool ok = false;    // false with fewer points than coefficients or too few distinct x
  double at(double x) const {
    const double t = (x - x0) / h;
    return c[0] + t * (c[1] + t * c[2]);
  }
  // the standard error of at(x) from cov
  double se(double x) const {
    const double t = (x - x0) / h, v[3] = {1.0, t, t * t};
    double s = 0.0;
    for (int i = 0; i <= deg; ++i)
      for (int j = 0; j <= deg; ++j) s += v[i] * cov[i][j] * v[j];
    return std::sqrt(std::max(0.0, s));
  }
};

// Least squares of degree deg (0 to 2) through (x[k], y[k]) with weights w[k] (1 / sigma^2;
// empty: all 1).
inline PolyFit fit_poly(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& w, int deg) {
  PolyFit f;
  f.deg = std::clamp(deg, 0, 2);
  const size_t n = std::min(x.size(), y.size());
  f.n = n;
  const int m = f.deg + 1;
  const auto fail = [&f] {
    for (double& v : f.c) v = std::numeric_limits<double>::quiet_NaN();
    f.chi2 = std::numeric_limits<double>::quiet_NaN();
    return f;
  };
  if (n < static_cast<size_t>(m)) return fail();
  const auto [lo, hi] = std::minmax_element(x.begin(), x.begin() + static_cast<long>(n));
  f.x0 = 0.5 * (*lo + *hi);
  f.h = *hi > *lo ? 0.5 * (*hi - *lo) : 1.0;
  const auto weight = [&](size_t k) { return w.size() == n ? w[k] : 1.0; };
  double a[3][6] = {};  // [X^T W X | I], reduced to [I | (X^T W X)^-1]
  double rhs[3] = {};
  for (size_t k = 0; k < n; ++k) {
    const double t = (x[k] - f.x0) / f.h, v[3] = {1.0, t, t * t};
    for (int p = 0; p < m; ++p) {
      rhs[p] += weight(k) * v[p] * y[k];
      for (int q = 0; q < m; ++q) a[p][q] += weight(k) * v[p] * v[q];
    }
  }
  double scale[3];
  for (int p = 0; p < m; ++p) {
    scale[p] = a[p][p];
    a[p][m + p] = 1.0;
  }
  // Gauss-Jordan without pivoting (the matrix is symmetric positive definite unless the x are
  // too few distinct values: a pivot that vanishes against its diagonal says so)
  for (int p = 0; p < m; ++p) {
    const double piv = a[p][p];
    if (!(piv > 1e-12 * scale[p])) return fail();
    for (int q = 0; q < 2 * m; ++q) a[p][q] /= piv;
    for (int r = 0; r < m; ++r) {
      if (r == p) continue;
      const double g = a[r][p];
      for (int q = 0; q < 2 * m; ++q) a[r][q] -= g * a[p][q];
    }
  }
  for (int p = 0; p < m; ++p) {
    f.c[p] = 0.0;
    for (int q = 0; q < m; ++q) {
      f.cov[p][q] = a[p][m + q];
      f.c[p] += a[p][m + q] * rhs[q];
    }
  }
  f.chi2 = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double r = y[k] - f.at(x[k]);
    f.chi2 += weight(k) * r * r;
  }
  f.ok = true;
  return f;
}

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
  const PolyFit p = fit_poly(x, y, w, 1);
  f.n = p.n;
  if (!p.ok) return f;
  const double r = p.x0 / p.h;  // y = (c0 - c1 r) + (c1 / h) x
  f.slope = p.c[1] / p.h;
  f.intercept = p.c[0] - p.c[1] * r;
  const size_t n = p.n;
  const auto weight = [&](size_t k) { return w.size() == n ? w[k] : 1.0; };
  double sw = 0.0, sy = 0.0;
  for (size_t k = 0; k < n; ++k) {
    sw += weight(k);
    sy += weight(k) * y[k];
  }
  double syy = 0.0;
  for (size_t k = 0; k < n; ++k) syy += weight(k) * (y[k] - sy / sw) * (y[k] - sy / sw);
  f.r2 = syy > 0.0 ? 1.0 - p.chi2 / syy : 1.0;
  if (n > 2) {
    const double s2 = p.chi2 / static_cast<double>(n - 2);
    f.slope_se = std::sqrt(s2 * p.cov[1][1]) / p.h;
    f.intercept_se =
        std::sqrt(std::max(0.0, s2 * (p.cov[0][0] - 2.0 * r * p.cov[0][1] + r * r * p.cov[1][1])));
  }
  f.ok = true;
  return f;
}

}  // namespace sg
