#include "sandglass/probe/probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sandglass/core/sphere.hpp"
#include "sandglass/wall/wall.hpp"

namespace sg::probe {

Dim unit_of(Kind k) {
  switch (k) {
    case Kind::mass:
      return Dim::mass;
    case Kind::bulk_density:
      return Dim::density;
    case Kind::surface_profile:
      return Dim::length;
    case Kind::wall_force:
      return Dim::force;
    case Kind::wall_stress:
      return Dim::pressure;
  }
  return Dim::none;
}

bool is_scalar(Kind k) {
  return k != Kind::surface_profile;
}

Vec3 to_probe_frame(const Model& model, const State& state, int attached_to, Vec3 world) {
  if (attached_to < 0) return world;
  const size_t w = static_cast<size_t>(attached_to);
  const double offset = w < state.wall_offset.size() ? state.wall_offset[w] : 0.0;
  const WallFrame f = wall_frame(model.walls[w], state.time, offset);
  // world = pose(body) + offset n
  return motion::apply(motion::inverse(f.pose), world - offset * f.normal);
}

double mass_in(const Model& model, const State& state, const Region& region, int attached_to) {
  const Particles& p = state.particles;
  double m = 0.0;
  for (size_t q = 0; q < p.size(); ++q)
    if (region.contains(to_probe_frame(model, state, attached_to, p.x[q]))) m += p.mass[q];
  return m;
}

BulkDensity bulk_density(const Model& model, const State& state, const Region& region,
                         int attached_to) {
  const Particles& p = state.particles;
  double mass = 0.0, solid = 0.0;
  for (size_t q = 0; q < p.size(); ++q) {
    const double v =
        region.sphere_volume_inside(to_probe_frame(model, state, attached_to, p.x[q]), p.radius[q]);
    if (v <= 0.0) continue;
    solid += v;
    mass += v * p.mass[q] / sphere_volume(p.radius[q]);  // the particle's own density
  }
  const double V = region.volume();
  return {mass / V, solid / V};
}

SurfaceProfile surface_profile(const Model& model, const State& state, const Region& region,
                               Vec3 axis, Vec3 up, int bins, int attached_to) {
  SurfaceProfile s;
  double lo, hi;
  region.extent(axis, lo, hi);
  const double width = (hi - lo) / bins;
  s.centre.resize(static_cast<size_t>(bins));
  s.height.assign(static_cast<size_t>(bins), std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < bins; ++k) s.centre[static_cast<size_t>(k)] = lo + (k + 0.5) * width;
  const Particles& p = state.particles;
  for (size_t q = 0; q < p.size(); ++q) {
    const Vec3 x = to_probe_frame(model, state, attached_to, p.x[q]);
    if (!region.contains(x)) continue;
    const int k =
        std::clamp(static_cast<int>(std::floor((dot(x, axis) - lo) / width)), 0, bins - 1);
    const double top = dot(x, up) + p.radius[q];
    double& h = s.height[static_cast<size_t>(k)];
    if (std::isnan(h) || top > h) h = top;
  }
  return s;
}

double wall_force(const Model& model, const State& state, const std::vector<WallLoad>& loads,
                  int wall, Component component) {
  const size_t w = static_cast<size_t>(wall);
  const Vec3 f = loads[w].force;
  switch (component) {
    case Component::x:
      return f.x;
    case Component::y:
      return f.y;
    case Component::z:
      return f.z;
    case Component::normal: {
      const double offset = w < state.wall_offset.size() ? state.wall_offset[w] : 0.0;
      return -dot(f, wall_frame(model.walls[w], state.time, offset).normal);
    }
  }
  return 0.0;
}

void evaluate(const ProbeDef& d, const Model& model, const State& state,
              const std::vector<WallLoad>& loads, std::vector<Row>& out) {
  switch (d.kind) {
    case Kind::mass:
      out.push_back({d.name, mass_in(model, state, d.region, d.attached_to)});
      return;
    case Kind::bulk_density: {
      const BulkDensity b = bulk_density(model, state, d.region, d.attached_to);
      out.push_back({d.name, b.density});
      out.push_back({d.name + ".packing_fraction", b.packing_fraction});
      return;
    }
    case Kind::surface_profile: {
      const SurfaceProfile s =
          surface_profile(model, state, d.region, d.axis, d.up, d.bins, d.attached_to);
      for (size_t k = 0; k < s.height.size(); ++k)
        out.push_back({d.name + "[" + std::to_string(k) + "]", s.height[k]});
      for (size_t k = 0; k < s.centre.size(); ++k)
        out.push_back({d.name + ".x[" + std::to_string(k) + "]", s.centre[k]});
      return;
    }
    case Kind::wall_force:
      out.push_back({d.name, wall_force(model, state, loads, d.wall, d.component)});
      return;
    case Kind::wall_stress:
      out.push_back({d.name, wall_force(model, state, loads, d.wall, Component::normal) / d.area});
      return;
  }
}

double value(const ProbeDef& d, const Model& model, const State& state,
             const std::vector<WallLoad>& loads) {
  std::vector<Row> rows;
  evaluate(d, model, state, loads, rows);
  return rows.empty() ? 0.0 : rows.front().value;
}

}  // namespace sg::probe
