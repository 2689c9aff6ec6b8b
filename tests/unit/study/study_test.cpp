// The whole study (sweep, calibration, fits, validation, centrifuge comparison, report) against
// a synthetic hourglass whose answer is known: the paper's a, b, alpha and beta. Its runs are made
// in process, except where the process executor's reuse of runs is the point (the fake engine).
#include "sandglass/study/study.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sandglass/contact/impact.hpp"
#include "sandglass/core/error.hpp"
#include "sandglass/core/sphere.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/study/executor.hpp"
#include "sandglass/study/report.hpp"
#include "sandglass/study/sweep.hpp"
#include "support/synthetic_hourglass.hpp"

namespace sg::study {
namespace {

namespace fs = std::filesystem;

// Executes requests in process with the synthetic hourglass; the sets carry G, seed, the
// adhesion fraction or a linear_gravity law, the gravity mode.
class SyntheticExecutor : public Executor {
 public:
  explicit SyntheticExecutor(test::SyntheticHourglass s) : s_(s) {}
  std::vector<RunResult> execute(const std::vector<RunRequest>& batch) override {
    std::vector<RunResult> out;
    batches.push_back(batch);
    for (const RunRequest& q : batch) {
      if (!q.case_path.empty()) {  // a static test: its key grows with the adhesion's f
        RunResult r;
        double f = 0.015;
        std::string id = q.case_path;
        for (const Override& o : q.sets) {
          id += o.path + "=" + o.value + ";";
          const YAML::Node n = YAML::Load(o.value);
          if (n.IsMap() && n["fraction"]) f = std::stod(n["fraction"].Scalar());
          if (n.IsMap() && n["b"]) f = 1e6 * std::stod(n["b"].Scalar());
        }
        r.key = run_key(id);
        r.status = "completed";
        r.values["bulk_density_g_per_cm3"] = 2.1 - 0.01 * f;
        statics_seen.push_back(q);
        out.push_back(r);
        continue;
      }
      double G = 1.0, f = 0.015, la = NAN, lb = NAN, mref = 0.0;
      int seed = 1;
      bool centrifuge = false;
      std::string id;
      for (const Override& o : q.sets) {
        seen.push_back(o);
        id += o.path + "=" + o.value + ";";
        if (o.path == "scenario.g_level") G = std::stod(o.value);
        if (o.path == "scenario.seed") seed = std::stoi(o.value);
        if (o.path == "interactions[0].adhesion.fraction") f = std::stod(o.value);
        if (o.path == "scenario.gravity_mode") centrifuge = o.value == "centrifuge";
        if (o.path == "interactions[0].adhesion") {
          // a flow map: its numbers lead their scalars ("7.31e-06 N" reads as 7.31e-06)
          const YAML::Node n = YAML::Load(o.value);
          if (n["a"]) la = std::stod(n["a"].Scalar());
          if (n["b"]) lb = std::stod(n["b"].Scalar());
          if (n["reference_mass"]) mref = std::stod(n["reference_mass"].Scalar());
          if (n["fraction"]) f = std::stod(n["fraction"].Scalar());
        }
      }
      RunResult r;
      r.key = run_key(id);
      r.status = "completed";
      if (fail_at > 0 && std::fabs(G - fail_at) < 1e-12) {
        r.status = "failed";
        r.message = "synthetic failure";
      }
      const double v =
          std::isfinite(la) ? s_.rate_linear(G, la, lb, mref, seed) : s_.rate(G, f, seed);
      r.values["mass_flow_rate_g_per_s"] = v * (centrifuge ? 0.97 : 1.0);
      r.values["angle_of_repose_deg"] = 24.0 + 2.0 * G;
      r.values["angle_of_repose_left_deg"] = 24.0 + 2.0 * G;
      if (!centrifuge) r.values["angle_of_repose_right_deg"] = 24.0 + 2.0 * G;  // one flank
      r.values["coarse_grain"] = s_.coarse_grain;
      if (adhesion_factor > 0.0) r.values["adhesion_coarse_grain_factor"] = adhesion_factor;
      // a clog: above jam_factor times the level's f*, the upper part never empties
      r.values["discharged_fraction"] =
          jam_factor > 0.0 && !std::isfinite(la) && f > jam_factor * s_.f_star(G) ? 0.3 : 1.0;
      r.wall_seconds = 10.0 / std::sqrt(G);  // a run's cost ~ its simulated time ~ 1 / sqrt(G)
      ++runs_;
      out.push_back(r);
    }
    return out;
  }
  int runs_made() const override { return runs_; }
  double fail_at = 0.0;
  double jam_factor = 0.0;               // > 0: runs jam above jam_factor f*(G)
  double adhesion_factor = 0.0;          // > 0: the summaries state this coarse-graining factor
  std::vector<Override> seen;            // every set of every request
  std::vector<RunRequest> statics_seen;  // every static test's request
  std::vector<std::vector<RunRequest>> batches;  // every batch, in order

 private:
  test::SyntheticHourglass s_;
  int runs_ = 0;
};

StudyDef tight_study() {
  StudyDef d = load_study_text(
      "calibration:\n  - {tolerance: 0.002, max_runs: 12, replicates: 1}\n"
      "centrifuge: {level: 0.38, radius: 0.5 m}\n",
      "test.yaml", ".");
  return d;
}

TEST(Study, RecoversThePapersLawsFromTheSyntheticHourglass) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  const StudyResults r = run_study(tight_study(), ex);
  ASSERT_EQ(r.levels.size(), 6u);
  for (const LevelResult& L : r.levels) {
    EXPECT_TRUE(L.calibrated) << L.G << ": " << L.stages[0].finder.message;
    // |v/target - 1| <= 0.2 % -> |ln f/f*| <= ln(1.002)/0.3 = 0.67 %
    EXPECT_NEAR(L.f_adh / s.f_star(L.G), 1.0, 0.0067) << "G = " << L.G;
  }
  ASSERT_TRUE(r.force_fit.ok);
  // forces within 0.67 % each: a within that of 7.31 uN, b within 0.67 % of the largest force
  EXPECT_NEAR(r.force_fit.slope, 7.31e-6, 0.0067 * 7.4e-6);
  EXPECT_NEAR(r.force_fit.intercept, 0.09e-6, 0.0067 * 7.4e-6);
  EXPECT_GT(r.force_fit.r2, 0.999);
  ASSERT_TRUE(r.cal_law.ok);
  EXPECT_NEAR(r.cal_law.alpha, 15.41, 15.41 * 0.004);
  EXPECT_NEAR(r.cal_law.beta, 0.0836, 0.004);
  // validation with the fitted law, no per-level tuning, lands on the target within the
  // calibration tolerance and the fit's residual (forces within 0.67 %: rates within 0.2 % x 2)
  for (const LevelResult& L : r.levels) EXPECT_NEAR(L.val_rate / L.target, 1.0, 0.006);
  // uncalibrated sweep (f = 0.015) is much faster than the law
  for (const LevelResult& L : r.levels) EXPECT_GT(L.sweep_rate, 1.5 * L.target);
  EXPECT_TRUE(r.has_centrifuge);
  EXPECT_NEAR(r.cf_centrifuge_rate / r.cf_uniform_rate, 0.97, 1e-12);
}

TEST(Study, ValidationKeepsTheCasesAdhesionDistance) {
  // the fitted law replaces the whole adhesion mapping; the case's range must come back
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  StudyDef d = tight_study();
  d.case_text =
      "interactions:\n  - {materials: [a, a], adhesion: {model: constant, fraction: 0.015, "
      "distance: 20 nm}}\n";
  const StudyResults r = run_study(d, ex);
  ASSERT_TRUE(r.force_fit.ok);
  int law = 0, distance = 0;
  for (const Override& o : ex.seen) {
    if (o.path == "interactions[0].adhesion" && o.value.find("linear_gravity") != std::string::npos)
      ++law;
    if (o.path == "interactions[0].adhesion.distance") {
      ++distance;
      EXPECT_EQ(o.value, "20 nm");
    }
  }
  EXPECT_GE(law, 6);  // the validation at six levels (and the centrifuge pair)
  EXPECT_EQ(distance, law);
}

TEST(Study, RunsNothingTwice) {
  // requests repeat (the sweep's run is the calibration's lower end; the validation at 0.38 is
  // the uniform run of the centrifuge comparison): the process executor, with child processes
  // of the fake engine (support/fake_engine.cpp, which logs each run it makes), runs each
  // distinct key once, and the same study again over the same output runs nothing
  const std::string dir = testing::TempDir() + "/study_nothing_twice_" + std::to_string(getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/case.yaml") << "scenario: {type: fake}\n";
  const std::string log = dir + "/engine.log";
  ASSERT_EQ(setenv("FAKE_ENGINE_LOG", log.c_str(), 1), 0);
  // the run directories the engine was started in, one per run it made
  auto runs_logged = [&] {
    std::vector<std::string> dirs;
    std::ifstream in(log);
    std::string what, run_dir, rank;
    while (in >> what >> run_dir >> rank) dirs.push_back(run_dir);
    return dirs;
  };
  ProcessOptions po;
  po.engine = FAKE_ENGINE;
  po.case_path = dir + "/case.yaml";
  po.out_dir = dir + "/out";
  po.workers = 2;
  po.quiet = true;
  const StudyDef d = tight_study();
  const StudyResults r = run_study(d, *make_process_executor(po));
  std::set<std::string> keys;
  for (const RunRecord& rr : r.runs) keys.insert(rr.result.key);
  ASSERT_LT(keys.size(), r.runs.size());  // the study asked for some runs more than once
  const std::vector<std::string> made = runs_logged();
  const std::set<std::string> made_once(made.begin(), made.end());
  EXPECT_EQ(made_once.size(), made.size()) << "a run directory was run twice";
  EXPECT_EQ(made.size(), keys.size());
  EXPECT_EQ(r.runs_made, static_cast<int>(keys.size()));
  for (const std::string& k : keys) EXPECT_EQ(made_once.count(po.out_dir + "/runs/" + k), 1u) << k;

  // again: every run is found finished on disk, none is made, the study asks for the same runs
  const StudyResults again = run_study(d, *make_process_executor(po));
  unsetenv("FAKE_ENGINE_LOG");
  EXPECT_EQ(again.runs_made, 0);
  EXPECT_EQ(runs_logged().size(), made.size());
  EXPECT_GE(again.runs_reused, static_cast<int>(keys.size()));
  ASSERT_EQ(again.runs.size(), r.runs.size());
  for (size_t i = 0; i < r.runs.size(); ++i) {
    EXPECT_EQ(again.runs[i].result.key, r.runs[i].result.key) << i;
    EXPECT_TRUE(again.runs[i].result.reused) << i;
  }
  fs::remove_all(dir);
}

TEST(Study, ConfirmationsValidationAndCentrifugeShareOneLastBatchWithCosts) {
  // the fit needs the calibrated values only, so the runs after it are one batch (no worker
  // waits at a barrier), each with its level's sweep wall time as the cost for longest-first
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  StudyDef d = tight_study();
  d.stages[0].max_runs = 3;  // stops on the budget: interpolated roots, which need confirming
  const StudyResults r = run_study(d, ex);
  ASSERT_FALSE(ex.batches.empty());
  const std::vector<RunRequest>& last = ex.batches.back();
  int confirm = 0, validation = 0, centrifuge = 0;
  for (const RunRequest& q : last) {
    confirm += q.label.rfind("confirm", 0) == 0;
    validation += q.label.rfind("validation", 0) == 0;
    centrifuge += q.label.rfind("centrifuge", 0) == 0;
    double G = 0.0;
    for (const Override& o : q.sets)
      if (o.path == "scenario.g_level") G = std::stod(o.value);
    EXPECT_NEAR(q.cost, 10.0 / std::sqrt(G), 1e-9) << q.label;
  }
  EXPECT_GT(confirm, 0);
  EXPECT_EQ(validation, 6);
  EXPECT_EQ(centrifuge, 1);
  // every confirmed level got its rate from the last batch
  for (const LevelResult& L : r.levels) {
    if (L.calibrated) {
      EXPECT_TRUE(std::isfinite(L.stages[0].rate)) << L.G;
    }
  }
  // the sweep, the calibration rounds, then the one last batch
  EXPECT_EQ(ex.batches.front().size(), 6u);
}

TEST(Study, UnreachableAndFailedLevelsAreReportedAndDoNotStopTheStudy) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  ex.fail_at = 0.17;
  StudyDef d = tight_study();
  d.stages[0].hi = 0.1;  // f* is 0.16..0.19: unreachable everywhere but where it fails
  const StudyResults r = run_study(d, ex);
  for (const LevelResult& L : r.levels) {
    const FinderStatus st = L.stages[0].finder.status;
    if (L.G == 0.17) {
      EXPECT_EQ(st, FinderStatus::failed);
      EXPECT_NE(L.stages[0].finder.message.find("synthetic failure"), std::string::npos);
    } else {
      EXPECT_EQ(st, FinderStatus::unreachable) << L.stages[0].finder.message;
    }
  }
  EXPECT_FALSE(r.force_fit.ok);
  EXPECT_GT(r.runs_failed, 0);
  // the report is still written, and says so
  const std::string out = testing::TempDir() + "/study_unreachable";
  std::filesystem::remove_all(out);
  write_report(r, out, false);
  std::ifstream in(out + "/report.html");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("not reachable in the range"), std::string::npos);
  EXPECT_NE(ss.str().find("synthetic failure"), std::string::npos);
}

// The report's comparison with the coarse-grain convergence study: the rows of no adhesion and
// of this study's own rule (stress: the runs' adhesion factor is 1 / k), at this study's k and
// extrapolated to k -> 1, copied from the convergence.json it names.
TEST(Study, ReportStandsAgainstTheConvergenceStudy) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  StudyResults r = run_study(tight_study(), ex);
  for (LevelResult& L : r.levels) {
    L.coarse_grain = 6.0;
    L.adhesion_factor = 1.0 / 6.0;
  }
  r.def.convergence_path = "conv.json";
  r.def.convergence_text = R"({"runs": 12, "low_g": 0.063, "adhesions": [
    {"adhesion": "none", "name": "no adhesion", "k": [
      {"k": 6, "R_rate": {"mean": 1.109, "se": 0.02}, "beta_rate": {"mean": -0.037, "se": 0.006},
       "rel_1g": 1.0, "rel_low": 1.0, "jammed_1g": 0, "jammed_low": 0},
      {"k": 4, "R_rate": {"mean": 1.107, "se": 0.017}, "beta_rate": null, "rel_1g": 1.0,
       "rel_low": 1.0, "jammed_1g": 0, "jammed_low": 0}],
     "extrapolated_k1": {"R_rate": {"mean": 1.103, "se": null}, "beta_rate": {"mean": -0.036, "se": null}}},
    {"adhesion": "bond f=34", "name": "7.3 uN, bond rule", "k": [], "extrapolated_k1": {}},
    {"adhesion": "stress f=2.56", "name": "0.55 uN, stress rule", "k": [
      {"k": 6, "R_rate": {"mean": 1.007, "se": 0.012}, "beta_rate": {"mean": -0.002, "se": 0.004},
       "rel_1g": 1.0, "rel_low": 0.908, "jammed_1g": 0, "jammed_low": 0}],
     "extrapolated_k1": {"R_rate": {"mean": 0.896, "se": 0.03}, "beta_rate": {"mean": 0.04, "se": 0.012}}}]})";
  const std::string out = testing::TempDir() + "/study_convergence";
  std::filesystem::remove_all(out);
  write_report(r, out, false);
  const YAML::Node c = YAML::LoadFile(out + "/study.json")["convergence"];
  ASSERT_TRUE(c.IsMap());
  EXPECT_EQ(c["rule"].as<std::string>(), "stress");
  EXPECT_EQ(c["coarse_grain"].as<double>(), 6.0);
  EXPECT_EQ(c["runs"].as<int>(), 12);
  ASSERT_EQ(c["adhesions"].size(), 2u);  // the bond-rule entry is another rule's
  const YAML::Node none = c["adhesions"][0], st = c["adhesions"][1];
  EXPECT_EQ(none["adhesion"].as<std::string>(), "none");
  EXPECT_EQ(none["k_measured"].as<std::string>(), "6, 4");
  EXPECT_EQ(none["R_at_k"].as<double>(), 1.109);
  EXPECT_EQ(none["R_k1"].as<double>(), 1.103);
  EXPECT_TRUE(none["R_k1_stderr"].IsNull());  // none in the file: written as null
  EXPECT_EQ(st["adhesion"].as<std::string>(), "stress f=2.56");
  EXPECT_EQ(st["beta_at_k"].as<double>(), -0.002);
  EXPECT_EQ(st["beta_k1"].as<double>(), 0.04);
  EXPECT_EQ(st["beta_k1_stderr"].as<double>(), 0.012);
  EXPECT_EQ(st["rel_rate_low_g_at_k"].as<double>(), 0.908);
  std::ifstream page(out + "/report.html");
  std::stringstream hs;
  hs << page.rdbuf();
  EXPECT_NE(hs.str().find("Against the coarse-grain convergence study"), std::string::npos);
  EXPECT_NE(hs.str().find("0.896 &plusmn; 0.030"), std::string::npos);
}

// The shipped default names the convergence.json in git; the built-in default carries its copy;
// a missing file is refused at its key.
TEST(StudyFile, ConvergenceFileIsReadOrRefused) {
  const StudyDef d =
      load_study_file(std::string(SANDGLASS_SOURCE_DIR) + "/examples/study/study.yaml");
  EXPECT_NE(d.convergence_text.find("\"adhesions\""), std::string::npos);
  const StudyDef b = load_study_text(default_study_text(), kBuiltInStudyName, ".");
  EXPECT_EQ(b.convergence_text, d.convergence_text);  // the same file, compiled in
  try {
    load_study_text("convergence: no/such.json\n", "s.yaml", ".");
    FAIL() << "a missing convergence file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "convergence");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

TEST(Study, ReportFilesHoldTheNumbers) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  const StudyResults r = run_study(tight_study(), ex);
  const std::string out = testing::TempDir() + "/study_report";
  std::filesystem::remove_all(out);
  write_report(r, out, false);
  for (const char* f : {"results.csv", "levels.csv", "study.json", "report.html"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  // study.json parsed (JSON is YAML), not searched: each fitted number is a finite number equal
  // to the fit's, and the real-bead force and the fit block agree with it
  const YAML::Node j = YAML::LoadFile(out + "/study.json");
  ASSERT_TRUE(r.force_fit.ok);
  for (const char* k : {"alpha", "beta", "a", "b", "r2", "a_stderr", "b_stderr"}) {
    ASSERT_TRUE(j[k].IsScalar()) << k;
    EXPECT_TRUE(std::isfinite(j[k].as<double>())) << k;
  }
  EXPECT_NEAR(j["a"].as<double>(), r.force_fit.slope, 1e-9 * std::fabs(r.force_fit.slope));
  EXPECT_NEAR(j["b"].as<double>(), r.force_fit.intercept, 1e-9 * std::fabs(r.force_fit.intercept));
  EXPECT_NEAR(j["r2"].as<double>(), r.force_fit.r2, 1e-9);
  EXPECT_NEAR(j["a_uN"].as<double>(), r.force_fit.slope * 1e6,
              1e-9 * std::fabs(r.force_fit.slope * 1e6));
  EXPECT_NEAR(j["force_fit"]["a_N"].as<double>(), r.force_fit.slope,
              1e-9 * std::fabs(r.force_fit.slope));
  EXPECT_EQ(j["force_fit"]["ok"].as<bool>(), true);
  EXPECT_EQ(j["force_fit"]["n"].as<int>(), r.force_fit.n);
  // the synthetic centrifuge run's heap has one flank: the report says so, once in the runs'
  // table and once under the centrifuge comparison; no other run is flagged
  std::ifstream page(out + "/report.html");
  std::stringstream hs;
  hs << page.rdbuf();
  const std::string html = hs.str();
  size_t flagged = 0;
  for (size_t at = html.find("AoR from one flank only"); at != std::string::npos;
       at = html.find("AoR from one flank only", at + 1))
    ++flagged;
  EXPECT_EQ(flagged, 1u);
  EXPECT_NE(html.find("The centrifuge run's angle of repose comes from one flank"),
            std::string::npos);
  EXPECT_EQ(html.find("The uniform run's angle of repose comes from one flank"), std::string::npos);
}

// Runs above 1.5 f*(G) jam (the hourglass clogs: discharged_fraction 0.3). The calibration still
// finds f* at every level (its range's top end jams), no jammed rate enters a mean, and the
// jams are counted; with the sweep at a jamming adhesion the level's sweep rate is no number.
TEST(Study, JammedRunsAreAnOutcomeTheCalibrationUses) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  ex.jam_factor = 1.5;
  const StudyResults r = run_study(tight_study(), ex);
  int jams = 0;
  for (const LevelResult& L : r.levels) {
    EXPECT_TRUE(L.calibrated) << L.G << ": " << L.stages[0].finder.message;
    EXPECT_NEAR(L.f_adh / s.f_star(L.G), 1.0, 0.0067) << "G = " << L.G;
    for (const FinderPoint& p : L.stages[0].points) {
      if (p.jammed > 0) {
        ++jams;
        EXPECT_GT(p.x, 1.5 * s.f_star(L.G));
        EXPECT_TRUE(p.values.empty());
      }
    }
  }
  EXPECT_GT(jams, 0);  // the range's top end (f = 1) is past 1.5 f* at every level
  // a sweep whose own adhesion jams: counted, not averaged
  SyntheticExecutor ex2(s);
  ex2.jam_factor = 0.01;  // everything jams
  StudyDef d = tight_study();
  d.sweep_seeds = 2;
  d.stages.clear();
  const StudyResults r2 = run_study(d, ex2);
  for (const LevelResult& L : r2.levels) {
    EXPECT_EQ(L.sweep_jammed, 2);
    EXPECT_EQ(L.sweep_n, 0);
    EXPECT_TRUE(std::isnan(L.sweep_rate));
  }
}

// Ratio targets: the 1 G level keeps the case's own adhesion (0.015 here, not f*(1) = 0.16), and
// every other level is calibrated to the anchor's rate times G^(beta + 0.5). The synthetic rate
// is v = law(G) (f*(G) / f)^0.3, so level G's root f solves (f*(G) / f)^0.3 = (f*(1) / 0.015)^0.3
// (the anchor's excess carried to every level): f = f*(G) 0.015 / f*(1).
TEST(Study, RatioTargetsAnchorAt1GAndCarryItsRateToEveryLevel) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  StudyDef d = load_study_text(
      "targets: {mode: ratio}\ncalibration:\n  - {tolerance: 0.002, max_runs: 12, replicates: 1,"
      " range: [0.001, 1.0]}\ncentrifuge: false\nvalidation: false\n",
      "ratio.yaml", ".");
  d.case_text =
      "interactions:\n  - materials: [a, a]\n    adhesion: {model: constant, fraction: 0.015}\n";
  ASSERT_TRUE(d.ratio_targets);
  const StudyResults r = run_study(d, ex);
  const LevelResult* one = nullptr;
  for (const LevelResult& L : r.levels)
    if (L.G == 1.0) one = &L;
  ASSERT_NE(one, nullptr);
  EXPECT_EQ(one->stages[0].finder.status, FinderStatus::converged);
  EXPECT_EQ(one->f_adh, 0.015);  // the case's own
  EXPECT_EQ(one->target, one->sweep_rate);
  for (const LevelResult& L : r.levels) {
    EXPECT_NEAR(L.target, one->sweep_rate * std::pow(L.G, d.beta + 0.5), 1e-9 * L.target);
    if (L.G == 1.0) continue;
    EXPECT_TRUE(L.calibrated) << L.G << ": " << L.stages[0].finder.message;
    const double expect = s.f_star(L.G) * 0.015 / s.f_star(1.0);
    EXPECT_NEAR(L.f_adh / expect, 1.0, 0.0067) << "G = " << L.G;
  }
  // no run calibrated the anchor
  for (const RunRecord& rr : r.runs)
    EXPECT_FALSE(rr.phase == "calibration" && rr.G == 1.0) << "the anchor was calibrated";
  // a ratio study needs a 1 G level
  try {
    load_study_text("levels: [0.17, 0.5]\ntargets: {mode: ratio}\n", "r.yaml", ".");
    ADD_FAILURE() << "ratio targets without a 1 G level accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_EQ(e.key(), "targets.mode");
  }
}

// A case whose adhesion is stated for the real beads and scaled by the stress rule (the summary's
// adhesion_coarse_grain_factor 1 / k): the simulated pair's force is f / k G g0 m_min, the real
// pair's f G g0 m(222 um), and a_real_bead = a / (k^3 / k).
TEST(Study, TheCoarseGrainingRulesFactorEntersTheForces) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  ex.adhesion_factor = 1.0 / 6.0;
  const StudyResults r = run_study(tight_study(), ex);
  const double m_real = sg::sphere_mass(3827.0, 0.5 * 222e-6);
  for (const LevelResult& L : r.levels) {
    ASSERT_TRUE(L.calibrated) << L.G;
    EXPECT_DOUBLE_EQ(L.adhesion_factor, 1.0 / 6.0);
    const double m_cg = sg::sphere_mass(3827.0, 0.5 * 222e-6 * L.coarse_grain);
    EXPECT_NEAR(L.F, L.f_adh / 6.0 * L.G * kG0 * m_cg, 1e-12 * L.F);
    EXPECT_NEAR(L.F_real, L.f_adh * L.G * kG0 * m_real, 1e-12 * L.F_real);
  }
  const std::string out = testing::TempDir() + "/study_factor";
  std::filesystem::remove_all(out);
  write_report(r, out, false);
  const YAML::Node j = YAML::LoadFile(out + "/study.json");
  const double k3 = std::pow(r.levels.front().coarse_grain, 3.0);
  EXPECT_NEAR(j["a_real_bead"].as<double>(), r.force_fit.slope / (k3 / 6.0),
              1e-9 * std::fabs(r.force_fit.slope / (k3 / 6.0)));
}

// study.json read as JSON (YAML parses it): the fitted numbers' standard errors, per level the
// seeds and the rate's standard error, and validation_within as its definition gives it.
TEST(Study, JsonCarriesStandardErrorsAndTheValidationVerdict) {
  test::SyntheticHourglass s;
  s.noise = 0.01;  // 1 % seed scatter: standard errors to carry
  SyntheticExecutor ex(s);
  StudyDef d = tight_study();
  d.sweep_seeds = 2;
  const StudyResults r = run_study(d, ex);
  const std::string out = testing::TempDir() + "/study_json_se";
  std::filesystem::remove_all(out);
  write_report(r, out, false);
  const YAML::Node j = YAML::LoadFile(out + "/study.json");
  ASSERT_TRUE(r.force_fit.ok);
  EXPECT_NEAR(j["a_stderr"].as<double>(), r.force_fit.slope_se, 1e-9 * r.force_fit.slope_se);
  EXPECT_NEAR(j["b_stderr"].as<double>(), r.force_fit.intercept_se,
              1e-9 * r.force_fit.intercept_se);
  EXPECT_GT(j["a_stderr"].as<double>(), 0.0);
  ASSERT_TRUE(r.cal_law.ok);
  EXPECT_NEAR(j["beta_stderr"].as<double>(), r.cal_law.beta_se, 1e-9);
  EXPECT_NEAR(j["alpha_stderr"].as<double>(), r.cal_law.alpha_se, 1e-9 * r.cal_law.alpha);
  EXPECT_GT(j["beta_stderr"].as<double>(), 0.0);
  const double tol = d.stages[0].tolerance;
  ASSERT_EQ(j["levels"].size(), 6u);
  int within = 0;
  for (const YAML::Node& L : j["levels"]) {
    EXPECT_EQ(L["n_seeds"].as<int>(), 2);
    EXPECT_GT(L["rate_stderr_g_per_s"].as<double>(), 0.0);  // two seeds of a noisy synthetic
    const double val = L["validation_rate_g_per_s"].as<double>();
    const double target = L["target_g_per_s"].as<double>();
    double se = L["stages"][0]["rate_sem"].IsNull() ? 0.0 : L["stages"][0]["rate_sem"].as<double>();
    if (!(se > 0.0)) se = L["rate_stderr_g_per_s"].as<double>();
    const bool expect = std::fabs(val - target) <= tol * target + 2.0 * se;
    EXPECT_EQ(L["validation_within"].as<bool>(), expect) << "G = " << L["G"].as<double>();
    within += expect;
  }
  // the synthetic hourglass follows the fitted law exactly: the loop closes at most levels
  EXPECT_GE(within, 4);
}

TEST(StudyFile, DefaultsAreThePapers) {
  const StudyDef d = load_study_text("", "x.yaml", ".");
  EXPECT_EQ(d.levels, (std::vector<double>{0.063, 0.17, 0.38, 0.50, 0.75, 1.0}));
  EXPECT_DOUBLE_EQ(d.alpha, 15.41);
  EXPECT_DOUBLE_EQ(d.beta, 0.0836);
  ASSERT_EQ(d.stages.size(), 1u);
  EXPECT_EQ(d.stages[0].parameter, "interactions[0].adhesion.fraction");
  EXPECT_EQ(d.stages[0].match, "mass_flow_rate_g_per_s");
  EXPECT_GE(d.stages[0].hi, 0.2);
  EXPECT_NEAR(d.target_rate(1.0), 15.41, 1e-12);
}

TEST(StudyFile, ShippedPresetsLoad) {
  for (const char* f : {"study.yaml", "paper.yaml"}) {
    const StudyDef d = load_study_file(std::string(SANDGLASS_SOURCE_DIR) + "/examples/study/" + f);
    EXPECT_EQ(d.levels.size(), 6u) << f;
    EXPECT_EQ(d.case_path, "hourglass.yaml") << f;
  }
  // the paper preset runs the assumed flight geometry, not the default study's widened throat
  const StudyDef p =
      load_study_file(std::string(SANDGLASS_SOURCE_DIR) + "/examples/study/paper.yaml");
  bool throat = false;
  for (const Override& o : p.set)
    throat = throat || (o.path == "scenario.throat_width" && o.value == "6 mm");
  EXPECT_TRUE(throat);
}

// The shipped sweep presets (README: "the convergence and flip sweeps") are sweeps of the default
// study's case with the grids their comments count: convergence.yaml 3 k x 2 G x 5 adhesions = 30
// points, convergence-cluster.yaml the same with k = 2 and 1.5 added (50 points), flip.yaml 3
// flip durations x 2 G x 2 adhesions = 12 points, 5 seeds from 1 each. The cluster preset's values
// start with convergence.yaml's, as text, so the runs they share have the same keys and a cluster
// study in the same directory reuses them. Every point is a case the engine reads (its
// overrides and the first seed applied; `sandglass study` checks each axis's values only).
TEST(StudyFile, ShippedSweepsLoadWithTheirGrids) {
  const std::string dir = std::string(SANDGLASS_SOURCE_DIR) + "/examples/study";
  struct Preset {
    const char* file;
    std::vector<std::pair<std::string, size_t>> axes;  // path, number of values
    size_t points;
  };
  const std::string adhesion = "interactions[0].adhesion";
  const std::vector<Preset> presets = {
      {"convergence.yaml",
       {{"scenario.coarse_grain", 3}, {"scenario.g_level", 2}, {adhesion, 5}},
       30},
      {"convergence-cluster.yaml",
       {{"scenario.coarse_grain", 5}, {"scenario.g_level", 2}, {adhesion, 5}},
       50},
      {"flip.yaml", {{"scenario.flip_duration", 3}, {"scenario.g_level", 2}, {adhesion, 2}}, 12}};
  std::map<std::string, SweepDef> loaded;
  for (const Preset& p : presets) {
    SCOPED_TRACE(p.file);
    const std::string file = dir + "/" + p.file;
    const YAML::Node root = YAML::LoadFile(file);
    ASSERT_TRUE(root["kind"]);
    EXPECT_EQ(root["kind"].as<std::string>(), "sweep");
    const SweepDef d = parse_sweep(root, file, dir);
    EXPECT_EQ(d.case_path, "hourglass.yaml");
    EXPECT_EQ(d.seeds, 5);
    EXPECT_EQ(d.seed, 1);
    EXPECT_EQ(d.seed_key, "scenario.seed");
    EXPECT_EQ(d.jam_key, "discharged_fraction");
    EXPECT_DOUBLE_EQ(d.jam_below, 0.95);
    EXPECT_NE(std::find(d.keys.begin(), d.keys.end(), "mass_flow_rate_g_per_s"), d.keys.end());
    ASSERT_EQ(d.grid.size(), p.axes.size());
    for (size_t a = 0; a < p.axes.size(); ++a) {
      EXPECT_EQ(d.grid[a].path, p.axes[a].first);
      EXPECT_EQ(d.grid[a].values.size(), p.axes[a].second) << d.grid[a].path;
    }
    const std::vector<std::vector<size_t>> points = grid_points(d);
    EXPECT_EQ(points.size(), p.points);
    for (const std::vector<size_t>& pt : points) {
      std::vector<Override> sets = d.set;
      std::string where;
      for (size_t a = 0; a < d.grid.size(); ++a) {
        sets.push_back({d.grid[a].path, d.grid[a].values[pt[a]]});
        where += " " + d.grid[a].path + "=" + d.grid[a].values[pt[a]];
      }
      std::vector<sg::Override> engine_sets;  // the engine's own override type
      for (const Override& o : sets) engine_sets.push_back({o.path, o.value});
      engine_sets.push_back({d.seed_key, std::to_string(d.seed)});
      try {
        (void)load_case_file(dir + "/" + d.case_path, engine_sets);
      } catch (const std::exception& e) {
        ADD_FAILURE() << p.file << ":" << where << ": " << e.what();
      }
    }
    loaded.emplace(p.file, d);
  }
  ASSERT_EQ(loaded.size(), 3u);
  const SweepDef& small = loaded.at("convergence.yaml");
  const SweepDef& cluster = loaded.at("convergence-cluster.yaml");
  EXPECT_EQ(small.keys, cluster.keys);
  ASSERT_EQ(small.grid.size(), cluster.grid.size());
  for (size_t a = 0; a < small.grid.size(); ++a) {
    ASSERT_LE(small.grid[a].values.size(), cluster.grid[a].values.size());
    for (size_t v = 0; v < small.grid[a].values.size(); ++v)
      EXPECT_EQ(small.grid[a].values[v], cluster.grid[a].values[v]) << small.grid[a].path;
  }
}

// ---------------------------------------------------------------- laws fitted across the levels

// The synthetic hourglass's rate ratio v(G) / v(1 G) is the target's exactly when the force is
// its own F = a G + b: a law {linear_gravity, a: 7.31 uN} with b free on a grid must find
// b = 0.09 uN. A constant law with the local g (one f for all levels) cannot: its ratio does not
// depend on f at all (v ~ f^-0.3 at every level), and it misses the 0.063 G target by
// ((a + b / G) / (a + b))^0.3 - 1 = 5 %. 1 % seed noise, 3 seeds a point.
StudyDef laws_study() {
  return load_study_text(
      "targets: {mode: ratio}\n"
      "calibration:\n  - {tolerance: 0.05, max_runs: 2, replicates: 1}\n"
      "validation: false\ncentrifuge: false\n"
      "laws:\n"
      "  - name: linear, b free\n"
      "    adhesion: {model: linear_gravity, a: 7.31e-6}\n"
      "    parameter: b\n"
      "    values: [0.0, 0.05e-6, 0.1e-6, 0.15e-6, 0.2e-6]\n"
      "    seeds: 3\n"
      "  - name: constant, local g\n"
      "    adhesion: {model: constant, gravity: case}\n"
      "    parameter: fraction\n"
      "    values: [0.5, 1.0, 2.0]\n"
      "    seeds: 3\n",
      "laws.yaml", ".");
}

TEST(StudyLaws, FitsTheParameterAcrossAllLevelsAndRanksByAic) {
  test::SyntheticHourglass s;
  s.noise = 0.01;
  SyntheticExecutor ex(s);
  const StudyResults r = run_study(laws_study(), ex);
  ASSERT_EQ(r.laws.size(), 2u);
  const LawFit& lin = r.laws[0];
  const LawFit& con = r.laws[1];
  ASSERT_TRUE(lin.ok) << lin.message;
  std::printf(
      "[ measured ] linear: b = %.4g +- %.2g uN (truth %.4g), chi2/dof %.3g; constant: "
      "chi2/dof %.3g, worst %.2f %% at %g G; delta AIC %.1f\n",
      lin.value * 1e6, lin.value_stderr * 1e6, s.b * 1e6, lin.chi2_per_dof, con.chi2_per_dof,
      100.0 * con.worst_level_deviation, con.worst_level_G, con.delta_aic);
  EXPECT_FALSE(lin.at_edge);
  ASSERT_TRUE(std::isfinite(lin.value_stderr));
  // b within 3 standard errors of the synthetic truth, and the error small enough to mean it
  // (the 0.063 G ratio moves by 0.3 / (a G + b) ~ 0.55 per uN against ~0.8 % of seed error)
  EXPECT_NEAR(lin.value, s.b, 3.0 * lin.value_stderr);
  EXPECT_LT(lin.value_stderr, 0.05e-6);
  EXPECT_EQ(lin.dof, 4);  // 5 fitted levels (1 G is the ratio's anchor), 1 parameter
  EXPECT_EQ(lin.G.size(), 5u);
  EXPECT_LT(lin.worst_level_deviation, 0.03);
  EXPECT_EQ(lin.runs, 5 * 6 * 3);
  // chi^2 per degree of freedom of order 1 at the truth (noise only)
  EXPECT_LT(lin.chi2_per_dof, 5.0);
  // the constant law misses: 5 % at 0.063 G against ~1 % errors
  ASSERT_TRUE(con.ok) << con.message;
  EXPECT_GT(con.chi2_per_dof, 10.0);
  EXPECT_NEAR(con.worst_level_G, 0.063, 1e-12);
  EXPECT_NEAR(con.worst_level_deviation, std::pow((s.a + s.b / 0.063) / (s.a + s.b), 0.3) - 1.0,
              0.02);
  EXPECT_EQ(lin.rank, 1);
  EXPECT_EQ(con.rank, 2);
  EXPECT_EQ(lin.delta_aic, 0.0);
  EXPECT_GT(con.delta_aic, 10.0);
  // every law run carried its block with the value
  int law_runs = 0;
  for (const RunRecord& rr : r.runs) law_runs += rr.phase == "law";
  EXPECT_EQ(law_runs, 5 * 6 * 3 + 3 * 6 * 3);
}

// A value at which a level jams is no candidate; with the best value jammed the fit stays on the
// values that flowed. Jams above 1.5 f*(G): of the constant law's fractions only the smallest
// flows at every level.
TEST(StudyLaws, AJammedValueIsNoCandidate) {
  test::SyntheticHourglass s;
  s.noise = 0.01;
  SyntheticExecutor ex(s);
  ex.jam_factor = 1.5;
  StudyDef d = laws_study();
  d.laws.erase(d.laws.begin());
  const double f1 = s.f_star(1.0);  // 0.16 at k = 6
  d.laws[0].values = {0.5 * f1, 3.0 * f1, 6.0 * f1};
  const StudyResults r = run_study(d, ex);
  ASSERT_EQ(r.laws.size(), 1u);
  const LawFit& f = r.laws[0];
  EXPECT_TRUE(std::isfinite(f.grid[0].chi2));
  EXPECT_FALSE(std::isfinite(f.grid[1].chi2));
  EXPECT_FALSE(std::isfinite(f.grid[2].chi2));
  EXPECT_NE(f.grid[1].why.find("jammed"), std::string::npos) << f.grid[1].why;
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.value, 0.5 * f1);
  EXPECT_TRUE(f.at_edge);
  EXPECT_FALSE(std::isfinite(f.value_stderr));
}

// The seeds' relative scatter is pooled per level over the law's grid: two seeds a point give one
// degree of freedom each, and a point whose two seeds agree by chance had a zero error (an
// infinite or huge chi^2) before. Seeds at r (1 + e) and r (1 - e) have sd / mean = e sqrt(2): with
// e = 1 %, 0 and 3 % at the three values the pool is cv^2 = 2 (e1^2 + e2^2 + e3^2) / 3 on 3 degrees
// of freedom, and every point's standard error r cv / sqrt(2).
TEST(StudyLaws, SeedScatterIsPooledOverTheGrid) {
  StudyDef d = laws_study();
  LawDef law = d.laws[1];  // constant, fraction 0.5, 1, 2
  law.seeds = 2;
  const std::vector<double> e = {0.01, 0.0, 0.03};
  std::vector<RunResult> runs;
  for (size_t j = 0; j < law.values.size(); ++j)
    for (double G : d.levels)
      for (int s = 0; s < law.seeds; ++s) {
        RunResult r;
        r.status = "completed";
        r.values["mass_flow_rate_g_per_s"] = std::pow(G, 0.58) * (1.0 + (s ? -e[j] : e[j]));
        r.values["discharged_fraction"] = 1.0;
        runs.push_back(r);
      }
  const LawFit f = fit_law(d, law, runs);
  const double cv = std::sqrt(2.0 * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) / 3.0);
  ASSERT_EQ(f.seed_cv.size(), d.levels.size());
  for (size_t k = 0; k < d.levels.size(); ++k) {
    EXPECT_NEAR(f.seed_cv[k], cv, 1e-12 * cv);
    EXPECT_EQ(f.seed_cv_dof[k], 3);
  }
  for (const LawGridPoint& p : f.grid) {
    EXPECT_TRUE(std::isfinite(p.chi2)) << p.value << ": " << p.why;
    for (const LawLevel& L : p.levels) {
      EXPECT_NEAR(L.rate, std::pow(L.G, 0.58), 1e-12);
      EXPECT_NEAR(L.rate_se, L.rate * cv / std::sqrt(2.0), 1e-12 * L.rate);
    }
  }
  // the middle point's own scatter is zero; its error is the pool's all the same
  EXPECT_EQ(f.grid[1].levels[0].rate_sd, 0.0);
  // the same rates at every value: the same chi^2 along the grid
  EXPECT_NEAR(f.grid[0].chi2, f.grid[1].chi2, 1e-9 * f.grid[0].chi2);
  EXPECT_NEAR(f.grid[2].chi2, f.grid[1].chi2, 1e-9 * f.grid[0].chi2);
}

// Between the grid's values q comes from a response surface through every value that flowed:
// rates whose ratio is exactly target (1 + c (ln theta - ln theta*)) at every level put the
// fitted theta at theta* = 1.3, between the grid's values 1 and 2 (the best three's chi^2
// parabola did not: it saw three noisy points, not the twelve that carry the law), with chi^2 0
// and no scatter about the surface. The ±2 % seeds give the errors.
TEST(StudyLaws, TheResponseSurfaceFindsTheMinimumBetweenTheValues) {
  StudyDef d = laws_study();
  LawDef law = d.laws[1];
  law.values = {0.5, 1.0, 2.0, 4.0};
  law.seeds = 2;
  const double star = 1.3, c = 0.2;
  std::vector<RunResult> runs;
  for (double v : law.values)
    for (double G : d.levels)
      for (int s = 0; s < law.seeds; ++s) {
        const double ratio = std::fabs(G - 1.0) < 1e-12
                                 ? 1.0
                                 : d.target_ratio(G) * (1.0 + c * std::log(v / star));
        RunResult r;
        r.status = "completed";
        r.values["mass_flow_rate_g_per_s"] = 15.0 * ratio * (s ? 0.98 : 1.02);
        r.values["discharged_fraction"] = 1.0;
        runs.push_back(r);
      }
  const LawFit f = fit_law(d, law, runs);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_EQ(f.surface_points, 4);
  EXPECT_EQ(f.surface_degree, 2);
  EXPECT_FALSE(f.at_edge);
  EXPECT_NEAR(f.value, star, 1e-4 * star);
  EXPECT_NEAR(f.chi2, 0.0, 1e-6);
  EXPECT_NEAR(f.surface_chi2_per_dof, 0.0, 1e-12);
  // the error: chi^2 = sum_k (c (u - u*) / (se_q / q))^2 rises by 1 at |u - u*| ~ se / (c sqrt 5)
  ASSERT_TRUE(std::isfinite(f.value_stderr));
  EXPECT_GT(f.value_stderr, 0.0);
  EXPECT_LT(f.value_stderr, 0.5 * star);
  ASSERT_EQ(f.q.size(), 5u);
  for (size_t k = 0; k < f.q.size(); ++k) EXPECT_NEAR(f.q[k] / f.target[k], 1.0, 1e-6);
  EXPECT_LT(f.worst_level_deviation, 1e-6);
  // a jam at 4: the surface runs through the three values that flowed, a line
  for (size_t k = 0; k < 2 * d.levels.size(); ++k)
    runs[3 * d.levels.size() * 2 + k].values["discharged_fraction"] = 0.3;
  const LawFit g = fit_law(d, law, runs);
  EXPECT_EQ(g.surface_points, 3);
  EXPECT_EQ(g.surface_degree, 1);
  EXPECT_NEAR(g.value, star, 1e-4 * star);
}

TEST(StudyLaws, ReportAndStudyJsonCarryTheTable) {
  test::SyntheticHourglass s;
  s.noise = 0.01;
  SyntheticExecutor ex(s);
  const StudyResults r = run_study(laws_study(), ex);
  const fs::path out = fs::temp_directory_path() / ("sg_laws_report_" + std::to_string(getpid()));
  fs::remove_all(out);
  write_report(r, out.string(), false);
  const YAML::Node j = YAML::LoadFile((out / "study.json").string());
  ASSERT_TRUE(j["laws"].IsSequence());
  ASSERT_EQ(j["laws"].size(), 2u);
  const YAML::Node a = j["laws"][0];
  EXPECT_EQ(a["name"].as<std::string>(), "linear, b free");
  EXPECT_EQ(a["parameter"].as<std::string>(), "b");
  // (study.json's numbers carry 10 significant digits)
  EXPECT_NEAR(a["value"].as<double>(), r.laws[0].value, 1e-9 * std::fabs(r.laws[0].value));
  for (const char* k : {"value_stderr", "chi2_per_dof", "aic", "worst_level_deviation"})
    EXPECT_TRUE(std::isfinite(a[k].as<double>())) << k;
  EXPECT_EQ(a["rank"].as<int>(), 1);
  EXPECT_EQ(a["levels"].size(), 5u);
  EXPECT_EQ(a["grid"].size(), 5u);
  ASSERT_EQ(a["seed_scatter"].size(), 6u);  // every level's pooled scatter
  EXPECT_NEAR(a["seed_scatter"][0]["cv"].as<double>(), r.laws[0].seed_cv[0], 1e-9);
  EXPECT_EQ(a["seed_scatter"][0]["dof"].as<int>(), 10);  // 5 values, 3 seeds: 5 x 2
  // laws.csv: a row per law, value and level
  std::ifstream csv(out / "laws.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + (5 + 3) * 6);
  std::ifstream html(out / "report.html");
  std::stringstream ss;
  ss << html.rdbuf();
  EXPECT_NE(ss.str().find("Adhesion laws fitted across the levels"), std::string::npos);
  fs::remove_all(out);
}

// Each fitted law runs the static tests unchanged at its fitted value, beside the case's own
// adhesion; the static case gets the law's block and none of the study's own `set`.
TEST(StudyLaws, StaticTestsRunEachLawAtItsFittedValue) {
  test::SyntheticHourglass s;
  s.noise = 0.01;
  SyntheticExecutor ex(s);
  StudyDef d = laws_study();
  d.set.push_back({"scenario.mass", "1 g"});
  StaticTest t;
  t.name = "minimum bulk density";
  t.case_path =
      std::string(SANDGLASS_SOURCE_DIR) + "/examples/min_bulk_density/min_bulk_density.yaml";
  t.key = "bulk_density_g_per_cm3";
  t.reference = 2.116;
  d.statics.push_back(t);
  const StudyResults r = run_study(d, ex);
  ASSERT_EQ(ex.statics_seen.size(), 3u);  // the case's own and the two laws
  EXPECT_TRUE(ex.statics_seen[0].sets.empty());
  for (const RunRequest& q : ex.statics_seen) EXPECT_EQ(q.case_path, t.case_path);
  ASSERT_EQ(ex.statics_seen[1].sets.size(), 1u);
  EXPECT_EQ(ex.statics_seen[1].sets[0].path, "interactions[0].adhesion");
  EXPECT_EQ(ex.statics_seen[1].sets[0].value, law_block_value(d.laws[0], r.laws[0].value));
  ASSERT_EQ(r.statics_own.size(), 1u);
  EXPECT_NEAR(r.statics_own[0], 2.1 - 0.01 * 0.015, 1e-12);
  ASSERT_EQ(r.laws[0].statics.size(), 1u);
  EXPECT_NEAR(r.laws[0].statics[0], 2.1 - 0.01 * 1e6 * r.laws[0].value, 1e-9);
  // every level's AoR at the fitted value (the synthetic hourglass: 24 + 2 G)
  ASSERT_EQ(r.laws[0].aor.size(), 6u);
  for (size_t k = 0; k < 6; ++k)
    EXPECT_NEAR(r.laws[0].aor[k], 24.0 + 2.0 * r.laws[0].aor_G[k], 1e-9);
  const fs::path out = fs::temp_directory_path() / ("sg_laws_static_" + std::to_string(getpid()));
  fs::remove_all(out);
  write_report(r, out.string(), false);
  const YAML::Node j = YAML::LoadFile((out / "study.json").string());
  EXPECT_NEAR(j["laws"][0]["static"]["bulk_density_g_per_cm3"].as<double>(), r.laws[0].statics[0],
              1e-8);
  EXPECT_EQ(j["static_tests"][0]["key"].as<std::string>(), "bulk_density_g_per_cm3");
  EXPECT_NEAR(j["static_tests"][0]["reference"].as<double>(), 2.116, 1e-12);
  EXPECT_EQ(j["laws"][0]["aor_deg"].size(), 6u);
  fs::remove_all(out);
}

// A level whose validation misses: the report says where the line's force stands against the
// level's calibrated one (the loop does not close, and why).
TEST(StudyReport, SaysWhereTheLoopDoesNotClose) {
  test::SyntheticHourglass s;
  SyntheticExecutor ex(s);
  StudyResults r = run_study(tight_study(), ex);
  ASSERT_TRUE(r.force_fit.ok);
  LevelResult& L = r.levels.front();
  L.val_rate = 0.5 * L.target;
  L.val_within = false;
  const fs::path out = fs::temp_directory_path() / ("sg_loop_" + std::to_string(getpid()));
  fs::remove_all(out);
  write_report(r, out.string(), false);
  std::ifstream html(out / "report.html");
  std::stringstream ss;
  ss << html.rdbuf();
  const std::string page = ss.str();
  EXPECT_NE(page.find("Where the loop does not close"), std::string::npos);
  const double F_line = r.force_fit.slope * L.G + r.force_fit.intercept;
  EXPECT_NE(page.find(fmt::format("G = {:.4g}: the validation", L.G)), std::string::npos);
  EXPECT_NE(page.find(fmt::format("the line gives F = {:.3g} uN", F_line * 1e6)), std::string::npos)
      << page.substr(page.find("Where the loop"), 600);
  EXPECT_NE(page.find("(-50 %)"), std::string::npos);
  // the other levels closed: one item
  const size_t first = page.find("the validation's rate");
  EXPECT_EQ(page.find("the validation's rate", first + 1), std::string::npos);
  fs::remove_all(out);
}

// An overlap_history law's boundary speeds: for two of the smallest real beads of the case's
// material, the closing speed whose impact gives the Eq. 4 force (contact/impact.hpp).
TEST(StudyLaws, AMemoryLawStatesItsBoundarySpeeds) {
  test::SyntheticHourglass s;
  s.noise = 0.01;
  SyntheticExecutor ex(s);
  StudyDef d = laws_study();
  d.laws.erase(d.laws.begin());
  d.laws[0].name = "memory";
  d.laws[0].adhesion = "{model: overlap_history, fraction: 0.015, gravity: case}";
  d.laws[0].parameter = "coefficient";
  d.laws[0].values = {0.005, 0.01, 0.02};
  d.case_text =
      "materials:\n  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}\n"
      "interactions:\n  - {materials: [alumina, alumina], adhesion: {model: constant, fraction: "
      "0.015, distance: 10 nm}}\n";
  const StudyResults r = run_study(d, ex);
  const LawFit& f = r.laws[0];
  ASSERT_TRUE(f.ok) << f.message;
  ASSERT_EQ(f.boundary_G.size(), 6u);
  const double m = sg::sphere_mass(3827.0, 111e-6);
  contact::ImpactPair q;
  q.E_star = 20e6 / (2.0 * 0.91);
  q.R_star = 55.5e-6;
  q.m_star = 0.5 * m;
  q.kappa = f.value;
  q.delta_adh = 1e-8;
  for (size_t k = 0; k < 6; ++k) {
    const double G = f.boundary_G[k];
    q.F0 = 0.015 * G * kG0 * m;
    const double want = contact::memory_boundary_speed(q, 7.31e-6 * G + 0.09e-6 - q.F0);
    EXPECT_NEAR(f.boundary_eq4[k], want, 1e-9 * want) << G;
    EXPECT_GT(f.boundary_eq4[k], 0.0);
    EXPECT_TRUE(std::isfinite(f.boundary_x10[k]));
  }
  // the Eq. 4 force grows with G: so does the speed that reaches it
  EXPECT_GT(f.boundary_eq4.back(), f.boundary_eq4.front());
}

TEST(StudyFile, LawsAreReadOrRefused) {
  const auto refused = [](const std::string& laws, const std::string& key) {
    try {
      load_study_text("laws:\n" + laws, "s.yaml", ".");
      ADD_FAILURE() << "accepted: " << laws;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  };
  refused("  - {adhesion: {model: constant}, parameter: fraction, values: [1, 2]}\n",
          "laws[0].values");
  refused("  - {adhesion: {model: constant}, parameter: fraction, values: [3, 2, 1]}\n",
          "laws[0].values");
  refused(
      "  - {adhesion: {model: constant, fraction: 1}, parameter: fraction, values: [1, 2, 3]}\n",
      "laws[0].adhesion.fraction");
  refused("  - {adhesion: {fraction: 1}, parameter: coefficient, values: [1, 2, 3]}\n",
          "laws[0].adhesion");
  refused("  - {adhesion: {model: constant}, parameter: a.b, values: [1, 2, 3]}\n",
          "laws[0].parameter");
  refused("  - {adhesion: {model: constant}, parameter: fraction, values: [1, 2, 3], seeds: 1}\n",
          "laws[0].seeds");
  refused("  - {adhesion: {model: constant}, parameter: fraction, values: [1, 2, 3], seed: 2}\n",
          "laws[0].seed");
  const StudyDef d = load_study_text(
      "laws:\n  - {name: memory, adhesion: {model: overlap_history, fraction: 0.015}, "
      "parameter: coefficient, values: [0.001, 0.01, 0.1]}\n",
      "s.yaml", ".");
  ASSERT_EQ(d.laws.size(), 1u);
  EXPECT_EQ(d.laws[0].name, "memory");
  EXPECT_EQ(d.laws[0].seeds, 2);
  EXPECT_EQ(d.laws[0].block, "interactions[0].adhesion");
  EXPECT_EQ(law_block_value(d.laws[0], 0.01),
            "{model: overlap_history, fraction: 0.015, coefficient: 0.01}");
}

TEST(StudyFile, BadKeysNameFileLineAndKey) {
  auto err = [](const std::string& text) {
    try {
      load_study_text(text, "s.yaml", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(err("levels: [0.1]\nlevelz: 3\n").find("s.yaml:2: key 'levelz': unknown key"),
            std::string::npos);
  EXPECT_NE(err("calibration:\n  - {range: [1, 0.5]}\n").find("calibration[0].range"),
            std::string::npos);
  EXPECT_NE(err("levels: [0.1, -1]\n").find("'levels'"), std::string::npos);
  EXPECT_NE(err("targets:\n  law: {alpha: 1}\n  points: [[1, 2, 3]]\n").find("targets.points"),
            std::string::npos);
  EXPECT_NE(err("calibration:\n  - {tolerance: 5}\n").find("calibration[0].tolerance"),
            std::string::npos);
  EXPECT_NE(err("set: {\"a b\": 1}\n").find("set.a b"), std::string::npos);
}

TEST(StudyFile, MeasuredPointsReplaceTheLaw) {
  const StudyDef d = load_study_text(
      "levels: [0.5, 1.0]\ntargets:\n  points: [[0.5, 9.0, 0.4], {g: 1.0, value: 15.0}]\n"
      "  scale: 0.5\n  scale_reason: thinner slab\nset: {scenario.mass: 1 g}\n",
      "m.yaml", ".");
  EXPECT_DOUBLE_EQ(d.target_rate(0.5), 4.5);
  EXPECT_DOUBLE_EQ(d.target_rate_uncertainty(0.5), 0.2);
  EXPECT_DOUBLE_EQ(d.target_rate(1.0), 7.5);
  EXPECT_TRUE(std::isnan(d.target_rate(0.3)));
  ASSERT_EQ(d.set.size(), 1u);
  EXPECT_EQ(d.set[0].path, "scenario.mass");
  EXPECT_EQ(d.set[0].value, "1 g");
}

TEST(StudyReport, Base64OfKnownStrings) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

}  // namespace
}  // namespace sg::study
