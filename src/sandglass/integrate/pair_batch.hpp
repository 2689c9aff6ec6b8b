#pragma once
// Particle-pair contacts evaluated a batch at a time, for the force pass (integrate/step.cpp).
// Up to kLanes contacts of one material pair: their inputs are gathered into local arrays, the
// contact law (contact/contact_law.hpp: the same inline code every other contact runs, written
// without branches) runs in one loop over the lanes that the compiler vectorises, and the results
// are scattered back. A short batch is padded with copies of its last contact, whose results are
// the same and are written once, so every pair contact runs through the same vector code whatever
// the batch and the thread count: the results do not depend on them.
#include <algorithm>
#include <cmath>

#include "sandglass/contact/contact_law.hpp"
#include "sandglass/core/simd.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/model/periodic.hpp"
#include "sandglass/state/state.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {

inline constexpr int kLanes = 8;

// The lanes' loop: no dependence between iterations (each lane its own contact).
#if defined(__clang__)
#define SG_VECTORISE_LOOP _Pragma("clang loop vectorize(enable)")
#elif defined(__GNUC__)
#define SG_VECTORISE_LOOP _Pragma("GCC ivdep")
#else
#define SG_VECTORISE_LOOP
#endif

// The same code compiled for wider vectors, chosen at run time (core/simd.hpp: Model::simd, the
// widest level the CPU has unless SANDGLASS_SIMD says otherwise; x86-64 with GCC or Clang, when
// the build itself does not target AVX2 already). No multiply-add is contracted
// (-ffp-contract=off), so the rounding of every operation stays that of the baseline build and
// the results do not depend on the level.
#if defined(SG_BATCH_DISPATCH)
#if defined(__clang__)
#define SG_TARGET_AVX512 [[gnu::target("avx512f,avx512vl")]]
#else
#define SG_TARGET_AVX512 [[gnu::target("avx512f,avx512vl,prefer-vector-width=512")]]
#endif
#endif

// SG_WIDE_LANES: the AVX-512 gather and store of a batch's lanes (integrate/pair_gather_avx512.hpp)
// exist, in the run-time dispatch's AVX-512 clone or, in a build for a CPU with AVX-512
// (SANDGLASS_NATIVE), everywhere (kNativeWide).
#if defined(SG_BATCH_DISPATCH)
#define SG_WIDE_LANES 1
inline constexpr bool kNativeWide = false;
#elif defined(__AVX512F__) && defined(__AVX512VL__) && (defined(__GNUC__) || defined(__clang__))
#define SG_WIDE_LANES 1
#define SG_TARGET_AVX512
inline constexpr bool kNativeWide = true;
#else
inline constexpr bool kNativeWide = false;
#endif

// The largest overlap / smaller radius seen by one thread, and its contact. Ties go to the lower
// contact index, and NaN counts as the largest, so the result does not depend on the visiting
// order.
struct WorstOverlap {
  double ratio = 0.0;
  int k = -1;
  void see(double r, int at) {
    if (at < 0) return;
    const double v = r == r ? r : 1e300;
    if (v > ratio || (v == ratio && k >= 0 && at < k)) {
      ratio = v;
      k = at;
    }
  }
};

// The forces and torques on the particles of one block [i0, i1) (workspace.hpp: particle_block),
// summed as the contacts are evaluated. What a later pass needs goes to the contact's slot
// (workspace.hpp): a wall entry's force and torque, and the partner's share of a pair whose
// partner lies in a later block; an inactive pair's slot gets zeros (it carries no force).
struct BlockSums {
  int i0 = 0, i1 = 0;
  Vec3 f[kMaxParticleBlock], t[kMaxParticleBlock];
  // contact k between particle i of the block and j (a particle > i, or a wall when j < 0)
  void put(Workspace& ws, int k, int i, int j, bool active, Vec3 force, Vec3 torque_i,
           Vec3 torque_j) {
    if (j < 0) {
      ws.kept_force[ws.slot[k]] = force;
      ws.kept_torque[ws.slot[k]] = torque_i;
    } else if (j >= i1) {
      ws.kept_force[ws.slot[k]] = active ? force : Vec3{};
      ws.kept_torque[ws.slot[k]] = active ? torque_j : Vec3{};
    }
    if (!active) return;
    f[i - i0] += force;
    t[i - i0] += torque_i;
    if (j >= 0 && j < i1) {
      f[j - i0] -= force;
      t[j - i0] += torque_j;
    }
  }
};

// The inputs of a batch of particle-pair contacts, one array per scalar: lane l holds contact
// ks[min(l, n - 1)] (pair_batch_lanes).
// A batch's contact histories, one array per scalar.
struct LaneHistories {
  static constexpr int W = kLanes;
  alignas(64) double hx[W], hy[W], hz[W], hmx[W], hmy[W], hmz[W], he[W];
  alignas(64) int hs[W];
  alignas(64) float hd[W];
};

struct PairLanes {
  static constexpr int W = kLanes;
  alignas(64) double dx[W], dy[W], dz[W], Ri[W], Rj[W], mi[W], mj[W], Ii[W], Ij[W];
  alignas(64) double vex[W], vey[W], vez[W], weix[W], weiy[W], weiz[W], wejx[W], wejy[W], wejz[W];
  alignas(64) double vsx[W], vsy[W], vsz[W], wsix[W], wsiy[W], wsiz[W], wsjx[W], wsjy[W], wsjz[W];
  LaneHistories h;  // as they were
};

// Fill the lanes one scalar at a time (any CPU).
template <bool kPeriodic>
SG_FORCE_INLINE inline void gather_pair_lanes(const Model& model, const State& state,
                                              const Workspace& ws, const int* ks, int n,
                                              bool springs_move, PairLanes& L) {
  const Particles& p = state.particles;
  const Contacts& cs = state.contacts;
  for (int l = 0; l < kLanes; ++l) {
    const int k = ks[l < n ? l : n - 1];
    const int i = cs.i[k], j = cs.j[k];
    Vec3 d = p.x[i] - p.x[j];
    if constexpr (kPeriodic) d = min_image(model.periodic, d);
    L.dx[l] = d.x, L.dy[l] = d.y, L.dz[l] = d.z;
    L.Ri[l] = p.radius[i], L.Rj[l] = p.radius[j];
    L.mi[l] = p.mass[i], L.mj[l] = p.mass[j];
    L.Ii[l] = p.inertia[i], L.Ij[l] = p.inertia[j];
    const Vec3 ve = ws.v_eval[i] - ws.v_eval[j];
    L.vex[l] = ve.x, L.vey[l] = ve.y, L.vez[l] = ve.z;
    L.weix[l] = ws.w_eval[i].x, L.weiy[l] = ws.w_eval[i].y, L.weiz[l] = ws.w_eval[i].z;
    L.wejx[l] = ws.w_eval[j].x, L.wejy[l] = ws.w_eval[j].y, L.wejz[l] = ws.w_eval[j].z;
    const Vec3 vs = springs_move ? p.v[i] - p.v[j] : Vec3{};
    const Vec3 wi = springs_move ? p.w[i] : Vec3{}, wj = springs_move ? p.w[j] : Vec3{};
    L.vsx[l] = vs.x, L.vsy[l] = vs.y, L.vsz[l] = vs.z;
    L.wsix[l] = wi.x, L.wsiy[l] = wi.y, L.wsiz[l] = wi.z;
    L.wsjx[l] = wj.x, L.wsjy[l] = wj.y, L.wsjz[l] = wj.z;
    const contact::ContactHistory& h = cs.history[k];
    L.h.hx[l] = h.xi.x, L.h.hy[l] = h.xi.y, L.h.hz[l] = h.xi.z;
    L.h.hmx[l] = h.m_roll.x, L.h.hmy[l] = h.m_roll.y, L.h.hmz[l] = h.m_roll.z;
    L.h.he[l] = h.e_spring;
    L.h.hs[l] = h.is_sliding;
    L.h.hd[l] = h.delta_max;
  }
}

#ifdef SG_WIDE_LANES
// The same with AVX-512 (integrate/pair_gather_avx512.hpp): whole vectors loaded and transposed.
// And the updated histories of lanes [0, n) stored back.
template <bool kPeriodic>
SG_TARGET_AVX512 inline void gather_pair_lanes_avx512(const Model& model, const State& state,
                                                      const Workspace& ws, const int* ks, int n,
                                                      bool springs_move, PairLanes& L);
SG_TARGET_AVX512 inline void store_pair_histories_avx512(State& state, const int* ks, int n,
                                                         const LaneHistories& H);
#endif

// Contacts ks[0 .. n) (1 <= n <= kLanes): particle pairs i < j of material pair pp, whose adhesion
// g is the pair's constant one (not the centrifuge's local g). kWide: the lanes are filled and
// the histories stored by the AVX-512 code (the same values).
template <bool kPeriodic, contact::RollingModel kRolling, contact::AdhesionModel kAdhesion,
          bool kWide>
SG_FORCE_INLINE inline void pair_batch_lanes(const Model& model, State& state, Workspace& ws,
                                             const int* ks, int n, bool springs_move,
                                             const contact::PairParams& pp, EnergyTerms& e,
                                             WorstOverlap& worst, BlockSums& sums) {
  constexpr int W = kLanes;
  Contacts& cs = state.contacts;
  PairLanes L;
#ifdef SG_WIDE_LANES
  if constexpr (kWide)
    gather_pair_lanes_avx512<kPeriodic>(model, state, ws, ks, n, springs_move, L);
  else
#endif
    gather_pair_lanes<kPeriodic>(model, state, ws, ks, n, springs_move, L);
  // results (the updated histories apart from the old: in place, Clang would not vectorise)
  LaneHistories H;
  alignas(64) double fx[W], fy[W], fz[W], tix[W], tiy[W], tiz[W], tjx[W], tjy[W], tjz[W];
  alignas(64) double del[W], Fn[W], Ft[W], pw[W], rel[W];
  const double dt = model.dt;
  SG_VECTORISE_LOOP
  for (int l = 0; l < W; ++l) {
    // the geometry of integrate/step.cpp's pair_geometry, in the same order of operations
    const Vec3 d{L.dx[l], L.dy[l], L.dz[l]};
    const double dist = norm(d);
    const double inv_dist = 1.0 / dist;
    contact::ContactInput c;
    c.dt = dt;
    c.n = select(dist > 0.0, inv_dist * d, Vec3{0, 0, 1});
    c.delta = L.Ri[l] + L.Rj[l] - dist;
    c.R_star = L.Ri[l] * L.Rj[l] / (L.Ri[l] + L.Rj[l]);
    c.m_star = L.mi[l] * L.mj[l] / (L.mi[l] + L.mj[l]);
    c.m_min = std::min(L.mi[l], L.mj[l]);
    if constexpr (kRolling == contact::RollingModel::type_c) {
      const double a = L.Ii[l] + L.mi[l] * L.Ri[l] * L.Ri[l];
      const double b = L.Ij[l] + L.mj[l] * L.Rj[l] * L.Rj[l];
      c.I_r = a * b / (a + b);
    }
    if constexpr (kRolling == contact::RollingModel::type_a)
      c.I_s = L.Ii[l] * L.Ij[l] / (L.Ii[l] + L.Ij[l]);
    const double r_i = L.Ri[l] - 0.5 * c.delta, r_j = L.Rj[l] - 0.5 * c.delta;
    const Vec3 wei{L.weix[l], L.weiy[l], L.weiz[l]}, wej{L.wejx[l], L.wejy[l], L.wejz[l]};
    c.v = Vec3{L.vex[l], L.vey[l], L.vez[l]} - r_i * cross(wei, c.n) - r_j * cross(wej, c.n);
    c.w = wei - wej;
    const Vec3 wsi{L.wsix[l], L.wsiy[l], L.wsiz[l]}, wsj{L.wsjx[l], L.wsjy[l], L.wsjz[l]};
    c.v_step = Vec3{L.vsx[l], L.vsy[l], L.vsz[l]} - r_i * cross(wsi, c.n) - r_j * cross(wsj, c.n);
    c.w_step = wsi - wsj;
    c.g_adh = pp.g_adh;
    contact::ContactHistory h;
    h.xi = {L.h.hx[l], L.h.hy[l], L.h.hz[l]};
    h.m_roll = {L.h.hmx[l], L.h.hmy[l], L.h.hmz[l]};
    h.is_sliding = L.h.hs[l];
    h.delta_max = L.h.hd[l];
    h.e_spring = L.h.he[l];
    const contact::ContactResult r = contact::evaluate_contact_as<kRolling, kAdhesion>(pp, c, h);
    H.hx[l] = h.xi.x, H.hy[l] = h.xi.y, H.hz[l] = h.xi.z;
    H.hmx[l] = h.m_roll.x, H.hmy[l] = h.m_roll.y, H.hmz[l] = h.m_roll.z;
    H.he[l] = h.e_spring;
    H.hs[l] = h.is_sliding;
    H.hd[l] = h.delta_max;
    fx[l] = r.force.x, fy[l] = r.force.y, fz[l] = r.force.z;
    const Vec3 ti = cross(-r_i * c.n, r.F_t) + r.torque_roll;
    const Vec3 tj = cross(r_j * c.n, -r.F_t) - r.torque_roll;
    tix[l] = ti.x, tiy[l] = ti.y, tiz[l] = ti.z;
    tjx[l] = tj.x, tjy[l] = tj.y, tjz[l] = tj.z;
    del[l] = c.delta;
    Fn[l] = r.F_normal;
    Ft[l] = norm(r.F_t);
    pw[l] = r.power;
    rel[l] = r.released;
  }
#ifdef SG_WIDE_LANES
  if constexpr (kWide) store_pair_histories_avx512(state, ks, n, H);
#endif
  for (int l = 0; l < n; ++l) {
    const int k = ks[l];
    if constexpr (!kWide) {
      contact::ContactHistory& h = cs.history[k];
      h.xi = {H.hx[l], H.hy[l], H.hz[l]};
      h.m_roll = {H.hmx[l], H.hmy[l], H.hmz[l]};
      h.is_sliding = H.hs[l];
      h.delta_max = H.hd[l];
      h.e_spring = H.he[l];
    }
    cs.delta[k] = del[l];
    cs.F_normal[k] = Fn[l];
    cs.F_t[k] = Ft[l];
    const bool active = del[l] > 0.0 || Fn[l] != 0.0;
    cs.is_active[k] = active;
    sums.put(ws, k, cs.i[k], cs.j[k], active, {fx[l], fy[l], fz[l]}, {tix[l], tiy[l], tiz[l]},
             {tjx[l], tjy[l], tjz[l]});
    e.power += pw[l];
    e.released += rel[l];
    worst.see(del[l] / std::min(L.Ri[l], L.Rj[l]), k);
  }
}

// Contacts ks[0 .. n) (1 <= n <= kLanes) of particles with plane walls (not meshes, not surfaces
// of revolution) of material pair pp, whose adhesion g is the pair's constant one: the geometry of
// integrate/step.cpp's wall_contact_geometry for a flat wall, in the same order of operations.
template <contact::RollingModel kRolling, contact::AdhesionModel kAdhesion>
SG_FORCE_INLINE inline void plane_batch_lanes(const Model& model, State& state, Workspace& ws,
                                              const int* ks, int n, bool springs_move,
                                              const contact::PairParams& pp, EnergyTerms& e,
                                              WorstOverlap& worst, BlockSums& sums) {
  constexpr int W = kLanes;
  const Particles& p = state.particles;
  Contacts& cs = state.contacts;
  alignas(64) double x[3][W], pt[3][W], nv[3][W], R[W], m[W], I[W];
  alignas(64) double ve[3][W], we[3][W], vs[3][W], wsp[3][W];
  alignas(64) double tv[3][W], tw[3][W], tp[3][W], mv[3][W], mw[3][W], mp[3][W];
  alignas(64) double hxi[3][W], hm[3][W], he[W];
  alignas(64) int hs[W];
  alignas(64) float hd[W];
  const auto put = [](double(&a)[3][W], int l, Vec3 v) {
    a[0][l] = v.x, a[1][l] = v.y, a[2][l] = v.z;
  };
  const auto get = [](const double(&a)[3][W], int l) { return Vec3{a[0][l], a[1][l], a[2][l]}; };
  for (int l = 0; l < W; ++l) {
    const int k = ks[l < n ? l : n - 1];
    const int i = cs.i[k], w = -(cs.j[k] + 1);
    const WallFrame& now = ws.walls_now[w];
    const motion::Twist& mid = ws.walls_mid[w].twist;
    put(x, l, p.x[i]), put(pt, l, now.point), put(nv, l, now.normal);
    R[l] = p.radius[i], m[l] = p.mass[i], I[l] = p.inertia[i];
    put(ve, l, ws.v_eval[i]), put(we, l, ws.w_eval[i]);
    put(vs, l, springs_move ? p.v[i] : Vec3{}), put(wsp, l, springs_move ? p.w[i] : Vec3{});
    put(tv, l, now.twist.velocity), put(tw, l, now.twist.omega), put(tp, l, now.twist.pivot);
    put(mv, l, mid.velocity), put(mw, l, mid.omega), put(mp, l, mid.pivot);
    const contact::ContactHistory& h = cs.history[k];
    put(hxi, l, h.xi), put(hm, l, h.m_roll);
    he[l] = h.e_spring;
    hs[l] = h.is_sliding;
    hd[l] = h.delta_max;
  }
  alignas(64) double f[3][W], ti[3][W], del[W], Fn[W], Ft[W], pw[W], pe[W], rel[W];
  const double dt = model.dt;
  const double moves = springs_move ? 1.0 : 0.0;
  SG_VECTORISE_LOOP
  for (int l = 0; l < W; ++l) {
    const Vec3 n_w = get(nv, l), xi_ = get(x, l);
    contact::ContactInput c;
    c.dt = dt;
    c.n = n_w;
    c.delta = R[l] - dot(xi_ - get(pt, l), n_w);
    c.R_star = R[l];  // wall_R_star of a flat wall
    c.R_roll = R[l];
    c.m_star = m[l];
    c.m_min = m[l];
    if constexpr (kRolling == contact::RollingModel::type_c) c.I_r = I[l] + m[l] * R[l] * R[l];
    if constexpr (kRolling == contact::RollingModel::type_a) c.I_s = I[l];
    const double r_i = R[l] - 0.5 * c.delta;
    const Vec3 x_c = xi_ - r_i * n_w;
    const Vec3 omega_now = get(tw, l);
    const Vec3 v_wall = get(tv, l) + cross(omega_now, x_c - get(tp, l));
    c.v = get(ve, l) - v_wall - r_i * cross(get(we, l), n_w);
    c.w = get(we, l) - omega_now;
    const Vec3 v_mid = get(vs, l), omega_mid = get(mw, l);
    const Vec3 x_mid = x_c - (0.5 * dt) * v_mid;
    const Vec3 v_step =
        v_mid - (get(mv, l) + cross(omega_mid, x_mid - get(mp, l))) - r_i * cross(get(wsp, l), n_w);
    // (a select on springs_move would not vectorise; without it the springs stand still)
    c.v_step = moves * v_step;
    c.w_step = moves * (get(wsp, l) - omega_mid);
    c.g_adh = pp.g_adh;
    contact::ContactHistory h;
    h.xi = get(hxi, l);
    h.m_roll = get(hm, l);
    h.is_sliding = hs[l];
    h.delta_max = hd[l];
    h.e_spring = he[l];
    const contact::ContactResult r = contact::evaluate_contact_as<kRolling, kAdhesion>(pp, c, h);
    put(hxi, l, h.xi), put(hm, l, h.m_roll);
    he[l] = h.e_spring;
    hs[l] = h.is_sliding;
    hd[l] = h.delta_max;
    put(f, l, r.force);
    put(ti, l, cross(-r_i * c.n, r.F_t) + r.torque_roll);
    del[l] = c.delta;
    Fn[l] = r.F_normal;
    Ft[l] = norm(r.F_t);
    pw[l] = r.power;
    pe[l] = dot(r.force, v_wall) + dot(r.torque_roll, omega_now);
    rel[l] = r.released;
  }
  for (int l = 0; l < n; ++l) {
    const int k = ks[l];
    contact::ContactHistory& h = cs.history[k];
    h.xi = get(hxi, l);
    h.m_roll = get(hm, l);
    h.is_sliding = hs[l];
    h.delta_max = hd[l];
    h.e_spring = he[l];
    cs.delta[k] = del[l];
    cs.F_normal[k] = Fn[l];
    cs.F_t[k] = Ft[l];
    const bool active = del[l] > 0.0 || Fn[l] != 0.0;
    cs.is_active[k] = active;
    sums.put(ws, k, cs.i[k], cs.j[k], active, get(f, l), get(ti, l), Vec3{});
    e.power += pw[l];
    e.power_ext += pe[l];
    e.released += rel[l];
    worst.see(del[l] / R[l], k);
  }
}

// The batch kernels, for dispatch: Kernel::run<kWide>(args...) is one of the *_lanes functions
// (kWide: on a CPU with AVX-512).
template <bool kPeriodic, contact::RollingModel kRolling, contact::AdhesionModel kAdhesion>
struct PairKernel {
  template <bool kWide, class... Args>
  SG_FORCE_INLINE static void run(Args&&... a) {
    pair_batch_lanes<kPeriodic, kRolling, kAdhesion, kWide>(a...);
  }
};
template <contact::RollingModel kRolling, contact::AdhesionModel kAdhesion>
struct PlaneKernel {
  template <bool kWide, class... Args>
  SG_FORCE_INLINE static void run(Args&&... a) {
    plane_batch_lanes<kRolling, kAdhesion>(a...);
  }
};

#ifdef SG_BATCH_DISPATCH
template <class Kernel, class... Args>
SG_TARGET_AVX512 void run_avx512(Args&&... a) {
  Kernel::template run<true>(a...);
}
template <class Kernel, class... Args>
[[gnu::target("avx2")]] void run_avx2(Args&&... a) {
  Kernel::template run<false>(a...);
}
#endif

// Runs the kernel at model.simd (an available level: run/simulation.cpp checks
// SANDGLASS_SIMD) and returns the level it ran at.
template <class Kernel, class... Args>
VectorLevel run_kernel(const Model& model, Args&&... a) {
#ifdef SG_BATCH_DISPATCH
  switch (model.simd) {
    case VectorLevel::avx512:
      run_avx512<Kernel>(model, a...);
      return VectorLevel::avx512;
    case VectorLevel::avx2:
      run_avx2<Kernel>(model, a...);
      return VectorLevel::avx2;
    case VectorLevel::baseline:
      break;
  }
  Kernel::template run<false>(model, a...);
  return VectorLevel::baseline;
#else
  Kernel::template run<kNativeWide>(model, a...);
  return widest_vector_level(available_vector_levels());  // the build's one level
#endif
}

template <bool kPeriodic, contact::RollingModel kRolling, contact::AdhesionModel kAdhesion>
VectorLevel pair_batch(const Model& model, State& state, Workspace& ws, const int* ks, int n,
                       bool springs_move, const contact::PairParams& pp, EnergyTerms& e,
                       WorstOverlap& worst, BlockSums& sums) {
  return run_kernel<PairKernel<kPeriodic, kRolling, kAdhesion>>(model, state, ws, ks, n,
                                                                springs_move, pp, e, worst, sums);
}

template <contact::RollingModel kRolling, contact::AdhesionModel kAdhesion>
VectorLevel plane_batch(const Model& model, State& state, Workspace& ws, const int* ks, int n,
                        bool springs_move, const contact::PairParams& pp, EnergyTerms& e,
                        WorstOverlap& worst, BlockSums& sums) {
  return run_kernel<PlaneKernel<kRolling, kAdhesion>>(model, state, ws, ks, n, springs_move, pp, e,
                                                      worst, sums);
}

}  // namespace sg

// the AVX-512 lanes (gather_pair_lanes_avx512, store_pair_histories_avx512)
#include "sandglass/integrate/pair_gather_avx512.hpp"
