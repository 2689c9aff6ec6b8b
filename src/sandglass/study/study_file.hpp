#pragma once
// A study file (YAML): which scenario case to run, at which gravity levels, against which
// targets, and which parameters to calibrate. Format in docs/study.md. Every unknown key and every
// bad value throws InputError naming the file, line and key, like the case parser.
#include <yaml-cpp/yaml.h>

#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sandglass/core/error.hpp"

namespace sg::study {

// One `--set PATH=VALUE` override (VALUE is YAML text).
struct Override {
  std::string path, value;
};

struct TargetPoint {
  double g = 0.0, value = 0.0, uncertainty = 0.0;
};

struct CalibrationStage {
  std::string parameter = "interactions[0].adhesion.fraction";  // --set path
  double lo = 0.015, hi = 1.0;                                  // allowed range
  std::string match = "mass_flow_rate_g_per_s";                 // summary key to match
  double tolerance = 0.05;                                      // relative to the target
  int max_runs = 8;    // runs per level, replicates included
  int replicates = 2;  // seeds at an accepted value
  int max_seeds = 3;   // seeds at any one value
  bool log_space = true;
};

// One candidate adhesion law of `laws:` (study/laws.hpp): the adhesion block as run, with one
// free parameter (a key of the block) given on a grid of values.
struct LawDef {
  std::string name;
  std::string block = "interactions[0].adhesion";  // the --set path the block replaces
  std::string adhesion;                            // the block, as YAML flow text
  std::string parameter;                           // its free key
  std::vector<double> values;                      // the grid, ascending
  int seeds = 2;                                   // per value and level
};

// One static test of `static:`: another scenario case run with the case's own adhesion (Table 1)
// and with each fitted law at its fitted value, its summary key compared.
struct StaticTest {
  std::string name;
  std::string case_path;  // resolved against the study file's folder
  std::string key;        // the summary key (bulk_density_g_per_cm3, residual_friction_angle_deg)
  std::string block = "interactions[0].adhesion";  // the --set path a law's block replaces
  double reference = std::numeric_limits<double>::quiet_NaN();  // a published value, if any
};

struct StudyDef {
  std::string file;      // as given, for messages ("<built-in default study>" when none)
  std::string base_dir;  // folder that `case` is relative to
  std::string name = "Gravity dependency of adhesion (hourglass)";
  std::string case_path;  // scenario case file; empty: the built-in hourglass study case
  // the case's text as the study runs it (set by the command once the case is resolved): the
  // validation keeps the case's adhesion `distance` when it puts the fitted law in its place
  std::string case_text;
  std::vector<Override> set;
  std::vector<double> levels{0.063, 0.17, 0.38, 0.50, 0.75, 1.0};
  std::string level_key = "scenario.g_level";
  std::string seed_key = "scenario.seed";
  int seed = 1;
  int sweep_seeds = 1;
  // targets: the law v = alpha G^(beta + 0.5) (g/s), or measured points
  double alpha = 15.41, beta = 0.0836;
  std::vector<TargetPoint> rate_points;  // non-empty: used instead of the law
  std::vector<TargetPoint> aor_points;   // measured angles of repose (deg), for the figure
  double target_scale = 1.0;             // every target rate times this (reduced geometry)
  // targets.mode: absolute (the rates above) or ratio: the 1 G level keeps the case's own
  // parameter values and is the anchor; level G's target is the anchor's rate times the target's
  // ratio v(G) / v(1 G), so the unknown vessel size and the coarse grain's Beverloo bias cancel
  bool ratio_targets = false;
  std::string target_scale_reason;
  std::vector<CalibrationStage> stages{CalibrationStage{}};
  std::string rate_key = "mass_flow_rate_g_per_s";
  // a run is jammed (its own outcome: counted, never averaged; the calibration reads it as a
  // parameter past the root) when jam_key is below jam_below; an empty jam_key: no run is
  std::string jam_key = "discharged_fraction";
  double jam_below = 0.95;
  std::string aor_key = "angle_of_repose_deg";
  // the pair F refers to: F = f_adh G g0 min(m1, m2), the smallest bead at the simulated size
  double density = 3827.0;     // kg/m^3
  double diameter = 222.0e-6;  // smallest real bead (m); times the run's coarse_grain
  bool validation = true;
  bool centrifuge = true;
  double centrifuge_level = 0.38;
  double centrifuge_radius = 0.5;  // m
  std::string mode_key = "scenario.gravity_mode";
  std::string radius_key = "scenario.radius";
  std::vector<std::string> reductions;  // stated in the report
  // `laws:` candidate adhesion laws, each fitted to every level's target at once (laws.hpp)
  std::vector<LawDef> laws;
  // `static:` scenario cases each fitted law is run on, unchanged (laws.hpp)
  std::vector<StaticTest> statics;
  // `convergence: PATH`: the coarse-grain convergence study's numbers (scripts/convergence.py's
  // convergence.json), so that the report shows this study's k against the extrapolated k -> 1;
  // the built-in default study has the built-in copy. Empty text: no such section.
  std::string convergence_path;
  std::string convergence_text;
  // the line of each key given in the file that names the case or a --set path: "case",
  // "set.PATH", "level_key", "seed_key", "calibration[K].parameter", "centrifuge.mode_key",
  // "centrifuge.radius_key"; and "(top level)", where the file's mapping starts
  std::map<std::string, int> lines;

  // Target rate at level G (g/s), scaled; NaN when measured points do not cover G.
  double target_rate(double G) const;
  // The target's v(G) / v(1 G) (ratio targets); NaN when measured points do not cover G or 1 G.
  double target_ratio(double G) const;
  double target_rate_uncertainty(double G) const;
};

// A `--set` path: names, dots and list indices only (a.b[0].c).
bool valid_set_path(const std::string& p);
// A YAML value as the text of a --set (a scalar as written, a map or list in flow style).
std::string yaml_value_text(const YAML::Node& v);

StudyDef load_study_file(const std::string& path);
StudyDef load_study_text(const std::string& text, const std::string& name,
                         const std::string& base_dir);

// An engine's InputError about one of the study's overrides (its file is "--set PATH") restated
// at the study file's line of the key that gave PATH (`set:` entry, level_key, a calibration
// parameter, ...); any other error, or one about a key the file leaves at its default, unchanged.
InputError in_study_terms(const StudyDef& d, const InputError& e);
// The same for any study kind: named lists (study key, --set path) in the order a run applies
// them, lines the file line of each study key given.
InputError restate_override(const std::string& file, const std::map<std::string, int>& lines,
                            const std::vector<std::pair<std::string, std::string>>& named,
                            const InputError& e);

// The name the built-in default study is loaded under (its messages' file).
inline constexpr const char* kBuiltInStudyName = "<built-in default study>";
// The built-in default study (examples/study/study.yaml) and its case (examples/study/
// hourglass.yaml), compiled in.
const std::string& default_study_text();
const std::string& default_study_case_text();

}  // namespace sg::study
