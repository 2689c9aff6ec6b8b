#pragma once
// `--set PATH=VALUE` overrides of a case file's keys, applied to the YAML tree before a scenario
// is expanded and the case is parsed.
//
// PATH is dotted with list indices: `interactions[0].adhesion.fraction`, `gravity`,
// `scenario.g_level`, `walls[0].motion[0].end`. VALUE is YAML (a number, a "VALUE UNIT" string,
// a list `[0, 0, -1.62]`, a mapping `{model: none}`). A missing map key is created (with the maps
// on the way); an index out of range, a name step into a list, an index step into a mapping or a
// step through a scalar is an InputError naming `--set PATH`.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace sg {

struct Override {
  std::string path;   // as given, e.g. "interactions[0].adhesion.fraction"
  std::string value;  // YAML text
};

// "PATH=VALUE" -> Override (the first '=' splits); InputError naming `--set ARG` when malformed.
Override parse_override(const std::string& arg);

// Where an overriding value came from: the node put into the tree and its `--set PATH` label.
// Errors at this node (or anywhere inside it) name the label instead of a file line.
struct OverrideOrigin {
  std::string label;  // "--set PATH"
  YAML::Node value;
  std::vector<YAML::Node> made;  // keys and mappings the override created on its way
};

// Apply the overrides in order (a later one wins) to root, a mapping. Returns their origins.
std::vector<OverrideOrigin> apply_overrides(YAML::Node& root, const std::vector<Override>& list);

// The node at PATH (same syntax as --set) in root, read only; an undefined node where the path
// does not exist (a missing key, an index out of range, a step through a scalar). A malformed
// PATH is an InputError naming `--set PATH`.
YAML::Node find_path(const YAML::Node& root, const std::string& path);

// The origin whose value is node or contains it, or nullptr.
const OverrideOrigin* override_origin(const std::vector<OverrideOrigin>& origins,
                                      const YAML::Node& node);

}  // namespace sg
