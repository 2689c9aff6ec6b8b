#pragma once
// Least-squares fits of the study: a line y = a x + b with its coefficient of determination
// (Eq. 4 of the reference, F = a G + b), and the power law v = alpha G^(beta + 1/2) of Eq. 3
// fitted as a line in log-log coordinates.
#include <vector>

namespace sg::study {

struct LineFit {
  double a = 0.0, b = 0.0;        // slope, intercept
  double r2 = 0.0;                // 1 - SS_res / SS_tot (1 when every point lies on the line)
  double a_se = 0.0, b_se = 0.0;  // standard errors (0 with two points)
  int n = 0;
  bool ok = false;  // false with fewer than two points or all x equal
};

// Ordinary least squares through (x[k], y[k]); w (optional, same size) are weights 1/sigma^2.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& w = {});

struct PowerFit {
  double alpha = 0.0;  // v at G = 1 (units of v)
  double beta = 0.0;   // exponent beyond 1/2: v = alpha G^(beta + 0.5)
  double r2 = 0.0;     // of the log-log line
  // standard errors from the log-log line's (0 with two points): beta's is the slope's, alpha's
  // alpha times the intercept's (first order)
  double alpha_se = 0.0, beta_se = 0.0;
  bool ok = false;
};

// Fit v = alpha G^(beta + 0.5) by least squares on ln v = ln alpha + (beta + 0.5) ln G.
// Points with G <= 0 or v <= 0 are left out.
PowerFit fit_power_law(const std::vector<double>& G, const std::vector<double>& v);

// Eq. 5: F = a (v_m / alpha)^2 G^(-2 beta).
double eq5_force(double a, double alpha, double beta, double v_m, double G);

}  // namespace sg::study
