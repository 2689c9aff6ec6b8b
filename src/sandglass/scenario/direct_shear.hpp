#pragma once
// The direct shear scenario (`scenario: {type: direct_shear, ...}`, docs/scenarios.md): a split
// box, a packing prepared loose or dense, a servo lid holding the normal stress, the upper half
// driven along x at a constant speed; peak and residual strength per run and the Mohr-Coulomb
// line over the normal stresses.
//
// Steps (one room each): read_direct_shear (the scenario keys, file:line:key errors) ->
// preparation_case / shear_case (YAML -> YAML, plain cases) -> run_direct_shear (the sub-runs:
// one preparation per packing, one shear run per packing and normal stress, each in its own
// sub-directory) -> shear_analysis.hpp (outputs -> results, summary.json, shear.csv).
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/scenario/scenario.hpp"
#include "sandglass/scenario/shear_analysis.hpp"

namespace sg::scenario {

enum class Packing { loose, dense };
const char* packing_name(Packing p);

struct DirectShearSpec {
  std::string file;  // for messages
  std::vector<Packing> packings{Packing::dense};
  std::vector<double> normal_stresses{10e3};  // Pa
  double g_level = 1.0;                       // shear stage gravity, in G along -z
  double preparation_g_level = 1.0;           // deposition gravity, in G along -z
  int coarse_grain = 1;
  int64_t seed = 1;
  std::vector<double> diameters;  // before coarse graining (default: Table 1, inputs.hpp)
  std::vector<double> mass_fractions;
  double d_mean = 0.0;  // mass-weighted mean diameter x coarse_grain (m)
  // box (m); defaults scaled to d_mean
  double length = 0.0, width = 0.0, lower_depth = 0.0, height = 0.0, gap = 0.0;
  double packing_estimate = 0.6;  // sizes the amount of material from `height`
  // shearing
  double shear_speed = 0.0;         // m/s; default from `inertial_number`
  double inertial_number = 1e-3;    // target at the smallest normal stress
  double band_thickness = 0.0;      // m, for I (default 10 d_mean)
  double shear_displacement = 0.0;  // m (default 0.2 length)
  double settle_time = 0.0;         // s, deposition (default from the fall height)
  double consolidation_time = 0.0;  // s, lid loading before the shear (default 0.05 s)
  double lid_max_speed = 0.05;      // m/s
  double seating_stress = 0.0;      // Pa, the lid on the bed during the preparation
  int samples = 200;                // walls.csv records over the shear
  double residual_fraction = 0.25;  // residual: mean over this last part of the displacement
  double smoothing = 0.0;           // m, moving average for the peak (default 0.5 d_mean)
  std::string material, wall_material;
  bool user_gravity = false;  // the case's own `gravity` sets g_level (along -z)
};

// Reads and checks the `scenario` block of a case (its type is direct_shear) against the case's
// materials; every error names file, line and key (`scenario.normal_stress[1]`), or the --set
// that gave the value (rd carries the overrides' origins).
DirectShearSpec read_direct_shear(const caseio::Reader& rd, const YAML::Node& root);
DirectShearSpec read_direct_shear(const YAML::Node& root, const std::string& file);

// The plain case that deposits the packing (walls 0-3: lower box, upper box, lip, the lid that
// seats on the bed with seating_stress, starting at preparation_lid_z at preparation_lid_speed).
// The user's nodes are kept as they are (shared, not copied), so an error in one names its line.
YAML::Node preparation_case(const YAML::Node& root, const DirectShearSpec& s, Packing p);

double preparation_lid_z(const DirectShearSpec& s);
double preparation_lid_speed(const DirectShearSpec& s);

// The plain case of one shear run, started from the preparation's final state (walls 0-2 as in
// the preparation, wall 3 the servo lid, now at lid_z with the run's normal stress); dt is the
// preparation's step.
YAML::Node shear_case(const YAML::Node& root, const DirectShearSpec& s, double sigma, double lid_z,
                      double dt);

// The sub-runs: one preparation per packing (prep_PACKING/), one shear run per packing and
// normal stress (PACKING_SIGMAkPa/), in this order.
std::string preparation_dir_name(Packing p);
std::string shear_dir_name(Packing p, double sigma);

// The MultiRun functions of the scenario table (scenario.hpp): rd reads the user's file (with
// the --set origins), root is the tree after the overrides, base_dir the case file's folder.
//
// check: every scenario key, and every sub-case parses (errors in the user's own keys name the
// user's file line).
void check_direct_shear(const caseio::Reader& rd, const YAML::Node& root,
                        const std::string& base_dir);
// `sandglass expand`: the sub-cases as a YAML stream, one document per sub-run in run order, each
// after a comment naming the sub-run and its directory. A preparation document runs as it is (the
// same sub-run). A shear document is that run's case with the preparation's time step; its lid
// height (walls[3].point) is the nominal specimen height, and its particles (with their contact
// springs) are the preparation's final state, which the driver passes on and a plain case cannot
// name: run it through the scenario.
std::string expand_direct_shear(const caseio::Reader& rd, const YAML::Node& root,
                                const std::string& base_dir);
// output.directory relative to base_dir (default out)
std::string direct_shear_out_dir(const YAML::Node& root, const std::string& base_dir);
// Runs every sub-run into out_dir/<sub-run>/ and writes out_dir/summary.json (the combined
// results). Returns the combined status.
using DirectShearOutcome = MultiRunOutcome;
DirectShearOutcome run_direct_shear(const caseio::Reader& rd, const YAML::Node& root,
                                    const std::string& base_dir, const std::string& out_dir,
                                    const RunOptions& options);
// The same for a tree of file (tests): no overrides, base_dir the file's folder.
DirectShearOutcome run_direct_shear(const YAML::Node& root, const std::string& file,
                                    const std::string& out_dir, const RunOptions& options);

// The entry of the scenario table.
extern const MultiRun kDirectShearRuns;

// Reads a run's walls.csv into shear-box records (walls: 1 upper box, 3 lid).
std::vector<ShearBoxRecord> read_shear_box_walls(const std::string& walls_csv);

}  // namespace sg::scenario
