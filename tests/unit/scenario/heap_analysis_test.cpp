// The heap scenarios' analyses on constructed states with exact answers: the side-view line fit
// (fit_heap, the one angle-of-repose fit of the hourglass and the repose) on synthetic heaps, and
// the mould content (strike-off at the rim by spherical caps) on packings of known packing
// fraction.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/scenario/fit.hpp"
#include "sandglass/scenario/min_bulk_density.hpp"
#include "sandglass/scenario/repose.hpp"

namespace sg::scenario {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The repose's use of the one heap fit: particles seen along axis, [lo, hi] in `bins` bins,
// a flank fitted from 2 bins.
HeapFit side_fit(const std::vector<Vec3>& centres, const std::vector<double>& radii, Vec3 axis,
                 double lo, double hi, size_t bins, HeapProfileDef def) {
  def.x_min = lo, def.x_max = hi, def.bins = bins, def.min_bins = 2;
  std::vector<double> x, top;
  side_view(centres, radii, axis, {0, 0, 1}, x, top);
  return fit_heap(x, top, def);
}

// A heap of spheres: a column of spheres stacked under every surface point of a triangular
// profile with flank angles aL and aR (apex at x = xa, height ha); the surface is the top sphere.
struct SyntheticHeap {
  std::vector<Vec3> x;
  std::vector<double> r;
};
SyntheticHeap triangle_heap(double aL_deg, double aR_deg, double xa, double ha, double lo,
                            double hi, double bin, double rad, double y_spread) {
  SyntheticHeap h;
  const double tl = std::tan(aL_deg * kPi / 180.0), tr = std::tan(aR_deg * kPi / 180.0);
  for (double xc = lo + 0.5 * bin; xc < hi; xc += bin) {
    const double top = xc <= xa ? ha - tl * (xa - xc) : ha - tr * (xc - xa);
    if (top < rad) continue;
    // the surface sphere at the bin centre, plus buried ones below and beside it in depth
    for (int k = 0; k < 4; ++k) {
      const double y = (k % 2 ? 1 : -1) * y_spread * k;
      const double z = top - rad - 3.0 * rad * k;  // lower ones never reach the surface
      if (z < 0.0) break;
      h.x.push_back({xc, y, z});
      h.r.push_back(rad);
    }
  }
  return h;
}

TEST(HeapAngle, TriangularHeapGivesItsFlankAngles) {
  const double bin = 1e-3;
  const SyntheticHeap h = triangle_heap(30.0, 40.0, 2e-3, 20e-3, -40e-3, 40e-3, bin, 0.3e-3, 2e-3);
  HeapProfileDef o;
  o.apex_margin = 1.5e-3;
  const HeapFit a = side_fit(h.x, h.r, {1, 0, 0}, -40e-3, 40e-3, 80, o);
  ASSERT_TRUE(std::isfinite(a.angle_deg));
  EXPECT_NEAR(a.angle_left_deg, 30.0, 1e-9);
  EXPECT_NEAR(a.angle_right_deg, 40.0, 1e-9);
  EXPECT_NEAR(a.angle_deg, 35.0, 1e-9);
  EXPECT_NEAR(a.left.r2, 1.0, 1e-12);
  EXPECT_NEAR(a.x_apex, 1.5e-3, 1e-12);  // the highest bin: 0.5 mm up the gentler flank
}

TEST(HeapAngle, MarginsNearWallsApexAndToeAreLeftOut) {
  // a 35 degree heap whose surface turns flat within 5 mm of the walls and rounds off near the
  // apex: with the margins the fit sees only the straight flanks and is exact
  const double bin = 0.5e-3, W = 30e-3, t = std::tan(35.0 * kPi / 180.0);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (double xc = -W + 0.5 * bin; xc < W; xc += bin) {
    double top = 25e-3 - t * std::fabs(xc);
    if (std::fabs(xc) < 3e-3) top = 25e-3 - t * 3e-3 + 0.5e-3 * (1 - xc * xc / 9e-6);  // rounded
    if (std::fabs(xc) > W - 5e-3) top = 25e-3 - t * (W - 5e-3) + 4e-3;  // climbs a wall
    x.push_back({xc, 0, top - 0.2e-3});
    r.push_back(0.2e-3);
  }
  HeapProfileDef o;
  o.edge_margin = 5.5e-3;
  o.apex_margin = 3.5e-3;
  o.apex = 0.0;
  const HeapFit a = side_fit(x, r, {1, 0, 0}, -W, W, 120, o);
  EXPECT_NEAR(a.angle_left_deg, 35.0, 1e-9);
  EXPECT_NEAR(a.angle_right_deg, 35.0, 1e-9);
  // without them the wall zones and the rounded apex bias both flanks
  HeapProfileDef none = o;
  none.edge_margin = 0.0, none.apex_margin = 0.0;
  const HeapFit b = side_fit(x, r, {1, 0, 0}, -W, W, 120, none);
  EXPECT_GT(std::fabs(b.angle_left_deg - 35.0), 0.5);
  // a toe height cut: bins below it are not fitted
  HeapProfileDef toe = o;
  toe.min_height = 15e-3;
  const HeapFit c = side_fit(x, r, {1, 0, 0}, -W, W, 120, toe);
  int toes = 0;
  for (const HeapBin& hb : c.bins) {
    if (hb.use == BinUse::left || hb.use == BinUse::right) {
      EXPECT_GE(hb.top, 15e-3);
    }
    toes += hb.use == BinUse::toe;
  }
  EXPECT_GT(toes, 0);
  EXPECT_NEAR(c.angle_left_deg, 35.0, 1e-9);
}

TEST(HeapAngle, ViewAlongAnyHorizontalAxisOfAConeHeap) {
  // a cone of 28 degrees made of a dense layer of surface spheres: the side view along x and
  // along y both see the cone's slope (the silhouette of a cone is its meridian)
  const double t = std::tan(28.0 * kPi / 180.0), rad = 0.1e-3, H = 10e-3, Rb = H / t;
  std::vector<Vec3> x;
  std::vector<double> r;
  for (double px = -Rb; px <= Rb; px += 0.2e-3)
    for (double py = -Rb; py <= Rb; py += 0.2e-3) {
      const double rho = std::sqrt(px * px + py * py);
      if (rho > Rb) continue;
      x.push_back({px, py, H - t * rho - rad});
      r.push_back(rad);
    }
  for (Vec3 axis : {Vec3{1, 0, 0}, Vec3{0, 1, 0}}) {
    HeapProfileDef o;
    o.apex_margin = 1e-3;
    o.min_height = 0.15 * H;
    const HeapFit a = side_fit(x, r, axis, -Rb, Rb, 100, o);
    // bins are 0.376 mm wide and sample the lattice of tops at 0.2 mm: within 0.5 degree
    EXPECT_NEAR(a.angle_left_deg, 28.0, 0.5);
    EXPECT_NEAR(a.angle_right_deg, 28.0, 0.5);
  }
}

// ---------------------------------------------------------------- mould content

TEST(MouldContent, SphereCapFraction) {
  const double r = 2.0;
  EXPECT_EQ(sphere_fraction_below(-2.5, r), 0.0);
  EXPECT_EQ(sphere_fraction_below(2.0, r), 1.0);
  EXPECT_NEAR(sphere_fraction_below(0.0, r), 0.5, 1e-15);
  // numerical integral of pi (r^2 - z^2) dz from -r to s
  for (double s : {-1.7, -0.4, 0.3, 1.2, 1.9}) {
    double v = 0.0;
    const int n = 200000;
    const double dz = (s + r) / n;
    for (int k = 0; k < n; ++k) {
      const double z = -r + (k + 0.5) * dz;
      v += kPi * (r * r - z * z) * dz;
    }
    EXPECT_NEAR(sphere_fraction_below(s, r), v / (4.0 / 3.0 * kPi * r * r * r), 1e-9) << s;
  }
}

Particles column(double d, int n, double z0) {
  Particles p;
  for (int k = 0; k < n; ++k) p.add(0, 0.5 * d, 3827.0, {0, 0, z0 + 0.5 * d + k * d}, {}, {});
  return p;
}

TEST(MouldContent, ColumnOfSpheresInItsTubeIsTwoThirds) {
  // touching spheres stacked in the tube they fit: packing fraction (pi d^3/6)/(pi d^2/4 d) = 2/3
  // exactly, for a rim at any height (each sphere counted with its part below the rim)
  const double d = 1.5e-3;
  const Particles p = column(d, 30, 0.0);
  const Mould m{{0, 0, 0}, 0.5 * d, 10 * d};
  for (double H : {10.0 * d, 10.5 * d}) {
    const MouldContent c = mould_content(p, m, 0.5 * d, 0.0, H);
    EXPECT_NEAR(c.solid_volume / c.volume, 2.0 / 3.0, 1e-12) << H / d;
    EXPECT_NEAR(c.mass / c.volume, 3827.0 * 2.0 / 3.0, 1e-9);
  }
  // a rim through the 11th sphere below its centre: 10 spheres and that sphere's cap
  const double H = 10.37 * d;
  const MouldContent c = mould_content(p, m, 0.5 * d, 0.0, H);
  const double spheres = 10.0 + sphere_fraction_below(H - 10.5 * d, 0.5 * d);
  EXPECT_NEAR(c.solid_volume, spheres * kPi * d * d * d / 6.0, 1e-12 * c.solid_volume);
  EXPECT_EQ(c.particles, 11u);
}

TEST(MouldContent, SimpleCubicLatticeInTheMouldApproachesPiOverSix) {
  // a simple cubic lattice (packing fraction pi/6) filling and overtopping a mould 40.6 spacings
  // across: counted by centre across the radius, the content is pi/6 up to the lattice points a
  // circle of 20.3 spacings catches (Gauss's circle problem: within 1 %)
  const double a = 1e-3;
  Particles p;
  for (int i = -25; i <= 25; ++i)
    for (int j = -25; j <= 25; ++j)
      for (int k = 0; k < 25; ++k) p.add(0, 0.5 * a, 1000.0, {i * a, j * a, (k + 0.5) * a}, {}, {});
  const Mould m{{0, 0, 0}, 20.3 * a, 20 * a};
  const MouldContent c = mould_content(p, m, m.radius, 0.0, m.height);
  EXPECT_NEAR(c.solid_volume / c.volume, kPi / 6.0, 0.01 * kPi / 6.0);
  // exact count: the lattice columns inside the circle times 20 layers
  int cols = 0;
  for (int i = -25; i <= 25; ++i)
    for (int j = -25; j <= 25; ++j)
      cols += (i * i + j * j < 412) ? 1 : 0;  // 20.3^2 = 412.09, no point near the circle
  EXPECT_NEAR(c.solid_volume, cols * 20 * kPi / 6.0 * a * a * a, 1e-12 * c.solid_volume);
  EXPECT_EQ(c.particles, static_cast<size_t>(cols * 20));
}

TEST(MouldContent, AnalysisReportsDensityAndPackingFraction) {
  const double d = 1.5e-3;
  State s;
  s.particles = column(d, 30, 0.0);
  const YAML::Node a = YAML::Load(
      "{type: min_bulk_density, mould: {base: [0, 0, 0], radius: 0.00075, height: 0.015}, "
      "g_level: 0.5, coarse_grain: 6, seed: 3}");
  caseio::Reader rd("analysis.yaml");
  const ScenarioResults r = analyse_min_bulk_density(rd, a, s, 0.123, "");
  EXPECT_NEAR(r.get("packing_fraction"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.get("bulk_density_g_per_cm3"), 3.827 * 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(r.get("total_mass_g"), 123.0, 1e-9);
  EXPECT_EQ(r.get("seed"), 3.0);
  EXPECT_EQ(r.get("g_level"), 0.5);
  EXPECT_EQ(r.get("n_particles"), 30.0);
  // the column stands in the middle: no bead near the wall covers the rim there
  EXPECT_NEAR(r.get("rim_cover_mm"), -15.0, 1e-9);
  ASSERT_EQ(r.warnings.size(), 1u);
}

TEST(MouldContent, AnalysisKeysAreChecked) {
  State s;
  caseio::Reader rd("analysis.yaml");
  try {
    analyse_min_bulk_density(
        rd, YAML::Load("{type: min_bulk_density,\n mould: {radius: -1, height: 1}}"), s, 0.0, "");
    FAIL() << "accepted a negative radius";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "analysis.mould.radius");
    EXPECT_EQ(e.line(), 2);
  }
}

}  // namespace
}  // namespace sg::scenario
