// Direct shear analysis on synthetic data with exact answers: the stresses from the wall forces
// (force / area), the peak and residual strengths, the Mohr-Coulomb line, the inertial number.
#include "sandglass/scenario/shear_analysis.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "sandglass/scenario/direct_shear.hpp"

namespace sg::scenario {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(MohrCoulomb, ExactLineThroughThreeStresses) {
  const double c = 450.0, phi = 28.0 * kPi / 180.0;
  const std::vector<double> sigma{5e3, 10e3, 20e3};
  std::vector<double> tau;
  for (double s : sigma) tau.push_back(c + s * std::tan(phi));
  const MohrCoulomb f = mohr_coulomb_fit(sigma, tau);
  EXPECT_NEAR(f.cohesion, c, 1e-9 * c);
  EXPECT_NEAR(f.friction_angle, phi, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
}

TEST(MohrCoulomb, LeastSquaresOfScatteredPoints) {
  // tau = 100 + 0.5 sigma plus residuals +e, -2e, +e at sigma 1, 2, 3 kPa: zero mean and
  // orthogonal to sigma, so the least-squares line is the exact one
  const double e = 40.0;
  const std::vector<double> sigma{1e3, 2e3, 3e3};
  const std::vector<double> tau{100 + 500 + e, 100 + 1000 - 2 * e, 100 + 1500 + e};
  const MohrCoulomb f = mohr_coulomb_fit(sigma, tau);
  EXPECT_NEAR(f.cohesion, 100.0, 1e-9);
  EXPECT_NEAR(std::tan(f.friction_angle), 0.5, 1e-12);
  // r^2 = 1 - SS_res / SS_tot = 1 - 6e^2 / (0.5^2 * 2e6 + 6e^2)... by its definition
  const double ss_res = 6 * e * e, ss_tot = 0.25 * 2e6 + 6 * e * e;
  EXPECT_NEAR(f.r2, 1.0 - ss_res / ss_tot, 1e-12);
}

TEST(MohrCoulomb, NeedsTwoDistinctStresses) {
  EXPECT_THROW(mohr_coulomb_fit({5e3}, {3e3}), std::invalid_argument);
  EXPECT_THROW(mohr_coulomb_fit({5e3, 5e3}, {3e3, 3.2e3}), std::invalid_argument);
  EXPECT_THROW(mohr_coulomb_fit({5e3, 6e3}, {3e3}), std::invalid_argument);
}

TEST(ShearCurve, StressesAreWallForcesOverTheArea) {
  ShearBoxConstants k;
  k.area = 0.04 * 0.03;
  k.upper_weight = 0.12;
  k.particle_volume = 0.6 * k.area * 0.02;
  k.floor_z = 0.0;
  k.shear_start_time = 0.05;
  std::vector<ShearBoxRecord> rec;
  for (int q = 0; q < 20; ++q) {
    ShearBoxRecord r;
    r.time = 0.01 * q;
    r.upper_fx = -3.0 - 0.1 * q;  // the particles hold the upper box back
    r.lid_fx = -0.25;
    r.upper_fz = -0.05;          // the box walls carry some weight by friction
    r.lid_fz = 12.0 + 0.01 * q;  // the particles push the lid up
    r.upper_x = 0.001 * q;
    r.lid_z = 0.02 + 1e-5 * q;
    rec.push_back(r);
  }
  const std::vector<ShearSample> c = shear_curve(rec, k);
  ASSERT_EQ(c.size(), 15u);  // records from t = 0.05 s on
  for (size_t q = 0; q < c.size(); ++q) {
    const ShearBoxRecord& r = rec[q + 5];
    EXPECT_DOUBLE_EQ(c[q].shear_stress, (3.0 + 0.1 * static_cast<double>(q + 5) + 0.25) / k.area);
    EXPECT_DOUBLE_EQ(c[q].normal_stress, (r.lid_fz + r.upper_fz + k.upper_weight) / k.area);
    EXPECT_NEAR(c[q].displacement, 0.001 * static_cast<double>(q), 1e-15);
    EXPECT_NEAR(c[q].vertical_displacement, 1e-5 * static_cast<double>(q), 1e-15);
    EXPECT_DOUBLE_EQ(c[q].packing_fraction, k.particle_volume / (k.area * r.lid_z));
  }
}

TEST(ShearCurve, ReadFromWallsCsv) {
  // walls.csv as the run writes it: walls 0 lower box, 1 upper box, 2 lip, 3 lid
  const auto dir =
      std::filesystem::temp_directory_path() / ("sg_shear_walls_csv_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "walls.csv").string();
  {
    std::ofstream o(path);
    o << "time,wall,fx,fy,fz,tx,ty,tz,x,y,z\n";
    for (int q = 0; q < 3; ++q) {
      const double t = 0.1 * q;
      o << t << ",0,5,0,-20,0,0,0,0,0,0\n";
      o << t << ",1," << -4.0 - q << ",0.1,-0.2,0,0,0," << 0.002 * q << ",0,0.01\n";
      o << t << ",2,0,0,-1,0,0,0,0.05,0,0.01\n";
      o << t << ",3,-0.5,0,10,0,0,0," << 0.002 * q << ",0.01," << 0.03 + 1e-4 * q << "\n";
    }
  }
  const std::vector<ShearBoxRecord> r = read_shear_box_walls(path);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[2].upper_fx, -6.0);
  EXPECT_DOUBLE_EQ(r[2].upper_fz, -0.2);
  EXPECT_DOUBLE_EQ(r[2].lid_fx, -0.5);
  EXPECT_DOUBLE_EQ(r[2].lid_fz, 10.0);
  EXPECT_DOUBLE_EQ(r[2].upper_x, 0.004);
  EXPECT_DOUBLE_EQ(r[2].lid_z, 0.0302);
  ShearBoxConstants k;
  k.area = 1e-3;
  const std::vector<ShearSample> c = shear_curve(r, k);
  EXPECT_DOUBLE_EQ(c[2].shear_stress, 6.5 / 1e-3);  // (6 + 0.5) N over 10 cm^2
  EXPECT_DOUBLE_EQ(c[2].normal_stress, 9.8 / 1e-3);
  std::filesystem::remove_all(dir);
}

// a curve rising linearly to a flat peak, falling to a residual plateau
std::vector<ShearSample> peaked_curve(double peak, double residual) {
  std::vector<ShearSample> c;
  for (int q = 0; q <= 400; ++q) {
    ShearSample s;
    s.displacement = 1e-5 * q;  // 0 .. 4 mm
    const double u = s.displacement * 1e3;
    s.shear_stress = u < 0.5   ? peak * u / 0.5
                     : u < 1.0 ? peak
                     : u < 2.0 ? peak - (peak - residual) * (u - 1.0)
                               : residual + ((q % 2) ? 30.0 : -30.0);  // +-30 Pa alternating
    s.normal_stress = 10e3 + ((q % 2) ? 5.0 : -5.0);
    c.push_back(s);
  }
  return c;
}

TEST(ShearStrength, PeakAndResidualOfAKnownCurve) {
  const std::vector<ShearSample> c = peaked_curve(8000.0, 6000.0);
  // the plateau at the peak is 0.5 mm long: a 0.2 mm window stays on it
  const ShearStrength s = shear_strength(c, 0.2e-3, 0.25);
  EXPECT_NEAR(s.peak, 8000.0, 1e-9);
  EXPECT_GE(s.peak_displacement, 0.5e-3 - 1e-12);
  EXPECT_LE(s.peak_displacement, 1.0e-3 + 1e-12);
  // the last quarter: u in [3, 4] mm, samples 300..400 (101: 51 even ones at -30, 50 at +30)
  EXPECT_EQ(s.residual_samples, 101);
  EXPECT_NEAR(s.residual, 6000.0 - 30.0 / 101.0, 1e-9);
  EXPECT_NEAR(s.residual_normal_stress, 10e3 - 5.0 / 101.0, 1e-9);
  EXPECT_NEAR(s.residual_std, std::sqrt(900.0 - std::pow(30.0 / 101.0, 2)), 1e-9);
  // without smoothing the alternating noise can reach the peak only on the plateau
  EXPECT_NEAR(shear_strength(c, 0.0, 0.25).peak, 8000.0, 1e-9);
}

TEST(ShearStrength, SmoothingRemovesNoiseAboveThePeak) {
  // a noisy flat curve: the raw maximum is the noise's, the smoothed one is the mean
  std::vector<ShearSample> c = peaked_curve(6000.0, 6000.0);
  for (size_t q = 0; q < c.size(); ++q) c[q].shear_stress = 6000.0 + ((q % 2) ? 200.0 : -200.0);
  EXPECT_NEAR(shear_strength(c, 0.0, 0.25).peak, 6200.0, 1e-9);
  EXPECT_NEAR(shear_strength(c, 0.5e-3, 0.25).peak, 6000.0, 200.0 / 50.0 + 1e-9);
  EXPECT_THROW(shear_strength(std::vector<ShearSample>(2), 0.0, 0.25), std::invalid_argument);
}

TEST(InertialNumber, Definition) {
  // I = (v / h) d sqrt(rho / sigma): 0.01 m/s over 15 mm, d = 1.5 mm, rho 3827, 10 kPa
  EXPECT_NEAR(inertial_number(0.01, 0.015, 1.5e-3, 3827.0, 1e4),
              0.01 / 0.015 * 1.5e-3 * std::sqrt(0.3827), 1e-15);
}

// The summary's Mohr-Coulomb keys from the runs of two packings, each exactly on its own lines
// (peak: c 450 Pa, 31 deg for dense, 0 Pa, 26 deg for loose; residual 120 Pa / 27 deg and 100 Pa
// / 26.5 deg), the peaks and residuals at different normal stresses (the servo's): every angle
// and cohesion back to 1e-9, the contract's names from the first packing listed, and a packing
// with one run left out.
TEST(MohrCoulomb, SummaryKeysAggregateEachPackingOverItsNormalStresses) {
  auto run = [](double sp, double cp, double phip, double sr, double cr, double phir) {
    ShearStrength s;
    s.peak_normal_stress = sp;
    s.peak = cp + sp * std::tan(phip * kPi / 180.0);
    s.residual_normal_stress = sr;
    s.residual = cr + sr * std::tan(phir * kPi / 180.0);
    return s;
  };
  std::vector<PackingStrengths> in(3);
  in[0].packing = "dense";
  in[1].packing = "loose";
  in[2].packing = "single";
  for (double sigma : {5e3, 10e3, 20e3}) {
    in[0].runs.push_back(run(1.02 * sigma, 450.0, 31.0, 0.98 * sigma, 120.0, 27.0));
    in[1].runs.push_back(run(1.01 * sigma, 0.0, 26.0, 0.99 * sigma, 100.0, 26.5));
  }
  in[2].runs.push_back(run(5e3, 0.0, 40.0, 5e3, 0.0, 40.0));
  const auto out = mohr_coulomb_results(in);
  std::map<std::string, double> m(out.begin(), out.end());
  ASSERT_EQ(out.size(), 4u + 2u * 6u);  // the contract's four, six per packing with two runs
  EXPECT_EQ(out[0].first, "peak_friction_angle_deg");
  auto near = [&](const std::string& k, double v) {
    ASSERT_EQ(m.count(k), 1u) << k;
    EXPECT_NEAR(m.at(k), v, 1e-9 * std::max(1.0, std::fabs(v))) << k;
  };
  near("peak_friction_angle_deg", 31.0);
  near("residual_friction_angle_deg", 27.0);
  near("cohesion_pa", 450.0);
  near("residual_cohesion_pa", 120.0);
  near("dense_peak_friction_angle_deg", 31.0);
  near("dense_cohesion_pa", 450.0);
  near("dense_peak_fit_r2", 1.0);
  near("loose_peak_friction_angle_deg", 26.0);
  near("loose_residual_friction_angle_deg", 26.5);
  EXPECT_NEAR(m.at("loose_cohesion_pa"), 0.0, 1e-8);
  near("loose_residual_cohesion_pa", 100.0);
  near("loose_residual_fit_r2", 1.0);
  EXPECT_EQ(m.count("single_peak_friction_angle_deg"), 0u);
  // no packing with two runs: nothing
  EXPECT_TRUE(mohr_coulomb_results({in[2]}).empty());
  // the contract's names follow the first packing listed
  const auto swapped = mohr_coulomb_results({in[1], in[0]});
  EXPECT_NEAR(swapped[0].second, 26.0, 1e-9);
}

}  // namespace
}  // namespace sg::scenario
