// Throughput of one time step on a settled packing: particle-steps per second and bytes per
// particle (state + workspace, by vector capacity). Run: build/release/bench/sandglass_bench
//   SettledLattice/N: simple cubic lattice of N alumina spheres (d = 1.5 mm, Table 1 contact
//     model with Type C rolling and adhesion), 0.1 % pre-overlap, in a box of 5 plane walls,
//     under gravity: about 6 contacts a particle, static, as in a settled bed.
//   PeerPacking/N: the settled packings of ../shared/peers/data (CASE.md, closed floor), the
//     state the LIGGGHTS/LAMMPS discharge runs start from.
//   PeriodicLattice/N: the scaling curve (issue 9 item 3): a simple cubic lattice of n^3 ~ N of
//     the same spheres (0.1 % pre-overlap, same contact model) filling a box periodic in x, y and
//     z, no walls, no gravity: every particle has 6 contacts, 3 of them through a face for the
//     outer layers, and the density is the same at every N, so particle-steps/s should not
//     depend on N (run N = 1e4, 1e5, 1e6: --benchmark_filter=PeriodicLattice).
//   InsertRandomPacking/N: random sequential placement (insert/insert.hpp) of N spheres of the
//     Table 1 sizes x 6 (coarse grain) in a cube of 6 plane walls, at a solid fraction of 0.25.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "sandglass/insert/insert.hpp"
#include "support/scene.hpp"

namespace sg {
namespace {

void setup_model(test::Sim& sim, bool with_adhesion) {
  const int a = sim.add_material(test::alumina());
  InteractionDef d = test::interaction(a, a, 0.38, 0.34);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.13;
  if (with_adhesion) {
    d.adhesion = contact::AdhesionModel::constant;
    d.adhesion_params.f_adh = 0.015;
    d.adhesion_distance = 1e-8;
  }
  sim.model.gravity = {0, 0, -9.81};
  sim.set_interactions({d});
}

size_t bytes_in_use(const State& s, const Workspace& ws) {
  size_t bytes = 0;
  const auto b = [&](const auto& v) { bytes += v.capacity() * sizeof(v[0]); };
  Particles::each_array(s.particles, b);
  Contacts::each_array(s.contacts, b);
  Contacts::each_array(ws.spare, b);  // the list before the last rebuild, kept for its storage
  b(ws.cell), b(ws.bucket_start), b(ws.bucket_particle), b(ws.count), b(ws.x_at_build);
  b(ws.i_start), b(ws.j_start), b(ws.slot), b(ws.kept_force), b(ws.kept_torque), b(ws.v_eval);
  b(ws.w_eval);
  return bytes;
}

void run_bench(benchmark::State& bs, test::Sim& sim) {
  sim.dt_override = 1.0e-5;  // the peers' step (CASE.md)
  sim.init();
  sim.run(20);  // let histories build
  for (auto _ : bs) step(sim.model, sim.state, sim.ws);
  const double n = static_cast<double>(sim.state.particles.size());
  bs.counters["particle_steps_per_s"] =
      benchmark::Counter(n * static_cast<double>(bs.iterations()), benchmark::Counter::kIsRate);
  bs.counters["bytes_per_particle"] = static_cast<double>(bytes_in_use(sim.state, sim.ws)) / n;
  // peak resident memory of the whole process over N (run one size alone for its own figure:
  // --benchmark_filter=SettledLattice/1000000)
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  bs.counters["peak_rss_bytes_per_particle"] = static_cast<double>(ru.ru_maxrss) * 1024.0 / n;
  size_t active = 0;
  for (char c : sim.state.contacts.is_active) active += c != 0;
  bs.counters["contacts_per_particle"] = static_cast<double>(active) / n;
}

void SettledLattice(benchmark::State& bs) {
  const int n_target = static_cast<int>(bs.range(0));
  test::Sim sim;
  setup_model(sim, true);
  const double R = 0.75e-3, s = 2.0 * R * (1.0 - 1e-3);
  const int nx = static_cast<int>(std::ceil(std::cbrt(n_target / 2.0)));  // 2:1 tall column
  const int a = 0;
  int made = 0;
  for (int iz = 0; made < n_target; ++iz)
    for (int iy = 0; iy < nx && made < n_target; ++iy)
      for (int ix = 0; ix < nx && made < n_target; ++ix, ++made)
        sim.add_particle(a, R, {ix * s, iy * s, R * (1.0 - 1e-3) + iz * s});
  const double w = (nx - 1) * s + 2.0 * R * (1.0 - 1e-3);
  sim.add_plane(a, {0, 0, 0}, {0, 0, 1});
  sim.add_plane(a, {-R, 0, 0}, {1, 0, 0});
  sim.add_plane(a, {w - R, 0, 0}, {-1, 0, 0});
  sim.add_plane(a, {0, -R, 0}, {0, 1, 0});
  sim.add_plane(a, {0, w - R, 0}, {0, -1, 0});
  run_bench(bs, sim);
}
BENCHMARK(SettledLattice)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

void PeriodicLattice(benchmark::State& bs) {
  const int side = static_cast<int>(std::lround(std::cbrt(static_cast<double>(bs.range(0)))));
  test::Sim sim;
  setup_model(sim, true);
  sim.model.gravity = {0, 0, 0};
  const double R = 0.75e-3, s = 2.0 * R * (1.0 - 1e-3);
  for (int iz = 0; iz < side; ++iz)
    for (int iy = 0; iy < side; ++iy)
      for (int ix = 0; ix < side; ++ix)
        sim.add_particle(0, R, {(ix + 0.5) * s, (iy + 0.5) * s, (iz + 0.5) * s});
  sim.model.has_domain = true;
  sim.model.domain_min = {0, 0, 0};
  sim.model.domain_max = {side * s, side * s, side * s};
  set_periodic(sim.model, true, true, true);
  run_bench(bs, sim);
}
BENCHMARK(PeriodicLattice)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

void PeerPacking(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  const std::string path =
      std::string(SANDGLASS_SHARED_DIR) + "/peers/data/packing_" + std::to_string(n) + ".data";
  std::ifstream in(path);
  if (!in) {
    bs.SkipWithError(("no " + path).c_str());
    return;
  }
  test::Sim sim;
  setup_model(sim, false);  // CASE.md: no adhesion
  std::string line;
  while (std::getline(in, line) && line.rfind("Atoms", 0) != 0) {
  }
  int id, type;
  double d, rho, x, y, z;
  while (in >> id >> type >> d >> rho >> x >> y >> z) sim.add_particle(0, 0.5 * d, {x, y, z});
  const double half = n == 5000 ? 0.010 : 0.032;  // CASE.md section 4
  sim.add_plane(0, {0, 0, 0}, {0, 0, 1});
  sim.add_plane(0, {-half, 0, 0}, {1, 0, 0});
  sim.add_plane(0, {half, 0, 0}, {-1, 0, 0});
  sim.add_plane(0, {0, -half, 0}, {0, 1, 0});
  sim.add_plane(0, {0, half, 0}, {0, -1, 0});
  run_bench(bs, sim);
}
BENCHMARK(PeerPacking)
    ->Arg(5000)
    ->Arg(50000)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

void InsertRandomPacking(benchmark::State& bs) {
  insert::InsertSpec spec;
  spec.density = 3827.0;
  spec.sizes = insert::gaussian_three_sizes(258e-6, 36e-6);
  spec.coarse_grain = 6.0;
  spec.count = bs.range(0);
  const std::vector<double> radii = insert::particle_radii(spec);
  double solid = 0.0;
  for (double r : radii) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double side = std::cbrt(solid / 0.25);
  Region box;
  box.min = {0, 0, 0};
  box.max = {side, side, side};
  spec.regions = {box};
  Model model;
  const Vec3 normals[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& n : normals) {
    Wall w;
    w.material = 0;
    w.normal = n;
    w.point = Vec3{n.x < 0 ? side : 0.0, n.y < 0 ? side : 0.0, n.z < 0 ? side : 0.0};
    model.walls.push_back(w);
  }
  for (auto _ : bs) {
    State state;
    Rng rng = insert::position_rng(1);
    const insert::BatchResult r = insert::place_batch(model, spec, radii, 0.0, rng, state);
    if (r.placed != spec.count) bs.SkipWithError("not all placed");
    benchmark::DoNotOptimize(state.particles.x.data());
  }
  bs.counters["particles_per_s"] = benchmark::Counter(
      static_cast<double>(spec.count), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(InsertRandomPacking)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace sg

BENCHMARK_MAIN();
