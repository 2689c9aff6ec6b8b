// Contact selection on a mesh (geometry/mesh_contact.hpp, mesh_query.hpp): a flat square of 2, 8
// and 32 triangles gives the analytic plane's single contact at random positions and exactly over
// shared edges and vertices; a convex roof gives one contact; concave corners of 90 and 150
// degrees give one per face; the box corner three; capacity, gap, both sides, order independence,
// the crease counter-example that motivated the overlap cap, and contact matching.
#include "sandglass/geometry/mesh_contact.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "sandglass/geometry/mesh_query.hpp"
#include "sandglass/geometry/primitives.hpp"
#include "sandglass/geometry/triangle_mesh.hpp"

namespace sg::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

// Square [-1, 1]^2 at z = 0 of m x m cells, each cut into two triangles (2 m^2 triangles); the
// diagonals alternate so that vertices have both 4 and 8 triangles around them.
TriangleMesh flat_square(int m) {
  std::vector<Vec3> v;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) v.push_back({-1.0 + 2.0 * i / m, -1.0 + 2.0 * j / m, 0.0});
  std::vector<std::array<int, 3>> t;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const int a = j * (m + 1) + i, b = a + 1, c = a + m + 2, d = a + m + 1;
      if ((i + j) % 2 == 0) {
        t.push_back({a, b, c});
        t.push_back({a, c, d});
      } else {
        t.push_back({a, b, d});
        t.push_back({b, c, d});
      }
    }
  return build_mesh(v, t);
}

// Rectangle y in [-1, 1] between the points (x0, z0) and (x1, z1) of the (x, z) plane: 2
// triangles.
std::vector<std::array<Vec3, 3>> strip(double x0, double z0, double x1, double z1) {
  const Vec3 a{x0, -1, z0}, b{x1, -1, z1}, c{x1, 1, z1}, d{x0, 1, z0};
  return {{a, b, c}, {a, c, d}};
}

// Two strips joined at the origin: (-cos a0, -sin a0)..0 and 0..(cos a1, sin a1) in (x, z).
TriangleMesh two_faces(double left_x, double left_z, double right_x, double right_z) {
  auto f = strip(left_x, left_z, 0.0, 0.0);
  const auto g = strip(0.0, 0.0, right_x, right_z);
  f.insert(f.end(), g.begin(), g.end());
  return mesh_from_facets(f);
}

struct MaxErr {
  double delta = 0.0, normal = 0.0;
  int n = 0;
};

// One sphere over the (possibly transformed) flat square: one contact equal to the plane's.
void expect_plane_contact(const TriangleMesh& mesh, Vec3 c, double R, double gap, Vec3 p0, Vec3 n0,
                          MaxErr& err) {
  const MeshContacts mc = sphere_mesh_contacts(mesh, c, R, gap);
  const double h = dot(c - p0, n0);
  ASSERT_EQ(mc.n, 1) << "centre " << c.x << " " << c.y << " " << c.z;
  EXPECT_FALSE(mc.is_truncated);
  const Vec3 n_ref = h >= 0.0 ? n0 : -n0;
  const double d_err = std::abs(mc.item[0].delta - (R - std::abs(h)));
  const double n_err = norm(mc.item[0].n - n_ref);
  EXPECT_LE(d_err, 1e-12);
  EXPECT_LE(n_err, 1e-12);
  err.delta = std::max(err.delta, d_err);
  err.normal = std::max(err.normal, n_err);
  ++err.n;
}

TEST(MeshContact, FlatSquareGivesThePlaneContact) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double R = 0.1, gap = 0.02;
  for (const int m : {1, 2, 4}) {
    const TriangleMesh mesh = flat_square(m);
    ASSERT_EQ(mesh.n_triangles(), 2 * m * m);
    MaxErr err;
    // random centres over the square, both sides, from deep overlap to just inside the gap
    for (int k = 0; k < 4000; ++k) {
      const double z = (k % 2 ? 1.0 : -1.0) *
                       (0.3 * R + 0.7 * R * (0.5 + 0.5 * u(rng)) + (k % 7 == 0 ? 0.99 * gap : 0.0));
      expect_plane_contact(mesh, {0.95 * u(rng), 0.95 * u(rng), z}, R, gap, {}, {0, 0, 1}, err);
    }
    // exactly over shared edges (grid lines and diagonals) and shared vertices
    for (int i = 0; i <= m; ++i)
      for (int j = 0; j <= m; ++j) {
        const double x = -1.0 + 2.0 * i / m, y = -1.0 + 2.0 * j / m;
        if (std::abs(x) == 1.0 || std::abs(y) == 1.0) continue;  // the outer rim is no plane
        expect_plane_contact(mesh, {x, y, 0.05}, R, gap, {}, {0, 0, 1}, err);
        expect_plane_contact(mesh, {x, y + 0.3 / m, -0.07}, R, gap, {}, {0, 0, 1}, err);
      }
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        const double x = -1.0 + 2.0 * (i + 0.5) / m, y = -1.0 + 2.0 * (j + 0.5) / m;
        expect_plane_contact(mesh, {x, y, 0.09}, R, gap, {}, {0, 0, 1}, err);  // cell diagonal
        expect_plane_contact(mesh, {x, -1.0 + 2.0 * j / m, 0.09}, R, gap, {}, {0, 0, 1}, err);
      }
    std::printf(
        "flat square, %2d triangles: %d spheres, max |delta err| = %.3g m, max |n err| = "
        "%.3g\n",
        mesh.n_triangles(), err.n, err.delta, err.normal);
  }
}

TEST(MeshContact, TiltedFlatSquareGivesThePlaneContact) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TriangleMesh mesh = flat_square(4);
  const Vec3 axis{0.3, -0.8, 0.5}, shift{0.123, -4.56, 7.89};
  const double angle = 1.1;
  mesh.transform(1.0, axis, angle, shift);
  // the plane's point and normal, rotated like the mesh
  TriangleMesh probe = build_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 2}}});
  probe.transform(1.0, axis, angle, shift);
  const Vec3 p0 = probe.vertices[0], n0 = probe.normals[0];
  const Vec3 ex = probe.vertices[1] - p0, ey = probe.vertices[2] - p0;
  MaxErr err;
  for (int k = 0; k < 3000; ++k) {
    const double h = (k % 2 ? 1.0 : -1.0) * 0.1 * (0.3 + 0.7 * (0.5 + 0.5 * u(rng)));
    const double x = k % 5 == 0 ? 0.5 * std::round(2.0 * u(rng)) : 0.95 * u(rng);  // grid lines
    const Vec3 c = p0 + x * ex + (0.95 * u(rng)) * ey + h * n0;
    expect_plane_contact(mesh, c, 0.1, 0.01, p0, n0, err);
  }
  std::printf("tilted flat square: max |delta err| = %.3g m, max |n err| = %.3g\n", err.delta,
              err.normal);
}

TEST(MeshContact, ConvexRoofGivesOneContact) {
  // faces at 120 degrees: each slopes down 30 degrees from the ridge (the y axis)
  const double s = std::sin(kPi / 6), co = std::cos(kPi / 6);
  const TriangleMesh roof = two_faces(-co, -s, co, -s);
  const Vec3 nA{-s, 0, co}, nB{s, 0, co};
  const double R = 0.1;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double max_err = 0.0;
  int n_ridge = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 c{0.2 * u(rng), 0.8 * u(rng), 0.02 + 0.09 * (0.5 + 0.5 * u(rng))};
    // analytic: the ridge line inside the cone between the face normals, else the face's plane
    const double ang = std::atan2(c.x, c.z);
    Vec3 p_ref, n_ref;
    double d_ref = 0.0;
    if (std::abs(ang) <= kPi / 6) {
      p_ref = {0.0, c.y, 0.0};
      d_ref = std::hypot(c.x, c.z);
      n_ref = (c - p_ref) / d_ref;
      ++n_ridge;
    } else {
      n_ref = c.x < 0 ? nA : nB;
      d_ref = dot(c, n_ref);
      p_ref = c - d_ref * n_ref;
    }
    if (d_ref > R) continue;
    const MeshContacts mc = sphere_mesh_contacts(roof, c, R, 0.0);
    ASSERT_EQ(mc.n, 1) << c.x << " " << c.z;
    max_err = std::max({max_err, std::abs(mc.item[0].delta - (R - d_ref)),
                        norm(mc.item[0].n - n_ref), norm(mc.item[0].point - p_ref)});
  }
  std::printf("convex roof (120 deg): %d spheres on the ridge, max error = %.3g\n", n_ridge,
              max_err);
  EXPECT_LT(max_err, 1e-12);
  EXPECT_GT(n_ridge, 100);
  // a sphere just over the ridge: one contact along the centre-to-edge line
  const Vec3 c{0.02, 0.3, 0.09};
  const MeshContacts mc = sphere_mesh_contacts(roof, c, R, 0.0);
  ASSERT_EQ(mc.n, 1);
  EXPECT_LT(norm(mc.item[0].point - Vec3{0, 0.3, 0}), 1e-15);
  EXPECT_NEAR(mc.item[0].delta, R - std::hypot(0.02, 0.09), 1e-15);
  EXPECT_TRUE(is_edge(mc.item[0].region));
}

TEST(MeshContact, ConcaveCornersGiveOneContactPerFace) {
  const double R = 0.1;
  // 90 degrees: wall x = 0 (z up to 1) and floor z = 0 (x up to 1)
  {
    const TriangleMesh corner = two_faces(0.0, 1.0, 1.0, 0.0);
    const double d1 = 0.0013, d2 = 0.0021;
    const Vec3 c{R - d1, 0.2, R - d2};
    const MeshContacts mc = sphere_mesh_contacts(corner, c, R, 0.0);
    ASSERT_EQ(mc.n, 2);
    // nearest first: the floor (overlap d2) then the wall (d1)
    EXPECT_NEAR(mc.item[0].delta, d2, 1e-15);
    EXPECT_LT(norm(mc.item[0].n - Vec3{0, 0, 1}), 1e-15);
    EXPECT_NEAR(mc.item[1].delta, d1, 1e-15);
    EXPECT_LT(norm(mc.item[1].n - Vec3{1, 0, 0}), 1e-15);
    // touching only the floor
    EXPECT_EQ(sphere_mesh_contacts(corner, {R + 0.01, 0.2, R - d2}, R, 0.0).n, 1);
  }
  // 150 degrees: floor z = 0 for x < 0, face rising at 30 degrees for x > 0
  {
    const double s = std::sin(kPi / 6), co = std::cos(kPi / 6);
    const TriangleMesh valley = two_faces(-1.0, 0.0, co, s);
    const Vec3 nB{-s, 0, co};
    const double dA = R - 0.001, dB = R - 0.0015;
    const Vec3 c{(dA * co - dB) / s, -0.1, dA};
    const MeshContacts mc = sphere_mesh_contacts(valley, c, R, 0.0);
    ASSERT_EQ(mc.n, 2);
    EXPECT_NEAR(mc.item[0].delta, 0.0015, 1e-15);
    EXPECT_LT(norm(mc.item[0].n - nB), 1e-14);
    EXPECT_NEAR(mc.item[1].delta, 0.001, 1e-15);
    EXPECT_LT(norm(mc.item[1].n - Vec3{0, 0, 1}), 1e-14);
  }
}

TEST(MeshContact, BoxCornerCapacityAndGap) {
  const TriangleMesh box = make_box({0, 0, 0}, {1, 1, 1});
  const double R = 0.1;
  // inside corner: floor and two walls
  EXPECT_EQ(sphere_mesh_contacts(box, {0.099, 0.098, 0.097}, R, 0.0).n, 3);
  // a sphere bigger than a small box touches all six faces: the 4 nearest are kept
  const TriangleMesh small = make_box({-0.09, -0.09, -0.09}, {0.09, 0.09, 0.09});
  const MeshContacts mc = sphere_mesh_contacts(small, {0.001, 0.002, 0.003}, R, 0.0);
  EXPECT_EQ(mc.n, kMaxMeshContacts);
  EXPECT_TRUE(mc.is_truncated);
  for (int k = 1; k < mc.n; ++k) EXPECT_GE(mc.item[k].dist, mc.item[k - 1].dist);
  // gap: inside gap_max a contact with negative overlap, beyond it none
  const double gap = 0.01;
  const MeshContacts g = sphere_mesh_contacts(box, {0.5, 0.5, R + 0.5 * gap}, R, gap);
  ASSERT_EQ(g.n, 1);
  EXPECT_NEAR(g.item[0].delta, -0.5 * gap, 1e-15);
  EXPECT_EQ(sphere_mesh_contacts(box, {0.5, 0.5, R + 1.5 * gap}, R, gap).n, 0);
  // outside the box the faces act as well (both sides), normal outwards
  const MeshContacts o = sphere_mesh_contacts(box, {0.5, 0.5, -0.05}, R, 0.0);
  ASSERT_EQ(o.n, 1);
  EXPECT_LT(norm(o.item[0].n - Vec3{0, 0, -1}), 1e-15);
  // centre on the face: the face normal, overlap R
  const MeshContacts on = sphere_mesh_contacts(box, {0.5, 0.5, 0.0}, R, 0.0);
  ASSERT_EQ(on.n, 1);
  EXPECT_NEAR(on.item[0].delta, R, 1e-15);
  EXPECT_NEAR(std::abs(on.item[0].n.z), 1.0, 1e-15);
}

TEST(MeshContact, IndependentOfCandidateOrder) {
  const TriangleMesh box = make_box({0, 0, 0}, {1, 1, 1});
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> ids(box.n_triangles());
  for (int k = 0; k < box.n_triangles(); ++k) ids[k] = k;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 c{0.15 * u(rng), 0.15 * u(rng), 0.15 * u(rng)};
    const MeshContacts ref = sphere_mesh_contacts(box, ids, c, 0.1, 0.01);
    std::shuffle(ids.begin(), ids.end(), rng);
    std::vector<int> twice = ids;  // repeated ids change nothing either
    twice.insert(twice.end(), ids.begin(), ids.end());
    const MeshContacts mc = sphere_mesh_contacts(box, twice, c, 0.1, 0.01);
    ASSERT_EQ(mc.n, ref.n);
    for (int k = 0; k < mc.n; ++k) {
      EXPECT_EQ(mc.item[k].triangle, ref.item[k].triangle);
      EXPECT_EQ(mc.item[k].delta, ref.item[k].delta);
    }
  }
}

// Sum of Hertz-like forces delta^1.5 n over the contacts.
Vec3 force(const MeshContacts& mc) {
  Vec3 f;
  for (int k = 0; k < mc.n; ++k)
    if (mc.item[k].delta > 0) f += std::pow(mc.item[k].delta, 1.5) * mc.item[k].n;
  return f;
}

// The counter-example: a sphere slid at constant height across a 1 degree concave crease. Without
// the cap the second face's contact switches on at nearly the full overlap.
TEST(MeshContact, ShallowConcaveCreaseIsContinuousWithTheCap) {
  const double phi = kPi / 180.0;
  const TriangleMesh crease = two_faces(-1.0, 0.0, std::cos(phi), std::sin(phi));
  const double R = 0.1, delta = 1e-4;  // delta > R (1 - cos phi) = 1.5e-5
  double jump_cap = 0.0, jump_plain = 0.0, f_ref = std::pow(delta, 1.5);
  Vec3 prev_cap, prev_plain;
  int max_n = 0;
  for (int k = 0; k <= 4000; ++k) {
    const Vec3 c{-0.01 + 0.02 * k / 4000.0, 0.0, R - delta};
    const MeshContacts a = sphere_mesh_contacts(crease, c, R, 0.0);
    const MeshContacts b = sphere_mesh_contacts(crease, c, R, 0.0, {1e-6, false});
    max_n = std::max(max_n, b.n);
    if (k > 0) {
      jump_cap = std::max(jump_cap, norm(force(a) - prev_cap) / f_ref);
      jump_plain = std::max(jump_plain, norm(force(b) - prev_plain) / f_ref);
    }
    prev_cap = force(a);
    prev_plain = force(b);
  }
  std::printf(
      "1 degree concave crease, delta = 1e-3 R: largest force step / F = %.3g with the "
      "cap, %.3g without\n",
      jump_cap, jump_plain);
  EXPECT_EQ(max_n, 2);
  EXPECT_GT(jump_plain, 0.5);
  EXPECT_LT(jump_cap, 0.05);
}

// match_mesh_contacts with the earlier contacts as a MeshContacts
void match_to(const MeshContacts& before, const MeshContacts& now, double cos_min,
              int match[kMaxMeshContacts]) {
  Vec3 n[kMaxMeshContacts];
  for (int j = 0; j < before.n; ++j) n[j] = before.item[j].n;
  match_mesh_contacts(n, before.n, now, cos_min, match);
}

TEST(MeshContact, MatchingFollowsNormalsNotTriangles) {
  const TriangleMesh mesh = flat_square(2);
  const double R = 0.1;
  MeshContacts before = sphere_mesh_contacts(mesh, {-0.01, 0.3, 0.09}, R, 0.0);
  MeshContacts now = sphere_mesh_contacts(mesh, {0.01, 0.3, 0.09}, R, 0.0);
  ASSERT_EQ(before.n, 1);
  ASSERT_EQ(now.n, 1);
  EXPECT_NE(before.item[0].triangle, now.item[0].triangle);
  int match[kMaxMeshContacts];
  match_to(before, now, 0.99, match);
  EXPECT_EQ(match[0], 0);
  // corner: two contacts that swap order keep their partners
  const TriangleMesh box = make_box({0, 0, 0}, {1, 1, 1});
  before = sphere_mesh_contacts(box, {0.095, 0.5, 0.097}, R, 0.0);
  now = sphere_mesh_contacts(box, {0.097, 0.5, 0.095}, R, 0.0);
  ASSERT_EQ(before.n, 2);
  ASSERT_EQ(now.n, 2);
  match_to(before, now, 0.9, match);
  EXPECT_EQ(match[0], 1);
  EXPECT_EQ(match[1], 0);
  // nothing parallel enough: no match
  match_to(before, sphere_mesh_contacts(box, {0.5, 0.095, 0.5}, R, 0.0), 0.9, match);
  EXPECT_EQ(match[0], -1);
}

// The plane rejection passes over a triangle only when its closest point (brute force over a
// barycentric lattice bounds it from above) is beyond the reach, and it is exercised: random
// triangles and points at random distances, and points right at the reach along the normal.
TEST(MeshContact, PlaneRejectionOnlyBeyondReach) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0), len(0.0, 0.6);
  int n_beyond = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    Vec3 n = cross(b - a, c - a);
    n = n / norm(n);
    const double cut = len(rng);
    Vec3 p{u(rng), u(rng), u(rng)};
    if (k % 2) p = a + 0.3 * (b - a) + 0.3 * (c - a) + cut * (1.0 + 1e-15 * (k % 7 - 3.0)) * n;
    const TriangleClosest t = closest_point_on_triangle(p, a, b, c);
    const bool beyond = is_beyond_plane(p, a, n, cut);
    if (beyond) {
      EXPECT_FALSE(t.dist2 < cut * cut) << k;  // the exact test agrees
      ++n_beyond;
    }
    if (k % 2) {
      EXPECT_FALSE(beyond) << k;  // at the reach, +- round-off: kept
    }
    if (std::fabs(dot(p - a, n)) > 1.01 * cut) {
      EXPECT_TRUE(beyond) << k;
    }
  }
  EXPECT_GT(n_beyond, 500);
  EXPECT_FALSE(is_beyond_plane({0.0, 0.0, 5.0}, {0.0, 0.0, 0.0}, {}, 1.0));  // no normal
}

}  // namespace
}  // namespace sg::geometry
