#pragma once
// Bracketing root finder for one calibration stage at one gravity level: find the parameter x in
// [x_lo, x_hi] at which a DEM result v(x) (e.g. the mass flow rate against the adhesion fraction)
// hits a target, with v monotone in x but scattered by the DEM's sensitivity to initial
// conditions. Illinois (modified regula falsi) on y = v - target, in ln x when log_space, with
// replicate seeds where a sign or a convergence test is within the noise:
//   1. evaluate both ends; if y has the same sign at both (beyond the tolerance) the target is
//      not reachable in the range and the finder says so, with the values it saw; if an end
//      meets the target, one run at the range's middle says whether the match extends there (a
//      plateau: the uncertainty then spans it);
//   2. false position between the bracket ends (Illinois: the end kept twice in a row has its y
//      halved, which keeps convergence superlinear where plain regula falsi stalls);
//   3. a point with |mean y| <= tolerance is replicated up to `replicates` seeds and accepted if
//      the mean stays within the tolerance; a point whose |y| is below two standard errors of
//      the noise (pooled standard deviation of every replicated point) is replicated before its
//      sign moves the bracket;
//   4. at max_runs the finder stops with the interpolated root of the bracket, flagged;
//   5. a run that jams (add_jam) is an outcome of its own: its point is below the target by an
//      unknown amount, never averaged; a bracket end there is halved towards, not interpolated.
// The reported uncertainty of x is the standard error of the matched mean divided by the local
// slope |dy/dx| (secant of the bracket), and includes half the bracket when not converged.
// Pure logic, no runs: the study feeds it results; tests feed it synthetic noisy functions.
#include <optional>
#include <string>
#include <vector>

namespace sg::study {

struct FinderConfig {
  double target = 0.0;
  double tolerance = 0.0;  // absolute, in units of the matched value
  double x_lo = 0.0, x_hi = 1.0;
  bool log_space = true;  // bisect in ln x (x_lo > 0 required)
  int max_runs = 8;       // evaluations in all, replicates included
  int replicates = 2;     // seeds at an accepted point
  int max_seeds = 3;      // seeds at any one point
};

struct FinderRequest {
  double x = 0.0;
  int seed = 0;  // replicate index 0, 1, ...
};

enum class FinderStatus { running, converged, max_runs, unreachable, failed };
const char* finder_status_name(FinderStatus s);

struct FinderPoint {
  double x = 0.0;
  std::vector<double> values;  // one per flowing seed (in order)
  // seeds whose run jammed (the result stopped short: a clogged hourglass). A point with a jam
  // is below any target whatever its other seeds gave: never averaged, its y is -infinity
  int jammed = 0;
  double mean() const;
  double sd() const;  // sample standard deviation (0 with one value)
};

struct FinderResult {
  FinderStatus status = FinderStatus::running;
  double x = 0.0, x_unc = 0.0;  // calibrated parameter and its standard uncertainty
  // matched result at x (mean over seeds) and its s.e.; NaN for an interpolated root (no run at x)
  double value = 0.0, value_sem = 0.0;
  int runs = 0;
  std::string message;
};

class RootFinder {
 public:
  explicit RootFinder(const FinderConfig& config);

  // Runs wanted now (empty once done()). Every one must be answered with add() before the next
  // call to requests().
  std::vector<FinderRequest> requests() const;
  // The result of a requested run; nullopt for a run that failed (why says why).
  void add(const FinderRequest& r, std::optional<double> value, const std::string& why = "");
  // A requested run that jammed: the parameter is past the root (the matched result is below the
  // target there, by an unknown amount); the bracket is then halved, not interpolated.
  void add_jam(const FinderRequest& r);
  bool done() const { return result_.status != FinderStatus::running; }
  const FinderResult& result() const { return result_; }
  const std::vector<FinderPoint>& points() const { return points_; }
  const FinderConfig& config() const { return cfg_; }
  // Pooled standard deviation of the replicated points (0 until a point has two seeds).
  double noise() const;

 private:
  double u(double x) const;     // x -> search coordinate
  double x_of(double u) const;  // search coordinate -> x
  int find(double x) const;     // index of the point at x, or -1
  void decide();                // after every answered batch
  void finish(FinderStatus s, double x, int at, const std::string& msg);
  double slope() const;  // secant dy/du of the bracket (means)

  FinderConfig cfg_;
  std::vector<FinderPoint> points_;
  std::vector<FinderRequest> pending_;
  int runs_ = 0;
  bool bracketed_ = false;
  int a_ = -1, b_ = -1;         // bracket ends: y(a) > 0 > y(b) (points_ indices)
  double ya_ = 0.0, yb_ = 0.0;  // Illinois-scaled ends
  int last_kept_ = 0;           // +1: a kept last time, -1: b kept, 0: none
  int last_proposed_ = -1;      // the interior point being evaluated
  int probe_ = -1;              // after a match at an end: the run at the range's middle
  FinderResult result_;
};

}  // namespace sg::study
