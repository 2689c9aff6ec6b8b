// contact/impact.hpp against Hertz's closed form and its own balance.
#include "sandglass/contact/impact.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sg::contact {
namespace {

// Two 222 um alumina beads of Table 1 (E = 20 MPa, nu = 0.3): E* = E / (2 (1 - nu^2)).
ImpactPair beads() {
  ImpactPair q;
  q.E_star = 20e6 / (2.0 * (1.0 - 0.09));
  q.R_star = 0.25 * 222e-6;
  q.m_star = 0.5 * 3827.0 * M_PI / 6.0 * std::pow(222e-6, 3);
  q.delta_adh = 1e-8;
  return q;
}

TEST(Impact, WithoutAdhesionTheOverlapIsHertzs) {
  const ImpactPair q = beads();
  for (double v : {0.01, 0.1, 1.0}) {
    const double hertz =
        std::pow(15.0 * q.m_star * v * v / (16.0 * q.E_star * std::sqrt(q.R_star)), 0.4);
    EXPECT_NEAR(impact_overlap(q, v) / hertz, 1.0, 1e-12) << v;
  }
}

TEST(Impact, TheOverlapBalancesTheEnergyWithTheAdhesionsWork) {
  ImpactPair q = beads();
  q.F0 = 5e-6;
  q.kappa = 0.02;
  for (double p : {1.0, 0.5, 2.0}) {
    q.p = p;
    const double v = 0.1, d = impact_overlap(q, v);
    const double in = 0.5 * q.m_star * v * v + q.F0 * (d + q.delta_adh) +
                      q.kappa * q.E_star * std::pow(q.R_star, 2.0 - p) * std::pow(d, p + 1.0) /
                          (p + 1.0);
    const double hertz = (8.0 / 15.0) * q.E_star * std::sqrt(q.R_star) * std::pow(d, 2.5);
    EXPECT_NEAR(hertz / in, 1.0, 1e-12) << p;
  }
}

TEST(Impact, TheBoundarySpeedGivesTheForceAskedFor) {
  ImpactPair q = beads();
  q.kappa = 0.01;
  const double F = 2e-6;
  const double v = memory_boundary_speed(q, F);
  ASSERT_TRUE(std::isfinite(v) && v > 0.0);
  EXPECT_NEAR(q.memory_force(impact_overlap(q, v)) / F, 1.0, 1e-9);
  // a force below what the memory term's own pull-in gives needs no speed at all: from rest
  // at touch the pair overshoots to kappa E* R* d^2 / 2 = (8/15) E* sqrt(R*) d^(5/2)
  const double settle = q.memory_force(impact_overlap(q, 0.0));
  EXPECT_NEAR(impact_overlap(q, 0.0) / (std::pow(15.0 / 16.0 * q.kappa, 2) * q.R_star), 1.0,
              1e-9);
  EXPECT_EQ(memory_boundary_speed(q, 0.5 * settle), 0.0);
  q.kappa = 0.0;
  EXPECT_TRUE(std::isnan(memory_boundary_speed(q, F)));
}

}  // namespace
}  // namespace sg::contact
