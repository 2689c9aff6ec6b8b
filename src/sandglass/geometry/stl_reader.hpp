#pragma once
// STL reader (ASCII and binary) into a welded TriangleMesh.
//
// Format detection: binary when the file size is exactly 84 + 50 n, n the little-endian count at
// byte 80 (many binary files also begin with "solid", so the keyword alone proves nothing); else
// ASCII when it begins with "solid" and holds only text bytes. Keywords are case-insensitive,
// several "solid ... endsolid" blocks are read into one mesh, and facet normals are read but not
// used: normals follow the vertex order (counter-clockwise seen from outside), as the STL
// specification requires and most tools assume.
//
// Rejected with sg::InputError(file, line or 0 for binary, "facet N" (1-based, counted over the
// whole file) or "stl"/"scale" for file-level problems, reason):
//   - a non-finite vertex; a degenerate facet, area <= 1e-12 longest_edge^2, or two corners closer
//     than the welding tolerance (1e-12 of the mesh's bounding-box diagonal);
//   - a truncated file (binary: fewer bytes than the header announces; ASCII: it ends inside a
//     facet or before "endsolid"), a binary file with trailing bytes, an unknown keyword, a bad
//     number, text after the last "endsolid";
//   - a mesh without facets, a scale that is not positive and finite, a file that cannot be read.
// Memory is bounded by the input size: a binary header count is checked against the size before
// anything is allocated. parse_stl throws nothing but sg::InputError (and std::bad_alloc), so a
// fuzzer can call it on any bytes.
#include <string>
#include <string_view>

#include "sandglass/geometry/triangle_mesh.hpp"

namespace sg::geometry {

// Read the STL file at path, vertices multiplied by scale (e.g. 1e-3 for a file in mm).
TriangleMesh read_stl(const std::string& path, double scale = 1.0);

// Parse STL bytes held in memory; file names the source in error messages.
TriangleMesh parse_stl(std::string_view data, const std::string& file, double scale = 1.0);

// True when parse_stl would read data as binary STL (the size rule above).
bool is_binary_stl(std::string_view data);

}  // namespace sg::geometry
