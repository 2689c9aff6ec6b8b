// Weighted least squares on data with exact answers: the line (slope, intercept, R^2 and the
// standard errors of known scatter) and the polynomial of degree 0 to 2 with its covariance (the
// laws study's response surface).
#include "sandglass/core/least_squares.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace sg {
namespace {

TEST(LeastSquares, LineThroughExactPoints) {
  const LineFit f = fit_line({-1.0, 0.0, 2.0, 5.0}, {-1.0, 2.0, 8.0, 17.0});  // y = 2 + 3x
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.slope, 3.0, 1e-12);  // exact data: rounding only
  EXPECT_NEAR(f.intercept, 2.0, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_NEAR(f.slope_se, 0.0, 1e-7);
  EXPECT_EQ(f.n, 4u);
}

TEST(LeastSquares, LineR2AndStandardErrorsOfKnownScatter) {
  // y = x + e with e = +1, -1, -1, +1 at x = 0..3; e is orthogonal to 1 and to x, so the fit is
  // slope 1, intercept 0, with SS_res = 4 and SS_tot = 9
  const LineFit f = fit_line({0, 1, 2, 3}, {1, 0, 1, 4});
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.slope, 1.0, 1e-12);
  EXPECT_NEAR(f.intercept, 0.0, 1e-12);
  EXPECT_NEAR(f.r2, 1.0 - 4.0 / 9.0, 1e-12);
  // s^2 = 4 / 2 = 2; Sxx = 5: se(a) = sqrt(2/5); se(b) = sqrt(2 (1/4 + 2.25/5))
  EXPECT_NEAR(f.slope_se, std::sqrt(0.4), 1e-12);
  EXPECT_NEAR(f.intercept_se, std::sqrt(2.0 * (0.25 + 0.45)), 1e-12);
  // x = 0 1 2, y = 0 2 1: slope 1/2, intercept 1/2, residuals -1/2 1 -1/2, R^2 = 1 - 1.5/2
  const LineFit g = fit_line({0.0, 1.0, 2.0}, {0.0, 2.0, 1.0});
  EXPECT_NEAR(g.slope, 0.5, 1e-12);
  EXPECT_NEAR(g.intercept, 0.5, 1e-12);
  EXPECT_NEAR(g.r2, 0.25, 1e-12);
}

TEST(LeastSquares, WeightsPullTheLineToTheHeavyPoints) {
  // two points of weight 1 on y = x and two of weight 3 on y = x + 1 at the same x = 0 and 2:
  // at each x the weighted mean is y = x + 3/4, so the line is slope 1, intercept 0.75
  const LineFit f = fit_line({0, 2, 0, 2}, {0, 2, 1, 3}, {1, 1, 3, 3});
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.slope, 1.0, 1e-12);
  EXPECT_NEAR(f.intercept, 0.75, 1e-12);
}

TEST(LeastSquares, TooFewPointsOrNoSpreadIsNotOk) {
  EXPECT_FALSE(fit_line({1.0}, {2.0}).ok);
  EXPECT_TRUE(std::isnan(fit_line({1.0}, {2.0}).slope));
  EXPECT_FALSE(fit_line({1.0, 1.0}, {2.0, 3.0}).ok);  // all x equal
  EXPECT_TRUE(std::isnan(fit_line({1.0, 1.0}, {2.0, 3.0}).slope));
  EXPECT_FALSE(fit_poly({0.0, 1.0}, {1.0, 2.0}, {}, 2).ok);            // 2 points, 3 coefficients
  EXPECT_FALSE(fit_poly({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}, {}, 2).ok);  // 2 distinct x
}

TEST(LeastSquares, ParabolaThroughExactPoints) {
  // y = 1 - 2 x + 0.5 x^2 at x = -1, 0.5, 2, 4 (uneven, off centre): exact, chi^2 = 0
  const std::vector<double> x{-1.0, 0.5, 2.0, 4.0};
  std::vector<double> y;
  for (double v : x) y.push_back(1.0 - 2.0 * v + 0.5 * v * v);
  const PolyFit p = fit_poly(x, y, {}, 2);
  ASSERT_TRUE(p.ok);
  for (double v : {-2.0, 0.0, 1.3, 5.0}) EXPECT_NEAR(p.at(v), 1.0 - 2.0 * v + 0.5 * v * v, 1e-12);
  EXPECT_NEAR(p.chi2, 0.0, 1e-20);
}

TEST(LeastSquares, CovarianceOfKnownErrors) {
  // a line through two points of error s interpolates them: its error at each point is s, and
  // midway between them (the mean of two independent values) s / sqrt(2)
  const double s = 0.3, w = 1.0 / (s * s);
  const PolyFit l = fit_poly({1.0, 3.0}, {5.0, 2.0}, {w, w}, 1);
  ASSERT_TRUE(l.ok);
  EXPECT_NEAR(l.se(1.0), s, 1e-12);
  EXPECT_NEAR(l.se(3.0), s, 1e-12);
  EXPECT_NEAR(l.se(2.0), s / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(l.at(2.0), 3.5, 1e-12);
  // extrapolated to x = 5: y = 2 y(3) - y(1), error s sqrt(5)
  EXPECT_NEAR(l.se(5.0), s * std::sqrt(5.0), 1e-12);
  // a parabola through three points of errors s1, s2, s3 interpolates them too: its error at
  // each point is that point's
  const PolyFit q =
      fit_poly({0.0, 1.0, 4.0}, {1.0, 0.0, 2.0}, {1.0 / 0.01, 1.0 / 0.04, 1.0 / 0.09}, 2);
  ASSERT_TRUE(q.ok);
  EXPECT_NEAR(q.se(0.0), 0.1, 1e-12);
  EXPECT_NEAR(q.se(1.0), 0.2, 1e-12);
  EXPECT_NEAR(q.se(4.0), 0.3, 1e-12);
  // degree 0 of n points of error s: the weighted mean, error s / sqrt(n)
  const PolyFit c = fit_poly({0.0, 1.0, 2.0, 3.0}, {1.0, 2.0, 3.0, 2.0}, {w, w, w, w}, 0);
  ASSERT_TRUE(c.ok);
  EXPECT_NEAR(c.at(7.0), 2.0, 1e-12);
  EXPECT_NEAR(c.se(7.0), s / 2.0, 1e-12);
  EXPECT_NEAR(c.chi2, 2.0 * w, 1e-9);  // residuals -1, 0, 1, 0
}

}  // namespace
}  // namespace sg
