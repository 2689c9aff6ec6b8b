// The AVX-512 fill of a batch's lanes and store of its histories
// (integrate/pair_gather_avx512.hpp) against the scalar ones (integrate/pair_batch.hpp): only data
// moves, so every lane array must hold the same bits, for batches of 1 to kLanes contacts (the
// padded lanes repeat the last contact), with the springs moving or not, in a periodic box and
// not. Skipped on a CPU or build without the AVX-512 lanes.
#include "sandglass/integrate/pair_batch.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace sg {
namespace {

#ifdef SG_WIDE_LANES
bool has_wide_lanes() {
#ifdef SG_BATCH_DISPATCH
  return has_vector_level(available_vector_levels(), VectorLevel::avx512);
#else
  return true;
#endif
}

// Random particles and contacts: positions in a 10 mm box (a periodic one when periodic: the
// branch vectors then cross it), velocities, histories with both sliding states and bits in
// every field.
struct Scene {
  Model model;
  State state;
  Workspace ws;
  Scene(bool periodic, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
    const auto vec = [&](double s) { return Vec3{s * u(rng), s * u(rng), s * u(rng)}; };
    if (periodic) {
      PeriodicBox& b = model.periodic;
      b.any = true;
      b.axis[0] = b.axis[2] = true;
      b.lo = {-5e-3, -5e-3, -5e-3};
      b.hi = {5e-3, 5e-3, 5e-3};
      b.L = {1e-2, 0, 1e-2};
      b.inv_L = {1e2, 0, 1e2};
    }
    constexpr int kParticles = 40, kContacts = 3 * kLanes + 5;
    Particles& p = state.particles;
    for (int q = 0; q < kParticles; ++q)
      p.add(0, 0.5e-3 + 1e-3 * u01(rng), 3827.0, vec(5e-3), vec(0.1), vec(100.0));
    ws.v_eval.resize(kParticles);
    ws.w_eval.resize(kParticles);
    for (int q = 0; q < kParticles; ++q) {
      ws.v_eval[q] = p.v[q] + vec(1e-3);
      ws.w_eval[q] = p.w[q] + vec(1.0);
    }
    Contacts& cs = state.contacts;
    cs.resize(kContacts);
    for (int k = 0; k < kContacts; ++k) {
      const int i = static_cast<int>(u01(rng) * (kParticles - 1));
      cs.i[k] = i;
      cs.j[k] = i + 1 + static_cast<int>(u01(rng) * (kParticles - 1 - i));
      cs.mesh_set[k] = -1;
      contact::ContactHistory& h = cs.history[k];
      h.xi = vec(1e-6);
      h.m_roll = vec(1e-7);
      h.is_sliding = k % 2;
      h.e_spring = 1e-9 * u01(rng);
    }
  }
};

void expect_same_lanes(const PairLanes& a, const PairLanes& b, const char* what) {
  const auto same = [&](const double* x, const double* y, const char* name) {
    for (int l = 0; l < kLanes; ++l)
      EXPECT_EQ(std::memcmp(&x[l], &y[l], sizeof(double)), 0)
          << what << ": " << name << "[" << l << "] " << x[l] << " against " << y[l];
  };
#define SG_SAME(f) same(a.f, b.f, #f)
  SG_SAME(dx), SG_SAME(dy), SG_SAME(dz), SG_SAME(Ri), SG_SAME(Rj), SG_SAME(mi), SG_SAME(mj);
  SG_SAME(Ii), SG_SAME(Ij), SG_SAME(vex), SG_SAME(vey), SG_SAME(vez), SG_SAME(weix);
  SG_SAME(weiy), SG_SAME(weiz), SG_SAME(wejx), SG_SAME(wejy), SG_SAME(wejz), SG_SAME(vsx);
  SG_SAME(vsy), SG_SAME(vsz), SG_SAME(wsix), SG_SAME(wsiy), SG_SAME(wsiz), SG_SAME(wsjx);
  SG_SAME(wsjy), SG_SAME(wsjz), SG_SAME(h.hx), SG_SAME(h.hy), SG_SAME(h.hz), SG_SAME(h.hmx);
  SG_SAME(h.hmy), SG_SAME(h.hmz), SG_SAME(h.he);
#undef SG_SAME
  for (int l = 0; l < kLanes; ++l) EXPECT_EQ(a.h.hs[l], b.h.hs[l]) << what << ": hs[" << l << "]";
}

template <bool kPeriodic>
void check_gather(uint64_t seed) {
  Scene s(kPeriodic, seed);
  const int n_c = static_cast<int>(s.state.contacts.size());
  std::vector<int> ks(n_c);
  for (int k = 0; k < n_c; ++k) ks[k] = n_c - 1 - k;  // not in list order
  for (bool springs_move : {true, false}) {
    for (int at = 0, size = 1; at < n_c; at += size, size = size % kLanes + 1) {
      const int n = std::min(size, n_c - at);
      PairLanes scalar, wide;
      std::memset(&scalar, 0x5a, sizeof scalar);
      std::memset(&wide, 0xa5, sizeof wide);
      gather_pair_lanes<kPeriodic>(s.model, s.state, s.ws, ks.data() + at, n, springs_move,
                                   scalar);
      gather_pair_lanes_avx512<kPeriodic>(s.model, s.state, s.ws, ks.data() + at, n,
                                          springs_move, wide);
      expect_same_lanes(scalar, wide, springs_move ? "springs moving" : "springs still");
    }
  }
}

TEST(PairGather, Avx512LanesHoldTheScalarLanesBits) {
  if (!has_wide_lanes()) GTEST_SKIP() << "no AVX-512 on this CPU";
  check_gather<false>(11);
}

TEST(PairGather, Avx512LanesHoldTheScalarLanesBitsInAPeriodicBox) {
  if (!has_wide_lanes()) GTEST_SKIP() << "no AVX-512 on this CPU";
  check_gather<true>(12);
}

// The updated histories go back to the contacts of lanes [0, n) only, field for field.
TEST(PairGather, Avx512StoreWritesTheBatchsHistoriesOnly) {
  if (!has_wide_lanes()) GTEST_SKIP() << "no AVX-512 on this CPU";
  Scene s(false, 13);
  const int n_c = static_cast<int>(s.state.contacts.size());
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 1; n <= kLanes; ++n) {
    const auto before = s.state.contacts.history;
    int ks[kLanes];
    for (int l = 0; l < kLanes; ++l) ks[l] = (3 * l + n) % n_c;  // lanes past n: never read
    LaneHistories L;
    for (int l = 0; l < kLanes; ++l) {
      L.hx[l] = u(rng), L.hy[l] = u(rng), L.hz[l] = u(rng);
      L.hmx[l] = u(rng), L.hmy[l] = u(rng), L.hmz[l] = u(rng);
      L.he[l] = u(rng);
      L.hs[l] = (l + n) % 2;
    }
    store_pair_histories_avx512(s.state, ks, n, L);
    for (int k = 0; k < n_c; ++k) {
      const contact::ContactHistory& h = s.state.contacts.history[k];
      int lane = -1;
      for (int l = 0; l < n; ++l)
        if (ks[l] == k) lane = l;
      if (lane < 0) {
        EXPECT_EQ(std::memcmp(&h, &before[k], sizeof h), 0) << "contact " << k << ", n = " << n;
        continue;
      }
      EXPECT_EQ(h.xi.x, L.hx[lane]);
      EXPECT_EQ(h.xi.y, L.hy[lane]);
      EXPECT_EQ(h.xi.z, L.hz[lane]);
      EXPECT_EQ(h.m_roll.x, L.hmx[lane]);
      EXPECT_EQ(h.m_roll.y, L.hmy[lane]);
      EXPECT_EQ(h.m_roll.z, L.hmz[lane]);
      EXPECT_EQ(h.e_spring, L.he[lane]);
      EXPECT_EQ(h.is_sliding, L.hs[lane]);
    }
  }
}
#else
TEST(PairGather, Avx512LanesHoldTheScalarLanesBits) {
  GTEST_SKIP() << "this build has no AVX-512 lanes";
}
#endif

}  // namespace
}  // namespace sg
