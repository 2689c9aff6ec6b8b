// Re-analysis of a finished run (run/reanalyse.hpp) and the study's use of it: a stored run whose
// results come from an older analysis gets its analysis re-run on its final state, without its
// steps; summary.json reads back to what was written. One small real hourglass run (~290 beads,
// a few seconds of one core): label heavy.
#include "sandglass/run/reanalyse.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/run_file.hpp"
#include "sandglass/study/executor.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

const std::string kSmall = R"(materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34, dynamic_friction: 0.34,
     rolling: {model: type_c, coefficient: 0.13, damping: 0.3}}
  - {materials: [alumina, glass], restitution: 0.3, static_friction: 0.33, dynamic_friction: 0.33,
     rolling: {model: type_c, coefficient: 0.13, damping: 0.3}}
scenario:
  type: hourglass
  coarse_grain: 6
  mass: 2 g
  chamber_width: 16 mm
  total_length: 40 mm
  throat_width: 8 mm
  thickness: 6.5 mm
  plot: false
output: {vtk: false, walls_csv: false}
)";

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double result(const RunSummary& s, const std::string& k) {
  for (const auto& [key, v] : s.results)
    if (key == k) return v;
  return NAN;
}

// One run made once for the tests below (they change copies of its folder).
const std::string& finished_run() {
  static const std::string dir = [] {
    const fs::path base = fs::temp_directory_path() / ("sg_reanalyse_" + std::to_string(getpid()));
    fs::remove_all(base);
    fs::create_directories(base);
    { std::ofstream(base / "case.yaml") << kSmall; }
    RunOptions o;
    o.progress = false;
    o.threads = 1;
    o.out_dir = (base / "run").string();
    run_file((base / "case.yaml").string(), {}, o, false);
    return o.out_dir;
  }();
  return dir;
}

std::string copy_of_run(const std::string& name) {
  const std::string to = fs::path(finished_run()).parent_path() / name;
  fs::remove_all(to);
  fs::copy(finished_run(), to, fs::copy_options::recursive);
  return to;
}

TEST(Reanalyse, SummaryReadsBackToTheBytesWritten) {
  const std::string dir = copy_of_run("round_trip");
  const std::string before = text_of(dir + "/summary.json");
  const RunSummary s = read_summary(dir);
  EXPECT_EQ(s.status, "completed");
  EXPECT_FALSE(s.phases.empty());
  EXPECT_TRUE(std::isfinite(result(s, "mass_flow_rate_g_per_s")));
  write_summary(dir, s);
  EXPECT_EQ(text_of(dir + "/summary.json"), before);
  EXPECT_THROW(read_summary(dir + "/no_such"), RunError);
}

TEST(Reanalyse, ARunOfAnOlderAnalysisIsReanalysedFromItsFinalState) {
  const RunSummary fresh = read_summary(finished_run());
  // the engine writes the version of the analysis that made the results
  EXPECT_EQ(stored_analysis_version(fresh), current_analysis_version(fresh));
  EXPECT_GE(current_analysis_version(fresh), 1);
  const double rate = result(fresh, "mass_flow_rate_g_per_s");
  const double steady = result(fresh, "steady_mass_flow_rate_g_per_s");
  ASSERT_TRUE(std::isfinite(rate));

  // a stored run as an older analysis left it: other numbers, a warning of its own, no version
  const std::string dir = copy_of_run("old_analysis");
  RunSummary old = fresh;
  std::erase_if(old.results, [](const auto& kv) { return kv.first == "analysis_version"; });
  for (auto& [k, v] : old.results)
    if (k == "mass_flow_rate_g_per_s") v = 1.0;
  old.warnings.push_back("hourglass: a warning of the old analysis");
  old.warnings.push_back("a warning of the run itself");
  write_summary(dir, old);
  const int64_t steps = old.steps;

  std::optional<study::RunResult> r = study::read_finished_run(dir);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get("mass_flow_rate_g_per_s").value_or(NAN), 1.0);
  bool stale = true;
  EXPECT_TRUE(study::refresh_analysis(*r, stale));
  EXPECT_FALSE(stale);
  // the analysis ran again on the same final state and series: the same numbers (the flip's
  // times come back from summary.json with 14 digits, so allow for the last digits)
  EXPECT_NEAR(r->get("mass_flow_rate_g_per_s").value_or(NAN), rate, 1e-10 * rate);
  EXPECT_NEAR(r->get("steady_mass_flow_rate_g_per_s").value_or(NAN), steady, 1e-10 * steady);
  const RunSummary now = read_summary(dir);
  EXPECT_EQ(stored_analysis_version(now), current_analysis_version(now));
  EXPECT_EQ(now.steps, steps);  // not rerun
  bool kept_run_warning = false;
  for (const std::string& w : now.warnings) {
    EXPECT_NE(w, "hourglass: a warning of the old analysis");
    kept_run_warning = kept_run_warning || w == "a warning of the run itself";
  }
  EXPECT_TRUE(kept_run_warning);
  // current now: a second look changes nothing
  EXPECT_FALSE(study::refresh_analysis(*r, stale));
  EXPECT_FALSE(stale);
}

TEST(Reanalyse, WithoutItsFinalStateAnOldRunIsReportedStale) {
  const std::string dir = copy_of_run("no_checkpoint");
  RunSummary old = read_summary(dir);
  std::erase_if(old.results, [](const auto& kv) { return kv.first == "analysis_version"; });
  write_summary(dir, old);
  fs::remove(dir + "/checkpoint.bin");
  std::optional<study::RunResult> r = study::read_finished_run(dir);
  ASSERT_TRUE(r);
  const double rate = r->get("mass_flow_rate_g_per_s").value_or(NAN);
  bool stale = false;
  EXPECT_FALSE(study::refresh_analysis(*r, stale));
  EXPECT_TRUE(stale);
  EXPECT_EQ(r->get("mass_flow_rate_g_per_s").value_or(NAN), rate);
  EXPECT_THROW(reanalyse_run(dir), RunError);
}

// A final state this engine cannot read (a checkpoint of a format version it does not know) is
// as good as none: the run is reused as stale, and the study goes on.
TEST(Reanalyse, WithAnUnreadableFinalStateAnOldRunIsReportedStale) {
  const std::string dir = copy_of_run("unreadable_checkpoint");
  RunSummary old = read_summary(dir);
  std::erase_if(old.results, [](const auto& kv) { return kv.first == "analysis_version"; });
  write_summary(dir, old);
  std::string bytes;
  {
    std::ifstream in(dir + "/checkpoint.bin", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 12u);
  const uint32_t v = 99;
  bytes.replace(8, 4, std::string(reinterpret_cast<const char*>(&v), 4));
  std::ofstream(dir + "/checkpoint.bin", std::ios::binary) << bytes;
  std::optional<study::RunResult> r = study::read_finished_run(dir);
  ASSERT_TRUE(r);
  const double rate = r->get("mass_flow_rate_g_per_s").value_or(NAN);
  bool stale = false;
  EXPECT_FALSE(study::refresh_analysis(*r, stale));
  EXPECT_TRUE(stale);
  EXPECT_EQ(r->get("mass_flow_rate_g_per_s").value_or(NAN), rate);
}

}  // namespace
}  // namespace sg
