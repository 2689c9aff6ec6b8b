#include "sandglass/scenario/min_bulk_density.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/error.hpp"
#include "sandglass/core/sphere.hpp"
#include "sandglass/scenario/heap_inputs.hpp"
#include "sandglass/scenario/inputs.hpp"

namespace sg::scenario {

using caseio::Reader;
using namespace heap;  // NOLINT: the shared heap-scenario helpers
using caseio::require;

namespace {
constexpr double kDeg = kPi / 180.0;
}  // namespace

YAML::Node expand_min_bulk_density(const Reader& rd, const YAML::Node& root) {
  const YAML::Node s = root["scenario"];
  const std::string P = "scenario";
  rd.check_keys(s, P,
                {"type", "material", "wall_material", "g_level", "diameters", "mass_fractions",
                 "coarse_grain", "seed", "mass", "mould_diameter", "mould_height",
                 "nozzle_diameter", "nozzle_length", "funnel_diameter", "funnel_half_angle",
                 "lift_speed", "overfill", "fill_time", "settle_time"});
  const HeapInputs in = read_heap_inputs(
      rd, root, s, "min_bulk_density",
      "the scenario builds its own walls (the mould and the funnel; set their sizes in "
      "scenario:)");
  auto len = [&](const char* k, double fallback) {
    const double v = rd.number_or(s, P, k, Dim::length, fallback);
    require(rd, v > 0.0, s[k], P + "." + k, "must be > 0");
    return v;
  };
  // JIS A 1224 defaults: mould 60 mm across, 40 mm deep; funnel nozzle 12 mm, 70 mm long
  const double R = 0.5 * len("mould_diameter", 60e-3);
  const double H = len("mould_height", 40e-3);
  const double dmax = 2.0 * in.max_radius;
  const double rn = 0.5 * len("nozzle_diameter", 12e-3);
  require(rd, 2.0 * rn >= 3.0 * dmax, s["nozzle_diameter"], P + ".nozzle_diameter",
          "must be at least 3 of the largest diameters (" + caseio::fmt_num(3 * dmax) +
              " m) for the beads to flow");
  require(rd, rn <= R - dmax, s["nozzle_diameter"], P + ".nozzle_diameter",
          "must leave at least one largest diameter between the nozzle and the mould wall");
  const double Ln = len("nozzle_length", 70e-3);
  const double alpha = rd.number_or(s, P, "funnel_half_angle", Dim::angle, 30.0 * kDeg);
  require(rd, alpha > 5.0 * kDeg && alpha < 80.0 * kDeg, s["funnel_half_angle"],
          P + ".funnel_half_angle", "must lie between 5 and 80 degrees");
  const double rt = 0.5 * len("funnel_diameter", std::max(2.0 * R, 6.0 * rn));
  require(rd, rt > rn + dmax, s["funnel_diameter"], P + ".funnel_diameter",
          "must exceed the nozzle diameter by two largest diameters");
  // the nozzle tip must stay buried in the heap: the surface at the rim lies about
  // (R - rn) tan(repose) below it; 40 degrees plus two diameters covers any bead heap
  const double over = len("overfill", (R - rn) * std::tan(40.0 * kDeg) + 2.0 * dmax);
  require(rd, Ln > H + over - 0.5 * dmax, s["nozzle_length"], P + ".nozzle_length",
          "must exceed mould_height + overfill (" + caseio::fmt_num(H + over) +
              " m) so that the cone never enters the mould");
  const double rho_b = 0.6 * in.particle_density;  // a loose packing, for the estimates
  // Beverloo (C = 0.58, k = 1.5): the nozzle's free outflow (kg/s); lifting at half the speed
  // that outflow could sustain keeps the outlet buried
  const double beverloo =
      0.58 * rho_b * std::sqrt(in.g) * std::pow(2.0 * rn - 1.5 * in.mean_diameter, 2.5);
  const double v_auto = 0.5 * beverloo / (rho_b * kPi * R * R);
  const double v = rd.number_or(s, P, "lift_speed", Dim::velocity, v_auto);
  require(rd, v > 0.0, s["lift_speed"], P + ".lift_speed", "must be > 0");
  // mass: the mould and the cylinder up to the nozzle's last height at a dense packing, plus
  // what stays in the nozzle
  const double mass_auto = 0.62 * in.particle_density * kPi * (R * R * (H + over) + rn * rn * Ln);
  const double mass = rd.number_or(s, P, "mass", Dim::mass, mass_auto);
  require(rd, mass > 0.0, s["mass"], P + ".mass", "must be > 0");
  const auto count = static_cast<int64_t>(std::llround(mass / in.mean_mass));
  require(rd, count >= 1, s["mass"], P + ".mass", "is less than one bead");

  // geometry, z up from the mould's floor
  const double gap = 0.4 * 2.0 * in.radii.front();  // nozzle tip above the floor at the start
  const double z_cone0 = gap + Ln, z_cone1 = z_cone0 + (rt - rn) / std::tan(alpha);
  const double half = (rt - in.max_radius) / std::sqrt(2.0) + in.max_radius - 0.1 * dmax;
  const Vec3 lo{-half, -half, z_cone1};
  const double per_layer =
      static_cast<double>(fill_capacity(in, lo, {half, half, z_cone1 + 1.5 * dmax}));
  if (per_layer < 1.0)
    rd.fail(s["funnel_diameter"], P + ".funnel_diameter", "too narrow to hold the beads");
  const double layers = std::ceil(static_cast<double>(count) / per_layer);
  const Vec3 hi{half, half, z_cone1 + layers * fill_spacing(in) + 2.2 * dmax};
  const double z_res1 = hi.z + dmax;
  const double lift = H + over - gap;
  const double tg = 1.0 / std::sqrt(in.g_level);  // times scale as 1/sqrt(g)
  const double t_fill =
      rd.number_or(s, P, "fill_time", Dim::time, 1.2 * std::sqrt(2.0 * hi.z / in.g) + 0.1 * tg);
  const double t_settle = rd.number_or(s, P, "settle_time", Dim::time, 0.3 * tg);
  require(rd, t_fill > 0.0, s["fill_time"], P + ".fill_time", "must be > 0");
  require(rd, t_settle > 0.0, s["settle_time"], P + ".settle_time", "must be > 0");
  const double t_lift1 = t_fill + lift / v;
  const double t_end = t_lift1 + t_settle;

  YAML::Node out = copy_without_scenario(root);
  out["gravity"] = vec3_node({0.0, 0.0, -in.g});
  YAML::Node fills(YAML::NodeType::Sequence);
  fills.push_back(fill_node(in, lo, hi, count));
  out["fill"] = fills;

  YAML::Node motion(YAML::NodeType::Sequence);
  {
    YAML::Node seg(YAML::NodeType::Map);
    seg["type"] = "translate";
    seg["start"] = t_fill;
    seg["end"] = t_lift1;
    seg["velocity"] = vec3_node({0.0, 0.0, v});
    motion.push_back(seg);
  }
  auto frustum = [&](double r0, double r1, double z0, double z1, bool moving) {
    YAML::Node w(YAML::NodeType::Map);
    w["type"] = r0 == r1 ? "cylinder" : "cone";
    w["material"] = in.wall_material;
    if (r0 == r1) {
      w["radius"] = r0;
    } else {
      w["radius_bottom"] = r0;
      w["radius_top"] = r1;
    }
    w["bottom"] = z0;
    w["top"] = z1;
    if (moving) w["motion"] = YAML::Clone(motion);
    return w;
  };
  YAML::Node walls(YAML::NodeType::Sequence);
  // the floor: a disc (a cone of negligible rise), open around its edge
  walls.push_back(frustum(0.0, R, -1e-4 * R, 0.0, false));
  walls.push_back(frustum(R, R, 0.0, H, false));             // the mould wall
  walls.push_back(frustum(rn, rn, gap, z_cone0, true));      // nozzle
  walls.push_back(frustum(rn, rt, z_cone0, z_cone1, true));  // cone
  walls.push_back(frustum(rt, rt, z_cone1, z_res1, true));   // reservoir
  out["walls"] = walls;

  const double side = std::max(R, rt) + 2.0 * dmax;
  YAML::Node dom(YAML::NodeType::Map);
  dom["min"] = vec3_node({-side, -side, -2.0 * dmax});
  dom["max"] = vec3_node({side, side, z_res1 + lift + 4.0 * dmax});
  dom["outside"] = "remove";
  out["domain"] = dom;
  merge_time_output(out, root, t_end, t_end / 50.0);

  YAML::Node a(YAML::NodeType::Map);
  a["type"] = "min_bulk_density";
  YAML::Node m(YAML::NodeType::Map);
  m["base"] = vec3_node({0.0, 0.0, 0.0});
  m["radius"] = R;
  m["height"] = H;
  a["mould"] = m;
  a["core_margin"] = 3.0 * dmax;
  a["slices"] = std::max(4, static_cast<int>(H / dmax));
  a["g_level"] = in.g_level;
  a["coarse_grain"] = in.coarse_grain;
  a["seed"] = in.seed;
  a["lift_speed"] = v;
  a["lift_end"] = t_lift1;
  out["analysis"] = a;
  return out;
}

double sphere_fraction_below(double s, double r) {
  if (s <= -r) return 0.0;
  if (s >= r) return 1.0;
  const double h = s + r;  // height of the cap below the plane
  return h * h * (3.0 * r - h) / (4.0 * r * r * r);
}

MouldContent mould_content(const Particles& p, const Mould& mould, double radius, double z0,
                           double z1) {
  MouldContent c;
  c.volume = kPi * radius * radius * (z1 - z0);
  for (size_t q = 0; q < p.size(); ++q) {
    const Vec3 d = p.x[q] - mould.base;
    if (d.x * d.x + d.y * d.y >= radius * radius) continue;
    const double r = p.radius[q];
    const double f = sphere_fraction_below(z1 - d.z, r) - sphere_fraction_below(z0 - d.z, r);
    if (f <= 0.0) continue;
    c.mass += f * p.mass[q];
    c.solid_volume += f * sphere_volume(r);
    ++c.particles;
  }
  return c;
}

ScenarioResults analyse_min_bulk_density(const Reader& rd, const YAML::Node& a, const State& state,
                                         double initial_mass, const std::string& out_dir) {
  const std::string P = "analysis";
  rd.check_keys(a, P,
                {"type", "mould", "core_margin", "slices", "g_level", "coarse_grain", "seed",
                 "lift_speed", "lift_end"});
  const YAML::Node mn = a["mould"];
  if (!mn.IsDefined()) rd.fail(a, P + ".mould", "missing required key");
  rd.check_keys(mn, P + ".mould", {"base", "radius", "height"});
  Mould mould;
  mould.base = rd.vec3_or(mn, P + ".mould", "base", Dim::length, {0, 0, 0});
  mould.radius = rd.number(mn, P + ".mould", "radius", Dim::length);
  mould.height = rd.number(mn, P + ".mould", "height", Dim::length);
  require(rd, mould.radius > 0.0, mn["radius"], P + ".mould.radius", "must be > 0");
  require(rd, mould.height > 0.0, mn["height"], P + ".mould.height", "must be > 0");
  const double margin = rd.number_or(a, P, "core_margin", Dim::length, 0.0);
  require(rd, margin >= 0.0 && 2.0 * margin < mould.height && margin < mould.radius,
          a["core_margin"], P + ".core_margin", "must be >= 0 and leave a core in the mould");
  const int64_t slices = rd.integer_or(a, P, "slices", 10);
  require(rd, slices >= 1 && slices <= 100000, a["slices"], P + ".slices", "must be 1..100000");

  const Particles& p = state.particles;
  ScenarioResults res;
  res.texts.emplace_back("scenario", "min_bulk_density");
  const MouldContent all = mould_content(p, mould, mould.radius, 0.0, mould.height);
  const MouldContent core =
      mould_content(p, mould, mould.radius - margin, margin, mould.height - margin);
  res.add("bulk_density_g_per_cm3", all.mass / all.volume * 1e-3);
  res.add("packing_fraction", all.solid_volume / all.volume);
  res.add("core_bulk_density_g_per_cm3", core.mass / core.volume * 1e-3);
  res.add("core_packing_fraction", core.solid_volume / core.volume);
  res.add("mould_mass_g", all.mass * 1e3);
  res.add("mould_volume_cm3", all.volume * 1e6);
  res.add("mould_particles", static_cast<double>(all.particles));

  // the heap must cover the rim all round: the highest top near the wall, per 30 degree sector
  const double rim_zone = 2.0 * margin / 3.0 > 0.0 ? 2.0 * margin / 3.0 : 0.1 * mould.radius;
  std::vector<double> top(12, 0.0);  // an empty sector: the floor
  for (size_t q = 0; q < p.size(); ++q) {
    const Vec3 d = p.x[q] - mould.base;
    const double rr = std::sqrt(d.x * d.x + d.y * d.y);
    if (rr >= mould.radius || rr < mould.radius - rim_zone) continue;
    double phi = std::atan2(d.y, d.x) + kPi;
    auto k = static_cast<size_t>(phi / (2.0 * kPi) * 12.0);
    if (k >= 12) k = 11;
    top[k] = std::max(top[k], d.z + p.radius[q]);
  }
  const double lowest = *std::min_element(top.begin(), top.end());
  res.add("rim_cover_mm", (lowest - mould.height) * 1e3);
  if (lowest < mould.height)
    res.warnings.push_back(
        "min_bulk_density: the heap does not cover the mould's rim all round (lowest surface " +
        caseio::fmt_num((mould.height - lowest) * 1e3) +
        " mm below the rim near the wall): pour more mass or raise overfill");

  for (const char* k : {"g_level", "coarse_grain"})
    if (a[k].IsDefined()) res.add(k, rd.number(a, P, k, Dim::none));
  if (a["seed"].IsDefined()) res.add("seed", static_cast<double>(rd.integer_or(a, P, "seed", 1)));
  if (a["lift_speed"].IsDefined())
    res.add("lift_speed_mm_per_s", rd.number(a, P, "lift_speed", Dim::velocity) * 1e3);
  res.add("n_particles", static_cast<double>(p.size()));
  res.add("total_mass_g", initial_mass * 1e3);

  if (!out_dir.empty()) {
    const std::string path = out_dir + "/mould_profile.csv";
    std::ofstream f(path);
    if (!f) throw RunError("cannot write " + path);
    f << "z_low_m,z_high_m,packing_fraction\n";
    f.precision(10);
    const double dz = mould.height / static_cast<double>(slices);
    for (int64_t k = 0; k < slices; ++k) {
      const double z0 = static_cast<double>(k) * dz, z1 = z0 + dz;
      const MouldContent c = mould_content(p, mould, mould.radius, z0, z1);
      f << z0 << ',' << z1 << ',' << c.solid_volume / c.volume << '\n';
    }
  }
  return res;
}

}  // namespace sg::scenario
