// Phases of a run (phase/phase.hpp, run/runner.cpp), in process:
//  - a settled phase ends when the kinetic energy per particle has stayed below its threshold for
//    the stated time: a ball bouncing with e = 0.5 on a plane, against the analytic decay of its
//    bounces;
//  - a duration phase ends at the step nearest its time; until time at the step nearest it;
//  - a wall rotation given relative to a phase starts exactly at that phase's start, and the run
//    is byte-identical to the same rotation given with absolute times;
//  - a probe condition ends a phase at the probe's first evaluation under its threshold: a ball
//    falling out of a mass probe's region;
//  - max_duration ends a phase with a warning; time.end caps phases; summary.json and phases.csv
//    carry the phases; the analysis hook adds results to summary.json.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

class Phases : public ::testing::Test {
 protected:
  fs::path root;
  void SetUp() override {
    root = fs::temp_directory_path() /
           ("sg_phases_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root);
    fs::create_directories(root);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  RunSummary run(Case& c, const std::string& sub, RunOptions o = {}) {
    o.out_dir = (root / sub).string();
    o.threads = 1;
    o.progress = false;
    return run_case(c, o);
  }
};

// ---------------------------------------------------------------- settled: a bouncing ball

// Glass-like sphere (R = 1 mm, rho = 2500, E = 2 GPa) dropped from a gap h0 = 2 mm onto a plane,
// e = 0.5, no friction. It hits at v0 = sqrt(2 g h0) at t0 = sqrt(2 h0 / g); impact k (k = 0, 1,
// ...) arrives at u_k = v0 e^k, and flight k between impacts k-1 and k lasts 2 u_k / g. With the
// threshold eps between KE(u_5) and KE(u_4), the energy last drops below eps during impact 4 and
// stays below (every later speed is below u_5); near the apex of earlier flights it dips below
// for 2 sqrt(2 eps / m) / g = 1.8 ms, less than `for` = 5 ms. So the phase ends at
//   t_ref = t0 + sum_{k=1..4} 2 u_k / g + for.
// Tolerance 1 ms (1.6 % of t_ref = 63 ms): the contacts take time the point-impact decay does not
// count (elastic Hertz contact times of impacts 0..4 sum to 0.26 ms, the damped ones less), the
// crossing lies somewhere inside contact 4, and the engine's e is within 0.0024 of the input
// (tests/physics/restitution_test.cpp), which moves the flights by up to 0.35 ms.
TEST_F(Phases, SettledPhaseEndsWithTheBallsAnalyticDecay) {
  const double R = 1e-3, rho = 2500.0, h0 = 2e-3, g = 9.80665, e = 0.5, hold = 5e-3;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double v0 = std::sqrt(2.0 * g * h0);
  const double eps = 4.0e-10;  // J
  auto ke = [&](int k) { return 0.5 * m * std::pow(v0 * std::pow(e, k), 2); };
  ASSERT_GT(ke(4), 1.5 * eps);  // the setup is where the reasoning above puts it
  ASSERT_LT(ke(5), 0.6 * eps);
  ASSERT_GT(hold, 2.0 * 2.0 * std::sqrt(2.0 * eps / m) / g);
  double t_ref = std::sqrt(2.0 * h0 / g) + hold;
  for (int k = 1; k <= 4; ++k) t_ref += 2.0 * v0 * std::pow(e, k) / g;

  const std::string text = fmt::format(R"(time: {{step: 1.0e-6}}
gravity: [0, 0, -{}]
materials:
  glass: {{density: {}, youngs_modulus: 2.0e9, poisson_ratio: 0.3}}
interactions:
  - {{materials: [glass, glass], restitution: {}, static_friction: 0.0}}
particles:
  - {{material: glass, radius: {}, position: [0, 0, {}]}}
walls:
  - {{type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}}
phases:
  - name: settle
    until: {{settled: {{kinetic_energy_per_particle: {} J, for: {} s}}}}
    max_duration: 1 s
  - {{name: after, duration: 1 ms}}
output: {{interval: 10 ms, particles_csv: false, contacts_csv: false, vtk: false}}
checkpoint: {{enabled: false}}
)",
                                       g, rho, e, R, R + h0, eps, hold);
  Case c = load_case_text(text, "bounce.yaml", ".");
  EXPECT_FALSE(std::isfinite(c.model.t_end));
  const RunSummary s = run(c, "bounce");
  ASSERT_EQ(s.status, "completed") << s.message;
  ASSERT_EQ(s.phases.size(), 2u);
  EXPECT_EQ(s.phases[0].end_reason, "settled");
  const double err = s.phases[0].end_s - t_ref;
  std::printf("settled phase: ends at %.6f s, analytic %.6f s, error %+.3f ms\n", s.phases[0].end_s,
              t_ref, err * 1e3);
  EXPECT_LT(std::fabs(err), 1.0e-3) << "end " << s.phases[0].end_s << " s vs " << t_ref << " s";
  // the next phase starts where it ended and runs its duration (1000 steps)
  EXPECT_EQ(s.phases[1].start_s, s.phases[0].end_s);
  EXPECT_EQ(s.phases[1].end_reason, "duration");
  EXPECT_NEAR(s.phases[1].end_s - s.phases[1].start_s, 1e-3, 1e-12);
  EXPECT_EQ(s.simulated_time, s.phases[1].end_s);
  EXPECT_TRUE(s.warnings.empty());
  // summary.json and phases.csv
  const std::string json = slurp(root / "bounce" / "summary.json");
  EXPECT_TRUE(contains(json, "\"phases\": [")) << json;
  EXPECT_TRUE(contains(json, "\"name\": \"settle\"")) << json;
  EXPECT_TRUE(contains(json, "\"end_reason\": \"settled\"")) << json;
  const std::string csv = slurp(root / "bounce" / "phases.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "phase,name,start_s,end_s,end_reason");
  EXPECT_TRUE(contains(csv, "\n0,settle,0,")) << csv;
  EXPECT_TRUE(contains(csv, ",settled\n1,after,")) << csv;
}

// ---------------------------------------------------------------- durations, times, caps

const char* const kHead = R"(time: {step: 1.0e-5%s}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 1.0e-3]}
output: {interval: 0.1 ms, particles_csv: false, contacts_csv: false, vtk: false}
checkpoint: {enabled: false}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
)";

std::string head(const char* time_extra = "") {
  char buf[2048];
  std::snprintf(buf, sizeof buf, kHead, time_extra);
  return buf;
}

TEST_F(Phases, DurationEndsAtTheNearestStep) {
  // 0.1234 ms = 12.34 steps -> 12; 0.267 ms = 26.7 steps -> 27 more (step 39); until time
  // 0.5049 ms = 50.49 steps -> step 50
  Case c = load_case_text(head() + R"(phases:
  - {name: a, duration: 0.1234 ms}
  - {name: b, duration: 0.267 ms}
  - {name: c, until: {time: 0.5049 ms}}
)",
                          "d.yaml", ".");
  const RunSummary s = run(c, "d");
  ASSERT_EQ(s.status, "completed") << s.message;
  ASSERT_EQ(s.phases.size(), 3u);
  EXPECT_EQ(s.steps, 50);
  // the times are the run's own (accumulated) times at those steps
  double t = 0.0;
  for (int k = 1; k <= 50; ++k) {
    t += 1.0e-5;
    if (k == 12) {
      EXPECT_EQ(s.phases[0].end_s, t);
    }
    if (k == 39) {
      EXPECT_EQ(s.phases[1].end_s, t);
    }
  }
  EXPECT_EQ(s.phases[2].end_s, t);
  EXPECT_EQ(s.phases[0].end_reason, "duration");
  EXPECT_EQ(s.phases[2].end_reason, "time");
  EXPECT_EQ(s.phases[1].start_s, s.phases[0].end_s);
  // records every 10 steps and at the end (steps 0..50: 6), although the end was not known
  EXPECT_EQ(s.n_records, 6u);
}

TEST_F(Phases, MaxDurationWarnsAndTimeEndCaps) {
  // the ball on the floor never drops below 1e-30 J per particle in 1 ms? It does not settle
  // that far: the phase ends at max_duration with a warning
  Case c = load_case_text(head() + R"(phases:
  - name: wait
    until: {settled: {kinetic_energy_per_particle: 1.0e-300 J, for: 1 ms}}
    max_duration: 0.3 ms
  - {name: rest, duration: 1 ms}
)",
                          "m.yaml", ".");
  const RunSummary s = run(c, "m");
  ASSERT_EQ(s.status, "completed") << s.message;
  EXPECT_EQ(s.phases[0].end_reason, "max_duration");
  EXPECT_EQ(s.steps, 130);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(contains(s.warnings[0], "phase 'wait' ended at its max_duration")) << s.warnings[0];

  Case capped = load_case_text(head(", end: 0.5 ms") + R"(phases:
  - {name: a, duration: 0.2 ms}
  - {name: b, duration: 1 ms}
  - {name: never, duration: 1 ms}
)",
                               "cap.yaml", ".");
  const RunSummary k = run(capped, "cap");
  ASSERT_EQ(k.status, "completed") << k.message;
  EXPECT_EQ(k.steps, 50);
  ASSERT_EQ(k.phases.size(), 2u);  // the third never started
  EXPECT_EQ(k.phases[1].end_reason, "time_end");
  ASSERT_EQ(k.warnings.size(), 1u);
  EXPECT_TRUE(contains(k.warnings[0], "reached time.end")) << k.warnings[0];
}

// ---------------------------------------------------------------- until a probe's value

// A ball (R = 1 mm, m = 10.47 mg) falls from rest at z = 50 mm out of a box region whose floor is
// at z = 40 mm; a mass probe of the region, evaluated every 0.1 ms (10 steps), reads m while the
// centre is inside and 0 after. The phase waits for the probe below 5 mg: it ends at the first
// evaluation after the centre crosses 40 mm at t* = sqrt(2 h / g) = 45.160 ms, i.e. at 45.2 ms.
// t* lies 0.4 probe intervals (4 steps) from the nearest evaluation before it and 0.4 after, so
// the integrator's error in the crossing time (exact for constant gravity with velocity Verlet,
// and under one step for any first-order scheme) cannot move the end to another evaluation: the
// end time is asserted to 1e-9 s (rounding of 4520 summed steps), far below one step.
TEST_F(Phases, ProbeBelowEndsAtTheFirstEvaluationUnderTheThreshold) {
  const double g = 9.80665, h = 10e-3, every = 1e-4;
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * 1e-9;
  const double t_cross = std::sqrt(2.0 * h / g);
  const double t_end = std::ceil(t_cross / every) * every;
  ASSERT_GT(t_end - t_cross, 0.3 * every);  // the setup is where the comment puts it
  ASSERT_GT(t_cross - (t_end - every), 0.3 * every);
  Case c = load_case_text(R"(time: {step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 50 mm]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
probes:
  - {name: inside, type: mass, region: {type: box, min: [-5 mm, -5 mm, 40 mm], max: [5 mm, 5 mm, 60 mm]}, interval: 0.1 ms}
phases:
  - name: fall
    until: {probe: inside, below: 5 mg}
    max_duration: 80 ms
  - {name: after, duration: 1 ms}
output: {interval: 1 ms, particles_csv: false, contacts_csv: false, vtk: false}
checkpoint: {enabled: false}
)",
                          "fall.yaml", ".");
  const RunSummary s = run(c, "fall");
  ASSERT_EQ(s.status, "completed") << s.message;
  ASSERT_EQ(s.phases.size(), 2u);
  EXPECT_EQ(s.phases[0].end_reason, "probe_below");
  EXPECT_NEAR(s.phases[0].end_s, t_end, 1e-9);
  EXPECT_EQ(s.phases[1].start_s, s.phases[0].end_s);
  EXPECT_TRUE(s.warnings.empty());
  // probes.csv: the probe read the whole ball one evaluation before the end, none at the end
  std::istringstream rows(slurp(root / "fall" / "probes.csv"));
  std::string row;
  double last_full = -1.0, first_empty = -1.0;
  while (std::getline(rows, row)) {
    const size_t a = row.find(','), b = row.rfind(',');
    if (a == std::string::npos || row.substr(a + 1, b - a - 1) != "inside") continue;
    const double t = std::stod(row.substr(0, a)), v = std::stod(row.substr(b + 1));
    if (v > 0.5 * m) last_full = t;
    if (v < 0.5 * m && first_empty < 0.0) first_empty = t;
  }
  EXPECT_NEAR(last_full, t_end - every, 1e-9);
  EXPECT_NEAR(first_empty, s.phases[0].end_s, 1e-9);
  // summary.json and phases.csv name the reason
  EXPECT_TRUE(contains(slurp(root / "fall" / "summary.json"), "\"end_reason\": \"probe_below\""));
  EXPECT_TRUE(contains(slurp(root / "fall" / "phases.csv"), ",probe_below\n1,after,"));
}

// ---------------------------------------------------------------- phase-relative motion

// A box (mesh) wall that turns by 90 degrees about a pivot 5 mm away, during phase "flip"
// (after "wait", whose length is 37 steps): relative to the phase, and the same with the
// phase's start time written as an absolute start.
std::string flip_case(const std::string& segment) {
  return head() + R"(  - type: box
    material: glass
    min: [20 mm, -1 mm, 0]
    max: [22 mm, 1 mm, 2 mm]
    motion:
      - )" +
         segment + R"(
phases:
  - {name: wait, duration: 0.37 ms}
  - {name: flip, duration: 0.5 ms}
  - {name: after, duration: 0.2 ms}
)";
}

TEST_F(Phases, PhaseRelativeRotationStartsAtItsPhase) {
  const std::string rel =
      "{type: rotate, phase: flip, axis: [0, 0, 1], pivot: [16 mm, 0, 0], angle: 90 deg}";
  Case c = load_case_text(flip_case(rel), "rel.yaml", ".");
  ASSERT_EQ(c.model.walls.size(), 2u);
  EXPECT_TRUE(c.model.walls[1].motion.pieces.empty());  // resolved when the phase starts
  ASSERT_EQ(c.model.walls[1].phase_segments.size(), 1u);
  const RunSummary s = run(c, "rel");
  ASSERT_EQ(s.status, "completed") << s.message;
  ASSERT_EQ(s.phases.size(), 3u);
  const double t_flip = s.phases[1].start_s;
  ASSERT_EQ(c.model.walls[1].motion.pieces.size(), 1u);
  const motion::Piece& p = c.model.walls[1].motion.pieces[0];
  EXPECT_EQ(p.t_start, t_flip);  // exactly the phase's start
  EXPECT_EQ(p.t_end, t_flip + 0.5e-3);
  // "wait" is 37 steps, "flip" 50 more: the phase runs from the run's own (accumulated) time at
  // step 37 to that at step 87, and ends on its duration
  double t = 0.0, t37 = 0.0;
  for (int k = 1; k <= 87; ++k) {
    t += 1.0e-5;
    if (k == 37) t37 = t;
  }
  const double t87 = t;
  EXPECT_EQ(s.phases[0].end_s, t37);
  EXPECT_EQ(t_flip, t37);
  EXPECT_EQ(s.phases[1].end_s, t87);
  EXPECT_EQ(s.phases[1].end_reason, "duration");
  EXPECT_EQ(s.steps, 107);  // and "after" 20 more
  // at rest before the phase, turned by 90 degrees after it
  const Vec3 before =
      motion::apply(motion::pose_at(c.model.walls[1].motion, t_flip), {21e-3, 0, 0});
  EXPECT_NEAR(before.x, 21e-3, 1e-18);
  EXPECT_NEAR(before.y, 0.0, 1e-18);
  const Vec3 after =
      motion::apply(motion::pose_at(c.model.walls[1].motion, t_flip + 0.5e-3), {21e-3, 0, 0});
  EXPECT_NEAR(after.x, 16e-3, 1e-15);
  EXPECT_NEAR(after.y, 5e-3, 1e-15);

  // the same motion with absolute times (the phase's start time to the last bit) gives the same
  // bytes in walls.csv
  const std::string abs = fmt::format(
      "{{type: rotate, start: {:.17g}, end: {:.17g}, axis: [0, 0, 1], pivot: [16 mm, 0, 0], "
      "angle: 90 deg}}",
      t_flip, t_flip + 0.5e-3);
  Case a = load_case_text(flip_case(abs), "abs.yaml", ".");
  const RunSummary sa = run(a, "abs");
  ASSERT_EQ(sa.status, "completed") << sa.message;
  const std::string w_rel = slurp(root / "rel" / "walls.csv");
  EXPECT_GT(w_rel.size(), 1000u);
  EXPECT_EQ(w_rel, slurp(root / "abs" / "walls.csv"));
}

// ---------------------------------------------------------------- the analysis hook

TEST_F(Phases, AnalysisHookAddsResultsToTheSummary) {
  Case c = load_case_text(head(", end: 0.2 ms"), "h.yaml", ".");
  RunOptions o;
  bool called = false;
  o.analyze = [&](const Case& done, const std::string& dir, RunSummary& s) {
    called = true;
    EXPECT_TRUE(fs::exists(dir + "/walls.csv"));  // the CSV files are complete
    s.results.emplace_back("final_height_mm", done.state.particles.x[0].z * 1e3);
    s.results.emplace_back("nothing", std::nan(""));
    s.result_texts.emplace_back("scenario", "test");
  };
  const RunSummary s = run(c, "hook", o);
  EXPECT_TRUE(called);
  ASSERT_EQ(s.results.size(), 2u);
  const std::string json = slurp(root / "hook" / "summary.json");
  EXPECT_TRUE(contains(json, "\"final_height_mm\": ")) << json;
  EXPECT_TRUE(contains(json, "\"nothing\": null")) << json;
  EXPECT_TRUE(contains(json, "\"scenario\": \"test\"\n}")) << json;
  // and the summary can be written again by a caller (write_summary)
  RunSummary again = s;
  again.results.emplace_back("extra_s", 1.5);
  write_summary((root / "hook").string(), again);
  EXPECT_TRUE(contains(slurp(root / "hook" / "summary.json"), "\"extra_s\": 1.5"));
}

}  // namespace
}  // namespace sg
