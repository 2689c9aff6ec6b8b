#include "sandglass/study/report.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sandglass/core/error.hpp"
#include "sandglass/core/sphere.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/study/report_kit.hpp"

namespace fs = std::filesystem;

namespace sg::study {
namespace {

// paper values (the reference's Eq. 3 and Eq. 4)
constexpr double kPaperAlpha = 15.41, kPaperBeta = 0.0836;
constexpr double kPaperA = 7.31e-6, kPaperB = 0.09e-6, kPaperR2 = 0.980;

std::string n(double v, int digits = 6) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.{}g}", v, digits);
}

std::string j(double v) {  // JSON number or null
  return json_number(v);
}
std::string q(const std::string& s) {  // JSON string
  return json_string(s);
}
std::string csvq(const std::string& s) {
  return csv_quote(s);
}
std::string h(const std::string& s) {  // HTML escape
  return html_escape(s);
}
void write(const std::string& path, const std::string& text) {
  write_file_atomic(path, text);
}
std::string img(const std::string& out, const char* file, const char* alt) {
  return figure_html(out, file, alt);
}

std::string pair_text(const StudyResults& r) {
  const double cg = r.levels.empty() ? 1.0 : r.levels.front().coarse_grain;
  return fmt::format(
      "two of the smallest beads at the simulated size, d = {:.4g} um ({:.4g} um x "
      "coarse grain {:.3g}), m_min = {:.4g} kg, density {:.5g} kg/m^3",
      r.def.diameter * cg * 1e6, r.def.diameter * 1e6, cg,
      sg::sphere_mass(r.def.density, 0.5 * r.def.diameter * cg), r.def.density);
}

double cg_of(const StudyResults& r) {
  return r.levels.empty() ? 1.0 : r.levels.front().coarse_grain;
}

std::string status_of(const LevelResult& L, int stage) {
  if (stage < 0 || stage >= static_cast<int>(L.stages.size())) return "";
  return finder_status_name(L.stages[stage].finder.status);
}

std::string results_csv(const StudyResults& r) {
  std::string o =
      "phase,G,seed,stage,parameter_value,key,status,reused,mass_flow_rate_g_per_s,"
      "angle_of_repose_deg,t0_s,te_s,discharged_fraction,steady_r2,n_particles,wall_seconds,"
      "message\n";
  for (const RunRecord& rr : r.runs) {
    const RunResult& x = rr.result;
    auto v = [&](const char* k) { return n(x.get(k).value_or(std::nan("")), 8); };
    o += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", rr.phase, n(rr.G),
                     rr.seed, rr.stage, n(rr.param, 8), x.key, x.status, x.reused ? 1 : 0,
                     n(x.get(r.def.rate_key).value_or(std::nan("")), 8),
                     n(x.get(r.def.aor_key).value_or(std::nan("")), 8), v("t0_s"), v("te_s"),
                     v("discharged_fraction"), v("steady_r2"), v("n_particles"),
                     n(x.wall_seconds, 5), csvq(x.message));
  }
  return o;
}

std::string levels_csv(const StudyResults& r) {
  std::string o =
      "G,target_g_per_s,target_unc_g_per_s,sweep_rate_g_per_s,sweep_rate_sd_g_per_s,"
      "sweep_aor_deg,sweep_aor_sd_deg,calibration_status,f_adh,f_adh_unc,"
      "calibrated_rate_g_per_s,calibrated_rate_sem_g_per_s,calibrated_aor_deg,coarse_grain,"
      "m_min_kg,F_N,F_unc_N,F_real_bead_N,eq5_F_N,validation_rate_g_per_s,validation_aor_deg\n";
  for (const LevelResult& L : r.levels) {
    const bool fs_ok = r.force_stage >= 0;
    const StageLevel* S = fs_ok ? &L.stages[r.force_stage] : nullptr;
    o += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", n(L.G),
                     n(L.target), n(L.target_unc), n(L.sweep_rate), n(L.sweep_rate_sd),
                     n(L.sweep_aor), n(L.sweep_aor_sd), status_of(L, r.force_stage), n(L.f_adh),
                     n(L.f_unc), S ? n(S->rate) : "", S ? n(S->rate_sem) : "", n(L.cal_aor),
                     n(L.coarse_grain), n(L.m_min), n(L.F), n(L.F_unc), n(L.F_real), n(L.eq5_F),
                     n(L.val_rate), n(L.val_aor));
  }
  return o;
}

std::string points_json(const std::vector<TargetPoint>& p) {
  std::string o = "[";
  for (size_t k = 0; k < p.size(); ++k)
    o +=
        fmt::format("{}[{}, {}, {}]", k ? ", " : "", j(p[k].g), j(p[k].value), j(p[k].uncertainty));
  return o + "]";
}

// ---- where this study's reduced model stands against the coarse-grain convergence study

// One adhesion of the convergence study (none, or the study's own coarse-graining rule): its
// numbers at this study's k, if measured, and extrapolated to k -> 1.
struct ConvergenceRow {
  std::string adhesion, name;
  double R = NAN, R_se = NAN, beta = NAN, beta_se = NAN;      // Eq. 2's R(low G) and beta at this k
  double R1 = NAN, R1_se = NAN, beta1 = NAN, beta1_se = NAN;  // extrapolated to k = 1
  double rel_1g = NAN, rel_low = NAN;                         // v(adhesion) / v(none) at this k
  int jammed_1g = -1, jammed_low = -1;
  std::string ks;  // the k measured
};

struct Convergence {
  double k = NAN;
  std::string rule;  // this study's rule: bond or stress (from the runs' adhesion factor)
  double low_g = NAN;
  int runs = 0;
  std::vector<ConvergenceRow> rows;
};

Convergence convergence_of(const StudyResults& r) {
  Convergence c;
  if (r.def.convergence_text.empty() || r.levels.empty()) return c;
  const LevelResult& L = r.levels.front();
  c.k = L.coarse_grain;
  c.rule = std::fabs(L.adhesion_factor * c.k - 1.0) < 1e-9 && c.k > 1.0 ? "stress" : "bond";
  const YAML::Node j = YAML::Load(r.def.convergence_text);  // checked when the file was read
  auto num = [](const YAML::Node& n) {
    return n && n.IsScalar() && n.Scalar() != "null" ? n.as<double>() : NAN;
  };
  c.low_g = num(j["low_g"]);
  c.runs = j["runs"] ? j["runs"].as<int>() : 0;
  for (const YAML::Node& a : j["adhesions"]) {
    const std::string tag = a["adhesion"].as<std::string>("");
    if (tag != "none" && tag.rfind(c.rule + " ", 0) != 0) continue;
    ConvergenceRow w;
    w.adhesion = tag;
    w.name = a["name"].as<std::string>(tag);
    const YAML::Node x = a["extrapolated_k1"];
    w.R1 = num(x["R_rate"]["mean"]);
    w.R1_se = num(x["R_rate"]["se"]);
    w.beta1 = num(x["beta_rate"]["mean"]);
    w.beta1_se = num(x["beta_rate"]["se"]);
    for (const YAML::Node& p : a["k"]) {
      const double k = num(p["k"]);
      w.ks += (w.ks.empty() ? "" : ", ") + fmt::format("{:g}", k);
      if (std::fabs(k - c.k) > 1e-9 * c.k) continue;
      w.R = num(p["R_rate"]["mean"]);
      w.R_se = num(p["R_rate"]["se"]);
      w.beta = num(p["beta_rate"]["mean"]);
      w.beta_se = num(p["beta_rate"]["se"]);
      w.rel_1g = num(p["rel_1g"]);
      w.rel_low = num(p["rel_low"]);
      w.jammed_1g = p["jammed_1g"] && !p["jammed_1g"].IsNull() ? p["jammed_1g"].as<int>() : -1;
      w.jammed_low = p["jammed_low"] && !p["jammed_low"].IsNull() ? p["jammed_low"].as<int>() : -1;
    }
    c.rows.push_back(std::move(w));
  }
  return c;
}

std::string convergence_json(const StudyResults& r) {
  const Convergence c = convergence_of(r);
  if (r.def.convergence_text.empty()) return "  \"convergence\": null,\n";
  std::string o = fmt::format(
      "  \"convergence\": {{\"source\": {}, \"coarse_grain\": {}, \"rule\": {}, \"low_g\": {}, "
      "\"runs\": {}, \"adhesions\": [",
      q(r.def.convergence_path), j(c.k), q(c.rule), j(c.low_g), c.runs);
  for (size_t i = 0; i < c.rows.size(); ++i) {
    const ConvergenceRow& w = c.rows[i];
    o += fmt::format(
        "{}\n    {{\"adhesion\": {}, \"k_measured\": {}, \"R_at_k\": {}, \"R_at_k_stderr\": {}, "
        "\"beta_at_k\": {}, \"beta_at_k_stderr\": {}, \"R_k1\": {}, \"R_k1_stderr\": {}, "
        "\"beta_k1\": {}, \"beta_k1_stderr\": {}, \"rel_rate_1g_at_k\": {}, "
        "\"rel_rate_low_g_at_k\": {}}}",
        i ? "," : "", q(w.adhesion), q(w.ks), j(w.R), j(w.R_se), j(w.beta), j(w.beta_se), j(w.R1),
        j(w.R1_se), j(w.beta1), j(w.beta1_se), j(w.rel_1g), j(w.rel_low));
  }
  return o + (c.rows.empty() ? "]},\n" : "\n  ]},\n");
}

std::string study_json(const StudyResults& r) {
  const StudyDef& d = r.def;
  const LineFit& f = r.force_fit;
  // the simulated pair's force over the real pair's: k^3 times the rule's factor
  const double cg3 =
      std::pow(cg_of(r), 3.0) * (r.levels.empty() ? 1.0 : r.levels.front().adhesion_factor);
  std::string o = "{\n";
  o += fmt::format("  \"name\": {},\n  \"version\": {},\n", q(d.name), q(r.version));
  o += fmt::format(
      "  \"alpha\": {},\n  \"beta\": {},\n  \"alpha_beta_from\": \"calibrated rates\",\n",
      j(r.cal_law.ok ? r.cal_law.alpha : NAN), j(r.cal_law.ok ? r.cal_law.beta : NAN));
  o += fmt::format("  \"alpha_sweep\": {},\n  \"beta_sweep\": {},\n",
                   j(r.sweep_law.ok ? r.sweep_law.alpha : NAN),
                   j(r.sweep_law.ok ? r.sweep_law.beta : NAN));
  o += fmt::format("  \"alpha_validation\": {},\n  \"beta_validation\": {},\n",
                   j(r.val_law.ok ? r.val_law.alpha : NAN), j(r.val_law.ok ? r.val_law.beta : NAN));
  o += fmt::format("  \"alpha_stderr\": {},\n  \"beta_stderr\": {},\n",
                   j(r.cal_law.ok && r.cal_law.alpha_se > 0 ? r.cal_law.alpha_se : NAN),
                   j(r.cal_law.ok && r.cal_law.beta_se > 0 ? r.cal_law.beta_se : NAN));
  o += fmt::format("  \"a\": {},\n  \"b\": {},\n  \"r2\": {},\n  \"a_uN\": {},\n  \"b_uN\": {},\n",
                   j(f.ok ? f.slope : NAN), j(f.ok ? f.intercept : NAN), j(f.ok ? f.r2 : NAN),
                   j(f.ok ? f.slope * 1e6 : NAN), j(f.ok ? f.intercept * 1e6 : NAN));
  o += fmt::format("  \"a_stderr\": {},\n  \"b_stderr\": {},\n",
                   j(f.ok && f.slope_se > 0 ? f.slope_se : NAN),
                   j(f.ok && f.intercept_se > 0 ? f.intercept_se : NAN));
  o += fmt::format("  \"a_real_bead\": {},\n  \"b_real_bead\": {},\n",
                   j(f.ok ? f.slope / cg3 : NAN), j(f.ok ? f.intercept / cg3 : NAN));
  o += fmt::format(
      "  \"force_fit\": {{\"ok\": {}, \"a_N\": {}, \"b_N\": {}, \"r2\": {}, \"a_se_N\": {}, "
      "\"b_se_N\": {}, \"n\": {}, \"weighted\": {}}},\n",
      f.ok ? "true" : "false", j(f.slope), j(f.intercept), j(f.r2), j(f.slope_se),
      j(f.intercept_se), f.n, r.force_fit_weighted ? "true" : "false");
  o += fmt::format("  \"pair\": {},\n", q(pair_text(r)));
  o += fmt::format(
      "  \"paper\": {{\"alpha\": {}, \"beta\": {}, \"a\": {}, \"b\": {}, \"r2\": {}}},\n",
      kPaperAlpha, kPaperBeta, kPaperA, kPaperB, kPaperR2);
  o += fmt::format(
      "  \"targets\": {{\"mode\": {}, \"alpha\": {}, \"beta\": {}, \"scale\": {}, "
      "\"scale_reason\": {}, \"points\": {}, \"angle_of_repose\": {}}},\n",
      q(d.ratio_targets ? "ratio" : "absolute"), j(d.alpha), j(d.beta), j(d.target_scale),
      q(d.target_scale_reason), points_json(d.rate_points), points_json(d.aor_points));
  o += "  \"calibration\": [";
  for (size_t s = 0; s < d.stages.size(); ++s) {
    const CalibrationStage& st = d.stages[s];
    o += fmt::format(
        "{}{{\"parameter\": {}, \"range\": [{}, {}], \"match\": {}, \"tolerance\": {}, "
        "\"max_runs\": {}, \"replicates\": {}, \"max_seeds\": {}, \"log\": {}}}",
        s ? ", " : "", q(st.parameter), j(st.lo), j(st.hi), q(st.match), j(st.tolerance),
        st.max_runs, st.replicates, st.max_seeds, st.log_space ? "true" : "false");
  }
  o += "],\n  \"levels\": [\n";
  for (size_t k = 0; k < r.levels.size(); ++k) {
    const LevelResult& L = r.levels[k];
    o += fmt::format(
        "    {{\"G\": {}, \"target_g_per_s\": {}, \"sweep_rate_g_per_s\": {}, \"sweep_aor_deg\": "
        "{}, "
        "\"f_adh\": {}, \"f_adh_unc\": {}, \"F_N\": {}, \"F_unc_N\": {}, \"F_real_bead_N\": {}, "
        "\"eq5_F_N\": {}, \"validation_rate_g_per_s\": {}, \"validation_aor_deg\": {}, "
        "\"coarse_grain\": {}, \"n_seeds\": {}, \"rate_stderr_g_per_s\": {}, "
        "\"sweep_jammed\": {}, \"validation_jammed\": {}, \"validation_within\": {}",
        j(L.G), j(L.target), j(L.sweep_rate), j(L.sweep_aor), j(L.f_adh), j(L.f_unc), j(L.F),
        j(L.F_unc), j(L.F_real), j(L.eq5_F), j(L.val_rate), j(L.val_aor), j(L.coarse_grain),
        L.sweep_n,
        j(L.sweep_n > 1 ? L.sweep_rate_sd / std::sqrt(static_cast<double>(L.sweep_n)) : NAN),
        L.sweep_jammed, L.val_jammed ? "true" : "false", L.val_within ? "true" : "false");
    o += ", \"stages\": [";
    for (size_t s = 0; s < L.stages.size(); ++s) {
      const StageLevel& S = L.stages[s];
      o += fmt::format(
          "{}{{\"status\": {}, \"x\": {}, \"x_unc\": {}, \"rate\": {}, \"rate_sem\": {}, "
          "\"runs\": {}, \"message\": {}}}",
          s ? ", " : "", q(finder_status_name(S.finder.status)), j(S.finder.x), j(S.finder.x_unc),
          j(S.rate), j(S.rate_sem), S.finder.runs, q(S.finder.message));
    }
    o += fmt::format("]}}{}\n", k + 1 < r.levels.size() ? "," : "");
  }
  o += "  ],\n";
  o += fmt::format(
      "  \"centrifuge\": {{\"run\": {}, \"level\": {}, \"radius_m\": {}, "
      "\"uniform_rate_g_per_s\": {}, \"centrifuge_rate_g_per_s\": {}, "
      "\"rate_difference_percent\": {}, \"uniform_aor_deg\": {}, "
      "\"centrifuge_aor_deg\": {}, \"note\": {}}},\n",
      r.has_centrifuge ? "true" : "false", j(r.cf_level), j(r.cf_radius), j(r.cf_uniform_rate),
      j(r.cf_centrifuge_rate),
      j(100.0 * (r.cf_centrifuge_rate - r.cf_uniform_rate) / r.cf_uniform_rate),
      j(r.cf_uniform_aor), j(r.cf_centrifuge_aor), q(r.cf_message));
  o += convergence_json(r);
  o += laws_json(r.laws, d, r.statics_own);
  o += "  \"reductions\": [";
  for (size_t k = 0; k < d.reductions.size(); ++k) o += (k ? ", " : "") + q(d.reductions[k]);
  o += "],\n";
  o += fmt::format("  \"runs\": {}, \"runs_made\": {}, \"runs_reused\": {}, \"runs_failed\": {},\n",
                   r.runs.size(), r.runs_made, r.runs_reused, r.runs_failed);
  o += fmt::format("  \"runs_reanalysed\": {}, \"runs_stale_analysis\": {},\n", r.runs_reanalysed,
                   r.runs_stale);
  o += fmt::format("  \"workers\": {}, \"ranks\": {},\n  \"wall_seconds\": {}\n}}\n", r.workers,
                   r.ranks, j(r.wall_seconds));
  return o;
}

// A run whose summary has the angle of repose but only one of its flanks (the hourglass writes
// KEY_left / KEY_right beside KEY, e.g. angle_of_repose_left_deg): the heap's apex sat near a
// wall and the other flank was too short to fit.
bool one_flank(const RunResult& x, const std::string& aor_key) {
  const std::string tail = "_deg";
  if (!x.get(aor_key) || aor_key.size() < tail.size() ||
      aor_key.compare(aor_key.size() - tail.size(), tail.size(), tail) != 0)
    return false;
  const std::string stem = aor_key.substr(0, aor_key.size() - tail.size());
  return x.get(stem + "_left" + tail).has_value() != x.get(stem + "_right" + tail).has_value();
}

std::string row(std::initializer_list<std::string> cells, bool head = false) {
  std::string o = "<tr>";
  for (const std::string& c : cells) o += (head ? "<th>" : "<td>") + c + (head ? "</th>" : "</td>");
  return o + "</tr>\n";
}

std::string html(const StudyResults& r, const std::string& out, const ReportFiles& rf) {
  const StudyDef& d = r.def;
  const LineFit& f = r.force_fit;
  const double cg3 =
      std::pow(cg_of(r), 3.0) * (r.levels.empty() ? 1.0 : r.levels.front().adhesion_factor);
  std::string o = html_head(d.name);
  o += "<h1>" + h(d.name) + "</h1>\n";
  o += fmt::format(
      "<p>sandglass {} &middot; {} levels &middot; {} runs ({} made now, {} reused, {} "
      "failed) &middot; wall time {:.1f} s on {} worker(s) x {} rank(s)</p>\n",
      h(r.version), r.levels.size(), r.runs.size(), r.runs_made, r.runs_reused, r.runs_failed,
      r.wall_seconds, r.workers, r.ranks);
  o += "<h2>Results beside the paper</h2>\n<table>\n";
  o += row({"quantity", "this study", "paper", "meaning"}, true);
  auto fmtv = [](double v, int dig = 4) {
    return std::isfinite(v) ? fmt::format("{:.{}g}", v, dig) : std::string("&ndash;");
  };
  o += row({"alpha (g/s)", fmtv(r.cal_law.ok ? r.cal_law.alpha : NAN), "15.41",
            "Eq. 3 fitted to the calibrated rates"});
  o += row({"beta (-)", fmtv(r.cal_law.ok ? r.cal_law.beta : NAN), "0.0836",
            "Eq. 3 exponent beyond 1/2"});
  o += row({"alpha, uncalibrated (g/s)", fmtv(r.sweep_law.ok ? r.sweep_law.alpha : NAN), "",
            "Eq. 3 fitted to the sweep (case's adhesion)"});
  o += row({"beta, uncalibrated", fmtv(r.sweep_law.ok ? r.sweep_law.beta : NAN), "", ""});
  o += row({"alpha, fitted-law validation (g/s)", fmtv(r.val_law.ok ? r.val_law.alpha : NAN), "",
            "Eq. 3 fitted to the validation runs"});
  o += row({"beta, fitted-law validation", fmtv(r.val_law.ok ? r.val_law.beta : NAN), "", ""});
  o += row({"a (uN)", fmtv(f.ok ? f.slope * 1e6 : NAN), "7.31", "Eq. 4 slope, simulated pair"});
  o += row({"b (uN)", fmtv(f.ok ? f.intercept * 1e6 : NAN), "0.09", "Eq. 4 intercept"});
  o += row({"R^2", fmtv(f.ok ? f.r2 : NAN), "0.980",
            r.force_fit_weighted ? "of the Eq. 4 fit (weighted by 1 / sigma_F^2)"
                                 : "of the Eq. 4 fit (unweighted)"});
  o += row({"a, real 222 um bead (uN)", fmtv(f.ok ? f.slope / cg3 * 1e6 : NAN), "",
            "same f_adh (same adhesion/weight ratio), F / k^3"});
  o += row({"b, real 222 um bead (uN)", fmtv(f.ok ? f.intercept / cg3 * 1e6 : NAN), "", ""});
  o += "</table>\n";
  o += "<p>Pair that F refers to: " + h(pair_text(r)) +
       ". F = f_adh G g0 min(m1, m2) (Eq. 1 with the local gravity G g0).</p>\n";
  if (d.ratio_targets)
    o += "<p>Ratio targets (<code>targets.mode: ratio</code>): the 1 G level keeps the case's own "
         "values and is the anchor; the target at G is its sweep rate times the target's "
         "v(G) / v(1 G), so the vessel's unknown size and the coarse grain's Beverloo bias "
         "cancel.</p>\n";
  else if (d.target_scale != 1.0)
    o += fmt::format("<p>Target rates are the paper's law times {:.4g}: {}.</p>\n", d.target_scale,
                     h(d.target_scale_reason));
  o += "<h2>Figures</h2>\n";
  if (!rf.figures)
    o += "<p class=\"missing\">Figures not drawn: " + h(rf.figure_message) + "</p>\n";
  o += img(out, "fig_rate.png",
           "Mass flow rate against G: target law, uncalibrated sweep, calibrated per level, and "
           "the validation with the fitted law F = aG + b");
  o += img(out, "fig_aor.png", "Angle of repose against G (sweep, calibrated, validation)");
  o += img(out, "fig_force.png",
           "Calibrated adhesive force F against G with the fit F = aG + b and its R^2, beside the "
           "paper's line");
  o += img(out, "fig_fadh.png",
           "Calibrated adhesion coefficient f_adh against G, with the search range");
  o += "<h2>Per level</h2>\n<table>\n";
  o += row({"G", "target v_m (g/s)", "sweep v_m (g/s)", "sweep AoR (deg)", "calibration", "f_adh",
            "calibrated v_m (g/s)", "F (uN)", "Eq. 5 F (uN)", "validation v_m (g/s)",
            "validation AoR (deg)"},
           true);
  for (const LevelResult& L : r.levels) {
    const StageLevel* S = r.force_stage >= 0 ? &L.stages[r.force_stage] : nullptr;
    const std::string st = S ? finder_status_name(S->finder.status) : "none";
    const std::string stc = S ? "<span title=\"" + h(S->finder.message) + "\"" +
                                    (S->finder.status == FinderStatus::unreachable ||
                                             S->finder.status == FinderStatus::failed
                                         ? " class=failed"
                                         : "") +
                                    ">" + st + " (" + std::to_string(S->finder.runs) +
                                    " runs)</span>"
                              : st;
    o += row(
        {fmtv(L.G), fmtv(L.target),
         fmtv(L.sweep_rate) + (L.sweep_rate_sd > 0 ? " &plusmn; " + fmtv(L.sweep_rate_sd, 2) : "") +
             (L.sweep_jammed > 0
                  ? fmt::format(" <span class=failed>({} jammed)</span>", L.sweep_jammed)
                  : ""),
         fmtv(L.sweep_aor), stc,
         fmtv(L.f_adh) +
             (std::isfinite(L.f_unc) && L.f_unc > 0 ? " &plusmn; " + fmtv(L.f_unc, 2) : ""),
         S ? fmtv(S->rate) : "", fmtv(L.F * 1e6), fmtv(L.eq5_F * 1e6),
         L.val_jammed ? std::string("<span class=failed>jammed</span>")
                      : fmtv(L.val_rate) +
                            (std::isfinite(L.val_rate)
                                 ? (L.val_within ? " (within)" : " <span class=failed>(off)</span>")
                                 : ""),
         fmtv(L.val_aor)});
  }
  o += "</table>\n";
  // where the fitted law's validation misses its level: the line's force against the level's
  // calibrated one, so the reader sees which of the two the miss comes from
  {
    std::string why;
    for (const LevelResult& L : r.levels) {
      if (!std::isfinite(L.val_rate) || L.val_within || !r.force_fit.ok) continue;
      const double F_line = r.force_fit.slope * L.G + r.force_fit.intercept;
      const std::string F_cal =
          std::isfinite(L.F) ? fmtv(L.F * 1e6, 3) + (std::isfinite(L.F_unc) && L.F_unc > 0
                                                         ? " &plusmn; " + fmtv(L.F_unc * 1e6, 2)
                                                         : std::string())
                             : std::string("&ndash; (not calibrated)");
      why += fmt::format(
          "<li>G = {}: the validation's rate {} g/s against the target {} g/s ({:+.0f} %); the "
          "line gives F = {} uN where this level's calibration found {} uN ({}){}.</li>\n",
          fmtv(L.G), fmtv(L.val_rate, 3), fmtv(L.target, 3), 100.0 * (L.val_rate / L.target - 1.0),
          fmtv(F_line * 1e6, 3), F_cal,
          std::isfinite(L.F) && L.F > 0 ? fmt::format("{:+.0f} %", 100.0 * (F_line / L.F - 1.0))
                                        : std::string("&ndash;"),
          L.val_jammed ? "; the run jammed" : "");
    }
    if (!why.empty())
      o += fmt::format(
          "<p>Where the loop does not close: the fitted line (R^2 = {}) does not pass through "
          "every level's calibrated force within what that level's rate can tell apart (where "
          "the rate is steep in F, near jamming, a small miss in F is a large one in rate; where "
          "a calibration stopped at max_runs its F is uncertain).</p>\n<ul>\n{}</ul>\n",
          fmtv(r.force_fit.r2, 3), why);
  }
  for (const LevelResult& L : r.levels)
    for (size_t s = 0; s < L.stages.size(); ++s)
      if (!L.stages[s].finder.message.empty())
        o += fmt::format("<p>G = {}, stage {} ({}): {}</p>\n", fmtv(L.G), s,
                         h(d.stages[s].parameter), h(L.stages[s].finder.message));
  if (r.has_centrifuge) {
    o += "<h2>Uniform gravity against the centrifuge frame</h2>\n<table>\n";
    o += row({"", "uniform", "centrifuge", "difference"}, true);
    o += row(
        {"v_m (g/s)", fmtv(r.cf_uniform_rate), fmtv(r.cf_centrifuge_rate),
         fmtv(100.0 * (r.cf_centrifuge_rate - r.cf_uniform_rate) / r.cf_uniform_rate, 3) + " %"});
    o += row({"AoR (deg)", fmtv(r.cf_uniform_aor), fmtv(r.cf_centrifuge_aor),
              fmtv(r.cf_centrifuge_aor - r.cf_uniform_aor, 3) + " deg"});
    o += "</table>\n";
    o += fmt::format("<p>G = {} at the particle's mean position, centrifuge radius {} m; {}.</p>\n",
                     fmtv(r.cf_level), fmtv(r.cf_radius), h(r.cf_message));
    for (const RunRecord& rr : r.runs)
      if ((rr.phase == "uniform" || rr.phase == "centrifuge") && one_flank(rr.result, d.aor_key))
        o += fmt::format(
            "<p>The {} run's angle of repose comes from one flank of the heap only "
            "(the other was too short to fit): it is less certain.</p>\n",
            rr.phase);
  }
  if (!d.convergence_text.empty()) {
    const Convergence c = convergence_of(r);
    auto pmv = [&](double v, double se, int dig = 3) {
      if (!std::isfinite(v)) return std::string("&ndash;");
      return std::isfinite(se) ? fmt::format("{:.{}f} &plusmn; {:.{}f}", v, dig, se, dig)
                               : fmt::format("{:.{}f}", v, dig);
    };
    o += "<h2>Against the coarse-grain convergence study</h2>\n";
    o += fmt::format(
        "<p>This study runs the beads coarse-grained k = {:g} times, its adhesion scaled by the "
        "{} rule. The convergence study (<code>{}</code>, {} runs, docs/convergence.md) ran the "
        "same vessel at several k, at 1 G and {:g} G, with no adhesion and with G-independent "
        "real-bead adhesions; R = v({:g} G) / (v(1 G) sqrt({:g})) by Eq. 2, beta = ln R / ln "
        "{:g} (the experiment: 0.0836), rel = v(adhesion) / v(none). How far this study's k is "
        "from the extrapolated k &rarr; 1 is the reduction's bias at the levels measured.</p>\n",
        c.k, h(c.rule), h(d.convergence_path), c.runs, c.low_g, c.low_g, c.low_g, c.low_g);
    o += "<table>\n";
    o += row({"adhesion", "k measured", fmt::format("R at k = {:g}", c.k), "R, k &rarr; 1",
              fmt::format("beta at k = {:g}", c.k), "beta, k &rarr; 1",
              fmt::format("rel 1 G at k = {:g}", c.k),
              fmt::format("rel {:g} G at k = {:g}", c.low_g, c.k)},
             true);
    for (const ConvergenceRow& w : c.rows)
      o += row({h(w.name), h(w.ks), pmv(w.R, w.R_se), pmv(w.R1, w.R1_se), pmv(w.beta, w.beta_se),
                pmv(w.beta1, w.beta1_se), pmv(w.rel_1g, NAN),
                w.jammed_low > 0 && !std::isfinite(w.rel_low)
                    ? fmt::format("jammed ({} runs)", w.jammed_low)
                    : pmv(w.rel_low, NAN)});
    o += "</table>\n";
    o += fmt::format(
        "<p>This study's own beta: {} uncalibrated (the case's adhesion at every level), {} "
        "calibrated.</p>\n",
        r.sweep_law.ok ? fmt::format("{:.4f}", r.sweep_law.beta) : std::string("&ndash;"),
        r.cal_law.ok ? fmt::format("{:.4f}", r.cal_law.beta) : std::string("&ndash;"));
  }
  std::vector<double> own_aor;  // the sweep's: the case's own adhesion
  for (const LevelResult& L : r.levels) own_aor.push_back(L.sweep_aor);
  o += laws_html(r.laws, d, r.statics_own, own_aor,
                 r.laws.empty() ? std::string()
                                : img(out, "fig_laws.png",
                                      "The rate ratio against G per law at its fitted value, "
                                      "with the target"));
  o += "<h2>Inputs, assumptions and reductions</h2>\n<ul>\n";
  o += "<li>Study file: <code>" + h(d.file) + "</code>; scenario case: <code>" +
       h(d.case_path.empty() ? "built-in" : d.case_path) + "</code></li>\n";
  for (const Override& s : d.set)
    o += "<li>every run: <code>--set " + h(s.path + "=" + s.value) + "</code></li>\n";
  o += fmt::format("<li>levels: {}</li>\n", [&] {
    std::string s;
    for (double G : d.levels) s += (s.empty() ? "" : ", ") + fmtv(G) + " G";
    return s;
  }());
  if (d.rate_points.empty())
    o += fmt::format("<li>target: v_m = {} G^({} + 0.5) g/s (paper's Eq. 3) x {}</li>\n",
                     fmtv(d.alpha), fmtv(d.beta), fmtv(d.target_scale));
  else
    o += "<li>target: measured points (G, v_m, uncertainty) of the study file</li>\n";
  for (size_t s = 0; s < d.stages.size(); ++s) {
    const CalibrationStage& st = d.stages[s];
    o += fmt::format(
        "<li>calibration stage {}: <code>{}</code> in [{}, {}] ({} space) to match "
        "<code>{}</code> within {} % of the target; at most {} runs per level, {} "
        "seeds at an accepted value, {} at any value. Illinois false position; a "
        "value within the noise is replicated before it moves the bracket; the "
        "uncertainty of f_adh is the standard error of the matched rate over the "
        "local slope.</li>\n",
        s, h(st.parameter), fmtv(st.lo), fmtv(st.hi), st.log_space ? "log" : "linear", h(st.match),
        fmtv(100.0 * st.tolerance), st.max_runs, st.replicates, st.max_seeds);
  }
  o += "<li>validation: every level once with <code>adhesion: {model: linear_gravity, a, b, "
       "reference_mass: m_min}</code> (F = (a G + b) min(m1, m2) / m_min, the same force as the "
       "calibrated constant model gives every pair when f_adh follows the fit); no per-level "
       "tuning</li>\n";
  for (const std::string& s : d.reductions) o += "<li>" + h(s) + "</li>\n";
  o += "</ul>\n<h2>Every run</h2>\n<table>\n";
  o += row({"phase", "G", "seed", "parameter", "key", "status", "v_m (g/s)", "AoR (deg)",
            "particles", "wall (s)", "message"},
           true);
  for (const RunRecord& rr : r.runs) {
    const RunResult& x = rr.result;
    o += row({rr.phase, fmtv(rr.G), std::to_string(rr.seed), fmtv(rr.param),
              "<code>" + h(x.key) + "</code>",
              x.ok() ? x.status : "<span class=failed>" + h(x.status) + "</span>",
              fmtv(x.get(d.rate_key).value_or(NAN)), fmtv(x.get(d.aor_key).value_or(NAN)),
              fmtv(x.get("n_particles").value_or(NAN), 7), fmtv(x.wall_seconds, 3),
              h(x.message) + (one_flank(x, d.aor_key) ? " AoR from one flank only." : "") +
                  (x.reused ? " (reused)" : "")});
  }
  o += "</table>\n<p>Raw data: <code>results.csv</code>, <code>levels.csv</code>, "
       "<code>study.json</code>; each run's case and outputs in <code>runs/KEY/</code>.</p>\n";
  o += html_tail();
  return o;
}

}  // namespace

ReportFiles write_report(const StudyResults& r, const std::string& out, bool figures) {
  fs::create_directories(out);
  write(out + "/results.csv", results_csv(r));
  write(out + "/levels.csv", levels_csv(r));
  write(out + "/study.json", study_json(r));
  if (!r.laws.empty()) write(out + "/laws.csv", laws_csv(r.laws));
  ReportFiles rf;
  if (figures)
    rf = draw_figures(out, "plot_study.py");
  else
    rf.figure_message = "figures not requested";
  write(out + "/report.html", html(r, out, rf));
  return rf;
}

std::string summary_text(const StudyResults& r, const std::string& out) {
  const LineFit& f = r.force_fit;
  auto v = [](double x, int d = 4) {
    return std::isfinite(x) ? fmt::format("{:.{}g}", x, d) : std::string("-");
  };
  std::string o = fmt::format("\n{}\n", r.def.name);
  o += fmt::format("  {:>6} {:>9} {:>9} {:>8} {:>12} {:>10} {:>9} {:>9}\n", "G", "target", "sweep",
                   "AoR", "calibration", "f_adh", "F (uN)", "valid.");
  for (const LevelResult& L : r.levels) {
    const std::string st =
        r.force_stage >= 0 ? finder_status_name(L.stages[r.force_stage].finder.status) : "-";
    o += fmt::format("  {:>6} {:>9} {:>9} {:>8} {:>12} {:>10} {:>9} {:>9}{}\n", v(L.G), v(L.target),
                     v(L.sweep_rate), v(L.sweep_aor, 3), st, v(L.f_adh, 3), v(L.F * 1e6, 3),
                     v(L.val_rate),
                     std::isfinite(L.val_rate) ? (L.val_within ? " within" : " off") : "");
  }
  o += fmt::format("  rates in g/s; AoR in deg. F for {}\n", pair_text(r));
  o += fmt::format("  Eq. 3 (calibrated): alpha = {} g/s, beta = {}   (paper 15.41 g/s, 0.0836)\n",
                   v(r.cal_law.ok ? r.cal_law.alpha : NAN), v(r.cal_law.ok ? r.cal_law.beta : NAN));
  o += fmt::format(
      "  Eq. 3 (uncalibrated): alpha = {} g/s, beta = {};  (fitted law): alpha = {} "
      "g/s, beta = {}\n",
      v(r.sweep_law.ok ? r.sweep_law.alpha : NAN), v(r.sweep_law.ok ? r.sweep_law.beta : NAN),
      v(r.val_law.ok ? r.val_law.alpha : NAN), v(r.val_law.ok ? r.val_law.beta : NAN));
  o += fmt::format("  Eq. 4: a = {} uN, b = {} uN, R^2 = {}   (paper 7.31 uN, 0.09 uN, 0.980)\n",
                   v(f.ok ? f.slope * 1e6 : NAN), v(f.ok ? f.intercept * 1e6 : NAN),
                   v(f.ok ? f.r2 : NAN));
  if (r.has_centrifuge)
    o += fmt::format("  centrifuge at {} G, r = {} m: v_m {} g/s against {} g/s uniform ({} %)\n",
                     v(r.cf_level), v(r.cf_radius), v(r.cf_centrifuge_rate), v(r.cf_uniform_rate),
                     v(100.0 * (r.cf_centrifuge_rate - r.cf_uniform_rate) / r.cf_uniform_rate, 3));
  for (const LawFit& law : r.laws)
    o += fmt::format(
        "  law {}: {}: {} = {}{}, chi2/dof {} (dof {}), delta AIC {}, worst {} % at {} G{}\n",
        law.rank > 0 ? std::to_string(law.rank) : "-", law.name, law.parameter, v(law.value),
        std::isfinite(law.value_stderr) ? " +- " + v(law.value_stderr, 2) : "",
        v(law.chi2_per_dof, 3), law.dof, v(law.delta_aic, 3),
        v(100.0 * law.worst_level_deviation, 3), v(law.worst_level_G, 3),
        law.message.empty() ? "" : " (" + law.message + ")");
  o += fmt::format("  {} runs ({} made, {} reused, {} failed), wall time {:.1f} s\n", r.runs.size(),
                   r.runs_made, r.runs_reused, r.runs_failed, r.wall_seconds);
  if (r.runs_reanalysed > 0)
    o += fmt::format("  {} reused runs re-analysed (their analysis was older than this engine's)\n",
                     r.runs_reanalysed);
  if (r.runs_stale > 0)
    o += fmt::format(
        "  warning: {} reused runs carry results of an older analysis and no final state to "
        "re-analyse; delete their OUT/runs/KEY folders to rerun them\n",
        r.runs_stale);
  o += fmt::format("  report: {}/report.html\n", out);
  return o;
}

}  // namespace sg::study
