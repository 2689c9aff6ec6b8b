#pragma once
// The gravity-dependency study of the reference paper (Section 4), automated:
//   1. sweep: the scenario at every level with the case's own parameters (Table 1): AoR and
//      mass flow rate against G (the paper's Figs. 5 and 6);
//   2. calibration: per level and stage, a root finder (root_finder.hpp) on the stage's
//      parameter until the matched summary key hits the target (Eq. 3 or measured points);
//   3. F(G) = f_adh G g0 min(m1, m2) for the stated pair, the fit F = a G + b with R^2 (Eq. 4,
//      Fig. 7), alpha and beta of Eq. 3 fitted to the simulated rates, Eq. 5 evaluated;
//   4. validation: every level again with adhesion {model: linear_gravity, a, b} (no per-level
//      tuning), and one level in uniform gravity and in the centrifuge frame;
//   5. `laws:` candidate adhesion laws, each run on a grid of its free parameter at every level
//      and fitted to all levels' targets at once, ranked by AIC (laws.hpp).
// Runs go through an Executor (executor.hpp); the study itself is deterministic given results.
#include <string>
#include <vector>

#include "sandglass/core/constants.hpp"
#include "sandglass/study/executor.hpp"
#include "sandglass/study/fit.hpp"
#include "sandglass/study/laws.hpp"
#include "sandglass/study/root_finder.hpp"
#include "sandglass/study/study_file.hpp"

namespace sg::study {

using sg::kG0;  // m/s^2 (core/constants.hpp)

struct RunRecord {    // one run as the study used it
  std::string phase;  // sweep | calibration | confirm | validation | centrifuge
  double G = 0.0;
  int seed = 0;
  int stage = -1;
  double param = 0.0;  // the calibrated parameter's value (NaN when the case's own)
  RunResult result;
};

struct StageLevel {
  FinderResult finder;
  std::vector<FinderPoint> points;
  double rate = 0.0, rate_sem = 0.0;  // matched value at the calibrated x (confirmed)
};

struct LevelResult {
  double G = 0.0;
  double target = 0.0, target_unc = 0.0;         // target rate (g/s), scaled
  double sweep_rate = 0.0, sweep_rate_sd = 0.0;  // mean over seeds (NaN if failed)
  int sweep_n = 0;                               // seeds with a rate
  int sweep_jammed = 0;                          // seeds whose run jammed (not in the mean)
  double sweep_aor = 0.0, sweep_aor_sd = 0.0;
  double coarse_grain = 1.0;
  // the factor the case's coarse-graining rule puts on the stated (real-bead) fraction of a
  // constant adhesion law (adhesion_coarse_grain_factor of the summary): 1 bond, 1 / k stress
  double adhesion_factor = 1.0;
  std::vector<StageLevel> stages;
  bool calibrated = false;  // the force stage found a value (converged or max_runs)
  double f_adh = 0.0, f_unc = 0.0;
  double m_min = 0.0;           // kg, smallest bead at the simulated size
  double F = 0.0, F_unc = 0.0;  // N, at the simulated size: f_adh x adhesion_factor G g0 m_min
  double F_real = 0.0;          // N, for the real bead: f_adh G g0 m(diameter), the stated f
  double eq5_F = 0.0;           // N
  double val_rate = 0.0, val_aor = 0.0;  // fitted-law validation (NaN if not run/failed)
  // the validation within the force stage's tolerance of the target plus two standard errors
  // of the level's rate (the calibrated point's, else the sweep's); false when not run
  bool val_within = false;
  bool val_jammed = false;  // the validation run jammed
  double cal_aor = 0.0;
};

struct StudyResults {
  StudyDef def;
  std::vector<LevelResult> levels;
  std::vector<RunRecord> runs;
  int force_stage = -1;
  LineFit force_fit;                // F = a G + b (N), simulated pair
  bool force_fit_weighted = false;  // by 1 / sigma_F^2 (every level had an uncertainty)
  PowerFit sweep_law, cal_law, val_law;
  bool has_centrifuge = false;
  double cf_level = 0.0, cf_radius = 0.0;
  double cf_uniform_rate = 0.0, cf_centrifuge_rate = 0.0;
  double cf_uniform_aor = 0.0, cf_centrifuge_aor = 0.0;
  std::string cf_message;
  std::vector<LawFit> laws;  // `laws:`, fitted across the levels and ranked (laws.hpp)
  // `static:` each test's value with the case's own adhesion (NaN: failed); the laws' in LawFit
  std::vector<double> statics_own;
  double wall_seconds = 0.0;
  int runs_made = 0, runs_reused = 0, runs_failed = 0;
  int runs_reanalysed = 0, runs_stale = 0;  // Executor::runs_reanalysed, runs_stale
  std::string version;
  int workers = 1, ranks = 1;
};

// The --set path of the adhesion block that holds a stage's parameter
// ("interactions[0].adhesion.fraction" -> "interactions[0].adhesion"), or "" if none.
std::string adhesion_block_of(const std::string& parameter);

// The value text of a --set for a linear_gravity adhesion law.
std::string linear_gravity_value(double a, double b, double reference_mass);

// Rough number of runs for the progress ETA.
int expected_runs(const StudyDef& d);

// "0.1.0 (git describe)", baked in at build time.
std::string software_version();

StudyResults run_study(const StudyDef& def, Executor& exec);

}  // namespace sg::study
