#include "sandglass/scenario/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sandglass/io/case_file.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/plot.hpp"

namespace sg::scenario {

using caseio::is_map;
using caseio::is_scalar;

const ScenarioType* find_type(const std::string& name) {
  for (const ScenarioType& t : scenario_types())
    if (name == t.name) return &t;
  return nullptr;
}

namespace {

std::string known_types(bool with_expand) {
  std::string list;
  for (const ScenarioType& t : scenario_types())
    if (with_expand ? t.expand != nullptr || t.multi_run != nullptr : t.analyze != nullptr)
      list += std::string(list.empty() ? "" : ", ") + t.name;
  return list.empty() ? "none yet" : list;
}

const ScenarioType& type_of(const caseio::Reader& rd, const YAML::Node& block,
                            const std::string& key, bool with_expand) {
  rd.expect_map(block, key);
  const std::string type = rd.text(block, key, "type");
  const ScenarioType* t = find_type(type);
  if (t && with_expand && t->multi_run)
    rd.fail(block["type"], key + ".type",
            "scenario type '" + type +
                "' runs several plain cases, one per sub-directory: `sandglass run`, `check` "
                "and `expand` take its file, but it is not one case (no --resume, export-walls "
                "or study); run a sub-case from `sandglass expand` instead");
  if (!t || (with_expand ? t->expand == nullptr : t->check_analysis == nullptr))
    rd.fail(block["type"], key + ".type",
            "unknown " + std::string(with_expand ? "scenario" : "analysis") + " type '" + type +
                "' (" + known_types(with_expand) + ")");
  return *t;
}

}  // namespace

void expand_scenario(const caseio::Reader& rd, YAML::Node& root) {
  const YAML::Node scen = root["scenario"];
  const ScenarioType& t = type_of(rd, scen, "scenario", true);
  t.expand(rd, root, scen);
  root.remove("scenario");
}

namespace {

// The interactions' adhesion blocks with a model, each with its --set path of coarse_grain.
template <class F>
void each_adhesion(const YAML::Node& root, F&& f) {
  const YAML::Node its = root["interactions"];
  if (!caseio::is_seq(its)) return;
  for (size_t q = 0; q < its.size(); ++q) {
    YAML::Node a = its[q]["adhesion"];
    if (!caseio::is_map(a) || !caseio::is_scalar(a["model"]) || a["model"].Scalar() == "none")
      continue;
    f(a, "interactions[" + std::to_string(q) + "].adhesion.coarse_grain");
  }
}

}  // namespace

void check_adhesion_coarse_grain(const caseio::Reader& rd, const YAML::Node& root, double k) {
  each_adhesion(root, [&](const YAML::Node& a, const std::string& path) {
    if (!a["coarse_grain"].IsDefined()) return;
    const double given = rd.scalar(a["coarse_grain"], path, sg::Dim::none);
    caseio::require(rd, std::fabs(given - k) <= 1e-12 * k, a["coarse_grain"], path,
                    "must be the scenario's coarse_grain (" + caseio::fmt_num(k) +
                        ") or left out: the scenario sets it");
  });
}

void coarse_grain_adhesion(const caseio::Reader& rd, YAML::Node& root, double k) {
  check_adhesion_coarse_grain(rd, root, k);
  each_adhesion(root, [&](YAML::Node a, const std::string&) {
    if (!a["coarse_grain"].IsDefined()) a["coarse_grain"] = number_node(k);
  });
}

void check_analysis(const caseio::Reader& rd, const YAML::Node& root) {
  const YAML::Node a = root["analysis"];
  if (!a.IsDefined()) return;
  const ScenarioType& t = type_of(rd, a, "analysis", false);
  rd.flag_or(a, "analysis", "plot", true);
  t.check_analysis(rd, a);
}

void run_analysis(const Case& c, const std::string& dir, RunSummary& s) {
  if (!c.analysis.IsDefined() || !c.analysis.IsMap()) return;
  const std::string type = c.analysis["type"].Scalar();
  const ScenarioType* t = find_type(type);
  if (!t || !t->analyze) return;  // refused when the case was read
  try {
    t->analyze(c.analysis, c, dir, s);
    s.results.emplace_back("analysis_version", static_cast<double>(t->analysis_version));
  } catch (const std::exception& e) {
    const std::string w = "analysis " + type + " failed: " + e.what();
    s.warnings.push_back(w);
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  }
}

YAML::Node number_node(double v) {
  return YAML::Node(fmt::format("{}", v));
}

YAML::Node vec3_node(Vec3 v) {
  return list_node({v.x, v.y, v.z});
}

YAML::Node list_node(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(number_node(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node flow_map() {
  YAML::Node n(YAML::NodeType::Map);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

void refuse_key(const caseio::Reader& rd, const YAML::Node& root, const char* key,
                const std::string& type, const std::string& why) {
  if (root[key].IsDefined())
    rd.fail(root[key], key, "not allowed with scenario type " + type + ": " + why);
}

void run_plot_script(const std::string& script, const std::string& dir, RunSummary& s,
                     const std::vector<std::string>& args) {
  const PlotOutcome p = run_plot(script, dir, args);  // run/plot.hpp
  if (p.drawn) return;
  const std::string w = "no plot from " + script + ": " + p.message;
  s.warnings.push_back(w);
  std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
}

Series read_probe(const std::string& dir, const std::string& name) {
  Series out;
  std::ifstream in(dir + "/probes.csv");
  if (!in) in.open(dir + "/probes.csv.part");
  if (!in) return out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const size_t a = line.find(',');
    if (a == std::string::npos) continue;
    const size_t b = line.find(',', a + 1);
    if (b == std::string::npos) continue;
    if (line.compare(a + 1, b - a - 1, name) != 0 || b - a - 1 != name.size()) continue;
    out.t.push_back(std::strtod(line.c_str(), nullptr));
    out.v.push_back(std::strtod(line.c_str() + b + 1, nullptr));
  }
  return out;
}

bool read_phase(const std::string& dir, const std::string& name, double& start, double& end) {
  std::ifstream in(dir + "/phases.csv");
  if (!in) in.open(dir + "/phases.csv.part");
  if (!in) return false;
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  std::string line;
  if (!std::getline(in, line)) return false;
  const std::vector<std::string> head = split(line);
  int c_name = -1, c_start = -1, c_end = -1;
  for (size_t k = 0; k < head.size(); ++k) {
    if (head[k] == "name" || (head[k] == "phase" && c_name < 0)) c_name = static_cast<int>(k);
    if (head[k] == "start_s" || head[k] == "start") c_start = static_cast<int>(k);
    if (head[k] == "end_s" || head[k] == "end") c_end = static_cast<int>(k);
  }
  if (c_name < 0 || c_start < 0 || c_end < 0) return false;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    const size_t need = static_cast<size_t>(std::max({c_name, c_start, c_end}));
    if (f.size() <= need || f[static_cast<size_t>(c_name)] != name) continue;
    start = std::strtod(f[static_cast<size_t>(c_start)].c_str(), nullptr);
    end = std::strtod(f[static_cast<size_t>(c_end)].c_str(), nullptr);
    return true;
  }
  return false;
}

}  // namespace sg::scenario
