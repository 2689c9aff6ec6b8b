// Hourglass (geometry/hourglass.hpp): the default slab and its revolved variant are closed and
// outward, symmetric about z = 0 with the throat at the origin, with the analytic volume and
// areas; the definition checks name the bad member; contacts inside the chamber behave.
#include "sandglass/geometry/hourglass.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "sandglass/geometry/mesh_query.hpp"

namespace sg::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Hourglass, DefaultSlab) {
  const HourglassDef def;
  EXPECT_FALSE(check_hourglass(def).has_value());
  EXPECT_NEAR(hourglass_hopper_height(def), 12e-3 / std::tan(kPi / 6), 1e-15);
  EXPECT_NEAR(hourglass_chamber_height(def), 0.5 * (73e-3 - 24e-3 / std::tan(kPi / 6)), 1e-15);
  EXPECT_EQ(hourglass_outline(def).size(), 12u);
  const TriangleMesh m = make_hourglass(def);
  EXPECT_TRUE(m.is_closed());
  EXPECT_TRUE(m.is_consistently_oriented());
  const double area = hourglass_outline_area(def);
  EXPECT_NEAR(area, std::abs(polygon_area(hourglass_outline(def))), 1e-18);
  const double rel = std::abs(m.enclosed_volume() / (area * def.thickness) - 1.0);
  std::printf("slab hourglass: %d triangles, volume relative error %.3g\n", m.n_triangles(), rel);
  EXPECT_LT(rel, 1e-9);
  // front and back walls are the outline
  double cap = 0.0;
  for (int t = 0; t < m.n_triangles(); ++t)
    if (std::abs(m.normals[t].y) > 0.5)
      cap += 0.5 * norm(cross(m.vertex(t, 1) - m.vertex(t, 0), m.vertex(t, 2) - m.vertex(t, 0)));
  EXPECT_NEAR(cap / (2 * area), 1.0, 1e-12);
  // bounds, symmetry about z = 0, throat at the origin
  const Aabb b = m.bounds();
  EXPECT_NEAR(b.lo.x, -15e-3, 1e-17);
  EXPECT_NEAR(b.hi.x, 15e-3, 1e-17);
  EXPECT_NEAR(b.lo.y, -2.5e-3, 1e-17);
  EXPECT_NEAR(b.hi.y, 2.5e-3, 1e-17);
  EXPECT_NEAR(b.lo.z, -37.5e-3, 1e-17);
  EXPECT_NEAR(b.hi.z, 37.5e-3, 1e-17);
  int n_throat = 0;
  for (const Vec3& v : m.vertices) {
    bool has_mirror = false;
    for (const Vec3& w : m.vertices) has_mirror |= norm(w - Vec3{v.x, v.y, -v.z}) < 1e-18;
    EXPECT_TRUE(has_mirror);
    if (std::abs(std::abs(v.x) - 3e-3) < 1e-18 && std::abs(std::abs(v.z) - 1e-3) < 1e-18)
      ++n_throat;
  }
  EXPECT_EQ(n_throat, 8);
  // hopper walls: 30 degrees from the vertical, normals outward (the lower right one is the roof
  // of the lower bulb: it faces up and out)
  int n_hopper = 0;
  for (int t = 0; t < m.n_triangles(); ++t) {
    const Vec3 n = m.normals[t];
    if (std::abs(n.y) > 0.5 || std::abs(n.x) < 1e-9 || std::abs(n.z) < 1e-9) continue;
    ++n_hopper;
    EXPECT_NEAR(std::abs(n.z), std::sin(kPi / 6), 1e-12);
    const Vec3 g = (m.vertex(t, 0) + m.vertex(t, 1) + m.vertex(t, 2)) / 3.0;
    EXPECT_GT(n.x * g.x, 0.0);
    EXPECT_LT(n.z * g.z, 0.0);
  }
  EXPECT_EQ(n_hopper, 8);
}

TEST(Hourglass, Axisymmetric) {
  HourglassDef def;
  def.axisymmetric = true;
  const TriangleMesh m = make_hourglass(def);
  EXPECT_TRUE(m.is_closed());
  EXPECT_TRUE(m.is_consistently_oriented());
  const double rel = std::abs(m.enclosed_volume() / hourglass_mesh_volume(def) - 1.0);
  std::printf("axisymmetric hourglass: %d triangles, volume relative error %.3g\n", m.n_triangles(),
              rel);
  EXPECT_LT(rel, 1e-9);
  // the round shape: cylinders and cone frustums
  const double R = 15e-3, r = 3e-3, hh = hourglass_hopper_height(def);
  const double hc = hourglass_chamber_height(def);
  const double round = 2 * kPi * R * R * hc + 2 * kPi * hh * (R * R + R * r + r * r) / 3 +
                       kPi * r * r * def.throat_length;
  const double k = 0.5 * 48 * std::sin(2 * kPi / 48) / kPi;
  EXPECT_NEAR(m.enclosed_volume() / round, k, 1e-12);
  EXPECT_NEAR(m.bounds().hi.z, 37.5e-3, 1e-17);
  EXPECT_NEAR(m.bounds().hi.x, 15e-3, 1e-17);
}

TEST(Hourglass, SharpThroat) {
  HourglassDef def;
  def.throat_length = 0.0;
  EXPECT_EQ(hourglass_outline(def).size(), 10u);
  const TriangleMesh m = make_hourglass(def);
  EXPECT_TRUE(m.is_closed());
  EXPECT_LT(std::abs(m.enclosed_volume() / hourglass_mesh_volume(def) - 1.0), 1e-9);
  def.axisymmetric = true;
  EXPECT_TRUE(make_hourglass(def).is_closed());
}

TEST(Hourglass, ChecksNameTheMember) {
  auto key_of = [](HourglassDef d) {
    const auto p = check_hourglass(d);
    return p ? p->key : std::string();
  };
  HourglassDef d;
  d.throat_width = 30e-3;
  EXPECT_EQ(key_of(d), "throat_width");
  try {
    make_hourglass(d);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    std::printf("message: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("throat_width"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("smaller than chamber_width"), std::string::npos);
  }
  d = {};
  d.hopper_half_angle_deg = 0.0;
  EXPECT_EQ(key_of(d), "hopper_half_angle_deg");
  d.hopper_half_angle_deg = 90.0;
  EXPECT_EQ(key_of(d), "hopper_half_angle_deg");
  d.hopper_half_angle_deg = NAN;
  EXPECT_EQ(key_of(d), "hopper_half_angle_deg");
  d = {};
  d.thickness = -1e-3;
  EXPECT_EQ(key_of(d), "thickness");
  d.axisymmetric = true;  // thickness unused
  EXPECT_EQ(key_of(d), "");
  d = {};
  d.chamber_width = 0.0;
  EXPECT_EQ(key_of(d), "chamber_width");
  d = {};
  d.throat_length = -1e-3;
  EXPECT_EQ(key_of(d), "throat_length");
  d = {};
  d.total_length = 40e-3;  // 2 hoppers of 20.8 mm and the throat do not fit
  EXPECT_EQ(key_of(d), "total_length");
  d = {};
  d.axisymmetric = true;
  d.segments = 2;
  EXPECT_EQ(key_of(d), "segments");
  d = {};
  d.throat_width = INFINITY;
  EXPECT_EQ(key_of(d), "throat_width");
}

TEST(Hourglass, ContactsInsideTheSlab) {
  const HourglassDef def;
  const TriangleMesh m = make_hourglass(def);
  const double R = 0.5e-3, d = 0.49e-3;
  // on the back wall, mid chamber: one contact, the wall's
  MeshContacts mc = sphere_mesh_contacts(m, {0.0, -2.5e-3 + d, 25e-3}, R, 0.0);
  ASSERT_EQ(mc.n, 1);
  EXPECT_NEAR(mc.item[0].delta, R - d, 1e-15);
  // in the 150 degree corner between the lower right chamber wall and its hopper: two contacts
  const double zc = 1e-3 + hourglass_hopper_height(def);
  const double co = std::cos(kPi / 6);
  // centre at distance d from both walls: on the bisector of the corner's interior angle
  const double a = d / std::tan(0.5 * (kPi - kPi / 6));  // along the chamber wall from the corner
  mc = sphere_mesh_contacts(m, {15e-3 - d, 0.0, -zc - a}, R, 0.0);
  ASSERT_EQ(mc.n, 2);
  EXPECT_NEAR(mc.item[0].delta, R - d, 1e-12);
  EXPECT_NEAR(mc.item[1].delta, R - d, 1e-12);
  EXPECT_NEAR(std::abs(dot(mc.item[0].n, mc.item[1].n)), co, 1e-9);
  // on the convex edge hopper -> throat, from inside: one contact
  mc = sphere_mesh_contacts(m, {3e-3 - 0.3e-3, 0.0, -1e-3 - 0.3e-3}, R, 0.0);
  EXPECT_EQ(mc.n, 1);
}

}  // namespace
}  // namespace sg::geometry
