#include "sandglass/study/laws.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sandglass/core/least_squares.hpp"

namespace sg::study {
namespace {

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {
  return fmt::format("{}", v);
}

bool is_one(double G) {
  return std::fabs(G - 1.0) <= 1e-9;
}

bool log_grid(const LawDef& law) {
  return std::all_of(law.values.begin(), law.values.end(), [](double v) { return v > 0.0; });
}

// The fit coordinate of a value: ln theta on a positive grid, theta otherwise.
double coord(const LawDef& law, double v) {
  return log_grid(law) ? std::log(v) : v;
}
double uncoord(const LawDef& law, double u) {
  return log_grid(law) ? std::exp(u) : u;
}

// Mean and standard error of the seeds that flowed at one level and value.
LawLevel level_stats(const StudyDef& d, double G, const RunResult* runs, int seeds) {
  LawLevel L;
  L.G = G;
  double sum = 0.0, sum2 = 0.0, aor = 0.0;
  int n_aor = 0;
  for (int s = 0; s < seeds; ++s) {
    const RunResult& r = runs[s];
    if (!r.ok()) {
      ++L.failed;
      continue;
    }
    const auto j = d.jam_key.empty() ? std::nullopt : r.get(d.jam_key);
    if (j && *j < d.jam_below) {
      ++L.jammed;
      continue;
    }
    const auto v = r.get(d.rate_key);
    if (!v || !std::isfinite(*v)) {
      ++L.failed;
      continue;
    }
    sum += *v;
    sum2 += *v * *v;
    ++L.n;
    if (const auto a = r.get(d.aor_key); a && std::isfinite(*a)) {
      aor += *a;
      ++n_aor;
    }
  }
  L.aor = n_aor > 0 ? aor / n_aor : nan();
  L.rate = L.n > 0 ? sum / L.n : nan();
  const double var = L.n > 1 ? std::max(0.0, (sum2 - sum * sum / L.n) / (L.n - 1)) : nan();
  L.rate_sd = L.n > 1 ? std::sqrt(var) : nan();
  L.rate_se = L.n > 1 ? std::sqrt(var / L.n) : nan();
  return L;
}

// The seeds' relative scatter at level k, pooled over the law's grid points that flowed there:
// cv^2 = sum (n - 1) (sd / mean)^2 / sum (n - 1); every point's rate_se becomes rate cv / sqrt(n).
// Two seeds alone give one degree of freedom, an error that can be near zero by chance (and a
// chi^2 that jumps from one grid point to the next); the pool gives one per point.
void pool_seed_scatter(LawFit& f, size_t k) {
  double num2 = 0.0;
  int dof = 0;
  for (const LawGridPoint& p : f.grid) {
    const LawLevel& L = p.levels[k];
    if (L.jammed > 0 || L.failed > 0 || L.n < 2 || !(L.rate > 0.0)) continue;
    num2 += (L.n - 1) * (L.rate_sd / L.rate) * (L.rate_sd / L.rate);
    dof += L.n - 1;
  }
  const double cv = dof > 0 ? std::sqrt(num2 / dof) : nan();
  f.seed_cv.push_back(cv);
  f.seed_cv_dof.push_back(dof);
  for (LawGridPoint& p : f.grid) {
    LawLevel& L = p.levels[k];
    if (dof > 0 && L.n > 0) L.rate_se = L.rate * cv / std::sqrt(static_cast<double>(L.n));
  }
}

// The matched quantity of every level at one grid point, its target and chi^2.
void score(const StudyDef& d, LawGridPoint& p) {
  const LawLevel* one = nullptr;
  for (const LawLevel& L : p.levels)
    if (is_one(L.G)) one = &L;
  p.chi2 = 0.0;
  for (LawLevel& L : p.levels) {
    if (L.jammed > 0 || L.failed > 0 || L.n == 0) {
      p.chi2 = kInf;
      if (p.why.empty())
        p.why = fmt::format("G = {}: {} of {} seeds {}", num(L.G), L.jammed + L.failed,
                            L.jammed + L.failed + L.n, L.jammed > 0 ? "jammed" : "failed");
    }
  }
  for (LawLevel& L : p.levels) {
    if (d.ratio_targets) {
      const bool ok1 = one && one->n > 0;
      L.q = ok1 ? L.rate / one->rate : nan();
      // the 1 G level's seed error enters every ratio (in quadrature; the correlation between
      // levels it makes is left out of chi^2)
      L.q_se = ok1 ? L.q * std::hypot(L.rate_se / L.rate, one->rate_se / one->rate) : nan();
      L.target = is_one(L.G) ? nan() : d.target_ratio(L.G);
    } else {
      L.q = L.rate;
      L.q_se = std::hypot(L.rate_se, d.target_rate_uncertainty(L.G));
      L.target = d.target_rate(L.G);
    }
    if (!std::isfinite(L.target) || !std::isfinite(p.chi2)) continue;
    if (!(std::isfinite(L.q_se) && L.q_se > 0.0)) {
      p.chi2 = kInf;
      if (p.why.empty())
        p.why = fmt::format("G = {}: no standard error (one seed at every value)", num(L.G));
      continue;
    }
    const double z = (L.q - L.target) / L.q_se;
    p.chi2 += z * z;
  }
  if (!one && d.ratio_targets && p.why.empty()) {
    p.chi2 = kInf;
    p.why = "ratio targets need the 1 G level";
  }
}

}  // namespace

std::string law_block_value(const LawDef& law, double value) {
  YAML::Node block = YAML::Load(law.adhesion);
  block[law.parameter] = fmt::format("{}", value);
  return yaml_value_text(block);
}

std::vector<RunRequest> law_requests(const StudyDef& d, const LawDef& law) {
  std::vector<RunRequest> out;
  for (double v : law.values)
    for (double G : d.levels)
      for (int s = 0; s < law.seeds; ++s) {
        std::vector<Override> sets{{d.level_key, num(G)},
                                   {d.seed_key, std::to_string(d.seed + s)},
                                   {law.block, law_block_value(law, v)}};
        out.push_back(
            {sets,
             fmt::format("law {} {}={} G={} seed {}", law.name, law.parameter, num(v), num(G), s),
             1.0 / std::sqrt(G)});
      }
  return out;
}

LawFit fit_law(const StudyDef& d, const LawDef& law, const std::vector<RunResult>& runs) {
  LawFit f;
  f.name = law.name;
  f.parameter = law.parameter;
  f.runs = static_cast<int>(runs.size());
  const int nl = static_cast<int>(d.levels.size());
  for (size_t j = 0; j < law.values.size(); ++j) {
    LawGridPoint p;
    p.value = law.values[j];
    for (int k = 0; k < nl; ++k)
      p.levels.push_back(level_stats(
          d, d.levels[k], &runs[(j * nl + k) * static_cast<size_t>(law.seeds)], law.seeds));
    f.grid.push_back(p);
  }
  for (size_t k = 0; k < static_cast<size_t>(nl); ++k) pool_seed_scatter(f, k);
  for (LawGridPoint& p : f.grid) score(d, p);
  int fitted = 0;
  for (double G : d.levels) fitted += d.ratio_targets && is_one(G) ? 0 : 1;
  f.dof = fitted - 1;
  // the grid's best point, and the run of candidates around it (no jam or failure between)
  int best = -1;
  for (size_t j = 0; j < f.grid.size(); ++j)
    if (std::isfinite(f.grid[j].chi2) && (best < 0 || f.grid[j].chi2 < f.grid[best].chi2))
      best = static_cast<int>(j);
  if (best < 0) {
    f.message = "no value without a jam or failure: " +
                (f.grid.empty() ? std::string("no values") : f.grid.front().why);
    f.chi2 = f.chi2_per_dof = f.aic = f.value = f.value_stderr = nan();
    return f;
  }
  f.ok = true;
  const int n = static_cast<int>(f.grid.size());
  int lo = best, hi = best;
  while (lo > 0 && std::isfinite(f.grid[lo - 1].chi2)) --lo;
  while (hi < n - 1 && std::isfinite(f.grid[hi + 1].chi2)) ++hi;
  std::vector<double> us;
  for (int j = lo; j <= hi; ++j) us.push_back(coord(law, f.grid[j].value));
  f.surface_points = hi - lo + 1;
  f.surface_degree = f.surface_points >= 4 ? 2 : f.surface_points >= 2 ? 1 : 0;
  // every level's rate as a polynomial in the coordinate through the run's points
  std::vector<PolyFit> rate(nl);
  int one = -1;
  double lack = 0.0;
  int lack_dof = 0;
  for (int k = 0; k < nl; ++k) {
    if (is_one(d.levels[k])) one = k;
    std::vector<double> y, w;
    for (int j = lo; j <= hi; ++j) {
      const LawLevel& L = f.grid[j].levels[k];
      y.push_back(L.rate);
      w.push_back(1.0 / (L.rate_se * L.rate_se));
    }
    rate[k] = fit_poly(us, y, w, f.surface_degree);
    lack += rate[k].chi2;
    lack_dof += static_cast<int>(us.size()) - f.surface_degree - 1;
  }
  f.surface_chi2_per_dof = lack_dof > 0 ? lack / lack_dof : nan();
  // the matched quantity of level k at coordinate u, its standard error and target
  const auto quantity = [&](int k, double u, double& q, double& se) {
    const double v = rate[k].at(u), sv = rate[k].se(u);
    if (d.ratio_targets) {
      const double v1 = one >= 0 ? rate[one].at(u) : nan(), s1 = one >= 0 ? rate[one].se(u) : nan();
      q = v / v1;
      se = std::fabs(q) * std::hypot(sv / v, s1 / v1);
    } else {
      q = v;
      se = std::hypot(sv, d.target_rate_uncertainty(d.levels[k]));
    }
  };
  const auto chi2_at = [&](double u) {
    double c = 0.0;
    for (int k = 0; k < nl; ++k) {
      const double t = f.grid[best].levels[k].target;
      if (!std::isfinite(t)) continue;
      double q = 0.0, se = 0.0;
      quantity(k, u, q, se);
      const double z = (q - t) / se;
      c += z * z;
    }
    return std::isfinite(c) ? c : kInf;
  };
  double u = coord(law, f.grid[best].value);
  f.chi2 = f.grid[best].chi2;
  f.value_stderr = nan();
  bool at_run_end = true;
  if (f.surface_degree > 0) {
    // the minimum of chi^2(u) over the run's span: a scan, then a parabola through the best three
    const double ua = us.front(), ub = us.back();
    constexpr int kSteps = 800;
    const double h = (ub - ua) / kSteps;
    int im = 0;
    double cm = kInf;
    for (int i = 0; i <= kSteps; ++i)
      if (const double c = chi2_at(ua + i * h); c < cm) {
        cm = c;
        im = i;
      }
    u = ua + im * h;
    at_run_end = im == 0 || im == kSteps;
    if (!at_run_end) {
      const double c0 = chi2_at(u - h), c2 = chi2_at(u + h);
      const double den = c0 - 2.0 * cm + c2;
      if (den > 0.0) u -= 0.5 * h * (c2 - c0) / den;
    }
    f.chi2 = chi2_at(u);
    if (!at_run_end) {
      // where chi^2 rises by 1 on each side (bisection after the scan brackets it)
      const double target = f.chi2 + 1.0;
      const auto crossing = [&](double from, double to) {
        const double step = (to - from) / kSteps;
        double a = from;
        for (int i = 1; i <= kSteps; ++i) {
          const double x = from + i * step;
          if (chi2_at(x) >= target) {
            double b = x;
            for (int it = 0; it < 60; ++it) {
              const double m = 0.5 * (a + b);
              (chi2_at(m) >= target ? b : a) = m;
            }
            return std::fabs(0.5 * (a + b) - from);
          }
          a = x;
        }
        return nan();
      };
      const double dl = crossing(u, ua), dr = crossing(u, ub);
      const double su = std::isfinite(dl) && std::isfinite(dr) ? 0.5 * (dl + dr)
                        : std::isfinite(dl)                    ? dl
                                                               : dr;
      if (std::isfinite(su)) f.value_stderr = log_grid(law) ? uncoord(law, u) * su : su;
    }
  }
  if (at_run_end) {
    const bool at_lo = f.surface_degree == 0 || u <= us.front();
    const int end = at_lo ? lo : hi;
    f.at_edge = end == 0 || end == n - 1;
    f.message = f.at_edge ? "the smallest chi^2 is at the end of the values: widen them"
                          : "the smallest chi^2 is at the last value before a jam or failure: no "
                            "standard error";
  } else if (!std::isfinite(f.value_stderr)) {
    f.message = "chi^2 does not rise by 1 within the values: no standard error";
  }
  f.value = f.surface_degree > 0 ? uncoord(law, u) : f.grid[best].value;
  f.chi2_per_dof = f.dof > 0 ? f.chi2 / f.dof : nan();
  f.aic = f.chi2 + 2.0;
  // the angle of repose at the fitted value: linear in the coordinate between grid neighbours
  int a0 = lo, a1 = lo;
  for (int j = lo; j < hi; ++j)
    if (u >= us[j - lo] && u <= us[j + 1 - lo]) {
      a0 = j;
      a1 = j + 1;
      break;
    }
  if (f.surface_degree > 0 && u >= us.back()) a0 = a1 = hi;
  const double w = a0 == a1 ? 0.0 : (u - us[a0 - lo]) / (us[a1 - lo] - us[a0 - lo]);
  for (int k = 0; k < nl; ++k) {
    const LawLevel& A = f.grid[a0].levels[k];
    const LawLevel& B = f.grid[a1].levels[k];
    f.aor_G.push_back(A.G);
    f.aor.push_back(A.aor + w * (B.aor - A.aor));
    const double t = f.grid[best].levels[k].target;
    if (!std::isfinite(t)) continue;
    double q = f.grid[best].levels[k].q, se = f.grid[best].levels[k].q_se;
    if (f.surface_degree > 0) quantity(k, u, q, se);
    f.G.push_back(A.G);
    f.q.push_back(q);
    f.q_se.push_back(se);
    f.target.push_back(t);
    const double dev = std::fabs(q / t - 1.0);
    if (dev >= f.worst_level_deviation) {
      f.worst_level_deviation = dev;
      f.worst_level_G = A.G;
    }
  }
  return f;
}

void rank_laws(std::vector<LawFit>& laws) {
  std::vector<size_t> order;
  for (size_t i = 0; i < laws.size(); ++i) order.push_back(i);
  const auto key = [&](size_t i) { return laws[i].ok ? laws[i].aic : kInf; };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key(a) < key(b); });
  const double best = order.empty() ? nan() : key(order.front());
  for (size_t r = 0; r < order.size(); ++r) {
    LawFit& f = laws[order[r]];
    f.rank = f.ok ? static_cast<int>(r) + 1 : 0;
    f.delta_aic = f.ok ? f.aic - best : nan();
  }
}

}  // namespace sg::study
