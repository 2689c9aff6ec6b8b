// Periodic boundaries (domain.periodic, model/periodic.hpp): wrapped positions, minimum-image
// contacts, a neighbour search with wrapped cells, contact history kept across the wrap.
//  (a) the same gas unrolled: a periodic box of N spheres against the same spheres replicated
//      three times in a box three periods long (also periodic): every copy follows the small
//      box's trajectories (an exact construction: the big system is the small one repeated);
//  (b) a sliding adhesive pair crossing a periodic corner keeps its tangential and rolling
//      springs: the same as the same pair in unbounded space;
//  (c) total momentum of a fully periodic box without gravity is conserved to round-off;
//  and a period shorter than three neighbour cells is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sandglass/core/error.hpp"
#include "support/scene.hpp"

namespace sg::test {
namespace {

// Alumina spheres with friction, Type C rolling and constant adhesion (earth g), no gravity.
void gas_model(Sim& sim, double restitution = 0.5, double adhesion_fraction = 0.5) {
  const int mat = sim.add_material(alumina());
  sim.model.gravity = {0, 0, 0};
  InteractionDef d = interaction(mat, mat, restitution, 0.5);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.1;
  d.adhesion = contact::AdhesionModel::constant;
  d.adhesion_params.f_adh = adhesion_fraction;
  d.adhesion_distance = 1e-5;
  d.adhesion_gravity_earth = true;
  sim.set_interactions({d});
}

void make_periodic(Sim& sim, Vec3 lo, Vec3 hi, bool x, bool y, bool z) {
  sim.model.has_domain = true;
  sim.model.domain_min = lo;
  sim.model.domain_max = hi;
  set_periodic(sim.model, x, y, z);
}

constexpr double kPitch = 1.8e-3;  // lattice pitch (m)
constexpr int kCells = 5;          // 5 x 5 x 5 spheres per period
constexpr double kL = kCells * kPitch;

// A dense gas in a fully periodic cube of side kL (copies = 1), or the same spheres repeated
// along x in a box copies * kL long. Radii 0.80 to 0.88 mm on a jittered lattice, velocities up
// to 0.5 m/s, spins up to 300 rad/s: contacts form at once, many across the faces.
void gas(Sim& sim, int copies) {
  gas_model(sim);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  struct P {
    double r;
    Vec3 x, v, w;
  };
  std::vector<P> ps;
  for (int k = 0; k < kCells; ++k)
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) {
        P p;
        p.r = 0.84e-3 + 0.04e-3 * u(rng);
        // the first layer on each face straddles it (wrapped at the start)
        p.x = {i * kPitch + 0.03e-3 * u(rng), j * kPitch + 0.03e-3 * u(rng),
               k * kPitch + 0.03e-3 * u(rng)};
        p.v = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
        p.w = {300.0 * u(rng), 300.0 * u(rng), 300.0 * u(rng)};
        ps.push_back(p);
      }
  for (int c = 0; c < copies; ++c)
    for (const P& p : ps) sim.add_particle(0, p.r, p.x + Vec3{c * kL, 0, 0}, p.v, p.w);
  make_periodic(sim, {0, 0, 0}, {copies * kL, kL, kL}, true, true, true);
  sim.dt_override = 2e-6;
  sim.model.skin = 0.3e-3;
}

// Touching contacts whose centres are more than half a period apart along some axis (so they
// touch through the faces), and the sum of their tangential spring lengths.
struct Across {
  int n_across = 0;
  int n_touching = 0;
  double xi_sum = 0.0;
};
Across across(const Sim& sim) {
  Across a;
  const Contacts& c = sim.state.contacts;
  const Vec3 L = sim.model.domain_max - sim.model.domain_min;
  for (size_t k = 0; k < c.size(); ++k) {
    if (c.j[k] < 0 || c.delta[k] <= 0.0) continue;
    ++a.n_touching;
    a.xi_sum += norm(c.history[k].xi);
    const Vec3 d = sim.state.particles.x[c.i[k]] - sim.state.particles.x[c.j[k]];
    if (std::fabs(d.x) > 0.5 * L.x || std::fabs(d.y) > 0.5 * L.y || std::fabs(d.z) > 0.5 * L.z)
      ++a.n_across;
  }
  return a;
}

// (a) 400 steps (0.8 ms): up to 70 of the 125 spheres touching, 22 contacts through a face, 40
// wraps; the three copies of every sphere stay within 1e-12 m, 1e-9 m/s and 1e-6 rad/s of the
// small box's sphere, and the summed spring lengths within 1e-8 relative (measured 7e-16 m,
// 3e-12 m/s, 5e-9 rad/s of spins up to 300 rad/s, 4e-10: round-off only, from the positions
// x + c L, grown by the collisions of the gas).
TEST(Periodic, UnrolledBoxMatchesThreeCopies) {
  Sim small, big;
  gas(small, 1);
  gas(big, 3);
  small.init();
  big.init();
  const int n = static_cast<int>(small.state.particles.size());
  ASSERT_EQ(big.state.particles.size(), 3u * static_cast<size_t>(n));
  int wraps = 0, max_across = 0, max_touching = 0;
  double worst_x = 0.0, worst_v = 0.0, worst_w = 0.0, worst_xi = 0.0;
  const PeriodicBox& box = small.model.periodic;
  std::vector<Vec3> before = small.state.particles.x;
  for (int s = 0; s < 400; ++s) {
    small.run(1);
    big.run(1);
    for (int q = 0; q < n; ++q) {
      const Vec3 d = small.state.particles.x[q] - before[q];
      wraps += std::fabs(d.x) > 0.5 * kL || std::fabs(d.y) > 0.5 * kL || std::fabs(d.z) > 0.5 * kL;
    }
    before = small.state.particles.x;
    const Across a = across(small), b = across(big);
    max_across = std::max(max_across, a.n_across);
    max_touching = std::max(max_touching, a.n_touching);
    ASSERT_EQ(b.n_touching, 3 * a.n_touching) << "step " << s;
    worst_xi = std::max(worst_xi, std::fabs(b.xi_sum - 3.0 * a.xi_sum) / (a.xi_sum + 1e-300));
  }
  for (int c = 0; c < 3; ++c)
    for (int q = 0; q < n; ++q) {
      const int Q = c * n + q;
      worst_x = std::max(
          worst_x, norm(min_image(box, big.state.particles.x[Q] - small.state.particles.x[q])));
      worst_v = std::max(worst_v, norm(big.state.particles.v[Q] - small.state.particles.v[q]));
      worst_w = std::max(worst_w, norm(big.state.particles.w[Q] - small.state.particles.w[q]));
    }
  std::printf(
      "[ measured ] %d wraps, up to %d touching contacts, %d through a face; copies "
      "differ by <= %.3g m, %.3g m/s, %.3g rad/s; spring sums by %.3g relative\n",
      wraps, max_touching, max_across, worst_x, worst_v, worst_w, worst_xi);
  EXPECT_GT(wraps, 20);
  EXPECT_GT(max_touching, 50);
  EXPECT_GT(max_across, 15);
  EXPECT_LT(worst_x, 1e-12);
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_LT(worst_w, 1e-6);  // spins up to 300 rad/s
  EXPECT_LT(worst_xi, 1e-8);
}

// (b) Two adhesive spheres touching along x, spinning the same way about z at 200 and 100 rad/s
// (so their contact slides and their rolling spring loads), drifting at (0.8, 0.5, 0) m/s at a
// corner of a box periodic in x and y: one particle starts through the x face, the other crosses
// it, both cross the y face, each wrap with the contact sliding and its spring near its largest
// (2.4 um). Against the same pair in unbounded space (no periodic axis: the shifted copy that
// never crosses) over 400 steps: the same sliding state at every step, the tangential and
// rolling springs within 1e-9 of their largest (measured 7e-13 and 9e-13), the positions within
// 1e-15 m up to whole periods (measured 3e-17 m).
TEST(Periodic, SlidingContactKeepsItsSpringAcrossTheFace) {
  const auto pair = [](Sim& sim, bool periodic) {
    gas_model(sim, 0.1, 20.0);  // strongly damped and adhesive: the pair stays pressed
    const double R = 1e-3, d = 2.0 * R - 2e-6;  // 2 um overlap
    // particle 1 starts beyond the x face (wrapped at the start); particle 0 crosses the x face
    // after ~15 steps, both cross the y face after ~12, while the contact still slides
    const Vec3 c{10.879e-3, 9.94e-3, 5e-3};
    sim.add_particle(0, R, c - Vec3{0.5 * d, 0, 0}, {0.8, 0.5, 0}, {0, 0, 200});
    sim.add_particle(0, R, c + Vec3{0.5 * d, 0, 0}, {0.8, 0.5, 0}, {0, 0, 100});
    if (periodic) make_periodic(sim, {0, 0, 0}, {10e-3, 10e-3, 10e-3}, true, true, false);
    sim.dt_override = 1e-5;
  };
  Sim per, ref;
  pair(per, true);
  pair(ref, false);
  per.init();
  ref.init();
  int straddling = 0, sliding = 0;
  double d_xi = 0.0, d_m = 0.0, xi_max = 0.0, m_max = 0.0, worst_x = 0.0;
  double xi_at_wrap = 1e300;  // smallest spring at a step where a particle wrapped
  int wraps = 0, sliding_at_wrap = 0;
  for (int s = 0; s < 400; ++s) {
    const Vec3 x0 = per.state.particles.x[0], x1 = per.state.particles.x[1];
    per.run(1);
    ref.run(1);
    ASSERT_EQ(per.state.contacts.size(), 1u);
    ASSERT_EQ(ref.state.contacts.size(), 1u);
    const contact::ContactHistory& a = per.state.contacts.history[0];
    const contact::ContactHistory& b = ref.state.contacts.history[0];
    ASSERT_TRUE(per.state.contacts.is_active[0]) << "step " << s;
    ASSERT_EQ(a.is_sliding, b.is_sliding) << "step " << s;
    sliding += a.is_sliding;
    xi_max = std::max(xi_max, norm(b.xi));
    m_max = std::max(m_max, norm(b.m_roll));
    d_xi = std::max(d_xi, norm(a.xi - b.xi));
    d_m = std::max(d_m, norm(a.m_roll - b.m_roll));
    const Vec3 d = per.state.particles.x[0] - per.state.particles.x[1];
    if ((std::fabs(d.x) > 5e-3 || std::fabs(d.y) > 5e-3) && per.state.contacts.delta[0] > 0.0)
      ++straddling;
    const Vec3 j0 = per.state.particles.x[0] - x0, j1 = per.state.particles.x[1] - x1;
    const int w = (std::fabs(j0.x) > 5e-3) + (std::fabs(j0.y) > 5e-3) + (std::fabs(j1.x) > 5e-3) +
                  (std::fabs(j1.y) > 5e-3);
    if (w > 0) {
      wraps += w;
      xi_at_wrap = std::min(xi_at_wrap, norm(a.xi));
      sliding_at_wrap += a.is_sliding;
    }
    for (int q = 0; q < 2; ++q)
      worst_x = std::max(
          worst_x,
          norm(min_image(per.model.periodic, per.state.particles.x[q] - ref.state.particles.x[q])));
  }
  std::printf(
      "[ measured ] %d steps touching across a face, %d wraps (|xi| >= %.3g m, %d sliding, "
      "at them), %d sliding; "
      "springs differ by <= %.3g of the largest |xi| (%.3g m), rolling by %.3g of "
      "%.3g N m; positions by %.3g m\n",
      straddling, wraps, xi_at_wrap, sliding_at_wrap, sliding, d_xi / xi_max, xi_max, d_m / m_max,
      m_max, worst_x);
  EXPECT_GT(straddling, 10);
  EXPECT_GT(sliding, 20);
  EXPECT_EQ(wraps, 3);  // particle 0 through the x and the y face, particle 1 through y
  EXPECT_GT(xi_at_wrap, 0.1 * xi_max);  // a loaded spring went through the faces
  EXPECT_GT(sliding_at_wrap, 0);
  EXPECT_GT(m_max, 0.0);
  EXPECT_LT(d_xi, 1e-9 * xi_max);
  EXPECT_LT(d_m, 1e-9 * m_max);
  EXPECT_LT(worst_x, 1e-15);
  // both particles did cross: their wrapped positions are back near the low corner
  EXPECT_LT(per.state.particles.x[0].x, 5e-3);
  EXPECT_LT(per.state.particles.x[0].y, 5e-3);
}

// (c) The gas of (a) in its fully periodic cube, 400 steps: every contact force acts on both
// partners with opposite signs and there is no wall and no gravity, so the total momentum
// stays at its start to round-off: within 1e-13 of sum m |v| (measured ~1e-17).
TEST(Periodic, MomentumConservedInFullyPeriodicBox) {
  Sim sim;
  gas(sim, 1);
  sim.init();
  const auto momentum = [&](double& scale) {
    Vec3 P{};
    scale = 0.0;
    const Particles& p = sim.state.particles;
    for (size_t q = 0; q < p.size(); ++q) {
      P += p.mass[q] * p.v[q];
      scale += p.mass[q] * norm(p.v[q]);
    }
    return P;
  };
  double scale0 = 0.0, scale = 0.0;
  const Vec3 P0 = momentum(scale0);
  sim.run(400);
  const Vec3 P = momentum(scale);
  const double err = norm(P - P0) / scale0;
  std::printf(
      "[ measured ] |P - P0| / sum m|v| = %.3g (P0 = %.3g kg m/s, sum m|v| from %.3g "
      "to %.3g)\n",
      err, norm(P0), scale0, scale);
  EXPECT_GT(norm(P0), 1e-3 * scale0);  // a moving centre of mass
  EXPECT_LT(scale, 0.95 * scale0);     // collisions took energy: the contacts did act
  EXPECT_LT(err, 1e-13);
}

// Gravity along a periodic axis (a chute): a sphere falling freely along x wraps through the
// faces about 20 times in 0.2 s; each wrap's jump of -m g.x is booked as external work, so the
// energy balance stays closed to round-off (1e-10 of the kinetic energy gained; measured 1.6e-12,
// the rounding of 40,000 kicks; unbooked, the wraps would leave 20 m g L, the whole kinetic
// energy), and the kinetic energy is that of the unwrapped fall, m g^2 t^2 / 2.
TEST(Periodic, WrapsAlongGravityKeepTheEnergyBalance) {
  Sim sim;
  gas_model(sim);
  sim.model.gravity = {9.81, 0, 0};
  sim.add_particle(0, 1e-3, {5e-3, 5e-3, 5e-3});
  make_periodic(sim, {0, 0, 0}, {10e-3, 10e-3, 10e-3}, true, false, false);
  sim.dt_override = 1e-5;
  sim.init();
  int wraps = 0;
  double x_before = sim.state.particles.x[0].x;
  for (int s = 0; s < 20000; ++s) {
    sim.run(1);
    wraps += sim.state.particles.x[0].x < x_before;
    x_before = sim.state.particles.x[0].x;
  }
  const double t = sim.state.time, m = sim.state.particles.mass[0];
  const double ke = 0.5 * m * norm2(sim.state.particles.v[0]);
  const double ke_exact = 0.5 * m * 9.81 * 9.81 * t * t;
  const double balance = energy_balance(sim.model, sim.state);
  std::printf("[ measured ] %d wraps; balance %.3g J of kinetic %.6g J (exact %.6g J)\n", wraps,
              balance, ke, ke_exact);
  EXPECT_GT(wraps, 10);
  EXPECT_LT(std::fabs(balance), 1e-10 * ke);
  EXPECT_NEAR(ke, ke_exact, 1e-9 * ke_exact);
  EXPECT_GE(sim.state.particles.x[0].x, 0.0);
  EXPECT_LT(sim.state.particles.x[0].x, 10e-3);
}

// A period shorter than kMinPeriodCells neighbour cells (edge 2 R_max + skin here) is refused
// at the first neighbour build with a RunError naming the axis and the length needed.
TEST(Periodic, PeriodBelowThreeCellsRefused) {
  Sim sim;
  gas_model(sim);
  sim.add_particle(0, 1e-3, {1e-3, 1e-3, 1e-3});
  sim.model.skin = 0.4e-3;  // cell edge 2.4 mm: 3 cells need 7.2 mm
  make_periodic(sim, {0, 0, 0}, {20e-3, 7.1e-3, 20e-3}, true, true, false);
  try {
    sim.init();
    ADD_FAILURE() << "a 7.1 mm period with 2.4 mm cells was accepted";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("along y"), std::string::npos) << m;
    EXPECT_NE(m.find("0.0072"), std::string::npos) << m;
  }
  Sim ok;
  gas_model(ok);
  ok.add_particle(0, 1e-3, {1e-3, 1e-3, 1e-3});
  ok.model.skin = 0.4e-3;
  make_periodic(ok, {0, 0, 0}, {20e-3, 7.3e-3, 20e-3}, true, true, false);
  EXPECT_NO_THROW(ok.init());
}

}  // namespace
}  // namespace sg::test
