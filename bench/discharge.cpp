// The peers' timed case (../shared/peers/CASE.md): the settled packing in a flat-bottomed square
// silo, 1,000 steps with the orifice closed, then the 9 mm orifice opens and the silo drains;
// particles below z = -15 mm are removed. Prints the table of ../shared/peers/RESULTS.md.
//   usage: sandglass_discharge N [threads]     (N = 5000 or 50000)
// The closed floor is a plug mesh over the orifice that drops away at 1 m/s when it opens (the
// peers swap the floor mesh instead; the plug is clear of the grains within a step or two).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sandglass/geometry/triangle_mesh.hpp"
#include "support/scene.hpp"

using namespace sg;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 5000;
#ifdef _OPENMP
  if (argc > 2) omp_set_num_threads(std::atoi(argv[2]));
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const std::string path =
      std::string(SANDGLASS_SHARED_DIR) + "/peers/data/packing_" + std::to_string(n) + ".data";
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "no %s\n", path.c_str());
    return 1;
  }
  test::Sim sim;
  const int a = sim.add_material(test::alumina());
  InteractionDef d = test::interaction(a, a, 0.38, 0.34);  // CASE.md section 2
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.13;
  sim.model.gravity = {0, 0, -9.81};
  sim.set_interactions({d});
  std::string line;
  while (std::getline(in, line) && line.rfind("Atoms", 0) != 0) {
  }
  int id, type;
  double dia, rho, x, y, z;
  while (in >> id >> type >> dia >> rho >> x >> y >> z) sim.add_particle(a, 0.5 * dia, {x, y, z});
  const double half = n == 5000 ? 0.010 : 0.032, hole = 4.5e-3;  // W/2, D/2
  sim.add_plane(a, {-half, 0, 0}, {1, 0, 0});
  sim.add_plane(a, {half, 0, 0}, {-1, 0, 0});
  sim.add_plane(a, {0, -half, 0}, {0, 1, 0});
  sim.add_plane(a, {0, half, 0}, {0, -1, 0});
  // floor with the orifice: a frame of 8 triangles; and the plug over the orifice
  const double H = half, D = hole;
  const std::vector<Vec3> fv = {{-H, -H, 0}, {H, -H, 0}, {H, H, 0}, {-H, H, 0},
                                {-D, -D, 0}, {D, -D, 0}, {D, D, 0}, {-D, D, 0}};
  sim.model.meshes.push_back(geometry::build_mesh(
      fv, {{0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}}));
  sim.model.meshes.push_back(
      geometry::build_mesh({{-D, -D, 0}, {D, -D, 0}, {D, D, 0}, {-D, D, 0}}, {{0, 1, 2}, {0, 2, 3}}));
  const double dt = 1e-5, t_open = 1000 * dt;
  const int64_t n_open = n == 5000 ? 29000 : 7000;
  Wall frame;
  frame.material = a;
  frame.mesh = 0;
  sim.model.walls.push_back(frame);
  Wall plug = frame;
  plug.mesh = 1;
  plug.motion = motion::make_schedule(
      {motion::Segment::translate(t_open, 10.0, {0, 0, -1.0}, motion::Frame::world)});
  sim.model.walls.push_back(plug);
  sim.model.has_domain = true;
  sim.model.remove_outside_domain = true;
  sim.model.domain_min = {-half - 2e-3, -half - 2e-3, -15e-3};
  sim.model.domain_max = {half + 2e-3, half + 2e-3, 0.2};
  sim.dt_override = dt;
  sim.model.skin = 0.75e-3;  // the peers' neighbor skin (CASE.md inputs: neighbor 0.00075 bin)

  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  sim.init();
  const double m_p = sim.state.particles.mass[0];
  double particle_steps = 0.0, discharged_40ms = -1.0;
  const int64_t n_steps = 1000 + n_open;
  for (int64_t s = 1; s <= n_steps; ++s) {
    step(sim.model, sim.state, sim.ws);
    particle_steps += static_cast<double>(sim.state.particles.size());
    if (s == 1000 + 4000) {
      int above = 0;
      for (const Vec3& p : sim.state.particles.x) above += p.z > 0.0;
      discharged_40ms = m_p * (n - above) * 1e3;
    }
  }
  const double loop = std::chrono::duration<double>(clock::now() - t0).count();
  int above = 0;
  for (const Vec3& p : sim.state.particles.x) above += p.z > 0.0;
  std::printf("| sandglass | %d | %d threads | %lld | %.1f | %.2f | %.2f g | %.2f g (t_open+%.2f s) |\n",
              n, threads, static_cast<long long>(n_steps), loop, particle_steps / loop / 1e6,
              discharged_40ms, m_p * (n - above) * 1e3, static_cast<double>(n_open) * dt);
  return 0;
}
