#include "sandglass/study/study_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sandglass/core/error.hpp"
#include "sandglass/io/units.hpp"
#include "sandglass/study/default_study.hpp"

namespace sg::study {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& why) const {
    throw InputError(file_, at.IsDefined() ? at.Mark().line + 1 : 0, key, why);
  }
  static std::string join(const std::string& p, const std::string& k) {
    return p.empty() ? k : p + "." + k;
  }
  void keys(const YAML::Node& n, const std::string& path,
            std::initializer_list<const char*> allowed) const {
    if (!n.IsDefined() || !n.IsMap())
      fail(n, path.empty() ? "(top level)" : path, "expected a mapping of keys");
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) fail(kv.first, path, "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) fail(kv.first, join(path, k), "key given twice");
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; })) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(kv.first, join(path, k), "unknown key (allowed here: " + list + ")");
      }
    }
  }
  double number(const YAML::Node& v, const std::string& key, Dim dim = Dim::none) const {
    if (!v.IsDefined() || !v.IsScalar())
      fail(v, key, std::string("expected one value of ") + dim_name(dim));
    std::string why;
    const auto q = parse_quantity(v.Scalar(), dim, why);
    if (!q) fail(v, key, why);
    return *q;
  }
  int integer(const YAML::Node& v, const std::string& key, int lo, int hi) const {
    try {
      if (v.IsScalar()) {
        const int k = v.as<int>();
        if (k >= lo && k <= hi) return k;
      }
    } catch (const YAML::Exception&) {
    }
    fail(v, key,
         "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  std::string text(const YAML::Node& v, const std::string& key) const {
    if (!v.IsDefined() || !v.IsScalar()) fail(v, key, "expected a text value");
    return v.Scalar();
  }
  bool flag(const YAML::Node& v, const std::string& key) const {
    if (v.IsScalar()) {
      const std::string s = v.Scalar();
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    fail(v, key, "expected true or false");
  }
  std::vector<double> numbers(const YAML::Node& v, const std::string& key) const {
    if (!v.IsSequence() || v.size() == 0) fail(v, key, "expected a list of numbers");
    std::vector<double> out;
    for (const auto& e : v) out.push_back(number(e, key));
    return out;
  }
  // [[G, value, uncertainty], ...] or [{g:, value:, uncertainty:}, ...]
  std::vector<TargetPoint> points(const YAML::Node& v, const std::string& key) const {
    if (!v.IsSequence() || v.size() == 0)
      fail(v, key, "expected a list of [G, value, uncertainty] points");
    std::vector<TargetPoint> out;
    for (const auto& e : v) {
      TargetPoint p;
      if (e.IsSequence() && (e.size() == 2 || e.size() == 3)) {
        p.g = number(e[0], key);
        p.value = number(e[1], key);
        if (e.size() == 3) p.uncertainty = number(e[2], key);
      } else if (e.IsMap()) {
        keys(e, key, {"g", "value", "uncertainty"});
        p.g = number(e["g"], key + ".g");
        p.value = number(e["value"], key + ".value");
        if (e["uncertainty"]) p.uncertainty = number(e["uncertainty"], key + ".uncertainty");
      } else {
        fail(e, key, "expected [G, value, uncertainty] or {g:, value:, uncertainty:}");
      }
      if (!(p.g > 0.0)) fail(e, key, "G must be > 0");
      if (p.uncertainty < 0.0) fail(e, key, "uncertainty must be >= 0");
      out.push_back(p);
    }
    return out;
  }
  const std::string& file() const { return file_; }
  static int line_of(const YAML::Node& n) { return n.IsDefined() ? n.Mark().line + 1 : 0; }

 private:
  std::string file_;
};

bool valid_path(const std::string& p) {
  return valid_set_path(p);
}
std::string emit_value(const YAML::Node& v) {
  return yaml_value_text(v);
}

StudyDef parse(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  const Reader rd(file);
  StudyDef d;
  d.file = file;
  d.base_dir = base_dir;
  rd.keys(root, "",
          {"kind", "name", "case", "set", "levels", "level_key", "seed_key", "seed", "sweep",
           "targets", "calibration", "force", "validation", "centrifuge", "reductions", "jam",
           "convergence", "laws", "static"});
  d.lines["(top level)"] = std::max(1, Reader::line_of(root));
  if (root["name"]) d.name = rd.text(root["name"], "name");
  if (root["case"]) {
    d.case_path = rd.text(root["case"], "case");
    d.lines["case"] = Reader::line_of(root["case"]);
  }
  if (const YAML::Node s = root["set"]; s && !s.IsMap())
    rd.fail(s, "set", "expected a mapping of --set paths to values");
  if (root["levels"]) {
    d.levels = rd.numbers(root["levels"], "levels");
    for (double g : d.levels)
      if (!(g > 0.0)) rd.fail(root["levels"], "levels", "every level must be > 0 (in G)");
  }
  if (root["level_key"]) {
    d.level_key = rd.text(root["level_key"], "level_key");
    d.lines["level_key"] = Reader::line_of(root["level_key"]);
  }
  if (root["seed_key"]) {
    d.seed_key = rd.text(root["seed_key"], "seed_key");
    d.lines["seed_key"] = Reader::line_of(root["seed_key"]);
  }
  if (root["seed"]) d.seed = rd.integer(root["seed"], "seed", 0, 1 << 30);
  if (const YAML::Node s = root["sweep"]) {
    rd.keys(s, "sweep", {"seeds"});
    if (s["seeds"]) d.sweep_seeds = rd.integer(s["seeds"], "sweep.seeds", 1, 100);
  }
  if (const YAML::Node t = root["targets"]) {
    rd.keys(t, "targets", {"law", "points", "angle_of_repose", "scale", "scale_reason", "mode"});
    if (t["mode"]) {
      const std::string m = rd.text(t["mode"], "targets.mode");
      if (m != "absolute" && m != "ratio")
        rd.fail(t["mode"], "targets.mode", "must be 'absolute' or 'ratio', got '" + m + "'");
      d.ratio_targets = m == "ratio";
    }
    if (const YAML::Node l = t["law"]) {
      rd.keys(l, "targets.law", {"alpha", "beta"});
      if (l["alpha"]) d.alpha = rd.number(l["alpha"], "targets.law.alpha");
      if (l["beta"]) d.beta = rd.number(l["beta"], "targets.law.beta");
      if (!(d.alpha > 0.0)) rd.fail(l["alpha"], "targets.law.alpha", "must be > 0 (g/s)");
    }
    if (t["points"]) {
      if (t["law"]) rd.fail(t["points"], "targets.points", "give either law or points, not both");
      d.rate_points = rd.points(t["points"], "targets.points");
    }
    if (t["angle_of_repose"])
      d.aor_points = rd.points(t["angle_of_repose"], "targets.angle_of_repose");
    if (t["scale"]) {
      d.target_scale = rd.number(t["scale"], "targets.scale");
      if (!(d.target_scale > 0.0)) rd.fail(t["scale"], "targets.scale", "must be > 0");
    }
    if (t["scale_reason"])
      d.target_scale_reason = rd.text(t["scale_reason"], "targets.scale_reason");
  }
  if (const YAML::Node c = root["calibration"]) {
    if (!c.IsSequence()) rd.fail(c, "calibration", "expected a list of stages (or [] for none)");
    d.stages.clear();
    for (size_t k = 0; k < c.size(); ++k) {
      const YAML::Node s = c[k];
      const std::string p = "calibration[" + std::to_string(k) + "]";
      rd.keys(s, p,
              {"parameter", "range", "match", "tolerance", "max_runs", "replicates", "max_seeds",
               "log"});
      CalibrationStage st;
      if (s["parameter"]) {
        st.parameter = rd.text(s["parameter"], p + ".parameter");
        d.lines[p + ".parameter"] = Reader::line_of(s["parameter"]);
      }
      if (!valid_path(st.parameter))
        rd.fail(s["parameter"], p + ".parameter", "expected a --set path like a.b[0].c");
      if (s["range"]) {
        const auto r = rd.numbers(s["range"], p + ".range");
        if (r.size() != 2 || !(r[0] < r[1]))
          rd.fail(s["range"], p + ".range", "expected [low, high] with low < high");
        st.lo = r[0];
        st.hi = r[1];
      }
      if (s["match"]) st.match = rd.text(s["match"], p + ".match");
      if (s["tolerance"]) {
        st.tolerance = rd.number(s["tolerance"], p + ".tolerance");
        if (!(st.tolerance > 0.0 && st.tolerance < 1.0))
          rd.fail(s["tolerance"], p + ".tolerance", "must be in (0, 1) (relative to the target)");
      }
      if (s["max_runs"]) st.max_runs = rd.integer(s["max_runs"], p + ".max_runs", 2, 1000);
      if (s["replicates"]) st.replicates = rd.integer(s["replicates"], p + ".replicates", 1, 100);
      if (s["max_seeds"]) st.max_seeds = rd.integer(s["max_seeds"], p + ".max_seeds", 1, 100);
      if (s["log"]) st.log_space = rd.flag(s["log"], p + ".log");
      if (st.log_space && !(st.lo > 0.0))
        rd.fail(s["range"], p + ".range", "a log-space search needs low > 0 (or log: false)");
      d.stages.push_back(st);
    }
  }
  if (const YAML::Node f = root["force"]) {
    rd.keys(f, "force", {"density", "diameter"});
    if (f["density"]) d.density = rd.number(f["density"], "force.density", Dim::density);
    if (f["diameter"]) d.diameter = rd.number(f["diameter"], "force.diameter", Dim::length);
    if (!(d.density > 0.0 && d.diameter > 0.0))
      rd.fail(f, "force", "density and diameter must be > 0");
  }
  if (root["validation"]) d.validation = rd.flag(root["validation"], "validation");
  if (const YAML::Node c = root["centrifuge"]) {
    if (c.IsScalar()) {
      d.centrifuge = rd.flag(c, "centrifuge");
    } else {
      rd.keys(c, "centrifuge", {"level", "radius", "mode_key", "radius_key"});
      if (c["level"]) d.centrifuge_level = rd.number(c["level"], "centrifuge.level");
      if (c["radius"])
        d.centrifuge_radius = rd.number(c["radius"], "centrifuge.radius", Dim::length);
      if (c["mode_key"]) {
        d.mode_key = rd.text(c["mode_key"], "centrifuge.mode_key");
        d.lines["centrifuge.mode_key"] = Reader::line_of(c["mode_key"]);
      }
      if (c["radius_key"]) {
        d.radius_key = rd.text(c["radius_key"], "centrifuge.radius_key");
        d.lines["centrifuge.radius_key"] = Reader::line_of(c["radius_key"]);
      }
      if (!(d.centrifuge_level > 0.0 && d.centrifuge_radius > 0.0))
        rd.fail(c, "centrifuge", "level and radius must be > 0");
    }
  }
  if (d.ratio_targets) {
    const bool has1 = std::any_of(d.levels.begin(), d.levels.end(),
                                  [](double g) { return std::fabs(g - 1.0) <= 1e-9; });
    if (!has1)
      rd.fail(root["targets"]["mode"], "targets.mode",
              "ratio targets need a level at 1 G (the anchor: it keeps the case's own values)");
    if (!d.rate_points.empty() && !std::isfinite(d.target_rate(1.0)))
      rd.fail(root["targets"]["points"], "targets.points",
              "ratio targets need a point at G = 1 (the ratios are to it)");
  }
  if (const YAML::Node j = root["jam"]) {
    if (j.IsScalar() && j.Scalar() == "none") {
      d.jam_key.clear();
    } else {
      rd.keys(j, "jam", {"key", "below"});
      if (j["key"]) d.jam_key = rd.text(j["key"], "jam.key");
      if (j["below"]) d.jam_below = rd.number(j["below"], "jam.below");
    }
  }
  if (const YAML::Node r = root["reductions"]) {
    if (!r.IsSequence()) rd.fail(r, "reductions", "expected a list of sentences");
    for (const auto& e : r) d.reductions.push_back(rd.text(e, "reductions"));
  }
  if (const YAML::Node l = root["laws"]) {
    if (!l.IsSequence() || l.size() == 0) rd.fail(l, "laws", "expected a list of candidate laws");
    for (size_t i = 0; i < l.size(); ++i) {
      const YAML::Node e = l[i];
      const std::string p = "laws[" + std::to_string(i) + "]";
      rd.keys(e, p, {"name", "adhesion", "parameter", "values", "seeds", "block"});
      LawDef law;
      law.name = e["name"] ? rd.text(e["name"], p + ".name") : "law " + std::to_string(i + 1);
      if (!e["adhesion"] || !e["adhesion"].IsMap() || !e["adhesion"]["model"])
        rd.fail(e["adhesion"].IsDefined() ? e["adhesion"] : e, p + ".adhesion",
                "expected the law's adhesion block, a mapping with its model");
      law.parameter = rd.text(e["parameter"], p + ".parameter");
      if (law.parameter == "model" || !valid_path(law.parameter) ||
          law.parameter.find_first_of(".[") != std::string::npos)
        rd.fail(e["parameter"], p + ".parameter",
                "expected one key of the adhesion block (e.g. fraction, coefficient, b)");
      if (e["adhesion"][law.parameter])
        rd.fail(e["adhesion"][law.parameter], p + ".adhesion." + law.parameter,
                "the free parameter takes its values from `values`: leave it out of the block");
      law.adhesion = emit_value(e["adhesion"]);
      law.values = rd.numbers(e["values"], p + ".values");
      for (size_t k = 1; k < law.values.size(); ++k)
        if (!(law.values[k] > law.values[k - 1]))
          rd.fail(e["values"], p + ".values", "expected values in ascending order");
      if (law.values.size() < 3)
        rd.fail(e["values"], p + ".values",
                "expected at least 3 values (a minimum of chi^2 inside the grid needs a value "
                "on each side of it)");
      if (e["seeds"]) law.seeds = rd.integer(e["seeds"], p + ".seeds", 2, 100);
      if (e["block"]) {
        law.block = rd.text(e["block"], p + ".block");
        if (!valid_path(law.block)) rd.fail(e["block"], p + ".block", "not a --set path");
      }
      d.lines[p + ".adhesion"] = Reader::line_of(e["adhesion"]);
      d.laws.push_back(law);
    }
  }
  if (const YAML::Node l = root["static"]) {
    if (!l.IsSequence() || l.size() == 0)
      rd.fail(l, "static", "expected a list of static tests (name, case, key)");
    for (size_t i = 0; i < l.size(); ++i) {
      const YAML::Node e = l[i];
      const std::string p = "static[" + std::to_string(i) + "]";
      rd.keys(e, p, {"name", "case", "key", "reference", "block"});
      StaticTest t;
      t.key = rd.text(e["key"], p + ".key");
      t.name = e["name"] ? rd.text(e["name"], p + ".name") : t.key;
      const std::filesystem::path c(rd.text(e["case"], p + ".case"));
      t.case_path =
          (c.is_absolute() ? c : std::filesystem::path(base_dir) / c).lexically_normal().string();
      if (!std::filesystem::is_regular_file(t.case_path))
        rd.fail(e["case"], p + ".case", "no such file: " + t.case_path);
      if (e["reference"]) t.reference = rd.number(e["reference"], p + ".reference");
      if (e["block"]) {
        t.block = rd.text(e["block"], p + ".block");
        if (!valid_path(t.block)) rd.fail(e["block"], p + ".block", "not a --set path");
      }
      d.lines[p + ".case"] = Reader::line_of(e["case"]);
      d.lines[p + ".key"] = Reader::line_of(e["key"]);
      d.statics.push_back(t);
    }
  }
  if (const YAML::Node c = root["convergence"]) {
    const std::filesystem::path p(rd.text(c, "convergence"));
    d.convergence_path =
        (p.is_absolute() ? p : std::filesystem::path(base_dir) / p).lexically_normal().string();
    std::ifstream in(d.convergence_path);
    if (in) {
      std::stringstream ss;
      ss << in.rdbuf();
      d.convergence_text = ss.str();
    } else if (file == kBuiltInStudyName) {
      d.convergence_text = kDefaultConvergenceJson;  // the copy compiled in with the study
    } else {
      rd.fail(c, "convergence",
              "no such file: " + d.convergence_path +
                  " (the convergence.json that scripts/convergence.py writes)");
    }
    try {
      const YAML::Node j = YAML::Load(d.convergence_text);  // JSON is YAML
      if (!j.IsMap() || !j["adhesions"] || !j["adhesions"].IsSequence())
        rd.fail(c, "convergence",
                d.convergence_path + ": no `adhesions` list (not a convergence.json)");
    } catch (const YAML::Exception& e) {
      rd.fail(c, "convergence", d.convergence_path + ": not JSON (" + e.what() + ")");
    }
  }
  return d;
}

}  // namespace

bool valid_set_path(const std::string& p) {
  if (p.empty()) return false;
  for (char ch : p)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '[' ||
          ch == ']'))
      return false;
  return true;
}

std::string yaml_value_text(const YAML::Node& v) {
  if (v.IsScalar()) return v.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << v;
  return e.c_str();
}

double StudyDef::target_rate(double G) const {
  if (rate_points.empty()) return target_scale * alpha * std::pow(G, beta + 0.5);
  for (const TargetPoint& p : rate_points)
    if (std::fabs(p.g - G) <= 1e-9 * std::max(1.0, G)) return target_scale * p.value;
  return std::nan("");
}

double StudyDef::target_ratio(double G) const {
  const double v1 = target_rate(1.0);
  return target_rate(G) / v1;
}

double StudyDef::target_rate_uncertainty(double G) const {
  for (const TargetPoint& p : rate_points)
    if (std::fabs(p.g - G) <= 1e-9 * std::max(1.0, G)) return target_scale * p.uncertainty;
  return 0.0;
}

StudyDef load_study_text(const std::string& text, const std::string& name,
                         const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line + 1, "(yaml)", e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  StudyDef d = parse(root, name, base_dir);
  if (const YAML::Node s = root["set"]) {
    std::set<std::string> seen;
    for (const auto& kv : s) {
      if (!kv.first.IsScalar()) Reader(name).fail(kv.first, "set", "a key must be a plain path");
      const std::string p = kv.first.Scalar();
      if (!seen.insert(p).second) Reader(name).fail(kv.first, "set." + p, "key given twice");
      if (!valid_path(p))
        Reader(name).fail(kv.first, "set." + p, "expected a --set path like a.b[0].c");
      d.set.push_back({p, emit_value(kv.second)});
      d.lines["set." + p] = Reader::line_of(kv.first);
    }
  }
  return d;
}

InputError restate_override(const std::string& file, const std::map<std::string, int>& lines,
                            const std::vector<std::pair<std::string, std::string>>& named,
                            const InputError& e) {
  const std::string tag = "--set ";
  if (e.file().rfind(tag, 0) != 0) return e;
  const std::string path = e.file().substr(tag.size());
  for (const auto& [key, p] : named) {
    if (p != path) continue;
    const auto at = lines.find(key);
    if (at == lines.end()) return e;  // a default: the engine's own message names the path
    // the engine's key (the path, or the part of it that failed) unless the study key shows it
    const bool shown = key.size() > e.key().size() &&
                       key.compare(key.size() - e.key().size(), e.key().size(), e.key()) == 0 &&
                       key[key.size() - e.key().size() - 1] == '.';
    return InputError(file, at->second, key, shown ? e.reason() : e.key() + ": " + e.reason());
  }
  return e;
}

InputError in_study_terms(const StudyDef& d, const InputError& e) {
  // the study's keys that name --set paths, in the order a run applies them
  std::vector<std::pair<std::string, std::string>> named;  // study key, path
  for (const Override& o : d.set) named.emplace_back("set." + o.path, o.path);
  named.emplace_back("level_key", d.level_key);
  named.emplace_back("seed_key", d.seed_key);
  for (size_t k = 0; k < d.stages.size(); ++k)
    named.emplace_back("calibration[" + std::to_string(k) + "].parameter", d.stages[k].parameter);
  if (d.centrifuge) {
    named.emplace_back("centrifuge.mode_key", d.mode_key);
    named.emplace_back("centrifuge.radius_key", d.radius_key);
  }
  for (size_t k = 0; k < d.laws.size(); ++k)
    named.emplace_back("laws[" + std::to_string(k) + "].adhesion", d.laws[k].block);
  return restate_override(d.file, d.lines, named, e);
}

StudyDef load_study_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "(file)", "cannot open the study file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::filesystem::path p(path);
  return load_study_text(ss.str(), path, p.parent_path().empty() ? "." : p.parent_path().string());
}

const std::string& default_study_text() {
  static const std::string t = kDefaultStudyYaml;
  return t;
}
const std::string& default_study_case_text() {
  static const std::string t = kDefaultStudyCaseYaml;
  return t;
}

}  // namespace sg::study
