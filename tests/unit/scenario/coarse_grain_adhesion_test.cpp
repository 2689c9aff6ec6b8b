// Every scenario states the real bead's adhesion: its coarse grain k goes into each adhesion
// block (scenario.hpp, coarse_grain_adhesion), where coarse_grain_rule scales the force. The
// hourglass did it; the repose, minimum bulk density and direct shear scenarios do it now, and
// a block that gives another k is refused at its line.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/scenario/direct_shear.hpp"

namespace sg::scenario {
namespace {

const std::string kInteractions = R"(materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    adhesion: {model: constant, fraction: 2, distance: 10 nm, gravity: case, coarse_grain_rule: stress}
  - materials: [alumina, glass]
    restitution: 0.3
    static_friction: 0.33
    dynamic_friction: 0.33
    adhesion: {model: none}
)";

const std::string kRepose =
    "scenario: {type: repose, material: alumina, wall_material: glass, "
    "coarse_grain: 6, mass: 2 g}\n" +
    kInteractions;
const std::string kMould =
    "scenario: {type: min_bulk_density, material: alumina, wall_material: "
    "glass, coarse_grain: 6, mould_diameter: 24 mm, mould_height: 16 mm, "
    "nozzle_length: 26 mm}\n" +
    kInteractions;

TEST(CoarseGrainAdhesion, HeapScenariosGiveTheirKToTheAdhesion) {
  for (const std::string& text : {kRepose, kMould}) {
    const YAML::Node plain = YAML::Load(expand_case_text(text, "case.yaml", "."));
    const YAML::Node its = plain["interactions"];
    ASSERT_TRUE(its.IsSequence());
    EXPECT_EQ(its[0]["adhesion"]["coarse_grain"].as<double>(), 6.0);
    EXPECT_EQ(its[0]["adhesion"]["coarse_grain_rule"].as<std::string>(), "stress");
    EXPECT_FALSE(its[1]["adhesion"]["coarse_grain"].IsDefined());  // model none: nothing to scale
  }
}

TEST(CoarseGrainAdhesion, AnotherKIsRefusedAtItsLine) {
  std::string text = kRepose;
  const std::string at = "coarse_grain_rule: stress}";
  text.replace(text.find(at), at.size(), "coarse_grain_rule: stress, coarse_grain: 4}");
  try {
    expand_case_text(text, "case.yaml", ".");
    FAIL() << "accepted coarse_grain 4 in a k = 6 scenario";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "interactions[0].adhesion.coarse_grain");
    EXPECT_EQ(e.line(), 10);
  }
  // the scenario's own k given again is accepted
  std::string same = kRepose;
  same.replace(same.find(at), at.size(), "coarse_grain_rule: stress, coarse_grain: 6}");
  EXPECT_NO_THROW(expand_case_text(same, "case.yaml", "."));
}

TEST(CoarseGrainAdhesion, DirectShearSubCasesCarryK) {
  const YAML::Node root = YAML::Load(
      "scenario: {type: direct_shear, packing: [dense], normal_stress: 5 kPa, coarse_grain: 6,\n"
      "  box_length: 15.5 mm, box_width: 9.3 mm, height: 14 mm,\n"
      "  material: alumina, wall_material: glass}\n" +
      kInteractions);
  const DirectShearSpec s = read_direct_shear(root, "shear.yaml");
  const YAML::Node prep = preparation_case(root, s, Packing::dense);
  EXPECT_EQ(prep["interactions"][0]["adhesion"]["coarse_grain"].as<double>(), 6.0);
  const YAML::Node shear = shear_case(root, s, 5000.0, 0.014, 1e-5);
  EXPECT_EQ(shear["interactions"][0]["adhesion"]["coarse_grain"].as<double>(), 6.0);
  // the user's tree is left as it was
  EXPECT_FALSE(root["interactions"][0]["adhesion"]["coarse_grain"].IsDefined());
  YAML::Node bad = YAML::Clone(root);
  bad["interactions"][0]["adhesion"]["coarse_grain"] = 3;
  EXPECT_THROW(read_direct_shear(bad, "shear.yaml"), InputError);
}

}  // namespace
}  // namespace sg::scenario
