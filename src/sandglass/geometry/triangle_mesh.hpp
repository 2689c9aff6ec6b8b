#pragma once
// TriangleMesh: an indexed triangle mesh with welded vertices, per-triangle unit normals and edge
// adjacency, plus STL export. Host-side (std containers); the contact kernels see its arrays
// through sphere_triangle.hpp and mesh_contact.hpp.
//
// Conventions. Triangle t = (i0, i1, i2) is counter-clockwise seen from the side its normal
// points to (normal = (v1 - v0) x (v2 - v0) / |...|). Edge k of t joins vertex k and vertex
// (k + 1) % 3 (the TriRegion edge numbering). neighbors[t][k] is the triangle across edge k when
// exactly two triangles share it, else -1 (a boundary edge, or a non-manifold edge shared by three
// or more). Closed primitives are oriented with outward normals.
#include <array>
#include <string>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/geometry/aabb.hpp"

namespace sg::geometry {

enum class StlFormat { ascii, binary };

struct TriangleMesh {
  std::vector<Vec3> vertices;                 // m
  std::vector<std::array<int, 3>> triangles;  // vertex ids
  std::vector<Vec3> normals;                  // per triangle, unit
  std::vector<std::array<int, 3>> neighbors;  // per triangle edge: triangle across, or -1

  int n_vertices() const { return static_cast<int>(vertices.size()); }
  int n_triangles() const { return static_cast<int>(triangles.size()); }
  // Vertex k (0, 1, 2) of triangle t.
  const Vec3& vertex(int t, int k) const { return vertices[triangles[t][k]]; }

  // Box of all vertices (empty box for an empty mesh).
  Aabb bounds() const;
  // x -> R(axis, angle) (scale x) + translation, angle in rad about the unit-ised axis (right
  // hand); scale > 0. Normals are recomputed, adjacency is unchanged. Throws std::invalid_argument
  // for scale <= 0, a non-finite argument or a zero axis with a non-zero angle.
  void transform(double scale, Vec3 axis, double angle, Vec3 translation);
  // Recompute normals and neighbors from vertices and triangles (after editing them by hand).
  void rebuild();

  // Total area (m^2).
  double area() const;
  // Signed enclosed volume by the divergence theorem, sum of v0 . (v1 x v2) / 6 (m^3): the volume
  // for a closed mesh with outward normals, negative when inward.
  double enclosed_volume() const;
  // Edges without a neighbour (boundary or non-manifold).
  int n_open_edges() const;
  // True when every edge has exactly one neighbour (watertight, manifold).
  bool is_closed() const;
  // True when every shared edge is traversed in opposite directions by its two triangles.
  bool is_consistently_oriented() const;

  // ASCII STL text ("solid name" ... "endsolid name"), numbers in shortest round-trip form, so
  // reading it back gives the same doubles.
  std::string to_ascii_stl(const std::string& name = "sandglass") const;
  // Binary STL bytes (80-byte header, count, 50 bytes per facet; float32, little endian).
  std::string to_binary_stl(const std::string& name = "sandglass") const;
  // Write an STL file through a temporary name and a rename. Throws sg::RunError on failure.
  void write_stl(const std::string& path, StlFormat format = StlFormat::ascii,
                 const std::string& name = "sandglass") const;
};

// Vertex welding: for each input point the id of its welded vertex, and the welded vertices in
// order of first use. Points within tol of an earlier point on every axis (Chebyshev distance)
// are merged with it, transitively; tol = 0 merges exact duplicates only.
struct Welded {
  std::vector<Vec3> vertices;
  std::vector<int> id;  // per input point
};
// Weld points (see Welded): O(n log n), deterministic (depends on the point order only).
Welded weld_vertices(const std::vector<Vec3>& points, double tol);

// Relative welding tolerance: 1e-12 of the bounding-box diagonal.
constexpr double kWeldRelTol = 1e-12;

// A mesh from vertices and triangles: vertices welded (kWeldRelTol of the box diagonal), unused
// vertices dropped, normals and adjacency built. Throws std::invalid_argument for a vertex id out
// of range, a non-finite vertex, or a triangle of zero area (area <= 1e-12 longest_edge^2, or two
// corners welded together), naming the triangle (0-based).
TriangleMesh build_mesh(const std::vector<Vec3>& vertices,
                        const std::vector<std::array<int, 3>>& triangles);
// A mesh from a triangle soup (three corners per triangle), welded as build_mesh.
TriangleMesh mesh_from_facets(const std::vector<std::array<Vec3, 3>>& facets);
// Two meshes in one (vertices welded again, so touching parts share vertices).
TriangleMesh merge_meshes(const TriangleMesh& a, const TriangleMesh& b);

// Degeneracy test shared with the STL reader: true when the triangle has an area above
// 1e-12 longest_edge^2 (false for non-finite corners).
bool has_area(Vec3 a, Vec3 b, Vec3 c);

}  // namespace sg::geometry
