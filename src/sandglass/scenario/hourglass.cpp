#include "sandglass/scenario/hourglass.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sandglass/core/constants.hpp"
#include "sandglass/core/sphere.hpp"
#include "sandglass/geometry/hourglass.hpp"
#include "sandglass/io/case_file.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/motion/rotating_frame.hpp"
#include "sandglass/scenario/inputs.hpp"

namespace sg::scenario::hourglass {

using caseio::fmt_num;
using caseio::is_map;
using caseio::is_seq;
using caseio::Reader;
using caseio::require;
using sg::Dim;

namespace {

constexpr const char* kUpper = "upper_mass";
constexpr const char* kLower = "lower_mass";

// The wall keys shared by the scenario block and the analysis block.
constexpr const char* kWallKeys[] = {"chamber_width",     "thickness",    "total_length",
                                     "hopper_half_angle", "throat_width", "throat_length"};

geometry::HourglassDef read_geometry(const Reader& rd, const YAML::Node& n, const std::string& p) {
  geometry::HourglassDef d;
  auto len = [&](const char* key, double fallback) {
    const double v = rd.number_or(n, p, key, Dim::length, fallback);
    require(rd, std::isfinite(v) && v > 0.0, n[key], p + "." + key, "must be > 0");
    return v;
  };
  d.chamber_width = len("chamber_width", d.chamber_width);
  d.thickness = len("thickness", d.thickness);
  d.total_length = len("total_length", d.total_length);
  d.hopper_half_angle_deg =
      rd.number_or(n, p, "hopper_half_angle", Dim::angle, d.hopper_half_angle_deg * kPi / 180.0) *
      180.0 / kPi;
  d.throat_width = len("throat_width", d.throat_width);
  d.throat_length = rd.number_or(n, p, "throat_length", Dim::length, d.throat_length);
  if (const auto bad = geometry::check_hourglass(d)) {
    const std::string key = bad->key == "hopper_half_angle_deg" ? "hopper_half_angle" : bad->key;
    rd.fail(n[key].IsDefined() ? n[key] : n, p + "." + key, bad->reason);
  }
  return d;
}

void write_geometry(YAML::Node& to, const geometry::HourglassDef& d) {
  to["chamber_width"] = number_node(d.chamber_width);
  to["thickness"] = number_node(d.thickness);
  to["total_length"] = number_node(d.total_length);
  to["hopper_half_angle"] = fmt::format("{:.15g} deg", d.hopper_half_angle_deg);
  to["throat_width"] = number_node(d.throat_width);
  to["throat_length"] = number_node(d.throat_length);
}

YAML::Node box_node(Vec3 lo, Vec3 hi) {
  YAML::Node b = flow_map();
  b["type"] = "box";
  b["min"] = vec3_node(lo);
  b["max"] = vec3_node(hi);
  return b;
}

}  // namespace

// ------------------------------------------------------------------------------ expansion

namespace {

// The scenario block read and checked: everything the expansion writes comes from here.
struct Spec {
  double G = 1.0;  // g_level
  bool centrifuge = false;
  double radius = 0.0;  // centrifuge arm (m)
  double mass = 0.0, k = 1.0;
  int64_t seed = 1;
  insert::SizeDistribution sizes;  // before coarse graining
  std::string bead_material, wall_material;
  geometry::HourglassDef d;
  double sg = 1.0;  // sqrt(G): time scales go as 1 / sqrt(g)
  double flip = 0.0, fill_time = 0.0, settle_for = 0.0, settle_max = 0.0, discharge_max = 0.0;
  double stop_window = 0.0, probe_interval = 0.0, settle_speed = 0.0;
  double m_min = 0.0, m_mean = 0.0;  // bead masses after coarse graining: smallest, number mean
  double d_max = 0.0;                // largest diameter after coarse graining
  bool plot = true;
};

Spec read_spec(const Reader& rd, const YAML::Node& root, const YAML::Node& s) {
  Spec x;
  const std::string P = "scenario";
  rd.check_keys(s, P, {"type",           "g_level",       "gravity_mode",  "radius",
                       "mass",           "coarse_grain",  "seed",          "flip_duration",
                       "chamber_width",  "thickness",     "total_length",  "hopper_half_angle",
                       "throat_width",   "throat_length", "diameters",     "mass_fractions",
                       "material",       "wall_material", "fill_time",     "settle_speed",
                       "settle_for",     "settle_max",    "discharge_max", "stop_window",
                       "probe_interval", "plot"});
  refuse_keys(rd, root, "hourglass",
              {{"walls", "the scenario builds the hourglass wall (set its sizes in scenario:)"},
               {"particles", "the scenario pours the beads (scenario.mass)"},
               {"fill", "the scenario pours the beads (scenario.mass)"},
               {"insert", "the scenario pours the beads (scenario.mass)"},
               {"phases", "the scenario writes the fill, settle, flip and discharge phases"},
               {"probes", "the scenario writes its own mass probes"},
               {"analysis", "the scenario writes its own analysis"},
               {"gravity",
                "gravity is set by scenario.g_level (and scenario.gravity_mode); remove gravity"},
               {"frame",
                "the frame is set by scenario.gravity_mode: centrifuge (with g_level and radius); "
                "remove frame"}});

  // gravity
  x.G = rd.number_or(s, P, "g_level", Dim::none, 1.0);
  require(rd, std::isfinite(x.G) && x.G > 0.0 && x.G <= 1000.0, s["g_level"], P + ".g_level",
          "must be in (0, 1000] (G, multiples of 9.80665 m/s^2)");

  if (s["gravity_mode"].IsDefined())
    x.centrifuge = rd.choice<bool>(s, P, "gravity_mode", "gravity mode",
                                   {{"uniform", false}, {"centrifuge", true}});
  if (x.centrifuge) {
    if (!s["radius"].IsDefined())
      rd.fail(s, P + ".radius",
              "missing required key for gravity_mode: centrifuge (distance of the hourglass "
              "from the rotor axis, m)");
    x.radius = rd.number(s, P, "radius", Dim::length);
    require(rd, std::isfinite(x.radius) && x.radius > 0.0, s["radius"], P + ".radius",
            "must be > 0");
  } else if (s["radius"].IsDefined()) {
    rd.fail(s["radius"], P + ".radius", "only used with gravity_mode: centrifuge");
  }

  // beads
  x.mass = rd.number_or(s, P, "mass", Dim::mass, 6.72e-3);
  require(rd, std::isfinite(x.mass) && x.mass > 0.0, s["mass"], P + ".mass", "must be > 0");
  x.k = rd.number_or(s, P, "coarse_grain", Dim::none, 1.0);
  require(rd, std::isfinite(x.k) && x.k >= 1.0 && x.k <= 100.0, s["coarse_grain"],
          P + ".coarse_grain", "must be in [1, 100] (diameters x k, same total mass)");
  x.seed = rd.integer_or(s, P, "seed", 1);
  require(rd, x.seed >= 0, s["seed"], P + ".seed", "must be >= 0");
  x.sizes = read_sizes(rd, s);
  const std::vector<double>& diam = x.sizes.diameters;
  const std::vector<double>& frac = x.sizes.mass_fractions;

  // materials: the user's; the scenario only names them (beads first, then the wall)
  x.bead_material = read_material(rd, root, s, "material", 0, "hourglass");
  x.wall_material = read_material(rd, root, s, "wall_material", 1, "hourglass");
  const double density = material_density(rd, root, x.bead_material);

  // the vessel
  x.d = read_geometry(rd, s, P);
  const geometry::HourglassDef& d = x.d;
  x.sg = std::sqrt(x.G);
  const double sg = x.sg;  // time scales ~ 1/sqrt(g)
  auto time_key = [&](const char* key, double fallback) {
    const double v = rd.number_or(s, P, key, Dim::time, fallback);
    require(rd, std::isfinite(v) && v > 0.0, s[key], P + "." + key, "must be > 0");
    return v;
  };
  x.flip = time_key("flip_duration", 0.1);
  // the beads fall at most a chamber length (~0.08 s at 1 G in the default vessel); the settle
  // phase that follows waits until they are at rest, so a short fill loses nothing
  x.fill_time = time_key("fill_time", 0.12 / sg);
  x.settle_for = time_key("settle_for", 0.02 / sg);
  x.settle_max = time_key("settle_max", 1.0 / sg);
  x.discharge_max = time_key("discharge_max", 4.0 / sg);
  x.stop_window = time_key("stop_window", 0.1 / sg);
  x.probe_interval = time_key("probe_interval", 0.002 / sg);
  x.settle_speed = rd.number_or(s, P, "settle_speed", Dim::velocity, 0.01 * sg);
  require(rd, std::isfinite(x.settle_speed) && x.settle_speed > 0.0, s["settle_speed"],
          P + ".settle_speed", "must be > 0");

  // bead masses after coarse graining: the smallest, and the number mean
  double inv_mean = 0.0;
  for (size_t i = 0; i < diam.size(); ++i) {
    const double dk = diam[i] * x.k;
    const double m = sphere_mass(density, 0.5 * dk);
    if (frac[i] > 0.0) x.m_min = x.m_min == 0.0 ? m : std::min(x.m_min, m);
    inv_mean += frac[i] / m;
  }
  x.m_mean = 1.0 / inv_mean;
  x.d_max = *std::max_element(diam.begin(), diam.end()) * x.k;
  const double d_max = x.d_max;
  require(rd, d_max < 0.8 * d.thickness && d_max < 0.8 * d.throat_width,
          s["coarse_grain"].IsDefined() ? s["coarse_grain"] : s, P + ".coarse_grain",
          "the largest bead (" + fmt_num(d_max * 1e3) +
              " mm after coarse graining) must be "
              "below 0.8 of the thickness and of the throat width");

  x.plot = rd.flag_or(s, P, "plot", true);
  return x;
}

// gravity, or the centrifuge frame
void write_gravity(YAML::Node& root, const Spec& x) {
  if (x.centrifuge) {
    root["gravity"] = vec3_node({0.0, 0.0, 0.0});  // in orbit: the rotor is the only gravity
    YAML::Node f = flow_map();
    f["type"] = "centrifuge";
    f["axis"] = vec3_node({1.0, 0.0, 0.0});
    f["centre"] = vec3_node({0.0, 0.0, x.radius});
    f["g_level"] = number_node(x.G);
    f["radius"] = number_node(x.radius);
    root["frame"] = f;
  } else {
    root["gravity"] = vec3_node({0.0, 0.0, -x.G * kG0});
  }
}

// the wall: the hourglass, flipped about y (perpendicular to gravity) in the flip phase
void write_wall(YAML::Node& root, const Spec& x) {
  YAML::Node wall;
  wall["type"] = "hourglass";
  wall["material"] = x.wall_material;
  write_geometry(wall, x.d);
  YAML::Node rot = flow_map();
  rot["type"] = "rotate";
  rot["phase"] = "flip";
  rot["axis"] = vec3_node({0.0, 1.0, 0.0});
  rot["pivot"] = vec3_node({0.0, 0.0, 0.0});
  rot["angle"] = "180 deg";
  rot["profile"] = "smootherstep";
  wall["motion"].push_back(rot);
  YAML::Node walls(YAML::NodeType::Sequence);
  walls.push_back(wall);
  root["walls"] = walls;
}

// the beads: poured into the lower chamber (z < 0) and its hopper, a union of boxes inside
void write_insert(YAML::Node& root, const Spec& x) {
  const double W = x.d.chamber_width, L = x.d.total_length, t = x.d.thickness, w = x.d.throat_width;
  const double hh = geometry::hourglass_hopper_height(x.d);
  const double zc = 0.5 * x.d.throat_length + hh;  // chamber / hopper junction at z = -zc
  const double tan_a = std::tan(x.d.hopper_half_angle_deg * kPi / 180.0);
  YAML::Node ins;
  ins["material"] = x.bead_material;
  YAML::Node regions(YAML::NodeType::Sequence);
  regions.push_back(box_node({-W / 2, -t / 2, -L / 2}, {W / 2, t / 2, -zc}));
  constexpr int kSteps = 6;  // hopper staircase, each box as wide as the hopper at its top
  for (int j = 0; j < kSteps; ++j) {
    const double z_lo = -zc + hh * j / kSteps, z_hi = -zc + hh * (j + 1) / kSteps;
    const double half = 0.5 * w + (-0.5 * x.d.throat_length - z_hi) * tan_a;
    regions.push_back(box_node({-half, -t / 2, z_lo}, {half, t / 2, z_hi}));
  }
  ins["regions"] = regions;
  ins["diameters"] = list_node(x.sizes.diameters);
  ins["mass_fractions"] = list_node(x.sizes.mass_fractions);
  ins["mass"] = number_node(x.mass);
  ins["coarse_grain"] = number_node(x.k);
  ins["seed"] = x.seed;
  // 5 batches over fill_time, the mass scheduled in the first 3: the last two take what found
  // no room before the earlier beads had fallen and packed (a short batch carries over)
  constexpr int kBatches = 5, kScheduled = 3;
  ins["rate"] = number_node(x.mass / (kScheduled * x.fill_time / kBatches));
  ins["interval"] = number_node(x.fill_time / kBatches);
  ins["start"] = number_node(0.0);
  YAML::Node inserts(YAML::NodeType::Sequence);
  inserts.push_back(ins);
  root["insert"] = inserts;
}

// probes: the mass in each half, in the wall's t = 0 coordinates, moving with it
void write_probes(YAML::Node& root, const Spec& x) {
  const double W = x.d.chamber_width, L = x.d.total_length, t = x.d.thickness;
  const double m = std::max(2.0 * x.d_max, 1e-3);
  auto probe = [&](const char* name, double z_lo, double z_hi) {
    YAML::Node p = flow_map();
    p["name"] = name;
    p["type"] = "mass";
    p["region"] = box_node({-W / 2 - m, -t / 2 - m, z_lo}, {W / 2 + m, t / 2 + m, z_hi});
    p["attached_to"] = 0;
    p["interval"] = number_node(x.probe_interval);
    return p;
  };
  YAML::Node probes(YAML::NodeType::Sequence);
  probes.push_back(
      probe(kUpper, -L / 2 - m, 0.0));  // the chamber filled first: upper after the flip
  probes.push_back(probe(kLower, 0.0, L / 2 + m));
  root["probes"] = probes;
}

// phases: fill, settle, flip, discharge (until the upper half's mass is steady)
void write_phases(YAML::Node& root, const Spec& x) {
  const double settle_ke = 0.5 * x.m_mean * x.settle_speed * x.settle_speed;
  YAML::Node phases(YAML::NodeType::Sequence);
  {
    YAML::Node p = flow_map();
    p["name"] = "fill";
    p["duration"] = number_node(x.fill_time);
    phases.push_back(p);
  }
  {
    YAML::Node p;
    p["name"] = "settle";
    YAML::Node crit = flow_map();
    crit["kinetic_energy_per_particle"] = number_node(settle_ke);
    crit["for"] = number_node(x.settle_for);
    p["until"]["settled"] = crit;
    p["until"].SetStyle(YAML::EmitterStyle::Flow);
    p["max_duration"] = number_node(x.settle_max);
    phases.push_back(p);
  }
  {
    YAML::Node p = flow_map();
    p["name"] = "flip";
    p["duration"] = number_node(x.flip);
    phases.push_back(p);
  }
  {
    YAML::Node p;
    p["name"] = "discharge";
    YAML::Node until = flow_map();
    until["probe"] = kUpper;
    YAML::Node steady = flow_map();
    steady["tolerance"] = number_node(0.5 * x.m_min);
    steady["for"] = number_node(x.stop_window);
    until["steady"] = steady;
    p["until"] = until;
    p["max_duration"] = number_node(x.discharge_max);
    phases.push_back(p);
  }
  root["phases"] = phases;
}

// time (the user's step settings kept; the end is an overall cap) and output defaults
void write_time_output(YAML::Node& root, const Spec& x) {
  const double cap = x.fill_time + x.settle_max + x.flip + x.discharge_max;
  if (!root["time"].IsDefined()) {
    YAML::Node tm = flow_map();
    tm["end"] = number_node(cap);
    tm["step"] = "auto";
    root["time"] = tm;
  } else if (is_map(root["time"]) && !root["time"]["end"].IsDefined()) {
    root["time"]["end"] = number_node(cap);
  }
  if (!root["output"].IsDefined()) root["output"] = flow_map();
  if (is_map(root["output"])) {
    YAML::Node o = root["output"];
    if (!o["interval"].IsDefined()) o["interval"] = number_node(0.01 / x.sg);
    if (!o["particles_csv"].IsDefined()) o["particles_csv"] = false;
    if (!o["contacts_csv"].IsDefined()) o["contacts_csv"] = false;
  }
}

// the analysis after the run
void write_analysis(YAML::Node& root, const Spec& x) {
  YAML::Node a;
  a["type"] = "hourglass";
  a["upper_probe"] = kUpper;
  a["lower_probe"] = kLower;
  a["flip_phase"] = "flip";
  a["flip_angle"] = "180 deg";
  a["flip_profile"] = "smootherstep";
  write_geometry(a, x.d);
  a["g_level"] = number_node(x.G);
  a["coarse_grain"] = number_node(x.k);
  a["seed"] = x.seed;
  a["stop_window"] = number_node(x.stop_window);
  a["plot"] = x.plot;
  root["analysis"] = a;
}

}  // namespace

void expand(const Reader& rd, YAML::Node& root, const YAML::Node& s) {
  const Spec x = read_spec(rd, root, s);
  write_gravity(root, x);
  write_wall(root, x);
  write_insert(root, x);
  // the adhesion blocks state the real bead's adhesion: they get the beads' coarse grain, and
  // their coarse_grain_rule (default bond) scales it (model/model.hpp)
  coarse_grain_adhesion(rd, root, x.k);

  write_probes(root, x);
  write_phases(root, x);
  write_time_output(root, x);
  write_analysis(root, x);
}

// ------------------------------------------------------------------------------ analysis

namespace {

struct Params {
  std::string upper = kUpper, lower = kLower, flip_phase;
  double flip_start = kNaN, flip_end = kNaN;
  double flip_angle = kPi;
  motion::Profile profile = motion::Profile::smootherstep;
  geometry::HourglassDef geometry;
  double g_level = kNaN, coarse_grain = kNaN, seed = kNaN;
  double stop_window = 0.0;
  double bin_width = 0.0, wall_margin = -1.0, apex_margin = -1.0;  // <= 0 / < 0: defaults
  bool plot = true;
};

Params read_params(const Reader& rd, const YAML::Node& a) {
  const std::string P = "analysis";
  rd.check_keys(a, P,
                {"type",
                 "plot",
                 "upper_probe",
                 "lower_probe",
                 "flip_phase",
                 "flip_start",
                 "flip_end",
                 "flip_angle",
                 "flip_profile",
                 "chamber_width",
                 "thickness",
                 "total_length",
                 "hopper_half_angle",
                 "throat_width",
                 "throat_length",
                 "g_level",
                 "coarse_grain",
                 "seed",
                 "stop_window",
                 "heap_bin_width",
                 "heap_wall_margin",
                 "heap_apex_margin"});
  Params p;
  p.plot = rd.flag_or(a, P, "plot", true);
  if (a["upper_probe"].IsDefined()) p.upper = rd.text(a, P, "upper_probe");
  if (a["lower_probe"].IsDefined()) p.lower = rd.text(a, P, "lower_probe");
  const bool by_phase = a["flip_phase"].IsDefined();
  const bool by_time = a["flip_start"].IsDefined() || a["flip_end"].IsDefined();
  if (by_phase == by_time)
    rd.fail(a, P + ".flip_phase",
            "give either flip_phase (the phase of the flip) or flip_start and flip_end (s)");
  if (by_phase) {
    p.flip_phase = rd.text(a, P, "flip_phase");
  } else {
    p.flip_start = rd.number(a, P, "flip_start", Dim::time);
    p.flip_end = rd.number(a, P, "flip_end", Dim::time);
    require(rd, p.flip_start >= 0.0 && p.flip_end > p.flip_start, a["flip_end"], P + ".flip_end",
            "must exceed flip_start >= 0");
  }
  p.flip_angle = rd.number_or(a, P, "flip_angle", Dim::angle, kPi);
  require(rd, p.flip_angle > 0.5 * kPi && p.flip_angle <= 2.0 * kPi, a["flip_angle"],
          P + ".flip_angle", "must be in (90, 360] degrees (t0 is at 90 degrees)");
  if (a["flip_profile"].IsDefined())
    p.profile = rd.choice<motion::Profile>(a, P, "flip_profile", "profile",
                                           {{"smootherstep", motion::Profile::smootherstep},
                                            {"cycloidal", motion::Profile::cycloidal},
                                            {"smoothstep", motion::Profile::smoothstep}});
  p.geometry = read_geometry(rd, a, P);
  p.g_level = rd.number_or(a, P, "g_level", Dim::none, kNaN);
  p.coarse_grain = rd.number_or(a, P, "coarse_grain", Dim::none, kNaN);
  p.seed = a["seed"].IsDefined() ? static_cast<double>(rd.integer_or(a, P, "seed", 0)) : kNaN;
  p.stop_window = rd.number_or(a, P, "stop_window", Dim::time, 0.0);
  require(rd, p.stop_window >= 0.0, a["stop_window"], P + ".stop_window", "must be >= 0");
  p.bin_width = rd.number_or(a, P, "heap_bin_width", Dim::length, 0.0);
  p.wall_margin = rd.number_or(a, P, "heap_wall_margin", Dim::length, -1.0);
  p.apex_margin = rd.number_or(a, P, "heap_apex_margin", Dim::length, -1.0);
  require(rd, p.bin_width >= 0.0, a["heap_bin_width"], P + ".heap_bin_width", "must be > 0");
  return p;
}

}  // namespace

void check_analysis(const Reader& rd, const YAML::Node& a) {
  read_params(rd, a);
}

double time_of_angle(motion::Profile profile, double start, double end, double angle,
                     double target) {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (angle * motion::profile_value(profile, mid) < target ? lo : hi) = mid;
  }
  return start + 0.5 * (lo + hi) * (end - start);
}

FlowResult analyze_flow(const FlowInput& in) {
  FlowResult r;
  const size_t n = std::min(in.t.size(), in.upper_g.size());
  if (n == 0) return r;
  size_t first = 0;
  while (first < n && in.t[first] < in.flip_start) ++first;
  if (first == n) return r;
  const double last = in.upper_g[n - 1];
  size_t k = n - 1;  // first index from which every sample stays within tolerance of the last
  while (k > first && std::fabs(in.upper_g[k - 1] - last) <= in.tolerance_g) --k;
  r.te = in.t[k];
  r.discharged_g = in.upper_g[first] - last;
  r.discharged_fraction = in.total_mass_g > 0.0 ? r.discharged_g / in.total_mass_g : kNaN;
  r.emptied = std::fabs(last) <= in.tolerance_g;
  // Eq. 2 with m the mass that left the upper part: the whole mass when it emptied; after a jam
  // only what flowed (the whole mass over a jam's short te would read as a fast flow)
  r.rate_g_per_s = r.te > in.t0 ? r.discharged_g / (r.te - in.t0) : kNaN;
  if (r.discharged_g <= in.tolerance_g) r.rate_g_per_s = 0.0;  // nothing flowed
  // the discharged mass between 20 % and 80 % of its final value, up to te
  std::vector<double> ts, ds;
  for (size_t i = first; i <= k; ++i) {
    const double dm = in.upper_g[first] - in.upper_g[i];
    if (dm >= 0.2 * r.discharged_g && dm <= 0.8 * r.discharged_g) {
      ts.push_back(in.t[i]);
      ds.push_back(dm);
    }
  }
  if (r.discharged_g > in.tolerance_g) {
    const LineFit f = fit_line(ts, ds);
    r.steady_rate_g_per_s = f.slope;
    r.steady_r2 = f.r2;
  }
  return r;
}

void analyze(const YAML::Node& a, const Case& c, const std::string& dir, RunSummary& s) {
  const Params p = read_params(Reader(c.file), a);
  auto warn = [&](const std::string& w) {
    s.warnings.push_back("hourglass: " + w);
    std::fprintf(stderr, "sandglass: warning: hourglass: %s\n", w.c_str());
  };
  const Series up = read_probe(dir, p.upper), low = read_probe(dir, p.lower);
  if (up.t.empty()) throw std::runtime_error("no rows of probe '" + p.upper + "' in probes.csv");
  double fs = p.flip_start, fe = p.flip_end;
  if (!p.flip_phase.empty()) {
    bool found = false;  // the run's phases (RunSummary), else phases.csv of an earlier run
    for (const PhaseRecord& ph : s.phases)
      if (ph.name == p.flip_phase && ph.ended) {
        fs = ph.start_s;
        fe = ph.end_s;
        found = true;
      }
    if (!found && !read_phase(dir, p.flip_phase, fs, fe))
      throw std::runtime_error("phase '" + p.flip_phase + "' did not run to its end");
  }

  // inputs of the run
  const Particles& pt = c.state.particles;
  double total_kg = 0.0, m_min = 0.0, r_max = 0.0;
  for (size_t i = 0; i < pt.size(); ++i) {
    total_kg += pt.mass[i];
    m_min = i == 0 ? pt.mass[i] : std::min(m_min, pt.mass[i]);
    r_max = std::max(r_max, pt.radius[i]);
  }
  FlowInput in;
  in.t = up.t;
  for (double v : up.v) in.upper_g.push_back(v * 1e3);
  in.total_mass_g = total_kg * 1e3;
  in.flip_start = fs;
  in.t0 = time_of_angle(p.profile, fs, fe, p.flip_angle, 0.5 * kPi);
  in.tolerance_g = 0.5 * m_min * 1e3;
  const FlowResult f = analyze_flow(in);
  if (!f.emptied && f.discharged_fraction < 1.0)
    warn(fmt::format("the flow stopped with {:.4g} g ({:.1f} %) left in the upper part",
                     in.upper_g.back(), 100.0 * (1.0 - f.discharged_fraction)));
  if (p.stop_window > 0.0 && up.t.back() - f.te < 0.5 * p.stop_window)
    warn(
        "the upper mass was still changing at the end of the run (the discharge hit its "
        "max_duration?): te is the end of the run");

  // hourglass.csv
  {
    std::string csv = "time,mass_upper_g,mass_lower_g,flip_angle_deg\n";
    for (size_t i = 0; i < up.t.size(); ++i) {
      const double u = fe > fs ? std::clamp((up.t[i] - fs) / (fe - fs), 0.0, 1.0) : 0.0;
      const double ang = p.flip_angle * motion::profile_value(p.profile, u) * 180.0 / kPi;
      const double lo = i < low.v.size() ? low.v[i] * 1e3 : kNaN;
      csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", up.t[i], in.upper_g[i], lo, ang);
    }
    write_file_atomic(dir + "/hourglass.csv", csv);
  }

  // the heap in the lower part after the discharge, seen from the side (x, z)
  const geometry::HourglassDef& d = p.geometry;
  HeapProfileDef h;
  h.x_min = -0.5 * d.chamber_width;
  h.x_max = 0.5 * d.chamber_width;
  const double dm = 2.0 * r_max;
  h.bin_width = p.bin_width > 0.0 ? p.bin_width : dm;
  h.wall_margin = p.wall_margin >= 0.0 ? p.wall_margin : 1.5 * dm;
  h.apex_margin = p.apex_margin >= 0.0 ? p.apex_margin : 1.5 * dm;
  // after a flip by 180 degrees about y the outline maps onto itself ((x, z) -> (-x, -z))
  h.outline = geometry::hourglass_outline(d);
  std::vector<double> hx, htop;
  for (size_t i = 0; i < pt.size(); ++i) {
    if (pt.x[i].z >= -0.5 * d.throat_length) continue;  // the lower part only
    hx.push_back(pt.x[i].x);
    htop.push_back(pt.x[i].z + pt.radius[i]);
  }
  const HeapFit heap = fit_heap(hx, htop, h);
  if (!std::isfinite(heap.angle_deg))
    warn("too few surface bins on the heap's flanks for a line fit (angle of repose is null)");
  {
    std::string csv = "x_m,top_m,use,fit_m\n";
    for (const HeapBin& b : heap.bins) {
      double fit = kNaN;
      if (b.use == BinUse::left) fit = heap.left.intercept + heap.left.slope * b.x;
      if (b.use == BinUse::right) fit = heap.right.intercept + heap.right.slope * b.x;
      csv += fmt::format("{:.9g},{:.9g},{},{:.9g}\n", b.x, b.top, bin_use_name(b.use), fit);
    }
    write_file_atomic(dir + "/hourglass_heap.csv", csv);
  }

  s.result_texts.emplace_back("scenario", "hourglass");
  s.results.emplace_back("mass_flow_rate_g_per_s", f.rate_g_per_s);
  s.results.emplace_back("t0_s", in.t0);
  s.results.emplace_back("te_s", f.te);
  s.results.emplace_back("steady_mass_flow_rate_g_per_s", f.steady_rate_g_per_s);
  s.results.emplace_back("steady_r2", f.steady_r2);
  s.results.emplace_back("angle_of_repose_deg", heap.angle_deg);
  s.results.emplace_back("angle_of_repose_left_deg", heap.angle_left_deg);
  s.results.emplace_back("angle_of_repose_right_deg", heap.angle_right_deg);
  s.results.emplace_back("discharged_fraction", f.discharged_fraction);
  s.results.emplace_back("g_level", p.g_level);
  s.results.emplace_back("coarse_grain", p.coarse_grain);
  {  // how the stated (real-bead) adhesion of the beads' pair was scaled to the coarse beads
    const YAML::Node ad = YAML::Load(c.text)["interactions"][0]["adhesion"];
    const bool has =
        caseio::is_map(ad) && caseio::is_scalar(ad["model"]) && ad["model"].Scalar() != "none";
    const std::string rule = !has ? "none"
                             : caseio::is_scalar(ad["coarse_grain_rule"])
                                 ? ad["coarse_grain_rule"].Scalar()
                                 : "bond";
    s.result_texts.emplace_back("adhesion_coarse_grain_rule", rule);
    // the factor on the stated (real-bead) fraction of a constant law: 1 (bond), 1 / k (stress)
    if (has && ad["model"].Scalar() == "constant")
      s.results.emplace_back("adhesion_coarse_grain_factor",
                             rule == "stress" ? 1.0 / p.coarse_grain : 1.0);
  }
  s.results.emplace_back("seed", p.seed);
  s.results.emplace_back("total_mass_g", in.total_mass_g);
  s.results.emplace_back("flip_start_s", fs);
  s.results.emplace_back("flip_end_s", fe);
  if (p.plot)
    run_plot_script("plot_hourglass.py", dir, s,
                    {fmt::format("{:.9g}", in.t0), fmt::format("{:.9g}", f.te),
                     fmt::format("{:.6g}", f.rate_g_per_s), fmt::format("{:.6g}", heap.angle_deg)});
}

}  // namespace sg::scenario::hourglass
