#include "sandglass/study/study.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "sandglass/contact/impact.hpp"
#include "sandglass/core/error.hpp"
#include "sandglass/core/sphere.hpp"
#include "sandglass/io/overrides.hpp"
#include "sandglass/io/units.hpp"
#include "sandglass/version.hpp"

namespace sg::study {
namespace {

std::string num(double v) {
  return fmt::format("{:.6g}", v);
}

double nan() {
  return std::nan("");
}

struct Stats {
  double mean = nan(), sd = 0.0;
  int n = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  std::vector<double> ok;
  for (double x : v)
    if (std::isfinite(x)) ok.push_back(x);
  s.n = static_cast<int>(ok.size());
  if (ok.empty()) return s;
  double sum = 0.0;
  for (double x : ok) sum += x;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double ss = 0.0;
    for (double x : ok) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
  }
  return s;
}

class Study {
 public:
  // a completed run whose jam key is below the bound: the flow stopped short
  bool jammed(const RunResult& r) const {
    if (d_.jam_key.empty() || !r.ok()) return false;
    const auto v = r.get(d_.jam_key);
    return v && *v < d_.jam_below;
  }

  Study(const StudyDef& d, Executor& e) : d_(d), ex_(e) {
    r_.def = d;
    for (double G : d.levels) {
      LevelResult L;
      L.G = G;
      L.target = d.target_rate(G);
      L.target_unc = d.target_rate_uncertainty(G);
      L.stages.resize(d.stages.size());
      r_.levels.push_back(L);
    }
    for (size_t s = 0; s < d.stages.size(); ++s)
      if (r_.force_stage < 0 && !adhesion_block_of(d.stages[s].parameter).empty())
        r_.force_stage = static_cast<int>(s);
  }

  StudyResults run() {
    const auto t0 = std::chrono::steady_clock::now();
    ex_.set_expected_total(expected_runs(d_));
    sweep();
    if (d_.ratio_targets) ratio_targets();
    for (size_t s = 0; s < d_.stages.size(); ++s) calibrate(static_cast<int>(s));
    forces();
    // the confirmations, the validation and the centrifuge pair need nothing of each other (the
    // fit uses the calibrated values, not the confirmed rates): one batch, so that no worker
    // waits at a barrier between them
    std::vector<RunRequest> reqs;
    std::vector<RunRecord> recs;
    add_confirmations(reqs, recs);
    const size_t n_confirm = reqs.size();
    add_validation(reqs, recs);
    const size_t n_validation = reqs.size() - n_confirm;
    add_centrifuge(reqs, recs);
    const size_t n_before_laws = reqs.size();
    add_laws(reqs, recs);
    const std::vector<RunResult> res =
        reqs.empty() ? std::vector<RunResult>{} : run_batch(recs, reqs);
    take_confirmations(res, 0);
    take_validation(res, n_confirm, n_validation);
    take_centrifuge(res, n_confirm + n_validation);
    take_laws(res, n_before_laws);
    boundaries();
    statics();
    eq5();
    r_.sweep_law = law([](const LevelResult& L) { return L.sweep_rate; });
    r_.cal_law = law([&](const LevelResult& L) {
      return r_.force_stage >= 0 && L.calibrated ? L.stages[r_.force_stage].rate : nan();
    });
    r_.val_law = law([](const LevelResult& L) { return L.val_rate; });
    r_.version = software_version();
    r_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r_.runs_made = ex_.runs_made();
    r_.runs_reused = ex_.runs_reused();
    r_.runs_reanalysed = ex_.runs_reanalysed();
    r_.runs_stale = ex_.runs_stale();
    for (const RunRecord& rr : r_.runs)
      if (!rr.result.ok()) ++r_.runs_failed;
    return r_;
  }

 private:
  std::vector<Override> level_sets(double G, int seed) const {
    return {{d_.level_key, num(G)}, {d_.seed_key, std::to_string(d_.seed + seed)}};
  }

  // the calibrated values of the stages before `stage` at level k
  std::vector<Override> previous(size_t k, int stage) const {
    std::vector<Override> o;
    for (int s = 0; s < stage; ++s) {
      const FinderResult& f = r_.levels[k].stages[s].finder;
      if (f.status == FinderStatus::converged || f.status == FinderStatus::max_runs)
        o.push_back({d_.stages[s].parameter, num(f.x)});
    }
    return o;
  }

  std::vector<RunResult> run_batch(std::vector<RunRecord>& recs,
                                   const std::vector<RunRequest>& reqs) {
    std::vector<RunResult> res = ex_.execute(reqs);
    for (size_t i = 0; i < res.size(); ++i) {
      recs[i].result = res[i];
      r_.runs.push_back(recs[i]);
    }
    return res;
  }

  void sweep() {
    std::vector<RunRequest> reqs;
    std::vector<RunRecord> recs;
    for (const LevelResult& L : r_.levels)
      for (int s = 0; s < d_.sweep_seeds; ++s) {
        reqs.push_back({level_sets(L.G, s), fmt::format("sweep G={} seed {}", num(L.G), s)});
        recs.push_back({"sweep", L.G, s, -1, nan(), {}});
      }
    const auto res = run_batch(recs, reqs);
    size_t i = 0;
    for (LevelResult& L : r_.levels) {
      std::vector<double> rate, aor;
      for (int s = 0; s < d_.sweep_seeds; ++s, ++i) {
        if (auto cg = res[i].get("coarse_grain")) L.coarse_grain = *cg;
        if (auto af = res[i].get("adhesion_coarse_grain_factor")) L.adhesion_factor = *af;
        if (jammed(res[i])) {  // counted, never averaged as a slow run
          ++L.sweep_jammed;
          continue;
        }
        rate.push_back(res[i].get(d_.rate_key).value_or(nan()));
        aor.push_back(res[i].get(d_.aor_key).value_or(nan()));
      }
      const Stats a = stats(rate), b = stats(aor);
      L.sweep_rate = a.mean;
      L.sweep_rate_sd = a.sd;
      L.sweep_n = a.n;
      L.sweep_aor = b.mean;
      L.sweep_aor_sd = b.sd;
    }
  }

  bool is_anchor(const LevelResult& L) const {
    return d_.ratio_targets && std::fabs(L.G - 1.0) <= 1e-9;
  }

  // Ratio targets: the 1 G level, with the case's own values, is the anchor; level G's target is
  // its sweep rate times the target's v(G) / v(1 G), the anchor's standard error carried along.
  void ratio_targets() {
    double v1 = nan(), se1 = 0.0;
    for (const LevelResult& L : r_.levels)
      if (is_anchor(L)) {
        v1 = L.sweep_rate;
        se1 = L.sweep_n > 1 ? L.sweep_rate_sd / std::sqrt(static_cast<double>(L.sweep_n)) : 0.0;
      }
    for (LevelResult& L : r_.levels) {
      const double q = d_.target_ratio(L.G);
      L.target = v1 * q;
      L.target_unc = se1 * q;
    }
  }

  // The anchor of ratio targets is not calibrated: the case's own value of the parameter, the
  // sweep's rate and its standard error.
  void anchor_stage(LevelResult& L, int s) {
    StageLevel& SL = L.stages[s];
    const std::string v = case_value(d_.stages[s].parameter);
    double x = nan();
    try {
      x = v.empty() ? nan() : std::stod(v);
    } catch (const std::exception&) {
    }
    if (!std::isfinite(x)) {
      SL.finder.status = FinderStatus::failed;
      SL.finder.message = "ratio targets: the anchor (1 G) keeps the case's own value of " +
                          d_.stages[s].parameter + ", and the case has none";
      return;
    }
    SL.finder.status = FinderStatus::converged;
    SL.finder.x = x;
    SL.finder.x_unc = 0.0;
    SL.finder.value = L.sweep_rate;
    SL.finder.value_sem =
        L.sweep_n > 1 ? L.sweep_rate_sd / std::sqrt(static_cast<double>(L.sweep_n)) : 0.0;
    SL.finder.message = "the anchor of the ratio targets: the case's own value, not calibrated";
    SL.rate = SL.finder.value;
    SL.rate_sem = SL.finder.value_sem;
    L.cal_aor = L.sweep_aor;
  }

  double stage_target(const CalibrationStage& st, const LevelResult& L) const {
    if (st.match == d_.rate_key) return L.target;
    for (const TargetPoint& p : d_.aor_points)
      if (st.match == d_.aor_key && std::fabs(p.g - L.G) <= 1e-9) return p.value;
    return nan();
  }

  void calibrate(int s) {
    const CalibrationStage& st = d_.stages[s];
    std::vector<RootFinder> finders;
    std::vector<bool> active;
    for (LevelResult& L : r_.levels) {
      FinderConfig c;
      c.target = stage_target(st, L);
      if (is_anchor(L) && st.match == d_.rate_key) {
        finders.emplace_back(c);
        active.push_back(false);
        anchor_stage(L, s);
        continue;
      }
      c.tolerance = st.tolerance * std::fabs(c.target);
      c.x_lo = st.lo;
      c.x_hi = st.hi;
      c.log_space = st.log_space;
      c.max_runs = st.max_runs;
      c.replicates = st.replicates;
      c.max_seeds = st.max_seeds;
      finders.emplace_back(c);
      active.push_back(std::isfinite(c.target));
      if (!active.back()) {
        L.stages[s].finder.status = FinderStatus::failed;
        L.stages[s].finder.message = "no target at this level";
      }
    }
    for (;;) {
      std::vector<RunRequest> reqs;
      std::vector<RunRecord> recs;
      std::vector<std::pair<size_t, FinderRequest>> who;
      for (size_t k = 0; k < finders.size(); ++k) {
        if (!active[k]) continue;
        for (const FinderRequest& q : finders[k].requests()) {
          std::vector<Override> sets = level_sets(r_.levels[k].G, q.seed);
          const auto prev = previous(k, s);
          sets.insert(sets.end(), prev.begin(), prev.end());
          sets.push_back({st.parameter, num(q.x)});
          reqs.push_back({sets,
                          fmt::format("cal G={} {}={} seed {}", num(r_.levels[k].G),
                                      short_name(st.parameter), num(q.x), q.seed),
                          level_cost(k)});
          recs.push_back({"calibration", r_.levels[k].G, q.seed, s, q.x, {}});
          who.emplace_back(k, q);
        }
      }
      if (reqs.empty()) break;
      const auto res = run_batch(recs, reqs);
      for (size_t i = 0; i < res.size(); ++i) {
        if (jammed(res[i])) {
          finders[who[i].first].add_jam(who[i].second);
          continue;
        }
        const auto v = res[i].ok() ? res[i].get(st.match) : std::nullopt;
        finders[who[i].first].add(who[i].second, v,
                                  res[i].ok() ? "no " + st.match + " in its summary"
                                              : res[i].message + " (run " + res[i].key + ")");
      }
    }
    for (size_t k = 0; k < finders.size(); ++k) {
      if (!active[k]) continue;  // no target, or the anchor of ratio targets
      StageLevel& SL = r_.levels[k].stages[s];
      SL.finder = finders[k].result();
      SL.points = finders[k].points();
      SL.rate = SL.finder.value;
      SL.rate_sem = SL.finder.value_sem;
    }
  }

  // Interpolated roots have no run at x: one run (seed 0) each confirms the rate there.
  void add_confirmations(std::vector<RunRequest>& reqs, std::vector<RunRecord>& recs) {
    confirm_of_.clear();
    for (size_t s = 0; s < d_.stages.size(); ++s)
      for (size_t k = 0; k < r_.levels.size(); ++k) {
        const StageLevel& SL = r_.levels[k].stages[s];
        const bool found = SL.finder.status == FinderStatus::converged ||
                           SL.finder.status == FinderStatus::max_runs;
        if (!found || std::isfinite(SL.finder.value)) continue;
        std::vector<Override> sets = level_sets(r_.levels[k].G, 0);
        const auto prev = previous(k, static_cast<int>(s));
        sets.insert(sets.end(), prev.begin(), prev.end());
        sets.push_back({d_.stages[s].parameter, num(SL.finder.x)});
        reqs.push_back({sets,
                        fmt::format("confirm G={} {}={}", num(r_.levels[k].G),
                                    short_name(d_.stages[s].parameter), num(SL.finder.x)),
                        level_cost(k)});
        recs.push_back({"confirm", r_.levels[k].G, 0, static_cast<int>(s), SL.finder.x, {}});
        confirm_of_.emplace_back(k, s);
      }
  }

  void take_confirmations(const std::vector<RunResult>& res, size_t at) {
    for (size_t i = 0; i < confirm_of_.size(); ++i) {
      const auto [k, s] = confirm_of_[i];
      r_.levels[k].stages[s].rate = res[at + i].get(d_.stages[s].match).value_or(nan());
    }
    // the AoR at the calibrated value: from the run(s) at x
    if (r_.force_stage < 0) return;
    const int s = r_.force_stage;
    for (size_t k = 0; k < r_.levels.size(); ++k) {
      std::vector<double> aor;
      for (const RunRecord& rr : r_.runs)
        if ((rr.phase == "calibration" || rr.phase == "confirm") && rr.stage == s &&
            rr.G == r_.levels[k].G && rr.param == r_.levels[k].stages[s].finder.x)
          aor.push_back(rr.result.get(d_.aor_key).value_or(nan()));
      if (!is_anchor(r_.levels[k])) r_.levels[k].cal_aor = stats(aor).mean;
    }
  }

  // Relative cost of a run at level k for the executor's longest-first order: the wall time of
  // the level's first sweep run (0: unknown).
  double level_cost(size_t k) const {
    for (const RunRecord& rr : r_.runs)
      if (rr.phase == "sweep" && rr.G == r_.levels[k].G) return rr.result.wall_seconds;
    return 0.0;
  }

  static std::string short_name(const std::string& path) {
    const size_t dot = path.rfind('.');
    return dot == std::string::npos ? path : path.substr(dot + 1);
  }

  void forces() {
    if (r_.force_stage < 0) return;
    std::vector<double> G, F, W;
    for (LevelResult& L : r_.levels) {
      const FinderResult& f = L.stages[r_.force_stage].finder;
      L.m_min = sg::sphere_mass(d_.density, 0.5 * d_.diameter * L.coarse_grain);
      L.calibrated = f.status == FinderStatus::converged || f.status == FinderStatus::max_runs;
      if (!L.calibrated) {
        L.f_adh = L.f_unc = L.F = L.F_unc = L.F_real = nan();
        continue;
      }
      L.f_adh = f.x;
      L.f_unc = f.x_unc;
      L.F = f.x * L.adhesion_factor * L.G * kG0 * L.m_min;
      L.F_unc = f.x_unc * L.adhesion_factor * L.G * kG0 * L.m_min;
      L.F_real = f.x * L.G * kG0 * sg::sphere_mass(d_.density, 0.5 * d_.diameter);
      G.push_back(L.G);
      F.push_back(L.F);
      W.push_back(std::isfinite(L.F_unc) && L.F_unc > 0.0 ? 1.0 / (L.F_unc * L.F_unc) : 0.0);
    }
    // weighted by 1 / sigma_F^2 when every level has an uncertainty: a level whose rate barely
    // depends on f_adh (a large uncertainty) counts little; else ordinary least squares
    r_.force_fit_weighted =
        !W.empty() && std::all_of(W.begin(), W.end(), [](double w) { return w > 0.0; });
    r_.force_fit = fit_line(G, F, r_.force_fit_weighted ? W : std::vector<double>{});
  }

  void eq5() {
    if (r_.force_stage < 0) return;
    // Eq. 5 with the fitted a, the target law's alpha (scaled) and beta and the calibrated rate:
    // equals a G where the calibrated rate meets the law exactly
    for (LevelResult& L : r_.levels) {
      const double v = L.stages[r_.force_stage].rate;
      L.eq5_F = L.calibrated && r_.force_fit.ok && std::isfinite(v)
                    ? eq5_force(r_.force_fit.slope, d_.alpha * d_.target_scale, d_.beta, v, L.G)
                    : nan();
    }
  }

  template <class Get>
  PowerFit law(Get get) const {
    std::vector<double> G, v;
    for (const LevelResult& L : r_.levels) {
      const double x = get(L);
      if (std::isfinite(x) && x > 0.0) {
        G.push_back(L.G);
        v.push_back(x);
      }
    }
    return fit_power_law(G, v);
  }

  // the sets that put the fitted law into a run
  std::vector<Override> law_sets() const {
    const std::string block = adhesion_block_of(d_.stages[r_.force_stage].parameter);
    // reference mass: the pair F refers to, so the constant model's f G g0 min(m1, m2) and the
    // law give the same force for every pair (the law scales with min(m1, m2) / m_ref)
    const double m_ref = r_.levels.empty() ? 0.0 : r_.levels.front().m_min;
    std::vector<Override> sets{
        {block, linear_gravity_value(r_.force_fit.slope, r_.force_fit.intercept, m_ref)}};
    // the mapping replaces the whole block: keep the case's adhesion range
    if (const std::string dist = case_value(block + ".distance"); !dist.empty())
      sets.push_back({block + ".distance", dist});
    return sets;
  }

  // The scalar at a --set path of the case as run (the study's `set:` applied), or "".
  std::string case_value(const std::string& path) const {
    if (d_.case_text.empty()) return "";
    try {
      YAML::Node node = YAML::Load(d_.case_text);
      std::vector<sg::Override> list;
      for (const Override& o : d_.set) list.push_back({o.path, o.value});
      sg::apply_overrides(node, list);
      const YAML::Node at = sg::find_path(node, path);
      return at.IsDefined() && at.IsScalar() ? at.Scalar() : "";
    } catch (const std::exception&) {
      return "";  // the case is checked by the runs themselves
    }
  }

  void add_validation(std::vector<RunRequest>& reqs, std::vector<RunRecord>& recs) {
    for (LevelResult& L : r_.levels) L.val_rate = L.val_aor = nan();
    if (!d_.validation || r_.force_stage < 0 || !r_.force_fit.ok) return;
    for (size_t k = 0; k < r_.levels.size(); ++k) {
      std::vector<Override> sets = level_sets(r_.levels[k].G, 0);
      const auto law = law_sets();
      sets.insert(sets.end(), law.begin(), law.end());
      reqs.push_back({sets, fmt::format("validation G={}", num(r_.levels[k].G)), level_cost(k)});
      recs.push_back({"validation", r_.levels[k].G, 0, -1, nan(), {}});
    }
  }

  void take_validation(const std::vector<RunResult>& res, size_t at, size_t n) {
    for (size_t k = 0; k < n; ++k) {
      LevelResult& L = r_.levels[k];
      L.val_jammed = jammed(res[at + k]);
      L.val_rate = res[at + k].get(d_.rate_key).value_or(nan());
      L.val_aor = res[at + k].get(d_.aor_key).value_or(nan());
      const double tol = r_.force_stage >= 0 ? d_.stages[r_.force_stage].tolerance : 0.05;
      double se = r_.force_stage >= 0 ? L.stages[r_.force_stage].rate_sem : nan();
      if (!(std::isfinite(se) && se > 0.0))
        se = L.sweep_n > 1 ? L.sweep_rate_sd / std::sqrt(static_cast<double>(L.sweep_n)) : 0.0;
      L.val_within = !L.val_jammed && std::isfinite(L.val_rate) && std::isfinite(L.target) &&
                     std::fabs(L.val_rate - L.target) <= tol * std::fabs(L.target) + 2.0 * se;
    }
  }

  // One level in uniform gravity and in the centrifuge frame (the uniform run is the
  // validation run when that one has the same case: the executor runs it once).
  void add_centrifuge(std::vector<RunRequest>& reqs, std::vector<RunRecord>& recs) {
    if (!d_.centrifuge) return;
    r_.has_centrifuge = true;
    r_.cf_level = d_.centrifuge_level;
    r_.cf_radius = d_.centrifuge_radius;
    std::vector<Override> base = level_sets(d_.centrifuge_level, 0);
    cf_what_ = "the case's own adhesion";
    if (d_.validation && r_.force_stage >= 0 && r_.force_fit.ok) {
      const auto law = law_sets();
      base.insert(base.end(), law.begin(), law.end());
      cf_what_ = "the fitted linear_gravity law";
    }
    std::vector<Override> cf = base;
    cf.push_back({d_.mode_key, "centrifuge"});
    cf.push_back({d_.radius_key, num(d_.centrifuge_radius)});
    double cost = 0.0;
    for (size_t k = 0; k < r_.levels.size(); ++k)
      if (std::fabs(r_.levels[k].G - d_.centrifuge_level) <= 1e-9) cost = level_cost(k);
    recs.push_back({"uniform", d_.centrifuge_level, 0, -1, nan(), {}});
    recs.push_back({"centrifuge", d_.centrifuge_level, 0, -1, nan(), {}});
    reqs.push_back({base, fmt::format("uniform G={}", num(d_.centrifuge_level)), cost});
    reqs.push_back(
        {cf,
         fmt::format("centrifuge G={} r={}", num(d_.centrifuge_level), num(d_.centrifuge_radius)),
         cost});
  }

  // every law's grid at every level (laws.hpp), after the rest of the last batch
  void add_laws(std::vector<RunRequest>& reqs, std::vector<RunRecord>& recs) {
    for (const LawDef& law : d_.laws) {
      const std::vector<RunRequest> q = law_requests(d_, law);
      for (size_t i = 0; i < q.size(); ++i) {
        // (value j, level k, seed s at (j * levels + k) * seeds + s)
        const size_t s = i % law.seeds, k = (i / law.seeds) % d_.levels.size();
        const size_t j = i / (law.seeds * d_.levels.size());
        reqs.push_back(q[i]);
        recs.push_back({"law", d_.levels[k], static_cast<int>(s), -1, law.values[j], {}});
      }
    }
  }

  void take_laws(const std::vector<RunResult>& res, size_t at) {
    for (const LawDef& law : d_.laws) {
      const size_t n = law.values.size() * d_.levels.size() * static_cast<size_t>(law.seeds);
      const std::vector<RunResult> mine(res.begin() + static_cast<std::ptrdiff_t>(at),
                                        res.begin() + static_cast<std::ptrdiff_t>(at + n));
      r_.laws.push_back(fit_law(d_, law, mine));
      at += n;
    }
    rank_laws(r_.laws);
  }

  // A scalar of the case as run, read as a quantity of dimension dim (NaN where absent or bad).
  double case_quantity(const std::string& path, Dim dim) const {
    std::string why;
    const auto q = parse_quantity(case_value(path), dim, why);
    return q ? *q : nan();
  }

  // Each fitted overlap_history law's boundary speeds (LawFit::boundary_*): two of the smallest
  // real beads of the case's first interaction's material, head-on (contact/impact.hpp).
  void boundaries() {
    const std::string mat = case_value("interactions[0].materials[0]");
    const double E = case_quantity("materials." + mat + ".youngs_modulus", Dim::pressure);
    const double nu = case_quantity("materials." + mat + ".poisson_ratio", Dim::none);
    const double f_own = case_quantity("interactions[0].adhesion.fraction", Dim::none);
    const double m = sg::sphere_mass(d_.density, 0.5 * d_.diameter);
    for (size_t i = 0; i < d_.laws.size(); ++i) {
      LawFit& f = r_.laws[i];
      const YAML::Node b = YAML::Load(law_block_value(d_.laws[i], f.value));
      if (!f.ok || !b["model"] || b["model"].Scalar() != "overlap_history") continue;
      std::string why;
      const auto number = [&](const char* key, Dim dim, double fallback) {
        if (!b[key]) return fallback;
        const auto q = parse_quantity(b[key].Scalar(), dim, why);
        return q ? *q : nan();
      };
      contact::ImpactPair q;
      q.E_star = E / (2.0 * (1.0 - nu * nu));
      q.R_star = 0.25 * d_.diameter;
      q.m_star = 0.5 * m;
      q.kappa = number("coefficient", Dim::none, 0.0);
      q.p = number("exponent", Dim::none, 1.0);
      q.delta_adh = number("distance", Dim::length, 1e-8);
      const double f_law = number("fraction", Dim::none, 0.0);
      const bool earth = b["gravity"] && b["gravity"].Scalar() == "earth";
      for (double G : d_.levels) {
        q.F0 = f_law * (earth ? 1.0 : G) * kG0 * m;
        const double own = f_own * G * kG0 * m;  // the case's own constant adhesion
        const auto speed = [&](double F) {
          return F <= q.F0 ? 0.0 : contact::memory_boundary_speed(q, F - q.F0);
        };
        f.boundary_G.push_back(G);
        f.boundary_x10.push_back(std::isfinite(own) && own > 0.0 ? speed(10.0 * own) : nan());
        f.boundary_eq4.push_back(speed(7.31e-6 * G + 0.09e-6));
      }
    }
  }

  // The static tests with the case's own adhesion and with every fitted law at its value, in
  // one batch after the laws' fit.
  void statics() {
    if (d_.statics.empty()) return;
    std::vector<RunRequest> reqs;
    std::vector<RunRecord> recs;
    for (const StaticTest& t : d_.statics) {
      reqs.push_back(
          {{}, fmt::format("static {} (the case's own adhesion)", t.name), 0.0, t.case_path});
      recs.push_back({"static", nan(), 0, -1, nan(), {}});
      for (size_t i = 0; i < d_.laws.size(); ++i) {
        const LawFit& f = r_.laws[i];
        if (!f.ok) continue;
        reqs.push_back(
            {{{t.block, law_block_value(d_.laws[i], f.value)}},
             fmt::format("static {} ({} {}={})", t.name, f.name, f.parameter, num(f.value)),
             0.0,
             t.case_path});
        recs.push_back({"static", nan(), 0, -1, f.value, {}});
      }
    }
    const std::vector<RunResult> res = run_batch(recs, reqs);
    size_t at = 0;
    // a failed run's value is NaN; a completed run without the key is a wrong key (or a scenario
    // that did not run whole): an error, never a quiet blank in the table
    const auto value = [&](size_t t) {
      const RunResult& x = res[at++];
      if (!x.ok()) return nan();
      if (const auto v = x.get(d_.statics[t].key)) return *v;
      std::string keys;
      for (const auto& [k, v] : x.values) keys += (keys.empty() ? "" : ", ") + k;
      const std::string p = fmt::format("static[{}].key", t);
      const auto line = d_.lines.find(p);
      throw InputError(d_.file, line == d_.lines.end() ? 0 : line->second, p,
                       fmt::format("the run {} completed without '{}' in its summary.json; its "
                                   "numbers are: {}",
                                   x.dir, d_.statics[t].key, keys));
    };
    for (LawFit& f : r_.laws) f.statics.assign(d_.statics.size(), nan());
    for (size_t t = 0; t < d_.statics.size(); ++t) {
      r_.statics_own.push_back(value(t));
      for (LawFit& f : r_.laws)
        if (f.ok) f.statics[t] = value(t);
    }
  }

  // res[at], res[at + 1]: the uniform and the centrifuge run
  void take_centrifuge(const std::vector<RunResult>& res, size_t at) {
    if (!d_.centrifuge) return;
    r_.cf_uniform_rate = res[at].get(d_.rate_key).value_or(nan());
    r_.cf_centrifuge_rate = res[at + 1].get(d_.rate_key).value_or(nan());
    r_.cf_uniform_aor = res[at].get(d_.aor_key).value_or(nan());
    r_.cf_centrifuge_aor = res[at + 1].get(d_.aor_key).value_or(nan());
    r_.cf_message = fmt::format("both with {}, seed {}", cf_what_, d_.seed);
    if (!res[at].ok()) r_.cf_message += "; uniform run failed: " + res[at].message;
    if (!res[at + 1].ok()) r_.cf_message += "; centrifuge run failed: " + res[at + 1].message;
  }

  const StudyDef& d_;
  Executor& ex_;
  StudyResults r_;
  std::vector<std::pair<size_t, size_t>> confirm_of_;  // (level, stage) of each confirmation
  std::string cf_what_;
};

}  // namespace

std::string software_version() {
  return kVersion;
}

std::string adhesion_block_of(const std::string& parameter) {
  const std::string tail = ".adhesion.fraction";
  if (parameter.size() > tail.size() &&
      parameter.compare(parameter.size() - tail.size(), tail.size(), tail) == 0)
    return parameter.substr(0, parameter.size() - std::string(".fraction").size());
  return "";
}

std::string linear_gravity_value(double a, double b, double reference_mass) {
  std::string v = fmt::format("{{model: linear_gravity, a: {:.9g}, b: {:.9g}", a, b);
  if (reference_mass > 0.0) v += fmt::format(", reference_mass: {:.9g}", reference_mass);
  return v + "}";
}

int expected_runs(const StudyDef& d) {
  const int L = static_cast<int>(d.levels.size());
  int n = L * d.sweep_seeds;
  for (const CalibrationStage& s : d.stages) n += L * std::min(s.max_runs, 6);
  if (d.validation) n += L;
  if (d.centrifuge) n += 1;
  for (const LawDef& law : d.laws) n += static_cast<int>(law.values.size()) * L * law.seeds;
  return n;
}

StudyResults run_study(const StudyDef& def, Executor& exec) {
  return Study(def, exec).run();
}

}  // namespace sg::study
