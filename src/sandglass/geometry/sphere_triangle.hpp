#pragma once
// Closest point on a triangle to a point, with the Voronoi region it falls in.
//   Ericson, Real-Time Collision Detection (2005), section 5.1.5, ClosestPtPointTriangle.
// The point p is tested against the Voronoi regions of the vertices, then of the edges, and else
// projects onto the face; d1..d6 are the dot products of the book, va, vb, vc the (unnormalised)
// barycentric coordinates of the projection. Lengths in metres; no allocation, no containers, so
// a CUDA kernel can include this header unchanged.
//
// Regions: edge k joins vertex k and vertex (k + 1) % 3 (edge0 = ab, edge1 = bc, edge2 = ca), the
// same numbering as TriangleMesh::neighbors. A point on a region boundary is given the region that
// Ericson's tests reach first: vertex before edge before face.
#include "sandglass/core/hd.hpp"
#include "sandglass/core/vec3.hpp"

namespace sg::geometry {

enum class TriRegion : int { face = 0, edge0, edge1, edge2, vertex0, vertex1, vertex2 };

// True for the three edge regions.
SG_HD inline bool is_edge(TriRegion r) {
  return r == TriRegion::edge0 || r == TriRegion::edge1 || r == TriRegion::edge2;
}
// True for the three vertex regions.
SG_HD inline bool is_vertex(TriRegion r) {
  return r == TriRegion::vertex0 || r == TriRegion::vertex1 || r == TriRegion::vertex2;
}

struct TriangleClosest {
  Vec3 point;                          // closest point on the triangle (m)
  double dist2 = 0.0;                  // |p - point|^2 (m^2)
  TriRegion region = TriRegion::face;  // where point lies
};

// Closest point to p on the segment a-b, for the fallback below: parameter t in [0, 1].
SG_HD inline double segment_parameter(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double l2 = dot(ab, ab);
  if (!(l2 > 0.0)) return 0.0;
  const double t = dot(p - a, ab) / l2;
  return t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
}

// Closest point to p on a degenerate (zero-area) triangle: the best of its three edges. Meshes
// reject such triangles (stl_reader, build_mesh); this only keeps stray input finite.
SG_HD inline TriangleClosest closest_on_degenerate(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 v[3] = {a, b, c};
  TriangleClosest best;
  best.dist2 = -1.0;
  for (int k = 0; k < 3; ++k) {
    const Vec3 s = v[k], e = v[(k + 1) % 3];
    const double t = segment_parameter(p, s, e);
    TriangleClosest r;
    r.point = s + t * (e - s);
    r.dist2 = norm2(p - r.point);
    r.region = t <= 0.0 ? static_cast<TriRegion>(static_cast<int>(TriRegion::vertex0) + k)
               : t >= 1.0
                   ? static_cast<TriRegion>(static_cast<int>(TriRegion::vertex0) + (k + 1) % 3)
                   : static_cast<TriRegion>(static_cast<int>(TriRegion::edge0) + k);
    if (best.dist2 < 0.0 || r.dist2 < best.dist2) best = r;
  }
  return best;
}

// Closest point to p on the triangle (a, b, c), its squared distance and its region.
SG_HD inline TriangleClosest closest_point_on_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  TriangleClosest r;
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    r.point = a;
    r.region = TriRegion::vertex0;
    r.dist2 = norm2(p - r.point);
    return r;
  }
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) {
    r.point = b;
    r.region = TriRegion::vertex1;
    r.dist2 = norm2(p - r.point);
    return r;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double den = d1 - d3;  // = |ab|^2
    if (!(den > 0.0)) return closest_on_degenerate(p, a, b, c);
    r.point = a + (d1 / den) * ab;
    r.region = TriRegion::edge0;
    r.dist2 = norm2(p - r.point);
    return r;
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) {
    r.point = c;
    r.region = TriRegion::vertex2;
    r.dist2 = norm2(p - r.point);
    return r;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double den = d2 - d6;  // = |ac|^2
    if (!(den > 0.0)) return closest_on_degenerate(p, a, b, c);
    r.point = a + (d2 / den) * ac;
    r.region = TriRegion::edge2;
    r.dist2 = norm2(p - r.point);
    return r;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double den = (d4 - d3) + (d5 - d6);  // = |bc|^2
    if (!(den > 0.0)) return closest_on_degenerate(p, a, b, c);
    r.point = b + ((d4 - d3) / den) * (c - b);
    r.region = TriRegion::edge1;
    r.dist2 = norm2(p - r.point);
    return r;
  }
  const double den = va + vb + vc;  // = |ab x ac|^2
  if (!(den > 0.0)) return closest_on_degenerate(p, a, b, c);
  const double v = vb / den, w = vc / den;
  r.point = a + v * ab + w * ac;
  r.region = TriRegion::face;
  r.dist2 = norm2(p - r.point);
  return r;
}

}  // namespace sg::geometry
