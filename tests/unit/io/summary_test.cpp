// summary.json: the one writer of every run's and scenario's summary, and its read-back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/io/json.hpp"
#include "sandglass/io/output.hpp"

namespace sg {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Summary, ResultsTextsAndTablesReadBackAndRewriteByteForByte) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sg_summary_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  RunSummary s;
  s.status = "completed";
  s.n_particles = 12;
  s.steps = 3400;
  s.time_step = 1.25e-6;
  s.simulated_time = 4.25e-3;
  s.warnings = {"a \"quoted\" warning"};
  s.results = {{"peak_shear_strength_pa", 6467.5}, {"cohesion_pa", std::nan("")}};
  s.result_texts = {{"scenario", "direct_shear"}};
  s.tables = {{"runs",
               {{{"packing", json_string("dense")}, {"normal_stress_target_pa", json_number(5e3)}},
                {{"packing", json_string("loose")}, {"status", json_string("failed")}}}},
              {"empty", {}}};
  write_summary(dir.string(), s);
  const std::string first = slurp((dir / "summary.json").string());

  const RunSummary r = read_summary(dir.string());
  EXPECT_EQ(r.steps, 3400);
  EXPECT_EQ(r.warnings, s.warnings);
  ASSERT_EQ(r.results.size(), 2u);
  EXPECT_EQ(r.results[0].second, 6467.5);
  EXPECT_TRUE(std::isnan(r.results[1].second));
  ASSERT_EQ(r.result_texts.size(), 1u);
  EXPECT_EQ(r.result_texts[0].second, "direct_shear");
  ASSERT_EQ(r.tables.size(), 2u);
  EXPECT_EQ(r.tables[0].first, "runs");
  ASSERT_EQ(r.tables[0].second.size(), 2u);
  EXPECT_EQ(r.tables[0].second[0], s.tables[0].second[0]);
  EXPECT_EQ(r.tables[0].second[1], s.tables[0].second[1]);
  EXPECT_TRUE(r.tables[1].second.empty());

  write_summary(dir.string(), r);  // what was read writes the same bytes
  EXPECT_EQ(slurp((dir / "summary.json").string()), first);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sg
