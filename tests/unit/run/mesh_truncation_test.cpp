// A particle keeps at most MeshSlots::kMax = 4 distinct contacts with one mesh (the nearest); a
// fifth and more are dropped. The run counts those events (State::n_mesh_truncated) and says so
// in summary.json (warnings) and on stderr. Scenes: an alumina sphere, R = 1 mm, no gravity,
// squeezed by 1 um on every face of a closed box 1.998 mm wide (6 distinct contacts: 2 dropped at
// every step), and the same sphere in the corner of a box (3 contacts: nothing dropped).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"

namespace sg {
namespace {

std::string run_and_read_summary(const std::string& walls, const std::string& position,
                                 const std::string& tag, int64_t& n_truncated) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sg_mesh_trunc_" + tag + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string text = R"(time: {end: 1.0e-4, step: 5.0e-6}
gravity: [0, 0, 0]
materials:
  a: {density: 3827, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [a, a], restitution: 0.5}
particles:
  - {material: a, radius: 1.0e-3, position: )" +
                           position + R"(}
walls:
  - )" + walls + R"(
output: {vtk: false, particles_csv: false, contacts_csv: false}
checkpoint: {enabled: false}
)";
  Case c = load_case_text(text, "trunc.yaml", dir.string());
  RunOptions o;
  o.out_dir = dir.string();
  o.progress = false;
  run_case(c, o);
  n_truncated = c.state.n_mesh_truncated;
  std::ifstream in(dir / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::remove_all(dir);
  return ss.str();
}

TEST(MeshTruncation, SixFacesCountedAndWarned) {
  int64_t n = 0;
  const std::string s = run_and_read_summary(
      "{type: box, material: a, min: [-0.999e-3, -0.999e-3, -0.999e-3], max: [0.999e-3, "
      "0.999e-3, 0.999e-3]}",
      "[0, 0, 0]", "six", n);
  // 20 steps, each with one particle holding 6 distinct contacts: 20 truncations
  EXPECT_EQ(n, 20);
  EXPECT_NE(s.find("\"warnings\": [\"mesh walls: 20 times a particle touched one mesh at more "
                   "than 4 distinct points"),
            std::string::npos)
      << s;
}

TEST(MeshTruncation, CornerIsNotTruncated) {
  int64_t n = -1;
  const std::string s = run_and_read_summary(
      "{type: box, material: a, min: [-0.999e-3, -0.999e-3, -0.999e-3], max: [5.0e-3, 5.0e-3, "
      "5.0e-3]}",
      "[0, 0, 0]", "corner", n);
  EXPECT_EQ(n, 0);
  EXPECT_EQ(s.find("mesh walls:"), std::string::npos) << s;
}

}  // namespace
}  // namespace sg
