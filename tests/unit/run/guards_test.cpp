// Run guards, end to end through sg::run_case: particles placed overlapping, a particle leaving
// the domain, a speed above guards.max_speed and a non-finite velocity each stop the run with a
// RunError that names the particles and the cause, summary.json says "failed" with the same
// message, the CSV files get their final names, and the last checkpoint (when one was written
// before the failure) is named.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/io/checkpoint.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/run/start_check.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("sg_guard_" + tag + "_" + std::to_string(getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// JSON string escaping as summary.json writes it
std::string json_escape(const std::string& in) {
  std::string o;
  for (char ch : in) {
    if (ch == '\n') {
      o += "\\n";
      continue;
    }
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o;
}

struct Failure {
  bool threw = false;
  std::string message;
  fs::path out;
};

// Runs text with its outputs in dir/res; expects a RunError.
Failure run_expecting_failure(const std::string& text, const fs::path& dir) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Failure f;
  f.out = dir / "res";
  Case c = load_case_text(text, "guards.yaml", dir.string());
  RunOptions o;
  o.out_dir = f.out.string();
  o.threads = 1;
  o.progress = false;
  try {
    const RunSummary s = run_case(c, o);
    ADD_FAILURE() << "the run was not stopped: status " << s.status << ", " << s.steps
                  << " steps, t = " << s.simulated_time << " s";
  } catch (const RunError& e) {
    f.threw = true;
    f.message = e.what();
  }
  return f;
}

// summary.json of a failed run: status failed, the RunError's message
void expect_failed_summary(const Failure& f) {
  const fs::path summary = f.out / "summary.json";
  ASSERT_TRUE(fs::exists(summary)) << "no summary.json after a failed run";
  const std::string json = slurp(summary);
  EXPECT_TRUE(contains(json, "\"status\": \"failed\"")) << json;
  EXPECT_TRUE(contains(json, "\"message\": \"" + json_escape(f.message) + "\""))
      << json << "\nexpected the message: " << f.message;
  // a run stopped by a guard closes its CSV files under their final names
  EXPECT_TRUE(fs::exists(f.out / "particles.csv"));
  EXPECT_FALSE(fs::exists(f.out / "particles.csv.part"));
  EXPECT_FALSE(fs::exists(f.out / "contacts.csv.part"));
}

const std::string kHead = R"(gravity: [0, 0, 0]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0, static_friction: 0.3}
)";

// Particles placed overlapping beyond the guard are refused when the case is read (an InputError
// naming the pair, before anything is written), not at the first step.
std::string load_error(const std::string& text, std::string& key) {
  try {
    check_start_overlaps(load_case_text(text, "guards.yaml", "."));  // as check and run do
  } catch (const InputError& e) {
    key = e.key();
    return e.what();
  }
  return "";
}

TEST(RunGuards, OverlappingParticlesAtStartAreRefused) {
  // particles 2 and 3 overlap by 60 % of the radius (0.6 mm of 1 mm); 0 and 1 are apart
  const std::string text = "time: {end: 1.0e-3, step: 1.0e-5}\n" + kHead + R"(particles:
  - {material: glass, radius: 1.0e-3, position: [-10.0e-3, 0, 0]}
  - {material: glass, radius: 1.0e-3, position: [-5.0e-3, 0, 0]}
  - {material: glass, radius: 1.0e-3, position: [0, 0, 0]}
  - {material: glass, radius: 1.0e-3, position: [1.4e-3, 0, 0]}
output: {interval: 1.0e-4, vtk: false}
)";
  std::string key;
  const std::string msg = load_error(text, key);
  EXPECT_EQ(key, "particles") << msg;
  EXPECT_TRUE(contains(msg, "particles 2 and 3")) << msg;
  EXPECT_TRUE(contains(msg, "60 %")) << msg;  // the overlap in % of the radius
  EXPECT_TRUE(contains(msg, "guards.max_overlap_fraction")) << msg;
}

TEST(RunGuards, ParticleOverlappingAWallAtStartIsRefused) {
  const std::string text = "time: {end: 1.0e-3, step: 1.0e-5}\n" + kHead + R"(particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 5.0e-3]}
  - {material: glass, radius: 1.0e-3, position: [0, 3.0e-3, 0.4e-3]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
output: {interval: 1.0e-4, vtk: false}
)";
  std::string key;
  const std::string msg = load_error(text, key);
  EXPECT_EQ(key, "walls") << msg;
  EXPECT_TRUE(contains(msg, "particle 1 and wall 0")) << msg;
}

// The overlap guard during a run: an impact too fast for the stiffness (2 m/s into a 20 MPa
// floor) goes past a 2 % overlap bound and stops with a diagnosis.
TEST(RunGuards, OverlapBeyondBoundDuringImpact) {
  TempDir tmp("overlap");
  const std::string text = "time: {end: 1.0e-3, step: 1.0e-6}\n" + kHead + R"(particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 1.1e-3], velocity: [0, 0, -2]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
guards: {max_overlap_fraction: 0.02}
output: {interval: 1.0e-4, vtk: false}
)";
  const Failure f = run_expecting_failure(text, tmp.path);
  ASSERT_TRUE(f.threw);
  EXPECT_TRUE(contains(f.message, "overlap of particle 0 and wall 0")) << f.message;
  EXPECT_TRUE(contains(f.message, "limit 2 %")) << f.message;
  EXPECT_TRUE(contains(f.message, "Likely cause")) << f.message;
  expect_failed_summary(f);
}

TEST(RunGuards, ParticleLeavingTheDomain) {
  TempDir tmp("domain");
  // particle 1 moves at 1 m/s in +x from x = 2.055 mm and leaves the box at x = 5 mm at
  // t = 2.945 ms: step 295 is the first with x > 5 mm (5.005 mm; step 294 is at 4.995 mm, 5 um
  // inside, far from any rounding); checkpoints every 1 ms come before
  const std::string text = "time: {end: 10.0e-3, step: 1.0e-5}\n" + kHead + R"(particles:
  - {material: glass, radius: 1.0e-3, position: [-2.0e-3, 0, 0]}
  - {material: glass, radius: 1.0e-3, position: [2.055e-3, 0, 0], velocity: [1, 0, 0]}
domain: {min: [-5.0e-3, -5.0e-3, -5.0e-3], max: [5.0e-3, 5.0e-3, 5.0e-3]}
output: {interval: 1.0e-3, vtk: false}
checkpoint: {interval: 1.0e-3}
)";
  const Failure f = run_expecting_failure(text, tmp.path);
  ASSERT_TRUE(f.threw);
  EXPECT_TRUE(contains(f.message, "particle 1 left the domain")) << f.message;
  EXPECT_FALSE(contains(f.message, "particle 0")) << f.message;
  EXPECT_TRUE(contains(f.message, "run stopped at step 295, t = ")) << f.message;
  const fs::path ckpt = f.out / kCheckpointFile;
  ASSERT_TRUE(fs::exists(ckpt));
  EXPECT_TRUE(contains(f.message, ckpt.string()))
      << "the last checkpoint is not named: " << f.message;
  // the checkpoint is the last good state: 2 ms, before the particle left
  const Checkpoint k = read_checkpoint(ckpt.string());
  EXPECT_NEAR(k.state.time, 2.0e-3, 1e-9);
  ASSERT_EQ(k.state.particles.size(), 2u);
  EXPECT_LT(k.state.particles.x[1].x, 5.0e-3);
  expect_failed_summary(f);
}

TEST(RunGuards, SpeedAboveMaxSpeedInFreeFall) {
  TempDir tmp("speed");
  // free fall from rest: |v| = g t passes 0.05 m/s at t = 5.1 ms (step ~510 of 1000)
  const std::string text = R"(time: {end: 10.0e-3, step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 0]}
  - {material: glass, radius: 1.0e-3, position: [0, 10.0e-3, 0]}
guards: {max_speed: 0.05 m/s}
output: {interval: 1.0e-3, vtk: false}
checkpoint: {interval: 2.0e-3}
)";
  const Failure f = run_expecting_failure(text, tmp.path);
  ASSERT_TRUE(f.threw);
  EXPECT_TRUE(contains(f.message, "reached")) << f.message;
  EXPECT_TRUE(contains(f.message, "max_speed")) << f.message;
  EXPECT_TRUE(contains(f.message, "particle 0 reached")) << f.message;  // the first of the two
  EXPECT_TRUE(contains(f.message, "run stopped at step 51")) << f.message;
  const fs::path ckpt = f.out / kCheckpointFile;
  ASSERT_TRUE(fs::exists(ckpt));
  EXPECT_TRUE(contains(f.message, ckpt.string()))
      << "the last checkpoint is not named: " << f.message;
  const Checkpoint k = read_checkpoint(ckpt.string());
  EXPECT_NEAR(k.state.time, 4.0e-3, 1e-9);
  expect_failed_summary(f);
}

// The non-finite guard: a NaN in a velocity (put into the state after the case is read, as no
// case file can hold one) stops the run at the first step, naming that particle and not the other,
// with the step, the time and the likely cause.
TEST(RunGuards, NonFiniteVelocityStopsTheRunAtTheFirstStep) {
  TempDir tmp("nan");
  const std::string text = "time: {end: 1.0e-3, step: 1.0e-5}\n" + kHead + R"(particles:
  - {material: glass, radius: 1.0e-3, position: [-5.0e-3, 0, 0]}
  - {material: glass, radius: 1.0e-3, position: [5.0e-3, 0, 0]}
output: {interval: 1.0e-4, vtk: false}
checkpoint: {enabled: false}
)";
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Case c = load_case_text(text, "guards.yaml", tmp.path.string());
  c.state.particles.v[1].y = std::nan("");
  // particle 0 finite but faster than any guard (its speed's length overflows): the non-finite
  // state of particle 1 is the cause and is named first, whatever the order
  c.state.particles.v[0].x = 1e303;
  RunOptions o;
  o.out_dir = (tmp.path / "res").string();
  o.threads = 1;
  o.progress = false;
  Failure f;
  f.out = tmp.path / "res";
  try {
    const RunSummary s = run_case(c, o);
    ADD_FAILURE() << "the run was not stopped: status " << s.status << ", " << s.steps << " steps";
  } catch (const RunError& e) {
    f.threw = true;
    f.message = e.what();
  }
  ASSERT_TRUE(f.threw);
  EXPECT_TRUE(contains(f.message, "run stopped at step 1, t = 1e-05 s: particle 1 has a "
                                  "non-finite position or velocity"))
      << f.message;
  EXPECT_FALSE(contains(f.message, "particle 0")) << f.message;
  EXPECT_TRUE(contains(f.message, "Likely cause")) << f.message;
  expect_failed_summary(f);
}

// The same guard from a case file, through the CLI: a gravity of 1e308 m/s^2 on a bead of 10 kg
// (R = 0.1 m) makes its weight overflow to inf in the first step; exit 3, the diagnosis on
// stderr, summary.json failed with the message and (a non-number has no JSON form) a null
// kinetic energy.
TEST(RunGuards, CliNonFiniteStateExitsWith3AndNamesTheStep) {
  TempDir tmp("nan_cli");
  const fs::path case_path = tmp.path / "overflow.yaml";
  {
    std::ofstream out(case_path);
    out << R"(time: {end: 1.0e-3, step: 1.0e-5}
gravity: [0, 0, -1.0e308]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0}
particles:
  - {material: glass, radius: 0.1, position: [0, 0, 0]}
output: {directory: res, interval: 1.0e-4, vtk: false}
)";
  }
  const fs::path err = tmp.path / "stderr.txt";
  const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" run \"" + case_path.string() +
                          "\" --threads 1 --quiet > /dev/null 2> \"" + err.string() + "\"";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 3);
  const std::string text = slurp(err);
  EXPECT_TRUE(contains(text, "error: run stopped at step 1, t = 1e-05 s: particle 0 has a "
                             "non-finite position or velocity. Likely cause:"))
      << text;
  const std::string json = slurp(tmp.path / "res" / "summary.json");
  EXPECT_TRUE(contains(json, "\"status\": \"failed\"")) << json;
  EXPECT_TRUE(contains(json, "particle 0 has a non-finite position or velocity")) << json;
  EXPECT_TRUE(contains(json, "\"kinetic_energy\": null")) << json;
  for (const char* bad : {": inf", ": -inf", ": nan", ": -nan"})
    EXPECT_FALSE(contains(json, bad)) << bad << " is no JSON value\n" << json;
}

TEST(RunGuards, NoCheckpointNamedWhenDisabled) {
  TempDir tmp("speed_nockpt");
  const std::string text = R"(time: {end: 10.0e-3, step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 0]}
guards: {max_speed: 0.05 m/s}
output: {interval: 1.0e-3, vtk: false}
checkpoint: {enabled: false}
)";
  const Failure f = run_expecting_failure(text, tmp.path);
  ASSERT_TRUE(f.threw);
  EXPECT_TRUE(contains(f.message, "max_speed")) << f.message;
  EXPECT_FALSE(fs::exists(f.out / kCheckpointFile));
  EXPECT_FALSE(contains(f.message, kCheckpointFile)) << f.message;
  expect_failed_summary(f);
}

TEST(RunGuards, CliExitsWith3AndPrintsTheDiagnosis) {
  TempDir tmp("cli");
  const fs::path case_path = tmp.path / "fall.yaml";
  {
    std::ofstream out(case_path);
    out << R"(time: {end: 10.0e-3, step: 1.0e-5}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0}
particles:
  - {material: glass, radius: 1.0e-3, position: [0, 0, 0]}
guards: {max_speed: 0.05 m/s}
output: {directory: res, interval: 1.0e-3, vtk: false}
)";
  }
  const fs::path err = tmp.path / "stderr.txt";
  const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" run \"" + case_path.string() +
                          "\" --threads 1 --quiet > /dev/null 2> \"" + err.string() + "\"";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 3);
  const std::string text = slurp(err);
  EXPECT_TRUE(contains(text, "error: run stopped at step")) << text;
  EXPECT_TRUE(contains(text, "max_speed")) << text;
  EXPECT_TRUE(contains(slurp(tmp.path / "res" / "summary.json"), "\"status\": \"failed\""));
}

}  // namespace
}  // namespace sg
