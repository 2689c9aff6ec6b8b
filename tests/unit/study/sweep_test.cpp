// The sweep study kind (study/sweep.hpp): the grid's order, the statistics of a point, jammed and
// failed runs kept out of the means, the file's errors at their line, the outputs read back as
// JSON and CSV. The real engine's sweep is in study_engine_test.cpp.
#include "sandglass/study/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"

namespace sg::study {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A run's value: rate = 10 G^0.5 (1 + 0.01 (seed - 2)) / (1 + fraction), the discharged fraction
// 0.2 where fraction >= 5 (a jam), a failure at G = 0.5.
class TableExecutor : public Executor {
 public:
  std::vector<RunResult> execute(const std::vector<RunRequest>& batch) override {
    std::vector<RunResult> out;
    for (const RunRequest& q : batch) {
      double G = 1.0, f = 0.0;
      int seed = 0;
      std::string id;
      for (const Override& o : q.sets) {
        id += o.path + "=" + o.value + ";";
        if (o.path == "scenario.g_level") G = std::stod(o.value);
        if (o.path == "scenario.seed") seed = std::stoi(o.value);
        if (o.path == "interactions[0].adhesion.fraction") f = std::stod(o.value);
      }
      ++made;
      RunResult r;
      r.key = run_key(id);
      r.status = G == 0.5 ? "failed" : "completed";
      if (!r.ok()) r.message = "synthetic failure";
      r.values["rate"] = 10.0 * std::sqrt(G) * (1.0 + 0.01 * (seed - 2)) / (1.0 + f);
      r.values["discharged_fraction"] = f >= 5.0 ? 0.2 : 1.0;
      out.push_back(r);
    }
    return out;
  }
  int runs_made() const override { return made; }
  int made = 0;
};

SweepDef parse(const std::string& text) {
  return parse_sweep(YAML::Load(text), "s.yaml", ".");
}

const char* kSweep = R"(kind: sweep
case: case.yaml
grid:
  scenario.g_level: [1.0, 0.5, 0.25]
  interactions[0].adhesion.fraction: [0, 1, 5]
seeds: 3
keys: [rate, no_such_key]
)";

TEST(Sweep, GridPointsAreRowMajorLastAxisFastest) {
  const SweepDef d = parse(kSweep);
  const auto p = grid_points(d);
  ASSERT_EQ(p.size(), 9u);
  EXPECT_EQ(p[0], (std::vector<size_t>{0, 0}));
  EXPECT_EQ(p[1], (std::vector<size_t>{0, 1}));
  EXPECT_EQ(p[3], (std::vector<size_t>{1, 0}));
  EXPECT_EQ(p[8], (std::vector<size_t>{2, 2}));
}

TEST(Sweep, KeyStatsAreTheMeanAndItsStandardError) {
  const KeyStats s = key_stats({1.0, 2.0, 6.0, NAN});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  // sd = sqrt(((1-3)^2 + (2-3)^2 + (6-3)^2) / 2) = sqrt(7); stderr = sd / sqrt(3)
  EXPECT_DOUBLE_EQ(s.stderr_, std::sqrt(7.0 / 3.0));
  EXPECT_EQ(key_stats({4.0}).stderr_, 0.0);
  EXPECT_TRUE(std::isnan(key_stats({}).mean));
  EXPECT_EQ(key_stats({NAN}).n, 0);
}

TEST(Sweep, PointsAverageCompletedRunsAndCountJamsAndFailures) {
  TableExecutor ex;
  const SweepResults r = run_sweep(parse(kSweep), ex);
  ASSERT_EQ(r.runs.size(), 27u);
  ASSERT_EQ(r.points.size(), 9u);
  EXPECT_EQ(ex.made, 27);
  // G = 1, fraction 1: seeds 1, 2, 3 give 5 x (0.99, 1, 1.01): mean 5, stderr 0.05 / sqrt(3)
  const SweepPoint& p = r.points[1];
  EXPECT_EQ(p.completed, 3);
  EXPECT_DOUBLE_EQ(p.stats[0].mean, 5.0);
  EXPECT_NEAR(p.stats[0].stderr_, 0.05 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(p.stats[0].n, 3);
  EXPECT_EQ(p.stats[1].n, 0);  // a key no run gave: counted as absent, not as 0
  EXPECT_TRUE(std::isnan(p.stats[1].mean));
  // fraction 5 jams: counted, not averaged
  EXPECT_EQ(r.points[2].jammed, 3);
  EXPECT_EQ(r.points[2].completed, 0);
  EXPECT_EQ(r.points[2].stats[0].n, 0);
  // G = 0.5 fails at every fraction
  for (size_t k = 3; k < 6; ++k) EXPECT_EQ(r.points[k].failed, 3);
  // seeds 1..3 in order, and each run at its point
  EXPECT_EQ(r.runs[0].seed, 1);
  EXPECT_EQ(r.runs[2].seed, 3);
  EXPECT_EQ(r.runs[3].point, (std::vector<size_t>{0, 1}));
}

TEST(Sweep, JamNoneCountsNoRunAsJammed) {
  std::string t = kSweep;
  t += "jam: none\n";
  TableExecutor ex;
  const SweepResults r = run_sweep(parse(t), ex);
  EXPECT_EQ(r.points[2].jammed, 0);
  EXPECT_EQ(r.points[2].completed, 3);
}

TEST(Sweep, OutputsReadBackAsJsonAndCsv) {
  TableExecutor ex;
  const SweepResults r = run_sweep(parse(kSweep), ex);
  const fs::path out = fs::path(testing::TempDir()) / ("sweep_out_" + std::to_string(getpid()));
  fs::remove_all(out);
  const std::string table = write_sweep_outputs(r, out.string(), false);
  EXPECT_NE(table.find("9 points x 3 seed(s), 27 runs"), std::string::npos) << table;
  const YAML::Node j = YAML::LoadFile((out / "study.json").string());  // JSON is YAML
  EXPECT_EQ(j["kind"].as<std::string>(), "sweep");
  ASSERT_EQ(j["points"].size(), 9u);
  const YAML::Node p = j["points"][1];
  EXPECT_EQ(p["values"]["scenario.g_level"].as<double>(), 1.0);
  EXPECT_EQ(p["values"]["interactions[0].adhesion.fraction"].as<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p["rate"].as<double>(), 5.0);
  EXPECT_NEAR(p["rate_stderr"].as<double>(), 0.05 / std::sqrt(3.0), 1e-9);
  EXPECT_EQ(p["rate_n"].as<int>(), 3);
  EXPECT_TRUE(p["no_such_key"].IsNull());
  EXPECT_EQ(j["points"][2]["jammed"].as<int>(), 3);
  ASSERT_EQ(j["runs"].size(), 27u);
  EXPECT_EQ(j["runs"][2]["status"].as<std::string>(), "completed");
  EXPECT_EQ(j["runs"][6]["status"].as<std::string>(), "jammed");
  EXPECT_EQ(j["runs"][9]["status"].as<std::string>(), "failed");
  // points.csv: a header and a row per point, the columns of every key
  std::istringstream csv(slurp(out / "points.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "\"scenario.g_level\",\"interactions[0].adhesion.fraction\",rate,rate_stderr,rate_n,"
            "no_such_key,no_such_key_stderr,no_such_key_n,completed,jammed,failed");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 9);
  EXPECT_TRUE(fs::exists(out / "results.csv"));
  EXPECT_TRUE(fs::exists(out / "report.html"));
  fs::remove_all(out);
}

TEST(Sweep, FileErrorsNameTheLineAndKey) {
  auto fails = [](const std::string& text, int line, const std::string& key) {
    try {
      parse(text);
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  fails("kind: sweep\ncase: c.yaml\ngrid: {a.b: [1]}\nkeys: [x]\nseedz: 2\n", 5, "seedz");
  fails("kind: sweep\ncase: c.yaml\nkeys: [x]\n", 1, "grid");
  fails("kind: sweep\ncase: c.yaml\ngrid:\n  a.b: []\nkeys: [x]\n", 4, "grid.a.b");
  fails("kind: sweep\ncase: c.yaml\ngrid:\n  a.b: [1, 2, 1]\nkeys: [x]\n", 4, "grid.a.b");
  fails("kind: sweep\ncase: c.yaml\ngrid:\n  'a b': [1]\nkeys: [x]\n", 4, "grid.a b");
  fails("kind: sweep\ncase: c.yaml\ngrid:\n  scenario.seed: [1]\nkeys: [x]\n", 4,
        "grid.scenario.seed");
  fails("kind: sweep\ncase: c.yaml\nset: {a.b: 1}\ngrid:\n  a.b: [1]\nkeys: [x]\n", 5, "grid.a.b");
  fails("kind: sweep\ncase: c.yaml\ngrid: {a.b: [1]}\nkeys: [x]\nseeds: 0\n", 5, "seeds");
  fails("kind: sweep\ncase: c.yaml\ngrid: {a.b: [1]}\n", 1, "keys");
  fails("kind: sweep\ncase: c.yaml\ngrid: {a.b: [1]}\nkeys: [x]\njam: {key: d, above: 1}\n", 5,
        "jam.above");
}

}  // namespace
}  // namespace sg::study
