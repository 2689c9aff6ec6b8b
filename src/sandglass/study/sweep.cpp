#include "sandglass/study/sweep.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "sandglass/io/output.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/study/report_kit.hpp"
#include "sandglass/study/study.hpp"

namespace fs = std::filesystem;

namespace sg::study {

namespace {

// A grid value as JSON: a number where the text is one, else a string.
std::string json_value(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0' && std::isfinite(v)) return json_number(v);
  return json_string(text);
}

const char* status_of(const SweepRun& r) {
  if (!r.result.ok()) return "failed";
  return r.jammed ? "jammed" : "completed";
}

}  // namespace

SweepDef parse_sweep(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  const caseio::Reader rd(file);
  rd.check_keys(root, "",
                {"kind", "name", "case", "set", "grid", "seeds", "seed", "seed_key", "keys", "jam",
                 "reductions"});
  SweepDef d;
  d.file = file;
  d.base_dir = base_dir;
  if (root["name"]) d.name = rd.text(root, "", "name");
  d.case_path = rd.text(root, "", "case");
  if (const YAML::Node s = root["set"]) {
    rd.check_unique(s, "set");
    for (const auto& kv : s) {
      const std::string p = kv.first.Scalar();
      if (!valid_set_path(p)) rd.fail(kv.first, "set." + p, "expected a --set path like a.b[0].c");
      d.set.push_back({p, yaml_value_text(kv.second)});
      d.lines["set." + p] = kv.first.Mark().line + 1;
    }
  }
  if (root["seed_key"]) {
    d.seed_key = rd.text(root, "", "seed_key");
    d.lines["seed_key"] = root["seed_key"].Mark().line + 1;
  }
  if (!valid_set_path(d.seed_key)) rd.fail(root["seed_key"], "seed_key", "expected a --set path");
  const YAML::Node g = root["grid"];
  if (!g) rd.fail(root, "grid", "missing required key (a mapping of --set paths to value lists)");
  rd.check_unique(g, "grid");
  for (const auto& kv : g) {
    const std::string p = kv.first.Scalar();
    const std::string key = "grid." + p;
    if (!valid_set_path(p)) rd.fail(kv.first, key, "expected a --set path like a.b[0].c");
    if (p == d.seed_key)
      rd.fail(kv.first, key, "the seed is set by seeds: and seed:, not by the grid");
    if (!caseio::is_seq(kv.second) || kv.second.size() == 0)
      rd.fail(kv.second, key, "expected a non-empty list of values");
    d.lines[key] = kv.first.Mark().line + 1;
    SweepAxis a{p, {}};
    std::set<std::string> seen;
    for (const auto& v : kv.second) {
      const std::string t = yaml_value_text(v);
      if (!seen.insert(t).second) rd.fail(v, key, "value " + t + " given twice");
      a.values.push_back(t);
    }
    for (const Override& o : d.set)
      if (o.path == p) rd.fail(kv.first, key, "also in set: give a path in one of them only");
    d.grid.push_back(std::move(a));
  }
  if (d.grid.empty()) rd.fail(g, "grid", "expected at least one --set path");
  d.seeds = static_cast<int>(rd.integer_or(root, "", "seeds", 1));
  if (d.seeds < 1 || d.seeds > 1000) rd.fail(root["seeds"], "seeds", "expected 1 to 1000");
  d.seed = static_cast<int>(rd.integer_or(root, "", "seed", 1));
  if (d.seed < 0) rd.fail(root["seed"], "seed", "expected a whole number >= 0");
  const YAML::Node k = root["keys"];
  if (!caseio::is_seq(k) || k.size() == 0)
    rd.fail(k.IsDefined() ? k : root, "keys", "expected a non-empty list of summary.json keys");
  for (const auto& e : k) {
    if (!caseio::is_scalar(e)) rd.fail(e, "keys", "expected a summary.json key name");
    d.keys.push_back(e.Scalar());
  }
  if (const YAML::Node j = root["jam"]) {
    if (caseio::is_scalar(j) && j.Scalar() == "none") {
      d.jam_key.clear();
    } else {
      rd.check_keys(j, "jam", {"key", "below"});
      if (j["key"]) d.jam_key = rd.text(j, "jam", "key");
      d.jam_below = rd.number_or(j, "jam", "below", Dim::none, d.jam_below);
    }
  }
  if (const YAML::Node r = root["reductions"]) {
    rd.expect_seq(r, "reductions");
    for (const auto& e : r) {
      if (!caseio::is_scalar(e)) rd.fail(e, "reductions", "expected a sentence");
      d.reductions.push_back(e.Scalar());
    }
  }
  return d;
}

InputError in_sweep_terms(const SweepDef& d, const InputError& e) {
  std::vector<std::pair<std::string, std::string>> named;  // in the order a run applies them
  for (const Override& o : d.set) named.emplace_back("set." + o.path, o.path);
  for (const SweepAxis& a : d.grid) named.emplace_back("grid." + a.path, a.path);
  named.emplace_back("seed_key", d.seed_key);
  return restate_override(d.file, d.lines, named, e);
}

std::vector<std::vector<size_t>> grid_points(const SweepDef& d) {
  std::vector<std::vector<size_t>> out;
  std::vector<size_t> at(d.grid.size(), 0);
  while (true) {
    out.push_back(at);
    size_t a = d.grid.size();
    while (a > 0) {
      --a;
      if (++at[a] < d.grid[a].values.size()) break;
      at[a] = 0;
      if (a == 0) return out;
    }
  }
}

KeyStats key_stats(const std::vector<double>& values) {
  KeyStats s;
  double sum = 0.0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++s.n;
  if (s.n == 0) {
    s.mean = s.stderr_ = std::nan("");
    return s;
  }
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  s.stderr_ = s.n > 1 ? std::sqrt(ss / (s.n - 1) / s.n) : 0.0;
  return s;
}

SweepResults run_sweep(const SweepDef& d, Executor& ex) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepResults r;
  r.def = d;
  r.version = software_version();
  const auto points = grid_points(d);
  std::vector<RunRequest> batch;
  for (const auto& pt : points) {
    for (int s = 0; s < d.seeds; ++s) {
      RunRequest q;
      q.sets = d.set;
      std::string label;
      for (size_t a = 0; a < d.grid.size(); ++a) {
        q.sets.push_back({d.grid[a].path, d.grid[a].values[pt[a]]});
        label += (label.empty() ? "" : " ") + d.grid[a].path + "=" + d.grid[a].values[pt[a]];
      }
      q.sets.push_back({d.seed_key, std::to_string(d.seed + s)});
      q.label = label + " seed " + std::to_string(d.seed + s);
      batch.push_back(std::move(q));
      SweepRun run;
      run.point = pt;
      run.seed = d.seed + s;
      r.runs.push_back(std::move(run));
    }
  }
  ex.set_expected_total(static_cast<int>(batch.size()));
  const std::vector<RunResult> results = ex.execute(batch);
  for (size_t k = 0; k < results.size(); ++k) {
    SweepRun& run = r.runs[k];
    run.result = results[k];
    if (!d.jam_key.empty() && run.result.ok())
      if (const auto v = run.result.get(d.jam_key)) run.jammed = *v < d.jam_below;
  }
  size_t k = 0;
  for (const auto& pt : points) {
    SweepPoint p;
    p.point = pt;
    std::vector<std::vector<double>> vals(d.keys.size());
    for (int s = 0; s < d.seeds; ++s, ++k) {
      const SweepRun& run = r.runs[k];
      if (!run.result.ok()) {
        ++p.failed;
        continue;
      }
      if (run.jammed) {
        ++p.jammed;
        continue;
      }
      ++p.completed;
      for (size_t q = 0; q < d.keys.size(); ++q)
        vals[q].push_back(run.result.get(d.keys[q]).value_or(std::nan("")));
    }
    for (const auto& v : vals) p.stats.push_back(key_stats(v));
    r.points.push_back(std::move(p));
  }
  r.runs_made = ex.runs_made();
  r.runs_reused = ex.runs_reused();
  r.runs_reanalysed = ex.runs_reanalysed();
  r.runs_stale = ex.runs_stale();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

std::string results_csv(const SweepResults& r) {
  const SweepDef& d = r.def;
  std::string o;
  for (const SweepAxis& a : d.grid) o += csv_quote(a.path) + ",";
  o += "seed,status,run";
  for (const std::string& k : d.keys) o += fmt::format(",{}", k);
  o += ",wall_seconds,message\n";
  for (const SweepRun& run : r.runs) {
    for (size_t a = 0; a < d.grid.size(); ++a) o += csv_quote(d.grid[a].values[run.point[a]]) + ",";
    o += fmt::format("{},{},{}", run.seed, status_of(run), run.result.key);
    for (const std::string& k : d.keys) {
      o += ',';
      if (const auto v = run.result.get(k)) o += fmt::format("{:.10g}", *v);
    }
    o += fmt::format(",{:.4g},{}\n", run.result.wall_seconds, csv_quote(run.result.message));
  }
  return o;
}

std::string points_csv(const SweepResults& r) {
  const SweepDef& d = r.def;
  std::string o;
  for (const SweepAxis& a : d.grid) o += csv_quote(a.path) + ",";
  for (const std::string& k : d.keys) o += k + "," + k + "_stderr," + k + "_n,";
  o += "completed,jammed,failed\n";
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
  for (const SweepPoint& p : r.points) {
    for (size_t a = 0; a < d.grid.size(); ++a) o += csv_quote(d.grid[a].values[p.point[a]]) + ",";
    for (const KeyStats& s : p.stats)
      o += num(s.mean) + "," + num(s.n > 0 ? s.stderr_ : NAN) + "," + std::to_string(s.n) + ",";
    o += fmt::format("{},{},{}\n", p.completed, p.jammed, p.failed);
  }
  return o;
}

std::string values_json(const SweepDef& d, const std::vector<size_t>& pt) {
  std::string o = "{";
  for (size_t a = 0; a < d.grid.size(); ++a)
    o += (a ? ", " : "") + json_string(d.grid[a].path) + ": " +
         json_value(d.grid[a].values[pt[a]]);
  return o + "}";
}

}  // namespace

std::string sweep_json(const SweepResults& r) {
  const SweepDef& d = r.def;
  std::string o = "{\n  \"kind\": \"sweep\",\n";
  o += "  \"name\": " + json_string(d.name) + ",\n";
  o += "  \"version\": " + json_string(r.version) + ",\n";
  o += "  \"case\": " + json_string(d.case_path) + ",\n";
  o += "  \"grid\": [";
  for (size_t a = 0; a < d.grid.size(); ++a) {
    o += std::string(a ? ", " : "") + "{\"path\": " + json_string(d.grid[a].path) +
         ", \"values\": [";
    for (size_t v = 0; v < d.grid[a].values.size(); ++v)
      o += (v ? ", " : "") + json_value(d.grid[a].values[v]);
    o += "]}";
  }
  o += "],\n";
  o += fmt::format("  \"seeds\": {}, \"seed\": {}, \"seed_key\": {},\n", d.seeds, d.seed,
                   json_string(d.seed_key));
  o += "  \"keys\": [";
  for (size_t k = 0; k < d.keys.size(); ++k) o += (k ? ", " : "") + json_string(d.keys[k]);
  o += "],\n";
  o += "  \"jam\": " +
       (d.jam_key.empty() ? std::string("null")
                          : "{\"key\": " + json_string(d.jam_key) +
                                ", \"below\": " + json_number(d.jam_below) + "}") +
       ",\n";
  o += "  \"set\": {";
  for (size_t k = 0; k < d.set.size(); ++k)
    o += (k ? ", " : "") + json_string(d.set[k].path) + ": " + json_value(d.set[k].value);
  o += "},\n  \"reductions\": [";
  for (size_t k = 0; k < d.reductions.size(); ++k)
    o += (k ? ", " : "") + json_string(d.reductions[k]);
  o += "],\n  \"points\": [\n";
  for (size_t q = 0; q < r.points.size(); ++q) {
    const SweepPoint& p = r.points[q];
    o += "    {\"values\": " + values_json(d, p.point);
    for (size_t k = 0; k < d.keys.size(); ++k) {
      const KeyStats& s = p.stats[k];
      o += ", " + json_string(d.keys[k]) + ": " + json_number(s.mean) + ", " +
           json_string(d.keys[k] + "_stderr") + ": " + json_number(s.n > 0 ? s.stderr_ : NAN) +
           ", " + json_string(d.keys[k] + "_n") + ": " + std::to_string(s.n);
    }
    o += fmt::format(", \"completed\": {}, \"jammed\": {}, \"failed\": {}}}{}\n", p.completed,
                     p.jammed, p.failed, q + 1 < r.points.size() ? "," : "");
  }
  o += "  ],\n  \"runs\": [\n";
  for (size_t q = 0; q < r.runs.size(); ++q) {
    const SweepRun& run = r.runs[q];
    o += "    {\"values\": " + values_json(d, run.point) +
         fmt::format(", \"seed\": {}, \"status\": \"{}\", \"run\": {}", run.seed, status_of(run),
                     json_string(run.result.key));
    for (const std::string& k : d.keys)
      o += ", " + json_string(k) + ": " + json_number(run.result.get(k).value_or(NAN));
    o += ", \"message\": " + json_string(run.result.message) + "}" +
         (q + 1 < r.runs.size() ? ",\n" : "\n");
  }
  o += "  ],\n";
  o += fmt::format(
      "  \"runs_total\": {}, \"runs_made\": {}, \"runs_reused\": {},\n"
      "  \"runs_reanalysed\": {}, \"runs_stale_analysis\": {},\n  \"wall_seconds\": {}\n}}\n",
      r.runs.size(), r.runs_made, r.runs_reused, r.runs_reanalysed, r.runs_stale,
      json_number(r.wall_seconds));
  return o;
}

namespace {

std::string html(const SweepResults& r, const std::string& out, const ReportFiles& rf) {
  const SweepDef& d = r.def;
  std::string o = html_head(d.name);
  o += "<h1>" + html_escape(d.name) + "</h1>\n";
  int jammed = 0, failed = 0;
  for (const SweepPoint& p : r.points) jammed += p.jammed, failed += p.failed;
  o += fmt::format(
      "<p>sandglass {} &middot; sweep of <code>{}</code> &middot; {} points x {} seed(s) = {} "
      "runs ({} made now, {} reused; {} jammed, {} failed) &middot; wall time {:.1f} s</p>\n",
      html_escape(r.version), html_escape(d.case_path), r.points.size(), d.seeds, r.runs.size(),
      r.runs_made, r.runs_reused, jammed, failed, r.wall_seconds);
  if (r.runs_reanalysed > 0 || r.runs_stale > 0)
    o += fmt::format(
        "<p>{} reused runs re-analysed from their final state (their analysis was older than "
        "this engine's); {} reused with the results of an older analysis (no final state kept)."
        "</p>\n",
        r.runs_reanalysed, r.runs_stale);
  o += "<h2>Grid</h2>\n<ul>\n";
  for (const SweepAxis& a : d.grid) {
    std::string vals;
    for (const std::string& v : a.values) vals += (vals.empty() ? "" : ", ") + html_escape(v);
    o += "<li><code>" + html_escape(a.path) + "</code>: " + vals + "</li>\n";
  }
  for (const Override& s : d.set)
    o += "<li>every run: <code>" + html_escape(s.path) + " = " + html_escape(s.value) +
         "</code></li>\n";
  o += "<li>seeds: " + std::to_string(d.seed) + " to " + std::to_string(d.seed + d.seeds - 1) +
       " (<code>" + html_escape(d.seed_key) + "</code>)</li>\n";
  if (!d.jam_key.empty())
    o += fmt::format(
        "<li>a run with <code>{}</code> below {:.3g} is jammed: counted, never averaged</li>\n",
        html_escape(d.jam_key), d.jam_below);
  for (const std::string& s : d.reductions) o += "<li>" + html_escape(s) + "</li>\n";
  o += "</ul>\n<h2>Figures</h2>\n";
  if (!rf.figures) o += "<p class=\"missing\">" + html_escape(rf.figure_message) + "</p>\n";
  for (const std::string& k : d.keys)
    o += figure_html(out, "sweep_" + k + ".png",
                     k + " against " + d.grid[0].path + " (mean +- standard error)");
  o += "<h2>Points</h2>\n<table>\n<tr>";
  for (const SweepAxis& a : d.grid) o += "<th class=l>" + html_escape(a.path) + "</th>";
  for (const std::string& k : d.keys) o += "<th>" + html_escape(k) + "</th>";
  o += "<th>completed</th><th>jammed</th><th>failed</th></tr>\n";
  for (const SweepPoint& p : r.points) {
    o += "<tr>";
    for (size_t a = 0; a < d.grid.size(); ++a)
      o += "<td class=l>" + html_escape(d.grid[a].values[p.point[a]]) + "</td>";
    for (const KeyStats& s : p.stats)
      o += "<td>" +
           (s.n > 0 ? fmt::format("{:.4g} &plusmn; {:.2g} (n {})", s.mean, s.stderr_, s.n)
                    : std::string("&ndash;")) +
           "</td>";
    o += fmt::format("<td>{}</td><td>{}</td><td>{}</td></tr>\n", p.completed, p.jammed, p.failed);
  }
  o += "</table>\n<h2>Every run</h2>\n<table>\n<tr>";
  for (const SweepAxis& a : d.grid) o += "<th class=l>" + html_escape(a.path) + "</th>";
  o += "<th>seed</th><th>status</th><th>run</th>";
  for (const std::string& k : d.keys) o += "<th>" + html_escape(k) + "</th>";
  o += "<th>wall (s)</th><th class=l>message</th></tr>\n";
  for (const SweepRun& run : r.runs) {
    o += "<tr>";
    for (size_t a = 0; a < d.grid.size(); ++a)
      o += "<td class=l>" + html_escape(d.grid[a].values[run.point[a]]) + "</td>";
    const std::string st = status_of(run);
    o += fmt::format("<td>{}</td><td>{}</td><td><code>{}</code></td>", run.seed,
                     st == "completed" ? st : "<span class=failed>" + st + "</span>",
                     html_escape(run.result.key));
    for (const std::string& k : d.keys) {
      const auto v = run.result.get(k);
      o += "<td>" + (v ? fmt::format("{:.5g}", *v) : std::string("&ndash;")) + "</td>";
    }
    o += fmt::format("<td>{:.3g}</td><td class=l>{}{}</td></tr>\n", run.result.wall_seconds,
                     html_escape(run.result.message), run.result.reused ? " (reused)" : "");
  }
  o += "</table>\n<p>Raw data: <code>results.csv</code>, <code>points.csv</code>, "
       "<code>study.json</code>; each run's case and outputs in <code>runs/KEY/</code>.</p>\n";
  return o + html_tail();
}

}  // namespace

std::string write_sweep_outputs(const SweepResults& r, const std::string& out, bool figures) {
  fs::create_directories(out);
  write_file_atomic(out + "/results.csv", results_csv(r));
  write_file_atomic(out + "/points.csv", points_csv(r));
  write_file_atomic(out + "/study.json", sweep_json(r));
  ReportFiles rf;
  if (figures) {
    rf = draw_figures(out, "plot_sweep.py");
    if (!rf.figures)
      std::fprintf(stderr, "sandglass study: figures not drawn: %s\n", rf.figure_message.c_str());
  } else {
    rf.figure_message = "figures not drawn (not asked for)";
  }
  write_file_atomic(out + "/report.html", html(r, out, rf));
  // the table printed at the end
  const SweepDef& d = r.def;
  std::string t = fmt::format("sweep {}: {} points x {} seed(s), {} runs ({} made, {} reused)\n",
                              d.name, r.points.size(), d.seeds, r.runs.size(), r.runs_made,
                              r.runs_reused);
  if (r.runs_reanalysed > 0) t += fmt::format("  {} reused runs re-analysed\n", r.runs_reanalysed);
  if (r.runs_stale > 0)
    t += fmt::format(
        "  warning: {} reused runs carry results of an older analysis and no final state to "
        "re-analyse; delete their OUT/runs/KEY folders to rerun them\n",
        r.runs_stale);
  for (const SweepPoint& p : r.points) {
    std::string line;
    for (size_t a = 0; a < d.grid.size(); ++a)
      line += (a ? ", " : "  ") + d.grid[a].path + "=" + d.grid[a].values[p.point[a]];
    line += ":";
    for (size_t k = 0; k < d.keys.size(); ++k) {
      const KeyStats& s = p.stats[k];
      line += s.n > 0 ? fmt::format(" {} {:.4g} +- {:.2g} (n {})", d.keys[k], s.mean, s.stderr_, s.n)
                      : fmt::format(" {} -", d.keys[k]);
    }
    if (p.jammed) line += fmt::format(" [{} jammed]", p.jammed);
    if (p.failed) line += fmt::format(" [{} failed]", p.failed);
    t += line + "\n";
  }
  t += "report: " + out + "/report.html\n";
  return t;
}

}  // namespace sg::study
