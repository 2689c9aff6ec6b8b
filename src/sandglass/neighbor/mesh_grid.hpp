#pragma once
// Triangles binned in hashed cells, so that the triangles near a particle are found in time
// independent of the mesh size: each triangle goes into every cell its box (grown by the search
// reach) touches, and a particle reads only its own cell.
#include <array>
#include <cstdint>
#include <vector>

#include "sandglass/core/vec3.hpp"

namespace sg {

struct MeshGrid {
  double inv_h = 0.0;
  uint64_t mask = 0;
  std::vector<int> start;  // n_buckets + 1
  std::vector<int> tri;    // triangle ids by bucket
};

// Bin the triangles (world vertices) into cells of edge h, each grown by `grow` (m).
void bin_triangles(MeshGrid& g, const std::vector<Vec3>& vertices,
                   const std::vector<std::array<int, 3>>& triangles, double h, double grow);

// Ids of the triangles whose closest point to x is nearer than dist, sorted, into out (cleared).
// dist must not exceed the `grow` the grid was built with.
void triangles_near(const MeshGrid& g, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles, Vec3 x, double dist,
                    std::vector<int>& out);

}  // namespace sg
