#include "sandglass/run/runner.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sandglass/core/error.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/state/workspace.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg {

std::string output_directory(const Case& c, const RunOptions& options) {
  if (!options.out_dir.empty()) return options.out_dir;
  const std::filesystem::path d(c.output.directory);
  return d.is_absolute() ? d.string() : (std::filesystem::path(c.base_dir) / d).string();
}

namespace {

void fill_summary(RunSummary& s, const Model& model, const State& state, double seconds,
                  int64_t steps) {
  s.n_particles = state.particles.size();
  s.steps = state.step;
  s.time_step = model.dt;
  s.simulated_time = state.time;
  s.wall_seconds = seconds;
  s.particle_steps_per_second =
      seconds > 0.0 ? static_cast<double>(s.n_particles) * static_cast<double>(steps) / seconds
                    : 0.0;
  s.kinetic_energy = energies(model, state).kinetic;
  const Contacts& c = state.contacts;
  s.n_active_contacts = 0;
  s.max_overlap_fraction = 0.0;
  const Particles& p = state.particles;
  for (size_t k = 0; k < c.size(); ++k) {
    if (!c.is_active[k]) continue;
    ++s.n_active_contacts;
    const double r = c.j[k] >= 0 ? std::min(p.radius[c.i[k]], p.radius[c.j[k]]) : p.radius[c.i[k]];
    s.max_overlap_fraction = std::max(s.max_overlap_fraction, c.delta[k] / r);
  }
}

}  // namespace

RunSummary run_case(Case& c, const RunOptions& options) {
#ifdef _OPENMP
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const Model& model = c.model;
  State& state = c.state;
  OutputWriter writer(output_directory(c, options), c.output, model);
  Workspace ws;
  RunSummary summary;
  summary.threads = threads;

  const int64_t n_steps = static_cast<int64_t>(std::ceil(model.t_end / model.dt - 1e-9));
  const int64_t record_every =
      std::max<int64_t>(1, static_cast<int64_t>(std::llround(c.output.interval / model.dt)));
  const bool show = options.progress && isatty(fileno(stderr));
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_print = t0;
  const int64_t step0 = state.step;
  try {
    initialize(model, state, ws);
    writer.record(model, state);
    for (int64_t s = 1; s <= n_steps; ++s) {
      step(model, state, ws);
      if (s % record_every == 0 || s == n_steps) writer.record(model, state);
      if (show && (s & 63) == 0) {
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_print).count() > 0.5) {
          last_print = now;
          const double el = std::chrono::duration<double>(now - t0).count();
          const double frac = static_cast<double>(s) / static_cast<double>(n_steps);
          std::fprintf(stderr, "\r[%5.1f%%] step %lld/%lld  t = %.4g s  elapsed %.0f s  ETA %.0f s ",
                       100.0 * frac, static_cast<long long>(s), static_cast<long long>(n_steps),
                       state.time, el, el * (1.0 - frac) / frac);
        }
      }
    }
  } catch (const RunError& e) {
    if (show) std::fputc('\n', stderr);
    const double el = std::chrono::duration<double>(clock::now() - t0).count();
    fill_summary(summary, model, state, el, state.step - step0);
    summary.status = "failed";
    summary.message = e.what();
    summary.n_rebuilds = ws.n_rebuilds;
    summary.n_records = writer.n_records();
    writer.write_summary(summary);
    throw;
  }
  if (show) std::fprintf(stderr, "\r[100.0%%] done%60s\n", "");
  const double el = std::chrono::duration<double>(clock::now() - t0).count();
  fill_summary(summary, model, state, el, state.step - step0);
  summary.n_rebuilds = ws.n_rebuilds;
  summary.n_records = writer.n_records();
  writer.write_summary(summary);
  return summary;
}

}  // namespace sg
