// The engine's one way to run a plotting script (run/plot.hpp): the compiled-in scripts are
// those of scripts/, a figure is drawn from them with no trace left in the temporary folder, and
// a missing matplotlib, a missing python3 or a failing script become a warning of the run (the
// scenarios) or a figure message (the study). The scripts themselves: tests/scripts.
#include "sandglass/run/plot.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sandglass/io/output.hpp"
#include "sandglass/scenario/scenario.hpp"
#include "sandglass/study/report_kit.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

// A scratch folder with a min_bulk_density output (what plot_heap.py draws mould_profile.png
// from), a private TMPDIR, and the environment variables of run_plot unset; all restored after.
class Plot : public ::testing::Test {
 protected:
  fs::path root, out, tmp;
  void SetUp() override {
    root = fs::temp_directory_path() /
           ("sg_plot_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::remove_all(root);
    out = root / "out";
    tmp = root / "tmp";
    fs::create_directories(out);
    fs::create_directories(tmp);
    write(out / "mould_profile.csv",
          "z_low_m,z_high_m,packing_fraction\n0,0.001,0.55\n0.001,0.002,0.56\n");
    write(out / "summary.json", "{\"packing_fraction\": 0.555}\n");
    for (const char* v : {"SANDGLASS_SCRIPTS_DIR", "SANDGLASS_PYTHON", "PYTHONPATH", "TMPDIR"}) {
      const char* x = std::getenv(v);
      saved.emplace_back(v, x ? std::optional<std::string>(x) : std::nullopt);
      unsetenv(v);
    }
    setenv("TMPDIR", tmp.c_str(), 1);
  }
  void TearDown() override {
    for (const auto& [k, v] : saved)
      if (v)
        setenv(k.c_str(), v->c_str(), 1);
      else
        unsetenv(k.c_str());
    fs::remove_all(root);
  }
  // PYTHONPATH with a matplotlib package that refuses to load
  void hide_matplotlib() {
    write(root / "no_matplotlib" / "matplotlib" / "__init__.py",
          "raise ImportError('matplotlib made unavailable by a test')\n");
    setenv("PYTHONPATH", (root / "no_matplotlib").c_str(), 1);
  }
  bool tmp_is_empty() const { return fs::is_empty(tmp); }

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved;
};

TEST_F(Plot, EveryScriptOfTheSourceTreeIsCompiledInAsItIs) {
  const std::vector<std::string> names = plot_script_names();
  int scripts = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SANDGLASS_SOURCE_DIR) / "scripts")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("plot_", 0) != 0 || e.path().extension() != ".py") continue;
    ++scripts;
    ASSERT_NE(plot_script_text(n), nullptr) << n;
    EXPECT_EQ(plot_script_text(n), slurp(e.path())) << n;
  }
  EXPECT_GE(scripts, 7);
  ASSERT_NE(plot_script_text("sandglass_plot.py"), nullptr);
  EXPECT_EQ(plot_script_text("sandglass_plot.py"),
            slurp(fs::path(SANDGLASS_SOURCE_DIR) / "scripts" / "sandglass_plot.py"));
  EXPECT_EQ(names.size(), static_cast<size_t>(scripts) + 1);
  EXPECT_EQ(plot_script_text("plot_nothing.py"), nullptr);
}

TEST_F(Plot, DrawsFromTheCompiledInScriptAndLeavesNoTrace) {
  if (!have_matplotlib()) GTEST_SKIP() << "no python3-matplotlib";
  const PlotOutcome p = run_plot("plot_heap.py", out.string());
  EXPECT_TRUE(p.drawn) << p.message;
  EXPECT_TRUE(fs::exists(out / "mould_profile.png"));
  EXPECT_FALSE(fs::exists(out / "plot.log"));       // removed once drawn
  EXPECT_FALSE(fs::exists(out / "plot_heap.py"));   // the script is not left in the output
  EXPECT_TRUE(tmp_is_empty());                      // nor in its private temporary folder
}

TEST_F(Plot, WithoutMatplotlibTheScenarioRecordsAWarningAndTheStudyAMessage) {
  if (access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/python3";
  hide_matplotlib();
  RunSummary s;
  scenario::run_plot_script("plot_heap.py", out.string(), s);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].rfind("no plot from plot_heap.py: no matplotlib for ", 0), 0u)
      << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("install python3-matplotlib"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "mould_profile.png"));
  EXPECT_FALSE(fs::exists(out / "plot.log"));
  EXPECT_TRUE(tmp_is_empty());

  write(out / "study.json",
        R"({"name": "s", "keys": ["k"], "grid": [{"path": "a", "values": [1]}],)"
        R"( "points": [{"values": {"a": 1}, "k": 2, "jammed": 0}]})");
  const study::ReportFiles rf = study::draw_figures(out.string(), "plot_sweep.py");
  EXPECT_FALSE(rf.figures);
  EXPECT_NE(rf.figure_message.find("plot_sweep.py: no matplotlib for "), std::string::npos)
      << rf.figure_message;
}

TEST_F(Plot, NoPythonIsAMessage) {
  setenv("SANDGLASS_PYTHON", (root / "no_such_python3").c_str(), 1);
  const PlotOutcome p = run_plot("plot_heap.py", out.string());
  EXPECT_FALSE(p.drawn);
  EXPECT_EQ(p.message.rfind("no python3 found (tried " + (root / "no_such_python3").string(), 0),
            0u)
      << p.message;
  EXPECT_TRUE(tmp_is_empty());
}

TEST_F(Plot, ScriptsDirOverridesAndAFailingScriptKeepsItsLog) {
  if (access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/python3";
  const fs::path dev = root / "scripts";
  write(dev / "plot_heap.py",
        "import sys\nprint('working on', sys.argv[1])\nraise SystemExit('plot_heap.py: broken')\n");
  setenv("SANDGLASS_SCRIPTS_DIR", dev.c_str(), 1);
  setenv("SANDGLASS_PYTHON", "/usr/bin/python3", 1);
  RunSummary s;
  scenario::run_plot_script("plot_heap.py", out.string(), s);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("/usr/bin/python3 exited with 1: plot_heap.py: broken"),
            std::string::npos)
      << s.warnings[0];
  const std::string log = slurp(out / "plot.log");
  EXPECT_NE(log.find("working on " + out.string()), std::string::npos) << log;
  EXPECT_TRUE(tmp_is_empty());  // the folder's own script ran, nothing was written out

  fs::remove(dev / "plot_heap.py");
  const PlotOutcome p = run_plot("plot_heap.py", out.string());
  EXPECT_FALSE(p.drawn);
  EXPECT_NE(p.message.find("script not found at " + (dev / "plot_heap.py").string()),
            std::string::npos)
      << p.message;
}

TEST_F(Plot, ArgumentsAfterTheFolderReachTheScript) {
  if (access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/python3";
  const fs::path dev = root / "scripts";
  write(dev / "plot_args.py",
        "import sys\nopen(sys.argv[1] + '/args.txt', 'w').write(' '.join(sys.argv[2:]))\n");
  setenv("SANDGLASS_SCRIPTS_DIR", dev.c_str(), 1);
  const PlotOutcome p = run_plot("plot_args.py", out.string(), {"1.5", "it's", "a b"});
  EXPECT_TRUE(p.drawn) << p.message;
  EXPECT_EQ(slurp(out / "args.txt"), "1.5 it's a b");
}

TEST_F(Plot, AnUnknownScriptIsAMessage) {
  const PlotOutcome p = run_plot("plot_nothing.py", out.string());
  EXPECT_FALSE(p.drawn);
  EXPECT_EQ(p.message, "no script plot_nothing.py in this build");
}

}  // namespace
}  // namespace sg
