#include "sandglass/scenario/inputs.hpp"

#include <cmath>

#include "sandglass/core/constants.hpp"
#include "sandglass/scenario/scenario.hpp"

namespace sg::scenario {

using caseio::is_map;
using caseio::Reader;
using caseio::require;

insert::SizeDistribution table1_sizes() {
  return {{222e-6, 258e-6, 294e-6}, {0.274, 0.452, 0.274}};
}

insert::SizeDistribution read_sizes(const Reader& rd, const YAML::Node& scen) {
  const YAML::Node dn = scen["diameters"], wn = scen["mass_fractions"];
  if (!dn.IsDefined() && !wn.IsDefined()) return table1_sizes();
  if (!dn.IsDefined()) rd.fail(scen, "scenario.diameters", "missing (given mass_fractions)");
  if (!wn.IsDefined()) rd.fail(scen, "scenario.mass_fractions", "missing (given diameters)");
  rd.expect_seq(dn, "scenario.diameters");
  rd.expect_seq(wn, "scenario.mass_fractions");
  require(rd, dn.size() >= 1, dn, "scenario.diameters", "expected at least one diameter");
  require(rd, dn.size() == wn.size(), wn, "scenario.mass_fractions",
          "needs one fraction per diameter");
  insert::SizeDistribution s;
  double sum = 0.0;
  for (size_t q = 0; q < dn.size(); ++q) {
    const std::string dk = "scenario.diameters[" + std::to_string(q) + "]";
    const std::string wk = "scenario.mass_fractions[" + std::to_string(q) + "]";
    s.diameters.push_back(rd.scalar(dn[q], dk, Dim::length));
    require(rd, std::isfinite(s.diameters.back()) && s.diameters.back() > 0.0, dn[q], dk,
            "must be > 0");
    s.mass_fractions.push_back(rd.scalar(wn[q], wk, Dim::none));
    require(rd, std::isfinite(s.mass_fractions.back()) && s.mass_fractions.back() >= 0.0, wn[q], wk,
            "must be >= 0");
    sum += s.mass_fractions.back();
  }
  require(rd, std::fabs(sum - 1.0) <= 1e-6, wn, "scenario.mass_fractions",
          "must sum to 1 (they sum to " + caseio::fmt_num(sum) + ")");
  return s;
}

std::string read_material(const Reader& rd, const YAML::Node& root, const YAML::Node& scen,
                          const char* key, size_t fallback, const std::string& type) {
  const YAML::Node mats = root["materials"];
  if (!is_map(mats) || mats.size() == 0)
    rd.fail(mats.IsDefined() ? mats : root, "materials",
            "the " + type + " scenario needs the case's materials (none given)");
  std::string names;
  for (const auto& kv : mats) names += (names.empty() ? "" : ", ") + kv.first.Scalar();
  if (scen[key].IsDefined()) {
    const std::string name = rd.text(scen, "scenario", key);
    if (!mats[name].IsDefined())
      rd.fail(scen[key], std::string("scenario.") + key,
              "no material named '" + name + "' in materials (" + names + ")");
    return name;
  }
  size_t i = 0;
  const size_t want = std::min(fallback, static_cast<size_t>(mats.size() - 1));
  for (const auto& kv : mats)
    if (i++ == want) return kv.first.Scalar();
  return "";
}

double material_density(const Reader& rd, const YAML::Node& root, const std::string& name) {
  const YAML::Node m = root["materials"][name];
  const std::string path = "materials." + name;
  rd.expect_map(m, path);
  const double rho = rd.number(m, path, "density", Dim::density);
  require(rd, std::isfinite(rho) && rho > 0.0, m["density"], path + ".density", "must be > 0");
  return rho;
}

GravityLevel read_g_level(const Reader& rd, const YAML::Node& root, const YAML::Node& scen,
                          const std::string& type) {
  GravityLevel out;
  const YAML::Node gl = scen["g_level"];
  if (gl.IsDefined()) {
    out.g_level = rd.scalar(gl, "scenario.g_level", Dim::none);
    require(rd, std::isfinite(out.g_level) && out.g_level > 0.0, gl, "scenario.g_level",
            "must be > 0 (in G)");
    if (root["gravity"].IsDefined())
      rd.fail(gl, "scenario.g_level",
              "given together with gravity (line " +
                  std::to_string(root["gravity"].Mark().line + 1) +
                  "): the scenario sets gravity from g_level; give one of the two");
    out.g = out.g_level * kG0;
  } else if (root["gravity"].IsDefined()) {
    const Vec3 g = rd.vec3(root["gravity"], "gravity", Dim::acceleration);
    const double gn = norm(g);
    require(rd, gn > 0.0 && g.z < 0.0 && std::fabs(g.x) + std::fabs(g.y) < 1e-9 * gn,
            root["gravity"], "gravity",
            "the " + type + " scenario needs gravity along -z ([0, 0, -g], g > 0)");
    out.g = gn;
    out.g_level = gn / kG0;
    out.from_gravity = true;
  }
  return out;
}

void refuse_keys(const Reader& rd, const YAML::Node& root, const std::string& type,
                 std::initializer_list<std::pair<const char*, const char*>> keys) {
  for (const auto& [key, why] : keys) refuse_key(rd, root, key, type, why);
}

}  // namespace sg::scenario
