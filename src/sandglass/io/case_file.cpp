#include "sandglass/io/case_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "sandglass/core/error.hpp"
#include "sandglass/io/case_sections.hpp"
#include "sandglass/io/default_case.hpp"

namespace sg {
namespace {

using namespace caseio;

// Lines of the sections that later checks (the start-overlap check of the run) point at.
CaseLines locate_sections(const YAML::Node& root) {
  CaseLines l;
  auto line = [&](const char* key) {
    return root[key].IsDefined() ? root[key].Mark().line + 1 : 0;
  };
  l.particles = line("particles");
  l.fill = line("fill");
  l.walls = line("walls");
  l.insert = line("insert");
  return l;
}

}  // namespace

namespace caseio {

CaseReading read_case_model(const Reader& rd, const YAML::Node& root, const std::string& file,
                            const std::string& base_dir, int64_t max_particles) {
  CaseReading r;
  Case& c = r.c;
  c.file = file;
  c.base_dir = base_dir;
  Model& model = c.model;
  if (!is_map(root)) rd.fail(root, "(top level)", "a case file is a mapping of keys");
  rd.check_keys(root, "",
                {"time", "gravity", "materials", "interactions", "particles", "fill", "walls",
                 "output", "domain", "neighbor", "guards", "checkpoint", "frame", "insert",
                 "phases", "probes", "analysis"});

  read_materials(rd, root, model);
  model.gravity = rd.vec3_or(root, "", "gravity", Dim::acceleration, {0.0, 0.0, -kG0});
  read_frame(rd, root, model);
  std::vector<YAML::Node> inter_nodes;
  const std::vector<InteractionDef> inter = read_interactions(rd, root, model, inter_nodes);
  resolve_interactions(model, inter);
  read_particles(rd, root, c, max_particles, r.fills);
  const Particles& p = c.state.particles;
  int64_t planned = static_cast<int64_t>(p.size());
  for (const insert::LatticeFill& f : r.fills)
    planned += f.count;
  r.inserts = read_inserts(rd, root, model, r.insert_nodes, max_particles - planned);
  // the time step and the interactions see every size and material the run will hold
  r.sizes = p;
  for (const insert::LatticeFill& f : r.fills)
    for (double radius : f.radii) r.sizes.add(f.material, radius, f.density, {}, {}, {});
  for (const insert::InsertSpec& s : r.inserts)
    for (size_t k = 0; k < s.sizes.diameters.size(); ++k)
      r.sizes.add(s.material, 0.5 * s.diameter(k), s.density, {}, {}, {});
  read_time(rd, root, model, r.sizes);
  read_phases(rd, root, c);
  read_walls(rd, root, model, r.wall_nodes, base_dir, c.phases);
  return r;
}

Case read_case_settings(const Reader& rd, const YAML::Node& root, CaseReading&& reading) {
  Case c = std::move(reading.c);
  Model& model = c.model;
  const Particles& p = c.state.particles;
  const Particles& sizes = reading.sizes;
  const std::vector<YAML::Node>& wall_nodes = reading.wall_nodes;
  read_probes(rd, root, c);
  link_phase_probes(rd, root, c);

  // every material pair that can touch needs an interaction
  std::set<int> used_p(sizes.material.begin(), sizes.material.end());
  for (int a : used_p) {
    for (int b : used_p)
      if (!model.has_interaction(a, b))
        rd.fail(root["interactions"], "interactions",
                "no interaction for particle materials [" + model.materials[a].name + ", " +
                    model.materials[b].name + "]");
    for (size_t w = 0; w < model.walls.size(); ++w)
      if (!model.has_interaction(a, model.walls[w].material))
        rd.fail(wall_nodes[w], "walls[" + std::to_string(w) + "].material",
                "no interaction for particle material '" + model.materials[a].name +
                    "' with wall material '" + model.materials[model.walls[w].material].name + "'");
  }

  read_limits(rd, root, model, p);
  // a default skin that also fits the particles poured later
  if (!is_map(root["neighbor"]) || !root["neighbor"]["skin"].IsDefined())
    for (double r : sizes.radius) model.skin = std::max(model.skin, 0.4 * r);
  if (model.periodic.any) {
    // the neighbour search wraps whole cells (neighbor/neighbor_list.cpp): the period must hold
    // kMinPeriodCells cells of its edge, sized by the largest particle the run will hold
    double r_max = 0.0;
    for (double r : sizes.radius) r_max = std::max(r_max, r);
    const double h = 2.0 * r_max + model.max_adhesion_distance + model.skin;
    const PeriodicBox& b = model.periodic;
    const double L[3] = {b.L.x, b.L.y, b.L.z};
    for (int a = 0; a < 3; ++a)
      if (b.axis[a] && std::floor(L[a] / h) < kMinPeriodCells)
        rd.fail(root["domain"]["periodic"], "domain.periodic",
                std::string("the period along ") + "xyz"[a] + " (" + fmt_num(L[a]) +
                    " m) is shorter than " + std::to_string(kMinPeriodCells) +
                    " neighbour cells of 2 x largest radius + adhesion distance + skin = " +
                    fmt_num(h) + " m; make it at least " + fmt_num(kMinPeriodCells * h) + " m");
  }
  read_output(rd, root, c);
  c.output.probes_csv = !c.probes.empty();
  for (probe::ProbeDef& d : c.probes)
    if (d.interval <= 0.0) d.interval = c.output.interval;
  if (root["analysis"].IsDefined()) c.analysis = root["analysis"];
  c.lines = locate_sections(root);
  return c;
}

}  // namespace caseio

std::string emit_case_yaml(const YAML::Node& root) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << root;
  std::string s = out.c_str();
  if (s.empty() || s.back() != '\n') s += '\n';
  return s;
}

YAML::Node load_yaml(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line + 1, "(syntax)", e.msg);
  }
  // A stream of documents (what `sandglass expand` prints for a multi-run scenario): running only
  // the first would quietly drop the rest. Counted from the text, not by YAML::LoadAll, which can
  // loop on malformed bytes after the first document (found by fuzz/case_file_fuzz): a document
  // starts at a "---" at a line's start once anything came before it, or at content after "...".
  int docs = 1, second = 0, line = 0;
  bool started = false, ended = false;
  for (size_t at = 0; at <= text.size();) {
    ++line;
    const size_t nl = std::min(text.find('\n', at), text.size());
    std::string_view l(text.data() + at, nl - at);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    const auto marker = [&](std::string_view m) {
      return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t');
    };
    const size_t first = l.find_first_not_of(" \t");
    const bool blank = first == std::string_view::npos || l[first] == '#';
    if (marker("---") || (ended && !blank)) {
      if (started) {
        ++docs;
        if (second == 0) second = line;
      }
      started = true;
      ended = false;
    } else if (marker("...")) {
      ended = true;
    } else if (!blank && !(l[0] == '%' && !started)) {
      started = true;
    }
    if (nl >= text.size()) break;
    at = nl + 1;
  }
  if (docs > 1)
    throw InputError(name, second, "(file)",
                     fmt::format("a case file is one YAML document; this one holds {} (the "
                                 "sub-cases `sandglass expand` prints for a multi-run scenario): "
                                 "run the scenario's own case file, or each sub-case from a file "
                                 "of its own",
                                 docs));
  return root;
}

CaseTree read_case_tree(const std::string& text, const std::string& name,
                        const std::vector<Override>& overrides) {
  YAML::Node root = load_yaml(text, name);
  std::vector<OverrideOrigin> origins;
  if (!overrides.empty()) {
    if (!is_map(root)) Reader(name).fail(root, "(top level)", "a case file is a mapping of keys");
    origins = apply_overrides(root, overrides);
  }
  return CaseTree{root, Reader(name, std::move(origins))};
}

std::string read_case_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "(file)", "cannot open the case file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string case_folder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

std::string results_directory(const std::string& directory, const std::string& base_dir) {
  const std::filesystem::path d(directory);
  return d.is_absolute() ? d.string() : (std::filesystem::path(base_dir) / d).string();
}

const std::string& default_case_text() {
  static const std::string text = kDefaultCaseYaml;
  return text;
}

}  // namespace sg
