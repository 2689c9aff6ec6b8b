// The laws' part of the gravity study's outputs (laws.hpp): study.json's `laws`, laws.csv and
// the report's section. Writes text, runs nothing.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sandglass/study/laws.hpp"
#include "sandglass/study/report_kit.hpp"

namespace sg::study {
namespace {

std::string g(double v, int digits = 4) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string("&ndash;");
}

std::string cell_row(std::initializer_list<std::string> cells, bool head = false) {
  std::string o = "<tr>";
  for (const std::string& c : cells) o += (head ? "<th>" : "<td>") + c + (head ? "</th>" : "</td>");
  return o + "</tr>\n";
}

}  // namespace

std::string laws_json(const std::vector<LawFit>& laws, const StudyDef& d,
                      const std::vector<double>& statics_own) {
  std::string o = "  \"static_tests\": [";
  for (size_t t = 0; t < d.statics.size(); ++t)
    o += fmt::format(
        "{}{{\"name\": {}, \"case\": {}, \"key\": {}, \"reference\": {}, "
        "\"case_own_adhesion\": {}}}",
        t ? ", " : "", json_string(d.statics[t].name), json_string(d.statics[t].case_path),
        json_string(d.statics[t].key), json_number(d.statics[t].reference),
        json_number(t < statics_own.size() ? statics_own[t] : NAN));
  o += "],\n  \"laws\": [";
  for (size_t i = 0; i < laws.size(); ++i) {
    const LawFit& f = laws[i];
    o += i ? ",\n    " : "\n    ";
    o += fmt::format(
        "{{\"name\": {}, \"parameter\": {}, \"value\": {}, \"value_stderr\": {}, \"at_edge\": {}, "
        "\"ok\": {}, \"chi2\": {}, \"dof\": {}, \"chi2_per_dof\": {}, \"aic\": {}, "
        "\"delta_aic\": {}, \"rank\": {}, \"worst_level_deviation\": {}, \"worst_level_g\": {}, "
        "\"runs\": {}, \"surface_points\": {}, \"surface_degree\": {}, "
        "\"surface_chi2_per_dof\": {}, \"quantity\": {}, \"message\": {},\n     \"levels\": [",
        json_string(f.name), json_string(f.parameter), json_number(f.value),
        json_number(f.value_stderr), f.at_edge ? "true" : "false", f.ok ? "true" : "false",
        json_number(f.chi2), f.dof, json_number(f.chi2_per_dof), json_number(f.aic),
        json_number(f.delta_aic), f.rank, json_number(f.worst_level_deviation),
        json_number(f.worst_level_G), f.runs, f.surface_points, f.surface_degree,
        json_number(f.surface_chi2_per_dof),
        json_string(d.ratio_targets ? "v(G) / v(1 G)" : "mass flow rate (g/s)"),
        json_string(f.message));
    for (size_t k = 0; k < f.G.size(); ++k)
      o += fmt::format("{}{{\"g\": {}, \"q\": {}, \"q_stderr\": {}, \"target\": {}}}",
                       k ? ", " : "", json_number(f.G[k]), json_number(f.q[k]),
                       json_number(f.q_se[k]), json_number(f.target[k]));
    o += "],\n     \"seed_scatter\": [";
    for (size_t k = 0; k < f.seed_cv.size() && k < d.levels.size(); ++k)
      o += fmt::format("{}{{\"g\": {}, \"cv\": {}, \"dof\": {}}}", k ? ", " : "",
                       json_number(d.levels[k]), json_number(f.seed_cv[k]), f.seed_cv_dof[k]);
    o += "],\n     \"aor_deg\": [";
    for (size_t k = 0; k < f.aor_G.size(); ++k)
      o += fmt::format("{}{{\"g\": {}, \"aor_deg\": {}}}", k ? ", " : "", json_number(f.aor_G[k]),
                       json_number(f.aor[k]));
    o += "],\n     \"static\": {";
    for (size_t t = 0; t < d.statics.size(); ++t)
      o += fmt::format("{}{}: {}", t ? ", " : "", json_string(d.statics[t].key),
                       json_number(t < f.statics.size() ? f.statics[t] : NAN));
    o += "},\n     \"boundary_speed_m_per_s\": [";
    for (size_t k = 0; k < f.boundary_G.size(); ++k)
      o += fmt::format("{}{{\"g\": {}, \"ten_times_case_own\": {}, \"eq4_force\": {}}}",
                       k ? ", " : "", json_number(f.boundary_G[k]), json_number(f.boundary_x10[k]),
                       json_number(f.boundary_eq4[k]));
    o += "],\n     \"grid\": [";
    for (size_t j = 0; j < f.grid.size(); ++j)
      o += fmt::format("{}{{\"value\": {}, \"chi2\": {}, \"why\": {}}}", j ? ", " : "",
                       json_number(f.grid[j].value), json_number(f.grid[j].chi2),
                       json_string(f.grid[j].why));
    o += "]}";
  }
  return o + (laws.empty() ? "],\n" : "\n  ],\n");
}

std::string laws_csv(const std::vector<LawFit>& laws) {
  std::string o =
      "law,rank,parameter,value,fitted,g,rate_g_per_s,rate_sd,rate_stderr,n,jammed,failed,q,"
      "q_stderr,target\n";
  for (const LawFit& f : laws)
    for (const LawGridPoint& p : f.grid)
      for (const LawLevel& L : p.levels)
        o += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_quote(f.name),
                         f.rank, csv_quote(f.parameter), json_number(p.value), json_number(f.value),
                         json_number(L.G), json_number(L.rate), json_number(L.rate_sd),
                         json_number(L.rate_se), L.n,
                         L.jammed, L.failed, json_number(L.q), json_number(L.q_se),
                         json_number(L.target));
  return o;
}

std::string laws_html(const std::vector<LawFit>& laws, const StudyDef& d,
                      const std::vector<double>& statics_own, const std::vector<double>& own_aor,
                      const std::string& figure) {
  if (laws.empty()) return "";
  std::string o = "<h2>Adhesion laws fitted across the levels</h2>\n";
  o += fmt::format(
      "<p>Each candidate law ran on a grid of its free parameter at every level; its parameter is "
      "fitted to every level's target at once: chi^2 = sum over the levels of ((q - "
      "target) / se)^2 with q = {} and se from the seeds (their relative scatter pooled per level "
      "over the law's grid); between the values every level's rate is a polynomial in the "
      "parameter (in its logarithm on a positive grid) fitted by weighted least squares through "
      "the values that flowed around the best one (a line through 2 or 3, a parabola through 4 "
      "or more), chi^2 is minimised on it, the standard error where chi^2 rises by 1. Ranked by "
      "AIC = chi^2 + 2 k (k = 1 parameter). A value at which a level jammed is no candidate.</p>\n",
      d.ratio_targets ? "v(G) / v(1 G) (ratio targets)" : "the mass flow rate");
  o += "<table>\n";
  o += cell_row({"rank", "law", "parameter", "fitted", "chi^2 / dof", "AIC", "&Delta;AIC",
                 "worst level", "runs", "note"},
                true);
  for (const LawFit& f : laws) {
    const std::string val = !f.ok ? "&ndash;"
                            : std::isfinite(f.value_stderr)
                                ? fmt::format("{} &plusmn; {}", g(f.value), g(f.value_stderr, 2))
                                : g(f.value);
    o += cell_row({f.rank > 0 ? std::to_string(f.rank) : "&ndash;", html_escape(f.name),
                   "<code>" + html_escape(f.parameter) + "</code>", val,
                   f.ok ? fmt::format("{} (dof {})", g(f.chi2_per_dof, 3), f.dof) : "&ndash;",
                   g(f.aic, 4), g(f.delta_aic, 3),
                   f.ok ? fmt::format("{:.1f} % at {} G", 100.0 * f.worst_level_deviation,
                                      g(f.worst_level_G, 3))
                        : "&ndash;",
                   std::to_string(f.runs), html_escape(f.message)});
  }
  o += "</table>\n";
  o += figure;
  // the static side: each law at its fitted value beside the case's own adhesion (Table 1)
  const auto range = [](const std::vector<double>& a) {
    double lo = INFINITY, hi = -INFINITY;
    for (double v : a)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    return std::isfinite(lo) ? fmt::format("{:.1f} &ndash; {:.1f}", lo, hi)
                             : std::string("&ndash;");
  };
  o += "<p>The same laws at their fitted values on the static side: the angle of repose of the "
       "hourglass runs at every level (its range over the levels), and each static test run "
       "unchanged with the law's block; the first row is the case's own adhesion.</p>\n<table>\n";
  std::string head = "<tr><th>adhesion</th><th>AoR over the levels (deg)</th>";
  for (const StaticTest& t : d.statics)
    head += "<th>" + html_escape(t.name) + " (<code>" + html_escape(t.key) + "</code>)" +
            (std::isfinite(t.reference) ? fmt::format("; reference {}", g(t.reference)) : "") +
            "</th>";
  o += head + "</tr>\n";
  std::string own = "<tr><td>the case's own</td><td>" + range(own_aor) + "</td>";
  for (size_t t = 0; t < d.statics.size(); ++t)
    own += "<td>" + g(t < statics_own.size() ? statics_own[t] : NAN) + "</td>";
  o += own + "</tr>\n";
  for (const LawFit& f : laws) {
    std::string row = "<tr><td>" + html_escape(f.name) + "</td><td>" + range(f.aor) + "</td>";
    for (size_t t = 0; t < d.statics.size(); ++t)
      row += "<td>" + g(t < f.statics.size() ? f.statics[t] : NAN) + "</td>";
    o += row + "</tr>\n";
  }
  o += "</table>\n";
  // the boundary speeds of the laws with contact memory
  std::string rows;
  for (const LawFit& f : laws)
    for (size_t k = 0; k < f.boundary_G.size(); ++k)
      rows += cell_row({html_escape(f.name), g(f.boundary_G[k], 3), g(1e3 * f.boundary_x10[k], 3),
                        g(1e3 * f.boundary_eq4[k], 3)});
  if (!rows.empty())
    o += "<p>Where a law with contact memory starts to matter: for two of the smallest real "
         "beads head-on (an elastic Hertz impact with the adhesion's work, contact/impact.hpp), "
         "the closing speed above which the law's adhesion after the impact is 10 times the case's "
         "own at that level, and the one above which it reaches the reference's Eq. 4 force "
         "(7.31 uN G + 0.09 uN); 0 where the adhesion's own pull-in already gives it. Compare "
         "with the closing speeds of the beads in the runs (scripts/impact_speeds.py).</p>\n"
         "<table>\n" +
         cell_row({"law", "G", "10 x the case's own (mm/s)", "Eq. 4's force (mm/s)"}, true) + rows +
         "</table>\n";
  return o;
}

}  // namespace sg::study
