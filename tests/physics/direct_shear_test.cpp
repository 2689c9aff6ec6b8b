// Direct shear scenario, physics: a packing deposited without friction is denser than one
// deposited with the real friction (the preparations only; the shear itself over several seeds
// is direct_shear_seeds_test.cpp, label heavy, and direct_shear_long_test.cpp, label long).
#include "sandglass/scenario/direct_shear.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/core/error.hpp"
#include "support/shear_box.hpp"

namespace sg::scenario {
namespace {

namespace fs = std::filesystem;

// A small box of Table 1 beads at k = 6 (d = 1.548 mm): 10 x 6 diameters, 9 deep (~600 beads).
std::string small_case(const std::string& extra) {
  return testing::shear_box_case("9.3 mm", extra);
}

YAML::Node summary(const std::string& dir) {
  return YAML::LoadFile(dir + "/summary.json");  // JSON is YAML
}

TEST(DirectShear, FrictionlessDepositionIsDenser) {
  // the preparations only: shear runs of one record interval
  // one folder per process: another checkout's suite may run this test at the same time
  const std::string dir =
      (fs::temp_directory_path() / ("sg_direct_shear_prep_" + std::to_string(getpid()))).string();
  fs::remove_all(dir);
  const YAML::Node root = YAML::Load(small_case(
      "  normal_stress: 10 kPa\n  shear_displacement: 0.05 mm\n  consolidation_time: 2 ms\n"
      "  samples: 10\n"));
  RunOptions o;
  o.progress = false;
  const DirectShearOutcome r = run_direct_shear(root, "small.yaml", dir, o);
  ASSERT_EQ(r.status, "completed");
  const YAML::Node s = summary(dir);
  const double dense = s["dense_prepared_packing_fraction"].as<double>();
  const double loose = s["loose_prepared_packing_fraction"].as<double>();
  std::printf("prepared packing fraction: dense %.4f, loose %.4f\n", dense, loose);
  // the bed's mean packing fraction up to its highest bead top (walls and the rough top lower
  // it below the bulk values, ~0.64 frictionless and ~0.58-0.60 with mu = 0.34 and rolling
  // resistance): dense above loose by more than 0.02, both physical
  EXPECT_GT(dense, loose + 0.02);
  EXPECT_LT(dense, 0.66);
  EXPECT_GT(loose, 0.45);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sg::scenario
