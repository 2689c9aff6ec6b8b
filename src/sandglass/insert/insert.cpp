// Random sequential placement and the size distribution of insert blocks (insert.hpp).
#include "sandglass/insert/insert.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "sandglass/core/sphere.hpp"
#include "sandglass/geometry/frustum.hpp"
#include "sandglass/neighbor/cell_hash.hpp"
#include "sandglass/neighbor/mesh_grid.hpp"
#include "sandglass/wall/wall.hpp"

namespace sg::insert {
namespace {

// Two unit vectors perpendicular to the unit axis a and to each other.
void basis(Vec3 a, Vec3& e1, Vec3& e2) {
  const Vec3 ref = std::fabs(a.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  e1 = cross(a, ref);
  e1 = e1 / norm(e1);
  e2 = cross(a, e1);
}

// A uniform centre for a sphere of radius r wholly inside g (centre_volume(g, r) > 0).
Vec3 sample(const Region& g, double r, Rng& rng) {
  if (g.kind == Region::Kind::box) {
    const double u = rng.uniform(), v = rng.uniform(), w = rng.uniform();
    return {g.min.x + r + u * (g.max.x - g.min.x - 2.0 * r),
            g.min.y + r + v * (g.max.y - g.min.y - 2.0 * r),
            g.min.z + r + w * (g.max.z - g.min.z - 2.0 * r)};
  }
  Vec3 e1, e2;
  basis(g.axis, e1, e2);
  const double rho = (g.radius - r) * std::sqrt(rng.uniform());
  const double phi = 2.0 * std::numbers::pi * rng.uniform();
  const double z = r + rng.uniform() * (g.height - 2.0 * r);
  return g.base + z * g.axis + (rho * std::cos(phi)) * e1 + (rho * std::sin(phi)) * e2;
}

// Box around the regions.
void bounds(const std::vector<Region>& regions, Vec3& lo, Vec3& hi) {
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  auto grow = [&](Vec3 a, Vec3 b) {
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  };
  for (const Region& g : regions) {
    if (g.kind == Region::Kind::box) {
      grow(g.min, g.max);
    } else {
      const Vec3 top = g.base + g.height * g.axis;
      const Vec3 rr{g.radius, g.radius, g.radius};
      grow(g.base - rr, g.base + rr);
      grow(top - rr, top + rr);
    }
  }
}

// Hashed cell grid of the particles near the regions, grown as particles are placed.
class Grid {
 public:
  Grid(double h, size_t capacity) : inv_h_(1.0 / h) {
    size_t n = 1;
    while (n < 2 * std::max<size_t>(capacity, 1)) n <<= 1;
    mask_ = n - 1;
    head_.assign(n, -1);
    x_.reserve(capacity);
    r_.reserve(capacity);
    next_.reserve(capacity);
  }
  void add(Vec3 x, double r) {
    const uint64_t b =
        bucket(cell_coord(x.x, inv_h_), cell_coord(x.y, inv_h_), cell_coord(x.z, inv_h_));
    x_.push_back(x);
    r_.push_back(r);
    next_.push_back(head_[b]);
    head_[b] = static_cast<int>(x_.size()) - 1;
  }
  // True when a sphere (c, r) overlaps one in the grid (r + r_j <= cell edge).
  bool overlaps(Vec3 c, double r) const {
    const int64_t cx = cell_coord(c.x, inv_h_), cy = cell_coord(c.y, inv_h_),
                  cz = cell_coord(c.z, inv_h_);
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dx = -1; dx <= 1; ++dx)
          for (int q = head_[bucket(cx + dx, cy + dy, cz + dz)]; q >= 0; q = next_[q]) {
            const double s = r + r_[q];
            if (norm2(c - x_[q]) < s * s) return true;
          }
    return false;
  }

 private:
  uint64_t bucket(int64_t x, int64_t y, int64_t z) const { return cell_hash(x, y, z, mask_); }
  double inv_h_;
  uint64_t mask_ = 0;
  std::vector<int> head_, next_;
  std::vector<Vec3> x_;
  std::vector<double> r_;
};

// The walls at one time, for overlap tests of candidate spheres.
struct WallSet {
  struct One {
    const Wall* wall = nullptr;
    WallFrame frame;
    std::vector<Vec3> vertices;  // meshes: world vertices
    MeshGrid grid;
    const geometry::TriangleMesh* mesh = nullptr;
  };
  std::vector<One> walls;
  mutable std::vector<int> near;

  WallSet(const Model& model, const State& state, double time, double r_max) {
    walls.resize(model.walls.size());
    for (size_t w = 0; w < model.walls.size(); ++w) {
      One& o = walls[w];
      o.wall = &model.walls[w];
      const double off = w < state.wall_offset.size() ? state.wall_offset[w] : 0.0;
      const double rate = w < state.wall_offset_rate.size() ? state.wall_offset_rate[w] : 0.0;
      o.frame = wall_frame(*o.wall, time, off, rate);
      if (o.wall->mesh >= 0) {
        o.mesh = &model.meshes[o.wall->mesh];
        o.vertices.resize(o.mesh->vertices.size());
        for (size_t v = 0; v < o.vertices.size(); ++v)
          o.vertices[v] = motion::apply(o.frame.pose, o.mesh->vertices[v]);
        bin_triangles(o.grid, o.vertices, o.mesh->triangles, 2.0 * r_max, r_max);
      }
    }
  }
  // True when the sphere touches or crosses a wall (a plane's solid side counts as inside it).
  bool overlaps(Vec3 c, double r) const {
    for (const One& o : walls) {
      if (o.mesh) {
        triangles_near(o.grid, o.vertices, o.mesh->triangles, c, r, near);
        if (!near.empty()) return true;
      } else if (o.wall->is_frustum) {
        const Wall& fw = *o.wall;
        if (geometry::frustum_closest(c, o.frame.point, o.frame.normal, fw.r0, fw.z0, fw.r1, fw.z1)
                .dist < r)
          return true;
      } else if (dot(c - o.frame.point, o.frame.normal) < r) {
        return true;
      }
    }
    return false;
  }
};

}  // namespace

SizeDistribution gaussian_three_sizes(double mean, double std_dev) {
  // density ratio of mean +- std to the mean: exp(-1/2)
  const double side = std::exp(-0.5);
  const double total = 1.0 + 2.0 * side;
  return {{mean - std_dev, mean, mean + std_dev}, {side / total, 1.0 / total, side / total}};
}

double InsertSpec::particle_mass(size_t k) const {
  const double d = diameter(k);
  return sphere_mass(density, 0.5 * d);
}

std::vector<int64_t> particle_counts(const InsertSpec& s) {
  const size_t n = s.sizes.diameters.size();
  std::vector<int64_t> c(n, 0);
  std::vector<double> m(n);
  for (size_t k = 0; k < n; ++k) m[k] = s.particle_mass(k);
  if (s.count >= 0) {
    // number fractions ~ f_k / m_k, largest remainder
    double sum = 0.0;
    for (size_t k = 0; k < n; ++k) sum += s.sizes.mass_fractions[k] / m[k];
    std::vector<double> rem(n);
    int64_t given = 0;
    for (size_t k = 0; k < n; ++k) {
      const double want = static_cast<double>(s.count) * s.sizes.mass_fractions[k] / m[k] / sum;
      c[k] = static_cast<int64_t>(std::floor(want));
      rem[k] = want - static_cast<double>(c[k]);
      given += c[k];
    }
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return rem[a] > rem[b]; });
    for (size_t q = 0; given < s.count; ++q, ++given) ++c[order[q % n]];
    return c;
  }
  double placed = 0.0;
  for (size_t k = 0; k < n; ++k) {
    c[k] = static_cast<int64_t>(std::floor(s.mass * s.sizes.mass_fractions[k] / m[k]));
    placed += static_cast<double>(c[k]) * m[k];
  }
  // one more of the size furthest below its target mass, while that brings the total closer
  for (;;) {
    const double left = s.mass - placed;
    size_t best = n;
    double best_deficit = -1e300;
    for (size_t k = 0; k < n; ++k) {
      if (m[k] > 2.0 * left) continue;
      const double deficit = s.mass * s.sizes.mass_fractions[k] - static_cast<double>(c[k]) * m[k];
      if (deficit > best_deficit) best = k, best_deficit = deficit;
    }
    if (best == n) break;
    ++c[best];
    placed += m[best];
  }
  return c;
}

std::vector<double> particle_radii(const InsertSpec& s) {
  const std::vector<int64_t> c = particle_counts(s);
  std::vector<double> r;
  for (size_t k = 0; k < c.size(); ++k)
    r.insert(r.end(), static_cast<size_t>(c[k]), 0.5 * s.diameter(k));
  Rng rng{s.seed};
  for (size_t q = r.size(); q > 1; --q) {
    const size_t j = static_cast<size_t>(rng.next() % q);
    std::swap(r[q - 1], r[j]);
  }
  return r;
}

BatchResult place_batch(const Model& model, const InsertSpec& s, const std::vector<double>& radii,
                        double time, Rng& rng, State& state, bool largest_first) {
  BatchResult out;
  if (radii.empty()) return out;
  Particles& p = state.particles;
  const double r_new = *std::max_element(radii.begin(), radii.end());
  Vec3 lo, hi;
  bounds(s.regions, lo, hi);
  // particles already there that a new one could touch
  double r_old = 0.0;
  std::vector<size_t> near;
  const PeriodicBox& box = model.periodic;
  for (size_t q = 0; q < p.size(); ++q) {
    const Vec3 x = p.x[q];
    const double g = p.radius[q] + r_new;
    if (box.any) {  // (an image of any particle may reach the regions)
      near.push_back(q);
      r_old = std::max(r_old, p.radius[q]);
    } else if (x.x + g > lo.x && x.y + g > lo.y && x.z + g > lo.z && x.x - g < hi.x &&
               x.y - g < hi.y && x.z - g < hi.z) {
      near.push_back(q);
      r_old = std::max(r_old, p.radius[q]);
    }
  }
  Grid grid(std::max(2.0 * r_new, r_new + r_old), near.size() + radii.size());
  for (size_t q : near) grid.add(p.x[q], p.radius[q]);
  const WallSet walls(model, state, time, r_new);
  // a periodic domain: the candidate and its images across the periodic faces it is near
  const double reach = r_new + std::max(r_old, r_new);
  const auto overlaps_grid = [&](Vec3 c, double r) {
    if (!box.any) return grid.overlaps(c, r);
    const double x[3] = {c.x, c.y, c.z}, a0[3] = {box.lo.x, box.lo.y, box.lo.z},
                 b0[3] = {box.hi.x, box.hi.y, box.hi.z}, L[3] = {box.L.x, box.L.y, box.L.z};
    double shift[3][3];
    int n_shift[3];
    for (int a = 0; a < 3; ++a) {
      n_shift[a] = 0;
      shift[a][n_shift[a]++] = 0.0;
      if (!box.axis[a]) continue;
      if (x[a] - a0[a] < reach) shift[a][n_shift[a]++] = L[a];
      if (b0[a] - x[a] < reach) shift[a][n_shift[a]++] = -L[a];
    }
    for (int i = 0; i < n_shift[0]; ++i)
      for (int j = 0; j < n_shift[1]; ++j)
        for (int k = 0; k < n_shift[2]; ++k)
          if (grid.overlaps(c + Vec3{shift[0][i], shift[1][j], shift[2][k]}, r)) return true;
    return false;
  };

  std::vector<size_t> order(radii.size());
  std::iota(order.begin(), order.end(), size_t{0});
  if (largest_first)
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return radii[a] > radii[b]; });
  std::vector<double> volume(s.regions.size());
  const int64_t first_id = static_cast<int64_t>(p.size()) + state.n_removed;
  for (size_t q : order) {
    const double r = radii[q];
    double total = 0.0;
    for (size_t g = 0; g < s.regions.size(); ++g)
      total += volume[g] = s.regions[g].centre_volume(r);
    bool found = false;
    Vec3 c;
    for (int a = 0; a < kMaxAttempts && total > 0.0 && !found; ++a) {
      double u = rng.uniform() * total;
      size_t g = 0;
      while (g + 1 < s.regions.size() && u >= volume[g]) u -= volume[g++];
      c = sample(s.regions[g], r, rng);
      found = !overlaps_grid(c, r) && !walls.overlaps(c, r);
      if (found && model.has_domain) {
        const Vec3 a0 = model.domain_min, b0 = model.domain_max;
        found =
            c.x >= a0.x && c.y >= a0.y && c.z >= a0.z && c.x <= b0.x && c.y <= b0.y && c.z <= b0.z;
      }
    }
    if (!found) break;
    grid.add(c, r);
    p.add(s.material, r, s.density, c, s.velocity, {});
    p.id.back() = first_id + out.placed;
    ++out.placed;
    out.mass += p.mass.back();
  }
  return out;
}

StartPlacement place_start_blocks(const Model& model, const std::vector<InsertSpec>& specs,
                                  State& state) {
  StartPlacement out;
  for (size_t k = 0; k < specs.size(); ++k) {
    const InsertSpec& s = specs[k];
    const std::vector<double> radii = particle_radii(s);
    if (!s.at_start()) {
      out.pours.specs.push_back(s);
      out.pours.radii.push_back(radii);
      continue;
    }
    Rng rng = position_rng(s.seed);
    const BatchResult r = place_batch(model, s, radii, 0.0, rng, state);
    Placed placed{s.key, r.placed, r.mass, {}};
    if (r.placed < static_cast<int64_t>(radii.size())) {
      out.full = static_cast<int>(k);
      out.wanted = static_cast<int64_t>(radii.size());
      for (const Region& g : s.regions) out.region_volume += g.centre_volume(0.0);
      out.placed.push_back(std::move(placed));
      return out;
    }
    // realised mass by size
    const Particles& p = state.particles;
    placed.mass_by_size.assign(s.sizes.diameters.size(), 0.0);
    for (size_t q = p.size() - static_cast<size_t>(r.placed); q < p.size(); ++q)
      for (size_t d = 0; d < s.sizes.diameters.size(); ++d)
        if (p.radius[q] == 0.5 * s.diameter(d)) placed.mass_by_size[d] += p.mass[q];
    out.placed.push_back(std::move(placed));
  }
  state.inserts = initial_progress(out.pours);
  return out;
}

}  // namespace sg::insert
