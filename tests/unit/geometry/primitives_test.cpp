// Primitives (geometry/primitives.hpp): closed shapes are watertight (every edge has two
// neighbours), consistently oriented with outward normals, with the analytic volume and area;
// open shapes have exactly their rims open.
#include "sandglass/geometry/primitives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace sg::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

// Every normal points away from the given interior point (true for star-shaped solids seen from
// that point).
void expect_outward(const TriangleMesh& m, Vec3 inside) {
  for (int t = 0; t < m.n_triangles(); ++t) {
    const Vec3 g = (m.vertex(t, 0) + m.vertex(t, 1) + m.vertex(t, 2)) / 3.0;
    EXPECT_GT(dot(m.normals[t], g - inside), 0.0) << "triangle " << t;
  }
}

// Watertight, oriented, positive volume.
void expect_closed(const TriangleMesh& m) {
  EXPECT_TRUE(m.is_closed());
  EXPECT_EQ(m.n_open_edges(), 0);
  EXPECT_TRUE(m.is_consistently_oriented());
  EXPECT_GT(m.enclosed_volume(), 0.0);
  // Euler characteristic of a sphere-like surface: V - E + F = 2, with E = 3F/2
  EXPECT_EQ(m.n_vertices() - 3 * m.n_triangles() / 2 + m.n_triangles(), 2);
}

// Area of a regular n-gon of circumradius r.
double ngon(int n, double r) {
  return 0.5 * n * std::sin(2.0 * kPi / n) * r * r;
}

TEST(Primitives, Box) {
  const TriangleMesh b = make_box({-1, 0, 2}, {1, 3, 2.5});
  EXPECT_EQ(b.n_triangles(), 12);
  expect_closed(b);
  expect_outward(b, {0, 1.5, 2.25});
  EXPECT_NEAR(b.enclosed_volume(), 3.0, 1e-14);
  EXPECT_NEAR(b.area(), 2 * (6 + 1 + 1.5), 1e-14);
  const TriangleMesh o = make_box({-1, 0, 2}, {1, 3, 2.5}, true);
  EXPECT_EQ(o.n_triangles(), 10);
  EXPECT_EQ(o.n_open_edges(), 4);
  EXPECT_TRUE(o.is_consistently_oriented());
  expect_outward(o, {0, 1.5, 2.25});
  for (int t = 0; t < o.n_triangles(); ++t) EXPECT_LT(o.normals[t].z, 0.5);  // no lid
  EXPECT_THROW(make_box({0, 0, 0}, {1, 0, 1}), std::invalid_argument);
}

TEST(Primitives, Cylinder) {
  for (const int n : {3, 7, 48}) {
    const double r = 0.2, z0 = -0.1, z1 = 0.4;
    const TriangleMesh c = make_cylinder(r, z0, z1, n, true);
    expect_closed(c);
    expect_outward(c, {0, 0, 0.15});
    const double v = ngon(n, r) * (z1 - z0);
    const double side = 2.0 * n * r * std::sin(kPi / n) * (z1 - z0);
    EXPECT_NEAR(c.enclosed_volume() / v, 1.0, 1e-13);
    EXPECT_NEAR(c.area() / (side + 2 * ngon(n, r)), 1.0, 1e-13);
    const TriangleMesh tube = make_cylinder(r, z0, z1, n, false);
    EXPECT_EQ(tube.n_triangles(), 2 * n);
    EXPECT_EQ(tube.n_open_edges(), 2 * n);
    EXPECT_TRUE(tube.is_consistently_oriented());
    expect_outward(tube, {0, 0, 0.15});
  }
  EXPECT_THROW(make_cylinder(0.1, 1, 0, 8, true), std::invalid_argument);
  EXPECT_THROW(make_cylinder(0.1, 0, 1, 2, true), std::invalid_argument);
}

TEST(Primitives, FrustumAndCone) {
  const int n = 24;
  const double r0 = 0.3, r1 = 0.1, z0 = 0.0, z1 = 0.5;
  const TriangleMesh f = make_frustum(r0, z0, r1, z1, n, true);
  expect_closed(f);
  expect_outward(f, {0, 0, 0.2});
  const double k = ngon(n, 1.0);
  EXPECT_NEAR(f.enclosed_volume() / (k * (z1 - z0) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0), 1.0,
              1e-13);
  // cone with its apex up and down
  const TriangleMesh up = make_frustum(r0, z0, 0.0, z1, n, true);
  expect_closed(up);
  EXPECT_EQ(up.n_triangles(), 2 * n);
  EXPECT_NEAR(up.enclosed_volume() / (k * r0 * r0 * (z1 - z0) / 3.0), 1.0, 1e-13);
  const TriangleMesh down = make_frustum(0.0, z0, r1, z1, n, true);
  expect_closed(down);
  expect_outward(down, {0, 0, 0.4});
  // open frustum: the two rims
  const TriangleMesh open = make_frustum(r0, z0, r1, z1, n, false);
  EXPECT_EQ(open.n_open_edges(), 2 * n);
  expect_outward(open, {0, 0, 0.2});
  EXPECT_THROW(make_frustum(0.0, 0.0, 0.0, 1.0, n, true), std::invalid_argument);
  EXPECT_THROW(revolve_profile({{0.1, 0.0}, {0.0, 0.5}, {0.1, 1.0}}, 8), std::invalid_argument);
}

TEST(Primitives, ExtrudedOutline) {
  // an L, clockwise: orientation is fixed by the builder
  const std::vector<Point2> l = {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};
  EXPECT_NEAR(polygon_area(l), -3.0, 1e-15);
  const TriangleMesh m = extrude_outline(l, -0.25, 0.25);
  expect_closed(m);
  EXPECT_NEAR(m.enclosed_volume(), 1.5, 1e-14);
  EXPECT_NEAR(m.area(), 2 * 3.0 + 8.0 * 0.5, 1e-14);
  // normals along +-y on the caps, in the (x, z) plane on the walls
  for (int t = 0; t < m.n_triangles(); ++t) {
    const Vec3 n = m.normals[t];
    EXPECT_TRUE(std::abs(std::abs(n.y) - 1.0) < 1e-15 || std::abs(n.y) < 1e-15);
    const Vec3 g = (m.vertex(t, 0) + m.vertex(t, 1) + m.vertex(t, 2)) / 3.0;
    if (std::abs(n.y) > 0.5) {
      EXPECT_GT(n.y * g.y, 0.0);
    }
  }
  EXPECT_THROW(extrude_outline({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, 0, 1), std::invalid_argument);
  // a bow tie is not simple
  EXPECT_THROW(extrude_outline({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sg::geometry
