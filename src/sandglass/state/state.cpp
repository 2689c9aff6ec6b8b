#include "sandglass/state/state.hpp"

#include <cstring>
#include <numbers>

#include "sandglass/core/hash.hpp"

namespace sg {

void Particles::add(int mat, double r, double density, Vec3 pos, Vec3 vel, Vec3 omega) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  x.push_back(pos);
  v.push_back(vel);
  w.push_back(omega);
  f.push_back({});
  torque.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  material.push_back(mat);
}

void Contacts::resize(size_t n) {
  i.resize(n);
  j.resize(n);
  mesh_set.resize(n, -1);
  history.resize(n);
  delta.resize(n);
  F_normal.resize(n);
  F_t.resize(n);
  is_active.resize(n);
}

uint64_t state_hash(const State& s) {
  uint64_t h = kFnvOffset;
  const Particles& p = s.particles;
  fnv1a(h, p.x.data(), p.x.size() * sizeof(Vec3));
  fnv1a(h, p.v.data(), p.v.size() * sizeof(Vec3));
  fnv1a(h, p.w.data(), p.w.size() * sizeof(Vec3));
  return h;
}

}  // namespace sg
