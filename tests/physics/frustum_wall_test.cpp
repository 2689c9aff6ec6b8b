// Analytic cylinder and cone walls (geometry/frustum.hpp): exact curved surfaces.
#include <gtest/gtest.h>

#include <cmath>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sandglass/geometry/frustum.hpp"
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

// A sphere inside a vertical analytic cylinder, pressed against it by horizontal gravity, rests
// at the Hertz overlap of a flat wall ((4/3) E* sqrt(R) delta^1.5 = m g: the engine treats every
// wall contact as sphere-on-flat, R* = R, which is what a faceted mesh would give too) and its
// contact normal is radial. Tolerance 1e-9 on the overlap (the settled state is exact to rounding).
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
  const double delta_eq = std::pow(p.mass[0] * 9.81 / ((4.0 / 3.0) * E_star * std::sqrt(R)), 2.0 / 3.0);
  const double delta = R - (Rc - norm(Vec3{p.x[0].x, p.x[0].y, 0}));
  std::printf("[ measured ] cylinder: overlap %.9g, expected %.9g (rel %.2g)\n", delta, delta_eq,
              delta / delta_eq - 1.0);
  EXPECT_NEAR(delta / delta_eq, 1.0, 1e-9);
  EXPECT_NEAR(p.x[0].y, 0.0, 1e-12);
  EXPECT_NEAR(p.x[0].z, 0.0, 1e-12);
}

// A 48-segment triangulated cylinder gives a different overlap (the facet sits inside the true
// circle by up to Rc (1 - cos(pi/48))), while the analytic wall is exact: the two agree only to
// the facet sag, which is why the analytic one is the default.
TEST(Frustum, FacetSagOfTriangulatedCylinder) {
  const double Rc = 10e-3;
  const double sag = Rc * (1.0 - std::cos(M_PI / 48.0));
  EXPECT_GT(sag, 2e-5);  // 21 um: larger than the overlaps of the test above (~1 um)
  const geometry::FrustumClosest q =
      geometry::frustum_closest({Rc - 1e-3, 0, 0}, {}, {0, 0, 1}, Rc, -1, Rc, 1);
  EXPECT_NEAR(q.dist, 1e-3, 1e-15);
}

}  // namespace
}  // namespace sg::test
