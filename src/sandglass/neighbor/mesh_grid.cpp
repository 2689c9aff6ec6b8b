#include "sandglass/neighbor/mesh_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/sphere_triangle.hpp"
#include "sandglass/neighbor/cell_hash.hpp"

namespace sg {
namespace {

constexpr int64_t kMaxCellsPerTriangle = 4'000'000;
constexpr double kRel = 1e-9;  // relative margin of the conservative tests (round-off is ~1e-15)

double max_abs(Vec3 v) {
  return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TrianglePlane plane_of(Vec3 a, Vec3 b, Vec3 c) {
  TrianglePlane p;
  const Vec3 n = cross(b - a, c - a);
  const double l = norm(n);
  if (l > 0.0) p.n = n / l;
  p.d = dot(p.n, a);
  p.tol = kRel * std::max({max_abs(a), max_abs(b), max_abs(c)});
  return p;
}

}  // namespace

bool plane_may_reach(Vec3 p, double s, Vec3 a, Vec3 n, double r) {
  const Vec3 ap = p - a;
  const double lim = r + s;
  return std::fabs(dot(ap, n)) <= lim + kRel * (lim + max_abs(p) + max_abs(ap));
}

bool triangle_may_reach(Vec3 p, double s, Vec3 a, Vec3 b, Vec3 c, Vec3 n, double r) {
  const Vec3 ap = p - a;
  const double lim = r + s;
  const double bound =
      lim + kRel * (lim + max_abs(p) + max_abs(ap) + max_abs(b - a) + max_abs(c - a));
  if (std::fabs(dot(ap, n)) > bound) return false;  // the plane is a lower bound
  return geometry::closest_point_on_triangle(p, a, b, c).dist2 <= bound * bound;
}

void bin_triangles(MeshGrid& g, const std::vector<Vec3>& v,
                   const std::vector<std::array<int, 3>>& tris, double h, double grow) {
  if (!g.start.empty() && g.h == h && g.grow == grow && same_bits(g.vertices, v) &&
      same_bits(g.triangles, tris))
    return;  // binned from the same input
  g.inv_h = 1.0 / h;
  g.plane.resize(tris.size());
  for (size_t t = 0; t < tris.size(); ++t)
    g.plane[t] = plane_of(v[tris[t][0]], v[tris[t][1]], v[tris[t][2]]);
  // cell ranges of each triangle's grown box
  struct Range {
    int64_t lo[3], hi[3];
  };
  std::vector<Range> ranges(tris.size());
  for (size_t t = 0; t < tris.size(); ++t) {
    Range& r = ranges[t];
    for (int a = 0; a < 3; ++a) {
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = v[tris[t][k]];
        const double c = a == 0 ? p.x : a == 1 ? p.y : p.z;
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
      r.lo[a] = cell_coord(lo - grow, g.inv_h);
      r.hi[a] = cell_coord(hi + grow, g.inv_h);
    }
    // in double: a far-flung triangle must not overflow the count
    const double cells = static_cast<double>(r.hi[0] - r.lo[0] + 1) *
                         static_cast<double>(r.hi[1] - r.lo[1] + 1) *
                         static_cast<double>(r.hi[2] - r.lo[2] + 1);
    if (cells > static_cast<double>(kMaxCellsPerTriangle))
      throw RunError("mesh triangle " + std::to_string(t) + " spans " + std::to_string(cells) +
                     " neighbour cells; split large triangles or use analytic walls");
  }
  // the cells of each box that some point within grow of the triangle can fall in: the blocks of
  // kBlock^3 cells whose centre lies within half the block's diagonal + grow of the triangle, and
  // in them the cells whose centre lies within half a cell diagonal + grow of its plane (the
  // exact test per cell cost more than it saved in triangles_near)
  constexpr int64_t kBlock = 4;
  const double half_diag = 0.5 * std::sqrt(3.0) * h;
  std::vector<int64_t> key_x, key_y, key_z;  // cell of each (cell, triangle) entry
  std::vector<int> key_t;
  for (size_t t = 0; t < tris.size(); ++t) {
    const Range& r = ranges[t];
    const Vec3 a = v[tris[t][0]], b = v[tris[t][1]], c = v[tris[t][2]];
    const Vec3 n = g.plane[t].n;
    for (int64_t bz = r.lo[2]; bz <= r.hi[2]; bz += kBlock)
      for (int64_t by = r.lo[1]; by <= r.hi[1]; by += kBlock)
        for (int64_t bx = r.lo[0]; bx <= r.hi[0]; bx += kBlock) {
          const int64_t ex = std::min(bx + kBlock, r.hi[0] + 1),
                        ey = std::min(by + kBlock, r.hi[1] + 1),
                        ez = std::min(bz + kBlock, r.hi[2] + 1);  // block end (exclusive)
          const double sx = static_cast<double>(ex - bx), sy = static_cast<double>(ey - by),
                       sz = static_cast<double>(ez - bz);
          if (sx * sy * sz > 1.0) {
            const Vec3 centre{0.5 * static_cast<double>(bx + ex) * h,
                              0.5 * static_cast<double>(by + ey) * h,
                              0.5 * static_cast<double>(bz + ez) * h};
            const double block_half_diag = 0.5 * h * std::sqrt(sx * sx + sy * sy + sz * sz);
            if (!triangle_may_reach(centre, block_half_diag, a, b, c, n, grow)) continue;
          }
          for (int64_t z = bz; z < ez; ++z)
            for (int64_t y = by; y < ey; ++y)
              for (int64_t x = bx; x < ex; ++x) {
                const Vec3 centre{(static_cast<double>(x) + 0.5) * h,
                                  (static_cast<double>(y) + 0.5) * h,
                                  (static_cast<double>(z) + 0.5) * h};
                if (!plane_may_reach(centre, half_diag, a, n, grow)) continue;
                key_x.push_back(x);
                key_y.push_back(y);
                key_z.push_back(z);
                key_t.push_back(static_cast<int>(t));
              }
        }
  }
  const size_t n_entries = key_t.size();
  size_t n_buckets = 1;
  while (n_buckets < std::max<size_t>(n_entries, 1)) n_buckets <<= 1;
  g.mask = n_buckets - 1;
  g.start.assign(n_buckets + 1, 0);
  std::vector<uint32_t> bucket(n_entries);
  for (size_t e = 0; e < n_entries; ++e) {
    bucket[e] = static_cast<uint32_t>(cell_hash(key_x[e], key_y[e], key_z[e], g.mask));
    ++g.start[bucket[e] + 1];
  }
  for (size_t b = 0; b < n_buckets; ++b) g.start[b + 1] += g.start[b];
  g.tri.resize(n_entries);
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (size_t e = 0; e < n_entries; ++e) g.tri[fill[bucket[e]]++] = key_t[e];
  g.h = h;
  g.grow = grow;
  g.vertices = v;
  g.triangles = tris;
  ++g.n_binned;
}

void triangles_near(const MeshGrid& g, const std::vector<Vec3>& v,
                    const std::vector<std::array<int, 3>>& tris, Vec3 x, double dist,
                    std::vector<int>& out) {
  out.clear();
  if (g.start.empty()) return;
  const uint64_t b = cell_hash(cell_coord(x.x, g.inv_h), cell_coord(x.y, g.inv_h),
                               cell_coord(x.z, g.inv_h), g.mask);
  const int s0 = g.start[b], s1 = g.start[b + 1];
  if (s0 == s1) return;
  // a triangle whose plane is farther than dist (beyond round-off) is not near
  const double reject = dist + kRel * (dist + max_abs(x));
  for (int s = s0; s < s1; ++s) {
    const int t = g.tri[s];
    const TrianglePlane& pl = g.plane[t];
    if (std::fabs(dot(pl.n, x) - pl.d) > reject + pl.tol) continue;
    const geometry::TriangleClosest c =
        geometry::closest_point_on_triangle(x, v[tris[t][0]], v[tris[t][1]], v[tris[t][2]]);
    if (c.dist2 < dist * dist) out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace sg
