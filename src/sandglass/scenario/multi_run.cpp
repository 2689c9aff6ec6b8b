#include "sandglass/scenario/multi_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sandglass/io/json.hpp"

#include "sandglass/run/load_case.hpp"
#include "sandglass/run/start_check.hpp"

namespace sg::scenario {

std::optional<MultiRunCase> open_multi_run(const std::string& path,
                                           const std::vector<Override>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception&) {
    return std::nullopt;  // load_case_file says why
  }
  if (!caseio::is_map(root)) return std::nullopt;
  std::vector<OverrideOrigin> origins = apply_overrides(root, overrides);
  const YAML::Node sc = root["scenario"];
  if (!caseio::is_map(sc) || !caseio::is_scalar(sc["type"])) return std::nullopt;
  const ScenarioType* t = find_type(sc["type"].Scalar());
  if (!t || !t->multi_run) return std::nullopt;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return MultiRunCase{root, caseio::Reader(path, std::move(origins)), path,
                      parent.empty() ? std::string(".") : parent.string(), t};
}

std::string check_case_file(const std::string& path, const std::vector<Override>& overrides) {
  char line[256];
  if (const auto m = open_multi_run(path, overrides)) {
    m->type->multi_run->check(m->rd, m->root, m->base_dir);
    std::snprintf(line, sizeof line, "ok (%s scenario)", m->type->name);
    return path + ": " + line + "\n";
  }
  const Case c = load_case_file(path, overrides);
  check_start_overlaps(c);
  std::string inserted = inserted_report(c);
  size_t planned = 0;  // particles the pours will add during the run (the study's dry run reads it)
  for (const auto& r : c.pours.radii) planned += r.size();
  if (planned > 0)
    inserted += c.file + ": " + std::to_string(planned) + " particles poured during the run (" +
                std::to_string(planned + c.state.particles.size()) + " in all)\n";
  if (std::isfinite(c.model.t_end))
    std::snprintf(line, sizeof line, "ok (%zu particles, %zu walls, step %.6g s, %lld steps)",
                  c.state.particles.size(), c.model.walls.size(), c.model.dt,
                  static_cast<long long>(std::ceil(c.model.t_end / c.model.dt - 1e-9)));
  else  // the phases end the run
    std::snprintf(line, sizeof line, "ok (%zu particles, %zu walls, step %.6g s, %zu phases)",
                  c.state.particles.size(), c.model.walls.size(), c.model.dt, c.phases.size());
  return inserted + c.file + ": " + line + "\n";
}

std::string check_case_json(const std::string& path, const std::vector<Override>& overrides) {
  if (const auto m = open_multi_run(path, overrides)) {
    m->type->multi_run->check(m->rd, m->root, m->base_dir);
    return fmt::format(
        "{{\"case\": {}, \"status\": \"ok\", \"scenario\": {}, \"particles\": null, "
        "\"poured\": null, \"particles_total\": null, \"walls\": null, \"time_step\": null, "
        "\"steps\": null, \"phases\": null}}\n",
        json_string(path), json_string(m->type->name));
  }
  const Case c = load_case_file(path, overrides);
  check_start_overlaps(c);
  size_t poured = 0;
  for (const auto& r : c.pours.radii) poured += r.size();
  const std::string steps =
      std::isfinite(c.model.t_end)
          ? std::to_string(static_cast<long long>(std::ceil(c.model.t_end / c.model.dt - 1e-9)))
          : std::string("null");
  return fmt::format(
      "{{\"case\": {}, \"status\": \"ok\", \"scenario\": null, \"particles\": {}, "
      "\"poured\": {}, \"particles_total\": {}, \"walls\": {}, \"time_step\": {}, "
      "\"steps\": {}, \"phases\": {}}}\n",
      json_string(path), c.state.particles.size(), poured, c.state.particles.size() + poured,
      c.model.walls.size(), json_number(c.model.dt, 14), steps, c.phases.size());
}

std::string inserted_report(const Case& c) {
  std::string out;
  for (const insert::Placed& p : c.inserted) {
    std::string fractions;
    for (double m : p.mass_by_size) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%s%.4f", fractions.empty() ? "" : " / ", m / p.mass);
      fractions += buf;
    }
    char head[160];
    std::snprintf(head, sizeof head, ": %lld particles, %.6g g (mass fractions ",
                  static_cast<long long>(p.count), 1e3 * p.mass);
    out += p.key + head + fractions + ")\n";
  }
  return out;
}

}  // namespace sg::scenario
