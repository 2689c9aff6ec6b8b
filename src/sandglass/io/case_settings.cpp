// Case file sections: time, frame, neighbour search, guards, domain, output and checkpoints.
#include <cmath>
#include <limits>
#include <vector>

#include "sandglass/io/case_sections.hpp"
#include "sandglass/model/time_step.hpp"

namespace sg::caseio {

void read_time(const Reader& rd, const YAML::Node& root, Model& model, const Particles& p) {
  const YAML::Node t = root["time"];
  if (!t.IsDefined()) rd.fail(root, "time", "missing required key");
  rd.check_keys(t, "time",
                {"end", "step", "rayleigh_fraction", "steps_per_contact", "impact_speed"});
  if (!t["end"].IsDefined() && root["phases"].IsDefined()) {
    model.t_end = std::numeric_limits<double>::infinity();  // the phases end the run
  } else {
    model.t_end = rd.number(t, "time", "end", Dim::time);
    require(rd, model.t_end > 0.0, t["end"], "time.end", "must be > 0");
  }
  const double fraction = rd.number_or(t, "time", "rayleigh_fraction", Dim::none, 0.2);
  require(rd, fraction > 0.0 && fraction <= 1.0, t["rayleigh_fraction"], "time.rayleigh_fraction",
          "must be in (0, 1]");
  const YAML::Node st = t["step"];
  const bool is_auto = !st.IsDefined() || (is_scalar(st) && st.Scalar() == "auto");
  if (t["impact_speed"].IsDefined()) {
    model.impact_speed = rd.number(t, "time", "impact_speed", Dim::velocity);
    require(rd, model.impact_speed > 0.0, t["impact_speed"], "time.impact_speed", "must be > 0");
  }
  // the scales of the step (model/time_step.hpp)
  const TimeScales scales = time_scales(model, p, model.impact_speed);
  const double t_rayleigh = scales.rayleigh;
  if (std::isfinite(scales.contact)) model.contact_time = scales.contact;
  if (t["steps_per_contact"].IsDefined()) {
    const YAML::Node n = t["steps_per_contact"];
    if (!is_auto)
      rd.fail(n, "time.steps_per_contact", "goes with step: auto, not an explicit step");
    if (t["rayleigh_fraction"].IsDefined())
      rd.fail(n, "time.steps_per_contact", "give either steps_per_contact or rayleigh_fraction");
    if (!t["impact_speed"].IsDefined())
      rd.fail(n, "time.impact_speed", "required with steps_per_contact (the fastest impact, m/s)");
    const double steps = rd.number(t, "time", "steps_per_contact", Dim::none);
    require(rd, steps >= 1.0, n, "time.steps_per_contact", "must be >= 1");
    if (p.size() == 0) rd.fail(n, "time.steps_per_contact", "needs at least one particle");
    model.dt = time_step(StepRule::steps_per_contact, steps, scales);
    require(rd, model.dt <= t_rayleigh, n, "time.steps_per_contact",
            "gives a step of " + fmt_num(model.dt) + " s, above the Rayleigh time " +
                fmt_num(t_rayleigh) + " s of the smallest particle (unstable): raise it");
  } else if (is_auto) {
    if (p.size() == 0)
      rd.fail(st.IsDefined() ? st : t, "time.step", "'auto' needs at least one particle");
    model.dt = time_step(StepRule::rayleigh_fraction, fraction, scales);
  } else {
    model.dt = time_step(StepRule::given, rd.scalar(st, "time.step", Dim::time), scales);
    require(rd, model.dt > 0.0, st, "time.step", "must be > 0 or 'auto'");
    require(rd, model.dt <= t_rayleigh, st, "time.step",
            "step " + fmt_num(model.dt) + " s exceeds the Rayleigh time " + fmt_num(t_rayleigh) +
                " s of the smallest particle; the contacts would be unstable (use auto)");
  }
  require(rd, model.dt <= model.t_end, st.IsDefined() ? st : t, "time.step",
          "step is longer than time.end");
}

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

namespace {
// domain.periodic: a list of distinct axis names (x, y, z); the period is max - min.
void read_periodic(const Reader& rd, const YAML::Node& d, Model& model) {
  const YAML::Node per = d["periodic"];
  if (!per.IsDefined()) return;
  const std::string key = "domain.periodic";
  rd.expect_seq(per, key);
  bool axis[3] = {false, false, false};
  for (size_t k = 0; k < per.size(); ++k) {
    const YAML::Node a = per[k];
    const std::string name = is_scalar(a) ? a.Scalar() : std::string();
    const int q = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
    if (q < 0)
      rd.fail(
          a, key,
          "unknown axis '" + (is_scalar(a) ? name : std::string("(not a name)")) + "' (x, y, z)");
    if (axis[q]) rd.fail(a, key, "axis '" + name + "' given twice");
    axis[q] = true;
  }
  if (model.has_frame)
    rd.fail(per, key,
            "a rotating frame is not periodic (its centrifugal field depends on position); "
            "drop frame or periodic");
  set_periodic(model, axis[0], axis[1], axis[2]);
}
}  // namespace

void read_limits(const Reader& rd, const YAML::Node& root, Model& model, const Particles& p) {
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  model.skin = 0.4 * r_max;
  if (const YAML::Node nb = root["neighbor"]; nb.IsDefined()) {
    rd.check_keys(nb, "neighbor", {"skin", "sort"});
    model.skin = rd.number_or(nb, "neighbor", "skin", Dim::length, model.skin);
    require(rd, model.skin > 0.0, nb["skin"], "neighbor.skin", "must be > 0");
    model.sort_particles = rd.flag_or(nb, "neighbor", "sort", model.sort_particles);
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
    rd.check_keys(d, "domain", {"min", "max", "outside", "periodic"});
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
    read_periodic(rd, d, model);
    for (size_t q = 0; q < p.size(); ++q) {
      const Vec3 x = p.x[q];
      if (x.x < a.x || x.y < a.y || x.z < a.z || x.x > b.x || x.y > b.y || x.z > b.z)
        rd.fail(d, "domain", "particle " + std::to_string(q) + " starts outside the domain");
    }
  }
}

void read_output(const Reader& rd, const YAML::Node& root, Case& c) {
  const Model& model = c.model;
  if (const YAML::Node o = root["output"]; o.IsDefined()) {
    rd.check_keys(o, "output",
                  {"directory", "interval", "particles_csv", "contacts_csv", "walls_csv",
                   "energy_csv", "vtk"});
    if (o["directory"].IsDefined()) c.output.directory = rd.text(o, "output", "directory");
    c.output.interval = rd.number_or(o, "output", "interval", Dim::time, 0.0);
    if (o["interval"].IsDefined())
      require(rd, c.output.interval >= model.dt, o["interval"], "output.interval",
              "must not be below the time step " + fmt_num(model.dt) + " s");
    c.output.particles_csv = rd.flag_or(o, "output", "particles_csv", c.output.particles_csv);
    c.output.contacts_csv = rd.flag_or(o, "output", "contacts_csv", c.output.contacts_csv);
    c.output.vtk = rd.flag_or(o, "output", "vtk", c.output.vtk);
    c.output.walls_csv = rd.flag_or(o, "output", "walls_csv", c.output.walls_csv);
    c.output.energy_csv = rd.flag_or(o, "output", "energy_csv", c.output.energy_csv);
  }
  c.model.track_energy = c.output.energy_csv;
  if (model.walls.empty()) c.output.walls_csv = false;
  const double horizon = run_horizon(model, c.phases);
  if (!std::isfinite(horizon) && c.output.interval <= 0.0)
    rd.fail(root["output"].IsDefined() ? root["output"] : root, "output.interval",
            "required when the run has no known end (no time.end, and a phase without duration, "
            "until.time or max_duration)");
  if (c.output.interval <= 0.0) c.output.interval = std::max(horizon / 100.0, model.dt);
  if (const YAML::Node k = root["checkpoint"]; k.IsDefined()) {
    rd.check_keys(k, "checkpoint", {"interval", "enabled"});
    c.output.checkpoint = rd.flag_or(k, "checkpoint", "enabled", true);
    c.output.checkpoint_interval = rd.number_or(k, "checkpoint", "interval", Dim::time, 0.0);
    if (k["interval"].IsDefined())
      require(rd, c.output.checkpoint_interval >= model.dt, k["interval"], "checkpoint.interval",
              "must not be below the time step " + fmt_num(model.dt) + " s");
  }
  if (c.output.checkpoint_interval <= 0.0)
    c.output.checkpoint_interval =
        std::isfinite(horizon) ? std::max(horizon / 10.0, model.dt) : 10.0 * c.output.interval;
}

}  // namespace sg::caseio
