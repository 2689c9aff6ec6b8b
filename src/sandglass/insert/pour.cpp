// Pouring insert blocks during a run (insert.hpp): batches at a mass rate from a start time.
#include <cmath>
#include <limits>
#include <numbers>

#include "sandglass/core/sphere.hpp"
#include "sandglass/insert/insert.hpp"
#include "sandglass/integrate/step.hpp"

namespace sg::insert {

std::vector<InsertProgress> initial_progress(const Pours& pours) {
  std::vector<InsertProgress> out(pours.specs.size());
  for (size_t k = 0; k < out.size(); ++k) {
    const InsertSpec& s = pours.specs[k];
    out[k].start_time = s.phase.empty() ? s.start : -1.0;
    out[k].rng = position_rng(s.seed).s;
  }
  return out;
}

void start_phase(const Pours& pours, State& state, const std::string& name, double t) {
  for (size_t k = 0; k < pours.specs.size(); ++k)
    if (pours.specs[k].phase == name && state.inserts[k].start_time < 0.0)
      state.inserts[k].start_time = t;
}

int64_t pour_due(const Model& model, const Pours& pours, State& state, bool book_energy) {
  Particles& p = state.particles;
  const size_t n_before = p.size();
  book_energy = book_energy && model.track_energy && !pours.empty();
  // the ledger's energy before the first batch of this call (taken only when one is due: a
  // full energy sum every step would cost as much as a third of a force pass)
  double e_before = 0.0;
  bool e_taken = false;
  for (size_t k = 0; k < pours.specs.size(); ++k) {
    const InsertSpec& s = pours.specs[k];
    const std::vector<double>& seq = pours.radii[k];
    InsertProgress& g = state.inserts[k];
    const double per_batch =
        s.rate > 0.0 ? s.rate * s.interval : std::numeric_limits<double>::infinity();
    while (g.start_time >= 0.0 && g.next < static_cast<int64_t>(seq.size())) {
      if (s.rate <= 0.0 && g.batches > 0) break;  // one batch only, and it found no room
      const double t_batch = g.start_time + static_cast<double>(g.batches) * s.interval;
      if (state.time < t_batch - 0.5 * model.dt) break;
      if (book_energy && !e_taken) {
        e_before = energies(model, state).total();
        e_taken = true;
      }
      // the particles of this batch: those whose mass before them is below the schedule's
      // cumulative mass at the end of the batch
      const double target = static_cast<double>(g.batches + 1) * per_batch;
      std::vector<double> radii;
      double m = g.mass;
      for (size_t q = static_cast<size_t>(g.next); q < seq.size() && m < target; ++q) {
        radii.push_back(seq[q]);
        m += sphere_mass(s.density, seq[q]);
      }
      Rng rng{g.rng};
      const BatchResult r = place_batch(model, s, radii, state.time, rng, state, false);
      g.rng = rng.s;
      g.next += r.placed;
      g.mass += r.mass;
      ++g.batches;
      if (r.placed < static_cast<int64_t>(radii.size())) {
        ++g.short_batches;
        break;  // no room now: the rest waits for the next batch
      }
    }
  }
  for (size_t q = n_before; q < p.size(); ++q)
    p.f[q] = p.mass[q] * body_acceleration(model, state.time, p.x[q], p.v[q]);
  // the energy the new particles bring (kinetic, gravitational) enters as external work
  if (book_energy && p.size() > n_before)
    state.energy.external_work += energies(model, state).total() - e_before;
  return static_cast<int64_t>(p.size() - n_before);
}

std::vector<std::string> pour_warnings(const Pours& pours, const State& state) {
  std::vector<std::string> out;
  for (size_t k = 0; k < pours.specs.size(); ++k) {
    const InsertSpec& s = pours.specs[k];
    const InsertProgress& g = state.inserts[k];
    const int64_t n = static_cast<int64_t>(pours.radii[k].size());
    if (g.next >= n) continue;
    double total = 0.0;
    for (double r : pours.radii[k]) total += sphere_mass(s.density, r);
    char buf[400];
    if (g.start_time < 0.0)
      std::snprintf(buf, sizeof buf, "%s: phase '%s' never started; nothing was poured",
                    s.key.c_str(), s.phase.c_str());
    else
      std::snprintf(buf, sizeof buf,
                    "%s: ends short: %.6g g of %.6g g poured (%lld of %lld particles); %lld of "
                    "%lld batches found no room in the regions",
                    s.key.c_str(), 1e3 * g.mass, 1e3 * total, static_cast<long long>(g.next),
                    static_cast<long long>(n), static_cast<long long>(g.short_batches),
                    static_cast<long long>(g.batches));
    out.emplace_back(buf);
  }
  return out;
}

int64_t poured_count(const State& state) {
  int64_t n = 0;
  for (const InsertProgress& g : state.inserts) n += g.next;
  return n;
}

}  // namespace sg::insert
