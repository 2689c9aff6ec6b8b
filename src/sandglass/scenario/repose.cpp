#include "sandglass/scenario/repose.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/error.hpp"
#include "sandglass/scenario/fit.hpp"
#include "sandglass/scenario/heap_inputs.hpp"
#include "sandglass/scenario/inputs.hpp"

namespace sg::scenario {

using caseio::is_map;
using caseio::is_seq;
using caseio::Reader;
using namespace heap;  // NOLINT: the shared heap-scenario helpers
using caseio::require;

namespace {

// The interaction entry between materials a and b (either order), or an undefined node.
YAML::Node find_interaction(const YAML::Node& list, const std::string& a, const std::string& b) {
  if (!is_seq(list)) return YAML::Node();
  for (const auto& e : list) {
    const YAML::Node m = e["materials"];
    if (!is_seq(m) || m.size() != 2) continue;
    const std::string x = m[0].as<std::string>(""), y = m[1].as<std::string>("");
    if ((x == a && y == b) || (x == b && y == a)) return e;
  }
  return YAML::Node();
}
}  // namespace

YAML::Node expand_repose(const Reader& rd, const YAML::Node& root) {
  const YAML::Node s = root["scenario"];
  const std::string P = "scenario";
  rd.check_keys(s, P,
                {"type", "material", "wall_material", "g_level", "diameters", "mass_fractions",
                 "coarse_grain", "seed", "mass", "cylinder_diameter", "base_diameter",
                 "base_friction", "base_material", "lift_speed", "fill_time", "settle_time"});
  const HeapInputs in = read_heap_inputs(
      rd, root, s, "repose",
      "the scenario builds its own walls (the cylinder and the base; set their sizes in "
      "scenario:)");
  const double dmax = 2.0 * in.max_radius;
  auto len = [&](const char* k, double fallback) {
    const double v = rd.number_or(s, P, k, Dim::length, fallback);
    require(rd, v > 0.0, s[k], P + "." + k, "must be > 0");
    return v;
  };
  const double Rc = 0.5 * len("cylinder_diameter", 20.0 * in.mean_diameter);
  require(rd, 2.0 * Rc >= 4.0 * dmax, s["cylinder_diameter"], P + ".cylinder_diameter",
          "must be at least 4 of the largest diameters");
  const double Rb = 0.5 * len("base_diameter", 6.0 * Rc);
  require(rd, Rb >= 2.0 * Rc, s["base_diameter"], P + ".base_diameter",
          "must be at least twice the cylinder's diameter (the heap spreads)");
  const double mass =
      rd.number_or(s, P, "mass", Dim::mass, 0.6 * in.particle_density * kPi * Rc * Rc * 2.0 * Rc);
  require(rd, mass > 0.0, s["mass"], P + ".mass", "must be > 0");
  const auto count = static_cast<int64_t>(std::llround(mass / in.mean_mass));
  require(rd, count >= 1, s["mass"], P + ".mass", "is less than one bead");
  const double v = rd.number_or(s, P, "lift_speed", Dim::velocity, 10e-3 * std::sqrt(in.g_level));
  require(rd, v > 0.0, s["lift_speed"], P + ".lift_speed", "must be > 0");

  YAML::Node out = copy_without_scenario(root);
  out["gravity"] = vec3_node({0.0, 0.0, -in.g});
  // the rough base
  std::string base = "repose_base";
  if (s["base_material"].IsDefined()) {
    if (s["base_friction"].IsDefined())
      rd.fail(s["base_friction"], P + ".base_friction",
              "given together with base_material: the base material's interaction sets it");
    base = read_material(rd, root, s, "base_material", 0, "repose");
  } else {
    const double mu = rd.number_or(s, P, "base_friction", Dim::none, 1.0);
    require(rd, mu >= 0.0, s["base_friction"], P + ".base_friction", "must be >= 0");
    if (root["materials"][base].IsDefined())
      rd.fail(root["materials"][base], "materials." + base,
              "the repose scenario makes this material itself; rename yours");
    const YAML::Node pw = find_interaction(root["interactions"], in.material, in.wall_material);
    if (!pw.IsDefined())
      rd.fail(root, "interactions",
              "the repose scenario needs the interaction between '" + in.material + "' and '" +
                  in.wall_material + "' (its rough base copies it)");
    out["materials"][base] = YAML::Clone(root["materials"][in.wall_material]);
    YAML::Node bi = YAML::Clone(pw);
    YAML::Node pair(YAML::NodeType::Sequence);
    pair.SetStyle(YAML::EmitterStyle::Flow);
    pair.push_back(in.material), pair.push_back(base);
    bi["materials"] = pair;
    bi["static_friction"] = mu;
    bi["dynamic_friction"] = mu;
    out["interactions"].push_back(bi);
  }

  // the lattice in the tube's inscribed square, as high as it must be
  const double half = (Rc - in.max_radius) / std::sqrt(2.0) + in.max_radius - 0.1 * dmax;
  const Vec3 lo{-half, -half, 0.1 * dmax};
  const double per_layer =
      static_cast<double>(fill_capacity(in, lo, {half, half, lo.z + 1.5 * dmax}));
  if (per_layer < 1.0)
    rd.fail(s["cylinder_diameter"], P + ".cylinder_diameter", "too narrow to hold the beads");
  const double layers = std::ceil(static_cast<double>(count) / per_layer);
  const Vec3 hi{half, half, lo.z + layers * fill_spacing(in) + 2.2 * dmax};
  const double z_top = hi.z + dmax;
  // lift until the tube's bottom clears the settled column (packing 0.5 at the loosest)
  const double lift = mass / (0.5 * in.particle_density * kPi * Rc * Rc) + 2.0 * dmax;
  const double tg = 1.0 / std::sqrt(in.g_level);
  const double t_fill =
      rd.number_or(s, P, "fill_time", Dim::time, 1.2 * std::sqrt(2.0 * hi.z / in.g) + 0.15 * tg);
  const double t_settle = rd.number_or(s, P, "settle_time", Dim::time, 0.4 * tg);
  require(rd, t_fill > 0.0, s["fill_time"], P + ".fill_time", "must be > 0");
  require(rd, t_settle > 0.0, s["settle_time"], P + ".settle_time", "must be > 0");
  const double t_lift1 = t_fill + lift / v;
  const double t_end = t_lift1 + t_settle;

  YAML::Node fills(YAML::NodeType::Sequence);
  fills.push_back(fill_node(in, lo, hi, count));
  out["fill"] = fills;
  YAML::Node walls(YAML::NodeType::Sequence);
  {
    YAML::Node w(YAML::NodeType::Map);  // the base disc: a cone of negligible rise
    w["type"] = "cone";
    w["material"] = base;
    w["radius_bottom"] = 0.0;
    w["radius_top"] = Rb;
    w["bottom"] = -1e-4 * Rb;
    w["top"] = 0.0;
    walls.push_back(w);
  }
  {
    YAML::Node w(YAML::NodeType::Map);
    w["type"] = "cylinder";
    w["material"] = in.wall_material;
    w["radius"] = Rc;
    w["bottom"] = 0.0;
    w["top"] = z_top;
    YAML::Node seg(YAML::NodeType::Map);
    seg["type"] = "translate";
    seg["start"] = t_fill;
    seg["end"] = t_lift1;
    seg["velocity"] = vec3_node({0.0, 0.0, v});
    w["motion"].push_back(seg);
    walls.push_back(w);
  }
  out["walls"] = walls;
  YAML::Node dom(YAML::NodeType::Map);
  const double side = Rb + 2.0 * dmax;
  dom["min"] = vec3_node({-side, -side, -2.0 * dmax});
  dom["max"] = vec3_node({side, side, z_top + lift + 4.0 * dmax});
  dom["outside"] = "remove";
  out["domain"] = dom;
  merge_time_output(out, root, t_end, t_end / 50.0);

  YAML::Node a(YAML::NodeType::Map);
  a["type"] = "repose";
  a["base"] = vec3_node({0.0, 0.0, 0.0});
  a["extent"] = Rb;
  a["bin_width"] = in.mean_diameter;
  a["apex_margin"] = 2.0 * in.mean_diameter;
  a["toe_fraction"] = 0.15;
  a["g_level"] = in.g_level;
  a["coarse_grain"] = in.coarse_grain;
  a["seed"] = in.seed;
  out["analysis"] = a;
  return out;
}

ScenarioResults analyse_repose(const Reader& rd, const YAML::Node& a, const State& state,
                               double initial_mass, const std::string& out_dir) {
  const std::string P = "analysis";
  rd.check_keys(a, P,
                {"type", "base", "extent", "bin_width", "apex_margin", "toe_fraction", "g_level",
                 "coarse_grain", "seed"});
  const Vec3 base = rd.vec3_or(a, P, "base", Dim::length, {0, 0, 0});
  const double extent = rd.number(a, P, "extent", Dim::length);
  require(rd, extent > 0.0, a["extent"], P + ".extent", "must be > 0");
  const double bw = rd.number(a, P, "bin_width", Dim::length);
  require(rd, bw > 0.0 && bw < extent, a["bin_width"], P + ".bin_width",
          "must be > 0 and below extent");
  const double apex_margin = rd.number_or(a, P, "apex_margin", Dim::length, 0.0);
  require(rd, apex_margin >= 0.0, a["apex_margin"], P + ".apex_margin", "must be >= 0");
  const double toe = rd.number_or(a, P, "toe_fraction", Dim::none, 0.15);
  require(rd, toe >= 0.0 && toe < 1.0, a["toe_fraction"], P + ".toe_fraction", "must be in [0, 1)");

  const Particles& p = state.particles;
  std::vector<Vec3> x(p.x.size());
  for (size_t q = 0; q < x.size(); ++q) x[q] = p.x[q] - base;
  const int bins = std::max(2, static_cast<int>(std::lround(2.0 * extent / bw)));
  ScenarioResults res;
  res.texts.emplace_back("scenario", "repose");
  struct View {
    const char* a;
    const char* b;
    Vec3 axis;
    HeapFit fit;
  };
  View views[2] = {{"left", "right", {1, 0, 0}, {}}, {"front", "back", {0, 1, 0}, {}}};
  double sum = 0.0;
  int n = 0;
  // the one heap fit (fit.hpp): no walls (edge_margin 0: the extent is the base's), the toe below
  // toe_fraction of the highest surface point and the apex within apex_margin left out
  HeapProfileDef def;
  def.x_min = -extent, def.x_max = extent;
  def.bins = static_cast<size_t>(bins);
  def.apex_margin = apex_margin;
  def.min_bins = 2;
  for (View& vw : views) {
    std::vector<double> sx, top;
    side_view(x, p.radius, vw.axis, {0, 0, 1}, sx, top);
    def.min_height = -std::numeric_limits<double>::infinity();
    const HeapFit surface = fit_heap(sx, top, def);  // the highest surface point, for the toe
    def.min_height = std::isfinite(surface.z_apex) ? toe * std::max(0.0, surface.z_apex) : 0.0;
    vw.fit = fit_heap(sx, top, def);
    const bool l = std::isfinite(vw.fit.angle_left_deg), r = std::isfinite(vw.fit.angle_right_deg);
    if (l) sum += vw.fit.angle_left_deg, ++n;
    if (r) sum += vw.fit.angle_right_deg, ++n;
    res.add(std::string("angle_of_repose_") + vw.a + "_deg", vw.fit.angle_left_deg);
    res.add(std::string("angle_of_repose_") + vw.b + "_deg", vw.fit.angle_right_deg);
    if (!l || !r)
      res.warnings.push_back(std::string("repose: a flank of the ") + vw.a + "/" + vw.b +
                             " view has fewer than two surface bins to fit");
  }
  res.add("angle_of_repose_deg", n > 0 ? sum / n : std::nan(""));
  res.add("heap_height_mm", views[0].fit.z_apex * 1e3);
  res.add("left_r2", views[0].fit.left.r2);
  res.add("right_r2", views[0].fit.right.r2);
  for (const char* k : {"g_level", "coarse_grain"})
    if (a[k].IsDefined()) res.add(k, rd.number(a, P, k, Dim::none));
  if (a["seed"].IsDefined()) res.add("seed", static_cast<double>(rd.integer_or(a, P, "seed", 1)));
  res.add("n_particles", static_cast<double>(p.size()));
  res.add("total_mass_g", initial_mass * 1e3);

  if (!out_dir.empty()) {
    const std::string path = out_dir + "/heap_profile.csv";
    std::ofstream f(path);
    if (!f) throw RunError("cannot write " + path);
    f.precision(10);
    f << "view,x_m,height_m,used_left,used_right,fit_left_m,fit_right_m\n";
    for (const View& vw : views) {
      for (const HeapBin& b : vw.fit.bins) {
        const bool fl = std::isfinite(vw.fit.left.slope), fr = std::isfinite(vw.fit.right.slope);
        f << (vw.axis.x > 0 ? "x" : "y") << ',' << b.x << ',' << b.top << ','
          << int(fl && b.use == BinUse::left) << ',' << int(fr && b.use == BinUse::right) << ',';
        if (fl) f << vw.fit.left.intercept + vw.fit.left.slope * b.x;
        f << ',';
        if (fr) f << vw.fit.right.intercept + vw.fit.right.slope * b.x;
        f << '\n';
      }
    }
  }
  return res;
}

}  // namespace sg::scenario
