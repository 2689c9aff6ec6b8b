// Checkpoints and resume, end to end with the sandglass CLI (SANDGLASS_CLI):
//  - a run stopped by SIGINT or SIGTERM exits with 128 + signal, says "interrupted", and
//    `run --resume DIR` finishes it with particles.csv, contacts.csv, walls.csv and energy.csv
//    byte-identical to an uninterrupted run;
//  - after kill -9 only the .part files and checkpoint.bin exist (no file under its final name),
//    the checkpoint is within one checkpoint interval of the last record, and resuming again
//    reproduces the uninterrupted outputs byte for byte;
//  - a corrupt, truncated, foreign-magic, other-version or missing checkpoint, and a checkpoint
//    of another case, are refused with a message naming the file and the reason (RunError from
//    resume_run, exit code 3 from the CLI); so is resuming a finished run.
#include "sandglass/io/checkpoint.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/io/output.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sg {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// "files equal" or where they first differ, for the failure message
std::string compare_files(const fs::path& a, const fs::path& b) {
  if (!fs::exists(a)) return a.string() + " is missing";
  if (!fs::exists(b)) return b.string() + " is missing";
  const std::string x = slurp(a), y = slurp(b);
  if (x == y) return "equal";
  std::istringstream ia(x), ib(y);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(ia, la));
    const bool gb = static_cast<bool>(std::getline(ib, lb));
    if (!ga || !gb || la != lb)
      return "differ at line " + std::to_string(line) + " (" + std::to_string(x.size()) + " vs " +
             std::to_string(y.size()) + " bytes):\n  " + a.string() + ": " + (ga ? la : "<end>") +
             "\n  " + b.string() + ": " + (gb ? lb : "<end>");
  }
}

// ---------------------------------------------------------------- running the CLI

// Starts the CLI with args; stdout and stderr go to log.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {SANDGLASS_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : all) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Exit code as a shell reports it: the status, or 128 + signal when killed by one.
int wait_cli(pid_t pid) {
  int st = 0;
  if (::waitpid(pid, &st, 0) != pid) return -1;
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return -1;
}

int run_cli(const std::vector<std::string>& args, const fs::path& log) {
  return wait_cli(spawn_cli(args, log));
}

// Polls until pred() holds (true) or the child exits or 120 s pass (false).
bool wait_until(pid_t pid, const std::function<bool()>& pred) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (pred()) return true;
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) {
      // the child is reaped here: the caller must not wait for it again
      ADD_FAILURE() << "the run ended (status " << st
                    << ") before it could be interrupted; the case is too short for this machine";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ADD_FAILURE() << "timed out waiting for the run";
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return false;
}

uintmax_t size_or_zero(const fs::path& p) {
  std::error_code ec;
  const uintmax_t n = fs::file_size(p, ec);
  return ec ? 0 : n;
}

// ---------------------------------------------------------------- cases

// 200 spheres thrown down into a box (5 walls, two materials, friction, rolling resistance and
// adhesion, so contact histories matter); 12000 steps, a record every 6 ms (21 records), a
// checkpoint every 30 ms (a quarter of the run). About a second on one core.
const std::string kFall = R"(time: {end: 0.12, step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
  steel: {density: 7800, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - materials: [glass, glass]
    restitution: 0.5
    static_friction: 0.4
    dynamic_friction: 0.3
    rolling: {model: type_c, coefficient: 0.1, damping: 0.3}
    adhesion: {model: constant, fraction: 0.02, distance: 10 um}
  - materials: [glass, steel]
    restitution: 0.6
    static_friction: 0.3
    rolling: {model: type_a, coefficient: 0.05}
fill:
  - material: glass
    radii: [0.9 mm, 1.0 mm]
    mass_fractions: [0.5, 0.5]
    min: [-6.5 mm, -6.5 mm, 1 mm]
    max: [6.5 mm, 6.5 mm, 22 mm]
    spacing: 2.5 mm
    jitter: 0.2 mm
    seed: 3
    count: 200
    velocity: [0, 0, -0.3]
walls:
  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: steel, point: [-7.5 mm, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: steel, point: [7.5 mm, 0, 0], normal: [-1, 0, 0]}
  - {type: plane, material: steel, point: [0, -7.5 mm, 0], normal: [0, 1, 0]}
  - {type: plane, material: steel, point: [0, 7.5 mm, 0], normal: [0, -1, 0]}
domain: {min: [-8 mm, -8 mm, -1 mm], max: [8 mm, 8 mm, 30 mm]}
output: {directory: res, interval: 6 ms, vtk: false}
checkpoint: {interval: 30 ms}
)";
constexpr double kFallCheckpointInterval = 0.03;

// Eight spheres falling onto a floor, 200 steps: for the refusals.
const std::string kSmall = R"(time: {end: 2.0e-3, step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  glass: {density: 2500, youngs_modulus: 2.0e7, poisson_ratio: 0.3}
interactions:
  - {materials: [glass, glass], restitution: 1.0, static_friction: 0.3}
fill:
  - {material: glass, radius: 1.0e-3, min: [0, 0, 0], max: [5.0e-3, 5.0e-3, 5.0e-3], spacing: 2.5e-3}
walls:
  - {type: plane, material: glass, point: [0, 0, 0], normal: [0, 0, 1]}
output: {directory: res, interval: 2.0e-4, vtk: false}
checkpoint: {interval: 5.0e-4}
)";

const char* const kCsv[] = {"particles.csv", "contacts.csv", "walls.csv", "energy.csv"};

// One folder for the whole suite: the case file and the uninterrupted reference run.
class Checkpoints : public ::testing::Test {
 protected:
  static fs::path root;
  static fs::path fall_case;
  static fs::path reference;
  static int reference_code;

  static void SetUpTestSuite() {
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    root = fs::temp_directory_path() / ("sg_ckpt_" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    fall_case = root / "fall.yaml";
    spit(fall_case, kFall);
    reference = root / "reference";
    reference_code = run_cli(
        {"run", fall_case.string(), "--out", reference.string(), "--threads", "1", "--quiet"},
        root / "reference.log");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  void SetUp() override {
    ASSERT_EQ(reference_code, 0) << slurp(root / "reference.log");
    for (const char* f : kCsv) ASSERT_TRUE(fs::exists(reference / f)) << f;
  }

  // Every CSV of dir byte-identical to the reference.
  static void expect_same_as_reference(const fs::path& dir) {
    for (const char* f : kCsv) EXPECT_EQ(compare_files(reference / f, dir / f), "equal") << f;
  }
};
fs::path Checkpoints::root, Checkpoints::fall_case, Checkpoints::reference;
int Checkpoints::reference_code = -1;

void expect_only_part_files(const fs::path& dir) {
  for (const char* f : kCsv) {
    EXPECT_TRUE(fs::exists(dir / (std::string(f) + ".part"))) << f << ".part is missing";
    EXPECT_FALSE(fs::exists(dir / f)) << f << " exists under its final name before the end";
  }
}

// first: the interrupted segment's summary, when asked for
void interrupt_and_resume(const fs::path& fall_case, const fs::path& out, int sig,
                          int64_t expect_steps = 12000, RunSummary* first = nullptr) {
  const fs::path log = out.string() + ".log";
  const pid_t pid = spawn_cli(
      {"run", fall_case.string(), "--out", out.string(), "--threads", "1", "--quiet"}, log);
  ASSERT_GT(pid, 0);
  // signal once the first checkpoint (a quarter of the run) is there
  ASSERT_TRUE(wait_until(pid, [&] { return fs::exists(out / kCheckpointFile); }));
  ASSERT_EQ(::kill(pid, sig), 0);
  EXPECT_EQ(wait_cli(pid), 128 + sig) << slurp(log);
  const std::string summary = slurp(out / "summary.json");
  EXPECT_TRUE(contains(summary, "\"status\": \"interrupted\"")) << summary;
  EXPECT_TRUE(contains(summary, "--resume")) << summary;
  EXPECT_TRUE(contains(slurp(log), "--resume")) << slurp(log);
  expect_only_part_files(out);
  const Checkpoint k = read_checkpoint((out / kCheckpointFile).string());
  EXPECT_GT(k.state.step, 0);
  EXPECT_LT(k.state.step, expect_steps);
  if (first) *first = read_summary(out.string());

  const fs::path log2 = out.string() + ".resume.log";
  EXPECT_EQ(run_cli({"run", "--resume", out.string(), "--threads", "1", "--quiet"}, log2), 0)
      << slurp(log2);
  EXPECT_TRUE(contains(slurp(out / "summary.json"), "\"status\": \"completed\""));
  EXPECT_TRUE(contains(slurp(out / "summary.json"), "\"steps\": " + std::to_string(expect_steps)))
      << slurp(out / "summary.json");
  for (const char* f : kCsv) EXPECT_FALSE(fs::exists(out / (std::string(f) + ".part"))) << f;
}

// The case text as root/NAME.yaml, run uninterrupted into root/NAME_reference (one thread).
void run_reference(const fs::path& root, const std::string& text, const std::string& name) {
  spit(root / (name + ".yaml"), text);
  const fs::path log = root / (name + "_reference.log");
  ASSERT_EQ(run_cli({"run", (root / (name + ".yaml")).string(), "--out",
                     (root / (name + "_reference")).string(), "--threads", "1", "--quiet"},
                    log),
            0)
      << slurp(log);
}

// root/NAME.yaml interrupted by SIGINT at its first checkpoint and resumed: every CSV and the final
// checkpoint byte-identical to root/NAME_reference.
void expect_resume_matches_reference(const fs::path& root, const std::string& name, int64_t steps) {
  const fs::path ref = root / (name + "_reference"), out = root / (name + "_sigint");
  interrupt_and_resume(root / (name + ".yaml"), out, SIGINT, steps);
  for (const char* f : kCsv) EXPECT_EQ(compare_files(ref / f, out / f), "equal") << f;
  EXPECT_EQ(compare_files(ref / kCheckpointFile, out / kCheckpointFile), "equal");
}

TEST_F(Checkpoints, SigintThenResumeIsBitIdentical) {
  const fs::path out = root / "sigint";
  RunSummary first;
  interrupt_and_resume(fall_case, out, SIGINT, 12000, &first);
  expect_same_as_reference(out);
  // the summary's cost is the whole run's, over both segments: the wall time includes the
  // interrupted one's, and the particle-steps are every step's (the case neither pours nor
  // removes: particles x steps; the summary keeps 6 digits)
  const RunSummary whole = read_summary(out.string());
  EXPECT_GT(first.wall_seconds, 0.0);
  EXPECT_GT(whole.wall_seconds, first.wall_seconds);
  EXPECT_NEAR(whole.particle_steps_per_second * whole.wall_seconds /
                  (static_cast<double>(whole.n_particles) * static_cast<double>(whole.steps)),
              1.0, 2e-5);
  // the final checkpoints hold the same state too
  EXPECT_EQ(compare_files(reference / kCheckpointFile, out / kCheckpointFile), "equal");
}

TEST_F(Checkpoints, SigtermThenResumeIsBitIdentical) {
  const fs::path out = root / "sigterm";
  interrupt_and_resume(fall_case, out, SIGTERM);
  expect_same_as_reference(out);
}

// The fall case with a servo lid pressing down and a side wall pushed in on a schedule: the
// walls' positions, the servo's offset and rate are state too, and must survive a resume.
const std::string kPress = [] {
  std::string t = kFall;
  const std::string last_wall =
      "  - {type: plane, material: steel, point: [0, 7.5 mm, 0], normal: [0, -1, 0]}\n";
  t.replace(t.find(last_wall), last_wall.size(),
            last_wall +
                "  - type: plane\n    material: steel\n    point: [0, 0, 23 mm]\n"
                "    normal: [0, 0, -1]\n    servo: {force: 0.03 N, max_speed: 0.2 m/s}\n");
  const std::string side =
      "  - {type: plane, material: steel, point: [7.5 mm, 0, 0], normal: [-1, 0, 0]}\n";
  t.replace(
      t.find(side), side.size(),
      "  - type: plane\n    material: steel\n    point: [7.5 mm, 0, 0]\n    normal: [-1, 0, 0]\n"
      "    motion:\n      - {type: hold, start: 0, end: 20 ms}\n"
      "      - {type: translate, start: 20 ms, end: 80 ms, velocity: [-10 mm/s, 0, 0]}\n");
  return t;
}();

TEST_F(Checkpoints, MovingAndServoWallsResumeBitIdentical) {
  ASSERT_NO_FATAL_FAILURE(run_reference(root, kPress, "press"));
  expect_resume_matches_reference(root, "press", 12000);
}

// The fall case with adhesion that remembers each contact's largest overlap (overlap_history):
// ContactHistory::delta_max is state, and a resume that lost it would pull with less force.
TEST_F(Checkpoints, OverlapHistoryAdhesionResumesBitIdentical) {
  std::string t = kFall;
  const std::string from = "adhesion: {model: constant, fraction: 0.02, distance: 10 um}";
  ASSERT_NE(t.find(from), std::string::npos);
  t.replace(t.find(from), from.size(),
            "adhesion: {model: overlap_history, fraction: 0.02, coefficient: 0.002, "
            "distance: 10 um}");
  ASSERT_NO_FATAL_FAILURE(run_reference(root, t, "memory"));
  expect_resume_matches_reference(root, "memory", 12000);
}

// The fall case over a slotted floor (two mesh boxes with a 3 mm gap) above a domain sink:
// particles fall through and are removed, so the checkpoint holds a compacted state with its ids.
TEST_F(Checkpoints, SinkRemovalsResumeBitIdentical) {
  std::string t = kFall;
  const std::string floor =
      "  - {type: plane, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}\n";
  t.replace(t.find(floor), floor.size(),
            "  - {type: box, material: steel, min: [-7.5 mm, -7.5 mm, -1 mm], max: [-1.5 mm, 7.5 "
            "mm, 0]}\n"
            "  - {type: box, material: steel, min: [1.5 mm, -7.5 mm, -1 mm], max: [7.5 mm, 7.5 mm, "
            "0]}\n");
  const std::string dom = "domain: {min: [-8 mm, -8 mm, -1 mm], max: [8 mm, 8 mm, 30 mm]}";
  t.replace(t.find(dom), dom.size(),
            "domain: {min: [-8 mm, -8 mm, -5 mm], max: [8 mm, 8 mm, 30 mm], outside: remove}");
  ASSERT_NO_FATAL_FAILURE(run_reference(root, t, "sink"));
  const std::string summary = slurp(root / "sink_reference" / "summary.json");
  EXPECT_FALSE(contains(summary, "\"removed\": 0,")) << summary;  // some fell through
  expect_resume_matches_reference(root, "sink", 12000);
}

// 1,100 spheres thrown into a wider box (more than kMinSortParticles, so the neighbour rebuilds
// re-sort them along the Morton curve and the checkpoint holds a state in that order), 3,000
// steps with a checkpoint every 7.5 ms; with the fall case's models.
TEST_F(Checkpoints, SortedParticlesResumeBitIdentical) {
  std::string t = kFall;
  const auto swap = [&](const std::string& from, const std::string& to) {
    ASSERT_NE(t.find(from), std::string::npos) << from;
    t.replace(t.find(from), from.size(), to);
  };
  swap("time: {end: 0.12, step: 1.0e-5}", "time: {end: 0.03, step: 1.0e-5}");
  swap(
      "    min: [-6.5 mm, -6.5 mm, 1 mm]\n    max: [6.5 mm, 6.5 mm, 22 mm]\n    spacing: 2.5 mm\n"
      "    jitter: 0.2 mm\n    seed: 3\n    count: 200\n",
      "    min: [-11 mm, -11 mm, 1 mm]\n    max: [11 mm, 11 mm, 36 mm]\n    spacing: 2.3 mm\n"
      "    jitter: 0.1 mm\n    seed: 3\n    count: 1100\n");
  for (const char* w : {"-7.5 mm, 0, 0]", "7.5 mm, 0, 0]", "0, -7.5 mm, 0]", "0, 7.5 mm, 0]"}) {
    std::string to = w;
    to.replace(to.find("7.5"), 3, "12");
    swap(std::string("point: [") + w, std::string("point: [") + to);
  }
  swap("domain: {min: [-8 mm, -8 mm, -1 mm], max: [8 mm, 8 mm, 30 mm]}",
       "domain: {min: [-13 mm, -13 mm, -1 mm], max: [13 mm, 13 mm, 40 mm]}");
  swap("output: {directory: res, interval: 6 ms, vtk: false}",
       "output: {directory: res, interval: 3 ms, vtk: false}");
  swap("checkpoint: {interval: 30 ms}", "checkpoint: {interval: 7.5 ms}");
  ASSERT_NO_FATAL_FAILURE(run_reference(root, t, "crowd"));
  const fs::path ref = root / "crowd_reference";
  EXPECT_TRUE(contains(slurp(ref / "summary.json"), "\"n_particles\": 1100"))
      << slurp(ref / "summary.json");
  // the checkpoint's particles are not in id order: the sort ran
  const Checkpoint k = read_checkpoint((ref / kCheckpointFile).string());
  EXPECT_FALSE(std::is_sorted(k.state.particles.id.begin(), k.state.particles.id.end()));
  expect_resume_matches_reference(root, "crowd", 3000);
}

// The fall case with its particles poured instead of filled: 1.6 g at 20 g/s in batches every
// 10 ms into the upper part of the box, so batches come before and after the interruption. The
// pour's progress (mass, count, batches, generator) is in the checkpoint; the particle count
// grows through particles.csv.
TEST_F(Checkpoints, PourResumesBitIdentical) {
  std::string t = kFall;
  const size_t a = t.find("fill:\n"), b = t.find("walls:\n");
  t.replace(a, b - a,
            "insert:\n"
            "  - material: glass\n"
            "    regions: [{type: box, min: [-7 mm, -7 mm, 12 mm], max: [7 mm, 7 mm, 22 mm]}]\n"
            "    diameters: [1.8 mm, 2.0 mm]\n"
            "    mass_fractions: [0.5, 0.5]\n"
            "    mass: 1.6 g\n"
            "    seed: 5\n"
            "    velocity: [0, 0, -0.3]\n"
            "    rate: 20 g/s\n"
            "    interval: 10 ms\n");
  const fs::path pour_case = root / "pour.yaml";
  spit(pour_case, t);
  const fs::path ref = root / "pour_reference";
  const fs::path log = root / "pour_reference.log";
  ASSERT_EQ(
      run_cli({"run", pour_case.string(), "--out", ref.string(), "--threads", "1", "--quiet"}, log),
      0)
      << slurp(log);
  const Checkpoint end = read_checkpoint((ref / kCheckpointFile).string());
  ASSERT_EQ(end.state.inserts.size(), 1u);
  EXPECT_EQ(end.state.inserts[0].batches, 8);  // 1.6 g / (20 g/s x 10 ms)
  EXPECT_GT(end.state.particles.size(), 100u);
  const fs::path out = root / "pour_sigint";
  interrupt_and_resume(pour_case, out, SIGINT);
  for (const char* f : kCsv) EXPECT_EQ(compare_files(ref / f, out / f), "equal") << f;
  EXPECT_EQ(compare_files(ref / kCheckpointFile, out / kCheckpointFile), "equal");
}

// The fall case periodic in x and y: no side walls, the spheres thrown sideways at (0.2, 0.1)
// m/s so that they wrap through the faces (and touch through them) before and after the
// checkpoint. Positions are stored wrapped; the list reference (x_at_build) is compared through
// the nearest image, so a resume needs no new state and stays bit-identical.
TEST_F(Checkpoints, PeriodicResumesBitIdentical) {
  std::string t = kFall;
  for (const char* side :
       {"  - {type: plane, material: steel, point: [-7.5 mm, 0, 0], normal: [1, 0, 0]}\n",
        "  - {type: plane, material: steel, point: [7.5 mm, 0, 0], normal: [-1, 0, 0]}\n",
        "  - {type: plane, material: steel, point: [0, -7.5 mm, 0], normal: [0, 1, 0]}\n",
        "  - {type: plane, material: steel, point: [0, 7.5 mm, 0], normal: [0, -1, 0]}\n"}) {
    const std::string w = side;
    t.erase(t.find(w), w.size());
  }
  const std::string dom = "domain: {min: [-8 mm, -8 mm, -1 mm], max: [8 mm, 8 mm, 30 mm]}";
  t.replace(t.find(dom), dom.size(),
            "domain: {min: [-8 mm, -8 mm, -1 mm], max: [8 mm, 8 mm, 30 mm], periodic: [x, y]}");
  const std::string vel = "velocity: [0, 0, -0.3]";
  t.replace(t.find(vel), vel.size(), "velocity: [0.2, 0.1, -0.3]");
  const fs::path periodic_case = root / "periodic.yaml";
  spit(periodic_case, t);
  const fs::path ref = root / "periodic_reference";
  const fs::path log = root / "periodic_reference.log";
  ASSERT_EQ(
      run_cli({"run", periodic_case.string(), "--out", ref.string(), "--threads", "1", "--quiet"},
              log),
      0)
      << slurp(log);
  const fs::path out = root / "periodic_sigint";
  interrupt_and_resume(periodic_case, out, SIGINT);
  for (const char* f : kCsv) EXPECT_EQ(compare_files(ref / f, out / f), "equal") << f;
  EXPECT_EQ(compare_files(ref / kCheckpointFile, out / kCheckpointFile), "equal");
  // the spheres did wrap: the final state holds positions on both sides of the start's extent
  const Checkpoint k = read_checkpoint((ref / kCheckpointFile).string());
  double x_min = 1.0, x_max = -1.0;
  for (const Vec3& x : k.state.particles.x) {
    x_min = std::min(x_min, x.x);
    x_max = std::max(x_max, x.x);
  }
  EXPECT_LT(x_min, -7.0e-3);
  EXPECT_GT(x_max, 7.0e-3);
}

// The fall case in phases (a fixed fall, a settle on the kinetic energy, a squeeze by a side wall
// whose motion starts with its phase, ended when the mass near the floor is steady) with probes:
// the phase index, its start and the settled / steady timers are in the checkpoint, and the
// wall motion of a phase that started before the checkpoint is rebuilt on resume.
const std::string kPhased = [] {
  std::string t = kFall;
  const std::string side =
      "  - {type: plane, material: steel, point: [7.5 mm, 0, 0], normal: [-1, 0, 0]}\n";
  t.replace(t.find(side), side.size(),
            "  - type: plane\n    material: steel\n    point: [7.5 mm, 0, 0]\n"
            "    normal: [-1, 0, 0]\n    motion:\n"
            "      - {type: translate, phase: squeeze, end: 20 ms, velocity: [-20 mm/s, 0, 0]}\n");
  t += "probes:\n"
       "  - {name: low, type: mass, region: {type: box, min: [-8 mm, -8 mm, 0], max: [8 mm, 8 mm, "
       "4 mm]}}\n"
       "  - {name: floor, type: wall_force, wall: 0, interval: 3 ms}\n"
       "  - {name: top, type: surface_profile, region: {type: box, min: [-7.5 mm, -7.5 mm, 0], "
       "max: [7.5 mm, 7.5 mm, 30 mm]}, bins: 4}\n"
       "phases:\n"
       "  - {name: fall, duration: 36 ms}\n"
       "  - name: settle\n"
       "    until: {settled: {kinetic_energy_per_particle: 1e-8 J, for: 4 ms}}\n"
       "    max_duration: 30 ms\n"
       "  - name: squeeze\n"
       "    until: {probe: low, steady: {tolerance: 0.5 mg, for: 6 ms}}\n"
       "    max_duration: 40 ms\n";
  return t;
}();

TEST_F(Checkpoints, PhasesAndProbesResumeBitIdentical) {
  const fs::path phased_case = root / "phased.yaml";
  spit(phased_case, kPhased);
  const fs::path ref = root / "phased_reference";
  const fs::path log = root / "phased_reference.log";
  ASSERT_EQ(
      run_cli({"run", phased_case.string(), "--out", ref.string(), "--threads", "1", "--quiet"},
              log),
      0)
      << slurp(log);
  const std::string summary = slurp(ref / "summary.json");
  ASSERT_TRUE(contains(summary, "\"name\": \"squeeze\"")) << summary;
  const size_t at = summary.find("\"steps\": ");
  ASSERT_NE(at, std::string::npos);
  const int64_t steps = std::stoll(summary.substr(at + 9));
  const fs::path out = root / "phased_sigint";
  interrupt_and_resume(phased_case, out, SIGINT, steps);
  for (const char* f : {"particles.csv", "contacts.csv", "walls.csv", "probes.csv", "phases.csv"})
    EXPECT_EQ(compare_files(ref / f, out / f), "equal") << f;
  EXPECT_EQ(compare_files(ref / kCheckpointFile, out / kCheckpointFile), "equal");
  // the summaries agree on the phases
  const std::string resumed = slurp(out / "summary.json");
  EXPECT_EQ(summary.substr(summary.find("\"phases\"")), resumed.substr(resumed.find("\"phases\"")));
}

// The time of the last complete record of a .part CSV (first column of the last full line).
double last_record_time(const fs::path& part) {
  const std::string text = slurp(part);
  const size_t end = text.rfind('\n');
  if (end == std::string::npos || end == 0) return -1.0;
  const size_t begin = text.rfind('\n', end - 1);
  const std::string line = text.substr(begin == std::string::npos ? 0 : begin + 1,
                                       end - (begin == std::string::npos ? 0 : begin + 1));
  return std::strtod(line.c_str(), nullptr);
}

TEST_F(Checkpoints, KillNineLeavesPartFilesAndResumeIsBitIdentical) {
  const fs::path out = root / "kill9";
  const fs::path log = out.string() + ".log";
  const fs::path part = out / "particles.csv.part";
  const pid_t pid = spawn_cli(
      {"run", fall_case.string(), "--out", out.string(), "--threads", "1", "--quiet"}, log);
  ASSERT_GT(pid, 0);
  // kill once a record has been written after the first checkpoint, so that the .part files
  // hold more than the checkpoint knows of
  uintmax_t at_checkpoint = 0;
  ASSERT_TRUE(wait_until(pid, [&] {
    if (!fs::exists(out / kCheckpointFile)) return false;
    if (at_checkpoint == 0) at_checkpoint = size_or_zero(part);
    return size_or_zero(part) > at_checkpoint;
  }));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  EXPECT_EQ(wait_cli(pid), 128 + SIGKILL);

  // no file under its final name, the .part files and the checkpoint are there
  expect_only_part_files(out);
  ASSERT_TRUE(fs::exists(out / kCheckpointFile));
  const Checkpoint k = read_checkpoint((out / kCheckpointFile).string());
  const double t_record = last_record_time(part);
  EXPECT_GE(t_record, k.state.time - 1e-12);
  EXPECT_LE(t_record - k.state.time, kFallCheckpointInterval * (1.0 + 1e-9))
      << "checkpoint at t = " << k.state.time << " s, last record at t = " << t_record << " s";
  EXPECT_LE(k.output.particles_csv_bytes, size_or_zero(part));
  EXPECT_LT(k.state.step, 12000);

  const fs::path log2 = out.string() + ".resume.log";
  EXPECT_EQ(run_cli({"run", "--resume", out.string(), "--threads", "1", "--quiet"}, log2), 0)
      << slurp(log2);
  EXPECT_TRUE(contains(slurp(out / "summary.json"), "\"status\": \"completed\""));
  expect_same_as_reference(out);
}

// ---------------------------------------------------------------- refusals

// A resumable run of the small case: stopped in-process after its first step (the stop flag is
// set from the start), so its checkpoint is at step 1.
fs::path make_resumable(const fs::path& dir, const fs::path& case_path) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  Case c = load_case_file(case_path.string());
  static volatile std::sig_atomic_t stop = 1;
  RunOptions o;
  o.out_dir = dir.string();
  o.threads = 1;
  o.progress = false;
  o.stop = &stop;
  const RunSummary s = run_case(c, o);
  EXPECT_EQ(s.status, "interrupted");
  EXPECT_EQ(s.steps, 1);
  return dir / kCheckpointFile;
}

// resume_run refuses dir with a RunError naming the checkpoint and the reason; so does the CLI,
// with exit code 3.
void expect_refused(const fs::path& dir, const std::string& case_file, const std::string& reason) {
  const std::string ckpt = (dir / kCheckpointFile).string();
  RunOptions o;
  o.threads = 1;
  o.progress = false;
  try {
    resume_run(dir.string(), case_file, o);
    ADD_FAILURE() << "resume of " << dir << " was accepted";
  } catch (const RunError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(contains(msg, ckpt)) << "message does not name the file: " << msg;
    EXPECT_TRUE(contains(msg, reason)) << "message lacks \"" << reason << "\": " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than RunError: " << e.what();
  }
  std::vector<std::string> args = {"run"};
  if (!case_file.empty()) args.push_back(case_file);
  for (const char* a : {"--resume", dir.c_str(), "--threads", "1", "--quiet"}) args.push_back(a);
  const fs::path log = dir.string() + ".cli.log";
  EXPECT_EQ(run_cli(args, log), 3) << slurp(log);
  const std::string err = slurp(log);
  EXPECT_TRUE(contains(err, "error: ")) << err;
  EXPECT_TRUE(contains(err, ckpt)) << err;
  EXPECT_TRUE(contains(err, reason)) << err;
}

class CheckpointRefusals : public ::testing::Test {
 protected:
  fs::path root;
  fs::path small_case;
  fs::path pristine;  // a resumable run of the small case
  void SetUp() override {
    root = fs::temp_directory_path() / ("sg_ckref_" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    small_case = root / "small.yaml";
    spit(small_case, kSmall);
    pristine = root / "pristine";
    make_resumable(pristine, small_case);
    ASSERT_TRUE(fs::exists(pristine / kCheckpointFile));
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  // a copy of the pristine run, its checkpoint changed by edit
  fs::path variant(const std::string& name, const std::function<void(std::string&)>& edit) {
    const fs::path dir = root / name;
    fs::copy(pristine, dir, fs::copy_options::recursive);
    std::string bytes = slurp(dir / kCheckpointFile);
    edit(bytes);
    spit(dir / kCheckpointFile, bytes);
    return dir;
  }
};

// header: 8 bytes magic, 4 bytes version, 8 bytes payload size
constexpr size_t kHeader = 20;

TEST_F(CheckpointRefusals, PristineCopyResumes) {
  // the refusals below come from the damage, not from the copy
  const fs::path dir = variant("copy", [](std::string&) {});
  RunOptions o;
  o.threads = 1;
  o.progress = false;
  const RunSummary s = resume_run(dir.string(), small_case.string(), o);
  EXPECT_EQ(s.status, "completed");
  EXPECT_EQ(s.steps, 200);
}

TEST_F(CheckpointRefusals, FlippedPayloadByte) {
  const fs::path dir = variant("flipped", [](std::string& b) {
    ASSERT_GT(b.size(), kHeader + 16);
    b[kHeader + (b.size() - kHeader - 8) / 2] ^= 0x5a;
  });
  expect_refused(dir, "", "checksum");
}

TEST_F(CheckpointRefusals, Truncated) {
  const fs::path dir = variant("truncated", [](std::string& b) { b.resize(b.size() / 2); });
  expect_refused(dir, "", "truncated");
}

TEST_F(CheckpointRefusals, TruncatedInsideTheHeader) {
  const fs::path dir = variant("stub", [](std::string& b) { b.resize(10); });
  expect_refused(dir, "", "not a sandglass checkpoint");
}

TEST_F(CheckpointRefusals, WrongMagic) {
  const fs::path dir = variant("magic", [](std::string& b) { b.replace(0, 8, "NOTACKPT"); });
  expect_refused(dir, "", "not a sandglass checkpoint");
}

TEST_F(CheckpointRefusals, OtherFormatVersion) {
  const fs::path dir = variant("version", [](std::string& b) {
    const uint32_t v = 99;
    b.replace(8, 4, std::string(reinterpret_cast<const char*>(&v), 4));
  });
  expect_refused(dir, "", "version 99");
}

// Version 5 (before ContactHistory::delta_max) is still read, its padding bytes there zeroed:
// a stored run made before version 6 resumes (or is re-analysed by a study) as it was.
TEST_F(CheckpointRefusals, VersionFiveResumesWithoutContactMemory) {
  const fs::path dir = variant("version5", [](std::string& b) {
    const uint32_t v = 5;
    b.replace(8, 4, std::string(reinterpret_cast<const char*>(&v), 4));
  });
  const Checkpoint c = read_checkpoint((dir / kCheckpointFile).string());
  for (const contact::ContactHistory& h : c.state.contacts.history) EXPECT_EQ(h.delta_max, 0.0f);
  RunOptions o;
  o.threads = 1;
  o.progress = false;
  const RunSummary s = resume_run(dir.string(), small_case.string(), o);
  EXPECT_EQ(s.status, "completed");
  EXPECT_EQ(s.steps, 200);
}

TEST_F(CheckpointRefusals, MissingCheckpoint) {
  const fs::path dir = variant("missing", [](std::string&) {});
  fs::remove(dir / kCheckpointFile);
  expect_refused(dir, "", "no checkpoint");
}

TEST_F(CheckpointRefusals, CheckpointOfAnotherCase) {
  const fs::path other = root / "other.yaml";
  std::string text = kSmall;
  text.replace(text.find("restitution: 1.0"), 16, "restitution: 0.9");
  spit(other, text);
  const fs::path dir = variant("other_case", [](std::string&) {});
  expect_refused(dir, other.string(), "another case");
  // the same case file is accepted
  RunOptions o;
  o.threads = 1;
  o.progress = false;
  EXPECT_EQ(resume_run(dir.string(), small_case.string(), o).status, "completed");
}

TEST_F(CheckpointRefusals, FinishedRun) {
  const fs::path dir = root / "finished";
  const fs::path log = root / "finished.log";
  ASSERT_EQ(
      run_cli({"run", small_case.string(), "--out", dir.string(), "--threads", "1", "--quiet"},
              log),
      0)
      << slurp(log);
  ASSERT_TRUE(fs::exists(dir / kCheckpointFile));
  const std::string before = slurp(dir / "particles.csv");
  const std::string summary = slurp(dir / "summary.json");
  expect_refused(dir, "", "already reached its end");
  // the refused resume touched nothing
  EXPECT_EQ(slurp(dir / "particles.csv"), before);
  EXPECT_EQ(slurp(dir / "summary.json"), summary);
  EXPECT_FALSE(fs::exists(dir / "particles.csv.part"));
}

// A signal that arrives during the last step: the run must end either completed (outputs under
// their final names) or interrupted with a checkpoint that --resume can finish. A run that says
// "interrupted" but can never be resumed would leave its CSV files as .part for good.
TEST_F(CheckpointRefusals, InterruptedAtTheLastStepCanStillBeFinished) {
  const fs::path one_step = root / "one_step.yaml";
  std::string text = kSmall;
  text.replace(text.find("end: 2.0e-3"), 11, "end: 1.0e-5");
  text.replace(text.find("interval: 2.0e-4"), 16, "interval: 1.0e-5");
  text.replace(text.find("interval: 5.0e-4"), 16, "interval: 1.0e-5");
  spit(one_step, text);
  const fs::path dir = root / "last_step";
  {  // the stop flag is set from the start, and step 1 is the last one
    Case c = load_case_file(one_step.string());
    static volatile std::sig_atomic_t stop = 1;
    RunOptions o;
    o.out_dir = dir.string();
    o.threads = 1;
    o.progress = false;
    o.stop = &stop;
    (void)run_case(c, o);
  }
  const std::string summary = slurp(dir / "summary.json");
  if (contains(summary, "\"status\": \"interrupted\"")) {
    RunOptions o;
    o.threads = 1;
    o.progress = false;
    try {
      const RunSummary s = resume_run(dir.string(), "", o);
      EXPECT_EQ(s.status, "completed");
    } catch (const RunError& e) {
      ADD_FAILURE() << "a run reported as interrupted cannot be resumed: " << e.what();
    }
  }
  EXPECT_TRUE(fs::exists(dir / "particles.csv")) << "the run never gets its final outputs";
  EXPECT_FALSE(fs::exists(dir / "particles.csv.part"));
}

}  // namespace
}  // namespace sg
