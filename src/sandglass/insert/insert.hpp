#pragma once
// Random packings with a size distribution (the case's `insert:` blocks): random sequential
// placement of non-overlapping spheres in a union of regions (boxes, cylinders), rejecting every
// candidate that overlaps a particle already there or any wall (plane, analytic frustum, mesh:
// the same closest-point queries as the contact search), either all at once or poured in batches
// at a mass rate during a run.
//
// Sizes. A block gives diameters with mass fractions (or a Gaussian turned into three sizes,
// gaussian_three_sizes) and a target mass or count. The number of particles of each size is
// fixed deterministically from the fractions (particle_counts), so the realised mass fractions
// follow the targets as closely as whole particles allow and the total mass is within half a
// particle of the target; the sizes are then shuffled by the block's seed (splitmix64,
// core/rng.hpp), so the same seed gives the same particles on every machine.
//
// Placement (place_batch). Each particle of a batch, largest first, draws up to kMaxAttempts
// uniform candidates in one region (chosen by volume) such that the sphere lies wholly inside
// that region; the first candidate clear of particles (hashed cell grid of edge 2 R_max, 27
// cells) and walls is taken. A particle that finds no room ends the batch.
#include <cstdint>
#include <string>
#include <vector>

#include "sandglass/core/rng.hpp"
#include "sandglass/core/vec3.hpp"
#include "sandglass/geometry/region.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/state/state.hpp"

namespace sg::insert {

// Candidates drawn for one particle before the batch gives up.
inline constexpr int kMaxAttempts = 2000;

struct SizeDistribution {
  std::vector<double> diameters;       // m
  std::vector<double> mass_fractions;  // sum 1
};

// The reference's three representative sizes of a Gaussian (mean, std): mean - std, mean,
// mean + std, with mass fractions proportional to the Gaussian density there,
// 1 : exp(-1/2) gives 0.274 / 0.452 / 0.274.
SizeDistribution gaussian_three_sizes(double mean, double std_dev);

// One insert block, resolved to SI units.
struct InsertSpec {
  std::string key;  // "insert[k]", for messages
  int material = 0;
  double density = 0.0;  // kg/m^3
  std::vector<Region> regions;
  SizeDistribution sizes;     // as given (before coarse graining)
  double coarse_grain = 1.0;  // diameters x k, same total mass
  double mass = 0.0;          // target (kg); used when count < 0
  int64_t count = -1;         // target number of particles; < 0: by mass
  uint64_t seed = 1;
  Vec3 velocity;
  // pouring: batches every `interval` from `start` at `rate`; rate 0 puts everything in one
  // batch at `start` (t = 0: while the case is read)
  double rate = 0.0;      // kg/s
  double interval = 0.0;  // s
  double start = 0.0;     // s
  std::string phase;      // not empty: starts when this phase starts (start_phase)

  bool at_start() const { return rate <= 0.0 && phase.empty() && start <= 0.0; }
  // Diameter k after coarse graining (m).
  double diameter(size_t k) const { return sizes.diameters[k] * coarse_grain; }
  double particle_mass(size_t k) const;
};

// Particles of each size: with a mass target, floor(f_k M / m_k) each, then one more of the size
// furthest below its target mass while that brings the total closer to M (|total - M| <= m/2 of
// one particle); with a count, number fractions f_k / m_k rounded by largest remainder.
std::vector<int64_t> particle_counts(const InsertSpec& s);

// Radii of the block's particles in pouring order: counts from particle_counts, shuffled by the
// seed (Fisher-Yates on splitmix64).
std::vector<double> particle_radii(const InsertSpec& s);

struct BatchResult {
  int64_t placed = 0;  // particles placed (the first of the placing order)
  double mass = 0.0;   // kg placed
};

// Place the given radii (largest first, ties in the given order, or in the given order) into state
// at time `time`, against the particles already there and the walls at that time (with the servo
// offsets in state) and inside the domain if there is one. Appends particles (f = 0) with ids
// continuing after the last one ever made. Stops at the first particle that finds no room.
// rng: the stream of candidates (advanced).
BatchResult place_batch(const Model& model, const InsertSpec& s, const std::vector<double>& radii,
                        double time, Rng& rng, State& state, bool largest_first = true);

// The RNG stream of a block's candidate positions at its start.
inline Rng position_rng(uint64_t seed) {
  return Rng{seed ^ 0x5D3A1F0C9B7E2468ull};
}

// What a block placed while the case was read (for reports).
struct Placed {
  std::string key;
  int64_t count = 0;
  double mass = 0.0;                 // kg
  std::vector<double> mass_by_size;  // kg, per diameter of the block
};

// ---- pouring during a run ----

// Pours active in a run: the specs of the blocks not placed while reading the case, with their
// particle sequences. state.inserts holds one InsertProgress per pour (the checkpointed part).
struct Pours {
  std::vector<InsertSpec> specs;
  std::vector<std::vector<double>> radii;  // per spec, particle_radii
  bool empty() const { return specs.empty(); }
};

// Initial progress of the pours (state.inserts), at a fresh start.
std::vector<InsertProgress> initial_progress(const Pours& pours);

// A case's insert blocks at set-up: those that start at t = 0 placed into state (place_batch, in
// block order), the others made the run's pours, with their progress in state.inserts. A block
// whose regions have no room for all its particles ends the placement (the case is refused):
// `full` is its index, and its entry in `placed` says how far it got.
struct StartPlacement {
  Pours pours;
  std::vector<Placed> placed;  // per t = 0 block, in order
  int full = -1;               // the block that found no room; -1: none
  int64_t wanted = 0;          // that block's particles
  double region_volume = 0.0;  // that block's regions' volume (m^3)
};
StartPlacement place_start_blocks(const Model& model, const std::vector<InsertSpec>& specs,
                                  State& state);

// The phase hook: pours with `phase: name` start at time t (their first batch then).
void start_phase(const Pours& pours, State& state, const std::string& name, double t);

// Place every batch due at state.time (start + b interval <= time, to half a step); returns the
// number of particles added. New particles start with the body forces (gravity, frame) of
// their place; the caller rebuilds the neighbour list when the number is not zero. Their energy
// is booked as external work of the energy ledger (book_energy; not for the initial state).
int64_t pour_due(const Model& model, const Pours& pours, State& state, bool book_energy = true);

// Warnings for pours that did not reach their target (region full, or the run ended first).
std::vector<std::string> pour_warnings(const Pours& pours, const State& state);

// Particles created by the pours so far (for the resume consistency check).
int64_t poured_count(const State& state);

}  // namespace sg::insert
