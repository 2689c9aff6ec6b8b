// Direct shear scenario, physics over several seeds (label heavy: about a minute of one core, run
// by the release suite, left out of the sanitizer one): sheared at the same lid stress, a dense
// packing has the higher peak strength and dilates, a loose one contracts, and both end at one
// residual stress ratio.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/shear_box.hpp"

namespace sg {
namespace {

// Three seeds, each a dense and a loose packing of ~650 beads (10 x 6 mean diameters, 9 deep)
// sheared at 5 kPa to 45 % of the box. The tolerances come from a scan of six seeds of this case
// (2026-12-24, seeds 1-6, one thread each): peak shear stress dense 6,360-7,793 Pa, loose
// 3,020-3,764 Pa (dense / loose 1.8-2.6 in every seed); dilation dense +0.42 to +0.64 mm, loose
// -0.44 to -0.81 mm; residual stress ratio dense 0.576 +- 0.062, loose 0.593 +- 0.046 (mean +-
// sd), their difference per seed -0.017 with a standard deviation of 0.078.
// The peak stress ratios are printed, not asserted: the shear plane's normal stress differs
// between the packings (the box walls pull a dilating packing down and hold a contracting one
// up by friction), and in this box the ratios agree, 0.692 +- 0.035 dense and 0.691 +- 0.066
// loose over the scan (a loose packing's "peak" is the largest excursion of a noisy curve).
// The residual difference's tolerance is fixed from the scan (3 sd / sqrt(3) = 0.135), not from
// this run's scatter, so a noisier run fails rather than passes; the scatter itself must stay
// within 2.5 times the scan's (for three samples a chance excess has probability 0.2 %).
TEST(DirectShear, DenseIsStrongerAndBothEndAtOneResidualOverSeeds) {
  constexpr double kScanSd = 0.078;
  constexpr int kSeeds = 3;
  std::vector<double> d_res;
  double ratio = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const testing::Packings p = testing::shear_both("9.3 mm", seed);
    ASSERT_TRUE(p.completed) << "seed " << seed;
    std::printf(
        "seed %d: peak dense %.0f Pa (tau/sigma %.3f), loose %.0f Pa (%.3f); residual tau/sigma "
        "dense %.3f, loose %.3f; dilation dense %+.3f mm, loose %+.3f mm\n",
        seed, p.peak_d, p.mu_peak_d, p.peak_l, p.mu_peak_l, p.mu_res_d, p.mu_res_l, p.dil_d * 1e3,
        p.dil_l * 1e3);
    EXPECT_GT(p.peak_d, 1.3 * p.peak_l) << "seed " << seed;
    EXPECT_GT(p.dil_d, 0.2e-3) << "seed " << seed;   // dense dilates (by more than 0.13 d)
    EXPECT_LT(p.dil_l, -0.2e-3) << "seed " << seed;  // loose contracts
    for (double mu : {p.mu_res_d, p.mu_res_l}) {     // tan 22 to 39 degrees
      EXPECT_GT(mu, 0.4) << "seed " << seed;
      EXPECT_LT(mu, 0.8) << "seed " << seed;
    }
    d_res.push_back(p.mu_res_d - p.mu_res_l);
    ratio += p.peak_d / p.peak_l / kSeeds;
  }
  double mean = 0.0, var = 0.0;
  for (double x : d_res) mean += x / kSeeds;
  for (double x : d_res) var += (x - mean) * (x - mean) / (kSeeds - 1);
  std::printf("peak dense / loose %.2f; residual difference %.3f (sd %.3f over seeds)\n", ratio,
              mean, std::sqrt(var));
  EXPECT_GT(ratio, 1.6);
  EXPECT_LT(std::fabs(mean), 3.0 * kScanSd / std::sqrt(kSeeds));
  EXPECT_LT(std::sqrt(var), 2.5 * kScanSd);
}

}  // namespace
}  // namespace sg
