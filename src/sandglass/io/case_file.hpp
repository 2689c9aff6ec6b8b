#pragma once
// Case files (YAML, SI units or "VALUE UNIT" strings) -> Model + initial State + output settings.
// The format is documented in docs/case-format.md. Every unknown key and every bad value throws
// InputError naming the file, line, key and reason. io/ only reads: loading a case (overrides,
// scenario expansion, the placement of its packings) is run/load_case.hpp.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sandglass/insert/insert.hpp"
#include "sandglass/insert/lattice.hpp"
#include "sandglass/io/overrides.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/insert/lattice.hpp"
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

// Largest number of particles a case may create (fill blocks are refused beyond it).
inline constexpr int64_t kMaxParticles = 50'000'000;

// Reading a case is io's part of loading one (run/load_case.hpp: --set overrides, scenario
// expansion, reading, placement, the analysis check). A syntax error throws InputError.
YAML::Node load_yaml(const std::string& text, const std::string& name);
// The text of a case file (InputError when it cannot be opened) and the folder it lies in.
std::string read_case_text(const std::string& path);
std::string case_folder(const std::string& path);
// Where a case's results go: output.directory (default "out", OutputDef) taken relative to the
// case file's folder unless absolute. The one rule for plain cases and multi-run scenarios.
std::string results_directory(const std::string& directory, const std::string& base_dir);

// A case's tree with the `--set PATH=VALUE` overrides applied, and the reader that names their
// origins (a `scenario:` block is left as it is).
struct CaseTree {
  YAML::Node root;
  caseio::Reader rd;
};
CaseTree read_case_tree(const std::string& text, const std::string& name,
                        const std::vector<Override>& overrides);

namespace caseio {
// The case's sections, read in two parts around the placement of the insert blocks that start at
// t = 0 (insert::place_start_blocks), which the caller does in between: the first part reads
// what the placement needs (materials, interactions, particles, insert specs, time, phases,
// walls); the second reads probes and settings and checks the particles as placed (pairs that
// can touch have an interaction, the skin, the speed guard and the domain count the placed
// particles). root must be a plain case (no `scenario:` block).
struct CaseReading {
  Case c;
  std::vector<insert::LatticeFill> fills;  // the fill blocks, placed before the inserts
  std::vector<insert::InsertSpec> inserts;
  std::vector<YAML::Node> insert_nodes, wall_nodes;  // where each block and wall was read
  Particles sizes;  // every size and material the run will hold (fills' and inserts', unplaced)
};
CaseReading read_case_model(const Reader& rd, const YAML::Node& root, const std::string& file,
                            const std::string& base_dir, int64_t max_particles);
Case read_case_settings(const Reader& rd, const YAML::Node& root, CaseReading&& reading);
}  // namespace caseio

// The YAML text of a case tree (block style, flow style kept where the tree has it).
std::string emit_case_yaml(const YAML::Node& root);

// The built-in default case (examples/pour/pour.yaml, compiled in).
const std::string& default_case_text();

}  // namespace sg
