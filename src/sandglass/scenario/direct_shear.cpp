#include "sandglass/scenario/direct_shear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/error.hpp"
#include "sandglass/core/sphere.hpp"
#include "sandglass/insert/lattice.hpp"
#include "sandglass/io/json.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/io/yaml_reader.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/scenario/inputs.hpp"
#include "sandglass/scenario/scenario.hpp"
#include "sandglass/scenario/shear_analysis.hpp"

namespace sg::scenario {

using caseio::Reader;
using caseio::require;

const char* packing_name(Packing p) {
  return p == Packing::dense ? "dense" : "loose";
}

namespace {

// a scalar or a list of them, each read by f(node, key)
template <class F>
void one_or_list(const Reader& rd, const YAML::Node& v, const std::string& key, F&& f) {
  if (caseio::is_seq(v)) {
    if (v.size() == 0) rd.fail(v, key, "expected at least one value");
    for (size_t q = 0; q < v.size(); ++q) f(v[q], key + "[" + std::to_string(q) + "]");
  } else {
    f(v, key);
  }
}

}  // namespace

DirectShearSpec read_direct_shear(const YAML::Node& root, const std::string& file) {
  return read_direct_shear(Reader(file), root);
}

DirectShearSpec read_direct_shear(const Reader& rd, const YAML::Node& root) {
  DirectShearSpec s;
  s.file = rd.file();
  const YAML::Node sc = root["scenario"];
  const std::string P = "scenario";
  rd.check_keys(sc, P,
                {"type",
                 "packing",
                 "normal_stress",
                 "g_level",
                 "preparation_g_level",
                 "coarse_grain",
                 "seed",
                 "diameters",
                 "mass_fractions",
                 "box_length",
                 "box_width",
                 "lower_depth",
                 "height",
                 "gap",
                 "packing_estimate",
                 "shear_speed",
                 "inertial_number",
                 "band_thickness",
                 "shear_displacement",
                 "settle_time",
                 "consolidation_time",
                 "seating_stress",
                 "lid_max_speed",
                 "samples",
                 "residual_fraction",
                 "smoothing",
                 "material",
                 "wall_material"});
  if (rd.text(sc, P, "type") != "direct_shear")
    rd.fail(sc["type"], "scenario.type", "expected direct_shear");
  refuse_keys(rd, root, "direct_shear",
              {{"particles", "the scenario fills the box (scenario.height, packing_estimate)"},
               {"fill", "the scenario fills the box (scenario.height, packing_estimate)"},
               {"insert", "the scenario fills the box (scenario.height, packing_estimate)"},
               {"walls",
                "the scenario makes its own split box and lid (scenario.box_length, "
                "box_width, height, lower_depth, gap)"},
               {"phases", "the scenario runs a preparation and shear runs of its own"},
               {"probes", "the scenario records the walls' forces itself"},
               {"analysis", "the scenario writes its own analysis"},
               {"frame", "the direct_shear scenario runs in the laboratory frame"},
               {"domain", "the direct_shear scenario sets its own domain"}});
  if (caseio::is_map(root["time"]) && root["time"]["end"].IsDefined())
    rd.fail(root["time"]["end"], "time.end",
            "set by the direct_shear scenario (scenario.settle_time, consolidation_time, "
            "shear_displacement and shear_speed)");

  if (sc["packing"].IsDefined()) {
    s.packings.clear();
    one_or_list(rd, sc["packing"], P + ".packing", [&](const YAML::Node& v, const std::string& k) {
      if (!caseio::is_scalar(v) || (v.Scalar() != "loose" && v.Scalar() != "dense"))
        rd.fail(v, k, "expected loose or dense");
      const Packing p = v.Scalar() == "dense" ? Packing::dense : Packing::loose;
      if (std::find(s.packings.begin(), s.packings.end(), p) != s.packings.end())
        rd.fail(v, k, "packing given twice");
      s.packings.push_back(p);
    });
  }
  if (sc["normal_stress"].IsDefined()) {
    s.normal_stresses.clear();
    one_or_list(rd, sc["normal_stress"], P + ".normal_stress",
                [&](const YAML::Node& v, const std::string& k) {
                  const double x = rd.scalar(v, k, Dim::pressure);
                  require(rd, x > 0.0, v, k, "must be > 0");
                  for (double y : s.normal_stresses)
                    require(rd, std::fabs(x - y) > 1e-9 * x, v, k, "normal stress given twice");
                  s.normal_stresses.push_back(x);
                });
  }

  const GravityLevel gl = read_g_level(rd, root, sc, "direct_shear");
  s.g_level = gl.g_level;
  s.user_gravity = gl.from_gravity;
  s.preparation_g_level = rd.number_or(sc, P, "preparation_g_level", Dim::none, s.g_level);
  require(rd, s.preparation_g_level > 0.0, sc["preparation_g_level"],
          "scenario.preparation_g_level", "must be > 0 (the packing is made by deposition)");

  const int64_t k = rd.integer_or(sc, P, "coarse_grain", 1);
  require(rd, k >= 1 && k <= 1000, sc["coarse_grain"], "scenario.coarse_grain",
          "must be a whole number in [1, 1000]");
  s.coarse_grain = static_cast<int>(k);
  check_adhesion_coarse_grain(rd, root, static_cast<double>(k));
  s.seed = rd.integer_or(sc, P, "seed", 1);

  const insert::SizeDistribution sizes = read_sizes(rd, sc);
  s.diameters = sizes.diameters;
  s.mass_fractions = sizes.mass_fractions;
  s.d_mean = 0.0;
  for (size_t q = 0; q < s.diameters.size(); ++q)
    s.d_mean += s.mass_fractions[q] * s.diameters[q] * s.coarse_grain;
  const double d = s.d_mean;

  auto length = [&](const char* key, double fallback, bool zero_ok) {
    const double v = rd.number_or(sc, P, key, Dim::length, fallback);
    require(rd, zero_ok ? v >= 0.0 : v > 0.0, sc[key], P + "." + key,
            zero_ok ? "must be >= 0" : "must be > 0");
    return v;
  };
  s.length = length("box_length", 30.0 * d, false);
  s.width = length("box_width", 20.0 * d, false);
  s.height = length("height", 16.0 * d, false);
  s.lower_depth = length("lower_depth", 0.5 * s.height, false);
  const double d_min = *std::min_element(s.diameters.begin(), s.diameters.end()) * s.coarse_grain;
  // an opening between the halves keeps the beads at the shear plane from being pinched between
  // the edges of the two boxes; below half the smallest diameter no bead passes through it
  s.gap = length("gap", 0.4 * d_min, true);
  const double d_max = *std::max_element(s.diameters.begin(), s.diameters.end()) * s.coarse_grain;
  require(rd, s.gap < 0.5 * d_min, sc["gap"], "scenario.gap",
          "must be below half the smallest diameter (" + caseio::fmt_num(0.5 * d_min) +
              " m), or particles leak between the halves");
  require(rd, s.length >= 5.0 * d_max && s.width >= 5.0 * d_max,
          sc[s.length < 5.0 * d_max ? "box_length" : "box_width"],
          s.length < 5.0 * d_max ? "scenario.box_length" : "scenario.box_width",
          "must be at least 5 of the largest diameters (" + caseio::fmt_num(5.0 * d_max) + " m)");
  require(rd, s.lower_depth >= 2.0 * d_max && s.lower_depth <= s.height - 2.0 * d_max,
          sc["lower_depth"], "scenario.lower_depth",
          "the shear plane must lie at least 2 largest diameters inside the specimen height " +
              caseio::fmt_num(s.height) + " m");
  s.packing_estimate = rd.number_or(sc, P, "packing_estimate", Dim::none, 0.6);
  require(rd, s.packing_estimate > 0.3 && s.packing_estimate < 0.75, sc["packing_estimate"],
          "scenario.packing_estimate", "must be in (0.3, 0.75)");

  // materials: the particles' and the walls' (contract: first and second material)
  s.material = read_material(rd, root, sc, "material", 0, "direct_shear");
  s.wall_material = read_material(rd, root, sc, "wall_material", 1, "direct_shear");
  const double rho = material_density(rd, root, s.material);

  const double sigma_min = *std::min_element(s.normal_stresses.begin(), s.normal_stresses.end());
  s.band_thickness = length("band_thickness", 10.0 * d, false);
  s.inertial_number = rd.number_or(sc, P, "inertial_number", Dim::none, 1e-3);
  require(rd, s.inertial_number > 0.0 && s.inertial_number <= 0.1, sc["inertial_number"],
          "scenario.inertial_number", "must be in (0, 0.1] (quasi-static shearing)");
  if (sc["shear_speed"].IsDefined() && sc["inertial_number"].IsDefined())
    rd.fail(sc["shear_speed"], "scenario.shear_speed",
            "give shear_speed or inertial_number, not both");
  s.shear_speed =
      rd.number_or(sc, P, "shear_speed", Dim::velocity,
                   s.inertial_number * s.band_thickness / d * std::sqrt(sigma_min / rho));
  require(rd, s.shear_speed > 0.0, sc["shear_speed"], "scenario.shear_speed", "must be > 0");
  s.shear_displacement = length("shear_displacement", 0.2 * s.length, false);
  require(rd, s.shear_displacement <= 0.5 * s.length, sc["shear_displacement"],
          "scenario.shear_displacement", "must be at most half the box length");
  auto duration = [&](const char* key, double fallback) {
    const double v = rd.number_or(sc, P, key, Dim::time, fallback);
    require(rd, v > 0.0, sc[key], P + "." + key, "must be > 0");
    return v;
  };
  // deposition: the lattice falls about its own height (estimated below in preparation_case:
  // about 2.2 x the specimen height); twice the free-fall time plus 0.1 s to come to rest
  const double g_prep = s.preparation_g_level * kG0;
  s.settle_time = duration("settle_time", 2.0 * std::sqrt(2.0 * 2.2 * s.height / g_prep) + 0.1);
  s.consolidation_time = duration("consolidation_time", 0.05);
  s.seating_stress = rd.number_or(sc, P, "seating_stress", Dim::pressure, 0.1 * sigma_min);
  require(rd, s.seating_stress > 0.0 && s.seating_stress < sigma_min, sc["seating_stress"],
          "scenario.seating_stress", "must be > 0 and below the smallest normal stress");
  s.lid_max_speed = rd.number_or(sc, P, "lid_max_speed", Dim::velocity, 0.05);
  require(rd, s.lid_max_speed > 0.0, sc["lid_max_speed"], "scenario.lid_max_speed", "must be > 0");
  const int64_t n = rd.integer_or(sc, P, "samples", 200);
  require(rd, n >= 10 && n <= 100000, sc["samples"], "scenario.samples", "must be in [10, 100000]");
  s.samples = static_cast<int>(n);
  s.residual_fraction = rd.number_or(sc, P, "residual_fraction", Dim::none, 0.25);
  require(rd, s.residual_fraction > 0.0 && s.residual_fraction <= 0.5, sc["residual_fraction"],
          "scenario.residual_fraction", "must be in (0, 0.5]");
  s.smoothing = length("smoothing", 0.5 * d, true);
  return s;
}

namespace {

// A map holding the same child nodes as n (the user's nodes, with their lines and --set
// origins), to add and replace keys in without touching n.
YAML::Node shallow_map(const YAML::Node& n) {
  YAML::Node m(YAML::NodeType::Map);
  for (const auto& kv : n) m[kv.first] = kv.second;
  m.SetStyle(n.Style());
  return m;
}

// m[key] = v with a node of its own: assigning a scalar to a shared node would change the
// user's node (and so every later sub-case)
template <class T>
void put(YAML::Node m, const char* key, const T& v) {
  m.remove(key);
  m[key] = v;
}

// The user's case without the scenario block: materials, interactions, time settings, neighbor,
// guards, output flags stay theirs, as the user's own nodes, so that an error in them names the
// user's file line (or --set); the sections the sub-cases write into are maps of their own.
YAML::Node base_case(const YAML::Node& root, int coarse_grain) {
  YAML::Node c(YAML::NodeType::Map);
  for (const auto& kv : root)
    if (!(caseio::is_scalar(kv.first) && kv.first.Scalar() == "scenario")) c[kv.first] = kv.second;
  for (const char* k : {"time", "output", "checkpoint", "neighbor", "guards"})
    if (caseio::is_map(root[k])) c[k] = shallow_map(root[k]);
  if (caseio::is_seq(root["interactions"])) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (const YAML::Node& e : root["interactions"]) {
      YAML::Node m = caseio::is_map(e) ? shallow_map(e) : e;
      // a real bead's adhesion (checked by read_direct_shear): the beads' coarse grain with it
      if (caseio::is_map(e) && caseio::is_map(e["adhesion"]) &&
          caseio::is_scalar(e["adhesion"]["model"]) && e["adhesion"]["model"].Scalar() != "none" &&
          !e["adhesion"]["coarse_grain"].IsDefined()) {
        YAML::Node a = shallow_map(e["adhesion"]);
        a["coarse_grain"] = coarse_grain;
        m["adhesion"] = a;
      }
      seq.push_back(m);
    }
    c["interactions"] = seq;
  }
  return c;
}

// walls 0-2: lower box (open top), upper box (open bottom; its closed top far above the
// specimen, never reached), lip (a plate beyond x = L at the shear plane, so that the part of
// the upper half that moves past the lower box keeps a floor)
YAML::Node box_walls(const DirectShearSpec& s, double upper_top, double shear_start,
                     double shear_end) {
  const double L = s.length, W = s.width, H = s.lower_depth, d = s.d_mean;
  YAML::Node walls(YAML::NodeType::Sequence);
  YAML::Node lower;
  lower["type"] = "box";
  lower["material"] = s.wall_material;
  lower["min"] = vec3_node({0, 0, 0});
  lower["max"] = vec3_node({L, W, H});
  lower["open_top"] = true;
  walls.push_back(lower);
  YAML::Node upper;
  upper["type"] = "box";
  upper["material"] = s.wall_material;
  // built as [0, L] x [-W, 0] x [-h, 0] open at z = 0, turned over about x
  const double z0 = H + s.gap;
  upper["min"] = vec3_node({0, -W, -(upper_top - z0)});
  upper["max"] = vec3_node({L, 0, 0});
  upper["open_top"] = true;
  YAML::Node tr;
  tr["rotate"]["axis"] = vec3_node({1, 0, 0});
  tr["rotate"]["angle"] = "180 deg";
  tr["translate"] = vec3_node({0, 0, z0});
  upper["transform"] = tr;
  if (shear_end > shear_start) {
    YAML::Node seg;
    seg["type"] = "translate";
    seg["start"] = number_node(shear_start);
    seg["end"] = number_node(shear_end);
    seg["velocity"] = vec3_node({s.shear_speed, 0, 0});
    seg["frame"] = "world";
    upper["motion"].push_back(seg);
  }
  walls.push_back(upper);
  YAML::Node lip;
  lip["type"] = "box";
  lip["material"] = s.wall_material;
  lip["min"] = vec3_node({L + 0.05 * d, 0, H - 0.5 * d});
  lip["max"] = vec3_node({L + s.shear_displacement + 2.0 * d, W, H});
  walls.push_back(lip);
  return walls;
}

// wall 3: the lid, a plane facing down with a servo holding `stress` over L x W
YAML::Node lid_wall(const DirectShearSpec& s, double z, double stress, double max_speed) {
  YAML::Node lid;
  lid["type"] = "plane";
  lid["material"] = s.wall_material;
  lid["point"] = vec3_node({0.5 * s.length, 0.5 * s.width, z});
  lid["normal"] = vec3_node({0, 0, -1});
  lid["servo"]["stress"] = number_node(stress);
  lid["servo"]["area"] = number_node(s.length * s.width);
  lid["servo"]["max_speed"] = number_node(max_speed);
  return lid;
}

// number-mean particle volume of the size distribution (after coarse graining)
double mean_volume(const DirectShearSpec& s) {
  double inv = 0.0;
  for (size_t q = 0; q < s.diameters.size(); ++q) {
    const double dk = s.diameters[q] * s.coarse_grain;
    inv += s.mass_fractions[q] / sphere_volume(0.5 * dk);
  }
  return 1.0 / inv;
}

struct Lattice {
  double spacing = 0.0, top = 0.0;
  int64_t count = 0;
};
Lattice lattice(const DirectShearSpec& s) {
  Lattice l;
  const double r_max =
      0.5 * s.coarse_grain * *std::max_element(s.diameters.begin(), s.diameters.end());
  l.spacing = 2.2 * r_max;
  const double jitter = 0.05 * r_max;
  l.count = static_cast<int64_t>(
      std::llround(s.packing_estimate * s.length * s.width * s.height / mean_volume(s)));
  const double e = 0.02 * r_max;            // clearance from the walls
  const auto per_axis = [&](double span) {  // the fill block's rule, clear of the walls by e
    return static_cast<int64_t>(insert::lattice_sites(span - 2.0 * e, r_max, jitter, l.spacing));
  };
  const int64_t per_layer = per_axis(s.length) * per_axis(s.width);
  const int64_t layers = (l.count + per_layer - 1) / per_layer;
  l.top = e + 2.0 * (r_max + jitter) + static_cast<double>(layers - 1) * l.spacing + e;
  return l;
}

double upper_top(const DirectShearSpec& s) {
  return std::max(lattice(s).top, s.height) + 2.0 * s.d_mean;
}

}  // namespace

double preparation_lid_z(const DirectShearSpec& s) {
  return upper_top(s) - 0.5 * s.d_mean;
}

double preparation_lid_speed(const DirectShearSpec& s) {
  return 2.0 * (preparation_lid_z(s) - s.height) / s.settle_time;
}

namespace {

void output_block(YAML::Node& c, double interval, bool vtk) {
  YAML::Node o = c["output"].IsDefined() ? c["output"] : YAML::Node(YAML::NodeType::Map);
  o.remove("directory");  // the driver gives every sub-run its own directory
  put(o, "interval", number_node(interval));
  if (!o["particles_csv"].IsDefined()) o["particles_csv"] = false;
  if (!o["contacts_csv"].IsDefined()) o["contacts_csv"] = false;
  put(o, "walls_csv", true);
  if (!vtk) put(o, "vtk", false);
  c["output"] = o;
  put(c["checkpoint"], "enabled", false);
}

void domain_block(YAML::Node& c, const DirectShearSpec& s) {
  // particles that leave the box (they should not) are taken out and counted in `removed`
  const double m = 4.0 * s.d_mean;
  c["domain"]["min"] = vec3_node({-m, -m, -m});
  c["domain"]["max"] =
      vec3_node({s.length + s.shear_displacement + m, s.width + m, upper_top(s) + m});
  c["domain"]["outside"] = "remove";
}

}  // namespace

YAML::Node preparation_case(const YAML::Node& root, const DirectShearSpec& s, Packing p) {
  YAML::Node c = base_case(root, s.coarse_grain);
  put(c["time"], "end", number_node(s.settle_time));
  c["gravity"] = vec3_node({0, 0, -s.preparation_g_level * kG0});
  if (p == Packing::dense) {
    // dense: deposited without friction and rolling resistance (the particles slide into the
    // voids), then sheared with the case's own interactions
    YAML::Node inter = c["interactions"];
    for (size_t q = 0; q < inter.size(); ++q) {
      YAML::Node e = inter[q];
      put(e, "static_friction", 0);
      put(e, "dynamic_friction", 0);
      e.remove("rolling");
    }
  }
  const Lattice l = lattice(s);
  const double r_max =
      0.5 * s.coarse_grain * *std::max_element(s.diameters.begin(), s.diameters.end());
  const double e = 0.02 * r_max;
  YAML::Node f;
  f["material"] = s.material;
  for (double dk : s.diameters) f["radii"].push_back(number_node(0.5 * dk * s.coarse_grain));
  for (double w : s.mass_fractions) f["mass_fractions"].push_back(number_node(w));
  f["radii"].SetStyle(YAML::EmitterStyle::Flow);
  f["mass_fractions"].SetStyle(YAML::EmitterStyle::Flow);
  f["min"] = vec3_node({e, e, e});
  f["max"] = vec3_node({s.length - e, s.width - e, l.top});
  f["spacing"] = number_node(l.spacing);
  f["jitter"] = number_node(0.05 * r_max);
  f["seed"] = s.seed;
  f["count"] = l.count;
  c["fill"].push_back(f);
  YAML::Node walls = box_walls(s, upper_top(s), 0.0, 0.0);
  // the lid comes down at a speed that reaches the bed by half the settle time and seats on it
  // with seating_stress, so that the top of the packing is in contact with it at many points
  // before the shear run loads it
  walls.push_back(lid_wall(s, preparation_lid_z(s), s.seating_stress, preparation_lid_speed(s)));
  c["walls"] = walls;
  domain_block(c, s);
  output_block(c, s.settle_time / 10.0, true);
  return c;
}

YAML::Node shear_case(const YAML::Node& root, const DirectShearSpec& s, double sigma, double lid_z,
                      double dt) {
  YAML::Node c = base_case(root, s.coarse_grain);
  const double t_shear = s.shear_displacement / s.shear_speed;
  const double t0 = s.consolidation_time, t1 = t0 + t_shear;
  put(c["time"], "end", number_node(t1));
  put(c["time"], "step", number_node(dt));
  c["time"].remove("rayleigh_fraction");
  c["gravity"] = vec3_node({0, 0, -s.g_level * kG0});
  // the motion runs a little past the end, so that the last step still moves
  YAML::Node walls = box_walls(s, upper_top(s), t0, t1 + 10.0 * dt);
  YAML::Node lid = lid_wall(s, lid_z, sigma, s.lid_max_speed);
  lid["motion"] = walls[1]["motion"];  // the lid rides with the upper half
  walls.push_back(lid);
  c["walls"] = walls;
  domain_block(c, s);
  if (!(caseio::is_map(c["neighbor"]) && c["neighbor"]["skin"].IsDefined()))
    c["neighbor"]["skin"] = number_node(0.4 * 0.5 * s.coarse_grain *
                                        *std::max_element(s.diameters.begin(), s.diameters.end()));
  // the soft Table 1 beads (E = 20 MPa) under kPa stresses: at the peak of a dense packing the
  // strongest chains overlap by 10-12 % of the smaller radius, above the default guard (10 %)
  if (!(caseio::is_map(c["guards"]) && c["guards"]["max_overlap_fraction"].IsDefined()))
    c["guards"]["max_overlap_fraction"] = 0.25;
  output_block(c, t_shear / s.samples, false);
  return c;
}

std::string preparation_dir_name(Packing p) {
  return std::string("prep_") + packing_name(p);
}

namespace {
std::string sigma_tag(double sigma) {
  char b[40];
  std::snprintf(b, sizeof b, "%gkPa", sigma / 1000.0);
  return b;
}
}  // namespace

std::string shear_dir_name(Packing p, double sigma) {
  return std::string(packing_name(p)) + "_" + sigma_tag(sigma);
}

std::string expand_direct_shear(const Reader& rd, const YAML::Node& root,
                                const std::string& base_dir) {
  const DirectShearSpec s = read_direct_shear(rd, root);
  const std::string out = direct_shear_out_dir(root, base_dir);
  std::ostringstream os;
  for (Packing p : s.packings) {
    const YAML::Node prep = preparation_case(root, s, p);
    const Case a = load_case_tree(rd, prep, rd.file(), base_dir);  // checked, and its step
    os << "---\n# sub-run " << preparation_dir_name(p) << " (directory " << out << "/"
       << preparation_dir_name(p) << "/): deposition of the " << packing_name(p)
       << " packing; this document runs as it is\n"
       << emit_case_yaml(prep);
    for (double sigma : s.normal_stresses) {
      const YAML::Node shear = shear_case(root, s, sigma, s.height, a.model.dt);
      load_case_tree(rd, shear, rd.file(), base_dir);
      os << "---\n# sub-run " << shear_dir_name(p, sigma) << " (directory " << out << "/"
         << shear_dir_name(p, sigma) << "/): shear of the " << packing_name(p) << " packing at "
         << sigma << " Pa; the driver starts it from the final state of " << preparation_dir_name(p)
         << " (particles and contact springs) with the lid (walls[3].point) where the preparation "
            "left it, here the nominal specimen height\n"
         << emit_case_yaml(shear);
    }
  }
  return os.str();
}

void check_direct_shear(const Reader& rd, const YAML::Node& root, const std::string& base_dir) {
  expand_direct_shear(rd, root, base_dir);  // every sub-case read as a run reads it
}

std::string direct_shear_out_dir(const YAML::Node& root, const std::string& base_dir) {
  std::string d = OutputDef{}.directory;
  if (caseio::is_map(root["output"]) && caseio::is_scalar(root["output"]["directory"]))
    d = root["output"]["directory"].Scalar();
  return results_directory(d, base_dir);
}

// ------------------------------------------------------------------ outputs -> results

std::vector<ShearBoxRecord> read_shear_box_walls(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RunError("cannot read " + path);
  std::string line;
  std::getline(in, line);  // time,wall,fx,fy,fz,tx,ty,tz,x,y,z
  std::vector<ShearBoxRecord> out;
  while (std::getline(in, line)) {
    double v[11];
    std::istringstream ls(line);
    std::string cell;
    int q = 0;
    while (q < 11 && std::getline(ls, cell, ',')) v[q++] = std::strtod(cell.c_str(), nullptr);
    if (q < 11) continue;
    if (out.empty() || out.back().time != v[0]) {
      out.emplace_back();
      out.back().time = v[0];
    }
    ShearBoxRecord& r = out.back();
    const int w = static_cast<int>(v[1]);
    if (w == 1) {
      r.upper_fx = v[2];
      r.upper_fz = v[4];
      r.upper_x = v[8];
    } else if (w == 3) {
      r.lid_fx = v[2];
      r.lid_fz = v[4];
      r.lid_z = v[10];
    }
  }
  return out;
}

namespace {

struct RunResult {
  Packing packing = Packing::dense;
  double sigma_target = 0.0;
  std::string dir;
  std::string status;
  ShearStrength strength;
  double inertial = 0.0;
  double packing_fraction_start = 0.0, packing_fraction_end = 0.0;
  double dilation = 0.0;
  double wall_seconds = 0.0;
  size_t n_removed = 0;
};

// What the sub-runs add up to, for the scenario's summary.json.
struct Totals {
  int64_t steps = 0;
  double simulated_time = 0.0, time_step = 0.0;
  int threads = 1;
  std::string simd;
  int64_t removed = 0;
  size_t n_particles = 0;
  double mass = 0.0;
  void add(const RunSummary& r) {
    steps += r.steps;
    simulated_time += r.simulated_time;
    threads = r.threads;
    simd = r.simd;
    removed += r.n_removed;
  }
};

// A completed shear run's strengths, stresses and packing, as named numbers (its summary.json
// and its row of the scenario's "runs" table).
std::vector<std::pair<std::string, double>> strength_fields(const RunResult& r) {
  return {{"peak_shear_strength_pa", r.strength.peak},
          {"peak_normal_stress_pa", r.strength.peak_normal_stress},
          {"peak_displacement_m", r.strength.peak_displacement},
          {"residual_shear_strength_pa", r.strength.residual},
          {"residual_normal_stress_pa", r.strength.residual_normal_stress},
          {"residual_std_pa", r.strength.residual_std},
          {"inertial_number", r.inertial},
          {"packing_fraction_start", r.packing_fraction_start},
          {"packing_fraction_end", r.packing_fraction_end},
          {"dilation_m", r.dilation}};
}

// soft: a missing python3 or matplotlib gives a warning, not an error
void plot(const std::string& dir, std::vector<std::string>& warnings) {
  RunSummary s;
  run_plot_script("plot_shear.py", dir, s);
  for (std::string& w : s.warnings) warnings.push_back(std::move(w));
}

// The preparation of one packing: its sub-case run in out_dir/prep_<packing>/, its final state
// (particles and contact springs) left in a.state. Returns the lid's height where the
// preparation left it, and books the packing's fraction and warnings.
double prepare(const Reader& rd, const YAML::Node& root, const DirectShearSpec& s, Packing p,
               const std::string& base_dir, const std::string& out_dir, const RunOptions& options,
               Case& a, double& packing_fraction, Totals& totals,
               std::vector<std::string>& warnings) {
  const std::string prep_dir = out_dir + "/" + preparation_dir_name(p);
  std::filesystem::create_directories(prep_dir);
  a = load_case_tree(rd, preparation_case(root, s, p), prep_dir + "/case.yaml", base_dir);
  write_file_atomic(prep_dir + "/case.yaml", a.text);
  RunOptions o = options;
  o.out_dir = prep_dir;
  std::fprintf(stderr, "sandglass: direct shear: preparing the %s packing (%zu particles)\n",
               packing_name(p), a.state.particles.size());
  const RunSummary ps = run_case(a, o);
  totals.add(ps);
  const Particles& pp = a.state.particles;
  // the lid where the preparation left it (its servo offset is along its normal, -z)
  const double lid_z = preparation_lid_z(s) - a.state.wall_offset[3];
  const std::string tag = std::string(packing_name(p)) + " preparation";
  for (const std::string& w : ps.warnings) warnings.push_back(tag + ": " + w);
  double ke = 0.0, mass = 0.0, z_top = 0.0, vol = 0.0;
  for (size_t q = 0; q < pp.size(); ++q) {
    ke += 0.5 * pp.mass[q] * norm2(pp.v[q]);
    mass += pp.mass[q];
    vol += sphere_volume(pp.radius[q]);
    z_top = std::max(z_top, pp.x[q].z + pp.radius[q]);
  }
  totals.n_particles = pp.size();
  totals.mass = mass;
  packing_fraction = vol / (s.length * s.width * lid_z);
  if (ps.n_removed > 0)
    warnings.push_back(tag + ": " + std::to_string(ps.n_removed) + " particles left the box");
  const double ke_per = pp.size() ? ke / static_cast<double>(pp.size()) : 0.0;
  // at rest: kinetic energy per particle below 1e-3 of m g d (the energy of a fall by 1e-3 d)
  const double scale = mass / static_cast<double>(std::max<size_t>(pp.size(), 1)) *
                       s.preparation_g_level * kG0 * s.d_mean;
  if (ke_per > 1e-3 * scale)
    warnings.push_back(tag + " ends with a kinetic energy of " + json_number(ke_per) +
                       " J per particle (" + json_number(ke_per / scale) +
                       " m g d): raise scenario.settle_time");
  if (lid_z > z_top + 0.05 * s.d_mean || lid_z < s.lower_depth + 2.0 * s.d_mean)
    warnings.push_back(tag + ": the lid at " + json_number(lid_z) +
                       " m did not seat on the bed (highest bead top " + json_number(z_top) +
                       " m); raise scenario.settle_time");
  return lid_z;
}

// One shear run of the prepared packing a at normal stress sigma, in out_dir/<packing>_<sigma>/:
// its curve (shear.csv), strength and results (in its summary.json), its plot.
RunResult shear(const Reader& rd, const YAML::Node& root, const DirectShearSpec& s, Packing p,
                double sigma, const Case& a, double lid_z, double rho, const std::string& base_dir,
                const std::string& out_dir, const RunOptions& options, Totals& totals,
                std::vector<std::string>& warnings) {
  RunResult r;
  r.packing = p;
  r.sigma_target = sigma;
  r.dir = out_dir + "/" + shear_dir_name(p, sigma);
  std::filesystem::create_directories(r.dir);
  Case b = load_case_tree(rd, shear_case(root, s, sigma, lid_z, a.model.dt), r.dir + "/case.yaml",
                          base_dir);
  write_file_atomic(r.dir + "/case.yaml", "# shear run: starts from the final state of ../" +
                                              preparation_dir_name(p) +
                                              " (particles and contact springs)\n" + b.text);
  b.state = a.state;  // the prepared packing, springs included; walls 0-3 are the same
  b.state.time = 0.0;
  b.state.step = 0;
  b.state.wall_offset.clear();
  b.state.wall_offset_rate.clear();
  b.state.energy = {};  // the run's own balance, from its start
  // weight above the shear plane and particle volume, at the start of the run
  double w_up = 0.0, v_all = 0.0;
  for (size_t q = 0; q < b.state.particles.size(); ++q) {
    v_all += sphere_volume(b.state.particles.radius[q]);
    if (b.state.particles.x[q].z > s.lower_depth + 0.5 * s.gap)
      w_up += b.state.particles.mass[q] * s.g_level * kG0;
  }
  RunOptions o = options;
  o.out_dir = r.dir;
  std::fprintf(stderr, "sandglass: direct shear: %s packing at %g Pa\n", packing_name(p), sigma);
  RunSummary bs;
  try {
    bs = run_case(b, o);
  } catch (const RunError& err) {
    r.status = "failed";
    warnings.push_back(r.dir + ": " + err.what());
    return r;
  }
  totals.add(bs);
  totals.time_step = b.model.dt;
  {  // VTK of particles and walls at the end of the shear (the preparation has its series)
    OutputDef def;
    def.particles_csv = def.contacts_csv = def.walls_csv = false;
    def.vtk = true;
    OutputWriter snap(r.dir + "/vtk_end", def, nullptr);
    snap.record(b.model, b.state, {});
    snap.finish();
  }
  r.status = bs.status;
  r.wall_seconds = bs.wall_seconds;
  r.n_removed = static_cast<size_t>(bs.n_removed);
  for (const std::string& w : bs.warnings) warnings.push_back(r.dir + ": " + w);
  if (bs.status != "completed") return r;
  ShearBoxConstants k;
  k.area = s.length * s.width;
  k.upper_weight = w_up;
  k.particle_volume = v_all;
  k.floor_z = 0.0;  // the lid is at lid_z with offset 0 at the start of the run
  k.shear_start_time = s.consolidation_time;
  const std::vector<ShearSample> curve = shear_curve(read_shear_box_walls(r.dir + "/walls.csv"), k);
  write_file_atomic(r.dir + "/shear.csv", shear_csv(curve));
  r.strength = shear_strength(curve, s.smoothing, s.residual_fraction);
  r.inertial = inertial_number(s.shear_speed, s.band_thickness, s.d_mean, rho,
                               r.strength.residual_normal_stress);
  r.packing_fraction_start = curve.front().packing_fraction;
  r.packing_fraction_end = curve.back().packing_fraction;
  r.dilation = curve.back().vertical_displacement;
  // this run's results in its summary.json (flat keys, units in the names)
  bs.result_texts = {{"scenario", "direct_shear"}, {"packing", packing_name(p)}};
  bs.results = {{"normal_stress_target_pa", sigma}};
  for (const auto& kv : strength_fields(r)) bs.results.push_back(kv);
  bs.results.insert(bs.results.end(), {{"shear_speed_m_per_s", s.shear_speed},
                                       {"g_level", s.g_level},
                                       {"coarse_grain", static_cast<double>(s.coarse_grain)},
                                       {"seed", static_cast<double>(s.seed)},
                                       {"total_mass_g", totals.mass * 1e3}});
  write_summary(r.dir, bs);
  plot(r.dir, warnings);
  return r;
}

// One row of the summary's "runs" table.
RunSummary::JsonFields run_row(const RunResult& r) {
  RunSummary::JsonFields f = {
      {"packing", json_string(packing_name(r.packing))},
      {"normal_stress_target_pa", json_number(r.sigma_target)},
      {"directory", json_string(std::filesystem::path(r.dir).filename().string())},
      {"status", json_string(r.status)}};
  if (r.status != "completed") return f;
  for (const auto& [key, v] : strength_fields(r)) f.emplace_back(key, json_number(v));
  f.emplace_back("wall_seconds", json_number(r.wall_seconds));
  f.emplace_back("removed", std::to_string(r.n_removed));
  return f;
}

// The scenario's summary.json (the common writer): the sub-runs' totals, the scenario's settings
// and results as flat keys, the Mohr-Coulomb lines per packing, and the table of runs.
RunSummary scenario_summary(const DirectShearSpec& s, const std::vector<RunResult>& runs,
                            const std::map<Packing, double>& prep_fraction, const Totals& t,
                            const std::string& status, double wall_seconds,
                            std::vector<std::string> warnings) {
  RunSummary out;
  out.status = status;
  out.wall_seconds = wall_seconds;
  out.n_particles = t.n_particles;
  out.steps = t.steps;
  out.simulated_time = t.simulated_time;
  out.time_step = t.time_step;
  out.threads = t.threads;
  out.simd = t.simd;
  out.n_removed = t.removed;
  out.particle_steps_per_second =
      wall_seconds > 0.0
          ? static_cast<double>(t.steps) * static_cast<double>(t.n_particles) / wall_seconds
          : 0.0;
  out.result_texts = {{"scenario", "direct_shear"}};
  out.results = {{"g_level", s.g_level},
                 {"preparation_g_level", s.preparation_g_level},
                 {"coarse_grain", static_cast<double>(s.coarse_grain)},
                 {"seed", static_cast<double>(s.seed)},
                 {"total_mass_g", t.mass * 1e3},
                 {"mean_diameter_m", s.d_mean},
                 {"box_length_m", s.length},
                 {"box_width_m", s.width},
                 {"lower_depth_m", s.lower_depth},
                 {"shear_speed_m_per_s", s.shear_speed},
                 {"shear_displacement_m", s.shear_displacement},
                 {"band_thickness_m", s.band_thickness},
                 {"residual_fraction", s.residual_fraction}};
  if (!runs.empty() && runs[0].status == "completed") {
    out.results.emplace_back("peak_shear_strength_pa", runs[0].strength.peak);
    out.results.emplace_back("residual_shear_strength_pa", runs[0].strength.residual);
    double i_max = 0.0;
    for (const RunResult& r : runs) i_max = std::max(i_max, r.inertial);
    out.results.emplace_back("inertial_number", i_max);
  }
  for (const auto& [p, phi] : prep_fraction)
    out.results.emplace_back(std::string(packing_name(p)) + "_prepared_packing_fraction", phi);
  // the Mohr-Coulomb lines, per packing
  std::vector<PackingStrengths> strengths;
  for (Packing p : s.packings) {
    PackingStrengths ps{packing_name(p), {}};
    for (const RunResult& r : runs)
      if (r.packing == p && r.status == "completed") ps.runs.push_back(r.strength);
    strengths.push_back(std::move(ps));
  }
  const auto mc = mohr_coulomb_results(strengths);
  for (const auto& [key, v] : mc) out.results.emplace_back(key, v);
  if (mc.empty()) warnings.push_back("no Mohr-Coulomb fit: it needs two normal stresses or more");
  std::vector<RunSummary::JsonFields> rows;
  for (const RunResult& r : runs) rows.push_back(run_row(r));
  out.tables.emplace_back("runs", std::move(rows));
  out.warnings = std::move(warnings);
  return out;
}

}  // namespace

DirectShearOutcome run_direct_shear(const YAML::Node& root, const std::string& file,
                                    const std::string& out_dir, const RunOptions& options) {
  const auto parent = std::filesystem::path(file).parent_path();
  return run_direct_shear(Reader(file), root, parent.empty() ? "." : parent.string(), out_dir,
                          options);
}

DirectShearOutcome run_direct_shear(const Reader& rd, const YAML::Node& root,
                                    const std::string& base_dir, const std::string& out_dir,
                                    const RunOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  check_direct_shear(rd, root, base_dir);  // every sub-case, before anything runs or is written
  const DirectShearSpec s = read_direct_shear(rd, root);
  std::filesystem::create_directories(out_dir);
  const double rho = material_density(rd, root, s.material);
  std::vector<RunResult> runs;
  std::vector<std::string> warnings;
  Totals totals;
  DirectShearOutcome outcome;
  std::map<Packing, double> prep_fraction;

  for (Packing p : s.packings) {
    Case a;
    const double lid_z =
        prepare(rd, root, s, p, base_dir, out_dir, options, a, prep_fraction[p], totals, warnings);
    for (double sigma : s.normal_stresses) {
      runs.push_back(shear(rd, root, s, p, sigma, a, lid_z, rho, base_dir, out_dir, options, totals,
                           warnings));
      if (runs.back().status == "failed") {
        outcome.status = "failed";
        continue;
      }
      if (runs.back().status != "completed") {
        outcome.status = runs.back().status;
        break;
      }
    }
    if (outcome.status == "interrupted") break;
  }
  if (runs.size() > 1) plot(out_dir, warnings);
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const RunSummary sum = scenario_summary(s, runs, prep_fraction, totals, outcome.status,
                                          outcome.wall_seconds, std::move(warnings));
  write_summary(out_dir, sum);
  for (const std::string& w : sum.warnings)
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  return outcome;
}

namespace {
void check_entry(const Reader& rd, const YAML::Node& root, const std::string& base_dir) {
  check_direct_shear(rd, root, base_dir);
}
std::string expand_entry(const Reader& rd, const YAML::Node& root, const std::string& base_dir) {
  return expand_direct_shear(rd, root, base_dir);
}
MultiRunOutcome run_entry(const Reader& rd, const YAML::Node& root, const std::string& base_dir,
                          const std::string& out_dir, const RunOptions& options) {
  return run_direct_shear(rd, root, base_dir, out_dir, options);
}
}  // namespace

const MultiRun kDirectShearRuns = {check_entry, expand_entry, direct_shear_out_dir, run_entry};

}  // namespace sg::scenario
