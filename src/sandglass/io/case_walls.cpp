// Case file sections: walls (planes, meshes, primitives), their motion and servo.
#include <cmath>
#include <filesystem>

#include "sandglass/core/constants.hpp"
#include "sandglass/geometry/hourglass.hpp"
#include "sandglass/geometry/primitives.hpp"
#include "sandglass/geometry/stl_reader.hpp"
#include "sandglass/io/case_sections.hpp"

namespace sg::caseio {

namespace {

// One motion segment; with `phase: NAME` its start (default 0) and end (default: the phase's
// length) count from the phase's start, and *phase is the phase's index (else -1).
motion::Segment read_segment(const Reader& rd, const YAML::Node& e, const std::string& path,
                             const std::vector<phase::PhaseDef>& phases, int* phase,
                             bool* has_end) {
  rd.check_keys(e, path,
                {"type", "start", "end", "velocity", "from", "to", "axis", "pivot", "angle", "rate",
                 "profile", "frame", "phase"});
  motion::Segment g;
  const std::string type = rd.text(e, path, "type");
  *phase = -1;
  *has_end = true;
  if (e["phase"].IsDefined()) {
    const std::string name = rd.text(e, path, "phase");
    std::string list;
    for (size_t k = 0; k < phases.size(); ++k) {
      if (phases[k].name == name) *phase = static_cast<int>(k);
      list += (list.empty() ? "" : ", ") + phases[k].name;
    }
    if (*phase < 0)
      rd.fail(e["phase"], path + ".phase",
              "unknown phase '" + name + "' (" + (list.empty() ? "the case has no phases" : list) +
                  ")");
    const phase::PhaseDef& ph = phases[static_cast<size_t>(*phase)];
    g.t_start = rd.number_or(e, path, "start", Dim::time, 0.0);
    *has_end = e["end"].IsDefined();
    if (*has_end) {
      g.t_end = rd.number(e, path, "end", Dim::time);
    } else if (ph.duration >= 0.0) {
      g.t_end = ph.duration;
    } else if (ph.until == phase::Until::time) {
      g.t_end = g.t_start + 1.0;  // the phase's length is known when it starts; checked then
    } else {
      rd.fail(e, path + ".end",
              "phase '" + name +
                  "' ends on a condition, its length is not known in advance: give the "
                  "segment an end (from the phase's start)");
    }
    *has_end = *has_end || ph.duration >= 0.0;
  } else {
    g.t_start = rd.number(e, path, "start", Dim::time);
    g.t_end = rd.number(e, path, "end", Dim::time);
  }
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
                                           d.hopper_half_angle_deg * kPi / 180.0) *
                              180.0 / kPi;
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

}  // namespace

void read_walls(const Reader& rd, const YAML::Node& root, Model& model,
                std::vector<YAML::Node>& nodes, const std::string& base_dir,
                const std::vector<phase::PhaseDef>& phases) {
  const YAML::Node list = root["walls"];
  if (!list.IsDefined()) return;
  rd.expect_seq(list, "walls");
  for (size_t k = 0; k < list.size(); ++k) {
    const YAML::Node e = list[k];
    const std::string path = "walls[" + std::to_string(k) + "]";
    if (!is_map(e)) rd.fail(e, path, "expected a mapping of keys");
    const std::string type = rd.text(e, path, "type");
    Wall w;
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
      // (with phases and no time.end: to the latest end the phases allow, or for ever)
      const double until = run_horizon(model, phases);
      segments.push_back(motion::Segment::translate(
          0.0, std::isfinite(until) ? until + model.dt : 1e300,
          rd.vec3(e["velocity"], path + ".velocity", Dim::velocity), motion::Frame::world));
    }
    if (const YAML::Node m = e["motion"]; m.IsDefined()) {
      rd.expect_seq(m, path + ".motion");
      std::vector<int> where;  // motion index of each absolute segment
      for (size_t q = 0; q < m.size(); ++q) {
        const std::string mp = path + ".motion[" + std::to_string(q) + "]";
        int ph = -1;
        bool has_end = true;
        const motion::Segment g = read_segment(rd, m[q], mp, phases, &ph, &has_end);
        if (ph < 0) {
          segments.push_back(g);
          where.push_back(static_cast<int>(q));
          continue;
        }
        // alone and against the same phase's segments, in the phase's own time
        std::vector<motion::Segment> same{g};
        for (const Wall::PhaseSegment& o : w.phase_segments)
          if (o.phase == ph) same.push_back(o.segment);
        if (const auto err = motion::validate_segments(same))
          rd.fail(m[q], mp, "(from the start of phase '" + phases[ph].name + "') " + err->reason);
        w.phase_segments.push_back({ph, static_cast<int>(q), has_end, g});
      }
      if (const auto err = motion::validate_segments(segments)) {
        const int q = where[static_cast<size_t>(std::max(err->segment, 0))];
        rd.fail(m[static_cast<size_t>(q)], path + ".motion[" + std::to_string(q) + "]",
                err->reason);
      }
    }
    w.segments = segments;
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

}  // namespace sg::caseio
