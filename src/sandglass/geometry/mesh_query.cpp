// Host-side sphere queries on a TriangleMesh.
#include "sandglass/geometry/mesh_query.hpp"

#include <vector>

namespace sg::geometry {

// Closest point of triangle t to c, as a candidate.
MeshCandidate mesh_candidate(const TriangleMesh& mesh, int t, Vec3 c) {
  return mesh_candidate(c, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), mesh.normals[t],
                        t);
}

// Candidates computed once, then selected.
MeshContacts sphere_mesh_contacts(const TriangleMesh& mesh, std::span<const int> triangle_ids,
                                  Vec3 c, double R, double gap_max, MeshContactOptions opt) {
  std::vector<MeshCandidate> cand;
  cand.reserve(triangle_ids.size());
  for (const int t : triangle_ids) cand.push_back(mesh_candidate(mesh, t, c));
  return select_mesh_contacts(cand.data(), static_cast<int>(cand.size()), c, R, gap_max, opt);
}

// All triangles.
MeshContacts sphere_mesh_contacts(const TriangleMesh& mesh, Vec3 c, double R, double gap_max,
                                  MeshContactOptions opt) {
  std::vector<MeshCandidate> cand;
  cand.reserve(mesh.triangles.size());
  for (int t = 0; t < mesh.n_triangles(); ++t) cand.push_back(mesh_candidate(mesh, t, c));
  return select_mesh_contacts(cand.data(), static_cast<int>(cand.size()), c, R, gap_max, opt);
}

}  // namespace sg::geometry
