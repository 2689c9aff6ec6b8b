// The scenario framework (expansion YAML -> YAML before parsing, analysis after the run) with a
// test type, and the hourglass scenario's expansion: the keys it writes from scenario: and the
// user keys it refuses.
#include "sandglass/scenario/scenario.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/scenario/hourglass.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;
using scenario::ScenarioType;

// A test scenario: one bead dropped from `height` onto a plane; its analysis reports the final
// height of the bead.
void drop_expand(const caseio::Reader& rd, YAML::Node& root, const YAML::Node& s) {
  rd.check_keys(s, "scenario", {"type", "height"});
  const double h = rd.number_or(s, "scenario", "height", Dim::length, 1e-3);
  caseio::require(rd, h > 0.0, s["height"], "scenario.height", "must be > 0");
  YAML::Node p = scenario::flow_map();
  p["material"] = "glass";
  p["radius"] = scenario::number_node(1e-4);
  p["position"] = scenario::vec3_node({0.0, 0.0, h});
  root["particles"].push_back(p);
  YAML::Node w = scenario::flow_map();
  w["type"] = "plane";
  w["material"] = "glass";
  w["point"] = scenario::vec3_node({0.0, 0.0, 0.0});
  w["normal"] = scenario::vec3_node({0.0, 0.0, 1.0});
  root["walls"].push_back(w);
  if (!root["time"].IsDefined()) root["time"]["end"] = "2 ms";
  root["analysis"]["type"] = "drop";
  root["analysis"]["factor"] = 1000.0;
}
void drop_check(const caseio::Reader& rd, const YAML::Node& a) {
  rd.check_keys(a, "analysis", {"type", "plot", "factor"});
  rd.number(a, "analysis", "factor", Dim::none);
}
void drop_analyze(const YAML::Node& a, const Case& c, const std::string&, RunSummary& s) {
  s.results.emplace_back("final_height_mm", c.state.particles.x[0].z * a["factor"].as<double>());
  s.result_texts.emplace_back("scenario", "drop");
}

struct WithDrop : ::testing::Test {
  void SetUp() override {
    scenario::scenario_types().push_back({"drop", drop_expand, drop_check, drop_analyze});
  }
  void TearDown() override { scenario::scenario_types().pop_back(); }
};

const std::string kDrop = R"(materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0, static_friction: 0.3}
scenario:
  type: drop
  height: 0.5 mm
output: {directory: out, interval: 1 ms, vtk: false, particles_csv: false, contacts_csv: false}
)";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(WithDrop, ExpandsIntoAPlainCaseThatRunsTheSame) {
  const std::string plain = expand_case_text(kDrop, "drop.yaml", ".");
  EXPECT_EQ(plain.find("scenario"), std::string::npos) << plain;
  EXPECT_NE(plain.find("analysis"), std::string::npos) << plain;
  EXPECT_EQ(expand_case_text(plain, "drop.yaml", "."), plain);  // a fixed point
  const Case a = load_case_text(kDrop, "drop.yaml", ".");
  const Case b = load_case_text(plain, "drop.yaml", ".");
  EXPECT_EQ(a.text, plain);  // the run (and its checkpoints) keep the expanded text
  EXPECT_EQ(a.state.particles.x[0].z, 5e-4);
  EXPECT_EQ(b.state.particles.x[0].z, 5e-4);
  EXPECT_TRUE(b.analysis.IsDefined());

  // --set reaches the scenario block
  const Case c =
      load_case_text(kDrop, "drop.yaml", ".", {parse_override("scenario.height=0.7 mm")});
  EXPECT_DOUBLE_EQ(c.state.particles.x[0].z, 7e-4);

  // both run to the same summary, results included
  const fs::path dir = fs::temp_directory_path() / ("sg_scenario_drop_" + std::to_string(getpid()));
  fs::remove_all(dir);
  std::string summaries[2];
  for (int k = 0; k < 2; ++k) {
    Case run =
        k == 0 ? load_case_text(kDrop, "drop.yaml", ".") : load_case_text(plain, "x.yaml", ".");
    RunOptions o;
    o.out_dir = (dir / std::to_string(k)).string();
    o.progress = false;
    const RunSummary s = run_case(run, o);
    // the type's result, then the version of the analysis that made it (0: a type without one)
    ASSERT_EQ(s.results.size(), 2u);
    EXPECT_EQ(s.results[0].first, "final_height_mm");
    EXPECT_EQ(s.results[1].first, "analysis_version");
    EXPECT_EQ(s.results[1].second, 0.0);
    summaries[k] = slurp(dir / std::to_string(k) / "summary.json");
    EXPECT_NE(summaries[k].find("\"final_height_mm\": "), std::string::npos) << summaries[k];
    EXPECT_NE(summaries[k].find("\"scenario\": \"drop\""), std::string::npos) << summaries[k];
  }
  auto result_line = [](const std::string& s) {
    const size_t at = s.find("\"final_height_mm\"");
    return s.substr(at, s.find('\n', at) - at);
  };
  EXPECT_EQ(result_line(summaries[0]), result_line(summaries[1]));
  fs::remove_all(dir);
}

TEST_F(WithDrop, BadBlocksNameFileLineAndKey) {
  auto error = [](const std::string& text) {
    try {
      load_case_text(text, "drop.yaml", ".");
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted";
    return InputError("", 0, "", "");
  };
  InputError e = error(std::string(kDrop).replace(kDrop.find("type: drop"), 10, "type: flood"));
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "scenario.type");
  EXPECT_NE(e.reason().find("unknown scenario type 'flood' ("), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("drop"), std::string::npos) << e.what();
  e = error(std::string(kDrop).replace(kDrop.find("height: 0.5 mm"), 14, "heigth: 0.5 mm"));
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "scenario.heigth");
  e = error(std::string(kDrop).replace(kDrop.find("0.5 mm"), 6, "-1 mm"));
  EXPECT_EQ(e.key(), "scenario.height");
  EXPECT_EQ(e.reason(), "must be > 0");
  // the same error through --set names the --set
  try {
    load_case_text(kDrop, "drop.yaml", ".", {parse_override("scenario.height=-1 mm")});
    ADD_FAILURE() << "accepted";
  } catch (const InputError& x) {
    EXPECT_EQ(x.file(), "--set scenario.height");
    EXPECT_EQ(x.key(), "scenario.height");
    EXPECT_EQ(x.reason(), "must be > 0");
  }
  // an analysis block of a plain case is checked too
  const std::string plain = expand_case_text(kDrop, "drop.yaml", ".");
  std::string bad = plain;
  bad.replace(bad.find("factor"), 6, "factro");
  e = error(bad);
  EXPECT_EQ(e.key(), "analysis.factro");
}

// The checkpoint keeps the expanded, overridden case: a stopped scenario run resumes, and its
// analysis runs at the end of the resumed run.
TEST_F(WithDrop, StoppedRunResumesFromTheExpandedCase) {
  const fs::path dir =
      fs::temp_directory_path() / ("sg_scenario_resume_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "drop.yaml").string();
  std::ofstream(file) << kDrop;
  const std::vector<Override> sets = {parse_override("scenario.height=0.6 mm")};
  Case c = load_case_file(file, sets);
  EXPECT_EQ(c.text, expand_case_file(file, sets));
  RunOptions o;
  o.out_dir = (dir / "out").string();
  o.progress = false;
  volatile std::sig_atomic_t stop = SIGINT;
  o.stop = &stop;
  EXPECT_EQ(run_case(c, o).status, "interrupted");
  o.stop = nullptr;
  // the file alone is not the case that ran (the --set is missing)
  EXPECT_THROW(resume_run(o.out_dir, file, o), RunError);
  const RunSummary s = resume_run(o.out_dir, file, o, sets);
  EXPECT_EQ(s.status, "completed");
  ASSERT_EQ(s.results.size(), 2u);  // final_height_mm, analysis_version
  EXPECT_GT(s.results[0].second, 0.0);
  EXPECT_LT(s.results[0].second, 0.6);  // mm: the bead fell from 0.6 mm
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- the hourglass expansion

const std::string kHourglass = R"(materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - {materials: [alumina, alumina], restitution: 0.38, static_friction: 0.34}
  - {materials: [alumina, glass], restitution: 0.3, static_friction: 0.33}
scenario:
  type: hourglass
  coarse_grain: 6
)";

// The expanded tree (the expansion alone, without parsing the result).
YAML::Node expanded(const std::string& text, const std::vector<std::string>& sets = {}) {
  YAML::Node root = YAML::Load(text);
  std::vector<Override> o;
  for (const std::string& s : sets) o.push_back(parse_override(s));
  caseio::Reader rd("hg.yaml", apply_overrides(root, o));
  scenario::expand_scenario(rd, root);
  return root;
}

TEST(HourglassScenario, ExpandsIntoWallPourPhasesProbesAndAnalysis) {
  const YAML::Node r = expanded(kHourglass, {"scenario.g_level=0.17"});
  EXPECT_FALSE(r["scenario"].IsDefined());
  EXPECT_NEAR(r["gravity"][2].as<double>(), -0.17 * 9.80665, 1e-12);
  EXPECT_FALSE(r["frame"].IsDefined());
  const YAML::Node w = r["walls"][0];
  EXPECT_EQ(w["type"].as<std::string>(), "hourglass");
  EXPECT_EQ(w["material"].as<std::string>(), "glass");
  EXPECT_EQ(w["motion"][0]["phase"].as<std::string>(), "flip");
  EXPECT_EQ(w["motion"][0]["angle"].as<std::string>(), "180 deg");
  const YAML::Node ins = r["insert"][0];
  EXPECT_EQ(ins["material"].as<std::string>(), "alumina");
  EXPECT_DOUBLE_EQ(ins["mass"].as<double>(), 6.72e-3);
  EXPECT_DOUBLE_EQ(ins["coarse_grain"].as<double>(), 6.0);
  EXPECT_EQ(ins["regions"].size(), 7u);  // the straight chamber and six hopper steps
  // every region lies in the lower half, inside the outline
  for (const auto& g : ins["regions"]) {
    EXPECT_LE(g["max"][2].as<double>(), -1e-3 + 1e-12);
    EXPECT_LE(g["max"][0].as<double>(), 15e-3 + 1e-12);
  }
  std::vector<std::string> names;
  for (const auto& p : r["phases"]) names.push_back(p["name"].as<std::string>());
  EXPECT_EQ(names, (std::vector<std::string>{"fill", "settle", "flip", "discharge"}));
  EXPECT_DOUBLE_EQ(r["phases"][2]["duration"].as<double>(), 0.1);
  EXPECT_EQ(r["phases"][3]["until"]["probe"].as<std::string>(), "upper_mass");
  EXPECT_EQ(r["probes"][0]["name"].as<std::string>(), "upper_mass");
  EXPECT_EQ(r["probes"][0]["attached_to"].as<int>(), 0);
  EXPECT_EQ(r["analysis"]["type"].as<std::string>(), "hourglass");
  EXPECT_DOUBLE_EQ(r["analysis"]["g_level"].as<double>(), 0.17);
  EXPECT_TRUE(r["time"]["end"].IsDefined());
  EXPECT_FALSE(r["output"]["particles_csv"].as<bool>());
}

TEST(HourglassScenario, CentrifugeModePutsTheHourglassAtTheRadius) {
  const YAML::Node r = expanded(kHourglass, {"scenario.gravity_mode=centrifuge",
                                             "scenario.radius=0.2 m", "scenario.g_level=0.5"});
  EXPECT_EQ(r["gravity"][2].as<double>(), 0.0);
  const YAML::Node f = r["frame"];
  EXPECT_EQ(f["type"].as<std::string>(), "centrifuge");
  EXPECT_DOUBLE_EQ(f["g_level"].as<double>(), 0.5);
  EXPECT_DOUBLE_EQ(f["radius"].as<double>(), 0.2);
  EXPECT_DOUBLE_EQ(f["centre"][2].as<double>(), 0.2);  // rotor axis along x through (0, 0, R)
  EXPECT_DOUBLE_EQ(f["axis"][0].as<double>(), 1.0);
  // the flip axis (y) is perpendicular to the artificial gravity (-z at the hourglass)
  EXPECT_DOUBLE_EQ(r["walls"][0]["motion"][0]["axis"][1].as<double>(), 1.0);
}

TEST(HourglassScenario, ConflictingAndBadKeysAreRefused) {
  struct Row {
    std::string text;
    std::vector<std::string> sets;
    std::string key;
    std::string reason;  // a part of it
  };
  const std::vector<Row> rows = {
      {"gravity: [0, 0, -1.62]\n" + kHourglass, {}, "gravity", "scenario.g_level"},
      {kHourglass + "frame: {type: centrifuge, axis: [1, 0, 0], omega: 1}\n",
       {},
       "frame",
       "gravity_mode"},
      {kHourglass + "walls: []\n", {}, "walls", "not allowed with scenario type hourglass"},
      {kHourglass, {"scenario.g_level=-1"}, "scenario.g_level", "must be in (0, 1000]"},
      {kHourglass,
       {"scenario.gravity_mode=sideways"},
       "scenario.gravity_mode",
       "unknown gravity mode 'sideways'"},
      {kHourglass, {"scenario.gravity_mode=centrifuge"}, "scenario.radius", "missing required key"},
      {kHourglass, {"scenario.radius=1"}, "scenario.radius", "only used with gravity_mode"},
      {kHourglass, {"scenario.throat_width=40 mm"}, "scenario.throat_width", ""},
      {kHourglass, {"scenario.coarse_grain=30"}, "scenario.coarse_grain", "largest bead"},
      {kHourglass,
       {"scenario.mass_fractions=[0.5, 0.6, 0.1]", "scenario.diameters=[1 mm, 2 mm, 3 mm]"},
       "scenario.mass_fractions",
       "must sum to 1"},
      {kHourglass, {"scenario.material=steel"}, "scenario.material", "no material named 'steel'"},
      {kHourglass, {"scenario.flip_time=1"}, "scenario.flip_time", "unknown key"},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.key + " " + (r.sets.empty() ? "" : r.sets.back()));
    try {
      expanded(r.text, r.sets);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), r.key) << e.what();
      EXPECT_NE(e.reason().find(r.reason), std::string::npos) << e.what();
      if (r.sets.empty()) {
        EXPECT_EQ(e.file(), "hg.yaml");
        EXPECT_GT(e.line(), 0);
      }
    }
  }
}

// The hourglass analysis on a synthetic run: probes.csv with a linear discharge, phases.csv with
// the flip, and a final state with a heap of known flank angles.
TEST(HourglassAnalysis, SyntheticRunGivesExactResults) {
  const fs::path dir =
      fs::temp_directory_path() / ("sg_hourglass_analysis_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Case c;
  c.file = "synthetic.yaml";
  // the heap: one surface bead per 1 mm bin, apex at x = 0.5 mm, z = -22 mm, flanks of 28 and
  // 33 degrees, beads buried under each; beads of 0.5 mm radius
  const double r = 0.5e-3, rho = 3827.0, xa = 0.5e-3, za = -22e-3;
  const double tl = std::tan(28.0 * M_PI / 180.0), tr = std::tan(33.0 * M_PI / 180.0);
  for (int b = 0; b < 30; ++b) {
    const double x = -14.5e-3 + b * 1e-3;
    const double top = x < xa ? za - (xa - x) * tl : za - (x - xa) * tr;
    c.state.particles.add(0, r, rho, {x, 0.0, top - r}, {}, {});
    c.state.particles.add(0, r, rho, {x + 0.2e-3, 0.0, top - 3 * r}, {}, {});
  }
  c.state.particles.add(0, r, rho, {0.0, 0.0, 5e-3}, {}, {});  // one left in the upper part
  double total_g = 0.0;
  for (double m : c.state.particles.mass) total_g += 1e3 * m;
  const double m_bead = c.state.particles.mass[0];
  {
    std::ofstream p(dir / "probes.csv");
    p.precision(17);
    p << "time,probe,value\n";
    for (int i = 0; i <= 500; ++i) {
      const double t = i * 0.002;
      // all but one bead leave at total/0.1 s from 0.36 s: the upper part holds one bead at
      // the end, and te is when it is down to it
      const double up =
          std::clamp(total_g * 1e-3 - (total_g * 1e-3 / 0.1) * (t - 0.36), m_bead, total_g * 1e-3);
      p << t << ",upper_mass," << up << "\n" << t << ",lower_mass," << total_g * 1e-3 - up << "\n";
    }
    std::ofstream ph(dir / "phases.csv");
    ph << "phase,name,start_s,end_s,end_reason\n0,fill,0,0.1,duration\n1,settle,0.1,0.3,settled\n"
          "2,flip,0.3,0.4,duration\n3,discharge,0.4,1,steady\n";
  }
  const YAML::Node a = YAML::Load(
      "{type: hourglass, flip_phase: flip, plot: false, g_level: 1, coarse_grain: 4, seed: 7, "
      "heap_wall_margin: 1.2 mm}");
  RunSummary s;
  scenario::hourglass::analyze(a, c, dir.string(), s);
  auto result = [&](const std::string& k) {
    for (const auto& [key, v] : s.results)
      if (key == k) return v;
    ADD_FAILURE() << "no result " << k;
    return 0.0;
  };
  EXPECT_NEAR(result("t0_s"), 0.35, 1e-12);
  // down to one bead (m_bead left) at 0.36 + 0.1 (1 - m_bead / total)
  const double t_one = 0.36 + 0.1 * (1.0 - 1e3 * m_bead / total_g);
  // te: the first sample from which the upper mass stays within half a bead of its final value
  const double t_tol = t_one - 0.5 * m_bead / (total_g * 1e-3 / 0.1);
  const double te = std::ceil(t_tol / 0.002 - 1e-9) * 0.002;
  EXPECT_NEAR(result("te_s"), te, 1e-9);
  // Eq. 2 with the mass that left (one bead stayed)
  EXPECT_NEAR(result("mass_flow_rate_g_per_s"), (total_g - 1e3 * m_bead) / (te - 0.35), 1e-6);
  EXPECT_NEAR(result("steady_mass_flow_rate_g_per_s"), total_g / 0.1, 1e-6);
  EXPECT_NEAR(result("steady_r2"), 1.0, 1e-9);
  EXPECT_NEAR(result("discharged_fraction"), 1.0 - 1e3 * m_bead / total_g, 1e-9);
  EXPECT_NEAR(result("angle_of_repose_left_deg"), 28.0, 1e-9);
  EXPECT_NEAR(result("angle_of_repose_right_deg"), 33.0, 1e-9);
  EXPECT_NEAR(result("angle_of_repose_deg"), 30.5, 1e-9);
  EXPECT_NEAR(result("total_mass_g"), total_g, 1e-12);
  EXPECT_EQ(result("seed"), 7.0);
  EXPECT_EQ(s.result_texts.at(0).second, "hourglass");
  // hourglass.csv: one row per sample, the flip angle 90 degrees at t0
  std::ifstream in(dir / "hourglass.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,mass_upper_g,mass_lower_g,flip_angle_deg");
  int rows = 0, at_t0 = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.rfind("0.35,", 0) == 0) {
      ++at_t0;
      EXPECT_NEAR(std::stod(line.substr(line.rfind(',') + 1)), 90.0, 1e-9);
    }
  }
  EXPECT_EQ(rows, 501);
  EXPECT_EQ(at_t0, 1) << "expected one row at t0 = 0.35 s";
  EXPECT_TRUE(fs::exists(dir / "hourglass_heap.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sg
