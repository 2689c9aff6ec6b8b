#pragma once
// The per-contact history, carried across steps and neighbour-list rebuilds (state/state.hpp:
// Contacts::history, MeshSlots::history) and checkpointed as it is. One 64-byte record, one cache
// line: the AVX-512 gather of the batch kernels loads it whole (integrate/pair_gather_avx512.hpp).
#include "sandglass/core/vec3.hpp"

namespace sg::contact {

struct ContactHistory {
  Vec3 xi;      // tangential spring elongation (m)
  Vec3 m_roll;  // Type C rolling spring torque (N m)
  int is_sliding = 0;
  // the largest overlap this contact has reached since it formed (m), for the overlap_history
  // adhesion (contact/adhesion.hpp); 0 for the other laws. Single precision (relative 6e-8) so
  // that the record stays one cache line: it fills what was padding beside is_sliding.
  float delta_max = 0.0f;
  // energy held by the tangential and rolling springs after the last update (J):
  // S_t |xi|^2 / 2 + |m_roll|^2 / (2 k_r)
  double e_spring = 0.0;
};

}  // namespace sg::contact
