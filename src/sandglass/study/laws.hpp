#pragma once
// Candidate adhesion laws fitted across all gravity levels at once (the gravity study's `laws:`,
// docs/study.md). A law is an adhesion block with one free parameter given on a grid of values;
// at each value the scenario runs at every level with `law_seeds` seeds, and the law's
// prediction of the matched quantity (the rate ratio v(G) / v(1 G) with ratio targets, the rate
// itself with absolute ones) is compared with the target at every fitted level:
//   chi^2(theta) = sum over levels of ((q(G; theta) - q_target(G)) / se_q(G))^2,
// se_q from the seeds (and, for a ratio, the 1 G level's, in quadrature), their relative scatter
// pooled per level over the law's grid (two seeds alone give one degree of freedom, an error near
// zero by chance). q(G; theta) between the grid's values is a response surface: at every level
// the rate is fitted by weighted least squares as a polynomial in the coordinate u (ln theta when
// every value is > 0, theta otherwise) through the run of grid values around the smallest grid
// chi^2 that flowed at every level (a line through 2 or 3 values, a parabola through 4 or more),
// so that every seed at every value informs the fit, not the best three's chi^2 alone. The fitted
// theta minimises chi^2(u) over that run, its standard error where chi^2 rises by 1; the laws are
// ranked by AIC = chi^2 + 2 k (k = 1 free parameter each). A value at which any level jams is no candidate
// (its chi^2 is infinite): a jam is its own outcome, never a slow rate.
#include <string>
#include <vector>

#include "sandglass/study/executor.hpp"
#include "sandglass/study/study_file.hpp"

namespace sg::study {

// One level at one value of the law's parameter.
struct LawLevel {
  double G = 0.0;
  // mean over the seeds that flowed, their standard deviation, and the mean's standard error
  // from the law's pooled scatter at this level (LawFit::seed_cv)
  double rate = 0.0, rate_sd = 0.0, rate_se = 0.0;
  int n = 0, jammed = 0, failed = 0;
  double q = 0.0, q_se = 0.0;  // the matched quantity and its standard error
  double target = 0.0;         // its target (NaN: the level is not fitted, the 1 G anchor)
  double aor = 0.0;            // mean angle of repose of the seeds that flowed (deg)
};

struct LawGridPoint {
  double value = 0.0;
  std::vector<LawLevel> levels;
  double chi2 = 0.0;  // +inf where a level jammed or failed
  std::string why;    // why it is no candidate, when not
};

struct LawFit {
  std::string name, parameter;
  std::vector<LawGridPoint> grid;
  // per level (StudyDef::levels' order): the seeds' relative scatter sd / mean, pooled over the
  // grid points that flowed there, and its degrees of freedom (sum of n - 1)
  std::vector<double> seed_cv;
  std::vector<int> seed_cv_dof;
  bool ok = false;            // a finite chi^2 at some value
  bool at_edge = false;       // the smallest chi^2 is at the grid's end: no standard error
  double value = 0.0;         // fitted parameter
  double value_stderr = 0.0;  // NaN at the edge
  double chi2 = 0.0, chi2_per_dof = 0.0, aic = 0.0, delta_aic = 0.0;
  // the response surface: the grid values it runs through, its degree (0: one value alone, no
  // surface), and the rates' scatter about it per degree of freedom (about 1 when the polynomial
  // and the pooled errors hold; NaN without degrees of freedom)
  int surface_points = 0, surface_degree = 0;
  double surface_chi2_per_dof = 0.0;
  int dof = 0, rank = 0, runs = 0;
  // at the fitted value (from the response surface): per fitted level
  std::vector<double> G, q, q_se, target;
  double worst_level_deviation = 0.0;  // max |q / target - 1|
  double worst_level_G = 0.0;
  // every level's angle of repose at the fitted value (deg; interpolated as q)
  std::vector<double> aor_G, aor;
  // the static tests (StudyDef::statics) run with the law at its fitted value: their key's
  // value, NaN where the run failed or was not made (the law did not fit)
  std::vector<double> statics;
  // an overlap_history law (contact/impact.hpp), per level, for two of the smallest real beads
  // head-on: the closing speed (m/s) above which its adhesion after the impact is 10 times the
  // case's own (Table 1's) at that level, and the one above which it reaches the reference's
  // Eq. 4 force 7.31 uN G + 0.09 uN; 0 where the adhesion's own pull-in already gives it
  std::vector<double> boundary_G, boundary_x10, boundary_eq4;
  std::string message;
};

// The runs of one law: value j, level k, seed s at index (j * levels + k) * seeds + s.
std::vector<RunRequest> law_requests(const StudyDef& d, const LawDef& law);

// The fit of one law from its runs, in law_requests' order.
LawFit fit_law(const StudyDef& d, const LawDef& law, const std::vector<RunResult>& runs);

// Ranks the laws by AIC (1 the best) and sets each one's delta_aic to the best.
void rank_laws(std::vector<LawFit>& laws);

// The adhesion block of a law at one value of its parameter, as the text of a --set.
std::string law_block_value(const LawDef& law, double value);

// The laws for study.json (`"static_tests": [...], "laws": [...],` with trailing commas and
// newline; statics_own: each static test with the case's own adhesion), for laws.csv (one row
// per law, value and level: the figure's data) and the report's section (empty when the study
// has no laws; own_aor: every level's angle of repose with the case's own adhesion).
std::string laws_json(const std::vector<LawFit>& laws, const StudyDef& d,
                      const std::vector<double>& statics_own);
std::string laws_csv(const std::vector<LawFit>& laws);
std::string laws_html(const std::vector<LawFit>& laws, const StudyDef& d,
                      const std::vector<double>& statics_own, const std::vector<double>& own_aor,
                      const std::string& figure);

}  // namespace sg::study
