// The direct_shear scenario through the scenario table (a multi-run type, scenario/multi_run.hpp):
// `--set` reaches its keys and the user's own keys (an error names the --set, as for any case),
// `expand` prints one plain document per sub-run in run order, a printed preparation is the
// driver's preparation, and the shipped example's sub-cases all parse. Cheap: no run. (Bad
// scenario keys are in the generic catalogue, tests/data/bad_cases, io/bad_cases_test.cpp.)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/scenario/direct_shear.hpp"
#include "sandglass/scenario/multi_run.hpp"

namespace sg::scenario {
namespace {

namespace fs = std::filesystem;

std::string example() {
  return (fs::path(SANDGLASS_SOURCE_DIR) / "examples" / "direct_shear" / "direct_shear.yaml")
      .string();
}

std::vector<Override> sets(std::initializer_list<const char*> args) {
  std::vector<Override> o;
  for (const char* a : args) o.push_back(parse_override(a));
  return o;
}

// The documents of an expand stream, each with its leading comment line.
std::vector<std::string> documents(const std::string& stream) {
  std::vector<std::string> out;
  size_t at = 0;
  while ((at = stream.find("---\n", at)) != std::string::npos) {
    const size_t next = stream.find("\n---\n", at);
    const size_t end = next == std::string::npos ? stream.size() : next + 1;
    out.push_back(stream.substr(at + 4, end - at - 4));
    at = end;
  }
  return out;
}

TEST(DirectShearCli, ExampleSubCasesParse) {
  const auto m = open_multi_run(example(), {});
  ASSERT_TRUE(m.has_value());
  EXPECT_STREQ(m->type->name, "direct_shear");
  EXPECT_NO_THROW(check_direct_shear(m->rd, m->root, m->base_dir));
  const DirectShearSpec s = read_direct_shear(m->rd, m->root);
  EXPECT_NEAR(s.d_mean, 6 * (0.274 * 222e-6 + 0.452 * 258e-6 + 0.274 * 294e-6), 1e-15);
  EXPECT_EQ(s.packings.size(), 2u);
  EXPECT_EQ(s.normal_stresses.size(), 3u);
}

TEST(DirectShearCli, SetReachesScenarioAndUserKeys) {
  const auto m = open_multi_run(
      example(), sets({"scenario.normal_stress=[4 kPa]", "scenario.packing=[dense]",
                       "interactions[0].restitution=0.5", "output.directory=elsewhere"}));
  ASSERT_TRUE(m.has_value());
  const DirectShearSpec s = read_direct_shear(m->rd, m->root);
  ASSERT_EQ(s.normal_stresses.size(), 1u);
  EXPECT_EQ(s.normal_stresses[0], 4000.0);
  ASSERT_EQ(s.packings.size(), 1u);
  EXPECT_EQ(s.packings[0], Packing::dense);
  const std::string out = kDirectShearRuns.expand(m->rd, m->root, m->base_dir);
  const std::vector<std::string> docs = documents(out);
  ASSERT_EQ(docs.size(), 2u) << out;
  const std::string dir = (fs::path(m->base_dir) / "elsewhere").string();
  EXPECT_EQ(docs[0].rfind("# sub-run prep_dense (directory " + dir + "/prep_dense/)", 0), 0u)
      << docs[0];
  EXPECT_EQ(docs[1].rfind("# sub-run dense_4kPa (directory " + dir + "/dense_4kPa/)", 0), 0u)
      << docs[1];
  const Case prep = load_case_text(docs[0], "prep.yaml", m->base_dir);
  const Case shear = load_case_text(docs[1], "shear.yaml", m->base_dir);
  EXPECT_EQ(prep.model.pair(0, 0).restitution, 0.5);
  EXPECT_EQ(shear.model.pair(0, 0).restitution, 0.5);
  EXPECT_NEAR(shear.model.walls[3].servo_force / (s.length * s.width), 4000.0, 1e-9);
  // the dense preparation is deposited without friction, the shear run with the user's; the
  // user's tree is as it was (the sub-cases share its nodes but write into their own)
  EXPECT_EQ(prep.model.pair(0, 0).mu_s, 0.0);
  EXPECT_EQ(shear.model.pair(0, 0).mu_s, 0.34);
  EXPECT_EQ(m->root["interactions"][0]["static_friction"].as<double>(), 0.34);
  EXPECT_FALSE(m->root["time"].IsDefined() && m->root["time"]["end"].IsDefined());
}

TEST(DirectShearCli, BadSetNamesTheSet) {
  struct Bad {
    const char* set;
    const char* label;
    const char* key;
    const char* reason;
  };
  for (const Bad& b : {
           Bad{"scenario.normal_stress=-1 kPa", "--set scenario.normal_stress",
               "scenario.normal_stress", "must be > 0"},
           Bad{"scenario.box_lenght=3 mm", "--set scenario.box_lenght", "scenario.box_lenght",
               "unknown key"},
           Bad{"interactions[0].restitution=1.5", "--set interactions[0].restitution",
               "interactions[0].restitution", "must be in (0, 1]"},
           Bad{"interactions[1].static_friction=-0.1", "--set interactions[1].static_friction",
               "interactions[1].static_friction", ">= 0"},
       }) {
    SCOPED_TRACE(b.set);
    try {
      const auto m = open_multi_run(example(), sets({b.set}));
      ASSERT_TRUE(m.has_value());
      kDirectShearRuns.check(m->rd, m->root, m->base_dir);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), b.label) << e.what();
      EXPECT_EQ(e.key(), b.key) << e.what();
      EXPECT_NE(e.reason().find(b.reason), std::string::npos) << e.what();
    }
  }
}

// A printed preparation is the driver's: the same particles, walls and step.
TEST(DirectShearCli, ExpandedPreparationIsTheDriversSubRun) {
  const auto m = open_multi_run(example(), {});
  ASSERT_TRUE(m.has_value());
  const std::vector<std::string> docs =
      documents(kDirectShearRuns.expand(m->rd, m->root, m->base_dir));
  ASSERT_EQ(docs.size(), 8u);  // 2 packings x (1 preparation + 3 normal stresses)
  const DirectShearSpec s = read_direct_shear(m->rd, m->root);
  const Case printed = load_case_text(docs[4], "prep_loose.yaml", m->base_dir);
  const Case driver =
      load_case_tree(m->rd, preparation_case(m->root, s, Packing::loose), "driver", m->base_dir);
  EXPECT_NE(docs[4].find("# sub-run prep_loose "), std::string::npos) << docs[4];
  ASSERT_EQ(printed.state.particles.size(), driver.state.particles.size());
  ASSERT_GT(printed.state.particles.size(), 1000u);
  for (size_t q = 0; q < printed.state.particles.size(); q += 97) {
    EXPECT_EQ(printed.state.particles.x[q].z, driver.state.particles.x[q].z);
    EXPECT_EQ(printed.state.particles.radius[q], driver.state.particles.radius[q]);
  }
  EXPECT_EQ(printed.model.dt, driver.model.dt);
  EXPECT_EQ(printed.model.t_end, driver.model.t_end);
  EXPECT_EQ(printed.model.walls.size(), 4u);
  // the printed document is the driver's case (its text, comment aside, is the same tree)
  EXPECT_EQ(expand_case_text(docs[4], "prep_loose.yaml", m->base_dir), driver.text);
}

// The command line: expand and check take --set for direct_shear as for any case.
TEST(DirectShearCli, CommandLine) {
  const fs::path dir =
      fs::temp_directory_path() / ("sg_direct_shear_cli_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" " + args + " > \"" +
                            (dir / "out.txt").string() + "\" 2> \"" + (dir / "err.txt").string() +
                            "\"";
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  auto slurp = [&](const char* name) {
    std::ifstream in(dir / name);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string f = "\"" + example() + "\"";
  EXPECT_EQ(run("expand " + f + " --set \"scenario.normal_stress=[4 kPa]\" --set scenario.seed=2"),
            0)
      << slurp("err.txt");
  const auto m =
      open_multi_run(example(), sets({"scenario.normal_stress=[4 kPa]", "scenario.seed=2"}));
  EXPECT_EQ(slurp("out.txt"), kDirectShearRuns.expand(m->rd, m->root, m->base_dir));
  EXPECT_EQ(documents(slurp("out.txt")).size(), 4u);
  EXPECT_EQ(run("check " + f + " --set scenario.seed=3"), 0) << slurp("err.txt");
  EXPECT_EQ(slurp("out.txt"), example() + ": ok (direct_shear scenario)\n");
  EXPECT_EQ(run("check " + f + " --set scenario.g_level=-1"), 2);
  EXPECT_EQ(slurp("err.txt"),
            "error: --set scenario.g_level: key 'scenario.g_level': must be > 0 (in G)\n");
  EXPECT_EQ(run("run " + f + " --set scenario.g_level=-1 --out \"" + (dir / "o").string() + "\""),
            2);
  EXPECT_FALSE(fs::exists(dir / "o"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sg::scenario
