// The catalogue of malformed case files in tests/data/bad_cases, plain cases and every scenario
// type (hourglass 300-307, direct_shear 320-333, min_bulk_density and repose 340-352: an unknown
// key, a wrong unit, an out-of-range value, a conflicting core key each): every file is refused by
// what `sandglass check` does (scenario::check_case_file) with an InputError that names exactly
// the file, the line and the key given by its first line,
//   # expect: <line>: key '<key>': <substring of the reason>
// and `sandglass check` on a few of them exits with code 2, prints the same message on stderr and
// creates no output directory. The directory is read at run time: a file added there is tested
// without touching this source.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/io/case_file.hpp"
#include "sandglass/scenario/multi_run.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

fs::path catalogue_dir() {
  return fs::path(SANDGLASS_SOURCE_DIR) / "tests" / "data" / "bad_cases";
}

// The .yaml files of the catalogue, sorted by name.
std::vector<fs::path> catalogue_files() {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(catalogue_dir(), ec))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

struct Expectation {
  bool ok = false;  // the first line has the expected form
  int line = -1;
  std::string key;
  std::string reason;  // a substring of the reason
  std::string header;  // the first line as written
};

Expectation expectation_of(const fs::path& file) {
  Expectation x;
  std::ifstream in(file, std::ios::binary);
  std::getline(in, x.header);
  static const std::regex form(R"(^# expect: (\d+): key '([^']+)': (.+)$)");
  std::smatch m;
  if (!std::regex_match(x.header, m, form)) return x;
  x.ok = true;
  x.line = std::stoi(m[1].str());
  x.key = m[2].str();
  x.reason = m[3].str();
  while (!x.reason.empty() && (x.reason.back() == ' ' || x.reason.back() == '\r'))
    x.reason.pop_back();
  return x;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// ---------------------------------------------------------------- the catalogue itself

TEST(BadCaseCatalogue, HasAtLeast45WellFormedEntries) {
  const std::vector<fs::path> files = catalogue_files();
  EXPECT_GE(files.size(), 45u) << "catalogue " << catalogue_dir();
  static const std::regex name_form(R"(^(\d\d\d?)_[a-z0-9_]+\.yaml$)");
  std::set<std::string> numbers;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    std::smatch m;
    const std::string name = f.filename().string();
    EXPECT_TRUE(std::regex_match(name, m, name_form))
        << "name must be NN_short_name.yaml or NNN_short_name.yaml";
    if (!m.empty()) {
      EXPECT_TRUE(numbers.insert(m[1].str()).second) << "number used twice";
    }
    const Expectation x = expectation_of(f);
    EXPECT_TRUE(x.ok) << "first line must be \"# expect: <line>: key '<key>': <reason>\", is \""
                      << x.header << "\"";
    EXPECT_GE(x.line, 1);
    EXPECT_FALSE(x.reason.empty());
  }
}

// ---------------------------------------------------------------- each entry is refused

class BadCase : public ::testing::TestWithParam<fs::path> {};

TEST_P(BadCase, RefusedWithFileLineKeyAndReason) {
  const fs::path file = GetParam();
  const Expectation x = expectation_of(file);
  ASSERT_TRUE(x.ok) << "malformed first line: " << x.header;
  const std::string path = file.string();
  try {
    const std::string ok = scenario::check_case_file(path);  // what `check` and `run` read
    ADD_FAILURE() << "accepted (" << ok << "); expected " << x.header;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_EQ(e.line(), x.line) << e.what();
    EXPECT_EQ(e.key(), x.key) << e.what();
    EXPECT_TRUE(contains(e.reason(), x.reason))
        << "reason \"" << e.reason() << "\" lacks \"" << x.reason << "\"";
    EXPECT_EQ(std::string(e.what()),
              path + ":" + std::to_string(e.line()) + ": key '" + e.key() + "': " + e.reason());
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than InputError: " << e.what();
  }
}

std::string param_name(const ::testing::TestParamInfo<fs::path>& info) {
  std::string s = info.param.stem().string();
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadCase, ::testing::ValuesIn(catalogue_files()), param_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BadCase);  // an empty folder fails the count test

// ---------------------------------------------------------------- the CLI on a few entries

int run_command(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("sg_bad_" + tag + "_" + std::to_string(getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// The catalogue file whose name is NN_<short_name>.yaml (or NNN_).
fs::path entry(const std::string& short_name) {
  for (const fs::path& f : catalogue_files()) {
    const std::string n = f.filename().string();
    const size_t cut = n.find('_');
    if (cut != std::string::npos && n.substr(cut + 1) == short_name + ".yaml") return f;
  }
  return {};
}

TEST(BadCaseCli, CheckAndRunExitWith2AndNameFileLineKey) {
  // each copied alone into a fresh folder, so an output directory made next to it would show
  const std::vector<std::string> picks = {"unknown_top_level_key",
                                          "wrong_dimension",
                                          "fill_box_inverted",
                                          "output_interval_below_step",
                                          "yaml_syntax_error",
                                          "top_level_not_mapping",
                                          "missing_particle_wall_interaction",
                                          "direct_shear_stress_wrong_unit",
                                          "direct_shear_restitution_above_one",
                                          "repose_unknown_key"};
  int tested = 0;
  for (const std::string& pick : picks) {
    SCOPED_TRACE(pick);
    const fs::path src = entry(pick);
    if (src.empty()) {
      ADD_FAILURE() << "catalogue entry NN_" << pick << ".yaml not found";
      continue;
    }
    const Expectation x = expectation_of(src);
    ASSERT_TRUE(x.ok);
    TempDir tmp("cli_" + std::to_string(tested));
    const fs::path case_path = tmp.path / src.filename();
    fs::copy_file(src, case_path);
    const fs::path err = tmp.path / "stderr.txt";
    const std::string expect =
        "error: " + case_path.string() + ":" + std::to_string(x.line) + ": key '" + x.key + "': ";
    for (const char* sub : {"check", "run"}) {
      SCOPED_TRACE(sub);
      const std::string extra = std::string(sub) == "run" ? " --threads 1 --quiet" : "";
      const std::string cmd = std::string("\"") + SANDGLASS_CLI + "\" " + sub + " \"" +
                              case_path.string() + "\"" + extra + " > /dev/null 2> \"" +
                              err.string() + "\"";
      EXPECT_EQ(run_command(cmd), 2);
      const std::string text = slurp(err);
      const size_t at = text.find(expect);
      EXPECT_NE(at, std::string::npos) << "stderr: " << text << "\nexpected: " << expect;
      if (at != std::string::npos) {
        EXPECT_TRUE(contains(text.substr(at + expect.size()), x.reason))
            << "stderr: " << text << "\nexpected reason: " << x.reason;
      }
      fs::remove(err);
      // nothing was run: the folder holds the case file only
      std::vector<std::string> left;
      for (const auto& e : fs::directory_iterator(tmp.path)) left.push_back(e.path().filename());
      EXPECT_EQ(left, std::vector<std::string>{case_path.filename().string()})
          << "an output directory or file was created";
      EXPECT_FALSE(fs::exists(tmp.path / "out"));
      EXPECT_FALSE(fs::exists(tmp.path / "res"));
    }
    ++tested;
  }
  EXPECT_GE(tested, 5);
}

}  // namespace
}  // namespace sg
