// TriangleMesh: welding, normals, adjacency, transforms and STL export.
#include "sandglass/geometry/triangle_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "sandglass/core/error.hpp"
#include "sandglass/core/file.hpp"

namespace sg::geometry {
namespace {

// True when all three coordinates are finite.
bool is_finite(Vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit normal (v1 - v0) x (v2 - v0) / |...| of a triangle (zero for a degenerate one).
Vec3 unit_normal(Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 n = cross(b - a, c - a);
  const double l = norm(n);
  return l > 0.0 ? n / l : Vec3{};
}

// Integer cell of a point for welding.
struct Cell {
  std::int64_t x, y, z;
  auto operator<=>(const Cell&) const = default;
};

// Chebyshev distance <= tol.
bool within(Vec3 a, Vec3 b, double tol) {
  return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol && std::abs(a.z - b.z) <= tol;
}

// Little-endian bytes of a uint32, whatever the host's byte order.
void put_u32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
}
// Little-endian bytes of v rounded to float32 (+-inf beyond the float range, NaN kept).
void put_f32(std::string& out, double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  const float f = std::abs(v) <= kMax ? static_cast<float>(v)
                  : std::isnan(v)     ? std::numeric_limits<float>::quiet_NaN()
                  : v > 0.0           ? std::numeric_limits<float>::infinity()
                                      : -std::numeric_limits<float>::infinity();
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  put_u32(out, u);
}
// Three float32 coordinates.
void put_vec(std::string& out, Vec3 v) {
  put_f32(out, v.x);
  put_f32(out, v.y);
  put_f32(out, v.z);
}

}  // namespace

// True when the triangle's area exceeds 1e-12 of its longest edge squared.
bool has_area(Vec3 a, Vec3 b, Vec3 c) {
  if (!is_finite(a) || !is_finite(b) || !is_finite(c)) return false;
  const double l2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
  const double twice_area = norm(cross(b - a, c - a));
  return twice_area > 2e-12 * l2;
}

// Welded ids and vertices of a point set: exact duplicates through a lexicographic sort, near
// duplicates through cells of edge tol (the first point of each cell also scans the 26 cells
// around it), so the cost stays O(n log n) even for many points in one cell.
Welded weld_vertices(const std::vector<Vec3>& points, double tol) {
  const std::size_t n = points.size();
  Welded w;
  w.id.assign(n, -1);
  if (n == 0) return w;
  Aabb box;
  for (const Vec3& p : points) {
    if (!is_finite(p)) throw std::invalid_argument("weld_vertices: non-finite point");
    box = grown(box, p);
  }
  const Vec3 ext = extent(box);
  const double ext_max = std::max({ext.x, ext.y, ext.z});
  const bool is_exact = !(tol > 0.0) || !std::isfinite(tol) || ext_max / tol > 1e15;
  const double h = is_exact ? 1.0 : tol;
  std::vector<Cell> cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = (points[i] - box.lo) / h;
    cell[i] = {static_cast<std::int64_t>(std::floor(q.x)),
               static_cast<std::int64_t>(std::floor(q.y)),
               static_cast<std::int64_t>(std::floor(q.z))};
  }
  std::vector<int> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  // exact: points themselves; near: cells, then index
  auto less = [&](int a, int b) {
    if (is_exact) {
      const Vec3 &pa = points[a], &pb = points[b];
      if (pa.x != pb.x) return pa.x < pb.x;
      if (pa.y != pb.y) return pa.y < pb.y;
      if (pa.z != pb.z) return pa.z < pb.z;
      return a < b;
    }
    if (cell[a] != cell[b]) return cell[a] < cell[b];
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  // first index of each group (equal points, or one cell), by sorted position
  std::vector<int> group_first(n);
  for (std::size_t s = 0; s < n; ++s) {
    const int i = order[s];
    bool same = false;
    if (s > 0) {
      const int j = order[s - 1];
      same = is_exact ? (points[i].x == points[j].x && points[i].y == points[j].y &&
                         points[i].z == points[j].z)
                      : cell[i] == cell[j];
    }
    group_first[i] = same ? group_first[order[s - 1]] : i;
  }
  // sorted order by cell alone, for the neighbour-cell search
  auto cell_less = [&](int a, const Cell& c) { return cell[a] < c; };
  for (std::size_t i = 0; i < n; ++i) {
    const int ii = static_cast<int>(i);
    int target = -1;
    if (group_first[i] < ii) {
      target = group_first[i];
    } else if (!is_exact) {
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            const Cell c{cell[i].x + dx, cell[i].y + dy, cell[i].z + dz};
            auto it = std::lower_bound(order.begin(), order.end(), c, cell_less);
            for (; it != order.end() && cell[*it] == c; ++it) {
              if (*it >= ii) break;  // sorted by index inside a cell
              if (within(points[*it], points[i], tol) && (target < 0 || *it < target)) {
                target = *it;
                break;
              }
            }
          }
    }
    if (target >= 0) {
      w.id[i] = w.id[target];
    } else {
      w.id[i] = static_cast<int>(w.vertices.size());
      w.vertices.push_back(points[i]);
    }
  }
  return w;
}

// Mesh from indexed triangles: validate, weld, drop unused vertices, build normals and adjacency.
TriangleMesh build_mesh(const std::vector<Vec3>& vertices,
                        const std::vector<std::array<int, 3>>& triangles) {
  const int nv = static_cast<int>(vertices.size());
  std::vector<char> is_used(vertices.size(), 0);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = triangles[t][k];
      if (v < 0 || v >= nv)
        throw std::invalid_argument(
            fmt::format("build_mesh: triangle {}: vertex id {} out of "
                        "range [0, {})",
                        t, v, nv));
      is_used[v] = 1;
    }
    const Vec3 a = vertices[triangles[t][0]], b = vertices[triangles[t][1]],
               c = vertices[triangles[t][2]];
    if (!is_finite(a) || !is_finite(b) || !is_finite(c))
      throw std::invalid_argument(fmt::format("build_mesh: triangle {}: non-finite vertex", t));
    if (!has_area(a, b, c))
      throw std::invalid_argument(fmt::format("build_mesh: triangle {}: zero area", t));
  }
  // used vertices in input order
  std::vector<Vec3> used;
  std::vector<int> used_id(vertices.size(), -1);
  Aabb box;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (!is_used[v]) continue;
    used_id[v] = static_cast<int>(used.size());
    used.push_back(vertices[v]);
    box = grown(box, vertices[v]);
  }
  const Welded w = weld_vertices(used, kWeldRelTol * norm(extent(box)));
  TriangleMesh m;
  m.vertices = w.vertices;
  m.triangles.resize(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) m.triangles[t][k] = w.id[used_id[triangles[t][k]]];
    const auto& tr = m.triangles[t];
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[2] == tr[0])
      throw std::invalid_argument(
          fmt::format("build_mesh: triangle {}: corners welded together (an edge shorter than "
                      "{} of the mesh size)",
                      t, kWeldRelTol));
  }
  m.rebuild();
  return m;
}

// Mesh from a soup of facets.
TriangleMesh mesh_from_facets(const std::vector<std::array<Vec3, 3>>& facets) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  v.reserve(3 * facets.size());
  t.reserve(facets.size());
  for (const auto& f : facets) {
    const int base = static_cast<int>(v.size());
    v.insert(v.end(), f.begin(), f.end());
    t.push_back({base, base + 1, base + 2});
  }
  return build_mesh(v, t);
}

// Concatenation of two meshes, welded.
TriangleMesh merge_meshes(const TriangleMesh& a, const TriangleMesh& b) {
  std::vector<Vec3> v = a.vertices;
  v.insert(v.end(), b.vertices.begin(), b.vertices.end());
  std::vector<std::array<int, 3>> t = a.triangles;
  const int off = a.n_vertices();
  for (const auto& tr : b.triangles) t.push_back({tr[0] + off, tr[1] + off, tr[2] + off});
  return build_mesh(v, t);
}

// Bounding box of the vertices.
Aabb TriangleMesh::bounds() const {
  Aabb box;
  for (const Vec3& v : vertices) box = grown(box, v);
  return box;
}

// Normals and edge adjacency from vertices and triangles.
void TriangleMesh::rebuild() {
  const int nt = n_triangles();
  normals.resize(triangles.size());
  for (int t = 0; t < nt; ++t) normals[t] = unit_normal(vertex(t, 0), vertex(t, 1), vertex(t, 2));
  // undirected edges (low id, high id, triangle, slot), sorted so equal edges are adjacent
  std::vector<std::tuple<int, int, int, int>> edges;
  edges.reserve(3 * triangles.size());
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b), t, k);
    }
  std::sort(edges.begin(), edges.end());
  neighbors.assign(triangles.size(), {-1, -1, -1});
  for (std::size_t s = 0; s < edges.size();) {
    std::size_t e = s + 1;
    while (e < edges.size() && std::get<0>(edges[e]) == std::get<0>(edges[s]) &&
           std::get<1>(edges[e]) == std::get<1>(edges[s]))
      ++e;
    if (e - s == 2) {
      const int t0 = std::get<2>(edges[s]), k0 = std::get<3>(edges[s]);
      const int t1 = std::get<2>(edges[s + 1]), k1 = std::get<3>(edges[s + 1]);
      neighbors[t0][k0] = t1;
      neighbors[t1][k1] = t0;
    }
    s = e;
  }
}

// Scale, rotate (Rodrigues), translate; normals recomputed.
void TriangleMesh::transform(double scale, Vec3 axis, double angle, Vec3 translation) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw std::invalid_argument("TriangleMesh::transform: scale must be positive and finite");
  if (!is_finite(axis) || !std::isfinite(angle) || !is_finite(translation))
    throw std::invalid_argument("TriangleMesh::transform: non-finite axis, angle or translation");
  const double l = norm(axis);
  Vec3 k;
  if (l > 0.0) {
    k = axis / l;
  } else if (angle != 0.0) {
    throw std::invalid_argument("TriangleMesh::transform: zero rotation axis");
  }
  const double cs = std::cos(angle), sn = std::sin(angle);
  for (Vec3& v : vertices) {
    const Vec3 x = scale * v;
    const Vec3 r = l > 0.0 ? cs * x + sn * cross(k, x) + ((1.0 - cs) * dot(k, x)) * k : x;
    v = r + translation;
  }
  const int nt = n_triangles();
  normals.resize(triangles.size());
  for (int t = 0; t < nt; ++t) normals[t] = unit_normal(vertex(t, 0), vertex(t, 1), vertex(t, 2));
}

// Sum of triangle areas.
double TriangleMesh::area() const {
  double a = 0.0;
  for (int t = 0; t < n_triangles(); ++t)
    a += 0.5 * norm(cross(vertex(t, 1) - vertex(t, 0), vertex(t, 2) - vertex(t, 0)));
  return a;
}

// Divergence theorem: sum over triangles of v0 . (v1 x v2) / 6.
double TriangleMesh::enclosed_volume() const {
  double v = 0.0;
  for (int t = 0; t < n_triangles(); ++t) v += dot(vertex(t, 0), cross(vertex(t, 1), vertex(t, 2)));
  return v / 6.0;
}

// Number of triangle edges without a neighbour.
int TriangleMesh::n_open_edges() const {
  int n = 0;
  for (const auto& nb : neighbors)
    for (int k = 0; k < 3; ++k) n += nb[k] < 0 ? 1 : 0;
  return n;
}

// Watertight and manifold: every edge has a neighbour.
bool TriangleMesh::is_closed() const {
  return n_triangles() > 0 && static_cast<int>(neighbors.size()) == n_triangles() &&
         n_open_edges() == 0;
}

// Every shared edge (a, b) of t appears as (b, a) in its neighbour.
bool TriangleMesh::is_consistently_oriented() const {
  for (int t = 0; t < n_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int nb = neighbors[t][k];
      if (nb < 0) continue;
      const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      bool is_opposite = false;
      for (int j = 0; j < 3; ++j)
        if (triangles[nb][j] == b && triangles[nb][(j + 1) % 3] == a) is_opposite = true;
      if (!is_opposite) return false;
    }
  return true;
}

// ASCII STL with shortest round-trip numbers.
std::string TriangleMesh::to_ascii_stl(const std::string& name) const {
  std::string out = fmt::format("solid {}\n", name);
  for (int t = 0; t < n_triangles(); ++t) {
    const Vec3 n = t < static_cast<int>(normals.size())
                       ? normals[t]
                       : unit_normal(vertex(t, 0), vertex(t, 1), vertex(t, 2));
    out += fmt::format("  facet normal {} {} {}\n    outer loop\n", n.x, n.y, n.z);
    for (int k = 0; k < 3; ++k) {
      const Vec3 v = vertex(t, k);
      out += fmt::format("      vertex {} {} {}\n", v.x, v.y, v.z);
    }
    out += "    endloop\n  endfacet\n";
  }
  out += fmt::format("endsolid {}\n", name);
  return out;
}

// Binary STL; the header does not start with "solid", so no reader mistakes it for ASCII.
std::string TriangleMesh::to_binary_stl(const std::string& name) const {
  if (triangles.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("to_binary_stl: too many triangles for binary STL");
  std::string header = "binary STL from sandglass: " + name;
  header.resize(80, '\0');
  std::string out = header;
  out.reserve(84 + 50 * triangles.size());
  put_u32(out, static_cast<std::uint32_t>(triangles.size()));
  for (int t = 0; t < n_triangles(); ++t) {
    const Vec3 n = t < static_cast<int>(normals.size())
                       ? normals[t]
                       : unit_normal(vertex(t, 0), vertex(t, 1), vertex(t, 2));
    put_vec(out, n);
    for (int k = 0; k < 3; ++k) put_vec(out, vertex(t, k));
    out.push_back('\0');
    out.push_back('\0');
  }
  return out;
}

// Whole file at once (core/file.hpp).
void TriangleMesh::write_stl(const std::string& path, StlFormat format,
                             const std::string& name) const {
  const std::string data = format == StlFormat::ascii ? to_ascii_stl(name) : to_binary_stl(name);
  write_file_atomic(path, data);
}

}  // namespace sg::geometry
