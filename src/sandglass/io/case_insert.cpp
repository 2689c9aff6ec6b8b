// Case file section `insert:` (random packings with a size distribution, insert/insert.hpp):
// the keys are read into InsertSpecs. Placing them is insert/'s (insert::place_start_blocks, which
// run/load_case.cpp calls between the two parts of the reading: t = 0 blocks placed, the others
// the run's pours).
#include <cmath>
#include <numbers>

#include "sandglass/io/case_sections.hpp"

namespace sg::caseio {
Region read_region(const Reader& rd, const YAML::Node& e, const std::string& path) {
  rd.expect_map(e, path);
  Region g;
  g.kind =
      rd.choice<Region::Kind>(e, path, "type", "region type",
                              {{"box", Region::Kind::box}, {"cylinder", Region::Kind::cylinder}});
  if (g.kind == Region::Kind::box) {
    rd.check_keys(e, path, {"type", "min", "max"});
    if (!e["min"].IsDefined()) rd.fail(e, path + ".min", "missing required key");
    if (!e["max"].IsDefined()) rd.fail(e, path + ".max", "missing required key");
    g.min = rd.vec3(e["min"], path + ".min", Dim::length);
    g.max = rd.vec3(e["max"], path + ".max", Dim::length);
    require(rd, g.max.x > g.min.x && g.max.y > g.min.y && g.max.z > g.min.z, e["max"],
            path + ".max", "must exceed min in x, y and z");
    return g;
  }
  rd.check_keys(e, path, {"type", "base", "axis", "radius", "height"});
  if (!e["base"].IsDefined()) rd.fail(e, path + ".base", "missing required key");
  g.base = rd.vec3(e["base"], path + ".base", Dim::length);
  const Vec3 axis = rd.vec3_or(e, path, "axis", Dim::none, {0, 0, 1});
  require(rd, norm(axis) > 0.0, e["axis"], path + ".axis", "must not be zero");
  g.axis = axis / norm(axis);
  g.radius = rd.number(e, path, "radius", Dim::length);
  require(rd, g.radius > 0.0, e["radius"], path + ".radius", "must be > 0");
  g.height = rd.number(e, path, "height", Dim::length);
  require(rd, g.height > 0.0, e["height"], path + ".height", "must be > 0");
  return g;
}

namespace {

// Sizes: diameters (+ mass_fractions, optional for one size) or distribution.
insert::SizeDistribution read_sizes(const Reader& rd, const YAML::Node& e,
                                    const std::string& path) {
  insert::SizeDistribution d;
  const YAML::Node ds = e["diameters"], ws = e["mass_fractions"], dist = e["distribution"];
  if (ds.IsDefined() == dist.IsDefined())
    rd.fail(ds.IsDefined() ? ds : e, path + ".diameters",
            "give exactly one of diameters (with mass_fractions) or distribution");
  if (dist.IsDefined()) {
    if (ws.IsDefined())
      rd.fail(ws, path + ".mass_fractions", "not with distribution (it sets the fractions)");
    const std::string dp = path + ".distribution";
    rd.check_keys(dist, dp, {"type", "mean", "std"});
    const std::string type = rd.text(dist, dp, "type");
    if (type != "gaussian")
      rd.fail(dist["type"], dp + ".type", "unknown distribution '" + type + "' (gaussian)");
    const double mean = rd.number(dist, dp, "mean", Dim::length);
    require(rd, mean > 0.0, dist["mean"], dp + ".mean", "must be > 0");
    const double sd = rd.number(dist, dp, "std", Dim::length);
    require(rd, sd >= 0.0, dist["std"], dp + ".std", "must be >= 0");
    require(rd, mean - sd > 0.0, dist["std"], dp + ".std",
            "must be below the mean (the smallest size is mean - std)");
    return insert::gaussian_three_sizes(mean, sd);
  }
  rd.expect_seq(ds, path + ".diameters");
  require(rd, ds.size() > 0, ds, path + ".diameters", "needs at least one diameter");
  for (size_t q = 0; q < ds.size(); ++q) {
    d.diameters.push_back(rd.scalar(ds[q], path + ".diameters", Dim::length));
    require(rd, d.diameters.back() > 0.0, ds[q], path + ".diameters", "must be > 0");
  }
  if (!ws.IsDefined()) {
    if (ds.size() != 1) rd.fail(e, path + ".mass_fractions", "required with several diameters");
    d.mass_fractions = {1.0};
    return d;
  }
  rd.expect_seq(ws, path + ".mass_fractions");
  if (ws.size() != ds.size())
    rd.fail(ws, path + ".mass_fractions", "needs one fraction per diameter");
  double sum = 0.0;
  for (size_t q = 0; q < ws.size(); ++q) {
    d.mass_fractions.push_back(rd.scalar(ws[q], path + ".mass_fractions", Dim::none));
    require(rd, d.mass_fractions.back() >= 0.0, ws[q], path + ".mass_fractions", "must be >= 0");
    sum += d.mass_fractions.back();
  }
  require(rd, std::fabs(sum - 1.0) < 1e-6, ws, path + ".mass_fractions",
          "must sum to 1 (sum is " + fmt_num(sum) + ")");
  return d;
}

// True when the case's phases list names this phase.
bool has_phase(const YAML::Node& root, const std::string& name) {
  const YAML::Node ph = root["phases"];
  if (!is_seq(ph)) return false;
  for (const auto& e : ph)
    if (is_map(e) && is_scalar(e["name"]) && e["name"].Scalar() == name) return true;
  return false;
}

}  // namespace

std::vector<insert::InsertSpec> read_inserts(const Reader& rd, const YAML::Node& root,
                                             const Model& model, std::vector<YAML::Node>& nodes,
                                             int64_t max_particles) {
  std::vector<insert::InsertSpec> out;
  const YAML::Node list = root["insert"];
  if (!list.IsDefined()) return out;
  rd.expect_seq(list, "insert");
  int64_t total = 0;
  for (size_t k = 0; k < list.size(); ++k) {
    const YAML::Node e = list[k];
    const std::string path = "insert[" + std::to_string(k) + "]";
    rd.check_keys(
        e, path,
        {"material", "regions", "diameters", "mass_fractions", "distribution", "mass", "count",
         "coarse_grain", "seed", "velocity", "rate", "interval", "start", "phase"});
    insert::InsertSpec s;
    s.key = path;
    s.material =
        material_index(rd, model, e["material"], path + ".material", rd.text(e, path, "material"));
    s.density = model.materials[s.material].density;
    const YAML::Node regions = e["regions"];
    if (!regions.IsDefined()) rd.fail(e, path + ".regions", "missing required key");
    rd.expect_seq(regions, path + ".regions");
    require(rd, regions.size() > 0, regions, path + ".regions", "needs at least one region");
    for (size_t q = 0; q < regions.size(); ++q)
      s.regions.push_back(
          read_region(rd, regions[q], path + ".regions[" + std::to_string(q) + "]"));
    s.sizes = read_sizes(rd, e, path);
    s.coarse_grain = rd.number_or(e, path, "coarse_grain", Dim::none, 1.0);
    require(rd, s.coarse_grain > 0.0, e["coarse_grain"], path + ".coarse_grain", "must be > 0");
    if (e["mass"].IsDefined() == e["count"].IsDefined())
      rd.fail(e["count"].IsDefined() ? e["count"] : e, path + ".mass",
              "give exactly one of mass or count");
    if (e["mass"].IsDefined()) {
      s.mass = rd.number(e, path, "mass", Dim::mass);
      require(rd, s.mass > 0.0, e["mass"], path + ".mass", "must be > 0");
    } else {
      s.count = rd.integer_or(e, path, "count", -1);
      require(rd, s.count >= 1, e["count"], path + ".count", "must be >= 1");
      require(rd, s.count <= max_particles, e["count"], path + ".count",
              "the case would hold more than " + std::to_string(max_particles) + " particles");
    }
    // the number of particles before making them (a huge mass must not exhaust memory)
    double n_est = 0.0;
    if (s.count < 0)
      for (size_t q = 0; q < s.sizes.diameters.size(); ++q)
        n_est += s.mass * s.sizes.mass_fractions[q] / s.particle_mass(q) + 1.0;
    else
      n_est = static_cast<double>(s.count);
    require(rd, static_cast<double>(total) + n_est <= static_cast<double>(max_particles),
            e["mass"].IsDefined() ? e["mass"] : e["count"],
            path + (e["mass"].IsDefined() ? ".mass" : ".count"),
            "the case would hold more than " + std::to_string(max_particles) + " particles");
    total += static_cast<int64_t>(n_est);
    const int64_t seed = rd.integer_or(e, path, "seed", 1);
    s.seed = static_cast<uint64_t>(seed);
    s.velocity = rd.vec3_or(e, path, "velocity", Dim::velocity, {});
    if (e["rate"].IsDefined()) {
      s.rate = rd.number(e, path, "rate", Dim::mass_rate);
      require(rd, s.rate > 0.0, e["rate"], path + ".rate", "must be > 0");
      s.interval = rd.number(e, path, "interval", Dim::time);
      require(rd, s.interval > 0.0, e["interval"], path + ".interval", "must be > 0");
    } else if (e["interval"].IsDefined()) {
      rd.fail(e["interval"], path + ".interval", "only with rate (pouring)");
    }
    if (e["start"].IsDefined() && e["phase"].IsDefined())
      rd.fail(e["phase"], path + ".phase", "give start or phase, not both");
    s.start = rd.number_or(e, path, "start", Dim::time, 0.0);
    require(rd, s.start >= 0.0, e["start"], path + ".start", "must be >= 0");
    if (e["phase"].IsDefined()) {
      s.phase = rd.text(e, path, "phase");
      if (!has_phase(root, s.phase))
        rd.fail(e["phase"], path + ".phase", "no phase named '" + s.phase + "' in phases");
    }
    nodes.push_back(e);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace sg::caseio
