// Analytic shapes as triangle meshes: box, revolved profiles (cylinder, frustum), extrusions.
#include "sandglass/geometry/primitives.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sg::geometry {
namespace {

using Tri = std::array<int, 3>;

// True when both coordinates are finite.
bool is_finite(Point2 p) {
  return std::isfinite(p.u) && std::isfinite(p.z);
}

// 2D cross product (b - a) x (c - a) in the (u, z) plane.
double cross2(Point2 a, Point2 b, Point2 c) {
  return (b.u - a.u) * (c.z - a.z) - (b.z - a.z) * (c.u - a.u);
}

// True when p lies inside or on the triangle (a, b, c), counter-clockwise.
bool in_triangle(Point2 p, Point2 a, Point2 b, Point2 c) {
  return cross2(a, b, p) >= 0.0 && cross2(b, c, p) >= 0.0 && cross2(c, a, p) >= 0.0;
}

// Ear-clipping triangulation of a simple counter-clockwise polygon: triangles of indices into it,
// counter-clockwise. O(n^2) per ear, fine for outlines of tens of points.
std::vector<Tri> ear_clip(const std::vector<Point2>& p) {
  std::vector<int> idx(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) idx[k] = static_cast<int>(k);
  std::vector<Tri> out;
  while (idx.size() > 3) {
    const std::size_t m = idx.size();
    bool is_found = false;
    for (std::size_t k = 0; k < m && !is_found; ++k) {
      const int ia = idx[(k + m - 1) % m], ib = idx[k], ic = idx[(k + 1) % m];
      if (!(cross2(p[ia], p[ib], p[ic]) > 0.0)) continue;  // reflex or collinear
      bool is_ear = true;
      for (const int j : idx) {
        if (j == ia || j == ib || j == ic) continue;
        if (in_triangle(p[j], p[ia], p[ib], p[ic])) {
          is_ear = false;
          break;
        }
      }
      if (!is_ear) continue;
      out.push_back({ia, ib, ic});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(k));
      is_found = true;
    }
    if (!is_found) throw std::invalid_argument("extrude_outline: outline is not a simple polygon");
  }
  if (!(cross2(p[idx[0]], p[idx[1]], p[idx[2]]) > 0.0))
    throw std::invalid_argument("extrude_outline: outline is not a simple polygon");
  out.push_back({idx[0], idx[1], idx[2]});
  return out;
}

// Two triangles of the quad (a, b, c, d), counter-clockwise seen from outside.
void add_quad(std::vector<Tri>& t, int a, int b, int c, int d) {
  t.push_back({a, b, c});
  t.push_back({a, c, d});
}

}  // namespace

// Signed shoelace area.
double polygon_area(const std::vector<Point2>& o) {
  double a = 0.0;
  for (std::size_t k = 0; k < o.size(); ++k) {
    const Point2 p = o[k], q = o[(k + 1) % o.size()];
    a += p.u * q.z - q.u * p.z;
  }
  return 0.5 * a;
}

// Eight corners, corner (i, j, k) = bit 1 for x, 2 for y, 4 for z at hi.
TriangleMesh make_box(Vec3 lo, Vec3 hi, bool is_open_top) {
  if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z))
    throw std::invalid_argument("make_box: need lo < hi on every axis");
  std::vector<Vec3> v(8);
  for (int c = 0; c < 8; ++c)
    v[c] = {(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
  std::vector<Tri> t;
  add_quad(t, 0, 2, 3, 1);                    // z = lo (-z)
  add_quad(t, 0, 1, 5, 4);                    // y = lo (-y)
  add_quad(t, 1, 3, 7, 5);                    // x = hi (+x)
  add_quad(t, 3, 2, 6, 7);                    // y = hi (+y)
  add_quad(t, 2, 0, 4, 6);                    // x = lo (-x)
  if (!is_open_top) add_quad(t, 4, 5, 7, 6);  // z = hi (+z)
  return build_mesh(v, t);
}

// Rings of n vertices (one vertex on the axis for r = 0) joined by quads or fans.
TriangleMesh revolve_profile(const std::vector<Point2>& prof, int n) {
  if (n < 3) throw std::invalid_argument(fmt::format("revolve_profile: {} segments, need >= 3", n));
  if (prof.size() < 2) throw std::invalid_argument("revolve_profile: need at least two points");
  const std::size_t np = prof.size();
  for (std::size_t j = 0; j < np; ++j) {
    if (!is_finite(prof[j]) || prof[j].u < 0.0)
      throw std::invalid_argument(fmt::format("revolve_profile: point {}: need finite r >= 0", j));
    if (prof[j].u == 0.0 && j != 0 && j + 1 != np)
      throw std::invalid_argument(
          fmt::format("revolve_profile: point {}: r = 0 is allowed only at the ends", j));
    if (j > 0 && prof[j].u == prof[j - 1].u && prof[j].z == prof[j - 1].z)
      throw std::invalid_argument(
          fmt::format("revolve_profile: point {} repeats point {}", j, j - 1));
  }
  if (np == 2 && prof[0].u == 0.0 && prof[1].u == 0.0)
    throw std::invalid_argument("revolve_profile: a profile along the axis has no surface");
  std::vector<Vec3> v;
  std::vector<int> first(np);  // first vertex of each ring
  for (std::size_t j = 0; j < np; ++j) {
    first[j] = static_cast<int>(v.size());
    if (prof[j].u == 0.0) {
      v.push_back({0.0, 0.0, prof[j].z});
      continue;
    }
    for (int i = 0; i < n; ++i) {
      const double th = 2.0 * std::numbers::pi * i / n;
      v.push_back({prof[j].u * std::cos(th), prof[j].u * std::sin(th), prof[j].z});
    }
  }
  // (A_i, A_i+1, B_i) and (A_i+1, B_i+1, B_i): normal along X_theta x X_s, right of the travel
  std::vector<Tri> t;
  for (std::size_t j = 0; j + 1 < np; ++j) {
    const bool is_a_axis = prof[j].u == 0.0, is_b_axis = prof[j + 1].u == 0.0;
    for (int i = 0; i < n; ++i) {
      const int i1 = (i + 1) % n;
      const int a0 = first[j] + (is_a_axis ? 0 : i), a1 = first[j] + (is_a_axis ? 0 : i1);
      const int b0 = first[j + 1] + (is_b_axis ? 0 : i), b1 = first[j + 1] + (is_b_axis ? 0 : i1);
      if (!is_b_axis) t.push_back({a1, b1, b0});
      if (!is_a_axis) t.push_back({a0, a1, b0});
    }
  }
  return build_mesh(v, t);
}

// Tube or closed cylinder.
TriangleMesh make_cylinder(double radius, double z0, double z1, int n, bool is_capped) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("make_cylinder: radius must be positive and finite");
  if (!(z0 < z1)) throw std::invalid_argument("make_cylinder: need z0 < z1");
  if (is_capped) return revolve_profile({{0.0, z0}, {radius, z0}, {radius, z1}, {0.0, z1}}, n);
  return revolve_profile({{radius, z0}, {radius, z1}}, n);
}

// Open or capped frustum; a zero radius is an apex.
TriangleMesh make_frustum(double r0, double z0, double r1, double z1, int n, bool is_capped) {
  if (!(r0 >= 0.0) || !(r1 >= 0.0) || !std::isfinite(r0) || !std::isfinite(r1) ||
      (r0 == 0.0 && r1 == 0.0))
    throw std::invalid_argument("make_frustum: need finite radii >= 0, not both zero");
  if (!(z0 < z1)) throw std::invalid_argument("make_frustum: need z0 < z1");
  std::vector<Point2> p;
  if (is_capped && r0 > 0.0) p.push_back({0.0, z0});
  p.push_back({r0, z0});
  p.push_back({r1, z1});
  if (is_capped && r1 > 0.0) p.push_back({0.0, z1});
  return revolve_profile(p, n);
}

// Back vertices k at y0, front vertices n + k at y1.
TriangleMesh extrude_outline(const std::vector<Point2>& outline, double y0, double y1) {
  if (!(y0 < y1) || !std::isfinite(y0) || !std::isfinite(y1))
    throw std::invalid_argument("extrude_outline: need finite y0 < y1");
  const std::size_t n = outline.size();
  if (n < 3) throw std::invalid_argument("extrude_outline: need at least three points");
  for (std::size_t k = 0; k < n; ++k) {
    if (!is_finite(outline[k]))
      throw std::invalid_argument(fmt::format("extrude_outline: point {} is not finite", k));
    const Point2 q = outline[(k + 1) % n];
    if (q.u == outline[k].u && q.z == outline[k].z)
      throw std::invalid_argument(fmt::format("extrude_outline: point {} repeats", k));
  }
  std::vector<Point2> p = outline;
  if (polygon_area(p) < 0.0) p.assign(outline.rbegin(), outline.rend());
  const int ni = static_cast<int>(n);
  std::vector<Vec3> v(2 * n);
  for (int k = 0; k < ni; ++k) {
    v[k] = {p[k].u, y0, p[k].z};
    v[ni + k] = {p[k].u, y1, p[k].z};
  }
  std::vector<Tri> t;
  // counter-clockwise in (x, z) has its normal along x x z = -y: as is at the back, reversed at
  // the front
  for (const Tri& e : ear_clip(p)) {
    t.push_back(e);
    t.push_back({ni + e[0], ni + e[2], ni + e[1]});
  }
  // side wall of edge k -> k+1, outward (dz, 0, -dx)
  for (int k = 0; k < ni; ++k) {
    const int k1 = (k + 1) % ni;
    t.push_back({k, ni + k1, k1});
    t.push_back({k, ni + k, ni + k1});
  }
  return build_mesh(v, t);
}

}  // namespace sg::geometry
