#pragma once
// Triangles binned in hashed cells, so that the triangles near a particle are found in time
// independent of the mesh size: each triangle goes into (at least) every cell that some point
// within the search reach (`grow`) of it can fall in, and a particle reads only its own cell.
// Blocks of 4^3 cells are tested against the triangle itself and their cells against its plane,
// not the triangle's bounding box, so a long thin triangle across the grid fills only the cells
// along it (the box of the hourglass's front face spans ~2,000 cells), and each entry keeps the
// triangle's plane for a one-dot-product rejection. A grid whose vertices, triangles, cell edge
// and reach are unchanged since the last binning is kept as it is (a static mesh is binned once).
#include <array>
#include <cstdint>
#include <vector>

#include "sandglass/core/vec3.hpp"

namespace sg {

// A triangle's plane: unit normal n (0 when degenerate) and offset d, dot(n, x) - d the signed
// distance; tol bounds its round-off (m).
struct TrianglePlane {
  Vec3 n;
  double d = 0.0, tol = 0.0;
};

struct MeshGrid {
  double inv_h = 0.0;
  uint64_t mask = 0;
  std::vector<int> start;  // n_buckets + 1
  std::vector<int> tri;    // triangle ids by bucket
  std::vector<TrianglePlane> plane;  // by triangle id
  // what the grid was binned from (to keep it when nothing changed)
  double h = 0.0, grow = -1.0;
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  int64_t n_binned = 0;  // times the triangles were binned (not kept)
};

// True when some point within distance r of the triangle (a, b, c) (unit normal n, 0 when
// degenerate) may lie within distance s of the point p, i.e. when the distance from p to the
// triangle may be below r + s. Conservative: false only when the distance exceeds r + s by more
// than round-off (a relative 1e-9 margin).
bool triangle_may_reach(Vec3 p, double s, Vec3 a, Vec3 b, Vec3 c, Vec3 n, double r);

// The same for the plane through a with unit normal n: false only when the plane is farther than
// r + s from p beyond round-off (so is any triangle in it).
bool plane_may_reach(Vec3 p, double s, Vec3 a, Vec3 n, double r);

// Bin the triangles (world vertices) into cells of edge h, each grown by `grow` (m); keeps g as
// it is when the vertices, triangles, h and grow are those of its last binning.
void bin_triangles(MeshGrid& g, const std::vector<Vec3>& vertices,
                   const std::vector<std::array<int, 3>>& triangles, double h, double grow);

// Ids of the triangles whose closest point to x is nearer than dist, sorted, into out (cleared).
// dist must not exceed the `grow` the grid was built with.
void triangles_near(const MeshGrid& g, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles, Vec3 x, double dist,
                    std::vector<int>& out);

}  // namespace sg
