// Closest point on a triangle (geometry/sphere_triangle.hpp): point and distance against an
// independent exact construction and against brute-force sampling of the triangle; the region
// against the position of the exact point; fixed cases for each of the seven regions.
#include "sandglass/geometry/sphere_triangle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

namespace sg::geometry {
namespace {

// Closest point on the segment a-b and its parameter.
Vec3 on_segment(Vec3 p, Vec3 a, Vec3 b, double& t) {
  t = std::clamp(dot(p - a, b - a) / norm2(b - a), 0.0, 1.0);
  return a + t * (b - a);
}

// Exact closest point by another route: the plane projection when its barycentric coordinates are
// all positive, else the best of the three edges; region from where that point lies.
TriangleClosest reference(Vec3 p, Vec3 a, Vec3 b, Vec3 c, double& margin) {
  const Vec3 v[3] = {a, b, c};
  const Vec3 n = cross(b - a, c - a);
  const Vec3 q = p - (dot(p - a, n) / norm2(n)) * n;
  // barycentric coordinates of q from sub-triangle areas
  const double A = norm2(n);
  const double l0 = dot(cross(b - q, c - q), n) / A;
  const double l1 = dot(cross(c - q, a - q), n) / A;
  const double l2 = 1.0 - l0 - l1;
  TriangleClosest r;
  if (l0 > 0.0 && l1 > 0.0 && l2 > 0.0) {
    r.point = q;
    r.region = TriRegion::face;
    margin = std::min({l0, l1, l2});
  } else {
    r.dist2 = -1.0;
    for (int k = 0; k < 3; ++k) {
      double t = 0.0;
      const Vec3 s = on_segment(p, v[k], v[(k + 1) % 3], t);
      const double d2 = norm2(p - s);
      if (r.dist2 < 0.0 || d2 < r.dist2) {
        r.dist2 = d2;
        r.point = s;
        margin = std::min(t, 1.0 - t);
        r.region = t <= 0.0   ? static_cast<TriRegion>(4 + k)
                   : t >= 1.0 ? static_cast<TriRegion>(4 + (k + 1) % 3)
                              : static_cast<TriRegion>(1 + k);
        if (t <= 0.0 || t >= 1.0) {
          // how far inside the vertex region: the smaller of the two edge parameters beyond it
          const int iv = t <= 0.0 ? k : (k + 1) % 3;
          const Vec3 e1 = v[(iv + 1) % 3] - v[iv], e2 = v[(iv + 2) % 3] - v[iv];
          margin = std::min(-dot(p - v[iv], e1) / norm2(e1), -dot(p - v[iv], e2) / norm2(e2));
        }
      }
    }
    margin = std::min(margin, -std::min({l0, l1, l2}));
  }
  r.dist2 = norm2(p - r.point);
  return r;
}

// Smallest distance from p to samples of the triangle: an n x n barycentric grid plus the edges.
double sampled_distance(Vec3 p, Vec3 a, Vec3 b, Vec3 c, int n) {
  double best = 1e300;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const Vec3 s = a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a);
      best = std::min(best, norm2(p - s));
    }
  const Vec3 v[3] = {a, b, c};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i <= 20 * n; ++i) {
      const Vec3 s = v[k] + (double(i) / (20 * n)) * (v[(k + 1) % 3] - v[k]);
      best = std::min(best, norm2(p - s));
    }
  return std::sqrt(best);
}

TEST(SphereTriangle, MatchesExactReferenceAndRegions) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int n_region[7] = {};
  double max_err = 0.0;
  int n_checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    if (norm(cross(b - a, c - a)) < 1e-2) continue;
    const Vec3 p = 2.0 * Vec3{u(rng), u(rng), u(rng)};
    const TriangleClosest r = closest_point_on_triangle(p, a, b, c);
    double margin = 0.0;
    const TriangleClosest ref = reference(p, a, b, c, margin);
    max_err = std::max(max_err, norm(r.point - ref.point));
    EXPECT_NEAR(r.dist2, norm2(p - r.point), 1e-14);
    EXPECT_LE(std::abs(std::sqrt(r.dist2) - std::sqrt(ref.dist2)), 1e-12);
    if (margin > 1e-9) {
      EXPECT_EQ(static_cast<int>(r.region), static_cast<int>(ref.region)) << trial;
      ++n_checked;
    }
    ++n_region[static_cast<int>(r.region)];
  }
  std::printf("closest point vs exact reference: max |dp| = %.3g (%d regions checked)\n", max_err,
              n_checked);
  EXPECT_LT(max_err, 1e-12);
  for (int k = 0; k < 7; ++k) EXPECT_GT(n_region[k], 100) << "region " << k;
}

TEST(SphereTriangle, NotFartherThanAnySampleAndCloseToTheBest) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int kGrid = 200;
  double worst_gap = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    if (norm(cross(b - a, c - a)) < 1e-2) continue;
    // points near the plane too, where the regions meet
    const Vec3 p = trial % 3 == 0 ? a + u(rng) * (b - a) + u(rng) * (c - a)
                                  : 1.5 * Vec3{u(rng), u(rng), u(rng)};
    const double d = std::sqrt(closest_point_on_triangle(p, a, b, c).dist2);
    const double ds = sampled_distance(p, a, b, c, kGrid);
    const double l = std::max({norm(b - a), norm(c - b), norm(a - c)});
    EXPECT_LE(d, ds + 1e-14);
    // a grid of spacing l / n is within l / n of the exact point
    EXPECT_LE(ds - d, l / kGrid);
    worst_gap = std::max(worst_gap, (ds - d) / l);
  }
  std::printf("brute-force sampling: worst (sampled - exact) / edge = %.3g (grid 1/%d)\n",
              worst_gap, kGrid);
}

TEST(SphereTriangle, EachRegionByConstruction) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  struct Case {
    Vec3 p;
    TriRegion region;
    Vec3 point;
  };
  const Case cases[] = {
      {{0.2, 0.2, 0.5}, TriRegion::face, {0.2, 0.2, 0}},
      {{0.5, -1.0, 0.3}, TriRegion::edge0, {0.5, 0, 0}},
      {{1.0, 1.0, -0.2}, TriRegion::edge1, {0.5, 0.5, 0}},
      {{-1.0, 0.5, 0.0}, TriRegion::edge2, {0, 0.5, 0}},
      {{-1.0, -1.0, 1.0}, TriRegion::vertex0, a},
      {{2.0, -0.5, 0.0}, TriRegion::vertex1, b},
      {{-0.5, 2.0, 0.1}, TriRegion::vertex2, c},
      {{0.25, 0.25, 0.0}, TriRegion::face, {0.25, 0.25, 0}},  // in the plane
      {{0.5, 0.0, 1.0}, TriRegion::edge0, {0.5, 0, 0}},       // above the edge: edge before face
      {{0.0, 0.0, 1.0}, TriRegion::vertex0, a},               // above the vertex
  };
  for (const Case& cs : cases) {
    const TriangleClosest r = closest_point_on_triangle(cs.p, a, b, c);
    EXPECT_EQ(static_cast<int>(r.region), static_cast<int>(cs.region));
    EXPECT_LT(norm(r.point - cs.point), 1e-15);
    EXPECT_TRUE(is_edge(TriRegion::edge1) && is_vertex(TriRegion::vertex2) &&
                !is_edge(TriRegion::face));
  }
}

TEST(SphereTriangle, DegenerateTriangleStaysFinite) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0};  // collinear
  const TriangleClosest r = closest_point_on_triangle({1.5, 1.0, 0.0}, a, b, c);
  EXPECT_NEAR(r.dist2, 1.0, 1e-15);
  EXPECT_NEAR(r.point.x, 1.5, 1e-15);
  const TriangleClosest s = closest_point_on_triangle({0.3, 0.4, 0.0}, a, a, a);  // a point
  EXPECT_NEAR(s.dist2, 0.25, 1e-15);
}

}  // namespace
}  // namespace sg::geometry
