#include "sandglass/run/simulation.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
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
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/start_check.hpp"
#include "sandglass/scenario/scenario.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg {

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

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
  s.simd = vector_level_name(model.simd);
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

void check_size(const std::vector<Vec3>& v, size_t n, const char* what) {
  if (v.size() != n)
    throw RunError(fmt::format("{}: {} rows given for {} particles", what, v.size(), n));
}

}  // namespace

Simulation::Simulation(Case& c, const RunOptions& options) : Simulation(nullptr, c, options, nullptr) {}

Simulation::Simulation(std::unique_ptr<Case> owned, Case& c, const RunOptions& options,
                       const OutputPosition* resume)
    : owned_(std::move(owned)), c_(&c), options_(options) {
  const auto t0 = clock_type::now();
  // the batch kernels' vector level: refused before anything is written
  c.model.simd = choose_vector_level(std::getenv("SANDGLASS_SIMD"), available_vector_levels());
  const std::string dir = output_directory(c, options);
  if (!resume) {
    check_start_overlaps(c);  // bad input: refused before anything is written
    // a fresh run: a checkpoint left in the directory by an earlier run must not be resumed later
    std::error_code ec;
    std::filesystem::remove(dir + "/" + kCheckpointFile, ec);
  }
  writer_ = std::make_unique<OutputWriter>(dir, c.output, resume);
  set_threads();
#ifdef _OPENMP
  threads_ = omp_get_max_threads();
#endif
  if (const char* e = std::getenv("SANDGLASS_ADAPTIVE_THREADS"); e && std::string(e) == "0")
    options_.adaptive_threads = false;
  governor_ = ThreadGovernor(threads_);
  const Model& model = c.model;
  n_steps_ = cap_steps(model);
  record_every_ = steps_per(c.output.interval, model.dt);
  ckpt_every_ = steps_per(c.output.checkpoint_interval, model.dt);
  for (const probe::ProbeDef& d : c.probes) probe_every_.push_back(steps_per(d.interval, model.dt));
  show_ = options.progress && isatty(fileno(stderr));
  step0_ = c.state.step;
  summary_.threads = threads_;
  if (!resume) {
    try {
      if (!c.phases.empty()) start_phases();  // before the first forces: phase 0's motion counts
      insert::pour_due(model, c.pours, c.state, false);  // a batch at t = 0: the initial state
      initialize(model, c.state, ws_);
      writer_->record(model, c.state, current_loads());
      record_probes(true);
    } catch (const RunError& e) {
      writer_->finish();
      close("failed", e.what());
      throw;
    }
  }
  seconds_ += seconds_since(t0);
}

std::unique_ptr<Simulation> Simulation::resume(const std::string& dir, const std::string& case_file,
                                               const RunOptions& options,
                                               const std::vector<Override>& overrides) {
  const std::string path = dir + "/" + kCheckpointFile;
  Checkpoint k = read_checkpoint(path);
  auto owned = std::make_unique<Case>(load_case_text(k.case_text, k.case_name, k.base_dir));
  Case& c = *owned;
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
  // the earlier segments' cost: the summary an interrupted segment wrote at this checkpoint's step
  // (a kill -9 leaves none that matches: that time is unknown and left out)
  double before_s = 0.0, before_ps = 0.0;
  if (std::filesystem::exists(dir + "/summary.json")) {
    try {
      const RunSummary prev = read_summary(dir);
      if (prev.status == "interrupted" && prev.steps == k.state.step &&
          std::isfinite(prev.wall_seconds) && std::isfinite(prev.particle_steps_per_second)) {
        before_s = prev.wall_seconds;
        before_ps = prev.particle_steps_per_second * prev.wall_seconds;
      }
    } catch (const std::exception&) {
      // an unreadable summary is rewritten at the end; only its cost is lost
    }
  }
  c.state = std::move(k.state);
  RunOptions o = options;
  o.out_dir = dir;
  std::unique_ptr<Simulation> s(new Simulation(std::move(owned), c, o, &k.output));
  Workspace& ws = s->ws_;
  ws.x_at_build = std::move(k.x_at_build);
  ws.walls_build = std::move(k.walls_build);
  ws.build_time = k.build_time;
  ws.n_rebuilds = k.n_rebuilds;
  ws.has_list = true;
  build_gather_index(c.state, ws);
  restore_mesh_candidates(c.model, c.state, ws);
  s->pr_ = std::move(k.phases);
  s->seconds_before_ = before_s;
  s->particle_steps_before_ = before_ps;
  return s;
}

Simulation::~Simulation() = default;

const std::string& Simulation::directory() const {
  return writer_->directory();
}

void Simulation::set_threads() const {
#ifdef _OPENMP
  if (options_.threads > 0) omp_set_num_threads(options_.threads);
  if (threads_ > 1 && governor_.threads() != threads_) omp_set_num_threads(governor_.threads());
#endif
}

namespace {

// CPU time of the process, all its threads (s); -1 when the clock cannot be read.
double process_cpu_seconds() {
  timespec now{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now) != 0) return -1.0;
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

void Simulation::pace_threads(double window_seconds) {
  const double cpu = process_cpu_seconds();
  const double cpu_used = cpu >= 0.0 && cpu_mark_ >= 0.0 ? cpu - cpu_mark_ : -1.0;
  cpu_mark_ = cpu;
  int t = threads_;
  if (options_.alternate_threads > 0) {
    t = (++windows_ / options_.alternate_threads) % 2 == 1 ? 1 : threads_;
  } else if (options_.adaptive_threads) {
    t = governor_.window(ThreadGovernor::kWindowSteps, window_seconds, cpu_used);
  }
#ifdef _OPENMP
  if (t != omp_get_max_threads()) omp_set_num_threads(t);
#else
  (void)t;
#endif
}

bool Simulation::done() const {
  const size_t n_phases = c_->phases.size();
  return (n_phases > 0 && pr_.finished(n_phases)) || c_->state.step >= n_steps_;
}

const std::vector<WallLoad>& Simulation::current_loads() {
  if (!have_loads_) loads_ = sg::wall_loads(c_->model, c_->state, ws_);
  have_loads_ = true;
  return loads_;
}

std::vector<WallLoad> Simulation::wall_loads() const {
  return sg::wall_loads(c_->model, c_->state, ws_);
}

void Simulation::record_probes(bool all) {
  rows_.clear();
  for (size_t k = 0; k < c_->probes.size(); ++k)
    if (all || c_->state.step % probe_every_[k] == 0)
      probe::evaluate(c_->probes[k], c_->model, c_->state, current_loads(), rows_);
  if (!rows_.empty()) writer_->record_probes(c_->state.time, rows_);
}

// phase pr.index starts now; phases that end at once (zero length) pass on
void Simulation::start_phases() {
  Case& c = *c_;
  const size_t n_phases = c.phases.size();
  while (!pr_.finished(n_phases)) {
    phase::start_phase(pr_, c.state.step, c.state.time);
    resolve_phase_motion(c, pr_.index, c.state.time);
    insert::start_phase(c.pours, c.state, c.phases[static_cast<size_t>(pr_.index)].name,
                        c.state.time);  // pours that start with this phase
    const auto r = phase::static_end(c.phases[static_cast<size_t>(pr_.index)], pr_.spans.back(),
                                     c.state.step, c.model.dt);
    if (!r) break;
    phase::end_phase(pr_, c.state.step, c.state.time, *r);
  }
}

void Simulation::write_checkpoint() {
  const Case& c = *c_;
  if (!c.output.checkpoint) return;
  Checkpoint k;
  k.case_text = c.text;
  k.case_name = c.file;
  k.base_dir = c.base_dir;
  k.state = c.state;
  k.x_at_build = ws_.x_at_build;
  k.walls_build = ws_.walls_build;
  k.geometry_hash = geometry_hash(c.model);
  k.build_time = ws_.build_time;
  k.n_rebuilds = ws_.n_rebuilds;
  k.output = writer_->position();
  k.phases = pr_;
  sg::write_checkpoint(writer_->directory() + "/" + kCheckpointFile, k);
}

void Simulation::close(const char* status, const std::string& message) {
  const Model& model = c_->model;
  const State& state = c_->state;
  if (state.n_mesh_truncated > 0) {
    const std::string w =
        "mesh walls: " + std::to_string(state.n_mesh_truncated) +
        " times a particle touched one mesh at more than " + std::to_string(MeshSlots::kMax) +
        " distinct points and the farthest contacts were dropped (their forces are missing): "
        "refine the mesh, or look for a crevice narrower than a particle";
    summary_.warnings.push_back(w);
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  }
  // the whole run's cost, over the segments a resume joined
  fill_summary(summary_, model, state, seconds_before_ + seconds_,
               particle_steps_before_ + particle_steps_);
  summary_.status = status;
  summary_.message = message;
  summary_.n_rebuilds = ws_.n_rebuilds;
  summary_.n_records = writer_->n_records();
  summary_.phases = phase_records(*c_, pr_);
  writer_->write_summary(summary_);
}

// One step and what follows it: phases, records, probes, periodic checkpoints.
void Simulation::step_once() {
  Case& c = *c_;
  const Model& model = c.model;
  State& state = c.state;
  const size_t n_phases = c.phases.size();
  if (!c.pours.empty() && insert::pour_due(model, c.pours, state) > 0)
    rebuild_neighbors(model, state, ws_);
  step(model, state, ws_);
  have_loads_ = false;
  const int64_t s = state.step;
  particle_steps_ += static_cast<double>(state.particles.size());
  if (n_phases > 0 && !pr_.finished(n_phases)) {
    const phase::PhaseDef& def = c.phases[static_cast<size_t>(pr_.index)];
    phase::Observation obs;
    if (def.until == phase::Until::settled) obs.ke_per_particle = kinetic_per_particle(state);
    if (def.probe_index >= 0 && s % probe_every_[static_cast<size_t>(def.probe_index)] == 0) {
      obs.has_probe = true;
      obs.probe_value = probe::value(c.probes[static_cast<size_t>(def.probe_index)], model, state,
                                     current_loads());
    }
    if (const auto r = phase::advance(def, pr_, s, model.dt, obs)) {
      phase::end_phase(pr_, s, state.time, *r);
      start_phases();
    }
    if (!pr_.finished(n_phases) && s >= n_steps_)
      phase::end_phase(pr_, s, state.time, phase::EndReason::time_end);
  }
  const bool ended = done();
  if (s % record_every_ == 0 || ended) writer_->record(model, state, current_loads());
  record_probes(ended);
  if (s % ckpt_every_ == 0 && !ended) write_checkpoint();
}

void Simulation::progress_line(int64_t s) {
  if (!show_) return;
  if (last_print_ >= 0.0 && seconds_ - last_print_ < 0.5) return;
  last_print_ = seconds_;
  const Case& c = *c_;
  const size_t n_phases = c.phases.size();
  const double el = seconds_;
  if (n_phases > 0) {
    const size_t k = std::min(static_cast<size_t>(pr_.index), n_phases - 1);
    std::fprintf(stderr, "\r[phase %zu/%zu %s] step %lld  t = %.4g s  elapsed %.0f s ", k + 1,
                 n_phases, c.phases[k].name.c_str(), static_cast<long long>(s), c.state.time, el);
  } else {
    const double frac = static_cast<double>(s - step0_) / static_cast<double>(n_steps_ - step0_);
    std::fprintf(stderr, "\r[%5.1f%%] step %lld/%lld  t = %.4g s  elapsed %.0f s  ETA %.0f s ",
                 100.0 * static_cast<double>(s) / static_cast<double>(n_steps_),
                 static_cast<long long>(s), static_cast<long long>(n_steps_), c.state.time, el,
                 el * (1.0 - frac) / frac);
  }
}

int64_t Simulation::advance(int64_t n) {
  if (finished_) throw RunError("the run is closed (finish() was called); nothing to advance");
  set_threads();
  interrupted_ = false;
  int64_t taken = 0;
  auto t0 = clock_type::now();
  cpu_mark_ = process_cpu_seconds();
  try {
    while (taken < n && !done()) {
      step_once();
      ++taken;
      if ((taken & 63) == 0) {  // the clock read every 64 steps only
        const double w = seconds_since(t0);
        seconds_ += w;
        t0 = clock_type::now();
        pace_threads(w);
        progress_line(c_->state.step);
      }
      if (options_.stop && *options_.stop && !done()) {
        write_checkpoint();
        if (show_) std::fputc('\n', stderr);
        seconds_ += seconds_since(t0);
        close("interrupted",
              "stopped by a signal at step " + std::to_string(c_->state.step) +
                  (c_->output.checkpoint
                       ? "; continue with: sandglass run --resume " + writer_->directory()
                       : "; no checkpoint was written (checkpoint.enabled is false)"));
        interrupted_ = true;
        return taken;
      }
    }
  } catch (const RunError& e) {
    if (show_) std::fputc('\n', stderr);
    writer_->finish();
    std::string msg = e.what();
    const std::string ckpt_path = writer_->directory() + "/" + kCheckpointFile;
    if (c_->output.checkpoint && std::filesystem::exists(ckpt_path))
      msg += " The last good state is in " + ckpt_path + ".";
    seconds_ += seconds_since(t0);
    close("failed", msg);
    finished_ = true;
    throw RunError(msg);
  }
  seconds_ += seconds_since(t0);
  return taken;
}

int64_t Simulation::advance_to(double t) {
  const double dt = c_->model.dt;
  const double steps = std::ceil((t - c_->state.time) / dt - 0.5);
  if (!(steps > 0.0)) return 0;
  return advance(steps >= 9e18 ? std::numeric_limits<int64_t>::max() : static_cast<int64_t>(steps));
}

RunSummary Simulation::finish() {
  if (finished_) return summary_;
  finished_ = true;
  Case& c = *c_;
  const Model& model = c.model;
  const State& state = c.state;
  if (show_) std::fprintf(stderr, "\r[100.0%%] done%60s\n", "");
  // a servo wall that ends far from its target says so
  const std::vector<WallLoad>& end_loads = current_loads();
  for (size_t w = 0; w < model.walls.size(); ++w) {
    const Wall& wall = model.walls[w];
    if (!wall.has_servo) continue;
    const double push = -dot(end_loads[w].force, ws_.walls_now[w].normal);
    if (std::fabs(push - wall.servo_force) > 0.05 * wall.servo_force) {
      const std::string m = fmt::format(
          "wall {}: servo ends at {:.4g} N against a target of {:.4g} N ({:.1f} % off); its last "
          "speed was {:.3g} m/s (max_speed {:.3g} m/s): raise servo.max_speed or "
          "servo.relaxation, run longer, or check that particles are within reach",
          w, push, wall.servo_force, 100.0 * (push - wall.servo_force) / wall.servo_force,
          state.wall_offset_rate[w], wall.servo_max_speed);
      summary_.warnings.push_back(m);
      std::fprintf(stderr, "sandglass: warning: %s\n", m.c_str());
    }
  }
  for (const std::string& w : insert::pour_warnings(c.pours, state)) {
    summary_.warnings.push_back(w);
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  }
  // phases cut short by their max_duration or by time.end
  for (size_t k = 0; k < pr_.spans.size(); ++k) {
    const phase::Span& sp = pr_.spans[k];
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
          model.t_end, c.phases[k].name, c.phases.size() - k - 1);
    if (w.empty()) continue;
    summary_.warnings.push_back(w);
    std::fprintf(stderr, "sandglass: warning: %s\n", w.c_str());
  }
  std::string message;
  if (!done()) {
    message = fmt::format("closed before its end, at t = {:.6g} s (step {})", state.time,
                          static_cast<long long>(state.step));
    summary_.warnings.push_back(message);
  }
  writer_->finish();
  write_checkpoint();  // the final state, for inspection (resuming a finished run is refused)
  summary_.phases = phase_records(c, pr_);
  if (options_.analyze) {
    try {
      options_.analyze(c, writer_->directory(), summary_);
    } catch (const std::exception& e) {
      const std::string msg = std::string("analysis failed: ") + e.what();
      close("failed", msg);
      throw RunError(msg);
    }
  } else {
    scenario::run_analysis(c, writer_->directory(), summary_);  // the case's analysis: block
  }
  close("completed", message);
  return summary_;
}

// Replace one of the particles' velocity fields; the change of kinetic energy is external work.
void Simulation::set_kinetic_field(std::vector<Vec3> Particles::*field, const std::vector<Vec3>& v,
                                   const char* what) {
  State& state = c_->state;
  check_size(v, state.particles.size(), what);
  const double before = energies(c_->model, state).kinetic;
  state.particles.*field = v;
  state.energy.external_work += energies(c_->model, state).kinetic - before;
}

void Simulation::set_velocities(const std::vector<Vec3>& v) {
  set_kinetic_field(&Particles::v, v, "set_velocities");
}

void Simulation::set_angular_velocities(const std::vector<Vec3>& w) {
  set_kinetic_field(&Particles::w, w, "set_angular_velocities");
}

void Simulation::set_positions(const std::vector<Vec3>& x) {
  State& state = c_->state;
  check_size(x, state.particles.size(), "set_positions");
  const double before = energies(c_->model, state).total();
  state.particles.x = x;
  reevaluate(c_->model, state, ws_);
  have_loads_ = false;
  state.energy.external_work += energies(c_->model, state).total() - before;
}

}  // namespace sg
