#include "sandglass/run/load_case.hpp"

#include "sandglass/insert/insert.hpp"
#include "sandglass/insert/lattice.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg {
namespace {

using caseio::Reader;

// The t = 0 insert blocks placed and the others made pours (insert/); a block that found no room
// is refused at its mass or count.
void place_inserts(const Reader& rd, caseio::CaseReading& r) {
  Case& c = r.c;
  insert::StartPlacement s = insert::place_start_blocks(c.model, r.inserts, c.state);
  if (s.full >= 0) {
    const insert::InsertSpec& spec = r.inserts[s.full];
    const insert::Placed& got = s.placed.back();
    const YAML::Node e = r.insert_nodes[s.full];
    const bool by_mass = spec.count < 0;
    rd.fail(by_mass ? e["mass"] : e["count"], spec.key + (by_mass ? ".mass" : ".count"),
            "the regions took only " + std::to_string(got.count) + " of " +
                std::to_string(s.wanted) + " particles (" + caseio::fmt_num(1e3 * got.mass) +
                " g, solid fraction " + caseio::fmt_num(got.mass / spec.density / s.region_volume) +
                " of the regions' volume) before a particle found no room in " +
                std::to_string(insert::kMaxAttempts) +
                " random tries; enlarge the regions or insert less");
  }
  c.pours = std::move(s.pours);
  c.inserted = std::move(s.placed);
}

// A plain case's tree read into a Case (no text kept).
Case read_plain(const Reader& rd, const YAML::Node& root, const std::string& name,
                const std::string& base_dir, int64_t max_particles) {
  caseio::CaseReading r = caseio::read_case_model(rd, root, name, base_dir, max_particles);
  for (const insert::LatticeFill& f : r.fills) insert::place_lattice(f, r.c.state.particles);
  place_inserts(rd, r);
  Case c = caseio::read_case_settings(rd, root, std::move(r));
  scenario::check_analysis(rd, root);
  return c;
}

// The case tree after overrides and scenario expansion, with the reader that names their origin.
struct Prepared {
  CaseTree tree;
  bool changed = false;  // overrides or a scenario: the text to keep is the emitted tree
};

Prepared prepare(const std::string& text, const std::string& name,
                 const std::vector<Override>& overrides) {
  Prepared p{read_case_tree(text, name, overrides), !overrides.empty()};
  if (caseio::is_map(p.tree.root) && p.tree.root["scenario"].IsDefined()) {
    scenario::expand_scenario(p.tree.rd, p.tree.root);
    p.changed = true;
  }
  return p;
}

}  // namespace

Case load_case_text(const std::string& text, const std::string& name, const std::string& base_dir,
                    const std::vector<Override>& overrides, int64_t max_particles) {
  Prepared p = prepare(text, name, overrides);
  Case c = read_plain(p.tree.rd, p.tree.root, name, base_dir, max_particles);
  c.text = p.changed ? emit_case_yaml(p.tree.root) : text;
  return c;
}

Case load_case_text(const std::string& text, const std::string& name, const std::string& base_dir,
                    int64_t max_particles) {
  return load_case_text(text, name, base_dir, std::vector<Override>{}, max_particles);
}

Case load_case_tree(const Reader& rd, const YAML::Node& root, const std::string& name,
                    const std::string& base_dir) {
  if (caseio::is_map(root) && root["scenario"].IsDefined())
    rd.fail(root["scenario"], "scenario", "a sub-case of a multi-run scenario is a plain case");
  Case c = read_plain(rd, root, name, base_dir, kMaxParticles);
  c.text = emit_case_yaml(root);
  return c;
}

Case load_case_file(const std::string& path, const std::vector<Override>& overrides) {
  return load_case_text(read_case_text(path), path, case_folder(path), overrides);
}

std::string expand_case_text(const std::string& text, const std::string& name,
                             const std::string& base_dir, const std::vector<Override>& overrides) {
  Prepared p = prepare(text, name, overrides);
  read_plain(p.tree.rd, p.tree.root, name, base_dir, kMaxParticles);  // every key checked
  return emit_case_yaml(p.tree.root);
}

std::string expand_case_file(const std::string& path, const std::vector<Override>& overrides) {
  return expand_case_text(read_case_text(path), path, case_folder(path), overrides);
}

}  // namespace sg
