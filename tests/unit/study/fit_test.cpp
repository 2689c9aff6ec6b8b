// Fits of the study on data with exact answers: the paper's Eq. 4 from the
// forces its a and b imply, Eq. 3 from its own rates, Eq. 5 reducing to a G on the law.
#include "sandglass/study/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sandglass/core/sphere.hpp"
#include "sandglass/study/study.hpp"
#include "support/synthetic_hourglass.hpp"

namespace sg::study {
namespace {

const std::vector<double> kLevels{0.063, 0.17, 0.38, 0.50, 0.75, 1.0};

TEST(StudyFit, PaperForcesGiveThePapersAandB) {
  // the calibrated fractions the paper's Eq. 4 implies at coarse grain 6, back to forces
  test::SyntheticHourglass s;
  std::vector<double> F;
  const double m = sg::sphere_mass(3827.0, 0.5 * 6 * 222e-6);
  EXPECT_NEAR(m, s.m_min(), 1e-20);
  for (double G : kLevels) F.push_back(s.f_star(G) * G * kG0 * m);
  const LineFit f = fit_line(kLevels, F);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.slope, 7.31e-6, 1e-16);
  EXPECT_NEAR(f.intercept, 0.09e-6, 1e-16);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  // the fractions are those the issue quotes: 0.16 to 0.19 at coarse grain 6
  EXPECT_NEAR(s.f_star(1.0), 0.16, 0.01);
  EXPECT_NEAR(s.f_star(0.063), 0.19, 0.01);
}

TEST(StudyFit, PowerLawRecoversAlphaBeta) {
  std::vector<double> v;
  for (double G : kLevels) v.push_back(15.41 * std::pow(G, 0.0836 + 0.5));
  const PowerFit p = fit_power_law(kLevels, v);
  ASSERT_TRUE(p.ok);
  EXPECT_NEAR(p.alpha, 15.41, 1e-10);
  EXPECT_NEAR(p.beta, 0.0836, 1e-12);
  EXPECT_NEAR(p.r2, 1.0, 1e-12);
}

TEST(StudyFit, Eq5IsAGOnTheLaw) {
  for (double G : kLevels) {
    const double v = 15.41 * std::pow(G, 0.5836);
    EXPECT_NEAR(eq5_force(7.31e-6, 15.41, 0.0836, v, G), 7.31e-6 * G, 1e-18);
  }
}

}  // namespace
}  // namespace sg::study
