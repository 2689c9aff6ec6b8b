#pragma once
// Neighbour search: hashed cell list with a Verlet skin. Candidate pairs are those whose surface
// gap is below max_adhesion_distance + skin; a particle-wall candidate likewise. The cell edge is
// the largest candidate distance between centres, so each particle looks at 27 cells; cells are
// hashed into 2N buckets, so memory and cost stay linear in N wherever particles go (no domain
// is needed). Contact history is carried across rebuilds by merging the sorted (i, j) keys.
// Along a periodic axis (model/periodic.hpp) the cells are counted from domain.min, a whole
// number per period, and the 27-cell stencil wraps; pair distances are nearest-image.
#include "sandglass/model/model.hpp"
#include "sandglass/state/state.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {

// Below this many particles the rebuild leaves their order alone (model.sort_particles): their
// data fits in the cache in any order.
inline constexpr int kMinSortParticles = 1024;
// The particles are re-sorted at every kSortEvery-th rebuild (the first included).
inline constexpr int kSortEvery = 4;

// True when some particle moved more than skin/2 since the last rebuild, or came more than
// skin/2 closer to a moving wall; a mesh wall that moved that far counts only while a particle
// can touch it (its centre within radius + adhesion distance of the mesh's box).
bool needs_rebuild(const Model& model, const State& state, const Workspace& ws);

// Rebuild state.contacts (keeping history of surviving pairs) and the gather index in ws. With
// model.sort_particles (and at least kMinSortParticles particles), every kSortEvery-th rebuild
// first puts the particles in the Morton order of their cells (state/state.hpp:
// permute_particles), so that a block of the force pass is a compact piece of space and its
// partners sit near it in memory; the order depends on the positions alone, never on the thread
// count. Outputs list particles by id.
void rebuild_neighbors(const Model& model, State& state, Workspace& ws);

// Remove the particles with keep[q] == 0 (state/state.hpp) and keep the neighbour list: the
// surviving candidates stay valid (removing particles brings none closer), so no rebuild is due.
void remove_keeping_list(State& state, Workspace& ws, const std::vector<char>& keep);

// Index of each particle's contacts for the force gather, and the slots of the results kept for
// later passes (state/workspace.hpp), from the sorted contact list; the kept results start at
// zero.
void build_gather_index(const State& state, Workspace& ws);

// Candidate triangles of the mesh entries of a restored contact list (resume from a checkpoint):
// from the positions and wall poses of the last rebuild (ws.x_at_build, ws.walls_build).
void restore_mesh_candidates(const Model& model, const State& state, Workspace& ws);

// Wall poses at state.time (and at the middle of the step that ended there) into ws.
void update_wall_frames(const Model& model, const State& state, Workspace& ws);

}  // namespace sg
