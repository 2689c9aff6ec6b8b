// Case file section: probes (probe/probe.hpp).
#include <cmath>
#include <set>

#include "sandglass/io/case_sections.hpp"

namespace sg::caseio {

namespace {

Vec3 unit_vec(const Reader& rd, const YAML::Node& v, const std::string& key) {
  const Vec3 a = rd.vec3(v, key, Dim::none);
  require(rd, norm(a) > 0.0, v, key, "must not be the zero vector");
  return a / norm(a);
}

int wall_index(const Reader& rd, const YAML::Node& e, const std::string& path, const char* key,
               const Model& model) {
  const int64_t w = rd.integer_or(e, path, key, -1);
  require(rd, w >= 0 && w < static_cast<int64_t>(model.walls.size()), e[key], path + "." + key,
          "must be the index of a wall, from 0 to " +
              std::to_string(static_cast<int64_t>(model.walls.size()) - 1) + " (" +
              std::to_string(model.walls.size()) + " walls), got " + std::to_string(w));
  return static_cast<int>(w);
}

}  // namespace

void read_probes(const Reader& rd, const YAML::Node& root, Case& c) {
  const YAML::Node list = root["probes"];
  if (!list.IsDefined()) return;
  rd.expect_seq(list, "probes");
  std::set<std::string> names;
  const Model& model = c.model;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string path = "probes[" + std::to_string(k) + "]";
    const YAML::Node e = list[k];
    if (!is_map(e)) rd.fail(e, path, "expected a mapping of keys");
    probe::ProbeDef d;
    d.name = rd.text(e, path, "name");
    require(rd, !d.name.empty() && d.name.find_first_of(",\"\n[]") == std::string::npos, e["name"],
            path + ".name", "must be a plain name (no comma, quote, brackets or newline)");
    d.kind = rd.choice<probe::Kind>(e, path, "type", "probe type",
                                    {{"mass", probe::Kind::mass},
                                     {"bulk_density", probe::Kind::bulk_density},
                                     {"surface_profile", probe::Kind::surface_profile},
                                     {"wall_force", probe::Kind::wall_force},
                                     {"wall_stress", probe::Kind::wall_stress}});
    switch (d.kind) {
      case probe::Kind::mass:
      case probe::Kind::bulk_density:
        rd.check_keys(e, path, {"name", "type", "region", "attached_to", "interval"});
        break;
      case probe::Kind::surface_profile:
        rd.check_keys(e, path,
                      {"name", "type", "region", "attached_to", "interval", "axis", "up", "bins"});
        break;
      case probe::Kind::wall_force:
        rd.check_keys(e, path, {"name", "type", "wall", "component", "interval"});
        break;
      case probe::Kind::wall_stress:
        rd.check_keys(e, path, {"name", "type", "wall", "area", "interval"});
        break;
    }
    if (!names.insert(d.name).second)
      rd.fail(e["name"], path + ".name", "probe name '" + d.name + "' used twice");
    if (d.kind == probe::Kind::wall_force || d.kind == probe::Kind::wall_stress) {
      if (!e["wall"].IsDefined()) rd.fail(e, path + ".wall", "missing required key");
      d.wall = wall_index(rd, e, path, "wall", model);
      if (d.kind == probe::Kind::wall_force && e["component"].IsDefined())
        d.component = rd.choice<probe::Component>(e, path, "component", "component",
                                                  {{"normal", probe::Component::normal},
                                                   {"x", probe::Component::x},
                                                   {"y", probe::Component::y},
                                                   {"z", probe::Component::z}});
      if (d.kind == probe::Kind::wall_stress) {
        d.area = rd.number(e, path, "area", Dim::area);
        require(rd, d.area > 0.0, e["area"], path + ".area", "must be > 0");
      }
    } else {
      if (!e["region"].IsDefined()) rd.fail(e, path + ".region", "missing required key");
      d.region = read_region(rd, e["region"], path + ".region");
      if (e["attached_to"].IsDefined())
        d.attached_to = wall_index(rd, e, path, "attached_to", model);
      if (d.kind == probe::Kind::surface_profile) {
        d.axis = e["axis"].IsDefined() ? unit_vec(rd, e["axis"], path + ".axis") : Vec3{1, 0, 0};
        d.up = e["up"].IsDefined() ? unit_vec(rd, e["up"], path + ".up") : Vec3{0, 0, 1};
        require(rd, std::fabs(dot(d.axis, d.up)) < 1e-9, e["up"].IsDefined() ? e["up"] : e,
                path + ".up", "must be perpendicular to axis");
        const int64_t bins = rd.integer_or(e, path, "bins", 20);
        require(rd, bins >= 1 && bins <= 100000, e["bins"], path + ".bins",
                "must be in [1, 100000]");
        d.bins = static_cast<int>(bins);
      }
    }
    if (e["interval"].IsDefined()) {
      d.interval = rd.number(e, path, "interval", Dim::time);
      require(rd, d.interval >= model.dt, e["interval"], path + ".interval",
              "must not be below the time step " + fmt_num(model.dt) + " s");
    }
    c.probes.push_back(std::move(d));
  }
}

}  // namespace sg::caseio
