// Neighbour search (neighbor/neighbor_list.hpp): the candidate list against an O(N^2) search,
// far-apart particles without a domain, pairs at a positive gap below delta_adh, and contact
// history carried across rebuilds.
#include "sandglass/neighbor/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "support/scene.hpp"

namespace sg {
namespace {

using Pair = std::pair<int, int>;

constexpr double kDensity = 3827.0;  // kg/m^3 (alumina); only the masses depend on it

// The engine's list, in its order.
std::vector<Pair> engine_pairs(const State& s) {
  std::vector<Pair> out;
  for (size_t k = 0; k < s.contacts.size(); ++k) out.emplace_back(s.contacts.i[k], s.contacts.j[k]);
  return out;
}

// Every candidate by brute force: particle pairs i < j whose centre distance is below
// R_i + R_j + reach, and walls -(w+1) whose signed distance is below R_i + reach (the definition
// in neighbor_list.hpp, with the same floating-point expressions), sorted by (i, j).
std::vector<Pair> brute_force_pairs(const Model& model, const State& s) {
  const Particles& p = s.particles;
  const double reach = model.max_adhesion_distance + model.skin;
  std::vector<Pair> out;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    for (int w = 0; w < static_cast<int>(model.walls.size()); ++w) {
      const WallFrame wall = wall_frame(model.walls[w], s.time);
      if (dot(p.x[i] - wall.point, wall.normal) < p.radius[i] + reach)
        out.emplace_back(i, -(w + 1));
    }
    for (int j = i + 1; j < n; ++j) {
      const double cut = p.radius[i] + p.radius[j] + reach;
      if (norm2(p.x[i] - p.x[j]) < cut * cut) out.emplace_back(i, j);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The gather index of the workspace matches the list: contacts of i are [i_start[i],
// i_start[i+1]); the slots [j_start[j], j_start[j+1]) belong to exactly the contacts whose partner
// is j and whose i lies in another block of particle_block(n) particles (a pair within one block
// is summed by the force pass itself), in contact order; each wall entry has a slot of its own
// after those, and the other pairs none.
void expect_gather_consistent(const State& s, const Workspace& ws) {
  const int n = static_cast<int>(s.particles.size());
  ASSERT_EQ(ws.i_start.size(), static_cast<size_t>(n + 1));
  ASSERT_EQ(ws.j_start.size(), static_cast<size_t>(n + 1));
  for (int q = 0; q < n; ++q) {
    for (int k = ws.i_start[q]; k < ws.i_start[q + 1]; ++k) ASSERT_EQ(s.contacts.i[k], q);
    std::vector<int> expected, got;
    for (size_t k = 0; k < s.contacts.size(); ++k)
      if (s.contacts.j[k] == q && s.contacts.i[k] / particle_block(n) != q / particle_block(n))
        expected.push_back(static_cast<int>(k));
    for (size_t k = 0; k < s.contacts.size(); ++k)
      if (ws.slot[k] >= ws.j_start[q] && ws.slot[k] < ws.j_start[q + 1]) {
        ASSERT_GE(s.contacts.j[k], 0);
        got.push_back(static_cast<int>(k));
        EXPECT_EQ(ws.slot[k], ws.j_start[q] + static_cast<int>(got.size()) - 1);  // in order
      }
    ASSERT_EQ(got, expected) << "particle " << q;
  }
  ASSERT_EQ(ws.i_start[n], static_cast<int>(s.contacts.size()));
  int next_wall = ws.j_start[n];
  for (size_t k = 0; k < s.contacts.size(); ++k) {
    if (s.contacts.j[k] < 0) {
      EXPECT_EQ(ws.slot[k], next_wall++) << k;
    } else if (ws.slot[k] >= 0) {
      EXPECT_LT(ws.slot[k], ws.j_start[n]) << k;
    }
  }
  EXPECT_EQ(ws.kept_force.size(), static_cast<size_t>(next_wall));
  EXPECT_EQ(ws.kept_torque.size(), static_cast<size_t>(next_wall));
}

Model model_with_walls(double skin, double delta_adh) {
  Model m;
  m.skin = skin;
  m.max_adhesion_distance = delta_adh;
  m.walls.push_back({0, {0, 0, 0}, {0, 0, 1}, {}});  // floor z = 0
  const Vec3 nt{-1.0, 0.3, 0.2};
  m.walls.push_back({0, {0.02, 0, 0}, nt / norm(nt), {}});  // tilted plane cutting the cloud
  m.walls.push_back({0, {0, 0, 1.0}, {0, 0, -1}, {}});      // ceiling far above: no candidates
  return m;
}

// Random polydisperse cloud (radii 0.5 to 1.5 mm, size ratio 3) in a 25 mm cube whose bottom
// reaches below the floor, so particle-particle and particle-wall candidates of every kind exist.
void add_random_cloud(State& s, int n, Vec3 origin, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int q = 0; q < n; ++q) {
    const double r = 0.5e-3 + 1.0e-3 * u(rng);
    const Vec3 x = origin + Vec3{25e-3 * u(rng), 25e-3 * u(rng), -2e-3 + 25e-3 * u(rng)};
    s.particles.add(0, r, kDensity, x, {}, {});
  }
}

// Exact equality with the brute-force search (same candidate definition): 600 particles.
TEST(NeighborList, MatchesBruteForcePolydisperseWithWalls) {
  Model model = model_with_walls(0.2e-3, 1.0e-5);
  State s;
  add_random_cloud(s, 600, {0, 0, 0}, 12345);
  Workspace ws;
  rebuild_neighbors(model, s, ws);
  const std::vector<Pair> got = engine_pairs(s);
  const std::vector<Pair> expected = brute_force_pairs(model, s);
  EXPECT_EQ(got, expected);  // same pairs and already sorted by (i, j)
  expect_gather_consistent(s, ws);
  // the scene is not trivial: many particle pairs, and both near walls have candidates
  const auto n_wall =
      std::count_if(expected.begin(), expected.end(), [](const Pair& pr) { return pr.second < 0; });
  EXPECT_GT(expected.size() - static_cast<size_t>(n_wall), 300u);
  EXPECT_TRUE(std::any_of(expected.begin(), expected.end(),
                          [](const Pair& pr) { return pr.second == -1; }));
  EXPECT_TRUE(std::any_of(expected.begin(), expected.end(),
                          [](const Pair& pr) { return pr.second == -2; }));

  // after moving every particle by up to 1 mm (a rebuild that reuses the workspace)
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (Vec3& x : s.particles.x) x += Vec3{u(rng), u(rng), u(rng)};
  rebuild_neighbors(model, s, ws);
  EXPECT_EQ(engine_pairs(s), brute_force_pairs(model, s));
  expect_gather_consistent(s, ws);
}

// Particles 1e6 m apart (no domain): clusters at the origin, at (1e6, -1e6, 1e6) and at -1e6 in
// x, plus lone particles 1e6 m away. The list still equals the brute-force search, and the hashed
// grid stays linear in N (2N to 4N buckets).
TEST(NeighborList, FarApartParticlesNeedNoDomain) {
  Model model;
  model.skin = 0.2e-3;
  model.max_adhesion_distance = 1.0e-5;
  State s;
  add_random_cloud(s, 100, {0, 0, 0}, 1);
  add_random_cloud(s, 100, {1e6, -1e6, 1e6}, 2);
  add_random_cloud(s, 100, {-1e6, 0, 0}, 3);
  s.particles.add(0, 1e-3, kDensity, {0, 1e6, 0}, {}, {});
  s.particles.add(0, 1e-3, kDensity, {0, 0, -1e6}, {}, {});
  Workspace ws;
  rebuild_neighbors(model, s, ws);
  const std::vector<Pair> expected = brute_force_pairs(model, s);
  EXPECT_EQ(engine_pairs(s), expected);
  expect_gather_consistent(s, ws);
  EXPECT_GT(expected.size(), 20u);
  const size_t n = s.particles.size();
  EXPECT_GE(ws.bucket_start.size(), 2 * n + 1);
  EXPECT_LE(ws.bucket_start.size(), 4 * n + 1);

  // A head-on collision at 0.1 m/s near the origin and the same one near (1e6, -1e6, 1e6):
  // both bounce with the input restitution 0.5. Tolerance 0.01 on each (the engine calibrates e
  // to within 0.005 for this resolution); the two agree to 1e-3, the rounding of positions at
  // 1e6 m (ulp 1.2e-10 m) being 1e-5 of the peak overlap (~1e-5 m).
  test::Sim sim;
  const int mat = sim.add_material(test::alumina());
  sim.set_interactions({test::interaction(mat, mat, 0.5)});
  const double R = 1e-3, v = 0.05, gap = 0.1e-3;
  for (Vec3 o : {Vec3{0, 0, 0}, Vec3{1e6, -1e6, 1e6}}) {
    sim.add_particle(mat, R, o, {v, 0, 0});
    sim.add_particle(mat, R, o + Vec3{2 * R + gap, 0, 0}, {-v, 0, 0});
  }
  sim.init();
  sim.run(static_cast<int64_t>(4.0 * gap / (2 * v) / sim.model.dt));  // well after the bounce
  const Particles& p = sim.state.particles;
  const double e_near = (p.v[1].x - p.v[0].x) / (2 * v);
  const double e_far = (p.v[3].x - p.v[2].x) / (2 * v);
  EXPECT_NEAR(e_near, 0.5, 0.01);
  EXPECT_NEAR(e_far, 0.5, 0.01);
  EXPECT_NEAR(e_far, e_near, 1e-3);
  // the pairs only ever saw each other
  for (size_t k = 0; k < sim.state.contacts.size(); ++k)
    EXPECT_EQ(sim.state.contacts.i[k] / 2, sim.state.contacts.j[k] / 2);
}

// Pairs at a positive gap below delta_adh are candidates even with a negligible skin; pairs
// beyond delta_adh + skin are not. Particle-particle (radii 1 and 2 mm) and particle-wall.
TEST(NeighborList, FindsPairsAtPositiveGapBelowAdhesionDistance) {
  const double delta_adh = 1.0e-5;  // m
  Model model;
  model.skin = 1e-3 * delta_adh;  // 10 nm: the reach is essentially delta_adh
  model.max_adhesion_distance = delta_adh;
  model.walls.push_back({0, {0, 0, 0}, {0, 0, 1}, {}});
  State s;
  // gaps as fractions of delta_adh; pairs 10 mm apart from each other, high above the floor
  const std::vector<double> fractions{0.0, 0.5, 0.99, 1.02, 2.0};
  for (size_t c = 0; c < fractions.size(); ++c) {
    const Vec3 o{0.01 * static_cast<double>(c), 0, 0.05};
    s.particles.add(0, 1e-3, kDensity, o, {}, {});
    s.particles.add(0, 2e-3, kDensity, o + Vec3{0, 3e-3 + fractions[c] * delta_adh, 0}, {}, {});
  }
  // spheres above the floor at the same gaps
  for (size_t c = 0; c < fractions.size(); ++c)
    s.particles.add(0, 1e-3, kDensity,
                    {0.01 * static_cast<double>(c), 0.05, 1e-3 + fractions[c] * delta_adh}, {}, {});
  Workspace ws;
  rebuild_neighbors(model, s, ws);
  std::vector<Pair> expected;
  for (size_t c = 0; c < fractions.size(); ++c)
    if (fractions[c] < 1.0) expected.emplace_back(2 * c, 2 * c + 1);
  const int first_wall_sphere = 2 * static_cast<int>(fractions.size());
  for (size_t c = 0; c < fractions.size(); ++c)
    if (fractions[c] < 1.0) expected.emplace_back(first_wall_sphere + static_cast<int>(c), -1);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(engine_pairs(s), expected);
  EXPECT_EQ(engine_pairs(s), brute_force_pairs(model, s));
}

// needs_rebuild: false until something moved more than skin / 2 (particles or walls).
TEST(NeighborList, NeedsRebuildAfterHalfSkin) {
  Model model;
  model.skin = 0.2e-3;
  // floor rising at 1 mm/s
  model.walls.push_back({0, {0, 0, 0}, {0, 0, 1},
                         motion::make_schedule({motion::Segment::translate(
                             0.0, 1e3, {0, 0, 1e-3}, motion::Frame::world)})});
  State s;
  s.particles.add(0, 1e-3, kDensity, {0, 0, 1e-3}, {}, {});
  s.particles.add(0, 1e-3, kDensity, {2e-3, 0, 1e-3}, {}, {});
  Workspace ws;
  EXPECT_TRUE(needs_rebuild(model, s, ws));  // no list yet
  rebuild_neighbors(model, s, ws);
  EXPECT_FALSE(needs_rebuild(model, s, ws));
  s.particles.x[1].x += 0.45 * model.skin;
  EXPECT_FALSE(needs_rebuild(model, s, ws));
  s.particles.x[1].x += 0.1 * model.skin;  // now 0.55 skin
  EXPECT_TRUE(needs_rebuild(model, s, ws));
  rebuild_neighbors(model, s, ws);
  EXPECT_FALSE(needs_rebuild(model, s, ws));
  s.time += 0.55 * model.skin / 1e-3;  // the wall moved 0.55 skin
  EXPECT_TRUE(needs_rebuild(model, s, ws));
}

// Contact history survives a rebuild for pairs that stay in the list; pairs that left are gone
// and new pairs start with empty history, wherever they fall in the sorted order.
TEST(NeighborList, HistorySurvivesRebuild) {
  const double R = 1e-3;
  Model model;
  model.skin = 0.2e-3;
  model.walls.push_back({0, {0, 0, 0}, {0, 0, 1}, {}});
  State s;
  // 0 on the floor; 1 touching 0; 2 touching 1; 3 far away; 4 touching 2
  s.particles.add(0, R, kDensity, {0, 0, R - 1e-6}, {}, {});
  s.particles.add(0, R, kDensity, {2 * R - 1e-6, 0, R + 0.5e-3}, {}, {});
  s.particles.add(0, R, kDensity, {4 * R - 2e-6, 0, R + 0.5e-3}, {}, {});
  s.particles.add(0, R, kDensity, {0.1, 0, 0.1}, {}, {});
  s.particles.add(0, R, kDensity, {4 * R - 2e-6, 0, 3 * R + 0.5e-3}, {}, {});
  Workspace ws;
  rebuild_neighbors(model, s, ws);
  const std::vector<Pair> before{{0, -1}, {0, 1}, {1, 2}, {2, 4}};
  ASSERT_EQ(engine_pairs(s), before);

  // a distinct history in every contact
  auto history_of = [](int i, int j) {
    contact::ContactHistory h;
    const double a = 1e-7 * (i + 1), b = 1e-7 * (j + 2);
    h.xi = {a, b, a * b * 1e6};
    h.m_roll = {-b, a, 3 * a};
    h.is_sliding = (i + j) % 2 != 0 ? 1 : 0;
    return h;
  };
  for (size_t k = 0; k < s.contacts.size(); ++k) {
    s.contacts.history[k] = history_of(s.contacts.i[k], s.contacts.j[k]);
    s.contacts.F_normal[k] = 1.0 + static_cast<double>(k);
  }

  // move: 0 and 1 shift slightly (stay in contact with each other and the floor); 2 leaves
  // (pairs (1,2) and (2,4) end); 3 comes next to 0 (new pair (0,3), between (0,1) and the end)
  s.particles.x[0] += Vec3{1e-5, -2e-5, 0};
  s.particles.x[1] += Vec3{-1e-5, 1e-5, 0};
  s.particles.x[2] = {0.5, 0.5, 0.5};
  s.particles.x[3] = {1e-5, -2 * R, R + 0.3e-3};  // 0.3 mm above the floor's reach
  rebuild_neighbors(model, s, ws);
  const std::vector<Pair> after{{0, -1}, {0, 1}, {0, 3}};
  ASSERT_EQ(engine_pairs(s), after);
  ASSERT_EQ(engine_pairs(s), brute_force_pairs(model, s));
  // survivors: the very same history, bit for bit
  for (int k : {0, 1}) {
    const contact::ContactHistory want = history_of(s.contacts.i[k], s.contacts.j[k]);
    const contact::ContactHistory& got = s.contacts.history[k];
    EXPECT_EQ(got.xi.x, want.xi.x);
    EXPECT_EQ(got.xi.y, want.xi.y);
    EXPECT_EQ(got.xi.z, want.xi.z);
    EXPECT_EQ(got.m_roll.x, want.m_roll.x);
    EXPECT_EQ(got.m_roll.y, want.m_roll.y);
    EXPECT_EQ(got.m_roll.z, want.m_roll.z);
    EXPECT_EQ(got.is_sliding, want.is_sliding);
    EXPECT_EQ(s.contacts.F_normal[k], 1.0 + k);  // (0,-1) was k = 0, (0,1) k = 1 before too
  }
  // the new pair starts from zero
  const contact::ContactHistory& fresh = s.contacts.history[2];
  EXPECT_EQ(norm(fresh.xi), 0.0);
  EXPECT_EQ(norm(fresh.m_roll), 0.0);
  EXPECT_EQ(fresh.is_sliding, 0);
  EXPECT_EQ(s.contacts.F_normal[2], 0.0);

  // pairs that left and come back later start from zero too: 2 returns next to 1 (and 4)
  s.particles.x[2] = s.particles.x[1] + Vec3{2 * R - 1e-6, 0, 0};
  rebuild_neighbors(model, s, ws);
  const std::vector<Pair> last{{0, -1}, {0, 1}, {0, 3}, {1, 2}, {2, 4}};
  ASSERT_EQ(engine_pairs(s), last);
  ASSERT_EQ(engine_pairs(s), brute_force_pairs(model, s));
  EXPECT_EQ(s.contacts.history[1].xi.y, history_of(0, 1).xi.y);
  for (int k : {3, 4}) {
    EXPECT_EQ(norm(s.contacts.history[k].xi), 0.0) << "k = " << k;
    EXPECT_EQ(norm(s.contacts.history[k].m_roll), 0.0) << "k = " << k;
  }
}

}  // namespace
}  // namespace sg
