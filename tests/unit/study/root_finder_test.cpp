// The calibration root finder on synthetic monotone functions, with and without scatter: it
// converges to the known root within the tolerance it was given, says when the target lies
// outside the range, replicates seeds where the noise makes a decision uncertain, and stops at
// its run budget with a flagged estimate.
#include "sandglass/study/root_finder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "support/synthetic_hourglass.hpp"

namespace sg::study {
namespace {

using Fn = std::function<double(double x, int seed)>;

FinderResult solve(RootFinder& rf, const Fn& f, int* evaluations = nullptr) {
  int n = 0;
  for (int guard = 0; !rf.done() && guard < 1000; ++guard)
    for (const FinderRequest& q : rf.requests()) {
      rf.add(q, f(q.x, q.seed));
      ++n;
    }
  if (evaluations) *evaluations = n;
  return rf.result();
}

FinderConfig config(double target, double rel_tol, double lo = 0.015, double hi = 1.0) {
  FinderConfig c;
  c.target = target;
  c.tolerance = rel_tol * target;
  c.x_lo = lo;
  c.x_hi = hi;
  c.max_runs = 12;
  c.replicates = 1;
  c.max_seeds = 3;
  return c;
}

TEST(RootFinder, ConvergesOnTheSyntheticHourglassWithoutNoise) {
  test::SyntheticHourglass s;
  for (double G : {0.063, 0.38, 1.0}) {
    RootFinder rf(config(s.law(G), 0.01));
    int n = 0;
    const FinderResult r = solve(
        rf, [&](double x, int seed) { return s.rate(G, x, seed); }, &n);
    ASSERT_EQ(r.status, FinderStatus::converged) << r.message;
    // |v - target| <= 1 % means |ln f - ln f*| <= ln(1.01) / 0.3 = 3.3 %
    EXPECT_NEAR(r.x / s.f_star(G), 1.0, 0.034) << "G = " << G;
    EXPECT_NEAR(r.value / s.law(G), 1.0, 0.01);
    EXPECT_LE(n, 8);  // two ends plus a few Illinois steps on a smooth function
  }
}

TEST(RootFinder, IllinoisDoesNotStallOnAStronglyCurvedFunction) {
  // v = exp(-20 x) on [0, 1] (linear search): plain regula falsi keeps one end for ever
  FinderConfig c = config(std::exp(-20.0 * 0.7), 1e-4, 0.0, 1.0);
  c.log_space = false;
  c.max_runs = 40;
  RootFinder rf(c);
  int n = 0;
  const FinderResult r = solve(
      rf, [](double x, int) { return std::exp(-20.0 * x); }, &n);
  ASSERT_EQ(r.status, FinderStatus::converged) << r.message;
  EXPECT_NEAR(r.x, 0.7, 1e-4 / 20.0 * 1.01);  // |dv/v| <= 1e-4 -> |dx| <= 5e-6
  EXPECT_LE(n, 20);
}

TEST(RootFinder, ConvergesThroughNoiseWithReplicates) {
  // 3 % scatter against a 4 % tolerance: accepted values are replicated (2 seeds), and the
  // calibrated fraction must lie within the tolerance band plus its own stated uncertainty
  test::SyntheticHourglass s;
  s.noise = 0.03;
  int converged = 0;
  for (double G : {0.063, 0.17, 0.38, 0.5, 0.75, 1.0}) {
    FinderConfig c = config(s.law(G), 0.04);
    c.replicates = 2;
    c.max_runs = 14;
    RootFinder rf(c);
    const FinderResult r = solve(rf, [&](double x, int seed) { return s.rate(G, x, seed); });
    if (r.status != FinderStatus::converged) {
      // the target is inside the range and no run fails: the only other way out is the budget
      EXPECT_EQ(r.status, FinderStatus::max_runs) << "G = " << G << ": " << r.message;
      EXPECT_NE(r.message.find("stopped after 14 runs"), std::string::npos) << r.message;
      continue;
    }
    ++converged;
    // the mean of two seeds met the target within 4 %, the noise adds at most 3 %: ln f within
    // (0.04 + 0.03) / 0.3 of ln f*, and the stated uncertainty is positive
    EXPECT_NEAR(std::log(r.x / s.f_star(G)), 0.0, 0.07 / 0.3 + 1e-9) << "G = " << G;
    EXPECT_GT(r.x_unc, 0.0);
    EXPECT_GT(r.value_sem, 0.0);
    int seeds = 0;
    for (const FinderPoint& p : rf.points())
      if (p.x == r.x) seeds = static_cast<int>(p.values.size());
    EXPECT_GE(seeds, 2);
  }
  EXPECT_GE(converged, 5);  // with 14 runs allowed, at most one level may end at the budget
}

TEST(RootFinder, AMatchAtAnEndOfTheRangeOnAPlateauSpansThePlateau) {
  // flat at 1 % above the target up to x = 3, then a cliff (the hourglass's jam): the lower end
  // matches, and so does the range's middle (0.67 in ln x): the uncertainty is that span as a
  // uniform spread, in ln x
  const double T = 10.0;
  RootFinder rf(config(T, 0.05, 0.015, 30.0));
  int n = 0;
  const FinderResult r = solve(rf, [](double x, int) { return x < 3.0 ? 10.1 : 0.5; }, &n);
  ASSERT_EQ(r.status, FinderStatus::converged) << r.message;
  EXPECT_EQ(r.x, 0.015);
  EXPECT_EQ(n, 3);  // two ends and the middle
  EXPECT_NE(r.message.find("hardly depends"), std::string::npos) << r.message;
  // the middle sqrt(0.015 x 30) = 0.670820..., run at six significant digits
  const double span = std::log(0.67082 / 0.015);
  EXPECT_NEAR(r.x_unc, 0.015 * span / std::sqrt(3.0), 1e-12);
}

TEST(RootFinder, AMatchAtAnEndOffThePlateauCarriesTheToleranceBand) {
  // the middle no longer matches: the uncertainty is the tolerance band (uniform, tol / sqrt 3)
  // over the secant from the end to the middle
  const double T = 10.0;
  RootFinder rf(config(T, 0.05, 0.015, 30.0));
  const auto f = [](double x, int) { return 10.1 - 2.0 * std::log(x / 0.015); };
  const FinderResult r = solve(rf, f);
  ASSERT_EQ(r.status, FinderStatus::converged) << r.message;
  EXPECT_EQ(r.x, 0.015);
  // secant = the function's slope in ln x, -2
  EXPECT_NEAR(r.x_unc, 0.015 * (0.05 * T / std::sqrt(3.0)) / 2.0, 1e-6);
}

TEST(RootFinder, ReportsATargetAboveTheRangeAsUnreachable) {
  test::SyntheticHourglass s;
  // at the lowest adhesion the rate is law * (f*/0.015)^0.3 ~ 2 law: ask for 3 law
  RootFinder rf(config(3.0 * s.law(0.38), 0.05));
  const FinderResult r = solve(rf, [&](double x, int seed) { return s.rate(0.38, x, seed); });
  EXPECT_EQ(r.status, FinderStatus::unreachable);
  EXPECT_NE(r.message.find("not reachable in the range"), std::string::npos) << r.message;
}

TEST(RootFinder, ReportsATargetBelowTheRangeAsUnreachable) {
  test::SyntheticHourglass s;
  RootFinder rf(config(0.3 * s.law(1.0), 0.05));  // f would have to exceed 1
  const FinderResult r = solve(rf, [&](double x, int seed) { return s.rate(1.0, x, seed); });
  EXPECT_EQ(r.status, FinderStatus::unreachable) << r.message;
}

TEST(RootFinder, NoisyEndNearTheTargetIsReplicatedBeforeBeingCalledUnreachable) {
  // the target sits 6 % above the value at the upper end, 4 % tolerance: the finder replicates
  // the near end (the gap is within tolerance + noise) before deciding
  test::SyntheticHourglass s;
  s.noise = 0.03;
  const double at_hi = s.rate(1.0, 1.0, 0);
  RootFinder rf(config(at_hi * 0.94, 0.04));
  const FinderResult r = solve(rf, [&](double x, int seed) { return s.rate(1.0, x, seed); });
  int seeds_hi = 0;
  for (const FinderPoint& p : rf.points())
    if (p.x == 1.0) seeds_hi = static_cast<int>(p.values.size());
  EXPECT_GE(seeds_hi, 2);
  // the replicates at the upper end come out lower (2.5 % and 4.8 % above the target, against
  // 6.4 % for the first seed), but the mean still misses it by more than the 4 % tolerance:
  // called unreachable (f would have to exceed 1)
  EXPECT_EQ(r.status, FinderStatus::unreachable) << r.message;
  EXPECT_NE(r.message.find("not reachable in the range"), std::string::npos) << r.message;
}

TEST(RootFinder, StopsAtTheRunBudgetWithAFlaggedEstimate) {
  test::SyntheticHourglass s;
  FinderConfig c = config(s.law(0.5), 1e-6);
  c.max_runs = 4;
  RootFinder rf(c);
  int n = 0;
  const FinderResult r = solve(
      rf, [&](double x, int seed) { return s.rate(0.5, x, seed); }, &n);
  EXPECT_EQ(r.status, FinderStatus::max_runs);
  EXPECT_EQ(n, 4);
  EXPECT_GT(r.x_unc, 0.0);           // half the bracket at least
  EXPECT_TRUE(std::isnan(r.value));  // an interpolated root: no run at x
  EXPECT_NEAR(std::log(r.x / s.f_star(0.5)), 0.0, 0.3);
}

TEST(RootFinder, AFailedRunFailsTheLevelWithItsReason) {
  RootFinder rf(config(10.0, 0.05));
  const auto q = rf.requests();
  ASSERT_EQ(q.size(), 2u);
  rf.add(q[0], 20.0);
  rf.add(q[1], std::nullopt, "overlap guard");
  EXPECT_EQ(rf.result().status, FinderStatus::failed);
  EXPECT_NE(rf.result().message.find("overlap guard"), std::string::npos);
}

// A rate that falls with the parameter and jams (no rate at all) from x = 4 on: v = 10 / (1 + x)
// below it. A jam is below any target: the bracket is halved towards it, never interpolated
// with a made-up rate, and the jammed points are not averaged.
FinderResult solve_with_jams(RootFinder& rf, double x_jam, int* jams = nullptr) {
  int n_jam = 0;
  for (int guard = 0; !rf.done() && guard < 1000; ++guard)
    for (const FinderRequest& q : rf.requests()) {
      if (q.x >= x_jam) {
        rf.add_jam(q);
        ++n_jam;
      } else {
        rf.add(q, 10.0 / (1.0 + q.x));
      }
    }
  if (jams) *jams = n_jam;
  return rf.result();
}

TEST(RootFinder, AJamIsBelowTheTargetAndIsNeverAveraged) {
  // target 2.5: the root x = 3 lies below the jam at 4; the range's top end [0.1, 10] jams
  FinderConfig c = config(2.5, 0.01, 0.1, 10.0);
  c.max_runs = 20;
  RootFinder rf(c);
  int jams = 0;
  const FinderResult r = solve_with_jams(rf, 4.0, &jams);
  ASSERT_EQ(r.status, FinderStatus::converged) << r.message;
  EXPECT_GE(jams, 1);
  EXPECT_NEAR(10.0 / (1.0 + r.x), 2.5, 0.025 + 1e-12);  // within the tolerance
  EXPECT_NEAR(r.value, 10.0 / (1.0 + r.x), 1e-12);       // the mean of flowing runs only
  for (const FinderPoint& p : rf.points()) {
    if (p.x >= 4.0) {
      EXPECT_GE(p.jammed, 1) << p.x;
      EXPECT_TRUE(p.values.empty()) << p.x;  // no rate stands in for a jam
    } else {
      EXPECT_EQ(p.jammed, 0) << p.x;
    }
  }
}

TEST(RootFinder, ATargetPastTheJamStopsAtTheJamsEdge) {
  // target 1.0 needs x = 9, but the flow jams from 4 on (where v = 2): no root; the bracket
  // closes on the jam's edge and the finder stops at its budget there, flagged
  FinderConfig c = config(1.0, 0.01, 0.1, 10.0);
  c.max_runs = 14;
  RootFinder rf(c);
  const FinderResult r = solve_with_jams(rf, 4.0);
  EXPECT_EQ(r.status, FinderStatus::max_runs) << r.message;
  EXPECT_NEAR(r.x, 4.0, 0.2) << r.message;
  EXPECT_TRUE(std::isnan(r.value));  // an interpolated root: no run there
}

TEST(RootFinder, BothEndsJammedIsUnreachableAndSaysSo) {
  FinderConfig c = config(2.5, 0.01, 5.0, 10.0);
  RootFinder rf(c);
  const FinderResult r = solve_with_jams(rf, 4.0);
  EXPECT_EQ(r.status, FinderStatus::unreachable);
  EXPECT_NE(r.message.find("a jam"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace sg::study
