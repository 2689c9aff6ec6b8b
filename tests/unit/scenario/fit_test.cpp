// The analyses' fits on synthetic data with exact answers: the heap's flank
// lines (angle of repose, Fig. 4b of the reference), and Eq. 2 of the reference with the steady
// 20-80 % rate on synthetic discharge curves.
#include "sandglass/scenario/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sandglass/scenario/hourglass.hpp"
#include "sandglass/scenario/repose.hpp"

namespace sg::scenario {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A heap with flanks of 25 (left) and 35 degrees (right), apex at x = 2 mm, z = 10 mm: one
// surface particle top per bin centre and buried ones below, which must not count.
struct Heap {
  std::vector<double> x, top;
  HeapProfileDef def;
};
Heap synthetic_heap(double left_deg, double right_deg) {
  Heap h;
  h.def.x_min = -15e-3;
  h.def.x_max = 15e-3;
  h.def.bin_width = 1e-3;  // 30 bins, centres at -14.5 .. 14.5 mm
  h.def.apex_margin = 1.6e-3;
  const double xa = 2.5e-3, za = 10e-3;
  for (int b = 0; b < 30; ++b) {
    const double xc = -14.5e-3 + b * 1e-3;
    const double z = xc < xa ? za - (xa - xc) * std::tan(left_deg * kDeg)
                             : za - (xc - xa) * std::tan(right_deg * kDeg);
    h.x.push_back(xc);
    h.top.push_back(z);
    for (int k = 1; k <= 3; ++k) {  // buried particles, off-centre in the bin
      h.x.push_back(xc + 0.3e-3 * (k - 2));
      h.top.push_back(z - 1e-3 * k);
    }
  }
  return h;
}

TEST(FitHeap, FlankAnglesOfASyntheticHeapAreExact) {
  Heap h = synthetic_heap(25.0, 35.0);
  const HeapFit f = fit_heap(h.x, h.top, h.def);
  ASSERT_EQ(f.bins.size(), 30u);
  EXPECT_NEAR(f.x_apex, 2.5e-3, 1e-12);
  EXPECT_NEAR(f.z_apex, 10e-3, 1e-12);
  EXPECT_NEAR(f.angle_left_deg, 25.0, 1e-9);
  EXPECT_NEAR(f.angle_right_deg, 35.0, 1e-9);
  EXPECT_NEAR(f.angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(f.left.r2, 1.0, 1e-12);
  // bins within 1.6 mm of the apex (the apex and one on each side) are left out
  int apex = 0, left = 0, right = 0;
  for (const HeapBin& b : f.bins) {
    apex += b.use == BinUse::apex;
    left += b.use == BinUse::left;
    right += b.use == BinUse::right;
  }
  EXPECT_EQ(apex, 3);
  EXPECT_EQ(left, 16);
  EXPECT_EQ(right, 11);
}

TEST(FitHeap, BinsNearTheWallsAreLeftOut) {
  Heap h = synthetic_heap(30.0, 30.0);
  // vertical walls at x = +-15 mm: the particles against them are held up (raised by 3 mm)
  for (size_t i = 0; i < h.x.size(); ++i)
    if (std::fabs(h.x[i]) > 13.0e-3) h.top[i] += 3e-3;
  const HeapFit raw = fit_heap(h.x, h.top, h.def);
  EXPECT_GT(std::fabs(raw.angle_left_deg - 30.0), 1.0);  // spoiled without margins
  h.def.outline = {{-15e-3, -20e-3}, {15e-3, -20e-3}, {15e-3, 20e-3}, {-15e-3, 20e-3}};
  h.def.wall_margin = 2.1e-3;  // leaves out the two bins next to each wall
  const HeapFit f = fit_heap(h.x, h.top, h.def);
  EXPECT_NEAR(f.angle_left_deg, 30.0, 1e-9);
  EXPECT_NEAR(f.angle_right_deg, 30.0, 1e-9);
  EXPECT_EQ(f.bins.front().use, BinUse::wall);
  EXPECT_EQ(f.bins[1].use, BinUse::wall);
  EXPECT_EQ(f.bins[2].use, BinUse::left);
}

TEST(FitHeap, TooFewBinsGiveNaN) {
  Heap h = synthetic_heap(30.0, 30.0);
  h.def.apex_margin = 100e-3;  // everything is apex
  const HeapFit f = fit_heap(h.x, h.top, h.def);
  EXPECT_TRUE(std::isnan(f.angle_deg));
  EXPECT_TRUE(std::isnan(fit_heap({}, {}, h.def).angle_deg));
}

TEST(HourglassFlow, TimeOfNinetyDegreesIsMidFlipForSymmetricProfiles) {
  for (motion::Profile pr :
       {motion::Profile::smootherstep, motion::Profile::cycloidal, motion::Profile::smoothstep})
    EXPECT_NEAR(hourglass::time_of_angle(pr, 0.3, 0.4, std::numbers::pi, 0.5 * std::numbers::pi),
                0.35, 1e-12);
  // 90 of 270 degrees: a third of the smootherstep, u = 0.4063... (10u^3 - 15u^4 + 6u^5 = 1/3)
  const double t = hourglass::time_of_angle(motion::Profile::smootherstep, 0.0, 1.0,
                                            1.5 * std::numbers::pi, 0.5 * std::numbers::pi);
  EXPECT_NEAR(10 * t * t * t - 15 * t * t * t * t + 6 * t * t * t * t * t, 1.0 / 3.0, 1e-12);
}

// Upper mass M until ts, then falling at q g/s to zero (sampled every dt), then flat.
hourglass::FlowInput linear_discharge(double M, double q, double ts, double dt, double t_end) {
  hourglass::FlowInput in;
  for (int i = 0; i * dt <= t_end + 1e-12; ++i) {
    const double t = i * dt;
    in.t.push_back(t);
    in.upper_g.push_back(std::clamp(M - q * (t - ts), 0.0, M));
  }
  in.total_mass_g = M;
  in.tolerance_g = 1e-3;
  return in;
}

TEST(HourglassFlow, Eq2AndSteadyRateOnALinearDischarge) {
  // 6.72 g at 16.8 g/s from ts = 0.2 s: empty at 0.6 s exactly (a sample time)
  hourglass::FlowInput in = linear_discharge(6.72, 16.8, 0.2, 0.002, 1.0);
  in.flip_start = 0.1;
  in.t0 = 0.15;
  const hourglass::FlowResult r = hourglass::analyze_flow(in);
  EXPECT_NEAR(r.te, 0.6, 1e-9);
  EXPECT_NEAR(r.rate_g_per_s, 6.72 / (0.6 - 0.15), 1e-6);  // Eq. 2 with t0, not the flow start
  EXPECT_NEAR(r.steady_rate_g_per_s, 16.8, 1e-9);
  EXPECT_NEAR(r.steady_r2, 1.0, 1e-12);
  EXPECT_NEAR(r.discharged_fraction, 1.0, 1e-12);
  EXPECT_TRUE(r.emptied);
}

TEST(HourglassFlow, StoppedFlowReportsTheStopAndTheFraction) {
  // flows at 10 g/s from 0.2 s, stops (jams) at 0.5 s with 3.72 of 6.72 g left
  hourglass::FlowInput in = linear_discharge(6.72, 10.0, 0.2, 0.001, 1.2);
  for (size_t i = 0; i < in.t.size(); ++i)
    if (in.t[i] > 0.5) in.upper_g[i] = 3.72;
  in.flip_start = 0.1;
  in.t0 = 0.15;
  const hourglass::FlowResult r = hourglass::analyze_flow(in);
  EXPECT_NEAR(r.te, 0.5, 1e-9);
  EXPECT_NEAR(r.rate_g_per_s, 3.0 / 0.35, 1e-6);  // the mass that flowed, not the total
  EXPECT_NEAR(r.discharged_fraction, 3.0 / 6.72, 1e-12);
  EXPECT_NEAR(r.steady_rate_g_per_s, 10.0, 1e-9);
  EXPECT_FALSE(r.emptied);
}

TEST(HourglassFlow, AcceleratingDischargeIsNotSteady) {
  // upper = M - a (t - ts)^2: the 20-80 % line has R^2 < 1 and its slope is the mean rate there
  hourglass::FlowInput in;
  const double M = 4.0, a = 25.0, ts = 0.1;  // empty at ts + 0.4 s
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 1e-3;
    in.t.push_back(t);
    in.upper_g.push_back(std::clamp(M - a * std::pow(std::max(t - ts, 0.0), 2), 0.0, M));
  }
  in.total_mass_g = M;
  in.tolerance_g = 1e-4;
  const hourglass::FlowResult r = hourglass::analyze_flow(in);
  EXPECT_NEAR(r.te, 0.5, 1e-3 + 1e-9);
  EXPECT_LT(r.steady_r2, 0.999);
  EXPECT_GT(r.steady_r2, 0.95);
  // the chord slope between 20 % and 80 %: (0.6 M) / (sqrt(0.8 M / a) - sqrt(0.2 M / a))
  EXPECT_NEAR(r.steady_rate_g_per_s, 0.6 * M / (std::sqrt(0.8 * M / a) - std::sqrt(0.2 * M / a)),
              0.5);
}

// The production repose analysis (analyse_repose) on a cone of known angle: beads whose tops lie
// on z = H - rho tan(theta), one at each 1 mm bin centre along the x and y axes and two buried
// below each, with flanks of 30 degrees on x (apex at the origin) and 30 degrees on y. Both views
// give both flanks at 30 degrees to 1e-9, the mean too; the heap height is the highest bin's
// surface, H - 0.5 mm tan 30 (the bins' centres are 0.5 mm either side of the apex).
TEST(ReposeAnalysis, AConeOfKnownAngleGivesItsAngle) {
  const double H = 10e-3, th = 30.0 * std::numbers::pi / 180.0, r = 0.3e-3;
  State st;
  auto bead = [&](double x, double y, double top) {
    st.particles.add(0, r, 2500.0, {x, y, top - r}, {}, {});
  };
  for (int b = 0; b < 40; ++b) {
    const double c = -19.5e-3 + b * 1e-3;
    const double top = H - std::fabs(c) * std::tan(th);
    if (top <= 0.0) continue;
    for (int k = 0; k < 3; ++k) {  // the surface bead, two buried below it
      bead(c, 0.0, top - k * 2.0 * r);
      bead(0.0, c, top - k * 2.0 * r);
    }
  }
  const caseio::Reader rd("cone.yaml");
  const YAML::Node a = YAML::Load(
      "{type: repose, extent: 20 mm, bin_width: 1 mm, apex_margin: 1.6 mm, toe_fraction: 0.15}");
  const ScenarioResults res = analyse_repose(rd, a, st, 1e-3, "");
  for (const char* k : {"angle_of_repose_left_deg", "angle_of_repose_right_deg",
                        "angle_of_repose_front_deg", "angle_of_repose_back_deg",
                        "angle_of_repose_deg"})
    EXPECT_NEAR(res.get(k), 30.0, 1e-9) << k;
  EXPECT_NEAR(res.get("heap_height_mm"), (H - 0.5e-3 * std::tan(th)) * 1e3, 1e-9);
  EXPECT_TRUE(res.warnings.empty());
  // a steeper cone reads steeper: the analysis follows the heap, not a constant
  State st2;
  for (int b = 0; b < 40; ++b) {
    const double c = -19.5e-3 + b * 1e-3;
    const double top = H - std::fabs(c) * std::tan(40.0 * std::numbers::pi / 180.0);
    if (top <= 0.0) continue;
    st2.particles.add(0, r, 2500.0, {c, 0.0, top - r}, {}, {});
    st2.particles.add(0, r, 2500.0, {0.0, c, top - r}, {}, {});
  }
  EXPECT_NEAR(analyse_repose(rd, a, st2, 1e-3, "").get("angle_of_repose_deg"), 40.0, 1e-9);
}

}  // namespace
}  // namespace sg::scenario
