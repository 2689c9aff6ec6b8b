#pragma once
// Least-squares fits of the study: a line y = a x + b with its coefficient of determination
// (Eq. 4 of the reference, F = a G + b), and the power law v = alpha G^(beta + 1/2) of Eq. 3
// fitted as a line in log-log coordinates.
#include <vector>

#include "sandglass/core/least_squares.hpp"

namespace sg::study {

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
