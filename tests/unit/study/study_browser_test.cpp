// The study's report in a headless browser (chromium): every figure decoded, every table there,
// no console message. About 20 s on 2 busy cores (matplotlib + a browser start); in the default
// suite so that every CI run opens the report in a real browser.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Fixture {
  std::string dir;
  Fixture(const std::string& name) {
    // one folder per process: another checkout's suite may run the same test at the same time
    dir = testing::TempDir() + "/study_proc_" + name + "_" + std::to_string(getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir + "/case.yaml") << "scenario: {type: fake}\n";
    std::ofstream(dir + "/study.yaml")
        << "name: fake study\ncase: case.yaml\nlevels: [0.17, 0.5, 1.0]\n"
           "calibration:\n  - {tolerance: 0.01, max_runs: 8, replicates: 1}\n"
           "centrifuge: {level: 0.5, radius: 0.4 m}\n";
  }
  // the shell command of a study into out (env first)
  std::string cmd(const std::string& out, const std::string& env, const std::string& prefix = "",
                  int workers = 2) const {
    return env + " SANDGLASS_PYTHON=/nonexistent FAKE_ENGINE_LOG=" + out + ".log " + prefix +
           " " SANDGLASS_CLI " study " + dir + "/study.yaml --out " + out + " --engine " +
           FAKE_ENGINE + " --workers " + std::to_string(workers) + " --quiet > " + out +
           ".stdout 2> " + out + ".stderr";
  }
};

TEST(StudyProcess, ReportOpensInAHeadlessBrowserWithEveryFigure) {
  const char* browsers[] = {"/usr/bin/chromium", "/usr/bin/chromium-browser",
                            "/usr/bin/google-chrome"};
  std::string browser;
  for (const char* b : browsers)
    if (fs::exists(b)) browser = b;
  if (browser.empty()) GTEST_SKIP() << "no chromium (apt-get install chromium)";
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no python3-matplotlib";
  Fixture fx("browser");
  const std::string out = fx.dir + "/r";
  std::string c = fx.cmd(out, "");
  c = std::regex_replace(c, std::regex("SANDGLASS_PYTHON=/nonexistent"),
                         "SANDGLASS_PYTHON=/usr/bin/python3");
  ASSERT_EQ(std::system(c.c_str()), 0) << slurp(out + ".stderr");
  for (const char* f : {"fig_rate.png", "fig_aor.png", "fig_force.png", "fig_fadh.png"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const std::string profile = fx.dir + "/chromium-profile";
  fs::create_directories(profile);
  const std::string cmd =
      "timeout 60 " + browser +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--user-data-dir=" +
      profile +
      " --enable-logging=stderr --v=0 --virtual-time-budget=5000 "
      "--dump-dom file://" +
      fs::absolute(out + "/report.html").string() + " > " + out + ".dom 2> " + out + ".console";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(out + ".console");
  const std::string dom = slurp(out + ".dom");
  EXPECT_NE(dom.find("data-ready=\"yes\""), std::string::npos) << dom.substr(0, 400);
  EXPECT_NE(dom.find("data-images=\"4/4\""), std::string::npos);  // all 4 decoded
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("data-tables=\"(\\d+)\"")));
  EXPECT_GE(std::stoi(m[1]), 4);  // results, per level, centrifuge, every run
  const std::string console = slurp(out + ".console");
  EXPECT_EQ(console.find("CONSOLE"), std::string::npos) << console;  // no console message
  EXPECT_EQ(console.find("Uncaught"), std::string::npos) << console;
}

}  // namespace
