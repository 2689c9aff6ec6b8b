#pragma once
// The case file's sections, one reader per section (internal to io/; case_file.cpp calls them in
// order). Each throws InputError naming file, line, key and reason.
#include <string>
#include <vector>

#include "sandglass/insert/lattice.hpp"
#include "sandglass/io/case_file.hpp"
#include "sandglass/io/yaml_reader.hpp"

namespace sg::caseio {

// Index of the material called name, or an error listing the defined ones.
int material_index(const Reader& rd, const Model& m, const YAML::Node& at, const std::string& key,
                   const std::string& name);

void read_materials(const Reader& rd, const YAML::Node& root, Model& model);  // materials
std::vector<InteractionDef> read_interactions(const Reader& rd,
                                              const YAML::Node& root,  // interactions
                                              const Model& model, std::vector<YAML::Node>& nodes);
// particles (placed) and fill blocks (read into fills, placed by the caller)
void read_particles(const Reader& rd, const YAML::Node& root, Case& c, int64_t max_particles,
                    std::vector<insert::LatticeFill>& fills);
void read_time(const Reader& rd, const YAML::Node& root, Model& model, const Particles& p);
void read_walls(const Reader& rd, const YAML::Node& root, Model& model,
                std::vector<YAML::Node>& wall_nodes, const std::string& base_dir,
                const std::vector<phase::PhaseDef>& phases);
// phases (after time, before walls: motion segments may name a phase)
void read_phases(const Reader& rd, const YAML::Node& root, Case& c);
// probes (after walls and time; intervals default to output.interval, set in read_output)
void read_probes(const Reader& rd, const YAML::Node& root, Case& c);
// A region block ({type: box, min, max} or {type: cylinder, base, axis (default +z), radius,
// height}) of an insert block or a probe.
Region read_region(const Reader& rd, const YAML::Node& e, const std::string& path);
// after probes: the probes that phases wait for, and the values of their conditions
void link_phase_probes(const Reader& rd, const YAML::Node& root, Case& c);
// The latest time the run can reach: time.end, or with phases and no time.end the sum of the
// phases' bounds (duration, until time, max_duration); infinite when a phase has none.
double run_horizon(const Model& model, const std::vector<phase::PhaseDef>& phases);
void read_frame(const Reader& rd, const YAML::Node& root, Model& model);
// insert: read (after materials); placed by the caller of read_case_model (after the walls)
std::vector<insert::InsertSpec> read_inserts(const Reader& rd, const YAML::Node& root,
                                             const Model& model, std::vector<YAML::Node>& nodes,
                                             int64_t max_particles);
// neighbor, guards, domain (after particles and time)
void read_limits(const Reader& rd, const YAML::Node& root, Model& model, const Particles& p);
// output and checkpoint (after time)
void read_output(const Reader& rd, const YAML::Node& root, Case& c);

}  // namespace sg::caseio
