// insert: blocks (insert/insert.hpp): the reference's Gaussian sizes, counts that meet the mass
// and its fractions, coarse graining, random sequential placement without overlaps inside the
// regions and off every kind of wall, seeds, refusals, and pouring at a rate during a run.
#include "sandglass/insert/insert.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/frustum.hpp"
#include "sandglass/geometry/mesh_query.hpp"
#include "sandglass/insert/lattice.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/neighbor/neighbor_list.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {
namespace {

constexpr double kPi = std::numbers::pi;

insert::InsertSpec table1(double mass, double k) {
  insert::InsertSpec s;
  s.density = 3827.0;
  s.sizes = {{222e-6, 258e-6, 294e-6}, {0.274, 0.452, 0.274}};
  s.mass = mass;
  s.coarse_grain = k;
  return s;
}

double total_mass(const insert::InsertSpec& s, const std::vector<int64_t>& c) {
  double m = 0.0;
  for (size_t k = 0; k < c.size(); ++k) m += static_cast<double>(c[k]) * s.particle_mass(k);
  return m;
}

// The reference fitted a Gaussian (mean 258 um, std 36 um) and used mean and mean +- std with
// mass fractions 27.4 / 45.2 / 27.4 % (given to 0.1 %).
TEST(InsertSizes, GaussianGivesTheReferenceThreeSizes) {
  const insert::SizeDistribution d = insert::gaussian_three_sizes(258e-6, 36e-6);
  ASSERT_EQ(d.diameters.size(), 3u);
  EXPECT_NEAR(d.diameters[0], 222e-6, 1e-12);
  EXPECT_NEAR(d.diameters[1], 258e-6, 1e-12);
  EXPECT_NEAR(d.diameters[2], 294e-6, 1e-12);
  EXPECT_NEAR(d.mass_fractions[0], 0.274, 5e-4);
  EXPECT_NEAR(d.mass_fractions[1], 0.452, 5e-4);
  EXPECT_NEAR(d.mass_fractions[2], 0.274, 5e-4);
  EXPECT_NEAR(d.mass_fractions[0] + d.mass_fractions[1] + d.mass_fractions[2], 1.0, 1e-15);
}

// 6.72 g at k = 1 (about 2e5 beads) and k = 6: the total within half a particle of the target,
// each size's mass within one of its particles of f_k M, so its realised fraction within
// (m_k + m_max / 2) / M of f_k.
TEST(InsertSizes, MassTargetMeetsTotalAndFractions) {
  for (double k : {1.0, 6.0}) {
    const insert::InsertSpec s = table1(6.72e-3, k);
    const std::vector<int64_t> c = insert::particle_counts(s);
    const double m = total_mass(s, c);
    EXPECT_LE(std::fabs(m - s.mass), 0.5 * s.particle_mass(2)) << "k = " << k;
    for (size_t q = 0; q < 3; ++q) {
      const double mq = static_cast<double>(c[q]) * s.particle_mass(q);
      EXPECT_LE(std::fabs(mq - s.sizes.mass_fractions[q] * s.mass), s.particle_mass(q))
          << "k = " << k << " size " << q;
      // as a fraction of the realised total (which is off by up to half a particle)
      EXPECT_LE(std::fabs(mq / m - s.sizes.mass_fractions[q]),
                (s.particle_mass(q) + 0.5 * s.particle_mass(2)) / m)
          << "k = " << k << " size " << q;
    }
  }
}

// Coarse graining by k: diameters x k, the same mass within a particle, about k^3 fewer.
TEST(InsertSizes, CoarseGrainKeepsTheMassAndScalesDiameters) {
  const insert::InsertSpec fine = table1(6.72e-3, 1.0), coarse = table1(6.72e-3, 6.0);
  const std::vector<double> rf = insert::particle_radii(fine), rc = insert::particle_radii(coarse);
  std::set<double> sizes(rc.begin(), rc.end());
  ASSERT_EQ(sizes.size(), 3u);
  EXPECT_DOUBLE_EQ(*sizes.begin(), 0.5 * 222e-6 * 6.0);
  EXPECT_DOUBLE_EQ(*sizes.rbegin(), 0.5 * 294e-6 * 6.0);
  const double mf = total_mass(fine, insert::particle_counts(fine));
  const double mc = total_mass(coarse, insert::particle_counts(coarse));
  EXPECT_LE(std::fabs(mc - mf), coarse.particle_mass(2));
  EXPECT_NEAR(static_cast<double>(rf.size()) / static_cast<double>(rc.size()), 216.0, 216.0 * 0.01);
}

// A count target: exactly that many, in number fractions f_k / m_k (to one particle each).
TEST(InsertSizes, CountTarget) {
  insert::InsertSpec s = table1(0.0, 1.0);
  s.count = 1001;
  const std::vector<int64_t> c = insert::particle_counts(s);
  EXPECT_EQ(c[0] + c[1] + c[2], 1001);
  double w = 0.0;
  for (size_t q = 0; q < 3; ++q) w += s.sizes.mass_fractions[q] / s.particle_mass(q);
  for (size_t q = 0; q < 3; ++q)
    EXPECT_LE(std::fabs(static_cast<double>(c[q]) -
                        1001.0 * s.sizes.mass_fractions[q] / s.particle_mass(q) / w),
              1.0);
}

// A box of planes, an analytic cylinder standing in it, a mesh box in a corner; the region is
// a box and a cylinder above it (a union).
std::string packing_case(int seed, const std::string& amount = "mass: 2 g") {
  return R"(time: {end: 1.0e-3, step: auto}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
insert:
  - material: glass
    regions:
      - {type: box, min: [-10 mm, -10 mm, 0], max: [10 mm, 10 mm, 12 mm]}
      - {type: cylinder, base: [0, 0, 11 mm], axis: [0, 0, 1], radius: 6 mm, height: 8 mm}
    diameters: [0.8 mm, 1.0 mm, 1.2 mm]
    mass_fractions: [0.3, 0.4, 0.3]
    )" + amount +
         R"(
    seed: )" +
         std::to_string(seed) + R"(
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: glass, point: [-9.5 mm, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: glass, point: [9.5 mm, 0, 0], normal: [-1, 0, 0]}
  - {type: plane, material: glass, point: [0, -9.5 mm, 0], normal: [0, 1, 0]}
  - {type: plane, material: glass, point: [0, 9.5 mm, 0], normal: [0, -1, 0]}
  - {type: cylinder, material: glass, radius: 4 mm, bottom: 0, top: 10 mm}
  - {type: box, material: glass, min: [4.5 mm, 4.5 mm, 0], max: [9 mm, 9 mm, 6 mm]}
)";
}

TEST(InsertPlacement, NoOverlapsInsideTheRegionsOffTheWalls) {
  const Case c = load_case_text(packing_case(1), "packing.yaml", ".");
  const Particles& p = c.state.particles;
  ASSERT_EQ(c.inserted.size(), 1u);
  EXPECT_EQ(static_cast<size_t>(c.inserted[0].count), p.size());
  ASSERT_GT(p.size(), 1000u);
  // total mass within half a particle of 2 g; fractions within one particle of the targets
  double m = 0.0;
  std::map<double, double> by_size;
  for (size_t q = 0; q < p.size(); ++q) m += p.mass[q], by_size[2.0 * p.radius[q]] += p.mass[q];
  const double m_big = 2500.0 * kPi / 6.0 * 1.2e-3 * 1.2e-3 * 1.2e-3;  // kg
  EXPECT_LE(std::fabs(m - 2e-3), 0.5 * m_big);
  EXPECT_NEAR(c.inserted[0].mass, m, 1e-15);
  const double want[] = {0.3, 0.4, 0.3};
  int q = 0;
  for (const auto& [d, mk] : by_size)
    EXPECT_LE(std::fabs(mk / m - want[q++]), 1.5 * m_big / m) << d;
  // brute force: no pair overlaps
  int64_t overlaps = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j)
      if (norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j]) ++overlaps;
  EXPECT_EQ(overlaps, 0);
  // each sphere wholly inside the box or the cylinder
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = p.x[i];
    const double r = p.radius[i];
    const bool in_box = x.x - r >= -10e-3 && x.x + r <= 10e-3 && x.y - r >= -10e-3 &&
                        x.y + r <= 10e-3 && x.z - r >= 0.0 && x.z + r <= 12e-3;
    const bool in_cyl = std::hypot(x.x, x.y) <= 6e-3 - r && x.z >= 11e-3 + r && x.z <= 19e-3 - r;
    EXPECT_TRUE(in_box || in_cyl) << "particle " << i;
  }
  // off every wall: planes on their open side, the analytic cylinder and every mesh triangle
  // (brute force) at least a radius away
  const Model& model = c.model;
  ASSERT_EQ(model.walls.size(), 7u);
  int64_t touching = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t w = 0; w < 5; ++w)
      if (dot(p.x[i] - model.walls[w].point, model.walls[w].normal) < p.radius[i]) ++touching;
    const Wall& cyl = model.walls[5];
    ASSERT_TRUE(cyl.is_frustum);
    if (geometry::frustum_closest(p.x[i], cyl.point, cyl.normal, cyl.r0, cyl.z0, cyl.r1, cyl.z1)
            .dist < p.radius[i])
      ++touching;
    const geometry::TriangleMesh& mesh = model.meshes[model.walls[6].mesh];
    for (int t = 0; t < mesh.n_triangles(); ++t)
      if (geometry::mesh_candidate(mesh, t, p.x[i]).dist2 < p.radius[i] * p.radius[i]) ++touching;
  }
  EXPECT_EQ(touching, 0);
  // some particles do sit close to the cylinder and the mesh (the test is not vacuous)
  int64_t near_cyl = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (std::fabs(std::hypot(p.x[i].x, p.x[i].y) - 4e-3) < p.radius[i] + 0.3e-3 && p.x[i].z < 10e-3)
      ++near_cyl;
  EXPECT_GT(near_cyl, 10);
  // ids in order
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.id[i], static_cast<int64_t>(i));
}

TEST(InsertPlacement, SameSeedSameParticlesOtherSeedOthers) {
  const Case a = load_case_text(packing_case(7), "a.yaml", ".");
  const Case b = load_case_text(packing_case(7), "b.yaml", ".");
  const Case d = load_case_text(packing_case(8), "d.yaml", ".");
  EXPECT_EQ(state_hash(a.state), state_hash(b.state));
  EXPECT_EQ(a.state.particles.radius, b.state.particles.radius);
  EXPECT_NE(state_hash(a.state), state_hash(d.state));
  ASSERT_FALSE(d.state.particles.x.empty());
  EXPECT_NE(a.state.particles.x[0].x, d.state.particles.x[0].x);
}

TEST(InsertPlacement, CountTargetPlacesThatMany) {
  const Case c = load_case_text(packing_case(1, "count: 300"), "count.yaml", ".");
  EXPECT_EQ(c.state.particles.size(), 300u);
}

TEST(InsertPlacement, RegionTooSmallIsRefusedNamingTheKey) {
  try {
    (void)load_case_text(packing_case(1, "mass: 200 g"), "full.yaml", ".");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("full.yaml:13"), std::string::npos) << m;
    EXPECT_NE(m.find("insert[0].mass"), std::string::npos) << m;
    EXPECT_NE(m.find("no room"), std::string::npos) << m;
  }
}

// Pouring: 1 g at 20 g/s in batches every 5 ms from t = 2 ms into an open-topped box. After the
// batch at t_b = start + b interval the poured mass is the schedule's rate (t_b - start +
// interval), to one particle above; the last batch comes at start + (ceil(M / (rate
// interval)) - 1) interval, and then the mass is the block's whole mass.
TEST(InsertPour, MassFollowsTheRate) {
  const std::string text = R"(time: {end: 0.06, step: auto}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.5, static_friction: 0.3}
insert:
  - material: glass
    regions: [{type: box, min: [-5 mm, -5 mm, 10 mm], max: [5 mm, 5 mm, 20 mm]}]
    diameters: [1.0 mm, 1.2 mm]
    mass_fractions: [0.5, 0.5]
    mass: 1 g
    velocity: [0, 0, -0.2]
    rate: 20 g/s
    interval: 5 ms
    start: 2 ms
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
)";
  Case c = load_case_text(text, "pour.yaml", ".");
  ASSERT_EQ(c.pours.specs.size(), 1u);
  EXPECT_EQ(c.state.particles.size(), 0u);
  const double rate = 20e-3, interval = 5e-3, start = 2e-3;
  double m_all = 0.0;
  for (double r : c.pours.radii[0]) m_all += 2500.0 * 4.0 / 3.0 * kPi * r * r * r;
  const double m_big = 2500.0 * 4.0 / 3.0 * kPi * 0.6e-3 * 0.6e-3 * 0.6e-3;
  EXPECT_LE(std::fabs(m_all - 1e-3), 0.5 * m_big);
  Model& model = c.model;
  State& s = c.state;
  Workspace ws;
  insert::pour_due(model, c.pours, s);
  initialize(model, s, ws);
  double t_full = -1.0, worst_balance = 0.0;
  int64_t last_batches = 0;
  size_t checked = 0;  // particles already in place before the last batch
  int overlaps = 0, batches_checked = 0;
  while (s.time < model.t_end) {
    if (insert::pour_due(model, c.pours, s) > 0) {
      // no particle of the new batch overlaps one already resting (or falling), nor another new
      // one: the batch is placed against the state as it is now
      const Particles& p = s.particles;
      for (size_t q = checked; q < p.size(); ++q)
        for (size_t o = 0; o < q; ++o)
          if (norm(p.x[q] - p.x[o]) < p.radius[q] + p.radius[o]) ++overlaps;
      if (checked > 0) ++batches_checked;
      checked = p.size();
      rebuild_neighbors(model, s, ws);
    }
    worst_balance = std::max(worst_balance, std::fabs(energy_balance(model, s)));
    const InsertProgress& g = s.inserts[0];
    if (g.batches != last_batches) {
      last_batches = g.batches;
      const double scheduled = std::min(rate * (s.time - start + interval), m_all);
      EXPECT_GE(g.mass, scheduled - rate * model.dt) << "t = " << s.time;
      EXPECT_LT(g.mass, scheduled + m_big + rate * model.dt) << "t = " << s.time;
      EXPECT_LE(std::fabs(s.time - (start + static_cast<double>(g.batches - 1) * interval)),
                model.dt);
      if (g.next == static_cast<int64_t>(c.pours.radii[0].size()) && t_full < 0.0) t_full = s.time;
    }
    step(model, s, ws);
  }
  const double n_batches = std::ceil(1e-3 / (rate * interval) - 1e-9);
  EXPECT_NEAR(t_full, start + (n_batches - 1.0) * interval, model.dt);
  EXPECT_EQ(overlaps, 0);
  EXPECT_GE(batches_checked, 2);  // batches placed among particles poured before them
  EXPECT_EQ(s.particles.size(), c.pours.radii[0].size());
  EXPECT_EQ(s.inserts[0].short_batches, 0);
  for (size_t i = 0; i < s.particles.size(); ++i)
    EXPECT_EQ(s.particles.id[i], static_cast<int64_t>(i));
  EXPECT_TRUE(insert::pour_warnings(c.pours, s).empty());
  // the energy the batches bring is booked as external work, so the ledger stays closed: the
  // worst |balance| below 1 % of dissipated + external (the integrator's error at the default
  // 0.2 T_R step; energy_balance_test has 1e-3 at 0.05 T_R)
  const double scale = s.energy.dissipated + std::fabs(s.energy.external_work);
  std::printf(
      "[ measured ] pour: external work %.4g J, dissipated %.4g J, worst |balance| %.3g J "
      "(%.3g of their sum)\n",
      s.energy.external_work, s.energy.dissipated, worst_balance, worst_balance / scale);
  EXPECT_GT(s.energy.external_work, 0.0);
  EXPECT_LT(worst_balance, 1e-2 * scale);
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

// A pour of 40 spheres (r = 1 mm) into a box of side `side` above a floor, in code.
struct SmallPour {
  Model model;
  State state;
  insert::Pours pours;
  SmallPour(double side, const std::string& phase) {
    model.gravity = {0, 0, -9.80665};
    model.dt = 1e-5;
    Wall floor;
    floor.material = 0;
    floor.point = {0, 0, 0};
    floor.normal = {0, 0, 1};
    model.walls.push_back(floor);
    insert::InsertSpec s;
    s.key = "insert[0]";
    s.density = 2500.0;
    s.sizes = {{2e-3}, {1.0}};
    s.count = 40;
    s.rate = 1.0;  // kg/s: everything in the first batch
    s.interval = 1e-3;
    s.phase = phase;
    Region box;
    box.min = {0, 0, 0};
    box.max = {side, side, side};
    s.regions = {box};
    pours.specs.push_back(s);
    pours.radii.push_back(insert::particle_radii(s));
    state.inserts = insert::initial_progress(pours);
  }
};

// phase: NAME waits for start_phase (the phase runner's hook), then pours at that time.
TEST(InsertPour, PhaseStartIsTheHook) {
  SmallPour p(20e-3, "fill");
  p.state.time = 0.5;
  EXPECT_EQ(insert::pour_due(p.model, p.pours, p.state), 0);
  EXPECT_EQ(p.state.particles.size(), 0u);
  const std::vector<std::string> w = insert::pour_warnings(p.pours, p.state);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("phase 'fill' never started"), std::string::npos) << w[0];
  insert::start_phase(p.pours, p.state, "settle", 0.5);  // another phase: nothing
  EXPECT_EQ(insert::pour_due(p.model, p.pours, p.state), 0);
  insert::start_phase(p.pours, p.state, "fill", 0.5);
  EXPECT_EQ(p.state.inserts[0].start_time, 0.5);
  EXPECT_EQ(insert::pour_due(p.model, p.pours, p.state), 40);
  EXPECT_TRUE(insert::pour_warnings(p.pours, p.state).empty());
  // new particles start with their weight as force
  EXPECT_DOUBLE_EQ(p.state.particles.f[0].z, -9.80665 * p.state.particles.mass[0]);
}

// A region that holds fewer than the pour's particles: a short batch, the rest waits, and the
// run's end reports the shortfall.
TEST(InsertPour, FullRegionEndsShortWithAWarning) {
  SmallPour p(5e-3, "");  // room for a handful of 2 mm spheres
  EXPECT_GT(insert::pour_due(p.model, p.pours, p.state), 0);
  const InsertProgress& g = p.state.inserts[0];
  EXPECT_LT(g.next, 40);
  EXPECT_EQ(g.short_batches, 1);
  p.state.time = 1e-3;  // the next batch finds the region as full (nothing fell)
  (void)insert::pour_due(p.model, p.pours, p.state);
  EXPECT_EQ(g.batches, 2);
  EXPECT_EQ(g.short_batches, 2);
  EXPECT_EQ(static_cast<size_t>(g.next), p.state.particles.size());
  const std::vector<std::string> w = insert::pour_warnings(p.pours, p.state);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("ends short"), std::string::npos) << w[0];
}

// The lattice capacity rule: the first and last sites r + jitter inside the faces.
TEST(Lattice, SitesAlongAnAxisAndTheFillStopsAtItsCount) {
  EXPECT_EQ(insert::lattice_sites(10.0, 1.0, 0.0, 2.0), 5.0);  // centres 1, 3, 5, 7, 9
  EXPECT_EQ(insert::lattice_sites(9.99, 1.0, 0.0, 2.0), 4.0);  // the fifth would poke out
  EXPECT_EQ(insert::lattice_sites(10.0, 1.0, 0.5, 2.0), 4.0);  // jitter takes room at both ends
  EXPECT_LE(insert::lattice_sites(1.5, 1.0, 0.0, 2.0), 0.0);   // not one particle
  insert::LatticeFill f;
  f.density = 1000.0;
  f.radii = {1.0};
  f.weights = {1.0};
  f.lo = {0, 0, 0};
  f.spacing = 2.0;
  f.nx = f.ny = f.nz = 5;
  f.count = 7;
  Particles p;
  insert::place_lattice(f, p);
  ASSERT_EQ(p.size(), 7u);  // the first row of 5, then 2 of the next, x fastest
  EXPECT_EQ(p.x[0].x, 1.0);
  EXPECT_EQ(p.x[4].x, 9.0);
  EXPECT_EQ(p.x[5].y, 3.0);
  for (size_t q = 0; q < p.size(); ++q) {
    EXPECT_EQ(p.x[q].z, 1.0);
    EXPECT_NEAR(p.mass[q], 1000.0 * 4.0 / 3.0 * std::numbers::pi, 1e-9);
  }
  // two sizes by mass 1 : 1 and radii 1 : 2 are 8 : 1 by number
  f.radii = {1.0, 2.0};
  f.weights = {0.5, 0.5};
  f.spacing = 4.0;
  f.nx = f.ny = f.nz = 30;
  f.count = 30 * 30 * 30;  // every site
  f.jitter = 0.0;
  Particles q2;
  insert::place_lattice(f, q2);
  ASSERT_EQ(q2.size(), 27000u);
  size_t small = 0;
  for (double r : q2.radius) small += r == 1.0;
  EXPECT_NEAR(static_cast<double>(small) / 27000.0, 8.0 / 9.0,
              0.01);  // about 5 sd of 27000 draws (sd 0.0019)
}

}  // namespace
}  // namespace sg
