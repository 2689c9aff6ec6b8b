// A stand-in for the sandglass binary in the study's process tests: `expand`, `check` and
// `run [--resume]` with the synthetic hourglass (support/synthetic_hourglass.hpp) instead of
// DEM, so a study of real child processes runs in a second. Environment:
//   FAKE_ENGINE_LOG       append one line per run ("run KEYDIR rank") to this file
//   FAKE_ENGINE_SLEEP_MS  sleep this long in each run (to kill a study mid-way)
//   FAKE_ENGINE_FAIL_G    a level whose runs fail (exit 3, status failed)
// A case file holding "type: fake_multi" stands for a multi-run scenario (direct_shear): `expand`
// prints two documents, `run` refuses a file of several (as the engine does) and runs the case
// file itself whole (`run CASE [--set P=V]... --out DIR`, logged as "whole DIR").
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/synthetic_hourglass.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_term(int) {
  g_stop = 1;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& p, const std::string& text) {
  std::ofstream(p + ".tmp") << text;
  std::rename((p + ".tmp").c_str(), p.c_str());
}

int run(const std::string& case_path, const std::string& dir, bool resumed) {
  const std::string text = slurp(case_path);
  double G = 1.0, f = 0.015, la = NAN, lb = NAN, mref = 0.0;
  int seed = 1;
  bool centrifuge = false;
  std::istringstream in(text);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_match(line, m, std::regex(R"(# set ([^=]+)=(.*))"))) continue;
    const std::string p = m[1], v = m[2];
    if (p == "scenario.g_level") G = std::stod(v);
    if (p == "scenario.seed") seed = std::stoi(v);
    if (p == "interactions[0].adhesion.fraction") f = std::stod(v);
    if (p == "scenario.gravity_mode") centrifuge = v == "centrifuge";
    if (p == "interactions[0].adhesion") {
      if (std::regex_search(v, m, std::regex(R"(a: ([^,}]+))"))) la = std::stod(m[1]);
      if (std::regex_search(v, m, std::regex(R"(b: ([^,}]+))"))) lb = std::stod(m[1]);
      if (std::regex_search(v, m, std::regex(R"(reference_mass: ([^,}]+))")))
        mref = std::stod(m[1]);
    }
  }
  if (const char* log = std::getenv("FAKE_ENGINE_LOG")) {
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    const std::string l =
        std::string(resumed ? "resume " : "run ") + dir + " " + (rank ? rank : "-") + "\n";
    const int fd = open(log, O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (fd >= 0) {
      if (write(fd, l.data(), l.size()) < 0) std::perror("log");
      close(fd);
    }
  }
  std::signal(SIGTERM, on_term);
  std::signal(SIGINT, on_term);
  const int ms =
      std::getenv("FAKE_ENGINE_SLEEP_MS") ? std::atoi(std::getenv("FAKE_ENGINE_SLEEP_MS")) : 0;
  for (int k = 0; k < ms / 10; ++k) {
    if (g_stop) {
      write_file(dir + "/checkpoint.bin", "fake checkpoint\n");
      write_file(dir + "/summary.json",
                 "{\n  \"status\": \"interrupted\",\n  \"message\": \"stopped\"\n}\n");
      return 143;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const char* fail = std::getenv("FAKE_ENGINE_FAIL_G");
  if (fail && std::fabs(std::atof(fail) - G) < 1e-9) {
    write_file(dir + "/summary.json",
               "{\n  \"status\": \"failed\",\n  \"message\": \"fake overlap guard\"\n}\n");
    std::fprintf(stderr, "error: fake overlap guard\n");
    return 3;
  }
  sg::test::SyntheticHourglass s;
  s.noise = 0.01;
  const double v = (std::isfinite(la) ? s.rate_linear(G, la, lb, mref, seed) : s.rate(G, f, seed)) *
                   (centrifuge ? 0.97 : 1.0);
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "{\n  \"status\": \"completed\",\n  \"message\": \"\",\n  \"n_particles\": 100,\n"
                "  \"wall_seconds\": 0.01,\n  \"particle_steps_per_second\": 100000,\n"
                "  \"mass_flow_rate_g_per_s\": %.17g,\n  \"angle_of_repose_deg\": %.17g,\n"
                "  \"coarse_grain\": 6,\n  \"g_level\": %.17g,\n  \"scenario\": \"hourglass\"\n}\n",
                v, 24.0 + 2.0 * G + 0.5 * sg::test::SyntheticHourglass::unit(G, f, seed), G);
  std::remove((dir + "/checkpoint.bin").c_str());
  write_file(dir + "/summary.json", buf);
  return 0;
}

// A multi-run case run whole: its summary's residual_friction_angle_deg is 20 + 100 f, f the
// fraction of an adhesion block among the sets, or 1e6 b of a linear_gravity one (0.015 without).
int run_whole(const std::vector<std::string>& sets, const std::string& dir) {
  double f = 0.015;
  std::smatch m;
  for (const std::string& v : sets)
    if (std::regex_search(v, m, std::regex(R"(fraction: ([^,}]+))"))) f = std::stod(m[1]);
    else if (std::regex_search(v, m, std::regex(R"(b: ([^,}]+))"))) f = 1e6 * std::stod(m[1]);
  if (const char* log = std::getenv("FAKE_ENGINE_LOG")) {
    const std::string l = "whole " + dir + " -\n";
    const int fd = open(log, O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (fd >= 0) {
      if (write(fd, l.data(), l.size()) < 0) std::perror("log");
      close(fd);
    }
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\n  \"status\": \"completed\",\n  \"message\": \"\",\n  \"wall_seconds\": "
                "0.01,\n  \"residual_friction_angle_deg\": %.17g,\n  \"scenario\": "
                "\"fake_multi\"\n}\n",
                20.0 + 100.0 * f);
  write_file(dir + "/summary.json", buf);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.empty()) return 1;
  if (a[0] == "expand" || a[0] == "check") {
    std::string out = slurp(a.at(1));
    bool json = false;
    for (size_t k = 2; k < a.size(); ++k) {
      if (a[k] == "--json") json = true;
      if (a[k] != "--set" || k + 1 >= a.size()) continue;
      if (a[k + 1].find("bad") == 0) {  // as the engine says it: `--set PATH: key 'PATH': ...`
        const std::string path = a[k + 1].substr(0, a[k + 1].find('='));
        std::fprintf(stderr, "error: --set %s: key '%s': unknown key (allowed here: type)\n",
                     path.c_str(), path.c_str());
        return 2;
      }
      out += "# set " + a[k + 1] + "\n";
      ++k;
    }
    if (a[0] == "expand" && out.find("type: fake_multi") != std::string::npos)
      std::cout << "# sub-run one\n---\n" << out << "# sub-run two\n---\n" << out;
    else if (a[0] == "expand")
      std::cout << out;
    else if (json)  // as check_case_json writes it
      std::cout << "{\"case\": \"" << a[1]
                << "\", \"status\": \"ok\", \"scenario\": null, \"particles\": 100, \"poured\": 0, "
                   "\"particles_total\": 100, \"walls\": 3, \"time_step\": 1e-05, \"steps\": 1000, "
                   "\"phases\": 0}\n";
    else
      std::cout << a[1] << ": ok (100 particles, 3 walls, step 1e-05 s, 1000 steps)\n";
    return 0;
  }
  if (a[0] == "run" && a.size() >= 3 && a[1] == "--resume")
    return run(a[2] + "/case.yaml", a[2], true);
  if (a[0] == "run" && a.size() >= 4 && a[1] != "--resume") {
    const std::string text = slurp(a[1]);
    std::vector<std::string> sets;
    std::string dir;
    for (size_t k = 2; k + 1 < a.size(); ++k) {
      if (a[k] == "--set") sets.push_back(a[++k]);
      else if (a[k] == "--out") dir = a[++k];
    }
    if (text.find("---\n") != std::string::npos) {  // a stream of documents: refused
      std::fprintf(stderr, "error: %s:2: key '(file)': a case file is one YAML document\n",
                   a[1].c_str());
      return 2;
    }
    if (text.find("type: fake_multi") != std::string::npos) return run_whole(sets, dir);
    if (a[2] == "--out") return run(a[1], a[3], false);
  }
  std::fprintf(stderr, "fake_engine: unknown command\n");
  return 1;
}
