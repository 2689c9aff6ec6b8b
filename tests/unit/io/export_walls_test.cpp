// Walls exported to STL read back as the same geometry (mesh walls exactly, to the 17 digits
// written), so a user can inspect in CAD what the run uses.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "sandglass/geometry/stl_reader.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/load_case.hpp"

namespace sg {
namespace {

TEST(ExportWalls, HourglassAndPlanesRoundTrip) {
  const std::string text = R"(time: {end: 1.0e-3}
materials:
  a: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [a, a], restitution: 1.0}
particles:
  - {material: a, radius: 1.0e-3, position: [0, 0, 0]}
walls:
  - {type: hourglass, material: a}
  - {type: plane, material: a, point: [0, 0, -0.05], normal: [0, 0, 1]}
)";
  const Case c = load_case_text(text, "t.yaml", ".");
  const auto dir =
      std::filesystem::temp_directory_path() / ("sg_export_walls_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  write_walls_stl(c.model, c.state, dir.string());
  const geometry::TriangleMesh back = geometry::read_stl((dir / "wall_0.stl").string());
  const geometry::TriangleMesh& orig = c.model.meshes[0];
  ASSERT_EQ(back.n_triangles(), orig.n_triangles());
  // every corner of every triangle, in order, exactly (17 significant digits round-trip a double)
  int n_diff = 0;
  for (int t = 0; t < orig.n_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = orig.vertices[orig.triangles[t][k]];
      const Vec3 b = back.vertices[back.triangles[t][k]];
      if (a.x != b.x || a.y != b.y || a.z != b.z) ++n_diff;
    }
  EXPECT_EQ(n_diff, 0) << "of " << 3 * orig.n_triangles() << " triangle corners";
  EXPECT_EQ(back.vertices.size(), orig.vertices.size());
  EXPECT_NEAR(back.enclosed_volume(), orig.enclosed_volume(), 1e-15);
  EXPECT_NEAR(back.area(), orig.area(), 1e-15);
  EXPECT_TRUE(back.is_closed());
  const geometry::TriangleMesh plane = geometry::read_stl((dir / "wall_1.stl").string());
  EXPECT_EQ(plane.n_triangles(), 2);
  for (const Vec3& v : plane.vertices) EXPECT_NEAR(v.z, -0.05, 1e-15);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sg
