#pragma once
// Loading a case: the `--set PATH=VALUE` overrides applied to the YAML tree (io/overrides.hpp),
// a `scenario:` block expanded into a plain case (scenario/), the sections read (io/case_file.hpp)
// with the insert blocks that start at t = 0 placed after the walls (insert/), and the
// `analysis:` block checked (scenario/). io/ only reads; this is where the layers meet.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sandglass/io/case_file.hpp"
#include "sandglass/io/overrides.hpp"
#include "sandglass/io/yaml_reader.hpp"

namespace sg {

// Load a case from a file, with `--set PATH=VALUE` overrides applied before a `scenario:` block
// is expanded (scenario/) and the case is parsed.
Case load_case_file(const std::string& path, const std::vector<Override>& overrides = {});

// Load a case from YAML text; `name` is used in messages, `base_dir` for relative paths.
Case load_case_text(const std::string& text, const std::string& name, const std::string& base_dir,
                    int64_t max_particles = kMaxParticles);
Case load_case_text(const std::string& text, const std::string& name, const std::string& base_dir,
                    const std::vector<Override>& overrides, int64_t max_particles = kMaxParticles);

// A plain case from a tree that a multi-run scenario built from the user's nodes (the nodes it
// kept are the user's own, so rd, the reader of the user's file with its --set origins, names
// their file line or --set). `name` is the case's name in run messages (its sub-directory's
// case.yaml); text is the emitted tree. No scenario expansion: root must be plain.
Case load_case_tree(const caseio::Reader& rd, const YAML::Node& root, const std::string& name,
                    const std::string& base_dir);

// The complete plain case (YAML text) that the case runs: overrides applied, scenario expanded,
// every key checked as load_case_* does (without the start-overlap check of the run). A case
// without scenario and overrides comes back normalised (same keys and values, comments dropped).
std::string expand_case_text(const std::string& text, const std::string& name,
                             const std::string& base_dir,
                             const std::vector<Override>& overrides = {});
std::string expand_case_file(const std::string& path, const std::vector<Override>& overrides = {});

}  // namespace sg
