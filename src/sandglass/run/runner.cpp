#include "sandglass/run/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "sandglass/core/error.hpp"
#include "sandglass/core/hash.hpp"
#include "sandglass/insert/insert.hpp"
#include "sandglass/integrate/step.hpp"
#include "sandglass/io/checkpoint.hpp"
#include "sandglass/neighbor/neighbor_list.hpp"
#include "sandglass/run/start_check.hpp"
#include "sandglass/scenario/scenario.hpp"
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

// FNV-1a over the mesh walls' vertices and triangles, and the analytic walls' parameters.
uint64_t geometry_hash(const Model& m) {
  uint64_t h = kFnvOffset;
  auto mix = [&h](const void* p, size_t n) { fnv1a(h, p, n); };
  for (const geometry::TriangleMesh& mesh : m.meshes) {
    mix(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
    mix(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  }
  for (const Wall& w : m.walls) {
    const double q[] = {w.point.x,  w.point.y, w.point.z, w.normal.x, w.normal.y,
                        w.normal.z, w.r0,      w.z0,      w.r1,       w.z1};
    mix(q, sizeof q);
  }
  return h;
}

// particle_steps: the sum over the steps of this run of the particles stepped (removals count)
void fill_summary(RunSummary& s, const Model& model, const State& state, double seconds,
                  double particle_steps) {
  s.n_particles = state.particles.size();
  s.n_removed = state.n_removed;
  s.steps = state.step;
  s.time_step = model.dt;
  s.impact_speed = model.impact_speed;
  s.steps_per_contact = model.contact_time > 0.0 ? model.contact_time / model.dt : 0.0;
  s.simulated_time = state.time;
  s.wall_seconds = seconds;
  s.particle_steps_per_second = seconds > 0.0 ? particle_steps / seconds : 0.0;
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

int64_t steps_per(double interval, double dt) {
  return std::max<int64_t>(1, static_cast<int64_t>(std::llround(interval / dt)));
}

// The last step of the run by time.end (INT64_MAX when time.end is not given: phases end it).
int64_t cap_steps(const Model& m) {
  return std::isfinite(m.t_end) ? static_cast<int64_t>(std::ceil(m.t_end / m.dt - 1e-9))
                                : std::numeric_limits<int64_t>::max();
}

// Translational + rotational kinetic energy per particle (J), as energies() sums it.
double kinetic_per_particle(const State& state) {
  const Particles& p = state.particles;
  double e = 0.0;
  for (size_t q = 0; q < p.size(); ++q)
    e += 0.5 * p.mass[q] * norm2(p.v[q]) + 0.5 * p.inertia[q] * norm2(p.w[q]);
  return p.size() > 0 ? e / static_cast<double>(p.size()) : 0.0;
}

// Phase k started at time t: its phase-relative wall motion gets absolute times.
void resolve_phase_motion(Case& c, int k, double t) {
  const std::optional<double> length = c.phases[static_cast<size_t>(k)].known_length(t);
  for (size_t w = 0; w < c.model.walls.size(); ++w) {
    const std::string why = add_phase_segments(c.model.walls[w], k, t, length);
    if (!why.empty())
      throw RunError("walls[" + std::to_string(w) + "]." + why + " (phase '" +
                     c.phases[static_cast<size_t>(k)].name +
                     "' started at t = " + std::to_string(t) + " s)");
  }
}

std::vector<PhaseRecord> phase_records(const Case& c, const phase::Progress& pr) {
  std::vector<PhaseRecord> out;
  for (size_t k = 0; k < pr.spans.size(); ++k) {
    const phase::Span& sp = pr.spans[k];
    out.push_back({c.phases[k].name, sp.start_s, sp.end_s, sp.reason != phase::EndReason::none,
                   phase::reason_name(sp.reason)});
  }
  return out;
}

// The step loop shared by a fresh and a resumed run.
RunSummary drive(Case& c, Workspace& ws, OutputWriter& writer, const RunOptions& options,
                 bool fresh, phase::Progress& pr) {
#ifdef _OPENMP
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const Model& model = c.model;
  State& state = c.state;
  RunSummary summary;
  summary.threads = threads;
  const std::string ckpt_path = writer.directory() + "/" + kCheckpointFile;

  const int64_t n_steps = cap_steps(model);
  const size_t n_phases = c.phases.size();
  const int64_t record_every = steps_per(c.output.interval, model.dt);
  const int64_t ckpt_every = steps_per(c.output.checkpoint_interval, model.dt);
  std::vector<int64_t> probe_every;
  for (const probe::ProbeDef& d : c.probes) probe_every.push_back(steps_per(d.interval, model.dt));
  const bool show = options.progress && isatty(fileno(stderr));
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_print = t0;
  const int64_t step0 = state.step;
  double particle_steps = 0.0;
  auto checkpoint = [&] {
    if (!c.output.checkpoint) return;
    Checkpoint k;
    k.case_text = c.text;
    k.case_name = c.file;
    k.base_dir = c.base_dir;
    k.state = state;
    k.x_at_build = ws.x_at_build;
    k.walls_build = ws.walls_build;
    k.geometry_hash = geometry_hash(model);
    k.build_time = ws.build_time;
    k.n_rebuilds = ws.n_rebuilds;
    k.output = writer.position();
    k.phases = pr;
    write_checkpoint(ckpt_path, k);
  };
  auto finish = [&](const char* status, const std::string& message) {
    if (state.n_mesh_truncated > 0) {
      const std::string w =
          "mesh walls: " + std::to_string(state.n_mesh_truncated) +
          " times a particle touched one mesh at more than " + std::to_string(MeshSlots::kMax) +
          " distinct points and the farthest contacts were dropped (their forces are missing): "
          "refine the mesh, or look for a crevice narrower than a particle";
      summary.warnings.push_back(w);
      std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
    }
    const double el = std::chrono::duration<double>(clock::now() - t0).count();
    fill_summary(summary, model, state, el, particle_steps);
    summary.status = status;
    summary.message = message;
    summary.n_rebuilds = ws.n_rebuilds;
    summary.n_records = writer.n_records();
    summary.phases = phase_records(c, pr);
    writer.write_summary(summary);
  };
  // phases: the run ends when the last one ends (or at time.end)
  auto done = [&] { return (n_phases > 0 && pr.finished(n_phases)) || state.step >= n_steps; };
  // phase pr.index starts now; phases that end at once (zero length) pass on
  auto start_phases = [&] {
    while (!pr.finished(n_phases)) {
      phase::start_phase(pr, state.step, state.time);
      resolve_phase_motion(c, pr.index, state.time);
      insert::start_phase(c.pours, state, c.phases[static_cast<size_t>(pr.index)].name,
                          state.time);  // pours that start with this phase
      const auto r = phase::static_end(c.phases[static_cast<size_t>(pr.index)], pr.spans.back(),
                                       state.step, model.dt);
      if (!r) break;
      phase::end_phase(pr, state.step, state.time, *r);
    }
  };
  std::vector<WallLoad> loads;
  bool have_loads = false;
  auto current_loads = [&]() -> const std::vector<WallLoad>& {
    if (!have_loads) loads = wall_loads(model, state, ws);
    have_loads = true;
    return loads;
  };
  std::vector<probe::Row> rows;
  auto record_probes = [&](bool all) {
    rows.clear();
    for (size_t k = 0; k < c.probes.size(); ++k)
      if (all || state.step % probe_every[k] == 0)
        probe::evaluate(c.probes[k], model, state, current_loads(), rows);
    if (!rows.empty()) writer.record_probes(state.time, rows);
  };
  try {
    if (fresh) {
      if (n_phases > 0) start_phases();  // before the first forces: phase 0's motion counts
      insert::pour_due(model, c.pours, state, false);  // a batch at t = 0: the initial state
      initialize(model, state, ws);
      writer.record(model, state, current_loads());
      record_probes(true);
    }
    while (!done()) {
      if (!c.pours.empty() && insert::pour_due(model, c.pours, state) > 0)
        rebuild_neighbors(model, state, ws);
      step(model, state, ws);
      have_loads = false;
      const int64_t s = state.step;
      particle_steps += static_cast<double>(state.particles.size());
      if (n_phases > 0 && !pr.finished(n_phases)) {
        const phase::PhaseDef& def = c.phases[static_cast<size_t>(pr.index)];
        phase::Observation obs;
        if (def.until == phase::Until::settled) obs.ke_per_particle = kinetic_per_particle(state);
        if (def.probe_index >= 0 && s % probe_every[static_cast<size_t>(def.probe_index)] == 0) {
          obs.has_probe = true;
          obs.probe_value = probe::value(c.probes[static_cast<size_t>(def.probe_index)], model,
                                         state, current_loads());
        }
        if (const auto r = phase::advance(def, pr, s, model.dt, obs)) {
          phase::end_phase(pr, s, state.time, *r);
          start_phases();
        }
        if (!pr.finished(n_phases) && s >= n_steps)
          phase::end_phase(pr, s, state.time, phase::EndReason::time_end);
      }
      const bool ended = done();
      if (s % record_every == 0 || ended) writer.record(model, state, current_loads());
      record_probes(ended);
      if (s % ckpt_every == 0 && !ended) checkpoint();
      if (options.stop && *options.stop && !ended) {
        checkpoint();
        if (show) std::fputc('\n', stderr);
        finish("interrupted",
               "stopped by a signal at step " + std::to_string(state.step) +
                   (c.output.checkpoint
                        ? "; continue with: sandglass run --resume " + writer.directory()
                        : "; no checkpoint was written (checkpoint.enabled is false)"));
        return summary;
      }
      if (show && (s & 63) == 0) {
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_print).count() > 0.5) {
          last_print = now;
          const double el = std::chrono::duration<double>(now - t0).count();
          if (n_phases > 0) {
            const size_t k = std::min(static_cast<size_t>(pr.index), n_phases - 1);
            std::fprintf(stderr, "\r[phase %zu/%zu %s] step %lld  t = %.4g s  elapsed %.0f s ",
                         k + 1, n_phases, c.phases[k].name.c_str(), static_cast<long long>(s),
                         state.time, el);
          } else {
            const double frac =
                static_cast<double>(s - step0) / static_cast<double>(n_steps - step0);
            std::fprintf(stderr,
                         "\r[%5.1f%%] step %lld/%lld  t = %.4g s  elapsed %.0f s  ETA %.0f s ",
                         100.0 * static_cast<double>(s) / static_cast<double>(n_steps),
                         static_cast<long long>(s), static_cast<long long>(n_steps), state.time, el,
                         el * (1.0 - frac) / frac);
          }
        }
      }
    }
  } catch (const RunError& e) {
    if (show) std::fputc('\n', stderr);
    writer.finish();
    std::string msg = e.what();
    if (c.output.checkpoint && std::filesystem::exists(ckpt_path))
      msg += " The last good state is in " + ckpt_path + ".";
    finish("failed", msg);
    throw RunError(msg);
  }
  if (show) std::fprintf(stderr, "\r[100.0%%] done%60s\n", "");
  // a servo wall that ends far from its target says so
  const std::vector<WallLoad>& end_loads = current_loads();
  for (size_t w = 0; w < model.walls.size(); ++w) {
    const Wall& wall = model.walls[w];
    if (!wall.has_servo) continue;
    const double push = -dot(end_loads[w].force, ws.walls_now[w].normal);
    if (std::fabs(push - wall.servo_force) > 0.05 * wall.servo_force) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "wall %zu: servo ends at %.4g N against a target of %.4g N (%.1f %% off); "
                    "its last speed was %.3g m/s (max_speed %.3g m/s): raise servo.max_speed or "
                    "servo.relaxation, run longer, or check that particles are within reach",
                    w, push, wall.servo_force, 100.0 * (push - wall.servo_force) / wall.servo_force,
                    state.wall_offset_rate[w], wall.servo_max_speed);
      summary.warnings.emplace_back(buf);
      std::fprintf(stderr, "sandglass: warning: %s\n", buf);
    }
  }
  for (const std::string& w : insert::pour_warnings(c.pours, state)) {
    summary.warnings.push_back(w);
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  }
  // phases cut short by their max_duration or by time.end
  for (size_t k = 0; k < pr.spans.size(); ++k) {
    const phase::Span& sp = pr.spans[k];
    std::string w;
    if (sp.reason == phase::EndReason::max_duration)
      w = fmt::format(
          "phase '{}' ended at its max_duration ({:.6g} s, t = {:.6g} s) before its "
          "condition was met",
          c.phases[k].name, c.phases[k].max_duration, sp.end_s);
    else if (sp.reason == phase::EndReason::time_end)
      w = fmt::format(
          "the run reached time.end ({:.6g} s) during phase '{}'; {} later phase(s) "
          "did not run",
          model.t_end, c.phases[k].name, n_phases - k - 1);
    if (w.empty()) continue;
    summary.warnings.push_back(w);
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  }
  writer.finish();
  checkpoint();  // the final state, for inspection (resuming a finished run is refused)
  summary.phases = phase_records(c, pr);
  if (options.analyze) {
    try {
      options.analyze(c, writer.directory(), summary);
    } catch (const std::exception& e) {
      const std::string msg = std::string("analysis failed: ") + e.what();
      finish("failed", msg);
      throw RunError(msg);
    }
  } else {
    scenario::run_analysis(c, writer.directory(), summary);  // the case's analysis: block
  }
  finish("completed", "");
  return summary;
}

}  // namespace

RunSummary run_case(Case& c, const RunOptions& options) {
  check_start_overlaps(c);  // bad input: refused before anything is written
  // a fresh run: a checkpoint left in the directory by an earlier run must not be resumed later
  std::error_code ec;
  std::filesystem::remove(output_directory(c, options) + "/" + kCheckpointFile, ec);
  OutputWriter writer(output_directory(c, options), c.output, nullptr);
  Workspace ws;
  phase::Progress pr;
  return drive(c, ws, writer, options, true, pr);
}

RunSummary resume_run(const std::string& dir, const std::string& case_file,
                      const RunOptions& options, const std::vector<Override>& overrides) {
  const std::string path = dir + "/" + kCheckpointFile;
  Checkpoint k = read_checkpoint(path);
  Case c = load_case_text(k.case_text, k.case_name, k.base_dir);
  if (!case_file.empty()) {
    std::ifstream in(case_file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    // the checkpoint holds the file's text, or the plain case it expanded to (scenario, --set)
    if (ss.str() != k.case_text && expand_case_file(case_file, overrides) != k.case_text)
      throw RunError(path + ": checkpoint belongs to another case (" + k.case_name + "), not to " +
                     case_file);
  }
  if (k.geometry_hash != geometry_hash(c.model))
    throw RunError(path +
                   ": the wall geometry (an STL file or a primitive) changed since the "
                   "checkpoint was written; the run cannot continue bit-identically");
  // removed particles (a domain sink) are gone from the checkpoint but counted; poured ones are
  // in the checkpoint, not in the case
  if (k.state.inserts.size() != c.state.inserts.size() ||
      k.state.particles.size() + static_cast<size_t>(k.state.n_removed) !=
          c.state.particles.size() + static_cast<size_t>(insert::poured_count(k.state)))
    throw RunError(path + ": checkpoint holds " + std::to_string(k.state.particles.size()) +
                   " particles (+" + std::to_string(k.state.n_removed) + " removed, " +
                   std::to_string(insert::poured_count(k.state)) + " poured), the case " +
                   std::to_string(c.state.particles.size()));
  if (k.state.step >= cap_steps(c.model) ||
      (!c.phases.empty() && k.phases.finished(c.phases.size())))
    throw RunError(path + ": the run already reached its end time; nothing to resume");
  if (k.phases.spans.size() > c.phases.size() ||
      static_cast<size_t>(k.phases.index) > c.phases.size())
    throw RunError(path + ": checkpoint is inconsistent (more phases than the case has)");
  // the phases that started: their wall motion, with the same start times
  for (size_t q = 0; q < k.phases.spans.size(); ++q)
    resolve_phase_motion(c, static_cast<int>(q), k.phases.spans[q].start_s);
  c.state = std::move(k.state);
  Workspace ws;
  ws.x_at_build = std::move(k.x_at_build);
  ws.walls_build = std::move(k.walls_build);
  ws.build_time = k.build_time;
  ws.n_rebuilds = k.n_rebuilds;
  ws.has_list = true;
  build_gather_index(c.state, ws);
  restore_mesh_candidates(c.model, c.state, ws);
  OutputWriter writer(dir, c.output, &k.output);
  return drive(c, ws, writer, options, false, k.phases);
}

}  // namespace sg
