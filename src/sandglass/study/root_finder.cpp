#include "sandglass/study/root_finder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sg::study {

const char* finder_status_name(FinderStatus s) {
  switch (s) {
    case FinderStatus::running:
      return "running";
    case FinderStatus::converged:
      return "converged";
    case FinderStatus::max_runs:
      return "max_runs";
    case FinderStatus::unreachable:
      return "unreachable";
    case FinderStatus::failed:
      return "failed";
  }
  return "?";
}

double FinderPoint::mean() const {
  double s = 0.0;
  for (double v : values) s += v;
  return values.empty() ? 0.0 : s / static_cast<double>(values.size());
}

double FinderPoint::sd() const {
  if (values.size() < 2) return 0.0;
  const double m = mean();
  double s = 0.0;
  for (double v : values) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(values.size() - 1));
}

RootFinder::RootFinder(const FinderConfig& config) : cfg_(config) {
  if (cfg_.log_space && !(cfg_.x_lo > 0.0)) cfg_.log_space = false;
  cfg_.replicates = std::max(1, cfg_.replicates);
  cfg_.max_seeds = std::max(cfg_.max_seeds, cfg_.replicates);
  pending_ = {{cfg_.x_lo, 0}, {cfg_.x_hi, 0}};
}

double RootFinder::u(double x) const {
  return cfg_.log_space ? std::log(x) : x;
}
double RootFinder::x_of(double v) const {
  return cfg_.log_space ? std::exp(v) : v;
}

int RootFinder::find(double x) const {
  for (size_t k = 0; k < points_.size(); ++k)
    if (points_[k].x == x) return static_cast<int>(k);
  return -1;
}

namespace {
// six significant digits: the value a run is given is the value the finder records
double round6(double v) {
  return std::stod(fmt::format("{:.6g}", v));
}
}  // namespace

double RootFinder::noise() const {
  double ss = 0.0;
  int dof = 0;
  for (const FinderPoint& p : points_) {
    if (p.values.size() < 2) continue;
    const double sd = p.sd();
    ss += sd * sd * static_cast<double>(p.values.size() - 1);
    dof += static_cast<int>(p.values.size()) - 1;
  }
  return dof > 0 ? std::sqrt(ss / dof) : 0.0;
}

std::vector<FinderRequest> RootFinder::requests() const {
  return done() ? std::vector<FinderRequest>{} : pending_;
}

void RootFinder::add(const FinderRequest& r, std::optional<double> value, const std::string& why) {
  auto it = std::find_if(pending_.begin(), pending_.end(),
                         [&](const FinderRequest& q) { return q.x == r.x && q.seed == r.seed; });
  if (it == pending_.end() || done()) return;
  pending_.erase(it);
  ++runs_;
  result_.runs = runs_;
  if (!value || !std::isfinite(*value)) {
    finish(FinderStatus::failed, r.x, -1,
           fmt::format("the run at {:.6g} (seed {}) failed: {}", r.x, r.seed,
                       why.empty() ? "no result" : why));
    return;
  }
  int k = find(r.x);
  if (k < 0) {
    points_.push_back({r.x, {}});
    k = static_cast<int>(points_.size()) - 1;
  }
  points_[k].values.push_back(*value);
  if (pending_.empty()) decide();
}

void RootFinder::add_jam(const FinderRequest& r) {
  auto it = std::find_if(pending_.begin(), pending_.end(),
                         [&](const FinderRequest& q) { return q.x == r.x && q.seed == r.seed; });
  if (it == pending_.end() || done()) return;
  pending_.erase(it);
  ++runs_;
  result_.runs = runs_;
  int k = find(r.x);
  if (k < 0) {
    points_.push_back({r.x, {}});
    k = static_cast<int>(points_.size()) - 1;
  }
  ++points_[k].jammed;
  if (pending_.empty()) decide();
}

double RootFinder::slope() const {
  if (a_ < 0 || b_ < 0 || points_[a_].jammed > 0 || points_[b_].jammed > 0) return 0.0;
  const double du = u(points_[b_].x) - u(points_[a_].x);
  return du != 0.0 ? (points_[b_].mean() - points_[a_].mean()) / du : 0.0;
}

void RootFinder::finish(FinderStatus s, double x, int at, const std::string& msg) {
  result_.status = s;
  result_.x = x;
  result_.message = msg;
  result_.runs = runs_;
  const double sigma = noise();
  if (at >= 0) {
    const FinderPoint& p = points_[at];
    result_.value = p.mean();
    const double sd = p.values.size() > 1 ? p.sd() : sigma;
    result_.value_sem = sd / std::sqrt(static_cast<double>(p.values.size()));
  } else {  // an interpolated root: no run at x
    result_.value = std::nan("");
    result_.value_sem = sigma;
  }
  double su = 0.0;  // uncertainty in the search coordinate
  // local slope: the bracket's secant; before a bracket (a match at an end of the range) the
  // secant from that end to the nearest other point seen
  double m = slope();
  if (m == 0.0 && at >= 0) {
    int near = -1;
    for (int k = 0; k < static_cast<int>(points_.size()); ++k)
      if (k != at && (near < 0 || std::fabs(u(points_[k].x) - u(points_[at].x)) <
                                      std::fabs(u(points_[near].x) - u(points_[at].x))))
        near = k;
    const double du = near >= 0 ? u(points_[near].x) - u(points_[at].x) : 0.0;
    if (du != 0.0) m = (points_[near].mean() - points_[at].mean()) / du;
  }
  // a match is any value within the tolerance: that band (as a uniform spread, tol / sqrt 3)
  // adds to the standard error of the matched mean
  const double band = s == FinderStatus::converged ? cfg_.tolerance / std::sqrt(3.0) : 0.0;
  if (m != 0.0) su = std::hypot(result_.value_sem, band) / std::fabs(m);
  if (s != FinderStatus::converged && a_ >= 0 && b_ >= 0)
    su = std::hypot(su, 0.5 * std::fabs(u(points_[a_].x) - u(points_[b_].x)));
  result_.x_unc = cfg_.log_space ? x * su : su;
}

void RootFinder::decide() {
  const double T = cfg_.target, tol = cfg_.tolerance;
  const double sigma = noise();
  auto y = [&](int k) {
    return points_[k].jammed > 0 ? -std::numeric_limits<double>::infinity()
                                 : points_[k].mean() - T;
  };
  auto nseeds = [&](int k) {
    return static_cast<int>(points_[k].values.size()) + points_[k].jammed;
  };
  auto mean_text = [&](int k) {
    return points_[k].jammed > 0 ? fmt::format("a jam ({} of {} seeds)", points_[k].jammed,
                                               nseeds(k))
                                 : fmt::format("{:.6g}", points_[k].mean());
  };
  auto replicate = [&](int k) { pending_.push_back({points_[k].x, nseeds(k)}); };
  const bool budget = runs_ < cfg_.max_runs;
  if (!bracketed_) {
    const int lo = find(cfg_.x_lo), hi = find(cfg_.x_hi);
    const int near = std::fabs(y(lo)) <= std::fabs(y(hi)) ? lo : hi;
    if (std::fabs(y(near)) <= tol) {
      if (nseeds(near) < cfg_.replicates && budget) return replicate(near);
      // how far the match extends into the range: one run at its middle (in u), so that a
      // result that hardly depends on the parameter there (a plateau) gets the uncertainty of
      // the plateau, not of the secant across the whole range
      if (probe_ < 0 && budget) {
        const double xm = round6(x_of(0.5 * (u(cfg_.x_lo) + u(cfg_.x_hi))));
        if (find(xm) < 0) {
          points_.push_back({xm, {}});
          probe_ = static_cast<int>(points_.size()) - 1;
          pending_.push_back({xm, 0});
          return;
        }
      }
      if (probe_ >= 0 && std::fabs(y(probe_)) <= tol) {
        finish(FinderStatus::converged, points_[near].x, near,
               fmt::format("the target is met at an end of the range and still at {:.6g}: the "
                           "result hardly depends on the parameter there",
                           points_[probe_].x));
        // the match spans at least [end, probe]: a uniform spread over it
        const double span = std::fabs(u(points_[probe_].x) - u(points_[near].x)) / std::sqrt(3.0);
        result_.x_unc = std::max(result_.x_unc, cfg_.log_space ? points_[near].x * span : span);
        return;
      }
      return finish(FinderStatus::converged, points_[near].x, near,
                    "the target is met at an end of the range");
    }
    if ((y(lo) > 0) == (y(hi) > 0)) {
      const double se = sigma / std::sqrt(static_cast<double>(nseeds(near)));
      if (std::fabs(y(near)) < tol + 2.0 * se + (sigma == 0.0 ? tol : 0.0) &&
          nseeds(near) < cfg_.max_seeds && budget)
        return replicate(near);
      return finish(FinderStatus::unreachable, points_[near].x,
                    points_[near].jammed > 0 ? -1 : near,
                    fmt::format("not reachable in the range [{:.6g}, {:.6g}]: the result goes "
                                "from {} to {} over the range, the target is {:.6g}",
                                cfg_.x_lo, cfg_.x_hi, mean_text(lo), mean_text(hi), T));
    }
    bracketed_ = true;
    a_ = y(lo) > 0 ? lo : hi;
    b_ = a_ == lo ? hi : lo;
    ya_ = y(a_);
    yb_ = y(b_);
  } else {
    const int at = last_proposed_;
    const double yc = y(at);
    const double se =
        (nseeds(at) > 1 ? points_[at].sd() : sigma) / std::sqrt(static_cast<double>(nseeds(at)));
    if (std::fabs(yc) <= tol) {
      if (nseeds(at) < cfg_.replicates && budget) return replicate(at);
      return finish(FinderStatus::converged, points_[at].x, at,
                    fmt::format("met within the tolerance ({} seeds)", nseeds(at)));
    }
    if (sigma > 0.0 && std::fabs(yc) < 2.0 * se && nseeds(at) < cfg_.max_seeds && budget)
      return replicate(at);
    if (yc > 0) {
      a_ = at;
      ya_ = yc;
      if (last_kept_ == -1) yb_ *= 0.5;
      last_kept_ = -1;
    } else {
      b_ = at;
      yb_ = yc;
      if (last_kept_ == +1) ya_ *= 0.5;
      last_kept_ = +1;
    }
  }
  // next point: false position between the (Illinois-scaled) ends
  const double ua = u(points_[a_].x), ub = u(points_[b_].x);
  auto root_of_bracket = [&] {
    const double fa = y(a_), fb = y(b_);
    // a jammed end: the root is somewhere in the bracket, its middle the best guess
    if (!std::isfinite(fb)) return x_of(0.5 * (ua + ub));
    return x_of(fa != fb ? ua - fa * (ub - ua) / (fb - fa) : 0.5 * (ua + ub));
  };
  if (sigma > 0.0 && std::fabs(y(a_) - y(b_)) < 2.0 * sigma)
    return finish(FinderStatus::converged, root_of_bracket(), -1,
                  "the bracket is narrower than the noise; interpolated root");
  if (runs_ >= cfg_.max_runs)
    return finish(FinderStatus::max_runs, root_of_bracket(), -1,
                  fmt::format("stopped after {} runs; interpolated root of the bracket", runs_));
  // false position, or the middle when an end jammed (its y has no magnitude)
  double uc = std::isfinite(yb_) && ya_ != yb_ ? ua - ya_ * (ub - ua) / (yb_ - ya_)
                                               : 0.5 * (ua + ub);
  const double lo = std::min(ua, ub), hi = std::max(ua, ub), w = hi - lo;
  if (!(uc > lo + 1e-3 * w && uc < hi - 1e-3 * w)) uc = 0.5 * (ua + ub);
  double xc = round6(x_of(uc));
  if (find(xc) >= 0) xc = round6(x_of(0.5 * (ua + ub)));
  points_.push_back({xc, {}});
  last_proposed_ = static_cast<int>(points_.size()) - 1;
  pending_.push_back({xc, 0});
}

}  // namespace sg::study
