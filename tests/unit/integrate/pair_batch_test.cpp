// The vectorised pair and plane-wall batches (integrate/pair_batch.hpp) against the contact law
// evaluated one contact at a time (contact::evaluate_contact, as the wall contacts use it), for
// every rolling and adhesion model, batches of 1 to kLanes contacts (the padded lanes), touching
// contacts that stick and slide, rolling springs below and at their cap, and gaps within the
// adhesion reach. The build contracts no multiply-add (-ffp-contract=off), so every result must be
// bit-identical, whatever vector width the CPU gives the batch.
#include "sandglass/integrate/pair_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace sg {
namespace {

using contact::AdhesionModel;
using contact::RollingModel;

void expect_same(double got, double want, const char* what, int m) {
  EXPECT_EQ(got, want) << what << " of pair " << m;
}
void expect_same(Vec3 got, Vec3 want, const char* what, int m) {
  expect_same(got.x, want.x, what, m);
  expect_same(got.y, want.y, what, m);
  expect_same(got.z, want.z, what, m);
}

contact::PairParams params(RollingModel rolling, AdhesionModel adhesion) {
  contact::PairParams p;
  p.E_star = 1.1e7;
  p.G_star = 4.2e6;
  p.gamma_n = 0.29;
  p.gamma_t = 0.29;
  p.mu_s = 0.34;
  p.mu_d = 0.30;
  p.rolling = rolling;
  p.mu_r = 0.13;
  p.eta_r = 0.3;
  p.adhesion = adhesion;
  p.f_adh = 2.0;
  p.delta_adh = 1e-8;
  p.g_adh = 9.81;
  p.a_adh = 3e-6;
  p.b_adh = 1e-7;
  p.m_ref_adh = 1e-5;
  p.f_hist = 2.0;
  p.kappa_hist = 0.02;  // the memory term at 1 % of R: ~1e-3 N, beside the Hertz force
  p.p_hist = 1.0;
  return p;
}

// What a batch saw: enough of each outcome for the comparison to mean something.
struct Seen {
  int gap = 0, sticking = 0, sliding = 0, rolling_capped = 0;
};

// What the batches leave: the energy terms, the worst overlap, the sums on the particles.
struct Batched {
  EnergyTerms e;
  WorstOverlap worst;
  BlockSums sums;
};

// The inputs beside positions and velocities, the same for both kernels: predicted velocities
// near v and w, and histories from far below to far above what the caps allow; the result arrays
// sized. Returns the histories as they were.
auto randomise_inputs(State& s, Workspace& ws, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const auto unit = [&] {
    Vec3 d{u(rng), u(rng), u(rng)};
    return (1.0 / norm(d)) * d;
  };
  const int n_p = static_cast<int>(s.particles.size());
  ws.v_eval.resize(n_p);
  ws.w_eval.resize(n_p);
  for (int q = 0; q < n_p; ++q) {
    ws.v_eval[q] = s.particles.v[q] + Vec3{1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng)};
    ws.w_eval[q] = s.particles.w[q] + Vec3{1e-2 * u(rng), 1e-2 * u(rng), 1e-2 * u(rng)};
  }
  const int n_c = static_cast<int>(s.contacts.size());
  for (int m = 0; m < n_c; ++m) {
    s.contacts.mesh_set[m] = -1;
    contact::ContactHistory& h = s.contacts.history[m];
    h.xi = (1e-7 * std::pow(10.0, 2.0 * u01(rng))) * unit();
    h.m_roll = (1e-8 * std::pow(10.0, 2.5 * u01(rng))) * unit();
    h.is_sliding = m % 2;
    h.e_spring = 1e-9 * u01(rng);
    // below and above the overlaps of the scene (up to 1 % of R)
    h.delta_max = static_cast<float>(2e-5 * u01(rng));
  }
  // a slot for each wall entry (pairs lie in one block: none)
  ws.slot.assign(n_c, -1);
  int n_slots = 0;
  for (int m = 0; m < n_c; ++m)
    if (s.contacts.j[m] < 0) ws.slot[m] = n_slots++;
  ws.kept_force.assign(n_slots, Vec3{});
  ws.kept_torque.assign(n_slots, Vec3{});
  return s.contacts.history;
}

// Every contact of s through kernel(ks, n, e, worst, sums), in batches of 1, 2, ..., kLanes, 1, ...
template <class Kernel>
Batched run_in_batches(const State& s, Kernel&& kernel) {
  Batched b;
  b.sums.i0 = 0;
  b.sums.i1 = static_cast<int>(s.particles.size());
  for (int q = 0; q < b.sums.i1; ++q) b.sums.f[q] = b.sums.t[q] = Vec3{};
  const int n_c = static_cast<int>(s.contacts.size());
  std::vector<int> ks(n_c);
  for (int m = 0; m < n_c; ++m) ks[m] = m;
  for (int at = 0, size = 1; at < n_c; at += size, size = size % kLanes + 1)
    kernel(ks.data() + at, std::min(size, n_c - at), b.e, b.worst, b.sums);
  return b;
}

// n_pairs separate pairs (particles 2m and 2m + 1), each with its own contact m.
template <RollingModel R, AdhesionModel A>
Seen check_batches(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const auto unit = [&] {
    Vec3 d{u(rng), u(rng), u(rng)};
    return (1.0 / norm(d)) * d;
  };
  const contact::PairParams pp = params(R, A);
  Model model;
  model.dt = 1e-6;
  State s;
  Workspace ws;
  constexpr int kPairs = 3 * kLanes + 5;
  for (int m = 0; m < kPairs; ++m) {
    const double Ri = 0.5e-3 + 1e-3 * u01(rng), Rj = 0.5e-3 + 1e-3 * u01(rng);
    // one in five a gap within the adhesion reach, the others touching by up to 1 % of R
    const double delta = m % 5 == 0 ? -pp.delta_adh * u01(rng) : 1e-2 * std::min(Ri, Rj) * u01(rng);
    const Vec3 n = unit(), o{1e-2 * m, 0, 0};
    // relative speeds from 0.1 mm/s (the dashpots well below the friction cap) to 0.1 m/s
    const double v = std::pow(10.0, -4.0 + 3.0 * u01(rng)), w = v / 1e-3;
    s.particles.add(0, Ri, 3827.0, o, v * unit(), w * unit());
    s.particles.add(0, Rj, 3827.0, o - (Ri + Rj - delta) * n, v * unit(), w * unit());
  }
  s.contacts.resize(kPairs);
  for (int m = 0; m < kPairs; ++m) {
    s.contacts.i[m] = 2 * m;
    s.contacts.j[m] = 2 * m + 1;
  }
  const auto before = randomise_inputs(s, ws, rng);
  const Batched batched = run_in_batches(
      s, [&](const int* ks, int n, EnergyTerms& e, WorstOverlap& worst, BlockSums& sums) {
        pair_batch<false, R, A>(model, s, ws, ks, n, true, pp, e, worst, sums);
      });
  const EnergyTerms& e = batched.e;
  const BlockSums& sums = batched.sums;

  // one contact at a time, the geometry as integrate/step.cpp's pair_geometry builds it
  Seen seen;
  double power = 0.0, released = 0.0;
  const Particles& p = s.particles;
  for (int m = 0; m < kPairs; ++m) {
    const int i = 2 * m, j = 2 * m + 1;
    contact::ContactInput c;
    c.dt = model.dt;
    const Vec3 d = p.x[i] - p.x[j];
    const double dist = norm(d);
    c.n = (1.0 / dist) * d;
    c.delta = p.radius[i] + p.radius[j] - dist;
    c.R_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
    c.m_star = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    c.m_min = std::min(p.mass[i], p.mass[j]);
    const double a = p.inertia[i] + p.mass[i] * p.radius[i] * p.radius[i];
    const double b = p.inertia[j] + p.mass[j] * p.radius[j] * p.radius[j];
    if (R == RollingModel::type_c) c.I_r = a * b / (a + b);
    if (R == RollingModel::type_a)
      c.I_s = p.inertia[i] * p.inertia[j] / (p.inertia[i] + p.inertia[j]);
    const double r_i = p.radius[i] - 0.5 * c.delta, r_j = p.radius[j] - 0.5 * c.delta;
    c.v = ws.v_eval[i] - ws.v_eval[j] - r_i * cross(ws.w_eval[i], c.n) -
          r_j * cross(ws.w_eval[j], c.n);
    c.w = ws.w_eval[i] - ws.w_eval[j];
    c.v_step = p.v[i] - p.v[j] - r_i * cross(p.w[i], c.n) - r_j * cross(p.w[j], c.n);
    c.w_step = p.w[i] - p.w[j];
    c.g_adh = pp.g_adh;
    contact::ContactHistory h = before[m];
    const contact::ContactResult r = contact::evaluate_contact(pp, c, h);
    power += r.power;
    released += r.released;
    const bool active = c.delta > 0.0 || r.F_normal != 0.0;

    const contact::ContactHistory& got = s.contacts.history[m];
    expect_same(got.xi, h.xi, "xi", m);
    expect_same(got.m_roll, h.m_roll, "m_roll", m);
    EXPECT_EQ(got.is_sliding, h.is_sliding) << m;
    EXPECT_EQ(got.delta_max, h.delta_max) << m;
    expect_same(got.e_spring, h.e_spring, "e_spring", m);
    expect_same(s.contacts.delta[m], c.delta, "delta", m);
    expect_same(s.contacts.F_normal[m], r.F_normal, "F_normal", m);
    expect_same(s.contacts.F_t[m], norm(r.F_t), "F_t", m);
    EXPECT_EQ(s.contacts.is_active[m] != 0, active) << m;
    const Vec3 t_i = cross(-r_i * c.n, r.F_t) + r.torque_roll;
    const Vec3 t_j = cross(r_j * c.n, -r.F_t) - r.torque_roll;
    expect_same(sums.f[i], active ? r.force : Vec3{}, "force on i", m);
    expect_same(sums.f[j], active ? -r.force : Vec3{}, "force on j", m);
    expect_same(sums.t[i], active ? t_i : Vec3{}, "torque on i", m);
    expect_same(sums.t[j], active ? t_j : Vec3{}, "torque on j", m);

    if (c.delta <= 0.0) {
      ++seen.gap;
    } else {
      ++(h.is_sliding ? seen.sliding : seen.sticking);
      // the cap uses the repulsive force F_c = F_normal + the adhesion force
      const double F_adh = contact::adhesion_force(
          A, pp, {c.delta, pp.delta_adh, pp.g_adh, c.m_min, c.R_star, pp.E_star}, h);
      const double M_cap = pp.mu_r * c.R_star * (r.F_normal + F_adh);
      if (R == RollingModel::type_c && norm(h.m_roll) >= M_cap * (1.0 - 1e-12))
        ++seen.rolling_capped;
    }
  }
  expect_same(e.power, power, "summed power", -1);
  expect_same(e.released, released, "summed released energy", -1);
  return seen;
}

// The same for plane walls (plane_batch): particles against three walls that translate and turn
// (their twist now and at mid-step differ), the reference geometry as integrate/step.cpp's
// wall_contact_geometry builds it for a flat wall.
template <RollingModel R, AdhesionModel A>
Seen check_plane_batches(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const auto unit = [&] {
    Vec3 d{u(rng), u(rng), u(rng)};
    return (1.0 / norm(d)) * d;
  };
  const contact::PairParams pp = params(R, A);
  Model model;
  model.dt = 1e-6;
  State s;
  Workspace ws;
  constexpr int kWalls = 3, kContacts = 3 * kLanes + 5;
  for (int w = 0; w < kWalls; ++w) {
    WallFrame now, mid;
    now.point = mid.point = Vec3{1e-2 * u(rng), 1e-2 * u(rng), 1e-2 * u(rng)};
    now.normal = mid.normal = unit();
    now.twist = {1e-2 * unit(), 0.5 * unit(), now.point + 1e-2 * unit()};
    mid.twist = {now.twist.velocity + 1e-4 * unit(), now.twist.omega + 1e-3 * unit(),
                 now.twist.pivot};
    ws.walls_now.push_back(now);
    ws.walls_mid.push_back(mid);
  }
  s.contacts.resize(kContacts);
  for (int m = 0; m < kContacts; ++m) {
    const int w = m % kWalls;
    const WallFrame& f = ws.walls_now[w];
    const double Ri = 0.5e-3 + 1e-3 * u01(rng);
    const double delta = m % 5 == 0 ? -pp.delta_adh * u01(rng) : 1e-2 * Ri * u01(rng);
    // somewhere on the wall, its centre at Ri - delta from the plane
    const Vec3 t = tangential(unit(), f.normal);
    const double v = std::pow(10.0, -4.0 + 3.0 * u01(rng));
    s.particles.add(0, Ri, 3827.0, f.point + 5e-3 * t + (Ri - delta) * f.normal, v * unit(),
                    (v / 1e-3) * unit());
    s.contacts.i[m] = m;
    s.contacts.j[m] = -(w + 1);
  }
  const auto before = randomise_inputs(s, ws, rng);
  const Batched batched = run_in_batches(
      s, [&](const int* ks, int n, EnergyTerms& e, WorstOverlap& worst, BlockSums& sums) {
        plane_batch<R, A>(model, s, ws, ks, n, true, pp, e, worst, sums);
      });
  const EnergyTerms& e = batched.e;
  const BlockSums& sums = batched.sums;

  Seen seen;
  double power = 0.0, power_ext = 0.0, released = 0.0;
  const Particles& p = s.particles;
  for (int m = 0; m < kContacts; ++m) {
    const int i = m;
    const WallFrame& now = ws.walls_now[m % kWalls];
    const WallFrame& mid = ws.walls_mid[m % kWalls];
    const double Ri = p.radius[i];
    contact::ContactInput c;
    c.dt = model.dt;
    c.n = now.normal;
    c.delta = Ri - dot(p.x[i] - now.point, now.normal);
    c.R_star = Ri;
    c.R_roll = Ri;
    c.m_star = p.mass[i];
    c.m_min = p.mass[i];
    if (R == RollingModel::type_c) c.I_r = p.inertia[i] + p.mass[i] * Ri * Ri;
    if (R == RollingModel::type_a) c.I_s = p.inertia[i];
    const double r_i = Ri - 0.5 * c.delta;
    const Vec3 x_c = p.x[i] - r_i * c.n;
    const Vec3 v_wall = motion::velocity_of(now.twist, x_c);
    c.v = ws.v_eval[i] - v_wall - r_i * cross(ws.w_eval[i], c.n);
    c.w = ws.w_eval[i] - now.twist.omega;
    const Vec3 x_mid = x_c - (0.5 * model.dt) * p.v[i];
    c.v_step = p.v[i] - motion::velocity_of(mid.twist, x_mid) - r_i * cross(p.w[i], c.n);
    c.w_step = p.w[i] - mid.twist.omega;
    c.g_adh = pp.g_adh;
    contact::ContactHistory h = before[m];
    const contact::ContactResult r = contact::evaluate_contact(pp, c, h);
    power += r.power;
    power_ext += dot(r.force, v_wall) + dot(r.torque_roll, now.twist.omega);
    released += r.released;
    const bool active = c.delta > 0.0 || r.F_normal != 0.0;
    const contact::ContactHistory& got = s.contacts.history[m];
    expect_same(got.xi, h.xi, "xi", m);
    expect_same(got.m_roll, h.m_roll, "m_roll", m);
    EXPECT_EQ(got.is_sliding, h.is_sliding) << m;
    EXPECT_EQ(got.delta_max, h.delta_max) << m;
    expect_same(got.e_spring, h.e_spring, "e_spring", m);
    expect_same(s.contacts.delta[m], c.delta, "delta", m);
    expect_same(s.contacts.F_normal[m], r.F_normal, "F_normal", m);
    expect_same(s.contacts.F_t[m], norm(r.F_t), "F_t", m);
    EXPECT_EQ(s.contacts.is_active[m] != 0, active) << m;
    // the wall's share stays in the workspace (wall loads, servos)
    expect_same(ws.kept_force[ws.slot[m]], r.force, "force", m);
    expect_same(ws.kept_torque[ws.slot[m]], cross(-r_i * c.n, r.F_t) + r.torque_roll, "torque", m);
    expect_same(sums.f[i], active ? r.force : Vec3{}, "force on i", m);
    if (c.delta <= 0.0) {
      ++seen.gap;
    } else {
      ++(h.is_sliding ? seen.sliding : seen.sticking);
    }
  }
  expect_same(e.power, power, "summed power", -1);
  expect_same(e.power_ext, power_ext, "summed wall power", -1);
  expect_same(e.released, released, "summed released energy", -1);
  return seen;
}

template <RollingModel R, AdhesionModel A>
void check_all_outcomes() {
  Seen all;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const Seen s = check_batches<R, A>(seed);
    all.gap += s.gap;
    all.sticking += s.sticking;
    all.sliding += s.sliding;
    all.rolling_capped += s.rolling_capped;
  }
  Seen walls;
  for (uint64_t seed = 11; seed <= 14; ++seed) {
    const Seen s = check_plane_batches<R, A>(seed);
    walls.gap += s.gap;
    walls.sticking += s.sticking;
    walls.sliding += s.sliding;
  }
  EXPECT_GT(walls.gap, 10);
  EXPECT_GT(walls.sticking, 10);
  EXPECT_GT(walls.sliding, 10);
  EXPECT_GT(all.gap, 10);
  EXPECT_GT(all.sticking, 10);
  EXPECT_GT(all.sliding, 10);
  if (R == RollingModel::type_c) {
    EXPECT_GT(all.rolling_capped, 5);
  }
}

// every adhesion law of the table (contact/laws.hpp), none first
template <RollingModel R>
void check_every_adhesion_law() {
  contact::for_each_adhesion_model([]<AdhesionModel A>() { check_all_outcomes<R, A>(); });
}

TEST(PairBatch, MatchesTheLawOneContactAtATimeTypeC) {
  check_every_adhesion_law<RollingModel::type_c>();
}

TEST(PairBatch, MatchesTheLawOneContactAtATimeTypeA) {
  check_every_adhesion_law<RollingModel::type_a>();
}

TEST(PairBatch, MatchesTheLawOneContactAtATimeNoRolling) {
  check_every_adhesion_law<RollingModel::none>();
}

}  // namespace
}  // namespace sg
