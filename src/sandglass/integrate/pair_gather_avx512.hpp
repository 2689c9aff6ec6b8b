#pragma once
// The lanes of a batch of particle-pair contacts (integrate/pair_batch.hpp: PairLanes) filled and
// their histories stored back with AVX-512: each particle's vectors and each contact's history
// are loaded whole, one lane per row, and the rows transposed into the lanes' arrays in
// registers. The scalar gather_pair_lanes loads and stores each of the ~300 numbers of a batch
// one at a time; this moves them in whole vectors (bench/results/profile.md: those instructions
// were 14 % of the 50k peer run). Only data moves here: the lanes hold the very values that the
// scalar code puts there, so the results do not depend on which of the two ran.
#include "sandglass/integrate/pair_batch.hpp"

#ifdef SG_WIDE_LANES
#include <immintrin.h>

#include <cstddef>

// (GCC 12 warns of the deliberately undefined vectors inside its own intrinsics)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace sg {
namespace wide {

// rows[l] = (a_l, b_l, c_l, .), l < 8  ->  A = (a_0 .. a_7), B and C, stored
SG_TARGET_AVX512 inline void columns3(const __m256d (&rows)[8], double* A, double* B, double* C) {
  __m512d z[4];
  for (int l = 0; l < 4; ++l)
    z[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(rows[l]), rows[l + 4], 1);
  // (a0 a1 c0 c1 | a4 a5 c4 c5), (b0 b1 . . | b4 b5 . .), and the same for lanes 2, 3, 6, 7
  const __m512d t0 = _mm512_unpacklo_pd(z[0], z[1]), t1 = _mm512_unpackhi_pd(z[0], z[1]);
  const __m512d t2 = _mm512_unpacklo_pd(z[2], z[3]), t3 = _mm512_unpackhi_pd(z[2], z[3]);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  _mm512_store_pd(A, _mm512_permutex2var_pd(t0, lo, t2));
  _mm512_store_pd(B, _mm512_permutex2var_pd(t1, lo, t3));
  _mm512_store_pd(C, _mm512_permutex2var_pd(t0, hi, t2));
}

// The 8 x 8 transpose: out[c][l] = in[l][c].
SG_TARGET_AVX512 inline void transpose8(const __m512d (&in)[8], __m512d (&out)[8]) {
  __m512d t[8], u[8];
  for (int q = 0; q < 4; ++q) {
    t[2 * q] = _mm512_unpacklo_pd(in[2 * q], in[2 * q + 1]);      // columns 0 2 4 6 of two rows
    t[2 * q + 1] = _mm512_unpackhi_pd(in[2 * q], in[2 * q + 1]);  // columns 1 3 5 7
  }
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  for (int h = 0; h < 2; ++h) {  // rows 0-3, then 4-7
    __m512d* const tq = t + 4 * h;
    u[4 * h + 0] = _mm512_permutex2var_pd(tq[0], lo, tq[2]);  // columns 0 and 4 of four rows
    u[4 * h + 1] = _mm512_permutex2var_pd(tq[0], hi, tq[2]);  // columns 2 and 6
    u[4 * h + 2] = _mm512_permutex2var_pd(tq[1], lo, tq[3]);  // columns 1 and 5
    u[4 * h + 3] = _mm512_permutex2var_pd(tq[1], hi, tq[3]);  // columns 3 and 7
  }
  const int column[4] = {0, 2, 1, 3};
  for (int q = 0; q < 4; ++q) {
    out[column[q]] = _mm512_shuffle_f64x2(u[q], u[4 + q], 0x44);      // lower halves
    out[column[q] + 4] = _mm512_shuffle_f64x2(u[q], u[4 + q], 0xEE);  // upper halves
  }
}

// (base[idx[0]], ..., base[idx[7]]): eight loads put together in registers (on AMD cores a
// gather instruction is slower, and it needs its indices from memory)
SG_TARGET_AVX512 inline __m512d lanes8(const double* base, const int* idx) {
  __m128d q[4];
  for (int h = 0; h < 4; ++h)
    q[h] = _mm_loadh_pd(_mm_load_sd(base + idx[2 * h]), base + idx[2 * h + 1]);
  const __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(q[0]), q[1], 1);
  const __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(q[2]), q[3], 1);
  return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}

SG_TARGET_AVX512 inline __m256d load3(const Vec3& v) {
  return _mm256_maskz_loadu_pd(0x7, &v.x);
}

// a[i[l]] (or, with b, a[i[l]] - b[j[l]]) for the 8 lanes, into the lane arrays X, Y, Z
SG_TARGET_AVX512 inline void lanes_of(const Vec3* a, const int* i, double* X, double* Y,
                                      double* Z) {
  __m256d r[8];
  for (int l = 0; l < 8; ++l) r[l] = load3(a[i[l]]);
  columns3(r, X, Y, Z);
}
SG_TARGET_AVX512 inline void lanes_of_difference(const Vec3* a, const int* i, const int* j,
                                                 double* X, double* Y, double* Z) {
  __m256d r[8];
  for (int l = 0; l < 8; ++l) r[l] = _mm256_sub_pd(load3(a[i[l]]), load3(a[j[l]]));
  columns3(r, X, Y, Z);
}

}  // namespace wide

// ContactHistory as eight doubles: xi, m_roll, is_sliding and delta_max (an int in the low half
// of the seventh, a float in its high half), e_spring.
static_assert(sizeof(contact::ContactHistory) == 64 &&
              offsetof(contact::ContactHistory, m_roll) == 24 &&
              offsetof(contact::ContactHistory, is_sliding) == 48 &&
              offsetof(contact::ContactHistory, delta_max) == 52 &&
              offsetof(contact::ContactHistory, e_spring) == 56);

template <bool kPeriodic>
SG_TARGET_AVX512 inline void gather_pair_lanes_avx512(const Model& model, const State& state,
                                                      const Workspace& ws, const int* ks, int n,
                                                      bool springs_move, PairLanes& L) {
  constexpr int W = kLanes;
  const Particles& p = state.particles;
  const Contacts& cs = state.contacts;
  int ii[W], jj[W], kk[W];
  for (int l = 0; l < W; ++l) {
    const int k = ks[l < n ? l : n - 1];
    kk[l] = k;
    ii[l] = cs.i[k];
    jj[l] = cs.j[k];
  }
  _mm512_store_pd(L.Ri, wide::lanes8(p.radius.data(), ii));
  _mm512_store_pd(L.Rj, wide::lanes8(p.radius.data(), jj));
  _mm512_store_pd(L.mi, wide::lanes8(p.mass.data(), ii));
  _mm512_store_pd(L.mj, wide::lanes8(p.mass.data(), jj));
  _mm512_store_pd(L.Ii, wide::lanes8(p.inertia.data(), ii));
  _mm512_store_pd(L.Ij, wide::lanes8(p.inertia.data(), jj));
  wide::lanes_of_difference(p.x.data(), ii, jj, L.dx, L.dy, L.dz);
  if constexpr (kPeriodic) {
    for (int l = 0; l < W; ++l) {
      const Vec3 d = min_image(model.periodic, Vec3{L.dx[l], L.dy[l], L.dz[l]});
      L.dx[l] = d.x, L.dy[l] = d.y, L.dz[l] = d.z;
    }
  }
  wide::lanes_of_difference(ws.v_eval.data(), ii, jj, L.vex, L.vey, L.vez);
  wide::lanes_of(ws.w_eval.data(), ii, L.weix, L.weiy, L.weiz);
  wide::lanes_of(ws.w_eval.data(), jj, L.wejx, L.wejy, L.wejz);
  if (springs_move) {
    wide::lanes_of_difference(p.v.data(), ii, jj, L.vsx, L.vsy, L.vsz);
    wide::lanes_of(p.w.data(), ii, L.wsix, L.wsiy, L.wsiz);
    wide::lanes_of(p.w.data(), jj, L.wsjx, L.wsjy, L.wsjz);
  } else {
    const __m512d zero = _mm512_setzero_pd();
    for (double* a : {L.vsx, L.vsy, L.vsz, L.wsix, L.wsiy, L.wsiz, L.wsjx, L.wsjy, L.wsjz})
      _mm512_store_pd(a, zero);
  }
  __m512d h[W], c[W];
  for (int l = 0; l < W; ++l)
    h[l] = _mm512_loadu_pd(reinterpret_cast<const double*>(&cs.history[kk[l]]));
  wide::transpose8(h, c);
  double* const cols[6] = {L.h.hx, L.h.hy, L.h.hz, L.h.hmx, L.h.hmy, L.h.hmz};
  for (int q = 0; q < 6; ++q) _mm512_store_pd(cols[q], c[q]);
  const __m512i flags = _mm512_castpd_si512(c[6]);
  _mm256_store_si256(reinterpret_cast<__m256i*>(L.h.hs), _mm512_cvtepi64_epi32(flags));
  _mm256_store_si256(reinterpret_cast<__m256i*>(L.h.hd),
                     _mm512_cvtepi64_epi32(_mm512_srli_epi64(flags, 32)));
  _mm512_store_pd(L.h.he, c[7]);
}

SG_TARGET_AVX512 inline void store_pair_histories_avx512(State& state, const int* ks, int n,
                                                         const LaneHistories& H) {
  __m512d c[kLanes], h[kLanes];
  const double* const cols[6] = {H.hx, H.hy, H.hz, H.hmx, H.hmy, H.hmz};
  for (int q = 0; q < 6; ++q) c[q] = _mm512_load_pd(cols[q]);
  const __m512i sliding =
      _mm512_cvtepu32_epi64(_mm256_load_si256(reinterpret_cast<const __m256i*>(H.hs)));
  const __m512i delta_max =
      _mm512_cvtepu32_epi64(_mm256_load_si256(reinterpret_cast<const __m256i*>(H.hd)));
  c[6] = _mm512_castsi512_pd(_mm512_or_si512(sliding, _mm512_slli_epi64(delta_max, 32)));
  c[7] = _mm512_load_pd(H.he);
  wide::transpose8(c, h);
  contact::ContactHistory* const history = state.contacts.history.data();
  for (int l = 0; l < n; ++l) _mm512_storeu_pd(reinterpret_cast<double*>(&history[ks[l]]), h[l]);
}

}  // namespace sg

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif
