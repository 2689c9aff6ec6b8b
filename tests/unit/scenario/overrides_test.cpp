// --set PATH=VALUE overrides and the expansion of a case into the plain case it runs: values land
// where the path says, errors name the --set with the same key and reason as the file's own,
// and expanding is a fixed point that parses to the same model.
#include "sandglass/io/overrides.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"

namespace sg {
namespace {

// A small valid case (line 1 is `time:`).
const std::string kCase = R"(time: {end: 1.0e-3, step: auto, rayleigh_fraction: 0.2}
gravity: [0, 0, -9.80665]
materials:
  alumina: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 1.0
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.015, distance: 1.0e-8, gravity: case}
particles:
  - {material: alumina, radius: 1.29e-4, position: [0, 0, 2.0e-4], velocity: [0, 0, -0.1]}
walls:
  - {type: plane, material: alumina, point: [0, 0, 0], normal: [0, 0, 1]}
output: {directory: out, interval: 1.0e-5, vtk: false}
)";

Case load(const std::vector<std::string>& sets, const std::string& text = kCase) {
  std::vector<Override> o;
  for (const std::string& s : sets) o.push_back(parse_override(s));
  return load_case_text(text, "test.yaml", ".", o);
}

// The InputError of loading with these overrides (fails the test if there is none).
InputError error_of(const std::vector<std::string>& sets, const std::string& text = kCase) {
  try {
    load(sets, text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << (sets.empty() ? "" : sets.back());
  return InputError("", 0, "", "");
}

std::string with(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  std::string out = text;
  if (at != std::string::npos) out.replace(at, from.size(), to);
  return out;
}

TEST(Overrides, ValuesLandAtTheirPath) {
  const Case c = load({"interactions[0].adhesion.fraction=0.5", "gravity=[0,0,-1.62]",
                       "materials.alumina.density=4000 kg/m^3", "time.end=2 ms",
                       "particles[0].position[2]=0.3 mm"});
  EXPECT_DOUBLE_EQ(c.model.pair(0, 0).f_adh, 0.5);
  EXPECT_DOUBLE_EQ(c.model.gravity.z, -1.62);
  EXPECT_DOUBLE_EQ(c.model.gravity.x, 0.0);
  EXPECT_DOUBLE_EQ(c.model.materials[0].density, 4000.0);
  EXPECT_DOUBLE_EQ(c.model.t_end, 2e-3);
  EXPECT_DOUBLE_EQ(c.state.particles.x[0].z, 3e-4);
  // without overrides the case is the file's
  const Case plain = load({});
  EXPECT_DOUBLE_EQ(plain.model.pair(0, 0).f_adh, 0.015);
  EXPECT_EQ(plain.text, kCase);  // the file's own text is kept for checkpoints
}

TEST(Overrides, LaterOverrideWinsAndMissingKeysAreCreated) {
  const Case c = load({"time.end=2e-3", "time.end=3e-3", "neighbor.skin=2e-5"});
  EXPECT_DOUBLE_EQ(c.model.t_end, 3e-3);
  EXPECT_DOUBLE_EQ(c.model.skin, 2e-5);  // neighbor: did not exist
  // a mapping value replaces the whole entry
  const Case d = load({"interactions[0].adhesion={model: none}"});
  EXPECT_DOUBLE_EQ(d.model.pair(0, 0).f_adh, 0.0);
}

TEST(Overrides, BadPathsNameTheSet) {
  InputError e = error_of({"interactions[3].restitution=0.5"});
  EXPECT_EQ(e.file(), "--set interactions[3].restitution");
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.key(), "interactions[3]");
  EXPECT_NE(e.reason().find("out of range (interactions has 1 entries)"), std::string::npos)
      << e.what();
  EXPECT_EQ(std::string(e.what()),
            "--set interactions[3].restitution: key 'interactions[3]': " + e.reason());

  e = error_of({"time.end.unit=1"});
  EXPECT_EQ(e.key(), "time.end.unit");
  EXPECT_NE(e.reason().find("time.end is a value, not a mapping"), std::string::npos) << e.what();
  e = error_of({"gravity.z=1"});
  EXPECT_NE(e.reason().find("gravity is a list, not a mapping"), std::string::npos) << e.what();
  e = error_of({"materials[0].density=1"});
  EXPECT_NE(e.reason().find("materials is a mapping, not a list"), std::string::npos) << e.what();
  e = error_of({"gravity=[0, 0"});
  EXPECT_EQ(e.file(), "--set gravity");
  EXPECT_NE(e.reason().find("not YAML"), std::string::npos) << e.what();

  for (const char* arg : {"no_equals_sign", "=1", "a..b=1", "a[x]=1", "a[1=1", "a.=1", "a]b=1"}) {
    try {
      parse_override(arg);
      ADD_FAILURE() << "accepted " << arg;
    } catch (const InputError& x) {
      EXPECT_EQ(x.file().rfind("--set ", 0), 0u) << x.what();
    }
  }
}

// A bad value given by --set gets the error the file would give for it, naming the --set.
TEST(Overrides, BadValuesGetTheFilesErrorNamingTheSet) {
  struct Row {
    const char* set;   // PATH=VALUE
    const char* from;  // the same value written into the file
    const char* to;
    const char* key;
  };
  const Row rows[] = {
      {"interactions[0].restitution=1.5", "restitution: 1.0", "restitution: 1.5",
       "interactions[0].restitution"},
      {"interactions[0].adhesion.fraction=abc", "fraction: 0.015", "fraction: abc",
       "interactions[0].adhesion.fraction"},
      {"gravity=[0, 0, 1 kg]", "gravity: [0, 0, -9.80665]", "gravity: [0, 0, 1 kg]", "gravity"},
      {"time.end=-1", "end: 1.0e-3", "end: -1", "time.end"},
      {"time={end: 1e-3, ende: 2}", "time: {end: 1.0e-3, step: auto, rayleigh_fraction: 0.2}",
       "time: {end: 1e-3, ende: 2}", "time.ende"},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.set);
    const InputError by_set = error_of({r.set});
    const InputError by_file = error_of({}, with(kCase, r.from, r.to));
    EXPECT_EQ(by_file.file(), "test.yaml");
    EXPECT_GT(by_file.line(), 0);
    EXPECT_EQ(by_set.file(), "--set " + std::string(r.set).substr(0, std::string(r.set).find('=')));
    EXPECT_EQ(by_set.line(), 0);
    EXPECT_EQ(by_set.key(), r.key);
    EXPECT_EQ(by_file.key(), r.key);
    EXPECT_EQ(by_set.reason(), by_file.reason());
  }
  // an unknown key made by --set names it too
  const InputError e = error_of({"time.ende=2"});
  EXPECT_EQ(e.file(), "--set time.ende");
  EXPECT_EQ(e.key(), "time.ende");
  EXPECT_NE(e.reason().find("unknown key"), std::string::npos) << e.what();
  // errors elsewhere still name the file and its line
  const InputError f =
      error_of({"time.end=2e-3"}, with(kCase, "restitution: 1.0", "restitution: 2"));
  EXPECT_EQ(f.file(), "test.yaml");
  EXPECT_EQ(f.line(), 7);
}

TEST(Expand, PlainCaseIsAFixedPointAndParsesTheSame) {
  const std::string once = expand_case_text(kCase, "test.yaml", ".");
  EXPECT_EQ(once.find("scenario"), std::string::npos);
  EXPECT_EQ(expand_case_text(once, "test.yaml", "."), once);
  const Case a = load({});
  const Case b = load_case_text(once, "test.yaml", ".");
  EXPECT_EQ(a.model.dt, b.model.dt);
  EXPECT_EQ(a.model.gravity.z, b.model.gravity.z);
  EXPECT_EQ(a.model.pair(0, 0).f_adh, b.model.pair(0, 0).f_adh);
  EXPECT_EQ(a.state.particles.x[0].z, b.state.particles.x[0].z);
}

// Every one-case scenario type of the examples (hourglass, repose, min_bulk_density): its
// expansion is a plain case that expands to itself and loads to the same model and particles.
// (The multi-run direct shear expands to a stream of sub-cases: not checked here.)
TEST(Expand, EveryScenarioTypeExpandsToAFixedPoint) {
  const std::string src = SANDGLASS_SOURCE_DIR;
  for (const char* f :
       {"examples/hourglass-scenario/hourglass-scenario.yaml", "examples/repose/repose.yaml",
        "examples/min_bulk_density/min_bulk_density.yaml", "examples/study/hourglass.yaml"}) {
    const std::string path = src + "/" + f;
    const std::string once = expand_case_file(path);
    EXPECT_EQ(once.find("scenario:"), std::string::npos) << f;
    const std::string base = std::filesystem::path(path).parent_path().string();
    EXPECT_EQ(expand_case_text(once, path, base), once) << f;
    const Case a = load_case_file(path);
    const Case b = load_case_text(once, path, base);
    EXPECT_EQ(a.model.dt, b.model.dt) << f;
    EXPECT_EQ(a.model.walls.size(), b.model.walls.size()) << f;
    ASSERT_EQ(a.state.particles.size(), b.state.particles.size()) << f;
    for (size_t q = 0; q < a.state.particles.size(); ++q)
      ASSERT_EQ(a.state.particles.x[q].z, b.state.particles.x[q].z) << f << " particle " << q;
    EXPECT_EQ(a.phases.size(), b.phases.size()) << f;
    EXPECT_EQ(a.text, once) << f;  // the run keeps what expand prints
  }
}

TEST(Expand, OverridesRoundTrip) {
  std::vector<Override> o = {parse_override("interactions[0].adhesion.fraction=0.25"),
                             parse_override("gravity=[0, 0, -1.62]")};
  const std::string text = expand_case_text(kCase, "test.yaml", ".", o);
  // the expanded text runs the overridden case, and is what the run keeps for checkpoints
  const Case direct = load_case_text(kCase, "test.yaml", ".", o);
  EXPECT_EQ(direct.text, text);
  const Case again = load_case_text(text, "test.yaml", ".");
  EXPECT_EQ(again.model.pair(0, 0).f_adh, 0.25);
  EXPECT_EQ(again.model.gravity.z, -1.62);
  EXPECT_EQ(expand_case_text(text, "test.yaml", "."), text);
}

// The command line: --set on check and expand, expand on stdout, errors with exit code 2.
TEST(Overrides, FindPathReadsWithoutChangingTheTree) {
  const YAML::Node root =
      YAML::Load("interactions:\n  - {adhesion: {distance: 20 nm}}\nscenario: {g_level: 0.5}\n");
  EXPECT_EQ(find_path(root, "interactions[0].adhesion.distance").Scalar(), "20 nm");
  EXPECT_EQ(find_path(root, "scenario.g_level").Scalar(), "0.5");
  EXPECT_FALSE(find_path(root, "interactions[1].adhesion").IsDefined());  // out of range
  EXPECT_FALSE(find_path(root, "scenario.g_level.x").IsDefined());        // through a scalar
  EXPECT_FALSE(find_path(root, "time.end").IsDefined());                  // missing key
  EXPECT_FALSE(root["time"].IsDefined());                                 // nothing was inserted
  EXPECT_EQ(YAML::Dump(root),
            YAML::Dump(YAML::Load(
                "interactions:\n  - {adhesion: {distance: 20 nm}}\nscenario: {g_level: 0.5}\n")));
  EXPECT_THROW(find_path(root, "a..b"), InputError);
}

TEST(Overrides, CommandLine) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sg_overrides_cli_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "case.yaml";
  std::ofstream(file) << kCase;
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
  const std::string f = "\"" + file.string() + "\"";
  EXPECT_EQ(run("expand " + f + " --set \"gravity=[0, 0, -1.62]\" --set time.end=2e-3"), 0)
      << slurp("err.txt");
  EXPECT_EQ(slurp("out.txt"),
            expand_case_file(file.string(), {parse_override("gravity=[0, 0, -1.62]"),
                                             parse_override("time.end=2e-3")}));
  EXPECT_NE(slurp("out.txt").find("gravity: [0, 0, -1.62]"), std::string::npos) << slurp("out.txt");
  EXPECT_EQ(run("check --set time.end=2e-3 " + f), 0) << slurp("err.txt");
  EXPECT_EQ(run("check " + f + " --set interactions[0].restitution=1.5"), 2);
  EXPECT_EQ(slurp("err.txt"),
            "error: --set interactions[0].restitution: key 'interactions[0].restitution': must be "
            "in (0, 1]\n");
  EXPECT_EQ(run("run " + f + " --set time.end=abc --out \"" + (dir / "o").string() + "\""), 2);
  EXPECT_FALSE(fs::exists(dir / "o"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sg
