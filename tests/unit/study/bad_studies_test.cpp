// The catalogue of malformed study files in tests/data/bad_studies: bad study keys and values
// (read by the study's own parser), and `set:` entries, level and seed keys, calibrated
// parameters and centrifuge keys that the scenario case refuses (found by the engine's `check`,
// a child process, before anything runs). Each file goes through the real binary,
//   sandglass study FILE --dry-run --out DIR
// which must exit with code 2, print nothing on stdout, make no DIR, and print one line on stderr,
//   error: FILE:LINE: key 'KEY': REASON
// with the study file, the line and the key given by the file's first line,
//   # expect: <line>: key '<key>': <how the reason begins>
// A message cut from the front, wrapped in another, or followed by a second one fails. A few
// entries also go through `sandglass study FILE` (no dry run), which must say the same. The
// directory is read at run time: a file added there is tested without touching this source.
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

namespace {

namespace fs = std::filesystem;

fs::path catalogue_dir() {
  return fs::path(SANDGLASS_SOURCE_DIR) / "tests" / "data" / "bad_studies";
}

std::vector<fs::path> catalogue_files() {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(catalogue_dir(), ec))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

struct Expectation {
  bool ok = false;
  int line = -1;
  std::string key, reason, header;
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
  return x;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Outcome {
  int code = -1;
  std::string out, err;
  bool made_out_dir = false;
};

// `sandglass study FILE [--dry-run] --out DIR` with stdout and stderr captured
Outcome study(const fs::path& file, bool dry_run, const std::string& tag) {
  const fs::path tmp =
      fs::temp_directory_path() / ("sg_bad_study_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path out_dir = tmp / "out";
  const std::string cmd = std::string("SANDGLASS_PYTHON=/nonexistent '") + SANDGLASS_CLI +
                          "' study '" + file.string() + "'" + (dry_run ? " --dry-run" : "") +
                          " --workers 1 --quiet --out '" + out_dir.string() + "' > '" +
                          (tmp / "stdout").string() + "' 2> '" + (tmp / "stderr").string() + "'";
  const int st = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  o.out = slurp(tmp / "stdout");
  o.err = slurp(tmp / "stderr");
  o.made_out_dir = fs::exists(out_dir);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return o;
}

// exit 2, no output, and stderr exactly one line naming the file, line and key of x, whose reason
// begins as x says
void expect_refused(const Outcome& o, const fs::path& file, const Expectation& x) {
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_EQ(o.out, "");
  EXPECT_FALSE(o.made_out_dir) << "a refused study made its output directory";
  ASSERT_FALSE(o.err.empty());
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "one message, not several:\n"
                                                             << o.err;
  const std::string head =
      "error: " + file.string() + ":" + std::to_string(x.line) + ": key '" + x.key + "': ";
  ASSERT_EQ(o.err.rfind(head, 0), 0u) << "expected it to begin \"" << head << "\", is:\n" << o.err;
  const std::string reason = o.err.substr(head.size(), o.err.size() - head.size() - 1);
  EXPECT_EQ(reason.rfind(x.reason, 0), 0u)
      << "reason \"" << reason << "\" does not begin \"" << x.reason << "\"";
  for (const char* wrapped : {"(expand)", "(check)", "error: ", "[expand", "[check"})
    EXPECT_EQ(reason.find(wrapped), std::string::npos) << "wrapped message: " << reason;
}

TEST(BadStudyCatalogue, HasWellFormedEntries) {
  const std::vector<fs::path> files = catalogue_files();
  EXPECT_GE(files.size(), 20u) << "catalogue " << catalogue_dir();
  static const std::regex name_form(R"(^(\d\d)_[a-z0-9_]+\.yaml$)");
  std::set<std::string> numbers;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    std::smatch m;
    const std::string name = f.filename().string();
    EXPECT_TRUE(std::regex_match(name, m, name_form)) << "name must be NN_short_name.yaml";
    if (!m.empty()) {
      EXPECT_TRUE(numbers.insert(m[1].str()).second) << "number used twice";
    }
    const Expectation x = expectation_of(f);
    EXPECT_TRUE(x.ok) << "first line must be \"# expect: <line>: key '<key>': <reason>\", is \""
                      << x.header << "\"";
    EXPECT_GE(x.line, 1);
  }
}

class BadStudy : public ::testing::TestWithParam<fs::path> {};

TEST_P(BadStudy, DryRunExitsWith2NamingFileLineAndKey) {
  const fs::path file = GetParam();
  const Expectation x = expectation_of(file);
  ASSERT_TRUE(x.ok) << "malformed first line: " << x.header;
  expect_refused(study(file, true, file.stem().string()), file, x);
}

std::string param_name(const ::testing::TestParamInfo<fs::path>& info) {
  std::string s = info.param.stem().string();
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadStudy, ::testing::ValuesIn(catalogue_files()), param_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BadStudy);  // an empty folder fails the count test

TEST(BadStudyRun, WithoutDryRunTheSameMessageBeforeAnythingRuns) {
  // the engine's refusals, which the study met only when a run was expanded, and one of its own
  int tested = 0;
  for (const fs::path& file : catalogue_files()) {
    const std::string n = file.filename().string();
    if (n.find("_set_unknown_key") == std::string::npos &&
        n.find("_set_index_out_of_range") == std::string::npos &&
        n.find("_calibration_parameter_unknown") == std::string::npos &&
        n.find("_unknown_top_level_key") == std::string::npos)
      continue;
    SCOPED_TRACE(n);
    ++tested;
    expect_refused(study(file, false, "run_" + file.stem().string()), file, expectation_of(file));
  }
  EXPECT_EQ(tested, 4);
}

}  // namespace
