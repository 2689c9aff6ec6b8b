#include "sandglass/neighbor/mesh_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/sphere_triangle.hpp"
#include "sandglass/neighbor/cell_hash.hpp"

namespace sg {
namespace {

constexpr int64_t kMaxCellsPerTriangle = 4'000'000;

}  // namespace

void bin_triangles(MeshGrid& g, const std::vector<Vec3>& v,
                   const std::vector<std::array<int, 3>>& tris, double h, double grow) {
  g.inv_h = 1.0 / h;
  // cell ranges of each triangle's grown box
  struct Range {
    int64_t lo[3], hi[3];
  };
  std::vector<Range> ranges(tris.size());
  int64_t total = 0;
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
    total += static_cast<int64_t>(cells);
  }
  size_t n_buckets = 1;
  while (n_buckets < static_cast<size_t>(std::max<int64_t>(total, 1))) n_buckets <<= 1;
  g.mask = n_buckets - 1;
  g.start.assign(n_buckets + 1, 0);
  auto for_cells = [&](size_t t, auto&& f) {
    const Range& r = ranges[t];
    for (int64_t z = r.lo[2]; z <= r.hi[2]; ++z)
      for (int64_t y = r.lo[1]; y <= r.hi[1]; ++y)
        for (int64_t x = r.lo[0]; x <= r.hi[0]; ++x) f(cell_hash(x, y, z, g.mask));
  };
  for (size_t t = 0; t < tris.size(); ++t) for_cells(t, [&](uint64_t b) { ++g.start[b + 1]; });
  for (size_t b = 0; b < n_buckets; ++b) g.start[b + 1] += g.start[b];
  g.tri.resize(static_cast<size_t>(total));
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (size_t t = 0; t < tris.size(); ++t)
    for_cells(t, [&](uint64_t b) { g.tri[fill[b]++] = static_cast<int>(t); });
}

void triangles_near(const MeshGrid& g, const std::vector<Vec3>& v,
                    const std::vector<std::array<int, 3>>& tris, Vec3 x, double dist,
                    std::vector<int>& out) {
  out.clear();
  if (g.start.empty()) return;
  const uint64_t b = cell_hash(cell_coord(x.x, g.inv_h), cell_coord(x.y, g.inv_h),
                               cell_coord(x.z, g.inv_h), g.mask);
  for (int s = g.start[b]; s < g.start[b + 1]; ++s) {
    const int t = g.tri[s];
    const geometry::TriangleClosest c =
        geometry::closest_point_on_triangle(x, v[tris[t][0]], v[tris[t][1]], v[tris[t][2]]);
    if (c.dist2 < dist * dist) out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace sg
