#include "sandglass/scenario/heap_inputs.hpp"

#include <cmath>

#include "sandglass/core/constants.hpp"

namespace sg::scenario::heap {

using caseio::is_map;
using caseio::is_seq;
using caseio::Reader;
using caseio::require;

namespace {}

HeapInputs read_heap_inputs(const Reader& rd, const YAML::Node& root, const YAML::Node& scen) {
  HeapInputs in;
  const YAML::Node mats = root["materials"];
  if (!is_map(mats) || mats.size() == 0)
    rd.fail(root, "materials", "the scenario needs the case's materials (none given)");
  std::vector<std::string> names;
  for (const auto& kv : mats) names.push_back(kv.first.Scalar());
  auto pick = [&](const char* key, const std::string& fallback) {
    if (!scen[key].IsDefined()) return fallback;
    const std::string v = rd.text(scen, "scenario", key);
    if (!mats[v].IsDefined())
      rd.fail(scen[key], std::string("scenario.") + key, "no material named '" + v + "'");
    return v;
  };
  in.material = pick("material", names[0]);
  in.wall_material = pick("wall_material", names.size() > 1 ? names[1] : names[0]);
  const YAML::Node pm = mats[in.material];
  rd.expect_map(pm, "materials." + in.material);
  in.particle_density = rd.number(pm, "materials." + in.material, "density", Dim::density);
  require(rd, in.particle_density > 0.0, pm["density"], "materials." + in.material + ".density",
          "must be > 0");

  const YAML::Node gl = scen["g_level"];
  if (gl.IsDefined()) {
    in.g_level = rd.scalar(gl, "scenario.g_level", Dim::none);
    require(rd, in.g_level > 0.0, gl, "scenario.g_level", "must be > 0 (in G)");
    if (root["gravity"].IsDefined())
      rd.fail(gl, "scenario.g_level",
              "given together with gravity (line " +
                  std::to_string(root["gravity"].Mark().line + 1) +
                  "): the scenario sets gravity from g_level; give one of the two");
    in.g = in.g_level * kEarthGravity;
  } else if (root["gravity"].IsDefined()) {
    const Vec3 g = rd.vec3(root["gravity"], "gravity", Dim::acceleration);
    in.g = norm(g);
    require(rd, in.g > 0.0 && g.z < 0.0 && std::fabs(g.x) + std::fabs(g.y) < 1e-9 * in.g,
            root["gravity"], "gravity", "the scenario needs gravity along -z");
    in.g_level = in.g / kEarthGravity;
  }

  in.coarse_grain = rd.number_or(scen, "scenario", "coarse_grain", Dim::none, 1.0);
  require(rd, in.coarse_grain >= 1.0, scen["coarse_grain"], "scenario.coarse_grain",
          "must be >= 1 (diameters are multiplied by it)");
  in.seed = rd.integer_or(scen, "scenario", "seed", 1);
  std::vector<double> d = {222e-6, 258e-6, 294e-6};  // Table 1 of the reference
  std::vector<double> w = {0.274, 0.452, 0.274};
  if (scen["diameters"].IsDefined() || scen["mass_fractions"].IsDefined()) {
    const YAML::Node dn = scen["diameters"], wn = scen["mass_fractions"];
    if (!dn.IsDefined()) rd.fail(scen, "scenario.diameters", "missing (given mass_fractions)");
    if (!wn.IsDefined()) rd.fail(scen, "scenario.mass_fractions", "missing (given diameters)");
    rd.expect_seq(dn, "scenario.diameters");
    rd.expect_seq(wn, "scenario.mass_fractions");
    require(rd, dn.size() > 0 && dn.size() == wn.size(), wn, "scenario.mass_fractions",
            "needs one fraction per diameter");
    d.clear(), w.clear();
    double sum = 0.0;
    for (size_t k = 0; k < dn.size(); ++k) {
      d.push_back(rd.scalar(dn[k], "scenario.diameters", Dim::length));
      require(rd, d.back() > 0.0, dn[k], "scenario.diameters", "each must be > 0");
      w.push_back(rd.scalar(wn[k], "scenario.mass_fractions", Dim::none));
      require(rd, w.back() >= 0.0, wn[k], "scenario.mass_fractions", "each must be >= 0");
      sum += w.back();
    }
    require(rd, std::fabs(sum - 1.0) <= 1e-6, wn, "scenario.mass_fractions",
            "must sum to 1 (they sum to " + caseio::fmt_num(sum) + ")");
  }
  double inv = 0.0, mean_d = 0.0;
  for (size_t k = 0; k < d.size(); ++k) {
    in.radii.push_back(0.5 * d[k] * in.coarse_grain);
    in.mass_fractions.push_back(w[k]);
    in.max_radius = std::fmax(in.max_radius, in.radii.back());
    const double m = in.particle_density * 4.0 / 3.0 * kPi * std::pow(in.radii.back(), 3);
    inv += w[k] / m;  // particles per kg of this size
    mean_d += w[k] * 2.0 * in.radii.back();
  }
  in.mean_mass = 1.0 / inv;
  in.mean_diameter = mean_d;
  return in;
}

void refuse_owned_keys(const Reader& rd, const YAML::Node& root, const std::string& type,
                       std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (root[k].IsDefined())
      rd.fail(root[k], k,
              "the " + type + " scenario builds its own " + k +
                  "; remove this key (or write the plain case without scenario:)");
}

YAML::Node copy_without_scenario(const YAML::Node& root) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : root)
    if (kv.first.Scalar() != "scenario") out[kv.first.Scalar()] = YAML::Clone(kv.second);
  return out;
}

YAML::Node vec_node(Vec3 v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  n.push_back(v.x), n.push_back(v.y), n.push_back(v.z);
  return n;
}

YAML::Node list_node(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (double x : v) n.push_back(x);
  return n;
}

double fill_spacing(const HeapInputs& in) {
  return 2.0 * in.max_radius * 1.06;
}

int64_t fill_capacity(const HeapInputs& in, Vec3 lo, Vec3 hi) {
  const double s = fill_spacing(in), jit = 0.02 * in.max_radius;
  auto sites = [&](double a, double b) {
    const double span = b - a - 2.0 * in.max_radius - 2.0 * jit;
    return span < 0.0 ? int64_t{0} : static_cast<int64_t>(std::floor(span / s)) + 1;
  };
  return sites(lo.x, hi.x) * sites(lo.y, hi.y) * sites(lo.z, hi.z);
}

YAML::Node fill_node(const HeapInputs& in, Vec3 lo, Vec3 hi, int64_t count) {
  YAML::Node f(YAML::NodeType::Map);
  f["material"] = in.material;
  f["radii"] = list_node(in.radii);
  f["mass_fractions"] = list_node(in.mass_fractions);
  f["min"] = vec_node(lo);
  f["max"] = vec_node(hi);
  f["spacing"] = fill_spacing(in);
  f["jitter"] = 0.02 * in.max_radius;
  f["seed"] = in.seed;
  f["count"] = count;
  return f;
}

void merge_time_output(YAML::Node& out, const YAML::Node& root, double t_end,
                       double output_interval) {
  YAML::Node t = is_map(root["time"]) ? YAML::Clone(root["time"]) : YAML::Node(YAML::NodeType::Map);
  if (!t["end"].IsDefined()) t["end"] = t_end;
  if (!t["step"].IsDefined()) t["step"] = "auto";
  out["time"] = t;
  YAML::Node o =
      is_map(root["output"]) ? YAML::Clone(root["output"]) : YAML::Node(YAML::NodeType::Map);
  if (!o["interval"].IsDefined()) o["interval"] = output_interval;
  if (!o["particles_csv"].IsDefined()) o["particles_csv"] = false;
  if (!o["contacts_csv"].IsDefined()) o["contacts_csv"] = false;
  if (!o["vtk"].IsDefined()) o["vtk"] = true;
  out["output"] = o;
}

}  // namespace sg::scenario::heap
