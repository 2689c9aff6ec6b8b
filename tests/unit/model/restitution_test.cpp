#include "sandglass/model/restitution.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sg {
namespace {

// The solved damping reproduces e in the continuous single-contact problem (forward/inverse).
TEST(Restitution, InverseOfForward) {
  for (double e : {0.1, 0.2, 0.38, 0.5, 0.7, 0.9, 0.98}) {
    const double g = normal_damping_for_restitution(e);
    EXPECT_NEAR(restitution_for_normal_damping(g), e, 1e-7) << "e = " << e;
  }
}

TEST(Restitution, ElasticHasNoDamping) {
  EXPECT_EQ(normal_damping_for_restitution(1.0), 0.0);
  EXPECT_NEAR(restitution_for_normal_damping(0.0), 1.0, 1e-6);
  EXPECT_EQ(tangential_damping_for_restitution(1.0), 0.0);
}

// Clamped rule needs more damping than the Antypov-Elliott (unclamped) mapping; at e = 0.5 the
// unclamped alpha gives e = 0.550 when clamped (contact-models.md), so ours must be larger.
TEST(Restitution, ClampedNeedsMoreDampingThanUnclamped) {
  const double e = 0.5;
  const double ln_e = std::log(e);
  const double beta = ln_e / std::sqrt(ln_e * ln_e + M_PI * M_PI);
  const double gamma_unclamped = 2.0 * std::sqrt(5.0 / 6.0) * std::fabs(beta);
  EXPECT_NEAR(restitution_for_normal_damping(gamma_unclamped), 0.550, 0.002);
  EXPECT_GT(normal_damping_for_restitution(e), gamma_unclamped);
}

}  // namespace
}  // namespace sg
