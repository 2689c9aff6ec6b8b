// Analytic cylinder and cone walls (geometry/frustum.hpp): exact curved surfaces.
#include <gtest/gtest.h>

#include <cmath>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sandglass/geometry/frustum.hpp"
#include "sandglass/geometry/primitives.hpp"
#include "support/scene.hpp"

namespace sg::test {
namespace {

// Closest point on the frustum against brute force over a fine sampling of the surface.
TEST(Frustum, ClosestPointMatchesSampling) {
  const Vec3 base{0.1, -0.2, 0.3};
  const Vec3 axis = Vec3{1, 2, 2} / 3.0;
  const double r0 = 0.02, z0 = -0.01, r1 = 0.005, z1 = 0.03;
  const Vec3 ref{1, 0, 0};
  const Vec3 u = cross(axis, ref) / norm(cross(axis, ref)), v = cross(axis, u);
  for (const Vec3 c : {base + Vec3{0.03, 0.0, 0.01}, base + 0.04 * axis, base - 0.02 * axis,
                       base + Vec3{0.001, 0.002, -0.001}}) {
    const geometry::FrustumClosest q = geometry::frustum_closest(c, base, axis, r0, z0, r1, z1);
    double best = 1e300;
    for (int a = 0; a < 720; ++a)
      for (int k = 0; k <= 400; ++k) {
        const double phi = 2.0 * M_PI * a / 720.0, t = k / 400.0;
        const double r = r0 + t * (r1 - r0), z = z0 + t * (z1 - z0);
        const Vec3 s = base + z * axis + r * (std::cos(phi) * u + std::sin(phi) * v);
        best = std::min(best, norm(c - s));
      }
    // sampling resolution: 2 pi r0 / 720 and |segment| / 400, about 1.8e-4 m apart at most
    EXPECT_LE(q.dist, best + 1e-12);
    EXPECT_GE(q.dist, best - 2e-4);
    EXPECT_NEAR(norm(q.n), 1.0, 1e-14);
    EXPECT_NEAR(norm(c - q.point), q.dist, 1e-14);
  }
}

// Exact Hertz approach of an elliptical contact (Johnson, Contact Mechanics, 1985, sec. 4.2):
// relative curvatures A <= B (1/m, A + B = (1/2) sum of the principal curvatures), load F, E*.
// The eccentricity e of the contact ellipse solves B/A = (E(e)/(1 - e^2) - K(e)) / (K(e) - E(e));
// then a^3 = 3 F (K - E) / (2 pi E* e^2 A) and delta = 3 F K(e) / (2 pi E* a).
double hertz_elliptic_approach(double F, double E_star, double A, double B) {
  const auto ratio = [](double e) {
    const double K = std::comp_ellint_1(e), E = std::comp_ellint_2(e);
    return (E / (1.0 - e * e) - K) / (K - E);
  };
  double lo = 1e-6, hi = 1.0 - 1e-15;  // ratio grows from 1 with e
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ratio(mid) < B / A ? lo : hi) = mid;
  }
  const double e = 0.5 * (lo + hi);
  const double K = std::comp_ellint_1(e), E = std::comp_ellint_2(e);
  const double a = std::cbrt(3.0 * F * (K - E) / (2.0 * M_PI * E_star * e * e * A));
  return 3.0 * F * K / (2.0 * M_PI * E_star * a);
}

// A sphere inside a vertical analytic cylinder (R_w = 10 R), pressed against it by horizontal
// gravity, rests at the overlap of the Hertz contact between a sphere and a concave cylinder: an
// ellipse with relative curvatures A = (1/R - 1/R_w)/2 (across the axis) and B = 1/(2R) (along
// it). The engine takes it as circular with Johnson's equivalent radius R* = sqrt(R R'') =
// R sqrt(R_w / (R_w - R)) (integrate/step.hpp: wall_R_star); against the exact elliptical
// solution that approximation is good to 1.5e-4 here (B/A = 1.11, measured below; tolerance
// 1e-3, the size of the equivalent-radius error for B/A up to ~1.5). The flat-wall value (R* = R)
// is 1.8 % off and the 2D formula R R_w / (R_w - R) 1.7 % off: both are checked to be rejected.
// The contact normal is radial.
TEST(Frustum, SphereRestsInsideCylinder) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Sim sim;
  const int a = sim.add_material(alumina());
  sim.model.gravity = {9.81, 0, 0};
  sim.set_interactions({interaction(a, a, 0.2, 0.5)});
  const double Rc = 10e-3, R = 1e-3;
  Wall w;
  w.material = a;
  w.is_frustum = true;
  w.point = {0, 0, 0};
  w.normal = {0, 0, 1};
  w.r0 = w.r1 = Rc;
  w.z0 = -0.01;
  w.z1 = 0.01;
  sim.model.walls.push_back(w);
  sim.add_particle(a, R, {Rc - R, 0, 0});
  sim.init();
  sim.run(20000);
  const Particles& p = sim.state.particles;
  const double E_star = sim.model.pair(a, a).E_star;
  const double F = p.mass[0] * 9.81;
  const double exact = hertz_elliptic_approach(F, E_star, 0.5 * (1.0 / R - 1.0 / Rc), 0.5 / R);
  const auto circular = [&](double R_star) {
    return std::pow(F / ((4.0 / 3.0) * E_star * std::sqrt(R_star)), 2.0 / 3.0);
  };
  const double delta = R - (Rc - norm(Vec3{p.x[0].x, p.x[0].y, 0}));
  const double flat = circular(R), two_d = circular(R * Rc / (Rc - R));
  std::printf(
      "[ measured ] cylinder: overlap %.9g, exact elliptical Hertz %.9g (rel %.2g); flat "
      "R* = R %.9g (rel %.2g), R R_w/(R_w - R) %.9g (rel %.2g)\n",
      delta, exact, delta / exact - 1.0, flat, flat / exact - 1.0, two_d, two_d / exact - 1.0);
  EXPECT_NEAR(delta / exact, 1.0, 1e-3);
  EXPECT_GT(std::fabs(flat / exact - 1.0), 1e-2);
  EXPECT_GT(std::fabs(two_d / exact - 1.0), 1e-2);
  EXPECT_NEAR(p.x[0].y, 0.0, 1e-12);
  EXPECT_NEAR(p.x[0].z, 0.0, 1e-12);
}

// Outside the same cylinder (convex: A = (1/R + 1/R_w)/2), and inside a cone (hoop curvature
// cos(alpha) / r at the contact), both at rest under gravity along the surface normal: the
// overlap against the exact elliptical Hertz solution within 1e-3 (the equivalent-radius
// approximation; measured 4.6e-4 outside the 5 mm cylinder, B/A = 1.2, and 2.1e-4 in the cone).
TEST(Frustum, SphereRestsOutsideCylinderAndInsideCone) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  const double R = 1e-3;
  for (const bool is_cone : {false, true}) {
    Sim sim;
    const int a = sim.add_material(alumina());
    sim.set_interactions({interaction(a, a, 0.2, 0.5)});
    Wall w;
    w.material = a;
    w.is_frustum = true;
    w.point = {0, 0, 0};
    w.normal = {0, 0, 1};
    w.z0 = -0.01;
    w.z1 = 0.01;
    double kappa_exp = 0.0;
    Vec3 n_out;      // unit normal from the wall towards the sphere at the contact
    Vec3 x_c;        // the contact point on the surface
    if (!is_cone) {  // outside a cylinder of radius 5 mm, gravity -x pushes the sphere on it
      w.r0 = w.r1 = 5e-3;
      x_c = {5e-3, 0, 0};
      n_out = {1, 0, 0};
      kappa_exp = 1.0 / 5e-3;
    } else {  // inside a cone, radius 4 mm at z0 to 12 mm at z1: contact at z = 0, r = 8 mm
      w.r0 = 4e-3;
      w.r1 = 12e-3;
      const double alpha = std::atan2(w.r1 - w.r0, w.z1 - w.z0);  // half-angle from the axis
      x_c = {8e-3, 0, 0};
      n_out = {-std::cos(alpha), 0, std::sin(alpha)};
      kappa_exp = -std::cos(alpha) / 8e-3;
    }
    sim.model.gravity = -9.81 * n_out;
    sim.model.walls.push_back(w);
    sim.add_particle(a, R, x_c + R * n_out);
    sim.init();
    sim.run(20000);
    const Particles& p = sim.state.particles;
    const double E_star = sim.model.pair(a, a).E_star;
    const double F = p.mass[0] * 9.81;
    const double A = 0.5 * (1.0 / R + kappa_exp), B = 0.5 / R;
    const double exact = hertz_elliptic_approach(F, E_star, std::min(A, B), std::max(A, B));
    const double delta = R - dot(p.x[0] - x_c, n_out);
    std::printf("[ measured ] %s: overlap %.9g, exact elliptical Hertz %.9g (rel %.2g)\n",
                is_cone ? "inside a cone" : "outside a cylinder", delta, exact,
                delta / exact - 1.0);
    EXPECT_NEAR(delta / exact, 1.0, 1e-3) << (is_cone ? "cone" : "cylinder");
  }
}

// A 48-segment triangulated cylinder against the analytic one, in runs. The facets are chords of
// the circle: a facet's middle sits inside it by the sag Rc (1 - cos(pi/48)) = 21.4 um, its edges
// lie on it, so a sphere against the mesh has its centre between 0 and sag closer to the axis
// than against the analytic wall (plus the difference of the two overlaps, < 0.1 um: the flat
// facet has R* = R, the concave cylinder R* = R sqrt(Rc / (Rc - R))). Both scenes: Rc = 10 mm, R =
// 1 mm, axis z, gravity in the x-y plane, alumina, one thread.
struct Drum {
  Sim sim;
  int a = -1;
  Drum(bool is_mesh, Vec3 g, double e, double mu, Vec3 x0) {
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    a = sim.add_material(alumina());
    sim.model.gravity = g;
    sim.set_interactions({interaction(a, a, e, mu)});
    Wall w;
    w.material = a;
    w.point = {0, 0, 0};
    w.normal = {0, 0, 1};
    if (is_mesh) {
      sim.model.meshes.push_back(geometry::make_cylinder(kRc, -0.01, 0.01, kSegments, false));
      w.mesh = 0;
    } else {
      w.is_frustum = true;
      w.r0 = w.r1 = kRc;
      w.z0 = -0.01;
      w.z1 = 0.01;
    }
    sim.model.walls.push_back(w);
    sim.add_particle(a, kRs, x0);
    sim.init();
  }
  static constexpr double kRc = 10e-3, kRs = 1e-3;
  static constexpr int kSegments = 48;
  double radial() const {
    const Vec3 x = sim.state.particles.x[0];
    return std::hypot(x.x, x.y);
  }
};

// (a) At rest, pressed by gravity against the middle of a facet (gravity at pi/48, between the
// vertices at 0 and 2 pi/48): the centre sits exactly the sag plus the overlap difference closer
// to the axis, each overlap being its Hertz value (flat R* = R on the facet, concave
// R sqrt(R_c / (R_c - R)) on the cylinder). Tolerance 1e-9 R (settled states are exact to
// rounding), and the difference stays within the sag bound [0, sag + overlap difference].
TEST(Frustum, FacetSagOfTriangulatedCylinderAtRest) {
  const double phi = M_PI / Drum::kSegments;
  const Vec3 g = 9.81 * Vec3{std::cos(phi), std::sin(phi), 0};
  const double sag = Drum::kRc * (1.0 - std::cos(phi));
  const Vec3 x0 = (Drum::kRc - Drum::kRs - sag) * Vec3{std::cos(phi), std::sin(phi), 0};
  Drum mesh(true, g, 0.2, 0.5, x0), cyl(false, g, 0.2, 0.5, x0);
  mesh.sim.run(20000);
  cyl.sim.run(20000);
  const double m = mesh.sim.state.particles.mass[0];
  const double E_star = mesh.sim.model.pair(mesh.a, mesh.a).E_star;
  const auto hertz = [&](double R_star) {
    return std::pow(m * 9.81 / ((4.0 / 3.0) * E_star * std::sqrt(R_star)), 2.0 / 3.0);
  };
  const double R = Drum::kRs, Rc = Drum::kRc;
  const double d_flat = hertz(R), d_curved = hertz(R * std::sqrt(Rc / (Rc - R)));
  const double diff = cyl.radial() - mesh.radial();
  const double expected = sag + d_curved - d_flat;
  std::printf(
      "[ measured ] facet sag at rest: r_cyl - r_mesh = %.9g m, sag %.9g m, expected "
      "%.9g m (overlaps %.4g flat, %.4g curved)\n",
      diff, sag, expected, d_flat, d_curved);
  EXPECT_NEAR(diff, expected, 1e-9 * R);
  EXPECT_GE(diff, 0.0);
  EXPECT_LE(diff, sag + std::fabs(d_curved - d_flat));
  // both on the line of gravity
  const Vec3 xm = mesh.sim.state.particles.x[0], xc = cyl.sim.state.particles.x[0];
  EXPECT_NEAR(std::atan2(xm.y, xm.x), phi, 1e-9);
  EXPECT_NEAR(std::atan2(xc.y, xc.x), phi, 1e-9);
}

// (b) Rolling around the inside: released at rest 40 degrees from the bottom (gravity -x), with
// friction mu = 0.5 and e = 0.5, the sphere rolls down across the facets and up the other side,
// a pendulum of length Rc - R. On the analytic cylinder nothing dissipates but the tangential
// dashpot of a rolling contact (no slip), so it turns at the mirror angle (within 1e-3 rad). On
// the mesh each concave crease turns the path by 2 pi / 48 and the next facet is met at a normal
// speed of up to v sin(2 pi / 48), so each crease may cost at most that normal kinetic energy.
// Checked:
//   - at every step the mesh sphere touches the mesh, its centre is within the facet band: its
//     distance from the axis in [Rc - sag - R, Rc - R] up to the overlap (tolerance 0.1 um, 100 x
//     the overlaps), i.e. within the sag of the analytic sphere's;
//   - it crosses at least 8 creases on the way;
//   - the far turning point: not higher than the analytic one plus the sag (no energy gain), and
//     not lower than it by more than the sag plus the crease losses (sum over the creases of
//     (v sin(2 pi / 48))^2 / (2 g), v the speed at the crossing).
TEST(Frustum, FacetSagOfTriangulatedCylinderRolling) {
  const double th0 = 40.0 * M_PI / 180.0, g = 9.81;
  const double R = Drum::kRs, Rc = Drum::kRc;
  const double dphi = 2.0 * M_PI / Drum::kSegments;
  const double sag = Rc * (1.0 - std::cos(M_PI / Drum::kSegments));
  // start below the bottom (-x) by th0 on the -y side; the mesh sphere on the facet there, at the
  // distance the facet has (both start touching, without an impact)
  const Vec3 e0{-std::cos(th0), -std::sin(th0), 0};
  double phi0 = std::atan2(e0.y, e0.x);
  if (phi0 < 0.0) phi0 += 2.0 * M_PI;
  const double mid = (std::floor(phi0 / dphi) + 0.5) * dphi;
  const double facet_dist = Rc * std::cos(M_PI / Drum::kSegments) / std::cos(phi0 - mid);
  Drum mesh(true, {-g, 0, 0}, 0.5, 0.5, (facet_dist - R) * e0);
  Drum cyl(false, {-g, 0, 0}, 0.5, 0.5, (Rc - R) * e0);
  struct Turn {
    double x = 0.0, y = 0.0;
    bool done = false;
  };
  const auto run_to_turn = [&](Drum& d, auto&& each) {
    Turn t;
    double y_prev = d.sim.state.particles.x[0].y;
    for (int k = 0; k < 400000; ++k) {
      d.sim.run(1);
      const Vec3 x = d.sim.state.particles.x[0];
      each(x);
      if (k > 10 && x.y < y_prev) {  // the far turning point: y stops growing
        t = {x.x, x.y, true};
        break;
      }
      y_prev = x.y;
    }
    return t;
  };
  double lo = 1e300, hi = -1e300, loss = 0.0;
  int n_creases = 0, facet_prev = -1;
  const Turn tm = run_to_turn(mesh, [&](Vec3 x) {
    double ph = std::atan2(x.y, x.x);
    if (ph < 0.0) ph += 2.0 * M_PI;
    const int facet = static_cast<int>(std::floor(ph / dphi));
    if (facet_prev >= 0 && facet != facet_prev) {
      ++n_creases;
      const double v = norm(mesh.sim.state.particles.v[0]);
      loss += std::pow(v * std::sin(dphi), 2) / (2.0 * g);
    }
    facet_prev = facet;
    if (mesh.sim.state.contacts.size() > 0 && mesh.sim.state.contacts.delta[0] > 0.0) {
      lo = std::min(lo, mesh.radial());
      hi = std::max(hi, mesh.radial());
    }
  });
  const Turn tc = run_to_turn(cyl, [](Vec3) {});
  ASSERT_TRUE(tm.done && tc.done);
  const double tol = 1e-7;
  std::printf(
      "[ measured ] facet sag rolling: mesh centre at [%.7g, %.7g] m from the axis (band "
      "[%.7g, %.7g]), %d creases; turn x %.7g (mesh) %.7g (cyl), lower by %.3g m (sag "
      "%.3g m + crease bound %.3g m); cyl turn angle %.6f rad (start %.6f)\n",
      lo, hi, Rc - sag - R, Rc - R, n_creases, tm.x, tc.x, tc.x - tm.x, sag, loss,
      std::atan2(tc.y, -tc.x), th0);
  EXPECT_GE(n_creases, 8);
  EXPECT_GE(lo, Rc - sag - R - tol);
  EXPECT_LE(hi, Rc - R + tol);
  // the centre's height above the bottom is x + Rc - R: a lower turning point has a smaller x
  EXPECT_LE(tm.x, tc.x + sag);
  EXPECT_GE(tm.x, tc.x - sag - loss);
  EXPECT_NEAR(std::atan2(tc.y, -tc.x), th0, 1e-3);
}

// (c) A frictional sphere co-rotating in a spinning analytic drum whose axis is tilted 30 degrees
// from z (axis a = (sin 30, 0, cos 30)), gravity -g a along it: R_w = 10 mm, Omega = 100 rad/s
// (centripetal 90 m/s^2), mu = 0.5, Type C rolling mu_r = 0.3. The rigid co-rotation is an exact
// state: the wall presses with N = m Omega^2 rho, the tangential spring holds F_t = m g along a,
// the rolling spring holds its torque r F_t about the hoop direction (below the cap
// mu_r R N), and both springs, their normal and the hoop direction turn with the drum at Omega
// (1.5e-3 rad a step). Started co-rotating at the static overlap, after 3 turns of settling the
// sphere must stay where it is in the drum for 2 more turns: no sliding; axial drift below
// 1e-8 m; hoop drift below 1e-7 m (velocity Verlet's phase error on the circle, (Omega dt)^2 / 24
// per radian, is 1.1e-8 m over the 4 pi rad of the window, taken up by the tangential spring);
// |F_t| = m g within 1e-6 (static); the spin's tangential part Omega a within 1e-6 Omega. (The
// spin about the contact normal, a twist, is free: the model has no torsional resistance, so the
// twist left by the start-up transient, 0.08 rad/s, stays; it is printed, not asserted.)
TEST(Frustum, SphereCoRotatesInTiltedSpinningDrum) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  const double g = 9.81, Om = 100.0, Rw = 10e-3, R = 1e-3;
  const Vec3 ax{std::sin(M_PI / 6.0), 0.0, std::cos(M_PI / 6.0)};
  const Vec3 e1{std::cos(M_PI / 6.0), 0.0, -std::sin(M_PI / 6.0)};  // perpendicular to ax
  Sim sim;
  const int a = sim.add_material(alumina());
  sim.model.gravity = -g * ax;
  InteractionDef d = interaction(a, a, 0.5, 0.5);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.3;
  sim.set_interactions({d});
  Wall w;
  w.material = a;
  w.is_frustum = true;
  w.point = {0, 0, 0};
  w.normal = ax;
  w.r0 = w.r1 = Rw;
  w.z0 = -0.01;
  w.z1 = 0.01;
  w.motion = motion::make_schedule(
      {motion::Segment::spin(0.0, 1e9, ax, {0, 0, 0}, Om, motion::Frame::world)});
  sim.model.walls.push_back(w);
  const double m = 4.0 / 3.0 * M_PI * R * R * R * alumina().density;
  const double E_star = sim.model.pair(a, a).E_star;
  const double R_star = R * std::sqrt(Rw / (Rw - R));
  double delta = 0.0;
  for (int it = 0; it < 50; ++it)  // N = m Omega^2 rho with rho = Rw - R + delta
    delta = std::pow(m * Om * Om * (Rw - R + delta) / ((4.0 / 3.0) * E_star * std::sqrt(R_star)),
                     2.0 / 3.0);
  const Vec3 x0 = (Rw - R + delta) * e1;
  sim.add_particle(a, R, x0, Om * cross(ax, x0), Om * ax);
  sim.init();
  const double T = 2.0 * M_PI / Om;
  while (sim.state.time < 3.0 * T) sim.run(1);
  const Particles& p = sim.state.particles;
  // position in the drum's frame: axial coordinate and the angle behind Omega t
  const auto axial = [&] { return dot(p.x[0], ax); };
  const auto lag = [&] {
    const Vec3 r = p.x[0] - axial() * ax;
    const double phi = std::atan2(dot(cross(e1, r), ax), dot(e1, r));
    return std::remainder(phi - Om * sim.state.time, 2.0 * M_PI) * norm(r);
  };
  const double z_ref = axial(), s_ref = lag();
  double dz = 0.0, ds = 0.0, dF = 0.0, dw = 0.0;
  int sliding = 0;
  while (sim.state.time < 5.0 * T) {
    sim.run(1);
    dz = std::max(dz, std::fabs(axial() - z_ref));
    ds = std::max(ds, std::fabs(lag() - s_ref));
    dF = std::max(dF, std::fabs(sim.state.contacts.F_t[0] / (m * g) - 1.0));
    {
      const Vec3 r = p.x[0] - axial() * ax, n = r / norm(r), dwv = p.w[0] - Om * ax;
      dw = std::max(dw, norm(dwv - dot(dwv, n) * n) / Om);
    }
    sliding += sim.state.contacts.history[0].is_sliding;
  }
  {
    const Vec3 r = p.x[0] - axial() * ax, n = -r / norm(r), dwv = p.w[0] - Om * ax;
    std::printf(
        "[ measured ] tilted drum: spin error at the end along a %.3g, n %.3g, hoop %.3g "
        "rad/s\n",
        dot(dwv, ax), dot(dwv, n), dot(dwv, cross(n, ax)));
  }
  std::printf(
      "[ measured ] tilted drum: axial drift %.2g m, hoop drift %.2g m, |F_t| / m g - 1 "
      "up to %.2g, spin error %.2g, sliding steps %d\n",
      dz, ds, dF, dw, sliding);
  EXPECT_EQ(sliding, 0);
  EXPECT_LT(dz, 1e-8);
  EXPECT_LT(ds, 1e-7);
  EXPECT_LT(dF, 1e-6);
  EXPECT_LT(dw, 1e-6);
}

}  // namespace
}  // namespace sg::test
