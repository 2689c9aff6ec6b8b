#include "sandglass/state/state.hpp"

#include <algorithm>
#include <cstring>
#include <numbers>

#include "sandglass/core/hash.hpp"
#include "sandglass/core/sphere.hpp"

namespace sg {

void Particles::add(int mat, double r, double density, Vec3 pos, Vec3 vel, Vec3 omega) {
  const double m = sphere_mass(density, r);
  x.push_back(pos);
  v.push_back(vel);
  w.push_back(omega);
  f.push_back({});
  torque.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  material.push_back(mat);
  id.push_back(static_cast<int64_t>(id.size()));
}

namespace {
template <class Vector>
void compact(Vector& v, const std::vector<char>& keep) {
  size_t out = 0;
  for (size_t q = 0; q < v.size(); ++q)
    if (keep[q]) v[out++] = v[q];
  v.resize(out);
}
}  // namespace

void remove_particles(State& s, const std::vector<char>& keep) {
  Particles& p = s.particles;
  std::vector<int> new_index(p.size(), -1);
  int next = 0;
  for (size_t q = 0; q < p.size(); ++q)
    if (keep[q]) new_index[q] = next++;
  s.n_removed += static_cast<int64_t>(p.size()) - next;
  Particles::each_array(p, [&](auto& a) { compact(a, keep); });
  // contacts: drop those of removed particles; the renumbering is monotone, so the list stays
  // sorted by (i, j)
  Contacts& c = s.contacts;
  std::vector<char> keep_c(c.size());
  std::vector<MeshSlots> slots;
  for (size_t k = 0; k < c.size(); ++k) {
    keep_c[k] = new_index[c.i[k]] >= 0 && (c.j[k] < 0 || new_index[c.j[k]] >= 0);
    if (!keep_c[k]) continue;
    c.i[k] = new_index[c.i[k]];
    if (c.j[k] >= 0) c.j[k] = new_index[c.j[k]];
    if (c.mesh_set[k] >= 0) {
      slots.push_back(s.mesh_slots[c.mesh_set[k]]);
      c.mesh_set[k] = static_cast<int>(slots.size()) - 1;
    }
  }
  Contacts::each_array(c, [&](auto& a) { compact(a, keep_c); });
  s.mesh_slots = std::move(slots);
}

void permute_particles(State& s, const std::vector<int>& order) {
  Particles& p = s.particles;
  const int n = static_cast<int>(p.size());
  Particles::each_array(p, [&](auto& a) { gather_by(a, order); });
  std::vector<int> rank(n);
  for (int q = 0; q < n; ++q) rank[order[q]] = q;
  // contacts: new keys, then a counting sort by i and each particle's few entries sorted by j
  Contacts& c = s.contacts;
  const int n_c = static_cast<int>(c.size());
  std::vector<char> flip(n_c, 0);
  std::vector<int> start(n + 1, 0);
  for (int k = 0; k < n_c; ++k) {
    int i = rank[c.i[k]], j = c.j[k] >= 0 ? rank[c.j[k]] : c.j[k];
    if (j >= 0 && j < i) {
      std::swap(i, j);
      flip[k] = 1;
    }
    c.i[k] = i;
    c.j[k] = j;
    ++start[i + 1];
  }
  for (int q = 0; q < n; ++q) start[q + 1] += start[q];
  std::vector<int> from(n_c);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int k = 0; k < n_c; ++k) from[fill[c.i[k]]++] = k;
  }
  for (int q = 0; q < n; ++q)
    std::sort(from.begin() + start[q], from.begin() + start[q + 1],
              [&](int a, int b) { return c.j[a] < c.j[b]; });
  for (int k = 0; k < n_c; ++k)
    if (flip[k]) {
      c.history[k].xi = -c.history[k].xi;
      c.history[k].m_roll = -c.history[k].m_roll;
    }
  Contacts::each_array(c, [&](auto& a) { gather_by(a, from); });
}

void Contacts::resize(size_t n) {
  each_array(*this, [n](auto& a) { a.resize(n); });
  std::fill(mesh_set.begin(), mesh_set.end(), -1);  // not a mesh entry until one is made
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
