// TriangleMesh (geometry/triangle_mesh.hpp): welding (exact, within tolerance, not beyond, many
// coincident points), adjacency on open, closed and non-manifold meshes, validation, transforms,
// area and volume.
#include "sandglass/geometry/triangle_mesh.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "sandglass/geometry/primitives.hpp"

namespace sg::geometry {
namespace {

TEST(TriangleMesh, WeldsExactAndNearDuplicates) {
  const std::vector<Vec3> pts = {
      {0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {1 + 1e-13, 0, 0}, {1 + 1e-9, 0, 0}};
  const Welded w = weld_vertices(pts, 1e-12);
  EXPECT_EQ(w.vertices.size(), 3u);
  EXPECT_EQ(w.id[0], w.id[2]);
  EXPECT_EQ(w.id[1], w.id[3]);
  EXPECT_NE(w.id[1], w.id[4]);
  const Welded exact = weld_vertices(pts, 0.0);
  EXPECT_EQ(exact.vertices.size(), 4u);
}

TEST(TriangleMesh, WeldsAcrossCellBoundaries) {
  // points straddling a multiple of the tolerance still weld
  const double tol = 1e-3;
  const std::vector<Vec3> pts = {
      {0, 0, 0}, {0.0099999, 0.5, 0.5}, {0.0100001, 0.5, 0.5}, {1, 1, 1}};
  const Welded w = weld_vertices(pts, tol);
  EXPECT_EQ(w.id[1], w.id[2]);
  EXPECT_EQ(w.vertices.size(), 3u);
}

TEST(TriangleMesh, ManyCoincidentPointsWeldFast) {
  std::vector<Vec3> pts(300000, Vec3{0.5, 0.25, 0.125});
  pts.push_back({1, 1, 1});
  const auto t0 = std::chrono::steady_clock::now();
  const Welded w = weld_vertices(pts, 1e-12);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(w.vertices.size(), 2u);
  EXPECT_LT(s, 5.0);
}

TEST(TriangleMesh, BuildWeldsSoupAndFindsNeighbours) {
  // two triangles sharing the edge (1,0,0)-(0,1,0), given as a soup
  const TriangleMesh m = mesh_from_facets({{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                                           {Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}}});
  EXPECT_EQ(m.n_vertices(), 4);
  ASSERT_EQ(m.n_triangles(), 2);
  EXPECT_EQ(m.neighbors[0][1], 1);  // edge 1 of triangle 0 joins its vertices 1 and 2
  EXPECT_EQ(m.neighbors[1][2], 0);
  EXPECT_EQ(m.n_open_edges(), 4);
  EXPECT_FALSE(m.is_closed());
  EXPECT_TRUE(m.is_consistently_oriented());
  EXPECT_LT(norm(m.normals[0] - Vec3{0, 0, 1}), 1e-15);
  EXPECT_NEAR(m.area(), 1.0, 1e-15);
}

TEST(TriangleMesh, NonManifoldEdgeHasNoNeighbour) {
  const TriangleMesh m = build_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                                    {{{0, 1, 2}}, {{1, 0, 3}}, {{0, 1, 4}}});
  for (int t = 0; t < 3; ++t) EXPECT_EQ(m.neighbors[t][0], -1);
  EXPECT_EQ(m.n_open_edges(), 9);
}

TEST(TriangleMesh, RejectsBadInput) {
  EXPECT_THROW(build_mesh({{0, 0, 0}, {1, 0, 0}}, {{{0, 1, 2}}}), std::invalid_argument);
  EXPECT_THROW(build_mesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{{0, 1, 2}}}), std::invalid_argument);
  EXPECT_THROW(build_mesh({{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}}, {{{0, 1, 2}}}),
               std::invalid_argument);
  // a sliver welded shut: a corner 1e-14 from another on a mesh of size 1
  EXPECT_THROW(build_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1e-14, 1e-14}, {0, 0, 1}},
                          {{{0, 1, 2}}, {{1, 3, 4}}}),
               std::invalid_argument);
}

TEST(TriangleMesh, TransformScalesRotatesTranslates) {
  TriangleMesh m = make_box({0, 0, 0}, {1, 2, 3});
  const double v0 = m.enclosed_volume();
  EXPECT_NEAR(v0, 6.0, 1e-14);
  m.transform(2.0, {0, 0, 1}, std::numbers::pi / 2, {10, 0, 0});
  const Aabb b = m.bounds();
  EXPECT_NEAR(b.lo.x, 6.0, 1e-14);
  EXPECT_NEAR(b.hi.x, 10.0, 1e-14);
  EXPECT_NEAR(b.lo.y, 0.0, 1e-14);
  EXPECT_NEAR(b.hi.y, 2.0, 1e-14);
  EXPECT_NEAR(b.hi.z, 6.0, 1e-14);
  EXPECT_NEAR(m.enclosed_volume(), 8.0 * v0, 1e-12);
  EXPECT_TRUE(m.is_closed());
  for (const Vec3& n : m.normals) EXPECT_NEAR(norm(n), 1.0, 1e-15);
  EXPECT_THROW(m.transform(0.0, {0, 0, 1}, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(m.transform(1.0, {0, 0, 0}, 0.5, {}), std::invalid_argument);
  m.transform(1.0, {0, 0, 0}, 0.0, {1, 1, 1});  // zero axis, no rotation: fine
}

TEST(TriangleMesh, MergeWeldsTouchingParts) {
  const TriangleMesh a = make_box({0, 0, 0}, {1, 1, 1});
  const TriangleMesh b = make_box({1, 0, 0}, {2, 1, 1});
  const TriangleMesh m = merge_meshes(a, b);
  EXPECT_EQ(m.n_vertices(), 12);
  EXPECT_EQ(m.n_triangles(), 24);
  EXPECT_NEAR(m.enclosed_volume(), 2.0, 1e-14);
}

}  // namespace
}  // namespace sg::geometry
