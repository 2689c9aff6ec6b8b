#pragma once
// Case files (YAML, SI units or "VALUE UNIT" strings) -> Model + initial State + output settings.
// The format is documented in docs/case-format.md. Every unknown key and every bad value throws
// InputError naming the file, line, key and reason.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sandglass/insert/insert.hpp"
#include "sandglass/io/overrides.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/phase/phase.hpp"
#include "sandglass/probe/probe.hpp"
#include "sandglass/state/state.hpp"

namespace sg {

struct OutputDef {
  std::string directory = "out";  // relative to the case file's folder
  double interval = 0.0;          // s between records; 0 = t_end / 100
  bool particles_csv = true;
  bool contacts_csv = true;
  bool vtk = true;
  bool walls_csv = true;
  bool energy_csv = true;  // energy.csv: the energy balance (Model::track_energy follows it)
  bool probes_csv = false;           // true when the case has probes
  double checkpoint_interval = 0.0;  // s of simulated time between checkpoints; 0 = t_end / 10
  bool checkpoint = true;
};

// Lines (1-based, 0 = absent) of the case file's sections, for checks made after reading.
struct CaseLines {
  int particles = 0, fill = 0, walls = 0, insert = 0;
};

struct Case {
  Model model;
  State state;
  OutputDef output;
  // phases (phase/phase.hpp); empty: one stretch to time.end. With phases, model.t_end is the
  // optional cap (infinite when time.end is not given)
  std::vector<phase::PhaseDef> phases;
  std::vector<probe::ProbeDef> probes;  // -> probes.csv, every probe's interval
  // the YAML text, kept for checkpoints: the plain case as run (after --set overrides and
  // scenario expansion; the file's own text if none)
  std::string text;
  std::string file;                     // as given, for messages
  std::string base_dir;                 // folder that relative paths start from
  CaseLines lines;
  insert::Pours pours;                   // insert blocks placed during the run
  std::vector<insert::Placed> inserted;  // insert blocks placed at t = 0
  YAML::Node analysis;  // the `analysis:` block (checked), a null node if none; run after the run
};

// Load a case from a file, with `--set PATH=VALUE` overrides applied before a `scenario:` block
// is expanded (scenario/) and the case is parsed.
Case load_case_file(const std::string& path, const std::vector<Override>& overrides = {});

// Largest number of particles a case may create (fill blocks are refused beyond it).
inline constexpr int64_t kMaxParticles = 50'000'000;

// Load a case from YAML text; `name` is used in messages, `base_dir` for relative paths.
Case load_case_text(const std::string& text, const std::string& name, const std::string& base_dir,
                    int64_t max_particles = kMaxParticles);
Case load_case_text(const std::string& text, const std::string& name, const std::string& base_dir,
                    const std::vector<Override>& overrides, int64_t max_particles = kMaxParticles);

// A plain case from a tree that a multi-run scenario built from the user's nodes (the nodes it
// kept are the user's own, so rd, the reader of the user's file with its --set origins, names
// their file line or --set). `name` is the case's name in run messages (its sub-directory's
// case.yaml); text is the emitted tree. No scenario expansion: root must be plain.
Case load_case_tree(const caseio::Reader& rd, const YAML::Node& root, const std::string& name,
                    const std::string& base_dir);

// The complete plain case (YAML text) that the case runs: overrides applied, scenario expanded,
// every key checked as load_case_* does (without the start-overlap check of the run). A case
// without scenario and overrides comes back normalised (same keys and values, comments dropped).
std::string expand_case_text(const std::string& text, const std::string& name,
                             const std::string& base_dir,
                             const std::vector<Override>& overrides = {});
std::string expand_case_file(const std::string& path, const std::vector<Override>& overrides = {});

// The YAML text of a case tree (block style, flow style kept where the tree has it).
std::string emit_case_yaml(const YAML::Node& root);

// The built-in default case (examples/pour/pour.yaml, compiled in).
const std::string& default_case_text();

}  // namespace sg
