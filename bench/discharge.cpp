// The peers' timed case (../shared/peers/CASE.md) as the product runs it: the case file
// bench/peer-discharge/discharge_N.yaml (the settled packing read from ../shared/peers/data/,
// 1,000 steps with the orifice closed, then the 9 mm orifice opens and the silo drains; particles
// below z = -15 mm are removed), loaded by the case-file reader and stepped by the engine's step;
// only the output writer is left out. Prints one line of the table of ../shared/peers/RESULTS.md
// (bench/compare-peers.sh reads it):
//   | sandglass | N | T threads | steps | loop s | Mparticle-steps/s | discharged at t_open+0.04 s
//   | discharged at end | usage: sandglass_discharge N [threads [steps]]     (N = 5000 or 50000;
//   steps: stop early,
//          for profiling; the table line then covers those steps only)
// Loop time counts the first force pass (initialize) and every step, not the case-file reading.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sandglass/core/error.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/state/workspace.hpp"

using namespace sg;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 5000;
#ifdef _OPENMP
  if (argc > 2) omp_set_num_threads(std::atoi(argv[2]));
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const std::string path = std::string(SANDGLASS_SOURCE_DIR) + "/bench/peer-discharge/discharge_" +
                           std::to_string(n) + ".yaml";
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "no %s (N = 5000 or 50000)\n", path.c_str());
    return 1;
  }
  try {
    Case c = load_case_file(path);
    const Model& model = c.model;
    State& state = c.state;
    Workspace ws;
    const int64_t n0 = static_cast<int64_t>(state.particles.size());
    const double m_p = state.particles.mass[0];
    const double dt = model.dt;
    int64_t n_steps = static_cast<int64_t>(std::ceil(model.t_end / dt - 1e-9));
    if (argc > 3) n_steps = std::min<int64_t>(n_steps, std::atoll(argv[3]));
    const int64_t n_closed = 1000, n_40ms = n_closed + 4000;
    auto discharged_g = [&] {
      int64_t above = 0;
      for (const Vec3& p : state.particles.x) above += p.z > 0.0;
      return m_p * static_cast<double>(n0 - above) * 1e3;
    };
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    initialize(model, state, ws);
    int64_t n_active = 0, n_wall = 0;
    for (size_t k = 0; k < state.contacts.size(); ++k) {
      n_active += state.contacts.is_active[k];
      n_wall += state.contacts.j[k] < 0;
    }
    std::fprintf(stderr, "start: %zu candidates (%lld with walls), %lld touching\n",
                 state.contacts.size(), static_cast<long long>(n_wall),
                 static_cast<long long>(n_active));
    double particle_steps = 0.0, discharged_40ms = -1.0;
    for (int64_t s = 1; s <= n_steps; ++s) {
      step(model, state, ws);
      particle_steps += static_cast<double>(state.particles.size());
      if (s == n_40ms) discharged_40ms = discharged_g();
    }
    const double loop = std::chrono::duration<double>(clock::now() - t0).count();
    std::printf(
        "| sandglass | %lld | %d threads | %lld | %.1f | %.2f | %.2f g | %.2f g (t_open+%.2f s) "
        "|\n",
        static_cast<long long>(n0), threads, static_cast<long long>(n_steps), loop,
        particle_steps / loop / 1e6, discharged_40ms, discharged_g(),
        static_cast<double>(n_steps - n_closed) * dt);
    std::fprintf(stderr, "rebuilds %lld, removed %lld\n", static_cast<long long>(ws.n_rebuilds),
                 static_cast<long long>(state.n_removed));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sandglass_discharge: %s\n", e.what());
    return 1;
  }
  return 0;
}
