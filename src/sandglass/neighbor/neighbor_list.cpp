#include "sandglass/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/frustum.hpp"
#include "sandglass/neighbor/cell_hash.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg {
namespace {

double max_radius(const Particles& p) {
  double r = 0.0;
  for (double x : p.radius) r = std::max(r, x);
  return r;
}

double offset_of(const State& s, size_t w) {
  return w < s.wall_offset.size() ? s.wall_offset[w] : 0.0;
}

// True when wrapping a particle through a periodic face can change which walls it is near: a
// mesh or an analytic surface of revolution (finite), or a plane whose normal has a component
// along a periodic axis. Wrapped positions are what walls see (walls are not periodic).
bool wrap_moves_walls(const Model& model) {
  const PeriodicBox& b = model.periodic;
  for (const Wall& w : model.walls) {
    if (w.mesh >= 0 || w.is_frustum) return true;
    if ((b.axis[0] && w.normal.x != 0.0) || (b.axis[1] && w.normal.y != 0.0) ||
        (b.axis[2] && w.normal.z != 0.0))
      return true;
  }
  return false;
}

// True when some particle may touch a wall inside the box [lo, hi] now: its centre lies within
// its radius plus the adhesion distance extra of the box.
bool any_particle_near(const Particles& p, Vec3 lo, Vec3 hi, double extra) {
  const int n = static_cast<int>(p.size());
  int near = 0;
#pragma omp parallel for reduction(| : near) schedule(static) if (n > kMinParallel)
  for (int k = 0; k < n; ++k) {
    const double r = p.radius[k] + extra;
    const Vec3 x = p.x[k];
    near |= x.x >= lo.x - r && x.x <= hi.x + r && x.y >= lo.y - r && x.y <= hi.y + r &&
            x.z >= lo.z - r && x.z <= hi.z + r;
  }
  return near != 0;
}

}  // namespace

bool needs_rebuild(const Model& model, const State& state, const Workspace& ws) {
  if (!ws.has_list || ws.x_at_build.size() != state.particles.size()) return true;
  const Particles& p = state.particles;
  const int n = static_cast<int>(p.size());
  double max_d2 = 0.0;
  const PeriodicBox& box = model.periodic;
  if (box.any && !wrap_moves_walls(model)) {
    // a wrap is no move: the nearest image of the displacement
#pragma omp parallel for reduction(max : max_d2) schedule(static) if (n > kMinParallel)
    for (int k = 0; k < n; ++k)
      max_d2 = std::max(max_d2, norm2(min_image(box, p.x[k] - ws.x_at_build[k])));
  } else {
    // (periodic with walls that a wrap can bring a particle to: a wrap rebuilds the list)
#pragma omp parallel for reduction(max : max_d2) schedule(static) if (n > kMinParallel)
    for (int k = 0; k < n; ++k) max_d2 = std::max(max_d2, norm2(p.x[k] - ws.x_at_build[k]));
  }
  const double moved = std::sqrt(max_d2);
  if (moved > 0.5 * model.skin) return true;
  for (size_t w = 0; w < model.walls.size(); ++w) {
    const Wall& wall = model.walls[w];
    if (!wall.is_moving()) continue;
    const WallFrame& b = ws.walls_build[w];
    const WallFrame c = wall_frame(wall, state.time, offset_of(state, w));
    if (wall.mesh >= 0) {
      // a mesh: the largest displacement of its material since the build, at its vertices; a
      // mesh that has moved that far needs a new list only if a particle can touch it now (a plug
      // dropping away from the grains, a stirrer above the bed need none)
      double d2 = 0.0;
      Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      for (const Vec3& v : model.meshes[wall.mesh].vertices) {
        const Vec3 now = motion::apply(c.pose, v);
        d2 = std::max(d2, norm2(now - motion::apply(b.pose, v)));
        lo = {std::min(lo.x, now.x), std::min(lo.y, now.y), std::min(lo.z, now.z)};
        hi = {std::max(hi.x, now.x), std::max(hi.y, now.y), std::max(hi.z, now.z)};
      }
      if (moved + std::sqrt(d2) > 0.5 * model.skin &&
          any_particle_near(p, lo, hi, model.max_adhesion_distance))
        return true;
    } else if (wall.is_frustum) {
      // a surface of revolution: the shift of its base plus the tilt of its axis over its extent
      // (a turn about its own axis leaves the surface in place)
      const double tilt = std::acos(std::clamp(dot(b.normal, c.normal), -1.0, 1.0));
      const double extent =
          std::max(std::fabs(wall.z0), std::fabs(wall.z1)) + std::max(wall.r0, wall.r1);
      if (moved + norm(c.point - b.point) + tilt * extent > 0.5 * model.skin) return true;
    } else {
      // a plane may sweep towards particles that were far from it at the last build
      double approach = 0.0;
#pragma omp parallel for reduction(max : approach) schedule(static) if (n > kMinParallel)
      for (int k = 0; k < n; ++k)
        approach = std::max(
            approach, dot(ws.x_at_build[k] - b.point, b.normal) - dot(p.x[k] - c.point, c.normal));
      if (approach > 0.5 * model.skin) return true;
    }
  }
  return false;
}

// World vertices and normals of mesh wall w in the pose f.
void place_mesh(const Model& model, size_t w, const WallFrame& f, Workspace& ws) {
  const geometry::TriangleMesh& m = model.meshes[model.walls[w].mesh];
  std::vector<Vec3>& V = ws.mesh_vertices[w];
  std::vector<Vec3>& N = ws.mesh_normals[w];
  V.resize(m.vertices.size());
  N.resize(m.normals.size());
  for (size_t v = 0; v < V.size(); ++v) V[v] = motion::apply(f.pose, m.vertices[v]);
  for (size_t t = 0; t < N.size(); ++t) N[t] = motion::apply_direction(f.pose, m.normals[t]);
}

void update_wall_frames(const Model& model, const State& state, Workspace& ws) {
  const size_t n = model.walls.size();
  ws.walls_now.resize(n);
  ws.walls_mid.resize(n);
  ws.mesh_vertices.resize(n);
  ws.mesh_normals.resize(n);
  for (size_t w = 0; w < n; ++w) {
    const double s = offset_of(state, w);
    const double r = w < state.wall_offset_rate.size() ? state.wall_offset_rate[w] : 0.0;
    ws.walls_now[w] = wall_frame(model.walls[w], state.time, s, r);
    ws.walls_mid[w] =
        wall_frame(model.walls[w], state.time - 0.5 * model.dt, s - 0.5 * model.dt * r, r);
    if (model.walls[w].mesh >= 0 && (model.walls[w].is_moving() || ws.mesh_vertices[w].empty()))
      place_mesh(model, w, ws.walls_now[w], ws);
  }
}

namespace {

// Largest search distance from a particle centre to a wall or particle surface (m).
double search_reach(const Model& model) {
  return model.max_adhesion_distance + model.skin;
}

// Bin the mesh walls' triangles (at their current ws.mesh_vertices) with cell edge h.
void bin_meshes(const Model& model, Workspace& ws, double h, double r_max) {
  ws.mesh_grids.resize(model.walls.size());
  for (size_t w = 0; w < model.walls.size(); ++w) {
    if (model.walls[w].mesh < 0) continue;
    bin_triangles(ws.mesh_grids[w], ws.mesh_vertices[w],
                  model.meshes[model.walls[w].mesh].triangles, h, r_max + search_reach(model));
  }
}

// A mesh entry found by the neighbour search: particle i near mesh wall w, its candidate
// triangles at [begin, end) of its thread's buffer.
struct MeshNear {
  int i, w, thread, begin, end;
};
bool mesh_near_before(const MeshNear& a, const MeshNear& b) {
  return a.i != b.i ? a.i < b.i : a.w < b.w;
}

// Candidate triangles of every mesh entry, for particle positions x (ws.tri_start/tri_ids).
void assign_mesh_triangles(const Model& model, const State& state, const std::vector<Vec3>& x,
                           Workspace& ws) {
  const Contacts& c = state.contacts;
  ws.tri_start.assign(state.mesh_slots.size() + 1, 0);
  ws.tri_ids.clear();
  std::vector<int> near;
  for (size_t k = 0; k < c.size(); ++k) {
    if (c.mesh_set[k] < 0) continue;
    const int w = -(c.j[k] + 1);
    triangles_near(ws.mesh_grids[w], ws.mesh_vertices[w],
                   model.meshes[model.walls[w].mesh].triangles, x[c.i[k]],
                   state.particles.radius[c.i[k]] + search_reach(model), near);
    ws.tri_ids.insert(ws.tri_ids.end(), near.begin(), near.end());
    ws.tri_start[c.mesh_set[k] + 1] = static_cast<int>(ws.tri_ids.size());
  }
}

// The bits of v (21 of them) spread to every third bit: the x, y or z part of a Morton code.
uint64_t spread_bits(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

// Reorder the particles by the Morton code of their cell (ws.cell), ties in index order, with
// their per-particle scratch. Returns false when they were in that order already.
bool sort_by_cell(State& state, Workspace& ws) {
  const int n = static_cast<int>(state.particles.size());
  int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX};
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ws.cell[3 * k + a]);
  // cells beyond 2^21 from the lowest share codes (still sorted, only less local)
  const auto part = [&](int k, int a) {
    return spread_bits(
        static_cast<uint64_t>(std::min<int64_t>(ws.cell[3 * k + a] - lo[a], 0x1fffff)));
  };
  std::vector<std::pair<uint64_t, int>> key(n);
#pragma omp parallel for schedule(static) if (n > kMinParallel)
  for (int k = 0; k < n; ++k) key[k] = {part(k, 0) | part(k, 1) << 1 | part(k, 2) << 2, k};
  if (std::is_sorted(key.begin(), key.end())) return false;
  std::sort(key.begin(), key.end());
  std::vector<int> order(n);
  for (int q = 0; q < n; ++q) order[q] = key[q].second;
  permute_particles(state, order);
  // the per-particle scratch that lives across the rebuild (sized for these particles)
  const auto follow = [&](auto& a) {
    if (a.size() == static_cast<size_t>(n)) gather_by(a, order);
  };
  follow(ws.v_eval);
  follow(ws.w_eval);
  follow(ws.wrapped);
  follow(ws.wrap_shift);
  follow(ws.power_body);
  return true;
}

}  // namespace

void restore_mesh_candidates(const Model& model, const State& state, Workspace& ws) {
  if (model.meshes.empty()) return;
  ws.mesh_vertices.resize(model.walls.size());
  ws.mesh_normals.resize(model.walls.size());
  for (size_t w = 0; w < model.walls.size(); ++w)
    if (model.walls[w].mesh >= 0) place_mesh(model, w, ws.walls_build[w], ws);
  double r_max = 0.0;
  for (double r : state.particles.radius) r_max = std::max(r_max, r);
  bin_meshes(model, ws, 2.0 * r_max + search_reach(model), r_max);
  assign_mesh_triangles(model, state, ws.x_at_build, ws);
  for (size_t w = 0; w < model.walls.size(); ++w) ws.mesh_vertices[w].clear();  // placed anew
}

void build_gather_index(const State& state, Workspace& ws) {
  const int n = static_cast<int>(state.particles.size());
  const Contacts& c = state.contacts;
  const int n_c = static_cast<int>(c.size());
  ws.i_start.assign(n + 1, 0);
  ws.j_start.assign(n + 1, 0);
  // (a pair within one block is summed in the force pass itself)
  ws.block = particle_block(n);
  const int B = ws.block;
  const auto across = [&](int k) { return c.j[k] >= 0 && c.j[k] / B != c.i[k] / B; };
  for (int k = 0; k < n_c; ++k) {
    ++ws.i_start[c.i[k] + 1];
    if (across(k)) ++ws.j_start[c.j[k] + 1];
  }
  for (int i = 0; i < n; ++i) {
    ws.i_start[i + 1] += ws.i_start[i];
    ws.j_start[i + 1] += ws.j_start[i];
  }
  // slots: the pairs across blocks by partner, then the wall entries
  ws.slot.resize(n_c);
  int next_wall = ws.j_start[n];
  std::vector<int> fill(ws.j_start.begin(), ws.j_start.end() - 1);
  for (int k = 0; k < n_c; ++k)
    ws.slot[k] = c.j[k] < 0 ? next_wall++ : across(k) ? fill[c.j[k]]++ : -1;
  ws.kept_force.assign(next_wall, Vec3{});
  ws.kept_torque.assign(next_wall, Vec3{});
}

void remove_keeping_list(State& state, Workspace& ws, const std::vector<char>& keep) {
  const Contacts& c = state.contacts;
  const bool listed = ws.has_list && ws.x_at_build.size() == state.particles.size() &&
                      ws.tri_start.size() == state.mesh_slots.size() + 1;
  // the candidate triangles of the mesh sets that survive, in order (remove_particles keeps the
  // surviving contacts, and so their mesh sets, in order)
  std::vector<int> tri_start{0}, tri_ids;
  if (listed)
    for (size_t k = 0; k < c.size(); ++k) {
      if (c.mesh_set[k] < 0 || !keep[c.i[k]]) continue;
      const int s = c.mesh_set[k];
      tri_ids.insert(tri_ids.end(), ws.tri_ids.begin() + ws.tri_start[s],
                     ws.tri_ids.begin() + ws.tri_start[s + 1]);
      tri_start.push_back(static_cast<int>(tri_ids.size()));
    }
  remove_particles(state, keep);
  if (!listed) {
    ws.has_list = false;
    return;
  }
  size_t out = 0;
  for (size_t q = 0; q < keep.size(); ++q)
    if (keep[q]) ws.x_at_build[out++] = ws.x_at_build[q];
  ws.x_at_build.resize(out);
  ws.tri_start = std::move(tri_start);
  ws.tri_ids = std::move(tri_ids);
  build_gather_index(state, ws);
}

void rebuild_neighbors(const Model& model, State& state, Workspace& ws) {
  const Particles& p = state.particles;
  const int n = static_cast<int>(p.size());
  const double reach = model.max_adhesion_distance + model.skin;  // extra gap searched (m)
  const double h = 2.0 * max_radius(p) + reach;                   // cell edge (m)
  const double inv_h = h > 0.0 ? 1.0 / h : 0.0;

  // bucket count: a power of two >= 2N
  size_t n_buckets = 1;
  while (n_buckets < 2 * static_cast<size_t>(std::max(n, 1))) n_buckets <<= 1;
  const uint64_t mask = n_buckets - 1;

  // periodic axes: a whole number of cells per period (edge L / floor(L / h) >= h), counted
  // from domain.min and wrapped, so the stencil reaches across the face
  const PeriodicBox& box = model.periodic;
  int64_t n_cells[3] = {0, 0, 0};  // cells per period; 0 on a non-periodic axis
  double inv_ha[3] = {inv_h, inv_h, inv_h};
  const double lo[3] = {box.lo.x, box.lo.y, box.lo.z};
  if (box.any) {
    const double L[3] = {box.L.x, box.L.y, box.L.z};
    for (int a = 0; a < 3; ++a) {
      if (!box.axis[a]) continue;
      const double cells = h > 0.0 ? std::floor(L[a] / h) : 1e9;
      if (cells < kMinPeriodCells) {
        std::ostringstream os;
        os << "domain.periodic: the period along "
           << "xyz"[a] << " (" << L[a] << " m) holds fewer than " << kMinPeriodCells
           << " neighbour cells of 2 x largest radius + adhesion distance + skin = " << h
           << " m; make the domain at least " << kMinPeriodCells * h << " m long along "
           << "xyz"[a] << " or drop it from periodic";
        throw RunError(os.str());
      }
      n_cells[a] = static_cast<int64_t>(std::min(cells, 1e9));
      inv_ha[a] = static_cast<double>(n_cells[a]) / L[a];
    }
  }
  const auto coord = [&](double x, int a) {
    if (n_cells[a] == 0) return cell_coord(x, inv_h);
    const int64_t c = cell_coord(x - lo[a], inv_ha[a]) % n_cells[a];
    return c < 0 ? c + n_cells[a] : c;
  };
  const auto neighbour_cell = [&](int64_t q, int a) {
    if (n_cells[a] == 0) return q;
    return q < 0 ? q + n_cells[a] : (q >= n_cells[a] ? q - n_cells[a] : q);
  };

  ws.cell.resize(3 * static_cast<size_t>(n));
  const auto find_cells = [&] {
#pragma omp parallel for schedule(static) if (n > kMinParallel)
    for (int k = 0; k < n; ++k) {
      ws.cell[3 * k] = coord(p.x[k].x, 0);
      ws.cell[3 * k + 1] = coord(p.x[k].y, 1);
      ws.cell[3 * k + 2] = coord(p.x[k].z, 2);
    }
  };
  find_cells();
  // (every kSortEvery-th rebuild: between two, the order changes little; the count is part of
  // a checkpoint, so a resumed run sorts at the same steps)
  if (model.sort_particles && n >= kMinSortParticles && ws.n_rebuilds % kSortEvery == 0 &&
      sort_by_cell(state, ws))
    find_cells();
  std::vector<uint32_t> bucket_of(n);
#pragma omp parallel for schedule(static) if (n > kMinParallel)
  for (int k = 0; k < n; ++k)
    bucket_of[k] = static_cast<uint32_t>(
        cell_hash(ws.cell[3 * k], ws.cell[3 * k + 1], ws.cell[3 * k + 2], mask));
  // counting sort by bucket; stable, so each bucket lists particles in increasing index
  ws.bucket_start.assign(n_buckets + 1, 0);
  for (int k = 0; k < n; ++k) ++ws.bucket_start[bucket_of[k] + 1];
  for (size_t b = 0; b < n_buckets; ++b) ws.bucket_start[b + 1] += ws.bucket_start[b];
  ws.bucket_particle.resize(n);
  {
    std::vector<int> fill(ws.bucket_start.begin(), ws.bucket_start.end() - 1);
    for (int k = 0; k < n; ++k) ws.bucket_particle[fill[bucket_of[k]]++] = k;
  }

  const int n_walls = static_cast<int>(model.walls.size());
  update_wall_frames(model, state, ws);
  bin_meshes(model, ws, h, max_radius(p));

  // visit every candidate of particle i: walls first (j < 0), then particles j > i; the
  // candidate triangles of each mesh entry go to near_mesh(w, triangles). around holds the
  // particles of the 27 cells about one cell, gathered once for all the particles of that cell
  // (after the Morton sort, consecutive particles mostly share a cell).
  struct Around {
    bool valid = false;
    int64_t cx = 0, cy = 0, cz = 0;
    std::vector<int> list, hit;  // hit: scratch of visit
  };
  auto visit = [&](int i, Around& around, auto&& emit, auto&& near_mesh) {
    for (int w = 0; w < n_walls; ++w) {
      if (model.walls[w].mesh >= 0) {
        thread_local std::vector<int> near;
        triangles_near(ws.mesh_grids[w], ws.mesh_vertices[w],
                       model.meshes[model.walls[w].mesh].triangles, p.x[i], p.radius[i] + reach,
                       near);
        if (!near.empty()) {
          emit(-(w + 1));
          near_mesh(w, near);
        }
        continue;
      }
      const Wall& pw = model.walls[w];
      const double d = pw.is_frustum ? geometry::frustum_closest(p.x[i], ws.walls_now[w].point,
                                                                 ws.walls_now[w].normal, pw.r0,
                                                                 pw.z0, pw.r1, pw.z1)
                                           .dist
                                     : dot(p.x[i] - ws.walls_now[w].point, ws.walls_now[w].normal);
      if (d < p.radius[i] + reach) emit(-(w + 1));
    }
    const int64_t cx = ws.cell[3 * i], cy = ws.cell[3 * i + 1], cz = ws.cell[3 * i + 2];
    if (!around.valid || around.cx != cx || around.cy != cy || around.cz != cz) {
      around.list.clear();
      for (int64_t dz = -1; dz <= 1; ++dz)
        for (int64_t dy = -1; dy <= 1; ++dy)
          for (int64_t dx = -1; dx <= 1; ++dx) {
            const int64_t qx = neighbour_cell(cx + dx, 0), qy = neighbour_cell(cy + dy, 1),
                          qz = neighbour_cell(cz + dz, 2);
            const uint64_t b = cell_hash(qx, qy, qz, mask);
            for (int s = ws.bucket_start[b]; s < ws.bucket_start[b + 1]; ++s) {
              const int j = ws.bucket_particle[s];
              if (ws.cell[3 * j] == qx && ws.cell[3 * j + 1] == qy && ws.cell[3 * j + 2] == qz)
                around.list.push_back(j);
            }
          }
      around.valid = true;
      around.cx = cx, around.cy = cy, around.cz = cz;
    }
    // (without branches: j > i is a coin toss the branch predictor loses)
    const Vec3 x_i = p.x[i];
    const double R_i = p.radius[i];
    around.hit.resize(std::max(around.hit.size(), around.list.size()));
    int n_hit = 0;
    for (const int j : around.list) {
      const double cut = R_i + p.radius[j] + reach;
      const Vec3 d = box.any ? min_image(box, x_i - p.x[j]) : x_i - p.x[j];
      around.hit[n_hit] = j;
      n_hit += static_cast<int>(j > i) & static_cast<int>(norm2(d) < cut * cut);
    }
    for (int q = 0; q < n_hit; ++q) emit(around.hit[q]);
  };

  // one pass: each thread visits a static block of particles into its own buffer (in particle
  // order, each particle's partners sorted), then the blocks are laid end to end
  ws.count.assign(n, 0);
  [[maybe_unused]] const bool par = n > kMinParallel;  // unused without OpenMP
#ifdef _OPENMP
  const int n_threads = par ? omp_get_max_threads() : 1;
#else
  const int n_threads = 1;
#endif
  std::vector<std::vector<int>> found(n_threads);
  std::vector<int> first(n_threads, n), last(n_threads, n);
  // each thread's mesh entries (particle, wall, its first and end triangle in near_tri), in
  // particle and then wall order, and their candidate triangles
  std::vector<std::vector<MeshNear>> near_entry(n_threads);
  std::vector<std::vector<int>> near_tri(n_threads);
#pragma omp parallel num_threads(n_threads) if (par)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
#else
    const int t = 0;
#endif
    std::vector<int>& out = found[t];
    Around around;
    out.reserve(static_cast<size_t>(12) * static_cast<size_t>(n / n_threads + 1));
#pragma omp for schedule(static) nowait
    for (int i = 0; i < n; ++i) {
      if (first[t] == n) first[t] = i;
      last[t] = i + 1;
      const size_t at = out.size();
      visit(
          i, around, [&](int j) { out.push_back(j); },
          [&](int w, const std::vector<int>& tri) {
            const int from = static_cast<int>(near_tri[t].size());
            near_tri[t].insert(near_tri[t].end(), tri.begin(), tri.end());
            near_entry[t].push_back({i, w, t, from, static_cast<int>(near_tri[t].size())});
          });
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(at), out.end());
      ws.count[i] = static_cast<int>(out.size() - at);
    }
  }
  ws.i_start.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) ws.i_start[i + 1] = ws.i_start[i] + ws.count[i];
  const int n_new = ws.i_start[n];

  // (in the storage of the list before the last: every field of every entry is written below)
  Contacts& fresh = ws.spare;
  fresh.resize(n_new);
  const Contacts& old = state.contacts;
  const int n_old = static_cast<int>(old.size());
#pragma omp parallel for schedule(static) num_threads(n_threads) if (par)
  for (int t = 0; t < n_threads; ++t) {
    if (first[t] >= last[t]) continue;
    std::copy(found[t].begin(), found[t].end(), fresh.j.begin() + ws.i_start[first[t]]);
    for (int i = first[t]; i < last[t]; ++i)
      std::fill(fresh.i.begin() + ws.i_start[i], fresh.i.begin() + ws.i_start[i + 1], i);
  }
  // mesh entries get their slots in list order
  int n_slots = 0;
  for (int k = 0; k < n_new; ++k)  // (resize set every entry to -1, not a mesh entry)
    if (fresh.j[k] < 0 && model.walls[-(fresh.j[k] + 1)].mesh >= 0) fresh.mesh_set[k] = n_slots++;
  std::vector<MeshSlots> slots(n_slots);

  // carry history: both lists are sorted by (i, j); each particle's old entries are found by
  // binary search, then merged with its new ones
#pragma omp parallel for schedule(static) if (par)
  for (int i = 0; i < n; ++i) {
    const int k0 = ws.i_start[i], k1 = ws.i_start[i + 1];
    if (k0 == k1) continue;
    int o = static_cast<int>(std::lower_bound(old.i.begin(), old.i.end(), i) - old.i.begin());
    for (int k = k0; k < k1; ++k) {
      while (o < n_old && old.i[o] == i && old.j[o] < fresh.j[k]) ++o;
      if (o < n_old && old.i[o] == i && old.j[o] == fresh.j[k]) {
        fresh.history[k] = old.history[o];
        fresh.delta[k] = old.delta[o];
        fresh.F_normal[k] = old.F_normal[o];
        fresh.F_t[k] = old.F_t[o];
        fresh.is_active[k] = old.is_active[o];
        if (fresh.mesh_set[k] >= 0 && old.mesh_set[o] >= 0)
          slots[fresh.mesh_set[k]] = state.mesh_slots[old.mesh_set[o]];
      } else {
        fresh.history[k] = contact::ContactHistory{};
        fresh.delta[k] = fresh.F_normal[k] = fresh.F_t[k] = 0.0;
        fresh.is_active[k] = 0;
      }
    }
  }
  std::swap(state.contacts, fresh);
  state.mesh_slots = std::move(slots);
  // the candidate triangles of the mesh entries, as visit found them
  {
    std::vector<MeshNear> entries;
    for (const auto& e : near_entry) entries.insert(entries.end(), e.begin(), e.end());
    const Contacts& c = state.contacts;
    ws.tri_start.assign(state.mesh_slots.size() + 1, 0);
    ws.tri_ids.clear();
    for (size_t k = 0; k < c.size(); ++k) {
      if (c.mesh_set[k] < 0) continue;
      const MeshNear key{c.i[k], -(c.j[k] + 1), 0, 0, 0};
      const auto e = std::lower_bound(entries.begin(), entries.end(), key, mesh_near_before);
      const std::vector<int>& tri = near_tri[e->thread];
      ws.tri_ids.insert(ws.tri_ids.end(), tri.begin() + e->begin, tri.begin() + e->end);
      ws.tri_start[c.mesh_set[k] + 1] = static_cast<int>(ws.tri_ids.size());
    }
  }

  build_gather_index(state, ws);

  ws.x_at_build = p.x;
  ws.build_time = state.time;
  ws.walls_build = ws.walls_now;
  ws.has_list = true;
  ++ws.n_rebuilds;
}

}  // namespace sg
