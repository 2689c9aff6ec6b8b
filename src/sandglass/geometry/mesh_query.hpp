#pragma once
// Host-side sphere queries on a TriangleMesh: the closest-point candidates of a list of triangles
// (from a neighbour grid, or all of them) fed to select_mesh_contacts (mesh_contact.hpp).
#include <span>

#include "sandglass/geometry/mesh_contact.hpp"
#include "sandglass/geometry/triangle_mesh.hpp"

namespace sg::geometry {

// Candidate of triangle t of mesh for the sphere centre c.
MeshCandidate mesh_candidate(const TriangleMesh& mesh, int t, Vec3 c);

// Distinct contacts of a sphere (centre c, radius R) with the triangles listed in triangle_ids,
// within the gap gap_max (m). Ids may repeat and come in any order.
MeshContacts sphere_mesh_contacts(const TriangleMesh& mesh, std::span<const int> triangle_ids,
                                  Vec3 c, double R, double gap_max, MeshContactOptions opt = {});

// The same over every triangle of the mesh (brute force, for tests and small meshes).
MeshContacts sphere_mesh_contacts(const TriangleMesh& mesh, Vec3 c, double R, double gap_max,
                                  MeshContactOptions opt = {});

}  // namespace sg::geometry
