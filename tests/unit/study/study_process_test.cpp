// `sandglass study` as a user runs it, with child processes, on a fake engine
// (support/fake_engine.cpp: the synthetic hourglass instead of DEM, so a study takes a second):
// resume after kill -9 (same results, finished runs not repeated), a failed level, the MPI split
// (same results as one process), and the report in a headless browser.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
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

int count_lines(const std::string& p) {
  std::ifstream in(p);
  std::string l;
  int n = 0;
  while (std::getline(in, l)) ++n;
  return n;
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

// the numbers of study.json that must agree between two studies of the same inputs
std::string numbers(const std::string& out) {
  const std::string j = slurp(out + "/study.json");
  std::string s;
  for (const char* k : {"alpha", "beta", "a", "b", "r2", "alpha_validation", "beta_validation"}) {
    std::smatch m;
    if (std::regex_search(j, m, std::regex(std::string("\"") + k + "\": ([^,\\n]+)")))
      s += std::string(k) + "=" + m[1].str() + " ";
  }
  return s;
}

TEST(StudyProcess, RunsAndReusesEveryFinishedRun) {
  Fixture fx("reuse");
  const std::string out = fx.dir + "/a";
  ASSERT_EQ(std::system(fx.cmd(out, "").c_str()), 0) << slurp(out + ".stderr");
  const int runs = count_lines(out + ".log");
  EXPECT_GT(runs, 8);
  const std::string first = numbers(out);
  EXPECT_NE(first.find("a="), std::string::npos) << first;
  EXPECT_NE(slurp(out + ".stdout").find("Eq. 4: a ="), std::string::npos);
  // figures fail soft without python: a clear message, the report without images
  EXPECT_NE(slurp(out + ".stderr").find("figures not drawn"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  // again: nothing is run, the numbers are the same
  ASSERT_EQ(std::system(fx.cmd(out, "").c_str()), 0);
  EXPECT_EQ(count_lines(out + ".log"), runs);
  EXPECT_EQ(numbers(out), first);
  // every run directory holds its case and summary
  int dirs = 0;
  for (const auto& e : fs::directory_iterator(out + "/runs")) {
    EXPECT_TRUE(fs::exists(e.path() / "case.yaml"));
    EXPECT_TRUE(fs::exists(e.path() / "summary.json"));
    ++dirs;
  }
  EXPECT_EQ(dirs, runs);  // one directory per distinct run: nothing ran twice
}

TEST(StudyProcess, ResumesAfterKill9LosingNothingFinished) {
  Fixture fx("kill");
  const std::string clean = fx.dir + "/clean", cut = fx.dir + "/cut";
  ASSERT_EQ(std::system(fx.cmd(clean, "").c_str()), 0) << slurp(clean + ".stderr");
  const int clean_runs = count_lines(clean + ".log");
  // start a slow study (80 ms per run), kill -9 it mid-way
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec env " + fx.cmd(cut, "FAKE_ENGINE_SLEEP_MS=80")).c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // kill it once a few runs have started (polling the engine's log), well before the end
  for (int k = 0; k < 400 && count_lines(cut + ".log") < 4; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // children see their parent die
  const int before = count_lines(cut + ".log");
  ASSERT_GT(before, 0);
  ASSERT_LT(before, clean_runs) << "the study finished before it was killed";
  int finished = 0;
  for (const auto& e : fs::directory_iterator(cut + "/runs"))
    if (slurp((e.path() / "summary.json").string()).find("completed") != std::string::npos)
      ++finished;
  // resume
  ASSERT_EQ(std::system(fx.cmd(cut, "").c_str()), 0) << slurp(cut + ".stderr");
  EXPECT_EQ(numbers(cut), numbers(clean));
  // finished runs were not repeated: only the (at most 2) runs in flight at the kill ran again
  const int total = count_lines(cut + ".log");
  EXPECT_LE(total, clean_runs + 2);
  EXPECT_EQ(total - before, clean_runs - finished);
}

// SIGTERM (or Ctrl-C) with runs still queued (a sweep: one batch of 12, one worker): the run in
// flight checkpoints and stops, the study exits 143 at once (it used to wait forever on the
// queue it would not start), and a rerun finishes with every point of an uninterrupted sweep.
TEST(StudyProcess, SigtermStopsAStudyWithRunsQueuedAndItResumes) {
  Fixture fx("term");
  std::ofstream(fx.dir + "/sweep.yaml")
      << "kind: sweep\ncase: case.yaml\ngrid:\n  scenario.g_level: [1.0, 0.25]\n"
         "  interactions[0].adhesion.fraction: [0.015, 2]\nseeds: 3\n"
         "keys: [mass_flow_rate_g_per_s]\n";
  auto cmd = [&](const std::string& out, const std::string& env) {
    return env + " SANDGLASS_PYTHON=/nonexistent FAKE_ENGINE_LOG=" + out + ".log " SANDGLASS_CLI
           " study " + fx.dir + "/sweep.yaml --out " + out + " --engine " FAKE_ENGINE
           " --workers 1 --quiet > " + out + ".stdout 2> " + out + ".stderr";
  };
  const std::string clean = fx.dir + "/clean", cut = fx.dir + "/cut";
  ASSERT_EQ(std::system(cmd(clean, "").c_str()), 0) << slurp(clean + ".stderr");
  ASSERT_EQ(count_lines(clean + ".log"), 12);
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec env " + cmd(cut, "FAKE_ENGINE_SLEEP_MS=150")).c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int k = 0; k < 400 && count_lines(cut + ".log") < 3; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGTERM);
  const auto t0 = std::chrono::steady_clock::now();
  int st = 0;
  pid_t got = 0;
  while ((got = waitpid(pid, &st, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (got == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    FAIL() << "the study did not stop within 20 s of SIGTERM";
  }
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 143) << slurp(cut + ".stderr");
  EXPECT_NE(slurp(cut + ".stderr").find("interrupted"), std::string::npos) << slurp(cut + ".stderr");
  ASSERT_LT(count_lines(cut + ".log"), 12) << "the sweep finished before the signal";
  ASSERT_EQ(std::system(cmd(cut, "").c_str()), 0) << slurp(cut + ".stderr");
  EXPECT_EQ(slurp(cut + "/points.csv"), slurp(clean + "/points.csv"));
}

TEST(StudyProcess, AFailedLevelIsReportedAndTheStudyGoesOn) {
  Fixture fx("fail");
  const std::string out = fx.dir + "/f";
  ASSERT_EQ(std::system(fx.cmd(out, "FAKE_ENGINE_FAIL_G=0.17").c_str()), 0)
      << slurp(out + ".stderr");
  const std::string html = slurp(out + "/report.html");
  EXPECT_NE(html.find("fake overlap guard"), std::string::npos);
  EXPECT_NE(slurp(out + "/levels.csv").find("failed"), std::string::npos);
  // the other two levels still give a fit
  EXPECT_NE(numbers(out).find("a="), std::string::npos);
}

TEST(StudyProcess, BadSetInTheStudyFileIsAnInputError) {
  Fixture fx("bad");
  std::ofstream(fx.dir + "/study.yaml") << "case: case.yaml\nset: {bad.key: 1}\n";
  const std::string out = fx.dir + "/b";
  const int rc = std::system(fx.cmd(out, "").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  // the engine's refusal, restated at the study file's line of the entry, before anything runs
  EXPECT_EQ(slurp(out + ".stderr"), "error: " + fx.dir +
                                        "/study.yaml:2: key 'set.bad.key': unknown key (allowed "
                                        "here: type)\n");
  EXPECT_FALSE(fs::exists(out));
}

// A static test on a multi-run scenario (direct_shear): its expansion is a stream of sub-cases,
// which `run` refuses (it used to run the first, the preparation, and the study's table had no
// residual friction angle). The study runs the case file whole, with the law's block as a --set;
// a completed run without the key is an error at the study file's line of the key.
TEST(StudyProcess, AMultiRunStaticTestRunsWholeAndAMissingKeyIsAnError) {
  Fixture fx("multi");
  std::ofstream(fx.dir + "/multi.yaml") << "scenario: {type: fake_multi}\n";
  const auto study = [&](const std::string& key) {
    std::ofstream(fx.dir + "/study.yaml")
        << "name: static\ncase: case.yaml\nlevels: [0.5, 1.0]\ncalibration: []\n"
           "validation: false\ncentrifuge: false\n"
           "laws:\n  - name: linear\n    adhesion: {model: linear_gravity, a: 7.31e-6}\n"
           "    parameter: b\n    values: [0.05e-6, 0.1e-6, 0.15e-6]\n"
           "static:\n  - name: shear\n    case: multi.yaml\n    key: "
        << key << "\n";
  };
  study("residual_friction_angle_deg");
  const std::string out = fx.dir + "/s";
  ASSERT_EQ(std::system(fx.cmd(out, "").c_str()), 0) << slurp(out + ".stderr");
  const std::string log = slurp(out + ".log");
  int whole = 0;
  for (size_t at = 0; (at = log.find("whole ", at)) != std::string::npos; ++at) ++whole;
  EXPECT_EQ(whole, 2) << log;  // the case's own adhesion and the law at its fitted value
  const YAML::Node j = YAML::LoadFile(out + "/study.json");
  ASSERT_TRUE(j["laws"][0]["ok"].as<bool>()) << j["laws"][0]["message"].as<std::string>();
  // the fake's angle is 20 + 100 f: f = 0.015 (the case's own), 1e6 b for the law
  EXPECT_NEAR(j["static_tests"][0]["case_own_adhesion"].as<double>(), 21.5, 1e-9);
  EXPECT_NEAR(j["laws"][0]["static"]["residual_friction_angle_deg"].as<double>(),
              20.0 + 1e8 * j["laws"][0]["value"].as<double>(), 1e-6);
  // each run directory's case.yaml is the stream, for the record, and says how it ran
  int streams = 0;
  for (const auto& e : fs::directory_iterator(out + "/runs")) {
    const std::string c = slurp((e.path() / "case.yaml").string());
    if (c.find("type: fake_multi") == std::string::npos) continue;
    ++streams;
    EXPECT_EQ(c.rfind("# a multi-run case", 0), 0u) << c;
    EXPECT_NE(c.find("# sub-run two"), std::string::npos) << c;
  }
  EXPECT_EQ(streams, 2);
  // again: reused, nothing runs
  ASSERT_EQ(std::system(fx.cmd(out, "").c_str()), 0) << slurp(out + ".stderr");
  EXPECT_EQ(slurp(out + ".log"), log);
  // a key the scenario does not give: exit 2 at the key's line, naming what the run gave
  study("residual_friction_angle");
  const int rc = std::system(fx.cmd(out, "").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = slurp(out + ".stderr");
  EXPECT_NE(err.find("study.yaml:15: key 'static[0].key': the run "), std::string::npos) << err;
  EXPECT_NE(err.find("without 'residual_friction_angle'"), std::string::npos) << err;
  EXPECT_NE(err.find("residual_friction_angle_deg"), std::string::npos) << err;
}

TEST(StudyProcess, MpiRanksShareTheRunsAndAgreeWithOneProcess) {
#ifndef SANDGLASS_TEST_MPI
  GTEST_SKIP() << "built without MPI (install libopenmpi-dev and reconfigure)";
#else
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  Fixture fx("mpi");
  const std::string one = fx.dir + "/one", two = fx.dir + "/two";
  ASSERT_EQ(std::system(fx.cmd(one, "", "", 1).c_str()), 0) << slurp(one + ".stderr");
  const std::string mpirun =
      "mpirun -n 2 --allow-run-as-root --oversubscribe --mca btl self,tcp -x FAKE_ENGINE_LOG "
      "-x SANDGLASS_PYTHON";
  ASSERT_EQ(std::system(fx.cmd(two, "", mpirun, 1).c_str()), 0) << slurp(two + ".stderr");
  EXPECT_EQ(numbers(two), numbers(one));
  EXPECT_NE(numbers(one).find("a="), std::string::npos);
  const std::string log = slurp(two + ".log");
  EXPECT_NE(log.find(" 0\n"), std::string::npos) << log;            // runs made by rank 0
  EXPECT_NE(log.find(" 1\n"), std::string::npos) << log;            // and by rank 1
  EXPECT_EQ(count_lines(two + ".log"), count_lines(one + ".log"));  // no run made twice
#endif
}

}  // namespace
