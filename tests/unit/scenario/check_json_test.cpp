// `sandglass check --json` (scenario/multi_run.hpp, check_case_json), what a study reads of a
// case before it runs it: one JSON object whose numbers are those of the case loaded in process.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/run/load_case.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

// stdout of `sandglass ARGS`, its exit code in code
std::string cli(const std::string& args, int& code) {
  const fs::path out = fs::temp_directory_path() / ("sg_check_json_" + std::to_string(getpid()));
  const std::string cmd =
      std::string("\"") + SANDGLASS_CLI + "\" " + args + " > \"" + out.string() + "\" 2>/dev/null";
  const int st = std::system(cmd.c_str());
  code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(out);
  return ss.str();
}

TEST(CheckJson, NumbersAreThoseOfTheLoadedCase) {
  for (const char* rel : {"examples/study/hourglass.yaml", "examples/pour/pour.yaml"}) {
    const std::string path = std::string(SANDGLASS_SOURCE_DIR) + "/" + rel;
    int code = -1;
    const YAML::Node j = YAML::Load(cli("check --json \"" + path + "\"", code));
    ASSERT_EQ(code, 0) << rel;
    const Case c = load_case_file(path);
    size_t poured = 0;
    for (const auto& r : c.pours.radii) poured += r.size();
    EXPECT_EQ(j["status"].as<std::string>(), "ok");
    EXPECT_TRUE(j["scenario"].IsNull());
    EXPECT_EQ(j["particles"].as<size_t>(), c.state.particles.size()) << rel;
    EXPECT_EQ(j["poured"].as<size_t>(), poured) << rel;
    EXPECT_EQ(j["particles_total"].as<size_t>(), c.state.particles.size() + poured) << rel;
    EXPECT_EQ(j["walls"].as<size_t>(), c.model.walls.size()) << rel;
    EXPECT_NEAR(j["time_step"].as<double>(), c.model.dt, 1e-13 * c.model.dt) << rel;
    EXPECT_EQ(j["phases"].as<size_t>(), c.phases.size()) << rel;
    if (std::isfinite(c.model.t_end)) {
      EXPECT_EQ(j["steps"].as<long long>(),
                static_cast<long long>(std::ceil(c.model.t_end / c.model.dt - 1e-9)));
    }
  }
  // the hourglass pours its beads during the run
  int code = -1;
  const YAML::Node h = YAML::Load(cli(
      "check --json \"" + std::string(SANDGLASS_SOURCE_DIR) + "/examples/study/hourglass.yaml\"",
      code));
  EXPECT_GT(h["poured"].as<size_t>(), 900u);
}

TEST(CheckJson, AMultiRunCaseNamesItsTypeAndABadCaseFails) {
  int code = -1;
  const YAML::Node j = YAML::Load(cli("check --json \"" + std::string(SANDGLASS_SOURCE_DIR) +
                                          "/examples/direct_shear/direct_shear.yaml\"",
                                      code));
  ASSERT_EQ(code, 0);
  EXPECT_EQ(j["scenario"].as<std::string>(), "direct_shear");
  EXPECT_TRUE(j["particles"].IsNull());
  cli("check --json \"" + std::string(SANDGLASS_SOURCE_DIR) +
          "/examples/pour/pour.yaml\" --set interactions[0].restitution=1.5",
      code);
  EXPECT_EQ(code, 2);
}

}  // namespace
}  // namespace sg
