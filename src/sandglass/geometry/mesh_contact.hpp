#pragma once
// Sphere against one triangle mesh: from the closest points of the sphere centre c (radius R) to
// the mesh's candidate triangles, select the distinct contacts. Header-only, SG_HD, fixed-size
// arrays, no allocation, so a CUDA kernel can include it unchanged.
//
// Rule (greedy, nearest first). Candidates with R - dist > -gap_max are taken in the order of
// (dist, triangle, region) ascending; candidate k is accepted unless, for an already accepted
// contact a with normal n_a = (c - p_a) / |c - p_a|,
//     h_ka = dot(p_k - p_a, n_a) <= eps R,
// i.e. p_k lies on or behind the tangent plane of a nearer contact (an exact duplicate, a shared
// edge or vertex, has h = 0 and is covered by the same test). Writing d for distances and phi for
// the angle between the two contact normals, h_ka = d_a - d_k cos(phi): a candidate is rejected
// when its normal lies within arccos((d_a - eps R) / d_k) of an accepted one.
//   - Flat surface of any number of triangles: every other closest point lies in the plane
//     (h = 0), so there is exactly one contact, the analytic plane's.
//   - Convex edge or vertex: the nearest point is on the edge (or on a face), and the other faces
//     lie behind its tangent plane: one contact.
//   - Concave corner: the other face rises above the tangent plane (h ~ R (1 - cos phi) for small
//     overlaps): one contact per face touched.
//   - A crease flatter than phi ~ sqrt(2 eps) (0.08 degrees with eps = 1e-6, e.g. float32 STL
//     round-off) is treated as flat.
// Contact normal along (c - p) / |c - p|, overlap delta = R - |c - p|: a mesh acts on both of its
// sides. When the centre lies on the mesh (|c - p| < eps R) the triangle's normal is used, turned
// towards c when that is defined.
//
// Counter-example to the plain rule, and the change made (MeshContactOptions::cap_shadowed). On a
// finely tessellated concave surface (the inside of a revolved hourglass, an STL of a curved
// container), two faces meet at a small crease angle phi. The second face's candidate moves from
// the shared edge (h = 0, rejected) into its face once c crosses that face's normal through the
// edge, where d_k = d_a / cos(phi) and its overlap is already R - d_a / cos(phi): positive as soon
// as delta_a > R (1 - cos phi) ~ R phi^2 / 2. With phi = 1 degree that is 1.5e-4 R, so a sphere
// pressed at ordinary overlaps sees a second contact switched on at nearly its full overlap (the
// wall force jumps by ~80% at delta = 1e-3 R), and the first face's contact is switched off at its
// full overlap when its point reaches the edge, which lies in the second face's tangent plane
// (a jump of 100%). With cap_shadowed (the default) a later contact's overlap is capped by its
// height above the nearer contacts' tangent planes,
//     delta_k = min(R - d_k, min_a h_ka),
// so it starts from zero when it is switched on and ends at zero when it is switched off, and a
// crease of vanishing angle tends to the flat result (one contact). Measured on the 1 degree
// crease at delta = 1e-3 R (mesh_contact_test): largest force step 100% of F without, 1.6% with.
// For separate faces the cap does not bind: in a 90 degree corner h ~ R, at 150 degrees h ~ 0.13 R,
// against overlaps of a few 1e-3 R. What remains is a tilt by phi of the two normals when the
// nearer contact changes sides at the crease bisector (magnitudes continuous), bounded by F phi
// with phi < sqrt(2 delta / R) where the cap binds.
//
// Capacity: at most kMaxMeshContacts = 4 contacts per sphere and mesh (a sphere in the corner of a
// box has 3). The 4 nearest are kept; is_truncated says a fifth distinct contact was dropped.
// Candidates are unbounded: each accepted contact is one pass over them (at most 5 passes), and
// the result does not depend on the order in which the candidates are given.
#include "sandglass/core/hd.hpp"
#include "sandglass/core/vec3.hpp"
#include "sandglass/geometry/sphere_triangle.hpp"

namespace sg::geometry {

constexpr int kMaxMeshContacts = 4;

// Closest point of one triangle to the sphere centre.
struct MeshCandidate {
  Vec3 point;          // closest point on the triangle (m)
  double dist2 = 0.0;  // |c - point|^2 (m^2)
  Vec3 face_normal;    // the triangle's unit normal, used only when c lies on the triangle
  int triangle = -1;   // triangle id in its mesh
  TriRegion region = TriRegion::face;
};

struct MeshContactOptions {
  double eps = 1e-6;         // tolerance of the tangent-plane test, relative to R (-)
  bool cap_shadowed = true;  // cap later overlaps by their height above nearer tangent planes
};

struct MeshContact {
  Vec3 n;              // unit normal, from the mesh point towards the sphere centre
  Vec3 point;          // contact point on the mesh (m)
  double delta = 0.0;  // overlap (m), R - dist, capped as above; negative is a gap
  double dist = 0.0;   // |c - point| (m)
  int triangle = -1;   // triangle id in its mesh
  TriRegion region = TriRegion::face;
};

struct MeshContacts {
  MeshContact item[kMaxMeshContacts];
  int n = 0;
  bool is_truncated = false;  // a fifth distinct contact existed and was dropped
};

// The candidate of triangle (a, b, v2) with unit normal face_normal and id triangle for centre c.
SG_HD inline MeshCandidate mesh_candidate(Vec3 c, Vec3 a, Vec3 b, Vec3 v2, Vec3 face_normal,
                                          int triangle) {
  const TriangleClosest t = closest_point_on_triangle(c, a, b, v2);
  MeshCandidate m;
  m.point = t.point;
  m.dist2 = t.dist2;
  m.face_normal = face_normal;
  m.triangle = triangle;
  m.region = t.region;
  return m;
}

// True when the plane through a with unit normal n (a triangle's) lies farther than cut from c
// by more than round-off (a relative 1e-9 margin): then so does the triangle, and its candidate
// cannot be within cut. False for a zero normal.
SG_HD inline bool is_beyond_plane(Vec3 c, Vec3 a, Vec3 n, double cut) {
  const Vec3 d = c - a;
  const double ax = d.x < 0.0 ? -d.x : d.x, ay = d.y < 0.0 ? -d.y : d.y,
               az = d.z < 0.0 ? -d.z : d.z;
  const double s = dot(d, n);
  return (s < 0.0 ? -s : s) > cut + 1e-9 * (cut + ax + ay + az);
}

// The order in which candidates are taken: distance, then triangle id, then region; total, so
// ties (a shared edge seen from both triangles) are broken the same way whatever the input order.
SG_HD inline bool precedes(const MeshCandidate& x, const MeshCandidate& y) {
  if (x.dist2 != y.dist2) return x.dist2 < y.dist2;
  if (x.triangle != y.triangle) return x.triangle < y.triangle;
  return static_cast<int>(x.region) < static_cast<int>(y.region);
}

// The distinct contacts of a sphere (centre c, radius R) with one mesh, from n candidates given by
// at(k) for k in [0, n) (a callable returning MeshCandidate), within the gap gap_max (m).
template <class CandidateAt>
SG_HD inline MeshContacts select_mesh_contacts(int n, const CandidateAt& at, Vec3 c, double R,
                                               double gap_max, MeshContactOptions opt = {}) {
  MeshContacts out;
  const double cut = R + gap_max;
  if (!(cut > 0.0)) return out;
  const double cut2 = cut * cut;
  const double tol = opt.eps * R;
  for (;;) {
    int best = -1;
    MeshCandidate bc;
    double best_h = 0.0;
    for (int k = 0; k < n; ++k) {
      const MeshCandidate q = at(k);
      if (!(q.dist2 < cut2)) continue;
      if (best >= 0 && !precedes(q, bc)) continue;
      // lowest height above the tangent planes of the accepted contacts
      bool is_shadowed = false;
      double h = 0.0;
      for (int a = 0; a < out.n; ++a) {
        const double ha = dot(q.point - out.item[a].point, out.item[a].n);
        if (!(ha > tol)) {
          is_shadowed = true;
          break;
        }
        if (a == 0 || ha < h) h = ha;
      }
      if (is_shadowed) continue;
      best = k;
      bc = q;
      best_h = h;
    }
    if (best < 0) break;
    if (out.n == kMaxMeshContacts) {
      out.is_truncated = true;
      break;
    }
    MeshContact& m = out.item[out.n];
    const double d = std::sqrt(bc.dist2);
    const Vec3 cp = c - bc.point;
    if (d > tol) {
      m.n = cp / d;
    } else {
      m.n = dot(cp, bc.face_normal) < 0.0 ? -bc.face_normal : bc.face_normal;
    }
    m.point = bc.point;
    m.dist = d;
    m.delta = R - d;
    if (opt.cap_shadowed && out.n > 0 && best_h < m.delta) m.delta = best_h;
    m.triangle = bc.triangle;
    m.region = bc.region;
    ++out.n;
  }
  return out;
}

// The same from an array of n candidates (any order).
SG_HD inline MeshContacts select_mesh_contacts(const MeshCandidate* cand, int n, Vec3 c, double R,
                                               double gap_max, MeshContactOptions opt = {}) {
  struct At {
    const MeshCandidate* p;
    SG_HD MeshCandidate operator()(int k) const { return p[k]; }
  };
  return select_mesh_contacts(n, At{cand}, c, R, gap_max, opt);
}

// Continuity of contacts between two evaluations (for history such as the tangential spring):
// match[k] is the index in before of the contact that now.item[k] continues, or -1. Pairs are
// matched one to one, the most parallel normals first, when dot(n_before, n_now) >= cos_min; the
// triangle id is not used, so a contact sliding across a flat mesh keeps its history. The earlier
// contacts are given by their normals before_n[0 .. n_before) (a MeshSlots keeps only those).
SG_HD inline void match_mesh_contacts(const Vec3* before_n, int n_before, const MeshContacts& now,
                                      double cos_min, int match[kMaxMeshContacts]) {
  bool is_used[kMaxMeshContacts] = {false, false, false, false};
  for (int k = 0; k < kMaxMeshContacts; ++k) match[k] = -1;
  for (int round = 0; round < now.n; ++round) {
    int bi = -1, bj = -1;
    double best = cos_min;
    for (int k = 0; k < now.n; ++k) {
      if (match[k] >= 0) continue;
      for (int j = 0; j < n_before; ++j) {
        if (is_used[j]) continue;
        const double cs = dot(now.item[k].n, before_n[j]);
        if (cs > best || (cs == best && bi < 0)) {
          best = cs;
          bi = k;
          bj = j;
        }
      }
    }
    if (bi < 0) break;
    match[bi] = bj;
    is_used[bj] = true;
  }
}

}  // namespace sg::geometry
