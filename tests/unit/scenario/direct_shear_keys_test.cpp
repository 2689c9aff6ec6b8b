// Bad direct_shear scenario keys: every file of tests/data/bad_scenarios is refused with an
// InputError naming the file, line and key of its first line
//   # expect: <line>: key '<key>': <substring of the reason>
// and the shipped example's sub-cases all parse.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/scenario/direct_shear.hpp"

namespace sg::scenario {
namespace {

namespace fs = std::filesystem;

TEST(DirectShearKeys, BadScenarioCatalogue) {
  const fs::path dir = fs::path(SANDGLASS_SOURCE_DIR) / "tests" / "data" / "bad_scenarios";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml" &&
        e.path().filename().string().find("direct_shear") != std::string::npos)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u);
  static const std::regex form(R"(^# expect: (\d+): key '([^']+)': (.+)$)");
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    std::ifstream in(f);
    std::string header;
    std::getline(in, header);
    std::smatch m;
    ASSERT_TRUE(std::regex_match(header, m, form)) << header;
    try {
      check_direct_shear(load_yaml_file(f.string()), f.string());
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), f.string());
      EXPECT_EQ(e.line(), std::stoi(m[1].str())) << e.what();
      EXPECT_EQ(e.key(), m[2].str()) << e.what();
      EXPECT_NE(e.reason().find(m[3].str()), std::string::npos) << e.what();
    }
  }
}

TEST(DirectShearKeys, ExampleSubCasesParse) {
  const std::string f =
      (fs::path(SANDGLASS_SOURCE_DIR) / "examples" / "direct_shear" / "direct_shear.yaml").string();
  EXPECT_NO_THROW(check_direct_shear(load_yaml_file(f), f));
  const DirectShearSpec s = read_direct_shear(load_yaml_file(f), f);
  EXPECT_NEAR(s.d_mean, 6 * (0.274 * 222e-6 + 0.452 * 258e-6 + 0.274 * 294e-6), 1e-15);
  EXPECT_EQ(s.packings.size(), 2u);
  EXPECT_EQ(s.normal_stresses.size(), 3u);
}

}  // namespace
}  // namespace sg::scenario
