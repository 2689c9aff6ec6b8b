// Particles read from a LAMMPS data file (particles: {file, format: lammps_data, material}):
// positions, radii and order as written; every malformed file refused naming file, line and key.
#include "sandglass/io/lammps_data.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

const char* kCase = R"(time: {end: 1.0e-3, step: 1e-6}
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [glass, glass]
    restitution: 0.5
particles:
  file: FILE
  format: FORMAT
  material: glass
)";

struct Tmp {
  fs::path dir;
  Tmp() {
    dir = fs::temp_directory_path() /
          ("sg_lammps_data_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
           "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~Tmp() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  Case load(const std::string& file, const std::string& format = "lammps_data") const {
    std::string t = kCase;
    t.replace(t.find("FILE"), 4, file);
    t.replace(t.find("FORMAT"), 6, format);
    return load_case_text(t, "case.yaml", dir.string());
  }
};

const std::string kGood =
    "title line 5 atoms\n\n3 atoms\n1 atom types\n\n-1 1 xlo xhi\n\nAtoms # sphere\n\n"
    "7 1 0.002 2500 0.0 0.0 0.001\n"
    "2 1 0.001 2500 0.005 0.0 0.001\n"
    "9 1 0.002 2500 0.0 0.006 0.002   # a comment\n\nVelocities\n\n7 0 0 0 0 0 0\n";

TEST(LammpsData, ReadsAtomsInFileOrder) {
  Tmp t;
  t.write("p.data", kGood);
  const Case c = t.load("p.data");  // relative to the case file's directory
  const Particles& p = c.state.particles;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p.radius[0], 0.001);
  EXPECT_DOUBLE_EQ(p.radius[1], 0.0005);
  EXPECT_DOUBLE_EQ(p.x[1].x, 0.005);
  EXPECT_DOUBLE_EQ(p.x[2].y, 0.006);
  EXPECT_DOUBLE_EQ(p.x[2].z, 0.002);
  EXPECT_EQ(p.id[2], 2);  // ids are the case order, as for every particle source
  EXPECT_DOUBLE_EQ(p.v[0].z, 0.0);
}

TEST(LammpsData, ThePeersPackingLoads) {
  const std::string path =
      std::string(SANDGLASS_SOURCE_DIR) + "/../shared/peers/data/packing_5000.data";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const std::vector<DataParticle> d = read_lammps_data(path, "particles.file");
  ASSERT_EQ(d.size(), 5000u);
  EXPECT_DOUBLE_EQ(d[0].radius, 0.00075);
  EXPECT_DOUBLE_EQ(d[0].x.z, 0.000745922402851);
}

void expect_error(const Tmp& t, const std::string& text, int line, const std::string& why,
                  const std::string& format = "lammps_data") {
  const std::string f = text.empty() ? "missing.data" : "bad.data";
  if (!text.empty()) t.write(f, text);
  try {
    t.load(f, format);
    FAIL() << "accepted: " << why;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    if (line >= 0) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
    EXPECT_NE(e.key().find("particles"), std::string::npos) << e.what();
  }
}

TEST(LammpsData, BadFilesNameFileLineKey) {
  Tmp t;
  expect_error(t, "", 8, "no such file");
  expect_error(t, kGood, 9, "unknown format 'xyz'", "xyz");
  expect_error(t, "t\n\n1 atoms\n\nAtoms\n\n1 1 0.002 2500 0.0 0.0\n", 7, "id type diameter");
  expect_error(t, "t\n\n1 atoms\n\nAtoms\n\n1 1 0.002 2500 0.0 x 0.0\n", 7, "id type diameter");
  expect_error(t, "t\n\n1 atoms\n\nAtoms\n\n1 1 -0.002 2500 0.0 0.0 0.0\n", 7, "diameter");
  expect_error(t, "t\n\n2 atoms\n\nAtoms\n\n1 1 0.002 2500 0.0 0.0 0.0\n", -1, "header says 2");
  expect_error(t, "t\n\n1 atoms\n\n", -1, "no 'Atoms' section");
  expect_error(t, "t\n\n1 atoms\n\nAtoms\n\n1 1 0.002 3000 0.0 0.0 0.0\n", 10, "has density 3000");
}

}  // namespace
}  // namespace sg
