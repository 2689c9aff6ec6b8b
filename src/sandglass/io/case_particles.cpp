// Case file sections: particles listed one by one (or from a data file) and lattice fill blocks
// (read and sized here; insert::place_lattice places them).
#include <cmath>
#include <filesystem>

#include "sandglass/insert/lattice.hpp"
#include "sandglass/io/case_sections.hpp"
#include "sandglass/io/lammps_data.hpp"

namespace sg::caseio {

// Particle list entries and fill blocks.
void read_particles(const Reader& rd, const YAML::Node& root, Case& c, int64_t max_particles,
                    std::vector<insert::LatticeFill>& fills) {
  Model& model = c.model;
  Particles& p = c.state.particles;
  if (const YAML::Node pf = root["particles"]; is_map(pf)) {
    // particles from a data file: particles: {file: ..., format: lammps_data, material: ...}
    rd.check_keys(pf, "particles", {"file", "format", "material"});
    const std::string format = rd.text(pf, "particles", "format");
    if (format != "lammps_data")
      rd.fail(pf["format"], "particles.format", "unknown format '" + format + "' (lammps_data)");
    const int mat = material_index(rd, model, pf["material"], "particles.material",
                                   rd.text(pf, "particles", "material"));
    const std::filesystem::path f(rd.text(pf, "particles", "file"));
    const std::string file =
        f.is_absolute() ? f.string() : (std::filesystem::path(c.base_dir) / f).string();
    if (!std::filesystem::exists(file))
      rd.fail(pf["file"], "particles.file", "no such file: " + file);
    const std::vector<DataParticle> data = read_lammps_data(file, "particles.file");
    require(rd, static_cast<int64_t>(data.size() + p.size()) <= max_particles, pf["file"],
            "particles.file",
            "the case would hold more than " + std::to_string(max_particles) + " particles");
    const double rho = model.materials[mat].density;
    for (const DataParticle& d : data) {
      require(rd, std::fabs(d.density - rho) <= 1e-9 * rho, pf["material"], "particles.material",
              "particle " + std::to_string(d.id) + " of " + file + " has density " +
                  fmt_num(d.density) + " kg/m^3, the material " + fmt_num(rho) + " kg/m^3");
      p.add(mat, d.radius, rho, d.x, {}, {});
    }
  } else if (const YAML::Node list = root["particles"]; list.IsDefined()) {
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
  // fill blocks: read and sized here, placed by insert::place_lattice (run/load_case.cpp)
  int64_t planned = static_cast<int64_t>(p.size());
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
      insert::LatticeFill f;
      f.material = mat;
      f.density = model.materials[mat].density;
      f.radii = radii;
      f.weights = weights;
      f.lo = lo;
      f.spacing = spacing;
      f.jitter = jitter;
      f.seed = static_cast<uint64_t>(rd.integer_or(e, path, "seed", 1));
      f.velocity = rd.vec3_or(e, path, "velocity", Dim::velocity, {});
      const auto n_along = [&](double a, double b) {
        return insert::lattice_sites(b - a, r_max, jitter, spacing);
      };
      const double fx = n_along(lo.x, hi.x), fy = n_along(lo.y, hi.y), fz = n_along(lo.z, hi.z);
      require(rd, fx > 0.0 && fy > 0.0 && fz > 0.0, e["max"], path + ".max",
              "box is too small for one particle");
      if (count >= 0)
        require(rd, static_cast<double>(count) <= fx * fy * fz, e["count"], path + ".count",
                "the box holds only " + fmt_num(fx * fy * fz) + " lattice sites at this spacing");
      const double sites = count >= 0 ? static_cast<double>(count) : fx * fy * fz;
      require(rd, sites + static_cast<double>(planned) <= static_cast<double>(max_particles),
              e["max"], path + ".max",
              "the case would hold more than " + std::to_string(max_particles) + " particles");
      require(rd, fx * fy <= static_cast<double>(max_particles), e["max"], path + ".max",
              "a layer of the box would hold more than " + std::to_string(max_particles) +
                  " particles");
      f.nx = static_cast<int64_t>(fx);
      f.ny = static_cast<int64_t>(fy);
      f.nz = static_cast<int64_t>(std::min(fz, static_cast<double>(max_particles)));
      f.count = static_cast<int64_t>(sites);  // the given count, or every site
      planned += f.count;
      fills.push_back(std::move(f));
    }
  }
}

}  // namespace sg::caseio
