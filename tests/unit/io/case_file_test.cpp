// Case files: the minimal case of the spec, defaults, every rejected input (InputError with the
// file, line and key), and end-to-end runs of the sandglass CLI.
#include "sandglass/run/load_case.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/run/runner.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

// The minimal case of the spec, line for line (line 1 is `time:`).
const std::string kMinimal = R"(time: {end: 1.0e-3, step: auto, rayleigh_fraction: 0.2}
gravity: [0, 0, -9.80665]
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.015, distance: 1.0e-8, gravity: case}
particles:
  - {material: alumina, radius: 1.29e-4, position: [0, 0, 2.0e-4], velocity: [0, 0, -0.1], angular_velocity: [0, 0, 0]}
walls:
  - {type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}
output:
  directory: out
  interval: 1.0e-5
  particles_csv: true
  contacts_csv: true
  vtk: true
)";

// The minimal case with e = 1 (no damping to solve for): the same lines, ~60 ms faster to load,
// since solving the normal damping for e < 1 integrates an impact many times.
const std::string kBase = [] {
  std::string t = kMinimal;
  t.replace(t.find("restitution: 0.38"), 17, "restitution: 1.0");
  return t;
}();

// A case with a fill block instead of particles (line 9 is `- material: alumina` of the fill).
const std::string kFill = R"(time: {end: 1.0e-3}
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 1.0
    static_friction: 0.34
fill:
  - material: alumina
    radii: [0.666 mm, 0.774 mm, 0.882 mm]
    mass_fractions: [0.274, 0.452, 0.274]
    min: [-9.5 mm, -9.5 mm, 1 mm]
    max: [9.5 mm, 9.5 mm, 40 mm]
    spacing: 2.0 mm
    jitter: 0.1 mm
    seed: 7
walls:
  - {type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}
)";

Case load(const std::string& text) { return load_case_text(text, "test.yaml", "cases/dir"); }

// text with the only occurrence of `from` replaced by `to`
std::string with(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' must occur exactly once in the case text";
    return text;
  }
  std::string out = text;
  out.replace(at, from.size(), to);
  return out;
}

// Loads text, expects InputError for file test.yaml with this key and line; returns the reason.
std::string input_error(const std::string& text, const std::string& key, int line) {
  try {
    const Case c = load(text);
    ADD_FAILURE() << "accepted; expected InputError for key '" << key << "' at line " << line
                  << " (" << c.state.particles.size() << " particles)";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.yaml") << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_FALSE(e.reason().empty()) << e.what();
    // what() is "file:line: key 'KEY': reason"
    EXPECT_EQ(std::string(e.what()), "test.yaml:" + std::to_string(e.line()) + ": key '" +
                                         e.key() + "': " + e.reason());
    return e.reason();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-InputError: " << e.what();
  }
  return {};
}

#define EXPECT_INPUT_ERROR(text, key, line)        \
  [&] {                                            \
    SCOPED_TRACE("expected error at key " key);    \
    return input_error((text), (key), (line));     \
  }()

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

double rayleigh(double rho, double E, double nu, double R) {
  const double G = E / (2.0 * (1.0 + nu));
  return std::numbers::pi * R * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

// ---------------------------------------------------------------- the minimal case

TEST(CaseFile, MinimalCaseParses) {
  const Case c = load(kMinimal);
  const Model& m = c.model;
  EXPECT_EQ(c.file, "test.yaml");
  EXPECT_EQ(c.base_dir, "cases/dir");

  ASSERT_EQ(m.n_materials(), 1);
  EXPECT_EQ(m.materials[0].name, "alumina");
  EXPECT_DOUBLE_EQ(m.materials[0].density, 3827.0);
  EXPECT_DOUBLE_EQ(m.materials[0].youngs_modulus, 2.0e7);
  EXPECT_DOUBLE_EQ(m.materials[0].poisson_ratio, 0.3);

  EXPECT_DOUBLE_EQ(m.gravity.x, 0.0);
  EXPECT_DOUBLE_EQ(m.gravity.y, 0.0);
  EXPECT_DOUBLE_EQ(m.gravity.z, -9.80665);

  // pair parameters: E* = 1/(2 (1 - nu^2)/E), G* = 1/(2 (2 - nu)/G), G = E/(2 (1 + nu))
  ASSERT_TRUE(m.has_interaction(0, 0));
  const contact::PairParams& p = m.pair(0, 0);
  const double E_star = 2.0e7 / (2.0 * (1.0 - 0.3 * 0.3));
  const double G = 2.0e7 / (2.0 * 1.3);
  const double G_star = G / (2.0 * (2.0 - 0.3));
  EXPECT_NEAR(p.E_star, E_star, 1e-9 * E_star);
  EXPECT_NEAR(p.E_star, 1.0989010989010989e7, 1.0);
  EXPECT_NEAR(p.G_star, G_star, 1e-9 * G_star);
  EXPECT_DOUBLE_EQ(p.restitution, 0.38);
  EXPECT_GT(p.gamma_n, 0.0);  // e < 1: damped
  EXPECT_DOUBLE_EQ(p.mu_s, 0.34);
  EXPECT_DOUBLE_EQ(p.mu_d, 0.34);
  EXPECT_EQ(p.rolling, contact::RollingModel::type_c);
  EXPECT_DOUBLE_EQ(p.mu_r, 0.13);
  EXPECT_DOUBLE_EQ(p.eta_r, 0.3);
  EXPECT_EQ(p.adhesion, contact::AdhesionModel::constant);
  EXPECT_DOUBLE_EQ(p.f_adh, 0.015);
  EXPECT_DOUBLE_EQ(p.delta_adh, 1.0e-8);
  EXPECT_DOUBLE_EQ(p.g_adh, 9.80665);  // gravity: case, |g| of the case
  EXPECT_DOUBLE_EQ(m.max_adhesion_distance, 1.0e-8);

  // time: dt = 0.2 T_R of the only particle
  const double t_r = rayleigh(3827.0, 2.0e7, 0.3, 1.29e-4);
  EXPECT_NEAR(t_r, 9.767e-6, 1e-9);
  EXPECT_DOUBLE_EQ(m.t_end, 1.0e-3);
  EXPECT_NEAR(m.dt, 0.2 * t_r, 1e-12 * t_r);

  // particle
  const Particles& q = c.state.particles;
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q.material[0], 0);
  EXPECT_DOUBLE_EQ(q.radius[0], 1.29e-4);
  const double mass = 3827.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(1.29e-4, 3);
  EXPECT_NEAR(q.mass[0], mass, 1e-12 * mass);
  EXPECT_NEAR(q.inertia[0], 0.4 * mass * 1.29e-4 * 1.29e-4, 1e-12 * q.inertia[0]);
  EXPECT_DOUBLE_EQ(q.x[0].x, 0.0);
  EXPECT_DOUBLE_EQ(q.x[0].y, 0.0);
  EXPECT_DOUBLE_EQ(q.x[0].z, 2.0e-4);
  EXPECT_DOUBLE_EQ(q.v[0].x, 0.0);
  EXPECT_DOUBLE_EQ(q.v[0].z, -0.1);
  EXPECT_DOUBLE_EQ(q.w[0].x, 0.0);
  EXPECT_DOUBLE_EQ(q.w[0].y, 0.0);
  EXPECT_DOUBLE_EQ(q.w[0].z, 0.0);
  EXPECT_DOUBLE_EQ(c.state.time, 0.0);
  EXPECT_EQ(c.state.step, 0);

  // wall
  ASSERT_EQ(m.walls.size(), 1u);
  EXPECT_EQ(m.walls[0].material, 0);
  EXPECT_DOUBLE_EQ(m.walls[0].point.z, 0.0);
  EXPECT_DOUBLE_EQ(m.walls[0].normal.x, 0.0);
  EXPECT_DOUBLE_EQ(m.walls[0].normal.z, 1.0);
  EXPECT_FALSE(m.walls[0].is_moving());

  // output and defaults of the absent keys
  EXPECT_EQ(c.output.directory, "out");
  EXPECT_DOUBLE_EQ(c.output.interval, 1.0e-5);
  EXPECT_TRUE(c.output.particles_csv);
  EXPECT_TRUE(c.output.contacts_csv);
  EXPECT_TRUE(c.output.vtk);
  EXPECT_NEAR(m.skin, 0.4 * 1.29e-4, 1e-18);
  EXPECT_DOUBLE_EQ(m.max_overlap_fraction, 0.1);
  EXPECT_FALSE(m.has_domain);
  EXPECT_TRUE(c.output.checkpoint);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 1.0e-4);  // t_end / 10
}

TEST(CaseFile, UnitStringsEqualSiNumbers) {
  std::string t = with(kBase, "density: 3827,", "density: 3.827 g/cm^3,");
  t = with(t, "youngs_modulus: 2.0e7", "youngs_modulus: 20 MPa");
  t = with(t, "radius: 1.29e-4", "radius: 129 um");
  t = with(t, "position: [0, 0, 2.0e-4]", "position: [0 mm, 0 m, 0.2 mm]");
  t = with(t, "velocity: [0, 0, -0.1]", "velocity: [0, 0, -10 cm/s]");
  t = with(t, "angular_velocity: [0, 0, 0]", "angular_velocity: [60 rpm, 0, 2 rad/s]");
  t = with(t, "gravity: [0, 0, -9.80665]", "gravity: [0, 0, -1 G]");
  t = with(t, "distance: 1.0e-8", "distance: 10 nm");
  t = with(t, "end: 1.0e-3", "end: 1 ms");
  t = with(t, "interval: 1.0e-5", "interval: 10 us");
  const Case a = load(kBase), b = load(t);
  EXPECT_NEAR(b.model.materials[0].density, 3827.0, 1e-9);
  EXPECT_NEAR(b.model.materials[0].youngs_modulus, 2.0e7, 1e-6);
  EXPECT_NEAR(b.state.particles.radius[0], 1.29e-4, 1e-18);
  EXPECT_NEAR(b.state.particles.x[0].z, 2.0e-4, 1e-18);
  EXPECT_NEAR(b.state.particles.v[0].z, -0.1, 1e-15);
  EXPECT_NEAR(b.state.particles.w[0].x, 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(b.state.particles.w[0].z, 2.0, 1e-15);
  EXPECT_NEAR(b.model.gravity.z, -9.80665, 1e-12);
  EXPECT_NEAR(b.model.pair(0, 0).delta_adh, 1.0e-8, 1e-22);
  EXPECT_NEAR(b.model.t_end, 1.0e-3, 1e-18);
  EXPECT_NEAR(b.output.interval, 1.0e-5, 1e-19);
  EXPECT_NEAR(b.model.dt, a.model.dt, 1e-9 * a.model.dt);
}

TEST(CaseFile, DefaultsOfOptionalKeys) {
  // no step, no rayleigh_fraction, no gravity, no dynamic_friction, no rolling damping, no
  // adhesion distance/gravity, no output block
  const std::string t = R"(time: {end: 2.0e-3}
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 1
    static_friction: 0.4
    rolling: {model: type_a, coefficient: 0.1}
    adhesion: {model: constant, fraction: 0.2}
particles:
  - {material: alumina, radius: 1.0e-4, position: [0, 0, 1.0e-3]}
  - {material: alumina, radius: 2.0e-4, position: [0, 0, 2.0e-3]}
)";
  const Case c = load(t);
  const Model& m = c.model;
  EXPECT_DOUBLE_EQ(m.gravity.x, 0.0);
  EXPECT_DOUBLE_EQ(m.gravity.y, 0.0);
  EXPECT_DOUBLE_EQ(m.gravity.z, -9.80665);
  // step auto with rayleigh_fraction 0.2 of the smallest particle
  EXPECT_NEAR(m.dt, 0.2 * rayleigh(3827.0, 2.0e7, 0.3, 1.0e-4), 1e-18);
  const contact::PairParams& p = m.pair(0, 0);
  EXPECT_DOUBLE_EQ(p.mu_s, 0.4);
  EXPECT_DOUBLE_EQ(p.mu_d, 0.4);  // dynamic_friction defaults to static_friction
  EXPECT_EQ(p.rolling, contact::RollingModel::type_a);
  EXPECT_DOUBLE_EQ(p.mu_r, 0.1);
  EXPECT_DOUBLE_EQ(p.eta_r, 0.3);
  EXPECT_EQ(p.adhesion, contact::AdhesionModel::constant);
  EXPECT_DOUBLE_EQ(p.delta_adh, 1.0e-8);  // adhesion distance default 10 nm
  EXPECT_DOUBLE_EQ(p.g_adh, 9.80665);     // gravity default: case
  // particles start at rest
  EXPECT_DOUBLE_EQ(norm(c.state.particles.v[1]), 0.0);
  EXPECT_DOUBLE_EQ(norm(c.state.particles.w[1]), 0.0);
  // output defaults: interval t_end / 100, everything written, directory out
  EXPECT_EQ(c.output.directory, "out");
  EXPECT_DOUBLE_EQ(c.output.interval, 2.0e-5);
  EXPECT_TRUE(c.output.particles_csv);
  EXPECT_TRUE(c.output.contacts_csv);
  EXPECT_TRUE(c.output.vtk);
  // skin 0.4 x the largest radius; no walls needed
  EXPECT_NEAR(m.skin, 0.4 * 2.0e-4, 1e-18);
  EXPECT_TRUE(m.walls.empty());
}

TEST(CaseFile, NoFrictionNoRollingNoAdhesionByDefault) {
  const std::string t = R"(time: {end: 1.0e-3}
materials:
  a: {density: 1000, youngs_modulus: 1.0e7, poisson_ratio: 0.2}
interactions:
  - {materials: [a, a], restitution: 1}
particles:
  - {material: a, radius: 1.0e-3, position: [0, 0, 0]}
)";
  const Case c = load(t);
  const contact::PairParams& p = c.model.pair(0, 0);
  EXPECT_DOUBLE_EQ(p.mu_s, 0.0);
  EXPECT_DOUBLE_EQ(p.mu_d, 0.0);
  EXPECT_EQ(p.rolling, contact::RollingModel::none);
  EXPECT_EQ(p.adhesion, contact::AdhesionModel::none);
  EXPECT_DOUBLE_EQ(p.delta_adh, 0.0);
  EXPECT_DOUBLE_EQ(p.gamma_n, 0.0);  // e = 1: no damping
  EXPECT_DOUBLE_EQ(c.model.max_adhesion_distance, 0.0);
}

TEST(CaseFile, ExplicitStepAndFraction) {
  const double t_r = rayleigh(3827.0, 2.0e7, 0.3, 1.29e-4);
  const Case a = load(with(kBase, "rayleigh_fraction: 0.2", "rayleigh_fraction: 0.05"));
  EXPECT_NEAR(a.model.dt, 0.05 * t_r, 1e-12 * t_r);
  const Case b = load(with(kBase, "step: auto", "step: 1.0e-6"));
  EXPECT_DOUBLE_EQ(b.model.dt, 1.0e-6);
  const Case c = load(with(kBase, "step: auto", "step: 1 us"));
  EXPECT_DOUBLE_EQ(c.model.dt, 1.0e-6);
  // the Rayleigh time itself is allowed
  const Case d = load(with(with(kBase, "step: auto", "step: 9.7e-6"), "interval: 1.0e-5",
                           "interval: 1.0e-4"));
  EXPECT_DOUBLE_EQ(d.model.dt, 9.7e-6);
}

TEST(CaseFile, AdhesionGravityEarthAndCase) {
  std::string moon = with(kBase, "gravity: [0, 0, -9.80665]", "gravity: [0, 0, -1.62]");
  EXPECT_DOUBLE_EQ(load(moon).model.pair(0, 0).g_adh, 1.62);
  EXPECT_DOUBLE_EQ(load(with(moon, "gravity: case", "gravity: earth")).model.pair(0, 0).g_adh,
                   9.80665);
  std::string zero_g = with(kBase, "gravity: [0, 0, -9.80665]", "gravity: [0, 0, 0]");
  EXPECT_DOUBLE_EQ(load(zero_g).model.pair(0, 0).g_adh, 0.0);
  EXPECT_DOUBLE_EQ(load(with(zero_g, "gravity: case", "gravity: earth")).model.pair(0, 0).g_adh,
                   9.80665);
  const Case none = load(with(kBase,
                              "{model: constant, fraction: 0.015, distance: 1.0e-8, gravity: case}",
                              "{model: none}"));
  EXPECT_EQ(none.model.pair(0, 0).adhesion, contact::AdhesionModel::none);
  EXPECT_DOUBLE_EQ(none.model.pair(0, 0).delta_adh, 0.0);
}

TEST(CaseFile, RollingModels) {
  const Case none = load(with(kBase, "{model: type_c, coefficient: 0.13, damping: 0.3}",
                              "{model: none}"));
  EXPECT_EQ(none.model.pair(0, 0).rolling, contact::RollingModel::none);
  const Case a = load(with(kBase, "model: type_c", "model: type_a"));
  EXPECT_EQ(a.model.pair(0, 0).rolling, contact::RollingModel::type_a);
  EXPECT_DOUBLE_EQ(a.model.pair(0, 0).mu_r, 0.13);
}

TEST(CaseFile, TwoMaterialsSymmetricPairs) {
  const std::string t = R"(time: {end: 1.0e-3}
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
  steel: {density: 7800, youngs_modulus: 2.0e11, poisson_ratio: 0.29}
interactions:
  - {materials: [alumina, alumina], restitution: 1, static_friction: 0.34}
  - {materials: [steel, alumina], restitution: 1.0, static_friction: 0.33, dynamic_friction: 0.2}
particles:
  - {material: alumina, radius: 1.0e-4, position: [0, 0, 1.0e-3]}
walls:
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 2]}
)";
  const Case c = load(t);
  const Model& m = c.model;
  ASSERT_EQ(m.n_materials(), 2);
  EXPECT_EQ(m.materials[1].name, "steel");
  EXPECT_TRUE(m.has_interaction(0, 1));
  EXPECT_TRUE(m.has_interaction(1, 0));
  EXPECT_FALSE(m.has_interaction(1, 1));  // steel never touches steel here: not required
  EXPECT_DOUBLE_EQ(m.pair(0, 1).mu_d, 0.2);
  EXPECT_DOUBLE_EQ(m.pair(1, 0).mu_d, 0.2);
  EXPECT_DOUBLE_EQ(m.pair(1, 0).restitution, 1.0);
  const double E_star =
      1.0 / ((1.0 - 0.09) / 2.0e7 + (1.0 - 0.29 * 0.29) / 2.0e11);
  EXPECT_NEAR(m.pair(0, 1).E_star, E_star, 1e-9 * E_star);
  EXPECT_EQ(m.walls[0].material, 1);
  EXPECT_DOUBLE_EQ(m.walls[0].normal.z, 1.0);  // normalised
}

TEST(CaseFile, WallVelocityAndNormalisedNormal) {
  const Case c = load(with(kBase, "normal: [0, 0, 1]}",
                           "normal: [3, 0, 4], velocity: [0, 0, 5 mm/s]}"));
  const Wall& w = c.model.walls[0];
  EXPECT_DOUBLE_EQ(w.normal.x, 0.6);
  EXPECT_DOUBLE_EQ(w.normal.z, 0.8);
  EXPECT_DOUBLE_EQ(wall_frame(w, 0.5e-3).twist.velocity.z, 5e-3);
  EXPECT_DOUBLE_EQ(wall_frame(w, 0.5e-3).point.z, 2.5e-6);
}

TEST(CaseFile, DomainSkinGuards) {
  std::string t = kBase + "domain: {min: [-1 mm, -1 mm, -1 mm], max: [1 mm, 1 mm, 5 mm]}\n" +
                  "neighbor: {skin: 50 um, sort: false}\nguards: {max_overlap_fraction: 0.05}\n";
  const Case c = load(t);
  EXPECT_TRUE(load(kBase).model.sort_particles);  // the default
  EXPECT_FALSE(c.model.sort_particles);
  EXPECT_TRUE(c.model.has_domain);
  EXPECT_DOUBLE_EQ(c.model.domain_min.x, -1e-3);
  EXPECT_DOUBLE_EQ(c.model.domain_max.z, 5e-3);
  EXPECT_DOUBLE_EQ(c.model.skin, 5e-5);
  EXPECT_DOUBLE_EQ(c.model.max_overlap_fraction, 0.05);
}

TEST(CaseFile, OutputFlagsAndDirectory) {
  std::string t = with(kBase, "particles_csv: true", "particles_csv: false");
  t = with(t, "contacts_csv: true", "contacts_csv: no");
  t = with(t, "vtk: true", "vtk: off");
  t = with(t, "directory: out", "directory: results/run1");
  const Case c = load(t);
  EXPECT_FALSE(c.output.particles_csv);
  EXPECT_FALSE(c.output.contacts_csv);
  EXPECT_FALSE(c.output.vtk);
  EXPECT_EQ(c.output.directory, "results/run1");
}

// Without a checkpoint interval, a checkpoint every tenth of the run (README, checkpoint row), at
// least one step; a run with no known end checkpoints every 10 output intervals. The three cases
// are built so that the rules give different numbers (end / 10, 10 x output.interval, dt).
TEST(CaseFile, CheckpointIntervalDefaultsToATenthOfTheRun) {
  const Case c = load(with(kBase, "end: 1.0e-3", "end: 2.0e-3"));
  EXPECT_TRUE(c.output.checkpoint);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 2.0e-4);  // not 10 x interval = 1e-4
  // a checkpoint block that only enables keeps the default
  const Case e = load(with(kBase, "end: 1.0e-3", "end: 2.0e-3") + "checkpoint: {enabled: true}\n");
  EXPECT_DOUBLE_EQ(e.output.checkpoint_interval, 2.0e-4);
  // a run shorter than ten steps: one checkpoint a step (dt = 0.2 Rayleigh times = 1.95 us)
  const Case s = load(with(with(kBase, "end: 1.0e-3", "end: 1.0e-5"), "interval: 1.0e-5",
                           "interval: 2.0e-6"));
  ASSERT_LT(s.model.t_end / 10.0, s.model.dt);
  EXPECT_DOUBLE_EQ(s.output.checkpoint_interval, s.model.dt);
  // no end time (a phase that waits for settling): 10 output intervals
  const Case n = load(with(with(kBase, "end: 1.0e-3, ", ""), "interval: 1.0e-5",
                           "interval: 2.0e-5") +
                      "phases:\n  - name: settle\n"
                      "    until: {settled: {kinetic_energy_per_particle: 1.0e-20 J}}\n");
  ASSERT_FALSE(std::isfinite(n.model.t_end));
  EXPECT_DOUBLE_EQ(n.output.checkpoint_interval, 2.0e-4);
}

TEST(CaseFile, CheckpointBlock) {
  const Case c = load(kBase + "checkpoint: {interval: 0.2 ms, enabled: false}\n");
  EXPECT_FALSE(c.output.checkpoint);
  EXPECT_DOUBLE_EQ(c.output.checkpoint_interval, 2.0e-4);
  const Case d = load(kBase + "checkpoint: {interval: 5.0e-4}\n");
  EXPECT_TRUE(d.output.checkpoint);  // enabled by default
  EXPECT_DOUBLE_EQ(d.output.checkpoint_interval, 5.0e-4);
}

TEST(CaseFile, FillLattice) {
  const Case c = load(kFill);
  const Particles& p = c.state.particles;
  // (19 - 2 * 0.882 - 0.2) / 2 -> 8 + 1 = 9 along x and y; (39 - 1.964) / 2 -> 18 + 1 = 19 in z
  EXPECT_EQ(p.size(), 9u * 9u * 19u);
  std::map<double, int> by_radius;
  for (size_t q = 0; q < p.size(); ++q) {
    ++by_radius[p.radius[q]];
    EXPECT_EQ(p.material[q], 0);
    EXPECT_GE(p.x[q].x, -9.5e-3 + 0.882e-3 - 1e-12);
    EXPECT_LE(p.x[q].x, 9.5e-3 - 0.882e-3 + 1e-12);
    EXPECT_GE(p.x[q].z, 1e-3 + 0.882e-3 - 1e-12);
    EXPECT_LE(p.x[q].z, 40e-3 - 0.882e-3 + 1e-12);
    EXPECT_DOUBLE_EQ(norm(p.v[q]), 0.0);
  }
  ASSERT_EQ(by_radius.size(), 3u);
  EXPECT_NEAR(by_radius.begin()->first, 0.666e-3, 1e-18);
  // mass fractions 0.274 / 0.452 / 0.274 -> number fractions ~ w / r^3 (within sampling noise)
  const double n0 = 0.274 / std::pow(0.666, 3), n1 = 0.452 / std::pow(0.774, 3),
               n2 = 0.274 / std::pow(0.882, 3);
  const double total = static_cast<double>(p.size());
  const std::vector<double> expect = {n0 / (n0 + n1 + n2), n1 / (n0 + n1 + n2),
                                      n2 / (n0 + n1 + n2)};
  int k = 0;
  for (const auto& [r, n] : by_radius) EXPECT_NEAR(n / total, expect[k++], 0.05) << "r = " << r;
  // dt from the smallest radius, skin from the largest
  EXPECT_NEAR(c.model.dt, 0.2 * rayleigh(3827.0, 2.0e7, 0.3, 0.666e-3), 1e-15);
  EXPECT_NEAR(c.model.skin, 0.4 * 0.882e-3, 1e-15);
}

TEST(CaseFile, FillIsSeededAndCountLimited) {
  const Case a = load(kFill), b = load(kFill);
  ASSERT_EQ(a.state.particles.size(), b.state.particles.size());
  for (size_t q = 0; q < a.state.particles.size(); ++q) {
    EXPECT_EQ(a.state.particles.x[q].x, b.state.particles.x[q].x);
    EXPECT_EQ(a.state.particles.radius[q], b.state.particles.radius[q]);
  }
  const Case c = load(with(kFill, "seed: 7", "seed: 8"));
  bool differs = false;
  for (size_t q = 0; q < a.state.particles.size(); ++q)
    differs |= a.state.particles.x[q].x != c.state.particles.x[q].x;
  EXPECT_TRUE(differs);
  const Case d = load(with(kFill, "seed: 7", "seed: 7\n    count: 100"));
  EXPECT_EQ(d.state.particles.size(), 100u);
  // the first particles do not depend on count
  EXPECT_EQ(d.state.particles.x[99].x, a.state.particles.x[99].x);
}

TEST(CaseFile, FillSingleRadiusDefaultSpacingAndVelocity) {
  const std::string t = R"(time: {end: 1.0e-3}
materials:
  a: {density: 1000, youngs_modulus: 1.0e7, poisson_ratio: 0.2}
interactions:
  - {materials: [a, a], restitution: 1}
fill:
  - {material: a, radius: 1 mm, min: [0, 0, 0], max: [10 mm, 10 mm, 10 mm], velocity: [0, 0, -1]}
)";
  const Case c = load(t);
  const Particles& p = c.state.particles;
  // spacing 2.2 R: floor((10 - 2) / 2.2) + 1 = 4 per axis
  ASSERT_EQ(p.size(), 64u);
  EXPECT_DOUBLE_EQ(p.x[0].x, 1e-3);
  EXPECT_NEAR(p.x[1].x, 1e-3 + 2.2e-3, 1e-15);  // x varies fastest
  EXPECT_DOUBLE_EQ(p.x[1].z, 1e-3);
  EXPECT_DOUBLE_EQ(p.v[63].z, -1.0);
  EXPECT_DOUBLE_EQ(p.radius[63], 1e-3);
}

TEST(CaseFile, ParticlesAndFillTogetherIdsInFileOrder) {
  const std::string t = with(kFill, "fill:",
                             "particles:\n  - {material: alumina, radius: 1 mm, position: [0, 0, "
                             "50 mm]}\nfill:");
  const Case c = load(with(t, "seed: 7", "seed: 7\n    count: 3"));
  ASSERT_EQ(c.state.particles.size(), 4u);
  EXPECT_DOUBLE_EQ(c.state.particles.x[0].z, 50e-3);  // the listed particle comes first
}

TEST(CaseFile, DefaultCaseTextParses) {
  const Case c = load_case_text(default_case_text(), "<built-in default case>", ".");
  EXPECT_GT(c.state.particles.size(), 100u);
  EXPECT_EQ(c.model.walls.size(), 5u);
  EXPECT_TRUE(c.model.has_domain);
  EXPECT_DOUBLE_EQ(c.output.interval, 0.01);
  EXPECT_FALSE(c.output.contacts_csv);
}

TEST(CaseFile, LoadCaseFileBaseDir) {
  const fs::path dir = fs::temp_directory_path() / ("sg_case_base_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "m.yaml";
  { std::ofstream(file) << kBase; }
  const Case c = load_case_file(file.string());
  EXPECT_EQ(c.file, file.string());
  EXPECT_EQ(fs::path(c.base_dir), dir);
  fs::remove_all(dir);
  try {
    load_case_file((dir / "missing.yaml").string());
    ADD_FAILURE() << "missing file accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "(file)");
    EXPECT_EQ(e.line(), 0);
  }
}

// ---------------------------------------------------------------- rejected inputs

TEST(CaseFileErrors, UnknownTopLevelKey) {
  const std::string t = with(kBase, "gravity: [0", "tiem: 1\ngravity: [0");
  const std::string why = EXPECT_INPUT_ERROR(t, "tiem", 2);
  EXPECT_TRUE(contains(why, "unknown key")) << why;
  EXPECT_TRUE(contains(why, "time")) << why;  // lists the allowed keys
}

TEST(CaseFileErrors, UnknownNestedKeys) {
  EXPECT_INPUT_ERROR(with(kBase, "density: 3827,", "densty: 3827,"),
                     "materials.alumina.densty", 4);
  EXPECT_INPUT_ERROR(with(kBase, "rayleigh_fraction", "rayleigh_frac"),
                     "time.rayleigh_frac", 1);
  EXPECT_INPUT_ERROR(with(kBase, "    restitution: 1.0", "    restitusion: 1.0"),
                     "interactions[0].restitusion", 7);
  EXPECT_INPUT_ERROR(with(kBase, "coefficient: 0.13", "coeficient: 0.13"),
                     "interactions[0].rolling.coeficient", 10);
  EXPECT_INPUT_ERROR(with(kBase, "fraction: 0.015", "fracton: 0.015"),
                     "interactions[0].adhesion.fracton", 11);
  EXPECT_INPUT_ERROR(with(kBase, "angular_velocity:", "omega:"), "particles[0].omega", 13);
  EXPECT_INPUT_ERROR(with(kBase, "point: [0, 0, 0]", "origin: [0, 0, 0]"), "walls[0].origin",
                     15);
  EXPECT_INPUT_ERROR(with(kBase, "  interval: 1.0e-5", "  intervall: 1.0e-5"),
                     "output.intervall", 18);
  EXPECT_INPUT_ERROR(kBase + "neighbor: {skn: 1.0e-5}\n", "neighbor.skn", 22);
  EXPECT_INPUT_ERROR(kBase + "guards: {max_overlap: 0.1}\n", "guards.max_overlap", 22);
  EXPECT_INPUT_ERROR(kBase + "domain: {min: [-1, -1, -1], max: [1, 1, 1], mid: 0}\n",
                     "domain.mid", 22);
  EXPECT_INPUT_ERROR(with(kFill, "jitter:", "jiter:"), "fill[0].jiter", 15);
}

TEST(CaseFileErrors, WrongUnit) {
  const std::string t = with(kBase, "youngs_modulus: 2.0e7", "youngs_modulus: \"20 m\"");
  const std::string why = EXPECT_INPUT_ERROR(t, "materials.alumina.youngs_modulus", 4);
  EXPECT_TRUE(contains(why, "length")) << why;
  EXPECT_TRUE(contains(why, "pressure")) << why;
  // unquoted works the same
  EXPECT_INPUT_ERROR(with(kBase, "youngs_modulus: 2.0e7", "youngs_modulus: 20 m"),
                     "materials.alumina.youngs_modulus", 4);
  EXPECT_INPUT_ERROR(with(kBase, "radius: 1.29e-4", "radius: 129 um/s"),
                     "particles[0].radius", 13);
  EXPECT_INPUT_ERROR(with(kBase, "position: [0, 0, 2.0e-4]", "position: [0, 0, 2 s]"),
                     "particles[0].position", 13);
  EXPECT_INPUT_ERROR(with(kBase, "gravity: [0, 0, -9.80665]", "gravity: [0, 0, -9.8 m/s]"),
                     "gravity", 2);
  EXPECT_INPUT_ERROR(with(kBase, "poisson_ratio: 0.3", "poisson_ratio: 0.3 Pa"),
                     "materials.alumina.poisson_ratio", 4);
  EXPECT_INPUT_ERROR(with(kBase, "end: 1.0e-3", "end: 1 mm"), "time.end", 1);
  EXPECT_INPUT_ERROR(with(kBase, "distance: 1.0e-8", "distance: 10 ns"),
                     "interactions[0].adhesion.distance", 11);
  EXPECT_INPUT_ERROR(with(kBase, "interval: 1.0e-5", "interval: ten"), "output.interval", 18);
  EXPECT_INPUT_ERROR(with(kBase, "density: 3827,", "density: 3827 kg,"),
                     "materials.alumina.density", 4);
}

TEST(CaseFileErrors, YoungsModulusNotPositive) {
  for (const char* bad : {"0", "-2.0e7", "0 MPa"}) {
    SCOPED_TRACE(bad);
    const std::string why = EXPECT_INPUT_ERROR(
        with(kBase, "youngs_modulus: 2.0e7", std::string("youngs_modulus: ") + bad),
        "materials.alumina.youngs_modulus", 4);
    EXPECT_TRUE(contains(why, "> 0")) << why;
  }
}

TEST(CaseFileErrors, DensityNotPositive) {
  EXPECT_INPUT_ERROR(with(kBase, "density: 3827,", "density: 0,"), "materials.alumina.density",
                     4);
}

TEST(CaseFileErrors, PoissonRatio) {
  const std::string why = EXPECT_INPUT_ERROR(
      with(kBase, "poisson_ratio: 0.3", "poisson_ratio: 0.5"), "materials.alumina.poisson_ratio",
      4);
  EXPECT_TRUE(contains(why, "[0, 0.5)")) << why;
  EXPECT_INPUT_ERROR(with(kBase, "poisson_ratio: 0.3", "poisson_ratio: -0.1"),
                     "materials.alumina.poisson_ratio", 4);
  EXPECT_INPUT_ERROR(with(kBase, "poisson_ratio: 0.3", "poisson_ratio: 0.7"),
                     "materials.alumina.poisson_ratio", 4);
  EXPECT_NO_THROW(load(with(kBase, "poisson_ratio: 0.3", "poisson_ratio: 0.0")));
  EXPECT_NO_THROW(load(with(kBase, "poisson_ratio: 0.3", "poisson_ratio: 0.499")));
}

TEST(CaseFileErrors, Restitution) {
  for (const char* bad : {"0", "0.0", "1.01", "2", "-0.5"}) {
    SCOPED_TRACE(bad);
    const std::string why =
        EXPECT_INPUT_ERROR(with(kBase, "restitution: 1.0", std::string("restitution: ") + bad),
                           "interactions[0].restitution", 7);
    EXPECT_TRUE(contains(why, "(0, 1]")) << why;
  }
  EXPECT_NO_THROW(load(with(kBase, "restitution: 1.0", "restitution: 1")));
  EXPECT_NO_THROW(load(with(kBase, "restitution: 1.0", "restitution: 0.01")));
}

TEST(CaseFileErrors, NegativeFriction) {
  // static negative (dynamic not given: it defaults to the static value)
  std::string t = with(kBase, "    dynamic_friction: 0.34\n", "");
  EXPECT_INPUT_ERROR(with(t, "static_friction: 0.34", "static_friction: -0.1"),
                     "interactions[0].static_friction", 8);
  // static negative with dynamic given
  EXPECT_INPUT_ERROR(with(kBase, "static_friction: 0.34", "static_friction: -0.1"),
                     "interactions[0].static_friction", 8);
  // dynamic negative
  EXPECT_INPUT_ERROR(with(kBase, "dynamic_friction: 0.34", "dynamic_friction: -0.1"),
                     "interactions[0].dynamic_friction", 9);
  // rolling coefficient negative
  EXPECT_INPUT_ERROR(with(kBase, "coefficient: 0.13", "coefficient: -0.13"),
                     "interactions[0].rolling.coefficient", 10);
}

TEST(CaseFileErrors, DynamicAboveStaticFriction) {
  const std::string why =
      EXPECT_INPUT_ERROR(with(kBase, "dynamic_friction: 0.34", "dynamic_friction: 0.5"),
                         "interactions[0].dynamic_friction", 9);
  EXPECT_TRUE(contains(why, "static_friction")) << why;
  EXPECT_TRUE(contains(why, "0.34")) << why;
  // dynamic given without static: static is 0, so any positive dynamic is too large
  EXPECT_INPUT_ERROR(with(kBase, "    static_friction: 0.34\n", ""),
                     "interactions[0].dynamic_friction", 8);
  EXPECT_NO_THROW(load(with(kBase, "dynamic_friction: 0.34", "dynamic_friction: 0.2")));
}

TEST(CaseFileErrors, RadiusNotPositive) {
  for (const char* bad : {"0", "-1.29e-4", "0 mm"}) {
    SCOPED_TRACE(bad);
    EXPECT_INPUT_ERROR(with(kBase, "radius: 1.29e-4", std::string("radius: ") + bad),
                       "particles[0].radius", 13);
  }
  EXPECT_INPUT_ERROR(with(kFill, "radii: [0.666 mm,", "radii: [0 mm,"), "fill[0].radii", 10);
  const std::string single = with(with(kFill, "    radii: [0.666 mm, 0.774 mm, 0.882 mm]\n", ""),
                                  "    mass_fractions: [0.274, 0.452, 0.274]\n",
                                  "    radius: -1 mm\n");
  EXPECT_INPUT_ERROR(single, "fill[0].radius", 10);
}

TEST(CaseFileErrors, UnknownMaterial) {
  std::string why = EXPECT_INPUT_ERROR(with(kBase, "{material: alumina, radius",
                                            "{material: steel, radius"),
                                       "particles[0].material", 13);
  EXPECT_TRUE(contains(why, "'steel'")) << why;
  EXPECT_TRUE(contains(why, "alumina")) << why;  // lists the defined ones
  EXPECT_INPUT_ERROR(with(kBase, "materials: [alumina, alumina]", "materials: [alumina, steel]"),
                     "interactions[0].materials", 6);
  EXPECT_INPUT_ERROR(with(kBase, "material: alumina, point", "material: steel, point"),
                     "walls[0].material", 15);
  EXPECT_INPUT_ERROR(with(kFill, "  - material: alumina", "  - material: glass"),
                     "fill[0].material", 9);
}

TEST(CaseFileErrors, MissingInteractionParticleWall) {
  // the wall is steel; alumina particles touch it, but there is no [alumina, steel] interaction
  std::string t = with(kBase, "materials:\n",
                       "materials:\n  steel: {density: 7800, youngs_modulus: 2e11, "
                       "poisson_ratio: 0.29}\n");
  t = with(t, "material: alumina, point", "material: steel, point");
  const std::string why = EXPECT_INPUT_ERROR(t, "walls[0].material", 16);
  EXPECT_TRUE(contains(why, "alumina")) << why;
  EXPECT_TRUE(contains(why, "steel")) << why;
}

TEST(CaseFileErrors, MissingInteractionParticleParticle) {
  // alumina and steel particles, only [alumina, alumina] and [steel, steel] defined
  std::string t = with(kBase, "materials:\n",
                       "materials:\n  steel: {density: 7800, youngs_modulus: 2e11, "
                       "poisson_ratio: 0.29}\n");
  t = with(t, "particles:\n",
           "  - {materials: [steel, steel], restitution: 1}\nparticles:\n  - {material: steel, "
           "radius: 1.0e-4, position: [0, 0, 1.0e-3]}\n");
  t = with(t, "walls:\n  - {type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}\n",
           "");
  // the error points at the interactions list (its first entry, line 7)
  const std::string why = EXPECT_INPUT_ERROR(t, "interactions", 7);
  EXPECT_TRUE(contains(why, "[alumina, steel]") || contains(why, "[steel, alumina]")) << why;
}

TEST(CaseFileErrors, DuplicateInteraction) {
  const std::string dup = "  - {materials: [alumina, alumina], restitution: 1}\nparticles:";
  std::string why = EXPECT_INPUT_ERROR(with(kBase, "particles:", dup),
                                       "interactions[1].materials", 12);
  EXPECT_TRUE(contains(why, "interactions[0]")) << why;
  // the same pair in the other order
  std::string t = with(kBase, "materials:\n",
                       "materials:\n  steel: {density: 7800, youngs_modulus: 2e11, "
                       "poisson_ratio: 0.29}\n");
  t = with(t, "particles:",
           "  - {materials: [alumina, steel], restitution: 1}\n"
           "  - {materials: [steel, alumina], restitution: 1}\nparticles:");
  EXPECT_INPUT_ERROR(t, "interactions[2].materials", 14);
}

TEST(CaseFileErrors, StepAboveRayleighTime) {
  // T_R = 9.77e-6 s for this particle
  const std::string why = EXPECT_INPUT_ERROR(with(kBase, "step: auto", "step: 1.0e-5"),
                                             "time.step", 1);
  EXPECT_TRUE(contains(why, "Rayleigh")) << why;
  EXPECT_INPUT_ERROR(with(kBase, "step: auto", "step: 20 us"), "time.step", 1);
  EXPECT_INPUT_ERROR(with(kBase, "step: auto", "step: 0"), "time.step", 1);
  EXPECT_INPUT_ERROR(with(kBase, "step: auto", "step: -1.0e-6"), "time.step", 1);
  EXPECT_INPUT_ERROR(with(kBase, "step: auto", "step: 1 mm"), "time.step", 1);
  EXPECT_INPUT_ERROR(with(kBase, "step: auto", "step: automatic"), "time.step", 1);
}

TEST(CaseFileErrors, TimeValues) {
  EXPECT_INPUT_ERROR(with(kBase, "end: 1.0e-3", "end: 0"), "time.end", 1);
  EXPECT_INPUT_ERROR(with(kBase, "end: 1.0e-3", "end: -1"), "time.end", 1);
  EXPECT_INPUT_ERROR(with(kBase, "rayleigh_fraction: 0.2", "rayleigh_fraction: 0"),
                     "time.rayleigh_fraction", 1);
  EXPECT_INPUT_ERROR(with(kBase, "rayleigh_fraction: 0.2", "rayleigh_fraction: 1.5"),
                     "time.rayleigh_fraction", 1);
  // step longer than the whole run
  EXPECT_INPUT_ERROR(with(with(kBase, "end: 1.0e-3", "end: 1.0e-6"), "step: auto",
                          "step: 2.0e-6"),
                     "time.step", 1);
}

TEST(CaseFileErrors, OutputIntervalBelowStep) {
  const std::string why = EXPECT_INPUT_ERROR(
      with(kBase, "interval: 1.0e-5", "interval: 1.0e-7"), "output.interval", 18);
  EXPECT_TRUE(contains(why, "time step")) << why;
  EXPECT_INPUT_ERROR(with(kBase, "interval: 1.0e-5", "interval: 0"), "output.interval", 18);
  EXPECT_INPUT_ERROR(with(kBase, "interval: 1.0e-5", "interval: -1"), "output.interval", 18);
}

TEST(CaseFileErrors, RollingModelTypo) {
  const std::string why = EXPECT_INPUT_ERROR(with(kBase, "model: type_c", "model: type-c"),
                                             "interactions[0].rolling.model", 10);
  EXPECT_TRUE(contains(why, "'type-c'")) << why;
  EXPECT_TRUE(contains(why, "type_c")) << why;
  EXPECT_INPUT_ERROR(with(kBase, "model: type_c", "model: typec"),
                     "interactions[0].rolling.model", 10);
  EXPECT_INPUT_ERROR(with(kBase, "{model: type_c, coefficient: 0.13, damping: 0.3}",
                          "{coefficient: 0.13}"),
                     "interactions[0].rolling.model", 10);
  EXPECT_INPUT_ERROR(with(kBase, "damping: 0.3}", "damping: 1.5}"),
                     "interactions[0].rolling.damping", 10);
  EXPECT_INPUT_ERROR(with(kBase, "model: constant", "model: constnt"),
                     "interactions[0].adhesion.model", 11);
}

TEST(CaseFileErrors, AdhesionGravity) {
  for (const char* bad : {"moon", "Earth", "9.81", "CASE"}) {
    SCOPED_TRACE(bad);
    const std::string why =
        EXPECT_INPUT_ERROR(with(kBase, "gravity: case", std::string("gravity: ") + bad),
                           "interactions[0].adhesion.gravity", 11);
    EXPECT_TRUE(contains(why, "'case' or 'earth'")) << why;
  }
  EXPECT_INPUT_ERROR(with(kBase, "fraction: 0.015", "fraction: -0.015"),
                     "interactions[0].adhesion.fraction", 11);
  EXPECT_INPUT_ERROR(with(kBase, "distance: 1.0e-8", "distance: -1.0e-8"),
                     "interactions[0].adhesion.distance", 11);
  EXPECT_INPUT_ERROR(with(kBase, "fraction: 0.015, ", ""), "interactions[0].adhesion.fraction",
                     11);
}

TEST(CaseFileErrors, MassFractionsNotSummingToOne) {
  const std::string why = EXPECT_INPUT_ERROR(
      with(kFill, "[0.274, 0.452, 0.274]", "[0.274, 0.452, 0.3]"), "fill[0].mass_fractions", 11);
  EXPECT_TRUE(contains(why, "sum to 1")) << why;
  EXPECT_TRUE(contains(why, "1.026")) << why;
  EXPECT_INPUT_ERROR(with(kFill, "[0.274, 0.452, 0.274]", "[0.2, 0.2, 0.2]"),
                     "fill[0].mass_fractions", 11);
  // one fraction per radius
  EXPECT_INPUT_ERROR(with(kFill, "[0.274, 0.452, 0.274]", "[0.5, 0.5]"), "fill[0].mass_fractions",
                     11);
  // negative fraction
  EXPECT_INPUT_ERROR(with(kFill, "[0.274, 0.452, 0.274]", "[-0.274, 1.0, 0.274]"),
                     "fill[0].mass_fractions", 11);
  // radii without mass_fractions
  EXPECT_INPUT_ERROR(with(kFill, "    mass_fractions: [0.274, 0.452, 0.274]\n", ""),
                     "fill[0].mass_fractions", 9);
}

TEST(CaseFileErrors, FillGeometry) {
  EXPECT_INPUT_ERROR(with(kFill, "spacing: 2.0 mm", "spacing: 1.5 mm"), "fill[0].spacing", 14);
  EXPECT_INPUT_ERROR(with(kFill, "max: [9.5 mm, 9.5 mm, 40 mm]", "max: [9.5 mm, -9.5 mm, 40 mm]"),
                     "fill[0].max", 13);
  EXPECT_INPUT_ERROR(with(kFill, "max: [9.5 mm, 9.5 mm, 40 mm]", "max: [-8 mm, 9.5 mm, 40 mm]"),
                     "fill[0].max", 13);
  EXPECT_INPUT_ERROR(with(kFill, "jitter: 0.1 mm", "jitter: -0.1 mm"), "fill[0].jitter", 15);
  EXPECT_INPUT_ERROR(with(kFill, "seed: 7", "seed: 7.5"), "fill[0].seed", 16);
  EXPECT_INPUT_ERROR(with(kFill, "seed: 7", "seed: 7\n    count: many"), "fill[0].count", 17);
  EXPECT_INPUT_ERROR(with(kFill, "    radii:", "    radius: 1 mm\n    radii:"), "fill[0].radii",
                     11);
  EXPECT_INPUT_ERROR(with(kFill, "    min: [-9.5 mm, -9.5 mm, 1 mm]\n", ""), "fill[0].min", 9);
}

TEST(CaseFileErrors, ZeroWallNormal) {
  const std::string why = EXPECT_INPUT_ERROR(with(kBase, "normal: [0, 0, 1]", "normal: [0, 0, 0]"),
                                             "walls[0].normal", 15);
  EXPECT_TRUE(contains(why, "zero")) << why;
  EXPECT_INPUT_ERROR(with(kBase, "normal: [0, 0, 1]", "normal: [0, 1]"), "walls[0].normal", 15);
  EXPECT_INPUT_ERROR(with(kBase, "normal: [0, 0, 1]", "normal: [0, 0, 1 m]"), "walls[0].normal",
                     15);
  EXPECT_INPUT_ERROR(with(kBase, "type: plane", "type: sphere"), "walls[0].type", 15);
}

// Regressions of parser bugs found in review: repeated keys, repeated materials, non-scalar keys,
// keys that a `model: none` block would ignore, a normal whose norm overflows.
TEST(CaseFileErrors, RepeatedKeysAndMaterials) {
  std::string why = EXPECT_INPUT_ERROR(
      with(kBase, "density: 3827,", "density: 3827, density: -5,"), "materials.alumina.density",
      4);
  EXPECT_TRUE(contains(why, "twice")) << why;
  EXPECT_INPUT_ERROR(kBase + "time: {end: 5.0e-3}\n", "time", 22);
  EXPECT_INPUT_ERROR(with(kBase, "materials:\n", "materials:\n  glass: {density: 1, youngs_modulus: 1, poisson_ratio: 0.1}\n  glass: {density: 1, youngs_modulus: 1, poisson_ratio: 0.1}\n"), "materials.glass", 5);
}

TEST(CaseFileErrors, NonScalarKey) {
  EXPECT_INPUT_ERROR(kBase + "[a, b]: 1\n", "(key)", 22);
  EXPECT_INPUT_ERROR(with(kBase, "{density: 3827,", "{[x]: 1, density: 3827,"), "materials.alumina",
                     4);
}

TEST(CaseFileErrors, ModelNoneTakesNoOtherKeys) {
  EXPECT_INPUT_ERROR(
      with(kBase, "{model: constant, fraction: 0.015, distance: 1.0e-8, gravity: case}",
           "{model: none, fraction: -1}"),
      "interactions[0].adhesion", 11);
  EXPECT_INPUT_ERROR(with(kBase, "{model: type_c, coefficient: 0.13, damping: 0.3}",
                          "{model: none, coefficient: -1}"),
                     "interactions[0].rolling", 10);
}

// Found by fuzzing (fuzz/case_file_fuzz.cpp): a list entry without a required key made yaml-cpp
// throw InvalidNode instead of an InputError naming the key.
TEST(CaseFileErrors, FuzzRegressionEntryWithoutRequiredKey) {
  EXPECT_INPUT_ERROR(with(kBase, "  - materials: [alumina, alumina]\n", "  - restitution: 0.5\n  - materials: [alumina, alumina]\n"), "interactions[0].materials", 6);
}

TEST(CaseFile, HugeNormalIsNormalised) {
  const Case c = load(with(with(kBase, "normal: [0, 0, 1]", "normal: [1e200, 1e200, 0]"),
                           "point: [0, 0, 0]", "point: [-1, -1, 0]"));
  EXPECT_NEAR(c.model.walls[0].normal.x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(c.model.walls[0].normal.y, std::sqrt(0.5), 1e-15);
}

TEST(CaseFileErrors, DomainSkinGuardValues) {
  EXPECT_INPUT_ERROR(kBase + "domain: {min: [-1, -1, -1], max: [1, -2, 1]}\n", "domain.max", 22);
  EXPECT_INPUT_ERROR(kBase + "domain: {min: [-1, -1, 1], max: [1, 1, 2]}\n", "domain", 22);
  EXPECT_INPUT_ERROR(kBase + "domain: {max: [1, 1, 1]}\n", "domain.min", 22);
  EXPECT_INPUT_ERROR(kBase + "neighbor: {skin: 0}\n", "neighbor.skin", 22);
  EXPECT_INPUT_ERROR(kBase + "neighbor: {sort: sometimes}\n", "neighbor.sort", 22);
  EXPECT_INPUT_ERROR(kBase + "guards: {max_overlap_fraction: 0}\n",
                     "guards.max_overlap_fraction", 22);
  EXPECT_INPUT_ERROR(kBase + "guards: {max_overlap_fraction: 1.5}\n",
                     "guards.max_overlap_fraction", 22);
}

TEST(CaseFileErrors, CheckpointValues) {
  EXPECT_INPUT_ERROR(kBase + "checkpoint: {every: 1.0e-4}\n", "checkpoint.every", 22);
  const std::string why = EXPECT_INPUT_ERROR(kBase + "checkpoint: {interval: 1.0e-7}\n",
                                             "checkpoint.interval", 22);
  EXPECT_TRUE(contains(why, "time step")) << why;
  EXPECT_INPUT_ERROR(kBase + "checkpoint: {enabled: sometimes}\n", "checkpoint.enabled", 22);
}

TEST(CaseFileErrors, WrongTypes) {
  EXPECT_INPUT_ERROR(with(kBase, "vtk: true", "vtk: maybe"), "output.vtk", 21);
  EXPECT_INPUT_ERROR(with(kBase, "radius: 1.29e-4", "radius: [1, 2]"), "particles[0].radius",
                     13);
  EXPECT_INPUT_ERROR(with(kBase, "gravity: [0, 0, -9.80665]", "gravity: -9.80665"), "gravity",
                     2);
  EXPECT_INPUT_ERROR(with(kBase, "materials: [alumina, alumina]", "materials: alumina"),
                     "interactions[0].materials", 6);
  EXPECT_INPUT_ERROR(with(kBase, "{density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}",
                          "[3827, 2.0e7, 0.3]"),
                     "materials.alumina", 4);
}

TEST(CaseFileErrors, MissingRequiredKeys) {
  EXPECT_INPUT_ERROR(with(kBase, "    restitution: 1.0\n", ""), "interactions[0].restitution",
                     6);
  EXPECT_INPUT_ERROR(with(kBase, "radius: 1.29e-4, ", ""), "particles[0].radius", 13);
  EXPECT_INPUT_ERROR(with(kBase, "position: [0, 0, 2.0e-4], ", ""), "particles[0].position",
                     13);
  EXPECT_INPUT_ERROR(with(kBase, "density: 3827, ", ""), "materials.alumina.density", 4);
  EXPECT_INPUT_ERROR(with(kBase, "end: 1.0e-3, ", ""), "time.end", 1);
  EXPECT_INPUT_ERROR(with(kBase, "time: {end: 1.0e-3, step: auto, rayleigh_fraction: 0.2}\n",
                          ""),
                     "time", 1);
  // step auto needs a particle
  std::string no_particles = with(
      kBase,
      "particles:\n  - {material: alumina, radius: 1.29e-4, position: [0, 0, 2.0e-4], velocity: "
      "[0, 0, -0.1], angular_velocity: [0, 0, 0]}\n",
      "");
  EXPECT_INPUT_ERROR(no_particles, "time.step", 1);
}

TEST(CaseFileErrors, YamlSyntaxError) {
  // a mapping value where none may start (line 4)
  const std::string t = with(kBase, "  alumina: {density: 3827, youngs_modulus: 2.0e7, "
                                       "poisson_ratio: 0.3}",
                             "  alumina: density: 3827");
  const std::string why = EXPECT_INPUT_ERROR(t, "(syntax)", 4);
  EXPECT_FALSE(why.empty());
  // an unclosed flow sequence is reported, whatever the line
  try {
    load(with(kBase, "gravity: [0, 0, -9.80665]", "gravity: [0, 0, -9.80665"));
    ADD_FAILURE() << "accepted an unclosed [";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "(syntax)");
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_GE(e.line(), 2);
  }
}

TEST(CaseFileErrors, NotAMapping) {
  EXPECT_INPUT_ERROR("- 1\n- 2\n", "(top level)", 1);
}

// ---------------------------------------------------------------- the CLI, end to end

int run_command(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, sep)) out.push_back(cell);
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

// significant digits of a decimal number as printed ("-1.2340e-05" -> 4)
int significant_digits(const std::string& s) {
  std::string m = s.substr(0, s.find_first_of("eE"));
  std::string digits;
  for (char ch : m)
    if (ch >= '0' && ch <= '9') digits += ch;
  const size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 0;
  digits = digits.substr(first);
  const size_t last = digits.find_last_not_of('0');
  return static_cast<int>(last + 1);
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() /
           ("sg_case_" + tag + "_" + std::to_string(getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// One sphere (radius and velocity with 14 significant digits) starts touching the floor, wall 0,
// moving down; wall 1 is a far ceiling. 205 steps of 1e-5 s, a record every 1e-4 s.
const std::string kDrop = R"(time: {end: 2.05e-3, step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.25}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
particles:
  - {material: glass, radius: 1.2345678901234e-3, position: [0, 0, 1.2345678901234e-3], velocity: [0.012345678901234, 0, -0.12345678901234]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: glass, point: [0, 0, 1], normal: [0, 0, -1]}
output: {directory: res, interval: 1.0e-4}
)";

TEST(CaseFileCli, RunWritesAllOutputs) {
  TempDir tmp("cli_run");
  const fs::path case_path = tmp.path / "drop.yaml";
  { std::ofstream(case_path) << kDrop; }
  const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" run \"" + case_path.string() +
                          "\" --threads 1 --quiet > \"" + (tmp.path / "stdout.txt").string() +
                          "\" 2> \"" + (tmp.path / "stderr.txt").string() + "\"";
  ASSERT_EQ(run_command(cmd), 0) << slurp(tmp.path / "stderr.txt");
  // output.directory is relative to the case file's folder
  const fs::path out = tmp.path / "res";
  ASSERT_TRUE(fs::is_directory(out)) << slurp(tmp.path / "stderr.txt");

  // summary.json
  const std::string summary = slurp(out / "summary.json");
  for (const char* key : {"n_particles", "steps", "time_step", "simulated_time", "wall_seconds",
                          "particle_steps_per_second"})
    EXPECT_TRUE(contains(summary, std::string("\"") + key + "\":")) << key << "\n" << summary;
  auto json_number = [&](const std::string& key) {
    std::smatch m;
    const std::regex re("\"" + key + "\":\\s*([-+0-9.eE]+)");
    if (!std::regex_search(summary, m, re)) {
      ADD_FAILURE() << "no number for " << key;
      return std::nan("");
    }
    return std::stod(m[1].str());
  };
  EXPECT_EQ(json_number("n_particles"), 1.0);
  EXPECT_EQ(json_number("steps"), 205.0);
  EXPECT_DOUBLE_EQ(json_number("time_step"), 1.0e-5);
  EXPECT_NEAR(json_number("simulated_time"), 2.05e-3, 1e-12);
  EXPECT_GE(json_number("wall_seconds"), 0.0);
  EXPECT_GE(json_number("particle_steps_per_second"), 0.0);
  // the rate is the particle-steps done (1 x 205) over the wall time, both printed to 6 digits
  // (each step was once counted twice)
  if (json_number("wall_seconds") > 0.0) {
    EXPECT_NEAR(json_number("particle_steps_per_second") * json_number("wall_seconds"), 205.0,
                205.0 * 2e-5);
  }
  EXPECT_TRUE(contains(summary, "\"status\": \"completed\"")) << summary;

  // the record times: t = 0, every 1e-4 s, and the end time 2.05e-3 s
  std::vector<double> times;
  for (int k = 0; k <= 20; ++k) times.push_back(k * 1.0e-4);
  times.push_back(2.05e-3);

  // particles.csv
  const std::vector<std::string> prow = lines_of(slurp(out / "particles.csv"));
  ASSERT_FALSE(prow.empty());
  EXPECT_EQ(prow[0], "time,id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material");
  ASSERT_EQ(prow.size(), 1 + times.size());
  for (size_t k = 0; k < times.size(); ++k) {
    const std::vector<std::string> f = split(prow[k + 1], ',');
    ASSERT_EQ(f.size(), 13u) << prow[k + 1];
    EXPECT_NEAR(std::stod(f[0]), times[k], 1e-12) << prow[k + 1];
    EXPECT_EQ(f[1], "0");  // ids are 0-based
    EXPECT_NEAR(std::stod(f[11]), 1.2345678901234e-3, 1e-15) << prow[k + 1];
    EXPECT_EQ(f[12], "0");  // the case's first (only) material
  }
  // t = 0 record is the input, to 12 significant digits or better
  const std::vector<std::string> first = split(prow[1], ',');
  EXPECT_NEAR(std::stod(first[4]), 1.2345678901234e-3, 1.2345678901234e-3 * 1e-12) << prow[1];
  EXPECT_NEAR(std::stod(first[5]), 0.012345678901234, 0.012345678901234 * 1e-12) << prow[1];
  EXPECT_NEAR(std::stod(first[7]), -0.12345678901234, 0.12345678901234 * 1e-12) << prow[1];
  EXPECT_GE(significant_digits(first[4]), 12) << first[4];
  EXPECT_GE(significant_digits(first[5]), 12) << first[5];
  EXPECT_GE(significant_digits(first[11]), 12) << first[11];
  // sliding in +x on a floor with normal +z, friction spins the sphere about +y (right-handed:
  // rolling without slip would be v_x = R w_y)
  const std::vector<std::string> second = split(prow[2], ',');
  EXPECT_GT(std::stod(second[5]), 0.0) << prow[2];
  EXPECT_GT(std::stod(second[9]), 0.0) << prow[2];
  EXPECT_EQ(std::stod(second[8]), 0.0) << prow[2];
  EXPECT_EQ(std::stod(second[10]), 0.0) << prow[2];
  // later positions are generic numbers, printed with >= 12 significant digits
  const std::vector<std::string> last = split(prow.back(), ',');
  EXPECT_GE(std::max(significant_digits(last[2]), significant_digits(last[4])), 12) << prow.back();

  // contacts.csv: the sphere sits on wall 0, so j = -1
  const std::vector<std::string> crow = lines_of(slurp(out / "contacts.csv"));
  ASSERT_FALSE(crow.empty());
  EXPECT_EQ(crow[0], "time,i,j,overlap,normal_force,tangential_force");
  int n_wall0_touching = 0;
  for (size_t k = 1; k < crow.size(); ++k) {
    const std::vector<std::string> f = split(crow[k], ',');
    ASSERT_EQ(f.size(), 6u) << crow[k];
    const double t = std::stod(f[0]);
    EXPECT_TRUE(std::any_of(times.begin(), times.end(),
                            [&](double r) { return std::fabs(r - t) < 1e-12; }))
        << "contact row at a time that is not a record: " << crow[k];
    EXPECT_EQ(f[1], "0") << crow[k];
    EXPECT_EQ(f[2], "-1") << crow[k];  // only the floor (wall 0) is ever touched
    const double overlap = std::stod(f[3]), fn = std::stod(f[4]), ft = std::stod(f[5]);
    EXPECT_GE(ft, 0.0) << crow[k];  // a magnitude
    if (overlap > 0.0) {
      // no adhesion: never attractive; the clamped dashpot may leave 0 at the end of unloading
      EXPECT_GE(fn, 0.0) << crow[k];
      if (fn > 0.0) ++n_wall0_touching;
      EXPECT_GE(std::max(significant_digits(f[3]), significant_digits(f[4])), 12) << crow[k];
    }
  }
  EXPECT_GE(n_wall0_touching, 2) << "expected the sphere pressed into the floor at t = 1e-4 "
                                    "and 2e-4 s";

  // VTK: one .vtu per record, listed in particles.pvd; walls.vtp
  EXPECT_TRUE(fs::is_regular_file(out / "walls.vtp"));
  const std::string pvd = slurp(out / "particles.pvd");
  EXPECT_TRUE(contains(pvd, "<VTKFile type=\"Collection\"")) << pvd;
  size_t n_vtu = 0;
  for (const auto& e : fs::directory_iterator(out / "vtk")) n_vtu += e.path().extension() == ".vtu";
  EXPECT_EQ(n_vtu, times.size());
  size_t n_sets = 0;
  for (size_t at = pvd.find("<DataSet"); at != std::string::npos; at = pvd.find("<DataSet", at + 1))
    ++n_sets;
  EXPECT_EQ(n_sets, times.size());
  EXPECT_TRUE(contains(pvd, "file=\"vtk/particles_000000.vtu\"")) << pvd;
  EXPECT_TRUE(fs::is_regular_file(out / "vtk" / "particles_000000.vtu"));

  // the final checkpoint is kept; no CSV is left under its temporary .part name
  EXPECT_TRUE(fs::is_regular_file(out / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "particles.csv.part"));
  EXPECT_FALSE(fs::exists(out / "contacts.csv.part"));
}

TEST(CaseFileCli, OutOptionOverridesDirectory) {
  TempDir tmp("cli_out");
  const fs::path case_path = tmp.path / "drop.yaml";
  std::string t = with(kDrop, "end: 2.05e-3", "end: 1.0e-4");
  t = with(t, "interval: 1.0e-4}", "interval: 1.0e-4, vtk: false, contacts_csv: false}");
  t += "checkpoint: {enabled: false}\n";
  { std::ofstream(case_path) << t; }
  const fs::path out = tmp.path / "elsewhere";
  const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" run \"" + case_path.string() +
                          "\" --out \"" + out.string() + "\" --threads 1 --quiet 2> \"" +
                          (tmp.path / "stderr.txt").string() + "\"";
  ASSERT_EQ(run_command(cmd), 0) << slurp(tmp.path / "stderr.txt");
  EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "particles.csv"));
  EXPECT_FALSE(fs::exists(out / "contacts.csv"));  // contacts_csv: false
  EXPECT_FALSE(fs::exists(out / "particles.pvd"));  // vtk: false
  EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));  // checkpoint.enabled: false
  EXPECT_FALSE(fs::exists(tmp.path / "res"));
}

TEST(CaseFileCli, BadCaseExitsWithCode2) {
  TempDir tmp("cli_bad");
  const fs::path case_path = tmp.path / "bad.yaml";
  const std::string bad = with(kDrop, "youngs_modulus: 20 MPa", "youngs_modulus: 20 m");
  { std::ofstream(case_path) << bad; }
  const fs::path err = tmp.path / "stderr.txt";
  const std::string expect = case_path.string() + ":4: key 'materials.glass.youngs_modulus'";
  for (const char* sub : {"check", "run"}) {
    SCOPED_TRACE(sub);
    const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" " + sub + " \"" +
                            case_path.string() + "\" > /dev/null 2> \"" + err.string() + "\"";
    EXPECT_EQ(run_command(cmd), 2);
    const std::string text = slurp(err);
    EXPECT_TRUE(contains(text, expect)) << "stderr: " << text;
  }
  EXPECT_FALSE(fs::exists(tmp.path / "res"));  // nothing was run
  // check on a good case exits 0
  { std::ofstream(case_path) << kDrop; }
  EXPECT_EQ(run_command(std::string("\"") + SANDGLASS_CLI + "\" check \"" + case_path.string() +
                        "\" > /dev/null 2>&1"),
            0);
  EXPECT_FALSE(fs::exists(tmp.path / "res"));  // check runs nothing
}

// The number after "KEY": in a summary.json text; NaN (and a failure) when there is none.
double summary_number(const std::string& summary, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\":\\s*([-+0-9.eE]+)");
  if (!std::regex_search(summary, m, re)) {
    ADD_FAILURE() << "no number for " << key << " in\n" << summary;
    return std::nan("");
  }
  return std::stod(m[1].str());
}

// `sandglass run` with no case runs the built-in default case (examples/pour/pour.yaml, whose own
// output.directory is `out`) into out/default/ under the current directory (README, "For a
// first look"). 2 ms of the pour: 199 steps of its 1539 beads.
TEST(CaseFileCli, NoCaseRunsTheDefaultIntoOutDefault) {
  TempDir tmp("cli_default");
  const Case def = load_case_text(default_case_text(), "<built-in default case>", ".");
  ASSERT_EQ(def.state.particles.size(), 1539u);  // the pour's fill
  const std::string cmd = "cd \"" + tmp.path.string() + "\" && \"" + SANDGLASS_CLI +
                          "\" run --set time.end=0.002 --set output.vtk=false --threads 1 "
                          "--quiet > stdout.txt 2> stderr.txt";
  ASSERT_EQ(run_command(cmd), 0) << slurp(tmp.path / "stderr.txt");
  const fs::path out = tmp.path / "out" / "default";
  ASSERT_TRUE(fs::is_regular_file(out / "summary.json")) << slurp(tmp.path / "stderr.txt");
  const std::string summary = slurp(out / "summary.json");
  EXPECT_TRUE(contains(summary, "\"status\": \"completed\"")) << summary;
  EXPECT_EQ(summary_number(summary, "n_particles"), 1539.0);
  // the run ends at the first step at or after 2 ms (199 steps of 10.08 us)
  EXPECT_EQ(summary_number(summary, "steps"), std::ceil(0.002 / def.model.dt)) << summary;
  EXPECT_GE(summary_number(summary, "simulated_time"), 0.002) << summary;
  EXPECT_LT(summary_number(summary, "simulated_time"), 0.002 + def.model.dt) << summary;
  EXPECT_TRUE(fs::is_regular_file(out / "particles.csv"));
  EXPECT_FALSE(fs::exists(out / "particles.pvd"));  // the --set reached the built-in case
  // nothing else is written beside out/default
  std::set<std::string> top, under_out;
  for (const auto& e : fs::directory_iterator(tmp.path)) top.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(tmp.path / "out"))
    under_out.insert(e.path().filename().string());
  EXPECT_EQ(top, (std::set<std::string>{"out", "stderr.txt", "stdout.txt"}));
  EXPECT_EQ(under_out, std::set<std::string>{"default"});
}

// An output directory that cannot be made (its parent is a file) fails the run: exit 3 (README,
// exit codes), with the directory named, before any step.
TEST(CaseFileCli, UnwritableOutputDirectoryExitsWith3) {
  TempDir tmp("cli_unwritable");
  const fs::path case_path = tmp.path / "drop.yaml";
  { std::ofstream(case_path) << kDrop; }
  { std::ofstream(tmp.path / "a_file") << "not a directory\n"; }
  const fs::path out = tmp.path / "a_file" / "out";
  const fs::path err = tmp.path / "stderr.txt";
  const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" run \"" + case_path.string() +
                          "\" --out \"" + out.string() + "\" --threads 1 --quiet 2> \"" +
                          err.string() + "\"";
  EXPECT_EQ(run_command(cmd), 3) << slurp(err);
  EXPECT_TRUE(contains(slurp(err), "cannot create output directory " + out.string())) << slurp(err);
  EXPECT_FALSE(fs::exists(tmp.path / "res"));
}

// A sphere set on the floor, touching and at rest, sinks to its Hertz static overlap and stays
// there: m g = (4/3) E* sqrt(R) delta^(3/2), E* = E / (2 (1 - nu^2)) (sphere and wall of one
// material). With e = 0.5 the oscillation about it (period ~1.2 ms, amplitude delta at first)
// loses half its amplitude every half period; after 10 ms, ~17 half periods, less than 1e-4 of
// delta is left, so 1e-3 relative bounds the check against Hertz. The floor is wall 0.
const std::string kRest = R"(time: {end: 10.0e-3, step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.25}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
particles:
  - {material: glass, radius: 1.2345678901234e-3, position: [0, 0, 1.2345678901234e-3]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
output: {directory: res, interval: 1.0e-3, vtk: false, contacts_csv: false}
checkpoint: {enabled: false}
)";

// summary.json's `threads` is the --threads given, and its `max_overlap_fraction` (largest
// overlap / smaller radius over the contacts active at the end) is the RunSummary's: the same
// case run in process with one thread gives the same bits (results do not depend on the thread
// count), and the file prints 6 significant digits, so they agree to 5e-6 relative.
TEST(CaseFileCli, SummaryRecordsThreadsAndTheFinalOverlap) {
  TempDir tmp("cli_summary_keys");
  const fs::path case_path = tmp.path / "rest.yaml";
  { std::ofstream(case_path) << kRest; }
  const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" run \"" + case_path.string() +
                          "\" --threads 2 --quiet 2> \"" + (tmp.path / "stderr.txt").string() +
                          "\"";
  ASSERT_EQ(run_command(cmd), 0) << slurp(tmp.path / "stderr.txt");
  const std::string summary = slurp(tmp.path / "res" / "summary.json");
  EXPECT_TRUE(contains(summary, "\"status\": \"completed\"")) << summary;
  EXPECT_EQ(summary_number(summary, "threads"), 2.0) << summary;
  const double file_overlap = summary_number(summary, "max_overlap_fraction");
  ASSERT_TRUE(std::isfinite(file_overlap)) << summary;
  EXPECT_GE(file_overlap, 0.0);
  EXPECT_EQ(summary_number(summary, "active_contacts"), 1.0) << summary;

  Case c = load_case_text(kRest, "rest.yaml", tmp.path.string());
  RunOptions o;
  o.out_dir = (tmp.path / "in_process").string();
  o.threads = 1;
  o.progress = false;
  const RunSummary s = run_case(c, o);
  ASSERT_EQ(s.status, "completed") << s.message;
  EXPECT_EQ(s.threads, 1);
  EXPECT_NEAR(file_overlap, s.max_overlap_fraction, 5e-6 * s.max_overlap_fraction);

  const double R = 1.2345678901234e-3, E = 20e6, nu = 0.25, rho = 2500.0, g = 9.80665;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double E_star = E / (2.0 * (1.0 - nu * nu));
  const double delta = std::pow(3.0 * m * g / (4.0 * E_star * std::sqrt(R)), 2.0 / 3.0);
  EXPECT_NEAR(s.max_overlap_fraction, delta / R, 1e-3 * delta / R);
}

}  // namespace
}  // namespace sg
