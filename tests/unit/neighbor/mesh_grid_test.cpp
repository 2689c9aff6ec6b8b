// Triangle grid (neighbor/mesh_grid.hpp): the conservative point-vs-triangle reach test against
// brute-force sampling of the triangle; triangles_near against every triangle by brute force, for
// long thin triangles across many cells and for points at the reach's edge; the binning's size
// against the triangles' boxes; and a grid kept only while its input is unchanged.
#include "sandglass/neighbor/mesh_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "sandglass/geometry/sphere_triangle.hpp"

namespace sg {
namespace {

using Tri = std::array<int, 3>;

Vec3 unit_normal(Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 n = cross(b - a, c - a);
  return n / norm(n);
}

// Smallest distance from p to points of the triangle on a barycentric lattice of n steps (an
// upper bound on the true distance, within one lattice spacing of it).
double sampled_distance(Vec3 p, Vec3 a, Vec3 b, Vec3 c, int n) {
  double best = 1e300;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double u = static_cast<double>(i) / n, w = static_cast<double>(j) / n;
      best = std::min(best, norm(p - (a + u * (b - a) + w * (c - a))));
    }
  return best;
}

double longest_edge(Vec3 a, Vec3 b, Vec3 c) {
  return std::max({norm(b - a), norm(c - b), norm(a - c)});
}

// A random triangle in the unit cube, every third one long and thin.
std::array<Vec3, 3> random_triangle(std::mt19937_64& rng, int k) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
  Vec3 c{u(rng), u(rng), u(rng)};
  if (k % 3 == 0) c = a + 0.9 * (b - a) + 0.01 * Vec3{u(rng), u(rng), u(rng)};
  return {a, b, c};
}

// The test never says no where a sampled point of the triangle is within r + s; it says no
// wherever the triangle is farther than r + s by more than the sampling's resolution.
TEST(MeshGrid, ReachTestAgreesWithSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 1.5), len(0.0, 0.5);
  constexpr int kLattice = 120;
  int n_yes = 0, n_no = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto [a, b, c] = random_triangle(rng, k);
    const Vec3 n = unit_normal(a, b, c);
    const Vec3 p{u(rng), u(rng), u(rng)};
    const double s = len(rng), r = len(rng);
    const double d = sampled_distance(p, a, b, c, kLattice);
    const double resolution = longest_edge(a, b, c) / kLattice;
    const bool may = triangle_may_reach(p, s, a, b, c, n, r);
    if (d < r + s) {
      EXPECT_TRUE(may) << k;
    }
    if (d - resolution > r + s) {
      EXPECT_FALSE(may) << k;
    }
    (may ? n_yes : n_no) += 1;
  }
  EXPECT_GT(n_yes, 300);  // both answers are exercised
  EXPECT_GT(n_no, 300);
}

// At the edge of the reach: points placed at r + s (+- a few round-offs) from a triangle's face,
// edge or vertex are never refused.
TEST(MeshGrid, ReachTestKeepsTheBoundary) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const auto [a, b, c] = random_triangle(rng, k);
    const Vec3 n = unit_normal(a, b, c);
    const double r = 0.1 * u(rng), s = 0.1 * u(rng);
    // a point of the triangle (face, edge or vertex) and a direction away from it
    const double l0 = u(rng), l1 = u(rng) * (1.0 - l0);
    Vec3 q = a + l0 * (b - a) + l1 * (c - a);
    if (k % 4 == 1) q = a + l0 * (b - a);
    if (k % 4 == 2) q = c;
    Vec3 dir = k % 4 == 0 ? n : Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    dir = dir / norm(dir);
    const Vec3 p = q + (r + s) * dir;
    const double d = std::sqrt(geometry::closest_point_on_triangle(p, a, b, c).dist2);
    if (d <= r + s) {
      EXPECT_TRUE(triangle_may_reach(p, s, a, b, c, n, r)) << k;
    }
    EXPECT_TRUE(triangle_may_reach(p, s * (1.0 - 1e-12), a, b, c, n, r)) << k;
  }
}

// Every triangle whose closest point is nearer than dist, by brute force.
std::vector<int> brute_near(const std::vector<Vec3>& v, const std::vector<Tri>& tris, Vec3 x,
                            double dist) {
  std::vector<int> out;
  for (size_t t = 0; t < tris.size(); ++t)
    if (geometry::closest_point_on_triangle(x, v[tris[t][0]], v[tris[t][1]], v[tris[t][2]])
            .dist2 < dist * dist)
      out.push_back(static_cast<int>(t));
  return out;
}

// A mesh of random triangles, some long and thin across ~50 cells, queried at random points and
// at points just inside and outside the reach of a triangle: the same ids as brute force.
// triangles_near at the 8 corners of every unit cell (edge 1) from lo to hi on each axis, just
// inside the cell (its points farthest from the centre of the cell and of the 4^3 blocks the
// binning tests first), against brute force; returns how many triangles were found in all
int corners_match_brute_force(const MeshGrid& g, const std::vector<Vec3>& v,
                              const std::vector<Tri>& tris, const int lo[3], const int hi[3],
                              double reach) {
  std::vector<int> near;
  int n_found = 0;
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x)
        for (int corner = 0; corner < 8; ++corner) {
          const double e = 1e-9;
          const Vec3 p{(corner & 1) ? x + 1.0 - e : x + e, (corner & 2) ? y + 1.0 - e : y + e,
                       (corner & 4) ? z + 1.0 - e : z + e};
          triangles_near(g, v, tris, p, reach, near);
          const std::vector<int> want = brute_near(v, tris, p, reach);
          EXPECT_EQ(near, want) << x << " " << y << " " << z << " " << corner;
          if (near != want) return n_found;
          n_found += static_cast<int>(want.size());
        }
  return n_found;
}

TEST(MeshGrid, NearTrianglesMatchBruteForce) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> v;
  std::vector<Tri> tris;
  for (int k = 0; k < 60; ++k) {
    const auto t = random_triangle(rng, k);
    const int base = static_cast<int>(v.size());
    v.insert(v.end(), t.begin(), t.end());
    tris.push_back({base, base + 1, base + 2});
  }
  const double h = 0.02, grow = 0.015;
  MeshGrid g;
  bin_triangles(g, v, tris, h, grow);
  std::vector<int> near;
  int n_found = 0;
  for (int q = 0; q < 20000; ++q) {
    const double dist = grow * (q % 2 ? 1.0 : u(rng));
    Vec3 x{u(rng), u(rng), u(rng)};
    if (q % 3 != 0) {  // at the reach of a triangle, +- round-off
      const Tri& t = tris[q % tris.size()];
      const Vec3 a = v[t[0]], b = v[t[1]], c = v[t[2]];
      const double l0 = u(rng), l1 = u(rng) * (1.0 - l0);
      Vec3 dir{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      dir = dir / norm(dir);
      x = a + l0 * (b - a) + l1 * (c - a) + dist * (1.0 + 1e-15 * (q % 5 - 2.0)) * dir;
    }
    triangles_near(g, v, tris, x, dist, near);
    const std::vector<int> want = brute_near(v, tris, x, dist);
    ASSERT_EQ(near, want) << q;
    n_found += static_cast<int>(want.size());
  }
  EXPECT_GT(n_found, 5000);
}

// A long thin triangle across the grid: binned into the cells along it, not its whole box
// (20,808 cells).
TEST(MeshGrid, ThinTriangleFillsOnlyTheCellsAlongIt) {
  const double h = 1.0, grow = 0.5;
  const std::vector<Vec3> v = {{0.0, 0.0, 0.0}, {100.0, 0.3, 100.0}, {100.0, 0.3, 98.0}};
  const std::vector<Tri> tris = {{0, 1, 2}};
  MeshGrid g;
  bin_triangles(g, v, tris, h, grow);
  const double box_cells = 102.0 * 2.0 * 102.0;  // cells of the grown box
  // (blocks of 4^3 cells along the diagonal, cut by the plane: 2,376 entries)
  EXPECT_LT(static_cast<double>(g.tri.size()), box_cells / 8.0);
  // and still complete: points along it and around it
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> near;
  for (int q = 0; q < 5000; ++q) {
    const double l0 = u(rng), l1 = u(rng) * (1.0 - l0);
    const Vec3 on = v[0] + l0 * (v[1] - v[0]) + l1 * (v[2] - v[0]);
    const Vec3 x = on + Vec3{grow * (u(rng) - 0.5), grow * (u(rng) - 0.5), grow * (u(rng) - 0.5)};
    triangles_near(g, v, tris, x, grow, near);
    ASSERT_EQ(near, brute_near(v, tris, x, grow)) << q;
  }
  // the corners of every cell of the box, at the full reach
  const int lo[3] = {-1, -1, -1}, hi[3] = {100, 0, 100};
  EXPECT_GT(corners_match_brute_force(g, v, tris, lo, hi, grow), 1000);
}

// Random triangles (a third long and thin) across 12^3 cells: every cell's corners, just inside
// the cell (its points farthest from the centre of the cell and of the 4^3 blocks the binning
// tests first), see the same triangles as brute force.
TEST(MeshGrid, CellCornersMatchBruteForce) {
  std::mt19937_64 rng(19);
  std::vector<Vec3> v;
  std::vector<Tri> tris;
  for (int k = 0; k < 24; ++k) {
    const auto t = random_triangle(rng, k);
    const int base = static_cast<int>(v.size());
    for (const Vec3& p : t) v.push_back(12.0 * p);
    tris.push_back({base, base + 1, base + 2});
  }
  const double grow = 0.5;
  MeshGrid g;
  bin_triangles(g, v, tris, 1.0, grow);
  const int lo[3] = {-1, -1, -1}, hi[3] = {12, 12, 12};
  EXPECT_GT(corners_match_brute_force(g, v, tris, lo, hi, grow), 1000);
}

// The same input keeps the grid; a moved vertex, another cell edge or reach bins it again.
TEST(MeshGrid, KeptOnlyWhileItsInputIsUnchanged) {
  std::vector<Vec3> v = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  const std::vector<Tri> tris = {{0, 1, 2}};
  MeshGrid g;
  bin_triangles(g, v, tris, 0.1, 0.05);
  EXPECT_EQ(g.n_binned, 1);
  bin_triangles(g, v, tris, 0.1, 0.05);
  EXPECT_EQ(g.n_binned, 1);
  bin_triangles(g, v, tris, 0.1, 0.06);
  EXPECT_EQ(g.n_binned, 2);
  bin_triangles(g, v, tris, 0.2, 0.06);
  EXPECT_EQ(g.n_binned, 3);
  v[2].z = 0.5;  // tilted: points near the new position are found
  bin_triangles(g, v, tris, 0.2, 0.06);
  EXPECT_EQ(g.n_binned, 4);
  std::vector<int> near;
  triangles_near(g, v, tris, {0.0, 0.8, 0.45}, 0.06, near);
  EXPECT_EQ(near, std::vector<int>{0});
  triangles_near(g, v, tris, {0.0, 0.8, 0.0}, 0.06, near);
  EXPECT_TRUE(near.empty());
}

}  // namespace
}  // namespace sg
