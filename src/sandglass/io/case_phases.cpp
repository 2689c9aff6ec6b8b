// Case file section: phases (phase/phase.hpp).
#include <cmath>
#include <limits>
#include <set>

#include "sandglass/io/case_sections.hpp"

namespace sg::caseio {

namespace {

phase::PhaseDef read_phase(const Reader& rd, const YAML::Node& e, const std::string& path) {
  rd.check_keys(e, path, {"name", "duration", "until", "max_duration"});
  phase::PhaseDef d;
  d.name = rd.text(e, path, "name");
  require(rd, !d.name.empty() && d.name.find_first_of(",\"\n") == std::string::npos, e["name"],
          path + ".name", "must be a plain name (not empty, no comma, quote or newline)");
  if (e["duration"].IsDefined() == e["until"].IsDefined())
    rd.fail(e, path + ".duration", "give exactly one of duration or until");
  if (e["duration"].IsDefined()) {
    d.duration = rd.number(e, path, "duration", Dim::time);
    require(rd, d.duration >= 0.0, e["duration"], path + ".duration", "must be >= 0");
  }
  if (e["max_duration"].IsDefined()) {
    d.max_duration = rd.number(e, path, "max_duration", Dim::time);
    require(rd, d.max_duration > 0.0, e["max_duration"], path + ".max_duration", "must be > 0");
  }
  const YAML::Node u = e["until"];
  if (!u.IsDefined()) return d;
  const std::string up = path + ".until";
  rd.check_keys(u, up, {"time", "settled", "probe", "below", "steady", "for"});
  const int n =
      int(u["time"].IsDefined()) + int(u["settled"].IsDefined()) + int(u["probe"].IsDefined());
  if (n != 1) rd.fail(u, up, "give exactly one of time, settled or probe");
  if (u["time"].IsDefined()) {
    rd.check_keys(u, up, {"time"});
    d.until = phase::Until::time;
    d.until_time = rd.number(u, up, "time", Dim::time);
    require(rd, d.until_time >= 0.0, u["time"], up + ".time", "must be >= 0 (an absolute time)");
  } else if (const YAML::Node s = u["settled"]; s.IsDefined()) {
    rd.check_keys(u, up, {"settled"});
    const std::string sp = up + ".settled";
    rd.check_keys(s, sp, {"kinetic_energy_per_particle", "for"});
    d.until = phase::Until::settled;
    d.ke_per_particle = rd.number(s, sp, "kinetic_energy_per_particle", Dim::energy);
    require(rd, d.ke_per_particle > 0.0, s["kinetic_energy_per_particle"],
            sp + ".kinetic_energy_per_particle", "must be > 0");
    d.hold = rd.number_or(s, sp, "for", Dim::time, 0.0);
    require(rd, d.hold >= 0.0, s["for"], sp + ".for", "must be >= 0");
  } else {
    // until: {probe: P, below: X, for: T} or {probe: P, steady: {tolerance, for}}; the values
    // are read with the probe's unit once the probes are known (link_phase_probes)
    d.probe = rd.text(u, up, "probe");
    if (u["below"].IsDefined() == u["steady"].IsDefined())
      rd.fail(u, up + ".below", "give exactly one of below or steady with a probe");
    if (u["below"].IsDefined()) {
      d.until = phase::Until::probe_below;
      d.hold = rd.number_or(u, up, "for", Dim::time, 0.0);
      require(rd, d.hold >= 0.0, u["for"], up + ".for", "must be >= 0");
    } else {
      d.until = phase::Until::probe_steady;
      if (u["for"].IsDefined())
        rd.fail(u["for"], up + ".for", "with steady, give for inside steady: {tolerance, for}");
      const YAML::Node st = u["steady"];
      rd.check_keys(st, up + ".steady", {"tolerance", "for"});
      if (!st["tolerance"].IsDefined())
        rd.fail(st, up + ".steady.tolerance", "missing required key");
      d.hold = rd.number(st, up + ".steady", "for", Dim::time);
      require(rd, d.hold >= 0.0, st["for"], up + ".steady.for", "must be >= 0");
    }
  }
  return d;
}

}  // namespace

void read_phases(const Reader& rd, const YAML::Node& root, Case& c) {
  const YAML::Node list = root["phases"];
  if (!list.IsDefined()) return;
  rd.expect_seq(list, "phases");
  if (list.size() == 0) rd.fail(list, "phases", "give at least one phase (or leave phases out)");
  std::set<std::string> names;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string path = "phases[" + std::to_string(k) + "]";
    const YAML::Node e = list[k];
    if (!is_map(e)) rd.fail(e, path, "expected a mapping of keys");
    phase::PhaseDef d = read_phase(rd, e, path);
    if (!names.insert(d.name).second)
      rd.fail(e["name"], path + ".name", "phase name '" + d.name + "' used twice");
    c.phases.push_back(std::move(d));
  }
}

void link_phase_probes(const Reader& rd, const YAML::Node& root, Case& c) {
  for (size_t k = 0; k < c.phases.size(); ++k) {
    phase::PhaseDef& d = c.phases[k];
    if (d.until != phase::Until::probe_below && d.until != phase::Until::probe_steady) continue;
    const std::string up = "phases[" + std::to_string(k) + "].until";
    const YAML::Node u = root["phases"][k]["until"];
    std::string list;
    Dim dim = Dim::none;
    for (size_t q = 0; q < c.probes.size(); ++q) {
      if (c.probes[q].name == d.probe) {
        d.probe_index = static_cast<int>(q);
        dim = probe::unit_of(c.probes[q].kind);
      }
      list += (list.empty() ? "" : ", ") + c.probes[q].name;
    }
    if (d.probe_index < 0)
      rd.fail(u["probe"], up + ".probe",
              "unknown probe '" + d.probe + "' (" +
                  (list.empty() ? std::string("the case has no probes") : list) + ")");
    if (!probe::is_scalar(c.probes[static_cast<size_t>(d.probe_index)].kind))
      rd.fail(u["probe"], up + ".probe",
              "probe '" + d.probe + "' gives a profile, not one value to wait for");
    if (d.until == phase::Until::probe_below) {
      d.below = rd.number(u, up, "below", dim);
    } else {
      d.tolerance = rd.number(u["steady"], up + ".steady", "tolerance", dim);
      require(rd, d.tolerance >= 0.0, u["steady"]["tolerance"], up + ".steady.tolerance",
              "must be >= 0");
    }
  }
}

double run_horizon(const Model& model, const std::vector<phase::PhaseDef>& phases) {
  if (std::isfinite(model.t_end) || phases.empty()) return model.t_end;
  double t = 0.0;
  for (const phase::PhaseDef& d : phases) {
    if (d.duration >= 0.0)
      t += d.duration;
    else if (d.until == phase::Until::time)
      t = d.max_duration >= 0.0 ? std::min(t + d.max_duration, std::max(t, d.until_time))
                                : std::max(t, d.until_time);
    else if (d.max_duration >= 0.0)
      t += d.max_duration;
    else
      return std::numeric_limits<double>::infinity();
  }
  return t;
}

}  // namespace sg::caseio
