// Studies of the real engine, small enough for the default suite (label heavy: not run under the
// sanitizers, where the engine's runs take minutes): a gravity study and a sweep of the default
// study's hourglass with 2 g of beads (about 290 at k = 6), through `sandglass study`, their
// study.json read as JSON.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sg::study {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fresh_dir(const std::string& name) {
  const std::string d =
      testing::TempDir() + "/study_engine_" + name + "_" + std::to_string(getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A gravity study of the real engine, small enough for the default suite: the default study's
// hourglass with 2 g of beads (about 290 at k = 6) at 1 G and 0.25 G, 2 sweep seeds, ratio
// targets (1 G keeps the case's f = 0.015; 0.25 G is calibrated to its rate times 0.25^0.41, a
// beta of -0.09: this shallow bed hardly responds to adhesion (f = 12 slows it by 4 % at 1 G),
// and its cohesionless Eq. 2 ratio is about 1.14, i.e. beta -0.09, so the calibration has a
// target it can meet). study.json is read as JSON: the fitted numbers are finite, every level
// says its seeds and validation, and every run's summary holds the keys the study reads.
TEST(StudyEngine, ASmallGravityStudyGivesFiniteFittedNumbers) {
  const std::string dir = fresh_dir("real");
  std::string hg = slurp(std::string(SANDGLASS_SOURCE_DIR) + "/examples/study/hourglass.yaml");
  const size_t at = hg.find("mass: 6.72 g");
  ASSERT_NE(at, std::string::npos);
  hg.replace(at, 12, "mass: 2 g");
  std::ofstream(dir + "/hg.yaml") << hg;
  std::ofstream(dir + "/real.yaml")
      << "name: small real study\ncase: hg.yaml\nlevels: [0.25, 1.0]\nsweep: {seeds: 2}\n"
         "targets: {mode: ratio, law: {beta: -0.09}}\n"
         "calibration:\n  - {range: [0.015, 12], tolerance: 0.05, max_runs: 5, replicates: 1}\n"
         "centrifuge: false\n";
  const std::string out = dir + "/out";
  const std::string cmd = "SANDGLASS_PYTHON=/nonexistent " SANDGLASS_CLI " study " + dir +
                          "/real.yaml --out " + out + " --workers 2 --quiet > " + out +
                          ".stdout 2> " + out + ".stderr";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(out + ".stderr");
  const YAML::Node j = YAML::LoadFile(out + "/study.json");
  EXPECT_EQ(j["targets"]["mode"].as<std::string>(), "ratio");
  for (const char* k : {"a", "b", "alpha", "beta"}) {
    ASSERT_FALSE(j[k].IsNull()) << k << " is null: " << slurp(out + ".stdout");
    EXPECT_TRUE(std::isfinite(j[k].as<double>())) << k;
  }
  ASSERT_EQ(j["levels"].size(), 2u);
  for (const YAML::Node& L : j["levels"]) {
    EXPECT_EQ(L["n_seeds"].as<int>(), 2);
    EXPECT_TRUE(std::isfinite(L["f_adh"].as<double>()));
    EXPECT_EQ(L["coarse_grain"].as<double>(), 6.0);
    EXPECT_TRUE(L["validation_within"].IsScalar());
    EXPECT_GT(L["sweep_rate_g_per_s"].as<double>(), 0.0);
  }
  EXPECT_EQ(j["levels"][1]["f_adh"].as<double>(), 0.015);  // the anchor keeps the case's value
  int runs = 0;
  for (const auto& e : fs::directory_iterator(out + "/runs")) {
    const YAML::Node s = YAML::LoadFile((e.path() / "summary.json").string());
    ASSERT_EQ(s["status"].as<std::string>(), "completed") << e.path();
    for (const char* k : {"mass_flow_rate_g_per_s", "angle_of_repose_deg", "discharged_fraction",
                          "coarse_grain", "g_level", "seed"})
      EXPECT_TRUE(s[k].IsDefined() && !s[k].IsNull()) << k << " missing in " << e.path();
    ++runs;
  }
  EXPECT_GE(runs, 6);  // 4 sweep runs, at least 2 calibration runs at 0.25 G
}

// A real-engine sweep: the reduced hourglass (2 g of beads at k = 6, ~300 beads) without
// adhesion at 1 G and 0.25 G, 2 seeds each, through `sandglass study`. Every force of the
// cohesionless model but the elastic one scales with G, so the discharge is self-similar:
// R = v(0.25) / (v(1) sqrt(0.25)) = 1 for the steady 20-80 % rate, checked within 3 standard
// errors of R from the seeds' scatter. (Eq. 2's rate is not: its interval starts mid-flip, and
// the flip weighs differently in a 4x longer discharge; docs/convergence.md.)
TEST(StudyEngine, ACohesionlessSweepScalesAsSqrtG) {
  const fs::path dir = fs::path(testing::TempDir()) / ("sweep_engine_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string hg = slurp(fs::path(SANDGLASS_SOURCE_DIR) / "examples/study/hourglass.yaml");
  const size_t at = hg.find("mass: 6.72 g");
  ASSERT_NE(at, std::string::npos);
  hg.replace(at, 12, "mass: 2 g");
  std::ofstream(dir / "hg.yaml") << hg;
  std::ofstream(dir / "sweep.yaml")
      << "kind: sweep\nname: sqrt(G)\ncase: hg.yaml\ngrid:\n  scenario.g_level: [1.0, 0.25]\n"
         "  interactions[0].adhesion: [{model: none}]\nseeds: 2\n"
         "keys: [mass_flow_rate_g_per_s, steady_mass_flow_rate_g_per_s, discharged_fraction, "
         "coarse_grain]\n";
  const std::string cmd = std::string("SANDGLASS_PYTHON=/nonexistent ") + SANDGLASS_CLI +
                          " study " + (dir / "sweep.yaml").string() + " --out " +
                          (dir / "out").string() + " --workers 2 --quiet > " +
                          (dir / "stdout").string() + " 2> " + (dir / "stderr").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "stderr");
  const YAML::Node j = YAML::LoadFile((dir / "out" / "study.json").string());
  ASSERT_EQ(j["points"].size(), 2u);
  for (const YAML::Node& p : j["points"]) {
    EXPECT_EQ(p["completed"].as<int>(), 2);
    for (const char* k : {"mass_flow_rate_g_per_s", "steady_mass_flow_rate_g_per_s"}) {
      ASSERT_FALSE(p[k].IsNull()) << k;
      EXPECT_GT(p[k].as<double>(), 0.0) << k;
      EXPECT_EQ(p[std::string(k) + "_n"].as<int>(), 2);
    }
    EXPECT_EQ(p["discharged_fraction"].as<double>(), 1.0);
    EXPECT_EQ(p["coarse_grain"].as<double>(), 6.0);
  }
  // the seeds are distinct runs
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_NE(j["runs"][0]["run"].as<std::string>(), j["runs"][1]["run"].as<std::string>());
  EXPECT_NE(j["runs"][0]["steady_mass_flow_rate_g_per_s"].as<double>(),
            j["runs"][1]["steady_mass_flow_rate_g_per_s"].as<double>());
  const std::string k = "steady_mass_flow_rate_g_per_s";
  const double v1 = j["points"][0][k].as<double>(), s1 = j["points"][0][k + "_stderr"].as<double>();
  const double v4 = j["points"][1][k].as<double>(), s4 = j["points"][1][k + "_stderr"].as<double>();
  const double R = v4 / (v1 * 0.5);
  const double sR = R * std::hypot(s1 / v1, s4 / v4);
  EXPECT_GT(sR, 0.0);
  EXPECT_LT(std::fabs(R - 1.0), 3.0 * sR) << "R = " << R << " +- " << sR;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sg::study
