// adhesion.coarse_grain and .coarse_grain_rule: the block states the real bead's adhesion and
// the engine scales it for beads k times larger (model/model.hpp): bond keeps the Bond number
// (F ~ k^3), stress keeps the cohesive stress F / d^2 (F ~ k^2). Checked on the resolved pair
// parameters and on the force the contact law gives a pair, against F = f g m_min written out.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sandglass/contact/contact_law.hpp"
#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"

namespace sg {
namespace {

std::string case_with(const std::string& adhesion, double radius = 1.0e-3) {
  return R"(time: {end: 1.0e-3, step: auto}
gravity: [0, 0, -1.62]
materials:
  a: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [a, a]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    adhesion: )" + adhesion + R"(
particles:
  - {material: a, radius: )" + std::to_string(radius) + R"(, position: [0, 0, 0]}
)";
}

const contact::PairParams& pair_of(const Case& c) {
  return c.model.pairs[0];
}

TEST(AdhesionCoarseGrain, ConstantModelBondKeepsTheFractionStressDividesByK) {
  const Case real = load_case_text(case_with("{model: constant, fraction: 6}"), "c.yaml", ".");
  EXPECT_EQ(pair_of(real).f_adh, 6.0);
  const Case bond = load_case_text(
      case_with("{model: constant, fraction: 6, coarse_grain: 4, coarse_grain_rule: bond}"),
      "c.yaml", ".");
  EXPECT_EQ(pair_of(bond).f_adh, 6.0);  // F = f g m: k^3 through the mass alone
  const Case stress = load_case_text(
      case_with("{model: constant, fraction: 6, coarse_grain: 4, coarse_grain_rule: stress}"),
      "c.yaml", ".");
  EXPECT_DOUBLE_EQ(pair_of(stress).f_adh, 1.5);
  // the pull of two coarse beads (m_cg = k^3 m) against two real ones: k^2 under stress
  const double m_real = 3827.0 * 4.0 / 3.0 * M_PI * std::pow(0.25e-3, 3.0);
  const double m_cg = 64.0 * m_real;
  const double F_real = 6.0 * 1.62 * m_real;
  EXPECT_NEAR(pair_of(stress).f_adh * pair_of(stress).g_adh * m_cg, 16.0 * F_real,
              1e-12 * 16.0 * F_real);
  EXPECT_NEAR(pair_of(bond).f_adh * pair_of(bond).g_adh * m_cg, 64.0 * F_real,
              1e-12 * 64.0 * F_real);
}

TEST(AdhesionCoarseGrain, LinearGravityScalesByMassOrAsAForce) {
  // with a reference mass the force follows the beads' mass: stress takes 1/k
  const Case m = load_case_text(
      case_with("{model: linear_gravity, a: 8 uN, b: 2 uN, reference_mass: 1e-8 kg, "
                "coarse_grain: 2, coarse_grain_rule: stress}"),
      "c.yaml", ".");
  EXPECT_DOUBLE_EQ(pair_of(m).a_adh, 4e-6);
  EXPECT_DOUBLE_EQ(pair_of(m).b_adh, 1e-6);
  // without, a and b are the real pair's force in newtons: bond k^3, stress k^2
  const Case nb = load_case_text(
      case_with("{model: linear_gravity, a: 8 uN, b: 2 uN, coarse_grain: 2}"), "c.yaml", ".");
  EXPECT_DOUBLE_EQ(pair_of(nb).a_adh, 64e-6);
  EXPECT_DOUBLE_EQ(pair_of(nb).b_adh, 16e-6);
  const Case ns = load_case_text(
      case_with("{model: linear_gravity, a: 8 uN, b: 2 uN, coarse_grain: 2, "
                "coarse_grain_rule: stress}"),
      "c.yaml", ".");
  EXPECT_DOUBLE_EQ(pair_of(ns).a_adh, 32e-6);
  EXPECT_DOUBLE_EQ(pair_of(ns).b_adh, 8e-6);
}

// overlap_history, term by term: the constant term as the constant law; the memory term
// kappa E* R* delta_max grows as k^2 by itself (R* and delta_max both k times larger under the
// stress rule's similarity), so stress keeps kappa and bond takes k times it. Checked on the
// force two coarse beads at k times the real overlap feel against two real ones.
TEST(AdhesionCoarseGrain, OverlapHistoryScalesEachTermByItsOwnRule) {
  const std::string block = "{model: overlap_history, fraction: 6, coefficient: 0.01";
  const Case real = load_case_text(case_with(block + "}"), "c.yaml", ".");
  const Case stress = load_case_text(
      case_with(block + ", coarse_grain: 4, coarse_grain_rule: stress}", 4.0e-3), "c.yaml", ".");
  const Case bond = load_case_text(
      case_with(block + ", coarse_grain: 4, coarse_grain_rule: bond}", 4.0e-3), "c.yaml", ".");
  EXPECT_DOUBLE_EQ(pair_of(stress).f_hist, 1.5);
  EXPECT_EQ(pair_of(bond).f_hist, 6.0);
  EXPECT_EQ(pair_of(stress).kappa_hist, 0.01);
  EXPECT_DOUBLE_EQ(pair_of(bond).kappa_hist, 0.04);
  const auto pull = [](const Case& c, double R, double delta_max) {
    const contact::PairParams& p = pair_of(c);
    const double m = 3827.0 * 4.0 / 3.0 * M_PI * R * R * R;
    contact::ContactHistory h;
    h.delta_max = static_cast<float>(delta_max);
    return contact::OverlapHistoryAdhesion::force(
        p, {0.5 * delta_max, p.delta_adh, p.g_adh, m, 0.5 * R, p.E_star}, h);
  };
  const double F_real = pull(real, 1.0e-3, 1.0e-6);
  EXPECT_NEAR(pull(stress, 4.0e-3, 4.0e-6) / F_real, 16.0, 16.0 * 1e-6);  // (float delta_max)
  EXPECT_NEAR(pull(bond, 4.0e-3, 4.0e-6) / F_real, 64.0, 64.0 * 1e-6);
}

TEST(AdhesionCoarseGrain, BadValuesNameTheKeyAndLine) {
  auto fails = [](const std::string& block, const std::string& key, const std::string& why) {
    try {
      load_case_text(case_with(block), "c.yaml", ".");
      ADD_FAILURE() << "accepted: " << block;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "c.yaml");
      EXPECT_EQ(e.line(), 10) << e.what();
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(e.reason().find(why), std::string::npos) << e.what();
    }
  };
  fails("{model: constant, fraction: 1, coarse_grain_rule: volume}",
        "interactions[0].adhesion.coarse_grain_rule", "bond, stress");
  fails("{model: constant, fraction: 1, coarse_grain: 0.5}",
        "interactions[0].adhesion.coarse_grain", "[1, 100]");
  fails("{model: none, coarse_grain: 2}", "interactions[0].adhesion", "takes no other keys");
}

TEST(AdhesionCoarseGrain, TheHourglassScenarioGivesItsCoarseGrainToTheAdhesion) {
  const std::string scen = R"(scenario: {type: hourglass, g_level: 1, coarse_grain: 6}
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    adhesion: {model: constant, fraction: 6, gravity: earth, coarse_grain_rule: stress}
  - materials: [alumina, glass]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
)";
  const std::string text = expand_case_text(scen, "h.yaml", ".");
  EXPECT_NE(text.find("coarse_grain_rule: stress, coarse_grain: 6}"), std::string::npos) << text;
  const Case c = load_case_text(text, "h.yaml", ".");
  EXPECT_DOUBLE_EQ(c.model.pairs[0].f_adh, 1.0);  // 6 / k
  // a coarse_grain in the block that is not the scenario's is refused
  std::string bad = scen;
  bad.replace(bad.find("coarse_grain_rule: stress"), 25, "coarse_grain: 4");
  try {
    expand_case_text(bad, "h.yaml", ".");
    ADD_FAILURE() << "accepted a coarse_grain that is not the scenario's";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 10) << e.what();
    EXPECT_EQ(e.key(), "interactions[0].adhesion.coarse_grain") << e.what();
  }
}

}  // namespace
}  // namespace sg
