#pragma once
// Case files whose scenario runs several plain cases (a MultiRun type of the table, direct_shear):
// read with the --set overrides applied to the tree before the scenario reads it, so that `run`,
// `check` and `expand` treat them as they treat any case; and `check` of any case file.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "sandglass/io/overrides.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg {
struct Case;
}

namespace sg::scenario {

struct MultiRunCase {
  YAML::Node root;    // the user's tree, overrides applied
  caseio::Reader rd;  // the user's file, with the overrides' origins
  std::string file, base_dir;
  const ScenarioType* type = nullptr;  // type->multi_run is set
};

// The file as a multi-run case, or nullopt when it is not one (a plain case or a one-case
// scenario for load_case_file, which also reports a YAML syntax error or a bad --set).
std::optional<MultiRunCase> open_multi_run(const std::string& path,
                                           const std::vector<Override>& overrides);

// What `sandglass check` checks, for any case file: a multi-run case's keys and sub-cases, or a
// case read by load_case_file and its start-overlap check. InputError (file:line:key) if bad.
// Returns the text `check` prints (the inserted_report, then "FILE: ok (...)").
std::string check_case_file(const std::string& path, const std::vector<Override>& overrides = {});

// The same check, its findings as one JSON object (`sandglass check --json`, what a study reads):
// {"case": PATH, "status": "ok", "scenario": TYPE or null (a multi-run type; its sub-cases are
// not counted), "particles": at t = 0, "poured": during the run, "particles_total",
// "walls", "time_step": s, "steps": to time.end or null when the phases end the run,
// "phases": count}. Bad input throws InputError as check_case_file does.
std::string check_case_json(const std::string& path, const std::vector<Override>& overrides = {});

// What each insert block placed at t = 0: number, mass and mass fractions by size, a line each.
std::string inserted_report(const Case& c);

}  // namespace sg::scenario
