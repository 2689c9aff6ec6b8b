#pragma once
// Workspace: scratch that a step needs and that can be rebuilt from Model + State at any time
// (not part of a checkpoint).
#include <cstdint>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/neighbor/mesh_grid.hpp"
#include "sandglass/state/state.hpp"

namespace sg {

// The force pass visits the particles in fixed blocks, a block on one thread (integrate/step.cpp);
// the gather index lists only the contacts between two blocks. For n particles the blocks hold
// n / 8 particles (at least 8 blocks, for the threads to share), within 64 to 512: a function of
// n alone, so the sums do not depend on the thread count.
inline constexpr int kMaxParticleBlock = 512;
inline int particle_block(int n) {
  const int b = (n + 7) / 8;
  return b < 64 ? 64 : b > kMaxParticleBlock ? kMaxParticleBlock : b;
}

// The energy terms of a force pass over some contacts.
struct EnergyTerms {
  double power = 0.0;      // dissipative power (W)
  double power_ext = 0.0;  // the walls' power on the particles (W)
  double released = 0.0;   // spring energy released this pass (J)
};

struct Workspace {
  // neighbour grid (hashed cells, counting sort)
  std::vector<int64_t> cell;           // 3 per particle: integer cell coordinates
  std::vector<int> bucket_start;       // n_buckets + 1
  std::vector<int> bucket_particle;    // particles ordered by bucket
  std::vector<int> count;              // per-particle candidate counts
  std::vector<Vec3> x_at_build;        // positions at the last rebuild
  double build_time = 0.0;             // time of the last rebuild
  std::vector<WallFrame> walls_now;    // wall poses at the current time
  std::vector<WallFrame> walls_mid;    // at the middle of the last step (moves springs)
  std::vector<WallFrame> walls_build;  // at the last rebuild
  // mesh walls (indexed by wall; empty for planes): world vertices and normals now, triangle grid
  std::vector<std::vector<Vec3>> mesh_vertices, mesh_normals;
  std::vector<MeshGrid> mesh_grids;
  // candidate triangles of mesh set s: tri_ids[tri_start[s] .. tri_start[s+1])
  std::vector<int> tri_start, tri_ids;
  bool has_list = false;
  int64_t n_rebuilds = 0;

  // gather: contacts k with contacts.i[k] == p are [i_start[p], i_start[p+1]).
  // The results a later pass needs are kept per slot: the share of the partner j for a pair whose
  // particles lie in two blocks of `block` particles (force on i, torque on j; the gather pass
  // subtracts and adds them), and the force and torque on the particle for each wall entry (wall
  // loads, servos). slot[k] is contact k's slot, -1 for a pair within one block. The pairs' slots
  // come first, grouped by partner: those of particle p are [j_start[p], j_start[p+1]), in
  // contact order; the walls' follow, in contact order. A slot of a contact without force holds
  // zeros.
  std::vector<int> i_start, j_start, slot;
  int block = kMaxParticleBlock;  // particles per block of the gather index (particle_block)
  std::vector<Vec3> kept_force, kept_torque;
  // energy bookkeeping of the force pass (contact::ContactResult::power, released), summed per
  // block of particles (integrate/step.cpp: kParticleBlock)
  std::vector<EnergyTerms> energy_blocks;
  // per block: its cost for sharing the blocks out among the threads (its time in the last
  // pass, s), and this pass's times
  std::vector<double> block_cost, block_time;
  std::vector<double> power_body;  // per particle: the rotating frame's power (W), if any

  // the contact list before the last rebuild: its storage holds the next one (no allocation and
  // no zeroing of a fresh list at every rebuild)
  Contacts spare;

  // velocities at the evaluation time (v_{n+1/2} + dt/2 a_n)
  std::vector<Vec3> v_eval, w_eval;

  // periodic boundaries with gravity along a periodic axis: the particles wrapped in this step
  // and their shifts (m), for the energy ledger; flags are cleared once booked
  std::vector<char> wrapped;
  std::vector<Vec3> wrap_shift;
};

}  // namespace sg

namespace sg {
// Loops shorter than this run on one thread: an OpenMP region costs more than it saves there.
inline constexpr int kMinParallel = 1024;
}  // namespace sg
