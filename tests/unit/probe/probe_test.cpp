// Probes (probe/probe.hpp) on known states, and probes.csv from a run:
//  - mass of a cubic lattice in a box region (exact count of centres);
//  - a region attached to a rotating wall follows it;
//  - bulk density of a cubic lattice: packing fraction pi/6 for a region of whole cells, and for
//    one whose faces cut spheres through their centres (halves, quarters, eighths: exact for the
//    product rule); a spherical cap against its formula;
//  - surface profile of a known arrangement;
//  - the floor's normal force under a resting bed = its weight (1e-6 relative), stress = force /
//    area, and the rows of probes.csv (header, times, intervals, the end).
#include "sandglass/probe/probe.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// n^3 spheres of radius r at spacing d, the first centre at origin + (d/2, d/2, d/2)
State lattice(int n, double r, double d, double rho, Vec3 origin = {}) {
  State s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        s.particles.add(0, r, rho, origin + Vec3{(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, {},
                        {});
  return s;
}

Region box(Vec3 lo, Vec3 hi) {
  Region g;
  g.kind = Region::Kind::box;
  g.min = lo;
  g.max = hi;
  return g;
}

TEST(Probe, MassOfALatticeInABox) {
  const double r = 0.5e-3, d = 2e-3, rho = 2500.0;
  const State s = lattice(5, r, d, rho);
  const Model m;
  const double one = rho * 4.0 / 3.0 * kPi * r * r * r;
  // centres at 1, 3, 5, 7, 9 mm: the box [2, 8] x [0, 4] x [4.5, 7.5] mm holds 3 x 2 x 2 of them
  const double got = probe::mass_in(m, s, box({2e-3, 0, 4.5e-3}, {8e-3, 4e-3, 7.5e-3}));
  EXPECT_NEAR(got, 12.0 * one, 1e-14 * 12.0 * one);
  // a cylinder about z through (5, 5) mm of radius 2.1 mm holds the centre column and its 4
  // neighbours at 2 mm (not the diagonals at 2.83 mm), over the full height: 5 x 5 spheres
  Region cyl;
  cyl.kind = Region::Kind::cylinder;
  cyl.base = {5e-3, 5e-3, 0};
  cyl.axis = {0, 0, 1};
  cyl.radius = 2.1e-3;
  cyl.height = 10e-3;
  EXPECT_NEAR(probe::mass_in(m, s, cyl), 25.0 * one, 1e-14 * 25.0 * one);
}

TEST(Probe, AttachedRegionFollowsARotatingWall) {
  // wall 0 turns by 90 degrees about z through the origin during [0, 1] s
  Model m;
  Wall w;
  w.point = {};
  w.normal = {0, 0, 1};
  w.motion =
      motion::make_schedule({motion::Segment::rotate(0.0, 1.0, {0, 0, 1}, {0, 0, 0}, kPi / 2.0)});
  m.walls.push_back(w);
  State s;
  s.particles.add(0, 1e-4, 1000.0, {2e-3, 0, 0}, {}, {});  // on +x
  s.particles.add(0, 1e-4, 2000.0, {0, 2e-3, 0}, {}, {});  // on +y
  s.wall_offset.assign(1, 0.0);
  const Region g = box({1e-3, -0.5e-3, -0.5e-3}, {3e-3, 0.5e-3, 0.5e-3});  // around +x
  const double m0 = s.particles.mass[0], m1 = s.particles.mass[1];
  s.time = 0.0;
  EXPECT_EQ(probe::mass_in(m, s, g, 0), m0);
  EXPECT_EQ(probe::mass_in(m, s, g, -1), m0);
  s.time = 1.0;  // the wall (and the region with it) now points along +y
  EXPECT_EQ(probe::mass_in(m, s, g, 0), m1);
  EXPECT_EQ(probe::mass_in(m, s, g, -1), m0);  // a fixed region does not move
  s.time = 0.5;  // half way (smootherstep: 45 degrees): neither centre is in the turned box
  EXPECT_EQ(probe::mass_in(m, s, g, 0), 0.0);
}

TEST(Probe, BulkDensityOfACubicLatticeIsPiOverSix) {
  const double r = 0.5e-3, d = 1e-3, rho = 2500.0;
  const State s = lattice(6, r, d, rho);
  const Model m;
  // whole cells: [1, 5] mm in each direction (4^3 cells, no sphere cut)
  const probe::BulkDensity whole =
      probe::bulk_density(m, s, box({1e-3, 1e-3, 1e-3}, {5e-3, 5e-3, 5e-3}));
  EXPECT_NEAR(whole.packing_fraction, kPi / 6.0, 1e-14);
  EXPECT_NEAR(whole.density, rho * kPi / 6.0, 1e-14 * rho);
  // faces through sphere centres (1.5 and 4.5 mm): halves on faces, quarters on edges, eighths
  // at corners; still 3^3 cells of solid
  const probe::BulkDensity cut =
      probe::bulk_density(m, s, box({1.5e-3, 1.5e-3, 1.5e-3}, {4.5e-3, 4.5e-3, 4.5e-3}));
  EXPECT_NEAR(cut.packing_fraction, kPi / 6.0, 1e-14);
}

TEST(Probe, SphericalCapVolume) {
  // a sphere cut by one face: the part inside is the cap of height h = r + d,
  // V = pi h^2 (3 r - h) / 3
  const double r = 1.0;
  const Region g = box({0, -10, -10}, {10, 10, 10});
  for (double dd : {-0.9, -0.3, 0.0, 0.4, 0.95}) {
    const double h = r + dd;
    EXPECT_NEAR(g.sphere_volume_inside({dd, 0, 0}, r), kPi * h * h * (3.0 * r - h) / 3.0, 1e-14)
        << dd;
  }
  EXPECT_EQ(g.sphere_volume_inside({-1.0, 0, 0}, r), 0.0);
  EXPECT_NEAR(g.sphere_volume_inside({5, 0, 0}, r), 4.0 / 3.0 * kPi, 1e-15);
}

TEST(Probe, SurfaceProfileOfAKnownArrangement) {
  // bins of 1 mm over x in [0, 4] mm; columns of spheres of radius 0.25 mm
  State s;
  auto add = [&](double x, double z) { s.particles.add(0, 0.25e-3, 1000.0, {x, 0, z}, {}, {}); };
  add(0.5e-3, 0.25e-3);
  add(0.6e-3, 0.75e-3);  // bin 0: top at 1.0 mm
  add(1.5e-3, 0.25e-3);  // bin 1: 0.5 mm
  // bin 2 empty
  add(3.2e-3, 2.0e-3);
  add(3.9e-3, 1.0e-3);  // bin 3: 2.25 mm
  add(3.5e-3, 9.0e-3);  // outside the region (z above 5 mm): not counted
  const Model m;
  const probe::SurfaceProfile p =
      probe::surface_profile(m, s, box({0, -1e-3, 0}, {4e-3, 1e-3, 5e-3}), {1, 0, 0}, {0, 0, 1}, 4);
  ASSERT_EQ(p.height.size(), 4u);
  EXPECT_NEAR(p.centre[0], 0.5e-3, 1e-18);
  EXPECT_NEAR(p.centre[3], 3.5e-3, 1e-18);
  EXPECT_NEAR(p.height[0], 1.0e-3, 1e-18);
  EXPECT_NEAR(p.height[1], 0.5e-3, 1e-18);
  EXPECT_TRUE(std::isnan(p.height[2]));
  EXPECT_NEAR(p.height[3], 2.25e-3, 1e-18);
}

// ---------------------------------------------------------------- in a run: probes.csv

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A bed of 2 x 2 columns of 3 spheres on a floor (gaps between the columns, so no friction or
// arching takes load off the floor), e = 0.1, settled until the kinetic energy per particle is
// below 1e-26 J for 2 ms (a residual speed of ~1e-9 m/s: accelerations far below 1e-6 g), then
// 0.5 ms more. The floor carries the bed's weight.
const char* const kBed = R"(time: {step: 2.0e-6}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 0.1, static_friction: 0.0}
particles:
  - {material: glass, radius: 1 mm, position: [0, 0, 1 mm]}
  - {material: glass, radius: 1 mm, position: [0, 0, 3 mm]}
  - {material: glass, radius: 1 mm, position: [0, 0, 5 mm]}
  - {material: glass, radius: 1 mm, position: [3 mm, 0, 1 mm]}
  - {material: glass, radius: 1 mm, position: [3 mm, 0, 3 mm]}
  - {material: glass, radius: 1 mm, position: [3 mm, 0, 5 mm]}
  - {material: glass, radius: 1 mm, position: [0, 3 mm, 1 mm]}
  - {material: glass, radius: 1 mm, position: [0, 3 mm, 3 mm]}
  - {material: glass, radius: 1 mm, position: [0, 3 mm, 5 mm]}
  - {material: glass, radius: 1 mm, position: [3 mm, 3 mm, 1 mm]}
  - {material: glass, radius: 1 mm, position: [3 mm, 3 mm, 3 mm]}
  - {material: glass, radius: 1 mm, position: [3 mm, 3 mm, 5 mm]}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
probes:
  - {name: floor, type: wall_force, wall: 0, component: normal}
  - {name: floor_z, type: wall_force, wall: 0, component: z, interval: 0.4 ms}
  - {name: floor_stress, type: wall_stress, wall: 0, area: 2 cm^2}
  - {name: lower, type: mass, region: {type: box, min: [-2 mm, -2 mm, 0], max: [5 mm, 5 mm, 2 mm]}}
  - {name: bed, type: bulk_density, region: {type: box, min: [-1 mm, -1 mm, 0], max: [4 mm, 4 mm, 6 mm]}}
  - {name: top, type: surface_profile, region: {type: box, min: [-1.5 mm, -1.5 mm, 0], max: [4.5 mm, 4.5 mm, 8 mm]}, axis: [1, 0, 0], up: [0, 0, 1], bins: 2}
phases:
  - name: settle
    until: {settled: {kinetic_energy_per_particle: 1.0e-26 J, for: 2 ms}}
    max_duration: 0.5 s
  - {name: rest, duration: 0.5 ms}
output: {interval: 1 ms, particles_csv: false, contacts_csv: false, vtk: false}
checkpoint: {enabled: false}
)";

TEST(ProbeRun, RestingBedWeighsOnTheFloorAndProbesCsvHasItsRows) {
  const fs::path dir = fs::temp_directory_path() / ("sg_probe_" + std::to_string(getpid()));
  fs::remove_all(dir);
  Case c = load_case_text(kBed, "bed.yaml", ".");
  ASSERT_EQ(c.probes.size(), 6u);
  EXPECT_EQ(c.probes[0].interval, c.output.interval);  // default
  RunOptions o;
  o.out_dir = dir.string();
  o.threads = 1;
  o.progress = false;
  const RunSummary s = run_case(c, o);
  ASSERT_EQ(s.status, "completed") << s.message;
  ASSERT_EQ(s.phases.size(), 2u);
  EXPECT_EQ(s.phases[0].end_reason, "settled");
  EXPECT_FALSE(fs::exists(dir / "probes.csv.part"));
  const std::string csv = slurp(dir / "probes.csv");
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,probe,value");
  // last value and times of each row name
  std::map<std::string, double> last;
  std::map<std::string, std::vector<double>> times;
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.rfind(',');
    ASSERT_NE(a, b) << line;
    const double t = std::stod(line.substr(0, a));
    const std::string name = line.substr(a + 1, b - a - 1);
    last[name] = std::stod(line.substr(b + 1));
    times[name].push_back(t);
  }
  // every row name the checks below read is there (a missing one must fail, not read as 0)
  for (const char* k : {"floor", "floor_z", "floor_stress", "lower", "bed", "bed.packing_fraction",
                        "top[0]", "top[1]", "top.x[0]", "top.x[1]"})
    ASSERT_EQ(last.count(k), 1u) << "no probes.csv rows named " << k;
  double weight = 0.0;
  for (size_t q = 0; q < c.state.particles.size(); ++q)
    weight += c.state.particles.mass[q] * 9.80665;
  const double one = c.state.particles.mass[0];
  std::printf(
      "resting bed: floor force %.12g N, weight %.12g N, relative error %.2e; settled at "
      "t = %.4g s\n",
      last.at("floor"), weight, (last.at("floor") - weight) / weight, s.phases[0].end_s);
  EXPECT_NEAR(last.at("floor"), weight, 1e-6 * weight);
  EXPECT_NEAR(last.at("floor_z"), -weight, 1e-6 * weight);  // the force on the floor points down
  EXPECT_NEAR(last.at("floor_stress"), last.at("floor") / 2e-4, 1e-12 * last.at("floor_stress"));
  EXPECT_NEAR(last.at("lower"), 4.0 * one, 1e-12 * one);
  // the bed region holds the 12 spheres whole: 12 (4/3 pi r^3) / (5 x 5 x 6 mm^3), less the
  // overlaps of the settled contacts (a few microns), so to 1e-3 relative
  const double pf = 12.0 * 4.0 / 3.0 * kPi * 1e-9 / (5e-3 * 5e-3 * 6e-3);
  EXPECT_NEAR(last.at("bed.packing_fraction"), pf, 1e-3 * pf);
  EXPECT_NEAR(last.at("bed"), 2500.0 * last.at("bed.packing_fraction"), 1e-9 * last.at("bed"));
  // profile: two bins of 3 mm along x, tops near 6 mm (squeezed by the contacts)
  EXPECT_NEAR(last.at("top[0]"), 6e-3, 2e-5);
  EXPECT_NEAR(last.at("top[1]"), 6e-3, 2e-5);
  EXPECT_NEAR(last.at("top.x[0]"), 0.0, 1e-15);
  EXPECT_NEAR(last.at("top.x[1]"), 3e-3, 1e-15);
  // rows at t = 0, every interval (1 ms: floor; 0.4 ms: floor_z) and at the end
  const std::vector<double>& tf = times.at("floor");
  const std::vector<double>& tz = times.at("floor_z");
  ASSERT_GE(tf.size(), 3u);
  ASSERT_GE(tz.size(), 3u);
  EXPECT_EQ(tf.front(), 0.0);
  EXPECT_NEAR(tf[1], 1e-3, 1e-12);
  EXPECT_NEAR(tz[1], 0.4e-3, 1e-12);
  EXPECT_NEAR(tf.back(), s.simulated_time, 1e-13);
  EXPECT_NEAR(tz.back(), s.simulated_time, 1e-13);
  EXPECT_GT(tz.size(), 2 * tf.size() - 3);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace sg
