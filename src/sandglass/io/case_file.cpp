#include "sandglass/io/case_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/hourglass.hpp"
#include "sandglass/geometry/primitives.hpp"
#include "sandglass/geometry/stl_reader.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/io/default_case.hpp"
#include "sandglass/io/units.hpp"

namespace sg {
namespace {

// yaml-cpp throws on Type() of a missing key's node; these are safe on any node.
bool is_seq(const YAML::Node& n) {
  return n.IsDefined() && n.IsSequence();
}
bool is_map(const YAML::Node& n) {
  return n.IsDefined() && n.IsMap();
}
bool is_scalar(const YAML::Node& n) {
  return n.IsDefined() && n.IsScalar();
}

// Reads one YAML document with file/line/key context for every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& why) const {
    const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
    throw InputError(file_, line, key, why);
  }

  void expect_map(const YAML::Node& n, const std::string& key) const {
    if (!is_map(n)) fail(n, key, "expected a mapping of keys");
  }
  void expect_seq(const YAML::Node& n, const std::string& key) const {
    if (!is_seq(n)) fail(n, key, "expected a list");
  }

  // Keys of map n must be scalars and unique (YAML itself lets a repeated key pass silently).
  void check_unique(const YAML::Node& n, const std::string& path) const {
    expect_map(n, path.empty() ? "(top level)" : path);
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!is_scalar(kv.first))
        fail(kv.first, path.empty() ? "(key)" : path, "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) fail(kv.first, join(path, k), "key given twice");
    }
  }

  // Every key of map n must be in allowed, and given once.
  void check_keys(const YAML::Node& n, const std::string& path,
                  std::initializer_list<const char*> allowed) const {
    check_unique(n, path);
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }) ==
          allowed.end()) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(kv.first, join(path, k), "unknown key (allowed here: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double scalar(const YAML::Node& v, const std::string& key, Dim dim) const {
    if (!is_scalar(v)) fail(v, key, std::string("expected one value of ") + dim_name(dim));
    std::string why;
    const auto q = parse_quantity(v.Scalar(), dim, why);
    if (!q) fail(v, key, why);
    return *q;
  }

  double number(const YAML::Node& parent, const std::string& path, const char* key, Dim dim) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) fail(parent, join(path, key), "missing required key");
    return scalar(v, join(path, key), dim);
  }
  double number_or(const YAML::Node& parent, const std::string& path, const char* key, Dim dim,
                   double fallback) const {
    const YAML::Node v = parent[key];
    return v.IsDefined() ? scalar(v, join(path, key), dim) : fallback;
  }

  Vec3 vec3(const YAML::Node& v, const std::string& key, Dim dim) const {
    if (!is_seq(v) || v.size() != 3) fail(v, key, "expected a list of 3 numbers [x, y, z]");
    return {scalar(v[0], key, dim), scalar(v[1], key, dim), scalar(v[2], key, dim)};
  }
  Vec3 vec3_or(const YAML::Node& parent, const std::string& path, const char* key, Dim dim,
               Vec3 fallback) const {
    const YAML::Node v = parent[key];
    return v.IsDefined() ? vec3(v, join(path, key), dim) : fallback;
  }

  std::string text(const YAML::Node& parent, const std::string& path, const char* key) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) fail(parent, join(path, key), "missing required key");
    if (!is_scalar(v)) fail(v, join(path, key), "expected a text value");
    return v.Scalar();
  }
  bool flag_or(const YAML::Node& parent, const std::string& path, const char* key,
               bool fallback) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) return fallback;
    if (is_scalar(v)) {
      const std::string s = v.Scalar();
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    fail(v, join(path, key), "expected true or false");
  }
  int64_t integer_or(const YAML::Node& parent, const std::string& path, const char* key,
                     int64_t fallback) const {
    const YAML::Node v = parent[key];
    if (!v.IsDefined()) return fallback;
    try {
      if (is_scalar(v)) return v.as<int64_t>();
    } catch (const YAML::Exception&) {
    }
    fail(v, join(path, key), "expected a whole number");
  }

  const std::string& file() const { return file_; }

  // A keyword from a fixed table (a sub-model, a profile): its value, or an error listing them.
  template <class E>
  E choice(const YAML::Node& parent, const std::string& path, const char* key, const char* what,
           std::initializer_list<std::pair<const char*, E>> table) const {
    const std::string v = text(parent, path, key);
    std::string list;
    for (const auto& [name, value] : table) {
      if (v == name) return value;
      list += std::string(list.empty() ? "" : ", ") + name;
    }
    fail(parent[key], join(path, key),
         "unknown " + std::string(what) + " '" + v + "' (" + list + ")");
  }

 private:
  std::string file_;
};

// range checks with the rule in the message
void require(const Reader& rd, bool ok, const YAML::Node& at, const std::string& key,
             const std::string& why) {
  if (!ok) rd.fail(at, key, why);
}

std::string fmt_num(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

// splitmix64: a small, portable, seeded generator (std distributions differ between libraries)
struct Rng {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

int material_index(const Reader& rd, const Model& m, const YAML::Node& at, const std::string& key,
                   const std::string& name) {
  for (int k = 0; k < m.n_materials(); ++k)
    if (m.materials[k].name == name) return k;
  std::string list;
  for (const Material& mat : m.materials) list += (list.empty() ? "" : ", ") + mat.name;
  rd.fail(at, key, "unknown material '" + name + "' (defined: " + list + ")");
}

void read_materials(const Reader& rd, const YAML::Node& root, Model& model) {
  const YAML::Node mats = root["materials"];
  if (!mats.IsDefined()) rd.fail(root, "materials", "missing required key");
  rd.check_unique(mats, "materials");
  for (const auto& kv : mats) {
    const std::string name = kv.first.Scalar();
    const std::string path = "materials." + name;
    const YAML::Node m = kv.second;
    rd.check_keys(m, path, {"density", "youngs_modulus", "poisson_ratio"});
    Material mat;
    mat.name = name;
    mat.density = rd.number(m, path, "density", Dim::density);
    mat.youngs_modulus = rd.number(m, path, "youngs_modulus", Dim::pressure);
    mat.poisson_ratio = rd.number(m, path, "poisson_ratio", Dim::none);
    require(rd, mat.density > 0.0, m["density"], path + ".density", "must be > 0");
    require(rd, mat.youngs_modulus > 0.0, m["youngs_modulus"], path + ".youngs_modulus",
            "must be > 0");
    require(rd, mat.poisson_ratio >= 0.0 && mat.poisson_ratio < 0.5, m["poisson_ratio"],
            path + ".poisson_ratio", "must be in [0, 0.5)");
    model.materials.push_back(mat);
  }
  if (model.materials.empty()) rd.fail(mats, "materials", "define at least one material");
}

std::vector<InteractionDef> read_interactions(const Reader& rd, const YAML::Node& root,
                                              const Model& model, std::vector<YAML::Node>& nodes) {
  std::vector<InteractionDef> out;
  const YAML::Node list = root["interactions"];
  if (!list.IsDefined()) rd.fail(root, "interactions", "missing required key");
  rd.expect_seq(list, "interactions");
  for (size_t k = 0; k < list.size(); ++k) {
    const YAML::Node it = list[k];
    const std::string path = "interactions[" + std::to_string(k) + "]";
    rd.check_keys(
        it, path,
        {"materials", "restitution", "static_friction", "dynamic_friction", "rolling", "adhesion"});
    InteractionDef d;
    const YAML::Node pair = it["materials"];
    if (!is_seq(pair) || pair.size() != 2 || !is_scalar(pair[0]) || !is_scalar(pair[1]))
      rd.fail(pair.IsDefined() ? pair : it, path + ".materials",
              "expected a list of two material names");
    d.material_a = material_index(rd, model, pair[0], path + ".materials", pair[0].Scalar());
    d.material_b = material_index(rd, model, pair[1], path + ".materials", pair[1].Scalar());
    d.restitution = rd.number(it, path, "restitution", Dim::none);
    require(rd, d.restitution > 0.0 && d.restitution <= 1.0, it["restitution"],
            path + ".restitution", "must be in (0, 1]");
    d.static_friction = rd.number_or(it, path, "static_friction", Dim::none, 0.0);
    d.dynamic_friction = rd.number_or(it, path, "dynamic_friction", Dim::none, d.static_friction);
    require(rd, d.static_friction >= 0.0, it["static_friction"], path + ".static_friction",
            "must be >= 0");
    require(rd, d.dynamic_friction >= 0.0, it["dynamic_friction"], path + ".dynamic_friction",
            "must be >= 0");
    require(rd, d.dynamic_friction <= d.static_friction, it["dynamic_friction"],
            path + ".dynamic_friction",
            "must not exceed static_friction (" + fmt_num(d.static_friction) + ")");
    if (const YAML::Node r = it["rolling"]; r.IsDefined()) {
      const std::string rp = path + ".rolling";
      rd.check_keys(r, rp, {"model", "coefficient", "damping"});
      d.rolling = rd.choice<contact::RollingModel>(r, rp, "model", "rolling model",
                                                   {{"none", contact::RollingModel::none},
                                                    {"type_a", contact::RollingModel::type_a},
                                                    {"type_c", contact::RollingModel::type_c}});
      if (d.rolling == contact::RollingModel::none && r.size() > 1)
        rd.fail(r, rp, "model none takes no other keys");
      if (d.rolling != contact::RollingModel::none) {
        d.rolling_coefficient = rd.number(r, rp, "coefficient", Dim::none);
        require(rd, d.rolling_coefficient >= 0.0, r["coefficient"], rp + ".coefficient",
                "must be >= 0");
      }
      d.rolling_damping = rd.number_or(r, rp, "damping", Dim::none, 0.3);
      require(rd, d.rolling_damping >= 0.0 && d.rolling_damping <= 1.0, r["damping"],
              rp + ".damping", "must be in [0, 1]");
    }
    if (const YAML::Node a = it["adhesion"]; a.IsDefined()) {
      const std::string ap = path + ".adhesion";
      rd.check_keys(a, ap, {"model", "fraction", "distance", "gravity"});
      d.adhesion = rd.choice<contact::AdhesionModel>(
          a, ap, "model", "adhesion model",
          {{"none", contact::AdhesionModel::none}, {"constant", contact::AdhesionModel::constant}});
      if (d.adhesion == contact::AdhesionModel::none && a.size() > 1)
        rd.fail(a, ap, "model none takes no other keys");
      if (d.adhesion == contact::AdhesionModel::constant) {
        d.adhesion_fraction = rd.number(a, ap, "fraction", Dim::none);
        require(rd, d.adhesion_fraction >= 0.0, a["fraction"], ap + ".fraction", "must be >= 0");
        d.adhesion_distance = rd.number_or(a, ap, "distance", Dim::length, 1.0e-8);
        require(rd, d.adhesion_distance >= 0.0, a["distance"], ap + ".distance", "must be >= 0");
        const std::string g = a["gravity"].IsDefined() ? rd.text(a, ap, "gravity") : "case";
        if (g == "earth")
          d.adhesion_gravity_earth = true;
        else if (g != "case")
          rd.fail(a["gravity"], ap + ".gravity", "must be 'case' or 'earth', got '" + g + "'");
      }
    }
    for (size_t q = 0; q < out.size(); ++q) {
      const bool same = (out[q].material_a == d.material_a && out[q].material_b == d.material_b) ||
                        (out[q].material_a == d.material_b && out[q].material_b == d.material_a);
      if (same)
        rd.fail(pair, path + ".materials",
                "pair already defined by interactions[" + std::to_string(q) + "]");
    }
    out.push_back(d);
    nodes.push_back(it);
  }
  return out;
}

// Particle list entries and fill blocks.
void read_particles(const Reader& rd, const YAML::Node& root, Case& c, int64_t max_particles) {
  Model& model = c.model;
  Particles& p = c.state.particles;
  if (const YAML::Node list = root["particles"]; list.IsDefined()) {
    rd.expect_seq(list, "particles");
    for (size_t k = 0; k < list.size(); ++k) {
      const YAML::Node e = list[k];
      const std::string path = "particles[" + std::to_string(k) + "]";
      rd.check_keys(e, path, {"material", "radius", "position", "velocity", "angular_velocity"});
      const int mat = material_index(rd, model, e["material"], path + ".material",
                                     rd.text(e, path, "material"));
      const double r = rd.number(e, path, "radius", Dim::length);
      require(rd, r > 0.0, e["radius"], path + ".radius", "must be > 0");
      if (!e["position"].IsDefined()) rd.fail(e, path + ".position", "missing required key");
      const Vec3 x = rd.vec3(e["position"], path + ".position", Dim::length);
      const Vec3 v = rd.vec3_or(e, path, "velocity", Dim::velocity, {});
      const Vec3 w = rd.vec3_or(e, path, "angular_velocity", Dim::angular_velocity, {});
      p.add(mat, r, model.materials[mat].density, x, v, w);
    }
  }
  if (const YAML::Node list = root["fill"]; list.IsDefined()) {
    rd.expect_seq(list, "fill");
    for (size_t k = 0; k < list.size(); ++k) {
      const YAML::Node e = list[k];
      const std::string path = "fill[" + std::to_string(k) + "]";
      rd.check_keys(e, path,
                    {"material", "min", "max", "spacing", "radius", "radii", "mass_fractions",
                     "jitter", "seed", "count", "velocity"});
      const int mat = material_index(rd, model, e["material"], path + ".material",
                                     rd.text(e, path, "material"));
      if (!e["min"].IsDefined()) rd.fail(e, path + ".min", "missing required key");
      if (!e["max"].IsDefined()) rd.fail(e, path + ".max", "missing required key");
      const Vec3 lo = rd.vec3(e["min"], path + ".min", Dim::length);
      const Vec3 hi = rd.vec3(e["max"], path + ".max", Dim::length);
      require(rd, hi.x > lo.x && hi.y > lo.y && hi.z > lo.z, e["max"], path + ".max",
              "must exceed min in x, y and z");
      std::vector<double> radii, weights;
      if (e["radius"].IsDefined()) {
        if (e["radii"].IsDefined())
          rd.fail(e["radii"], path + ".radii", "give either radius or radii, not both");
        radii.push_back(rd.number(e, path, "radius", Dim::length));
        weights.push_back(1.0);
      } else {
        const YAML::Node rs = e["radii"];
        const YAML::Node ws = e["mass_fractions"];
        if (!rs.IsDefined()) rd.fail(e, path + ".radius", "missing: give radius or radii");
        rd.expect_seq(rs, path + ".radii");
        if (!ws.IsDefined()) rd.fail(e, path + ".mass_fractions", "required with radii");
        rd.expect_seq(ws, path + ".mass_fractions");
        if (ws.size() != rs.size() || rs.size() == 0)
          rd.fail(ws, path + ".mass_fractions", "needs one fraction per radius");
        double sum = 0.0;
        for (size_t q = 0; q < rs.size(); ++q) {
          radii.push_back(rd.scalar(rs[q], path + ".radii", Dim::length));
          weights.push_back(rd.scalar(ws[q], path + ".mass_fractions", Dim::none));
          require(rd, weights.back() >= 0.0, ws[q], path + ".mass_fractions", "must be >= 0");
          sum += weights.back();
        }
        require(rd, std::fabs(sum - 1.0) < 1e-6, ws, path + ".mass_fractions",
                "must sum to 1 (sum is " + fmt_num(sum) + ")");
      }
      double r_max = 0.0;
      for (double r : radii) {
        require(rd, r > 0.0, e["radius"].IsDefined() ? e["radius"] : e["radii"],
                path + (e["radius"].IsDefined() ? ".radius" : ".radii"), "must be > 0");
        r_max = std::max(r_max, r);
      }
      const double spacing = rd.number_or(e, path, "spacing", Dim::length, 2.2 * r_max);
      const double jitter = rd.number_or(e, path, "jitter", Dim::length, 0.0);
      require(rd, jitter >= 0.0, e["jitter"], path + ".jitter", "must be >= 0");
      require(rd, spacing >= 2.0 * r_max + 2.0 * jitter,
              e["spacing"].IsDefined() ? e["spacing"] : e, path + ".spacing",
              "must be at least 2 max radius + 2 jitter = " + fmt_num(2.0 * r_max + 2.0 * jitter) +
                  " m so particles start apart");
      const int64_t count = rd.integer_or(e, path, "count", -1);
      if (e["count"].IsDefined())
        require(rd, count >= 1, e["count"], path + ".count", "must be >= 1");
      Rng rng{static_cast<uint64_t>(rd.integer_or(e, path, "seed", 1))};
      const Vec3 v = rd.vec3_or(e, path, "velocity", Dim::velocity, {});
      // number fractions from mass fractions: n_k ~ w_k / r_k^3
      std::vector<double> cdf;
      double total = 0.0;
      for (size_t q = 0; q < radii.size(); ++q) {
        total += weights[q] / (radii[q] * radii[q] * radii[q]);
        cdf.push_back(total);
      }
      // lattice sites along one axis, as a double so a huge box cannot overflow
      const auto n_along = [&](double a, double b) {
        return std::floor((b - a - 2.0 * r_max - 2.0 * jitter) / spacing) + 1.0;
      };
      const double fx = n_along(lo.x, hi.x), fy = n_along(lo.y, hi.y), fz = n_along(lo.z, hi.z);
      require(rd, fx > 0.0 && fy > 0.0 && fz > 0.0, e["max"], path + ".max",
              "box is too small for one particle");
      if (count >= 0)
        require(rd, static_cast<double>(count) <= fx * fy * fz, e["count"], path + ".count",
                "the box holds only " + fmt_num(fx * fy * fz) + " lattice sites at this spacing");
      const double sites = count >= 0 ? static_cast<double>(count) : fx * fy * fz;
      require(rd, sites + static_cast<double>(p.size()) <= static_cast<double>(max_particles),
              e["max"], path + ".max",
              "the case would hold more than " + std::to_string(max_particles) + " particles");
      require(rd, fx * fy <= static_cast<double>(max_particles), e["max"], path + ".max",
              "a layer of the box would hold more than " + std::to_string(max_particles) +
                  " particles");
      const int64_t nx = static_cast<int64_t>(fx), ny = static_cast<int64_t>(fy);
      const int64_t nz = static_cast<int64_t>(std::min(fz, static_cast<double>(max_particles)));
      int64_t made = 0;
      const Vec3 start = lo + Vec3{r_max + jitter, r_max + jitter, r_max + jitter};
      for (int64_t iz = 0; iz < nz && made != count; ++iz)
        for (int64_t iy = 0; iy < ny && made != count; ++iy)
          for (int64_t ix = 0; ix < nx && made != count; ++ix) {
            Vec3 x =
                start + Vec3{spacing * static_cast<double>(ix), spacing * static_cast<double>(iy),
                             spacing * static_cast<double>(iz)};
            x += Vec3{jitter * (2.0 * rng.uniform() - 1.0), jitter * (2.0 * rng.uniform() - 1.0),
                      jitter * (2.0 * rng.uniform() - 1.0)};
            const double u = rng.uniform() * total;
            size_t q = 0;
            while (q + 1 < cdf.size() && u >= cdf[q]) ++q;
            p.add(mat, radii[q], model.materials[mat].density, x, v, {});
            ++made;
          }
    }
  }
}

void read_time(const Reader& rd, const YAML::Node& root, Model& model, const Particles& p) {
  const YAML::Node t = root["time"];
  if (!t.IsDefined()) rd.fail(root, "time", "missing required key");
  rd.check_keys(t, "time", {"end", "step", "rayleigh_fraction"});
  model.t_end = rd.number(t, "time", "end", Dim::time);
  require(rd, model.t_end > 0.0, t["end"], "time.end", "must be > 0");
  const double fraction = rd.number_or(t, "time", "rayleigh_fraction", Dim::none, 0.2);
  require(rd, fraction > 0.0 && fraction <= 1.0, t["rayleigh_fraction"], "time.rayleigh_fraction",
          "must be in (0, 1]");
  double t_rayleigh = std::numeric_limits<double>::infinity();
  for (size_t q = 0; q < p.size(); ++q)
    t_rayleigh = std::min(t_rayleigh, rayleigh_time(model.materials[p.material[q]], p.radius[q]));
  const YAML::Node st = t["step"];
  const bool is_auto = !st.IsDefined() || (is_scalar(st) && st.Scalar() == "auto");
  if (is_auto) {
    if (p.size() == 0)
      rd.fail(st.IsDefined() ? st : t, "time.step", "'auto' needs at least one particle");
    model.dt = fraction * t_rayleigh;
  } else {
    model.dt = rd.scalar(st, "time.step", Dim::time);
    require(rd, model.dt > 0.0, st, "time.step", "must be > 0 or 'auto'");
    require(rd, model.dt <= t_rayleigh, st, "time.step",
            "step " + fmt_num(model.dt) + " s exceeds the Rayleigh time " + fmt_num(t_rayleigh) +
                " s of the smallest particle; the contacts would be unstable (use auto)");
  }
  require(rd, model.dt <= model.t_end, st.IsDefined() ? st : t, "time.step",
          "step is longer than time.end");
}

motion::Segment read_segment(const Reader& rd, const YAML::Node& e, const std::string& path) {
  rd.check_keys(e, path,
                {"type", "start", "end", "velocity", "from", "to", "axis", "pivot", "angle", "rate",
                 "profile", "frame"});
  motion::Segment g;
  const std::string type = rd.text(e, path, "type");
  g.t_start = rd.number(e, path, "start", Dim::time);
  g.t_end = rd.number(e, path, "end", Dim::time);
  const auto need_vec = [&](const char* key, Dim dim) {
    if (!e[key].IsDefined()) rd.fail(e, path + "." + key, "missing required key for " + type);
    return rd.vec3(e[key], path + "." + key, dim);
  };
  if (type == "hold") {
    g.kind = motion::SegmentKind::hold;
  } else if (type == "translate") {
    g.kind = motion::SegmentKind::translate;
    g.velocity = need_vec("velocity", Dim::velocity);
  } else if (type == "ramp") {
    g.kind = motion::SegmentKind::ramp;
    g.velocity = need_vec("from", Dim::velocity);
    g.velocity_end = need_vec("to", Dim::velocity);
  } else if (type == "rotate" || type == "spin") {
    g.axis = need_vec("axis", Dim::none);
    g.pivot = need_vec("pivot", Dim::length);
    if (type == "rotate") {
      g.kind = motion::SegmentKind::rotate;
      g.angle = rd.number(e, path, "angle", Dim::angle);
    } else {
      g.kind = motion::SegmentKind::spin;
      g.angular_speed = rd.number(e, path, "rate", Dim::angular_velocity);
    }
  } else {
    rd.fail(e["type"], path + ".type",
            "unknown motion '" + type + "' (hold, translate, ramp, rotate, spin)");
  }
  if (e["profile"].IsDefined())
    g.profile = rd.choice<motion::Profile>(e, path, "profile", "profile",
                                           {{"smootherstep", motion::Profile::smootherstep},
                                            {"cycloidal", motion::Profile::cycloidal},
                                            {"smoothstep", motion::Profile::smoothstep}});
  if (e["frame"].IsDefined()) {
    const std::string fr = rd.text(e, path, "frame");
    if (fr == "world")
      g.frame = motion::Frame::world;
    else if (fr != "body")
      rd.fail(e["frame"], path + ".frame", "must be 'body' or 'world', got '" + fr + "'");
  }
  return g;
}

// The triangle mesh of a mesh or primitive wall, in its t = 0 coordinates (after `transform`).
geometry::TriangleMesh read_wall_mesh(const Reader& rd, const YAML::Node& e,
                                      const std::string& path, const std::string& type,
                                      const std::string& base_dir) {
  geometry::TriangleMesh m;
  const auto len = [&](const char* key) { return rd.number(e, path, key, Dim::length); };
  const auto len_or = [&](const char* key, double d) {
    return rd.number_or(e, path, key, Dim::length, d);
  };
  const auto segments = [&](int d) {
    const int64_t n = rd.integer_or(e, path, "segments", d);
    require(rd, n >= 3 && n <= 100000, e["segments"], path + ".segments", "must be in [3, 100000]");
    return static_cast<int>(n);
  };
  if (type == "mesh") {
    rd.check_keys(e, path, {"type", "material", "file", "scale", "transform", "motion"});
    const std::filesystem::path f(rd.text(e, path, "file"));
    const std::string file =
        f.is_absolute() ? f.string() : (std::filesystem::path(base_dir) / f).string();
    const double scale = rd.number_or(e, path, "scale", Dim::none, 1.0);
    require(rd, scale > 0.0, e["scale"], path + ".scale", "must be > 0");
    if (!std::filesystem::exists(file)) rd.fail(e["file"], path + ".file", "no such file: " + file);
    m = geometry::read_stl(file, scale);  // throws InputError naming the STL file and facet
  } else if (type == "box") {
    rd.check_keys(e, path, {"type", "material", "min", "max", "open_top", "transform", "motion"});
    if (!e["min"].IsDefined()) rd.fail(e, path + ".min", "missing required key");
    if (!e["max"].IsDefined()) rd.fail(e, path + ".max", "missing required key");
    const Vec3 lo = rd.vec3(e["min"], path + ".min", Dim::length);
    const Vec3 hi = rd.vec3(e["max"], path + ".max", Dim::length);
    require(rd, hi.x > lo.x && hi.y > lo.y && hi.z > lo.z, e["max"], path + ".max",
            "must exceed min in x, y and z");
    m = geometry::make_box(lo, hi, rd.flag_or(e, path, "open_top", false));
  } else if (type == "cylinder" || type == "cone") {
    if (type == "cylinder")
      rd.check_keys(e, path,
                    {"type", "material", "radius", "bottom", "top", "segments", "capped",
                     "transform", "motion", "triangulate"});
    else
      rd.check_keys(e, path,
                    {"type", "material", "radius_bottom", "radius_top", "bottom", "top", "segments",
                     "capped", "transform", "motion", "triangulate"});
    const double r0 = type == "cylinder" ? len("radius") : len("radius_bottom");
    const double r1 = type == "cylinder" ? r0 : len("radius_top");
    const double z0 = len_or("bottom", 0.0), z1 = len("top");
    require(rd, r0 >= 0.0 && r1 >= 0.0 && r0 + r1 > 0.0,
            e[type == "cylinder" ? "radius" : "radius_bottom"],
            path + (type == "cylinder" ? ".radius" : ".radius_bottom"),
            "radii must be >= 0, not both 0");
    require(rd, z1 > z0, e["top"], path + ".top", "must exceed bottom");
    m = geometry::make_frustum(r0, z0, r1, z1, segments(48), rd.flag_or(e, path, "capped", false));
  } else if (type == "hourglass") {
    rd.check_keys(
        e, path,
        {"type", "material", "chamber_width", "thickness", "total_length", "hopper_half_angle",
         "throat_width", "throat_length", "axisymmetric", "segments", "transform", "motion"});
    geometry::HourglassDef d;
    d.chamber_width = len_or("chamber_width", d.chamber_width);
    d.thickness = len_or("thickness", d.thickness);
    d.total_length = len_or("total_length", d.total_length);
    d.hopper_half_angle_deg = rd.number_or(e, path, "hopper_half_angle", Dim::angle,
                                           d.hopper_half_angle_deg * M_PI / 180.0) *
                              180.0 / M_PI;
    d.throat_width = len_or("throat_width", d.throat_width);
    d.throat_length = len_or("throat_length", d.throat_length);
    d.axisymmetric = rd.flag_or(e, path, "axisymmetric", d.axisymmetric);
    d.segments = segments(d.segments);
    if (const auto bad = geometry::check_hourglass(d)) {
      const std::string key = bad->key == "hopper_half_angle_deg" ? "hopper_half_angle" : bad->key;
      rd.fail(e[key].IsDefined() ? e[key] : e, path + "." + key, bad->reason);
    }
    m = geometry::make_hourglass(d);
  }
  if (const YAML::Node t = e["transform"]; t.IsDefined()) {
    const std::string tp = path + ".transform";
    rd.check_keys(t, tp, {"rotate", "translate"});
    Vec3 axis{0, 0, 1};
    double angle = 0.0;
    if (const YAML::Node r = t["rotate"]; r.IsDefined()) {
      rd.check_keys(r, tp + ".rotate", {"axis", "angle"});
      if (!r["axis"].IsDefined()) rd.fail(r, tp + ".rotate.axis", "missing required key");
      axis = rd.vec3(r["axis"], tp + ".rotate.axis", Dim::none);
      require(rd, norm(axis) > 0.0, r["axis"], tp + ".rotate.axis", "must not be the zero vector");
      angle = rd.number(r, tp + ".rotate", "angle", Dim::angle);
    }
    m.transform(1.0, axis, angle, rd.vec3_or(t, tp, "translate", Dim::length, {}));
  }
  return m;
}

void read_walls(const Reader& rd, const YAML::Node& root, Model& model,
                std::vector<YAML::Node>& nodes, const std::string& base_dir) {
  const YAML::Node list = root["walls"];
  if (!list.IsDefined()) return;
  rd.expect_seq(list, "walls");
  for (size_t k = 0; k < list.size(); ++k) {
    const YAML::Node e = list[k];
    const std::string path = "walls[" + std::to_string(k) + "]";
    if (!is_map(e)) rd.fail(e, path, "expected a mapping of keys");
    const std::string type = rd.text(e, path, "type");
    PlaneWall w;
    const bool is_round = type == "cylinder" || type == "cone";
    if (is_round && !rd.flag_or(e, path, "triangulate", false)) {
      // analytic surface of revolution (exact, no facets), open ends, both sides
      if (type == "cylinder")
        rd.check_keys(e, path,
                      {"type", "material", "radius", "bottom", "top", "axis", "centre", "motion",
                       "triangulate"});
      else
        rd.check_keys(e, path,
                      {"type", "material", "radius_bottom", "radius_top", "bottom", "top", "axis",
                       "centre", "motion", "triangulate"});
      w.is_frustum = true;
      const char* rk = type == "cylinder" ? "radius" : "radius_bottom";
      w.r0 = rd.number(e, path, rk, Dim::length);
      w.r1 = type == "cylinder" ? w.r0 : rd.number(e, path, "radius_top", Dim::length);
      w.z0 = rd.number_or(e, path, "bottom", Dim::length, 0.0);
      w.z1 = rd.number(e, path, "top", Dim::length);
      require(rd, w.r0 >= 0.0 && w.r1 >= 0.0 && w.r0 + w.r1 > 0.0, e[rk], path + "." + rk,
              "radii must be >= 0, not both 0");
      require(rd, w.z1 > w.z0, e["top"], path + ".top", "must exceed bottom");
      w.point = rd.vec3_or(e, path, "centre", Dim::length, {});
      const Vec3 axis = rd.vec3_or(e, path, "axis", Dim::none, {0, 0, 1});
      require(rd, norm(axis) > 0.0, e["axis"], path + ".axis", "must not be the zero vector");
      w.normal = axis / norm(axis);
    } else if (type == "mesh" || type == "box" || is_round || type == "hourglass") {
      w.mesh = static_cast<int>(model.meshes.size());
      model.meshes.push_back(read_wall_mesh(rd, e, path, type, base_dir));
    } else if (type == "plane") {
      rd.check_keys(e, path,
                    {"type", "material", "point", "normal", "velocity", "motion", "servo"});
    } else {
      rd.fail(e["type"], path + ".type",
              "unknown wall type '" + type + "' (plane, mesh, box, cylinder, cone, hourglass)");
    }
    w.material =
        material_index(rd, model, e["material"], path + ".material", rd.text(e, path, "material"));
    if (w.mesh >= 0) {
      // meshes: the normal only orients a servo, which meshes do not have
      w.normal = {0, 0, 1};
    } else if (!w.is_frustum) {
      if (!e["point"].IsDefined()) rd.fail(e, path + ".point", "missing required key");
      if (!e["normal"].IsDefined()) rd.fail(e, path + ".normal", "missing required key");
      w.point = rd.vec3(e["point"], path + ".point", Dim::length);
      Vec3 n = rd.vec3(e["normal"], path + ".normal", Dim::none);
      const double big = std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)});
      require(rd, big > 0.0, e["normal"], path + ".normal", "must not be the zero vector");
      n = n / big;  // scale first so the norm cannot overflow
      w.normal = n / norm(n);
    }
    std::vector<motion::Segment> segments;
    if (e["velocity"].IsDefined()) {
      if (e["motion"].IsDefined())
        rd.fail(e["velocity"], path + ".velocity", "give either velocity or motion, not both");
      // shorthand: a steady translation over the whole run
      segments.push_back(motion::Segment::translate(
          0.0, model.t_end + model.dt, rd.vec3(e["velocity"], path + ".velocity", Dim::velocity),
          motion::Frame::world));
    }
    if (const YAML::Node m = e["motion"]; m.IsDefined()) {
      rd.expect_seq(m, path + ".motion");
      for (size_t q = 0; q < m.size(); ++q)
        segments.push_back(read_segment(rd, m[q], path + ".motion[" + std::to_string(q) + "]"));
      if (const auto err = motion::validate_segments(segments))
        rd.fail(m[static_cast<size_t>(std::max(err->segment, 0))],
                path + ".motion[" + std::to_string(err->segment) + "]", err->reason);
    }
    if (!segments.empty()) w.motion = motion::make_schedule(segments);
    if (const YAML::Node sv = e["servo"]; sv.IsDefined()) {
      const std::string sp = path + ".servo";
      rd.check_keys(sv, sp, {"force", "stress", "area", "gain", "relaxation", "max_speed"});
      if (sv["force"].IsDefined() == sv["stress"].IsDefined())
        rd.fail(sv, sp + ".force", "give exactly one of force or stress (with area)");
      if (sv["force"].IsDefined()) {
        if (sv["area"].IsDefined())
          rd.fail(sv["area"], sp + ".area", "area goes with stress, not with force");
        w.servo_force = rd.number(sv, sp, "force", Dim::force);
      } else {
        const double area = rd.number(sv, sp, "area", Dim::area);
        require(rd, area > 0.0, sv["area"], sp + ".area", "must be > 0");
        w.servo_force = rd.number(sv, sp, "stress", Dim::pressure) * area;
      }
      require(rd, w.servo_force > 0.0, sv["force"].IsDefined() ? sv["force"] : sv["stress"],
              sp + (sv["force"].IsDefined() ? ".force" : ".stress"),
              "must be > 0 (the wall pushes on the particles)");
      w.servo_max_speed = rd.number_or(sv, sp, "max_speed", Dim::velocity, 0.01);
      require(rd, w.servo_max_speed > 0.0, sv["max_speed"], sp + ".max_speed", "must be > 0");
      if (sv["gain"].IsDefined()) {
        w.servo_gain = rd.scalar(sv["gain"], sp + ".gain", Dim::none);
        require(rd, w.servo_gain > 0.0, sv["gain"], sp + ".gain", "must be > 0 (m/(s N))");
      }
      w.servo_relaxation = rd.number_or(sv, sp, "relaxation", Dim::none, w.servo_relaxation);
      require(rd, w.servo_relaxation > 0.0 && w.servo_relaxation <= 0.5, sv["relaxation"],
              sp + ".relaxation", "must be in (0, 0.5]");
      w.has_servo = true;
    }
    model.walls.push_back(w);
    nodes.push_back(e);
  }
}

// Centrifuge: the case runs in the frame of a rotor (motion/rotating_frame.hpp).
void read_frame(const Reader& rd, const YAML::Node& root, Model& model) {
  const YAML::Node f = root["frame"];
  if (!f.IsDefined()) return;
  const std::string path = "frame";
  rd.check_keys(f, path, {"type", "axis", "centre", "omega", "g_level", "radius", "spin_up"});
  const std::string type = rd.text(f, path, "type");
  if (type != "centrifuge")
    rd.fail(f["type"], path + ".type", "unknown frame '" + type + "' (centrifuge)");
  if (!f["axis"].IsDefined()) rd.fail(f, path + ".axis", "missing required key");
  const Vec3 axis = rd.vec3(f["axis"], path + ".axis", Dim::none);
  const Vec3 centre = rd.vec3_or(f, path, "centre", Dim::length, {});
  double omega = 0.0;
  if (f["omega"].IsDefined() == f["g_level"].IsDefined())
    rd.fail(f, path + ".omega", "give exactly one of omega or g_level (with radius)");
  if (f["omega"].IsDefined()) {
    omega = rd.number(f, path, "omega", Dim::angular_velocity);
  } else {
    const double G = rd.number(f, path, "g_level", Dim::none);
    require(rd, G > 0.0, f["g_level"], path + ".g_level", "must be > 0");
    const double r = rd.number(f, path, "radius", Dim::length);
    require(rd, r > 0.0, f["radius"], path + ".radius",
            "must be > 0 (distance from the axis where the G level is reached)");
    omega = motion::omega_for_g_level(G, r);
  }
  model.frame = motion::constant_frame(axis, centre, omega);
  if (const YAML::Node s = f["spin_up"]; s.IsDefined()) {
    rd.check_keys(s, path + ".spin_up", {"from", "start", "end"});
    const double w0 = rd.number_or(s, path + ".spin_up", "from", Dim::angular_velocity, 0.0);
    const double t0 = rd.number(s, path + ".spin_up", "start", Dim::time);
    const double t1 = rd.number(s, path + ".spin_up", "end", Dim::time);
    require(rd, t0 >= 0.0 && t1 > t0, s["end"], path + ".spin_up.end", "must exceed start >= 0");
    model.frame = motion::spin_up_frame(axis, centre, w0, omega, t0, t1);
  }
  if (const char* why = motion::validate_frame(model.frame)) rd.fail(f, path, why);
  model.has_frame = true;
}

// Particles placed overlapping each other or a wall by more than the overlap guard would stop
// the run at its first step: refuse the case instead, before anything is written.
void check_start_overlaps(const Reader& rd, const YAML::Node& root, const Case& c) {
  if (c.state.particles.size() == 0) return;
  State s = c.state;
  Workspace ws;
  const OverlapReport r = start_overlap(c.model, s, ws);  // the run's own first force pass
  if (r.ratio <= c.model.max_overlap_fraction) return;
  const char* key = r.is_wall ? "walls" : root["particles"].IsDefined() ? "particles" : "fill";
  rd.fail(root[key], key,
          r.pair + " start overlapping by " + fmt_num(100.0 * r.ratio) +
              " % of the smaller radius (guards.max_overlap_fraction is " +
              fmt_num(100.0 * c.model.max_overlap_fraction) + " %)");
}

Case parse(const YAML::Node& root, const std::string& file, const std::string& base_dir,
           int64_t max_particles) {
  Reader rd(file);
  Case c;
  c.file = file;
  c.base_dir = base_dir;
  Model& model = c.model;
  if (!is_map(root)) rd.fail(root, "(top level)", "a case file is a mapping of keys");
  rd.check_keys(root, "",
                {"time", "gravity", "materials", "interactions", "particles", "fill", "walls",
                 "output", "domain", "neighbor", "guards", "checkpoint", "frame"});

  read_materials(rd, root, model);
  model.gravity = rd.vec3_or(root, "", "gravity", Dim::acceleration, {0.0, 0.0, -kEarthGravity});
  read_frame(rd, root, model);
  std::vector<YAML::Node> inter_nodes, wall_nodes;
  const std::vector<InteractionDef> inter = read_interactions(rd, root, model, inter_nodes);
  resolve_interactions(model, inter);
  read_particles(rd, root, c, max_particles);
  const Particles& p = c.state.particles;
  read_time(rd, root, model, p);
  read_walls(rd, root, model, wall_nodes, base_dir);

  // every material pair that can touch needs an interaction
  std::set<int> used_p(p.material.begin(), p.material.end());
  for (int a : used_p) {
    for (int b : used_p)
      if (!model.has_interaction(a, b))
        rd.fail(root["interactions"], "interactions",
                "no interaction for particle materials [" + model.materials[a].name + ", " +
                    model.materials[b].name + "]");
    for (size_t w = 0; w < model.walls.size(); ++w)
      if (!model.has_interaction(a, model.walls[w].material))
        rd.fail(wall_nodes[w], "walls[" + std::to_string(w) + "].material",
                "no interaction for particle material '" + model.materials[a].name +
                    "' with wall material '" + model.materials[model.walls[w].material].name + "'");
  }

  // neighbour search, guards, domain
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  model.skin = 0.4 * r_max;
  if (const YAML::Node nb = root["neighbor"]; nb.IsDefined()) {
    rd.check_keys(nb, "neighbor", {"skin"});
    model.skin = rd.number_or(nb, "neighbor", "skin", Dim::length, model.skin);
    require(rd, model.skin > 0.0, nb["skin"], "neighbor.skin", "must be > 0");
  }
  if (const YAML::Node g = root["guards"]; g.IsDefined()) {
    rd.check_keys(g, "guards", {"max_overlap_fraction", "max_speed"});
    model.max_speed = rd.number_or(g, "guards", "max_speed", Dim::velocity, model.max_speed);
    require(rd, model.max_speed > 0.0, g["max_speed"], "guards.max_speed", "must be > 0");
    model.max_overlap_fraction =
        rd.number_or(g, "guards", "max_overlap_fraction", Dim::none, model.max_overlap_fraction);
    require(rd, model.max_overlap_fraction > 0.0 && model.max_overlap_fraction <= 1.0,
            g["max_overlap_fraction"], "guards.max_overlap_fraction", "must be in (0, 1]");
  }
  for (size_t q = 0; q < p.size(); ++q)
    if (norm(p.v[q]) > model.max_speed)
      rd.fail(root["guards"].IsDefined() ? root["guards"] : root, "guards.max_speed",
              "particle " + std::to_string(q) + " starts at " + fmt_num(norm(p.v[q])) +
                  " m/s, above the speed guard " + fmt_num(model.max_speed) + " m/s");
  if (const YAML::Node d = root["domain"]; d.IsDefined()) {
    rd.check_keys(d, "domain", {"min", "max", "outside"});
    if (d["outside"].IsDefined())
      model.remove_outside_domain = rd.choice<bool>(d, "domain", "outside", "outside rule",
                                                    {{"stop", false}, {"remove", true}});
    if (!d["min"].IsDefined()) rd.fail(d, "domain.min", "missing required key");
    if (!d["max"].IsDefined()) rd.fail(d, "domain.max", "missing required key");
    model.domain_min = rd.vec3(d["min"], "domain.min", Dim::length);
    model.domain_max = rd.vec3(d["max"], "domain.max", Dim::length);
    const Vec3 a = model.domain_min, b = model.domain_max;
    require(rd, b.x > a.x && b.y > a.y && b.z > a.z, d["max"], "domain.max",
            "must exceed domain.min in x, y and z");
    model.has_domain = true;
    for (size_t q = 0; q < p.size(); ++q) {
      const Vec3 x = p.x[q];
      if (x.x < a.x || x.y < a.y || x.z < a.z || x.x > b.x || x.y > b.y || x.z > b.z)
        rd.fail(d, "domain", "particle " + std::to_string(q) + " starts outside the domain");
    }
  }

  // output
  if (const YAML::Node o = root["output"]; o.IsDefined()) {
    rd.check_keys(o, "output",
                  {"directory", "interval", "particles_csv", "contacts_csv", "walls_csv", "vtk"});
    if (o["directory"].IsDefined()) c.output.directory = rd.text(o, "output", "directory");
    c.output.interval = rd.number_or(o, "output", "interval", Dim::time, 0.0);
    if (o["interval"].IsDefined())
      require(rd, c.output.interval >= model.dt, o["interval"], "output.interval",
              "must not be below the time step " + fmt_num(model.dt) + " s");
    c.output.particles_csv = rd.flag_or(o, "output", "particles_csv", c.output.particles_csv);
    c.output.contacts_csv = rd.flag_or(o, "output", "contacts_csv", c.output.contacts_csv);
    c.output.vtk = rd.flag_or(o, "output", "vtk", c.output.vtk);
    c.output.walls_csv = rd.flag_or(o, "output", "walls_csv", c.output.walls_csv);
  }
  if (model.walls.empty()) c.output.walls_csv = false;
  if (c.output.interval <= 0.0) c.output.interval = std::max(model.t_end / 100.0, model.dt);
  if (const YAML::Node k = root["checkpoint"]; k.IsDefined()) {
    rd.check_keys(k, "checkpoint", {"interval", "enabled"});
    c.output.checkpoint = rd.flag_or(k, "checkpoint", "enabled", true);
    c.output.checkpoint_interval = rd.number_or(k, "checkpoint", "interval", Dim::time, 0.0);
    if (k["interval"].IsDefined())
      require(rd, c.output.checkpoint_interval >= model.dt, k["interval"], "checkpoint.interval",
              "must not be below the time step " + fmt_num(model.dt) + " s");
  }
  if (c.output.checkpoint_interval <= 0.0)
    c.output.checkpoint_interval = std::max(model.t_end / 10.0, model.dt);
  check_start_overlaps(rd, root, c);
  return c;
}

YAML::Node load_yaml(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(name, e.mark.line + 1, "(syntax)", e.msg);
  }
}

}  // namespace

Case load_case_text(const std::string& text, const std::string& name, const std::string& base_dir,
                    int64_t max_particles) {
  Case c = parse(load_yaml(text, name), name, base_dir, max_particles);
  c.text = text;
  return c;
}

Case load_case_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "(file)", "cannot open the case file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return load_case_text(ss.str(), path, parent.empty() ? "." : parent.string());
}

const std::string& default_case_text() {
  static const std::string text = kDefaultCaseYaml;
  return text;
}

}  // namespace sg
