#pragma once
// State: everything that changes during a run (MuJoCo's mjData). Structure of arrays.
// A checkpoint is the State; the Workspace (integrate/workspace.hpp) is scratch rebuilt at will.
#include <cstdint>
#include <vector>

#include "sandglass/contact/contact_law.hpp"
#include "sandglass/core/aligned.hpp"
#include "sandglass/core/vec3.hpp"

namespace sg {

// Hot per-particle data, one vector per field: 5 Vec3 + 3 doubles + 1 int = 148 bytes each.
struct Particles {
  std::vector<Vec3> x;          // centre (m)
  std::vector<Vec3> v;          // velocity (m/s)
  std::vector<Vec3> w;          // angular velocity (rad/s, right-handed)
  std::vector<Vec3> f;          // total force of the last evaluation, gravity included (N)
  std::vector<Vec3> torque;     // total torque of the last evaluation (N m)
  std::vector<double> radius;   // m
  std::vector<double> mass;     // kg
  std::vector<double> inertia;  // (2/5) m R^2 (kg m^2)
  std::vector<int> material;
  std::vector<int64_t> id;  // stable: case-file order, kept when particles are removed

  size_t size() const { return x.size(); }
  void add(int mat, double r, double density, Vec3 pos, Vec3 vel, Vec3 omega);

  // The field table: f(array) for every per-particle array, so that checkpoints and compaction
  // cannot miss one. Self is Particles or const Particles.
  template <class Self, class F>
  static void each_array(Self& p, F&& f) {
    f(p.x), f(p.v), f(p.w), f(p.f), f(p.torque), f(p.radius), f(p.mass), f(p.inertia);
    f(p.material), f(p.id);
  }
};

// Candidate contacts from the neighbour list, sorted by (i, j). j >= 0 is a particle with j > i;
// j < 0 is wall -(j+1). History and the last evaluation's results sit beside the keys.
// The contacts of one particle with one mesh wall (geometry/mesh_contact.hpp: at most 4, e.g. in
// a corner), each with its own history, carried from step to step by matching normals.
struct MeshSlots {
  static constexpr int kMax = 4;
  int n = 0;
  contact::ContactHistory history[kMax];
  Vec3 normal[kMax];
  double delta[kMax] = {};
  double F_normal[kMax] = {};
  double F_t[kMax] = {};
};

struct Contacts {
  // (every array in LineAligned storage: a large one in huge pages)
  LineVector<int> i, j;
  LineVector<int> mesh_set;  // index into State::mesh_slots for a mesh-wall entry, else -1
  // (64 bytes each, each on its own cache line)
  LineVector<contact::ContactHistory> history;
  LineVector<double> delta;     // overlap of the last evaluation (m), negative = gap
  LineVector<double> F_normal;  // net signed normal force (N)
  LineVector<double> F_t;       // |tangential force| (N)
  LineVector<char> is_active;   // touching or held by adhesion

  size_t size() const { return i.size(); }
  void resize(size_t n);

  // The field table of the per-contact arrays (see Particles::each_array).
  template <class Self, class F>
  static void each_array(Self& c, F&& f) {
    f(c.i), f(c.j), f(c.mesh_set), f(c.history), f(c.delta), f(c.F_normal), f(c.F_t);
    f(c.is_active);
  }
};

// The energy ledger of energy.csv (integrate/step.cpp: account_energy), carried in checkpoints so
// a resumed run keeps a closed balance.
struct EnergyLedger {
  double dissipated = 0.0;     // J, since t = 0: damping, sliding and rolling friction
  double external_work = 0.0;  // J, since t = 0: moving and servo walls, rotating frame, sinks
  double power = 0.0;          // W, the contacts' dissipative power at the last force pass
  double power_ext = 0.0;      // W, the walls' and the frame's power at the last force pass
  double balance0 = 0.0;       // J, total energy at t = 0 (the balance is relative to it)
};

// Where one pouring insert block stands (insert/insert.hpp), checkpointed with the State.
struct InsertProgress {
  int64_t next = 0;           // index of the next particle of the block's sequence to place
  int64_t batches = 0;        // batches placed so far
  int64_t short_batches = 0;  // batches that found no room for all their particles
  double mass = 0.0;          // kg inserted so far
  double start_time = -1.0;   // s; < 0: not started yet (waits for its phase)
  uint64_t rng = 0;           // state of the candidate stream
};

struct State {
  Particles particles;
  Contacts contacts;
  std::vector<MeshSlots> mesh_slots;
  std::vector<double> wall_offset;       // servo displacement of each wall along its normal (m)
  std::vector<double> wall_offset_rate;  // its rate (m/s)
  int64_t n_removed = 0;                 // particles removed at the domain boundary
  EnergyLedger energy;
  std::vector<InsertProgress> inserts;  // one per pouring insert block
  // steps x particles at which a particle had more distinct contacts with one mesh than
  // MeshSlots::kMax and the farthest were dropped (reported as a warning in summary.json)
  int64_t n_mesh_truncated = 0;
  double time = 0.0;
  int64_t step = 0;
};

// Remove the particles with keep[q] == 0: the arrays are compacted in order, and contacts with a
// removed particle are dropped (the others keep their history, renumbered).
void remove_particles(State& s, const std::vector<char>& keep);

// Reorder the particles: index q then holds the particle that was at order[q] (a permutation).
// Contacts are renumbered and sorted by (i, j) again; each pair keeps i < j, and a pair whose two
// particles swap places takes the history as seen from the other side (-xi, -m_roll). The mesh
// slots stay with their entries.
void permute_particles(State& s, const std::vector<int>& order);

// v becomes v[from[0]], v[from[1]], ... (the step of permute_particles for one array, a vector of
// any element and allocator; also for per-particle scratch that must follow the particles).
template <class Vector>
void gather_by(Vector& v, const std::vector<int>& from) {
  Vector out(from.size());
  for (size_t q = 0; q < from.size(); ++q) out[q] = v[static_cast<size_t>(from[q])];
  v.swap(out);
}

// FNV-1a hash of positions, velocities and angular velocities: equal hashes, equal states.
uint64_t state_hash(const State& s);

}  // namespace sg
