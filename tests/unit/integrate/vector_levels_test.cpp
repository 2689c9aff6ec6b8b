// Every vector level of the batch kernels (core/simd.hpp, integrate/pair_batch.hpp) gives the
// baseline's bits. The pair kernel (in a periodic box and not) and the plane-wall kernel run the
// same random contacts at every level this CPU has (Model::simd, as SANDGLASS_SIMD sets it), for
// every rolling and adhesion model, in batches of 1 to kLanes contacts; every output (histories,
// overlaps, forces, the particles' sums, the walls' kept shares, the energy terms, the worst
// overlap) must hold the same bits as at baseline, and the kernel must say it ran at the level
// asked. Then the same end to end: a short pour through the `sandglass` CLI with SANDGLASS_SIMD
// set to each level writes byte-identical particles.csv and energy.csv, its summary.json names
// the level, and a level that is no level's name is refused.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sandglass/integrate/pair_batch.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;
using contact::AdhesionModel;
using contact::RollingModel;

std::vector<VectorLevel> levels_here() {
  std::vector<VectorLevel> out;
  for (int l = 0; l < kVectorLevels; ++l)
    if (has_vector_level(available_vector_levels(), static_cast<VectorLevel>(l)))
      out.push_back(static_cast<VectorLevel>(l));
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

contact::PairParams params(RollingModel rolling, AdhesionModel adhesion) {
  contact::PairParams p;
  p.E_star = 1.1e7;
  p.G_star = 4.2e6;
  p.gamma_n = 0.29;
  p.gamma_t = 0.29;
  p.mu_s = 0.34;
  p.mu_d = 0.30;
  p.rolling = rolling;
  p.mu_r = 0.13;
  p.eta_r = 0.3;
  p.adhesion = adhesion;
  p.f_adh = 2.0;
  p.delta_adh = 1e-8;
  p.g_adh = 9.81;
  p.a_adh = 3e-6;
  p.b_adh = 1e-7;
  p.m_ref_adh = 1e-5;
  p.f_hist = 2.0;
  p.kappa_hist = 0.02;  // the memory term at 1 % of R: ~1e-3 N, beside the Hertz force
  p.p_hist = 1.5;
  return p;
}

// A scene of kContacts contacts: particle pairs (2m, 2m + 1) or particles against three moving
// plane walls; touching by up to 1 % of R or (one in five) a gap within the adhesion reach,
// relative speeds from 0.1 mm/s to 0.1 m/s, histories from far below to far above the caps. In
// a periodic box (x and z periodic, 10 mm) the pairs' positions are wrapped into it, so many
// branch vectors cross a face.
struct Scene {
  static constexpr int kContacts = 3 * kLanes + 5;
  Model model;
  State state;
  Workspace ws;

  Scene(bool walls, bool periodic, const contact::PairParams& pp, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
    const auto unit = [&] {
      const Vec3 d{u(rng), u(rng), u(rng)};
      return (1.0 / norm(d)) * d;
    };
    model.dt = 1e-6;
    PeriodicBox& b = model.periodic;
    if (periodic) {
      b.any = true;
      b.axis[0] = b.axis[2] = true;
      b.lo = {-5e-3, -5e-3, -5e-3};
      b.hi = {5e-3, 5e-3, 5e-3};
      b.L = {1e-2, 0, 1e-2};
      b.inv_L = {1e2, 0, 1e2};
    }
    Particles& p = state.particles;
    Contacts& cs = state.contacts;
    cs.resize(kContacts);
    if (walls) {
      for (int w = 0; w < 3; ++w) {
        WallFrame now, mid;
        now.point = mid.point = Vec3{1e-2 * u(rng), 1e-2 * u(rng), 1e-2 * u(rng)};
        now.normal = mid.normal = unit();
        now.twist = {1e-2 * unit(), 0.5 * unit(), now.point + 1e-2 * unit()};
        mid.twist = {now.twist.velocity + 1e-4 * unit(), now.twist.omega + 1e-3 * unit(),
                     now.twist.pivot};
        ws.walls_now.push_back(now);
        ws.walls_mid.push_back(mid);
      }
    }
    for (int m = 0; m < kContacts; ++m) {
      const double Ri = 0.5e-3 + 1e-3 * u01(rng), Rj = 0.5e-3 + 1e-3 * u01(rng);
      const double v = std::pow(10.0, -4.0 + 3.0 * u01(rng)), w = v / 1e-3;
      const double R_min = walls ? Ri : std::min(Ri, Rj);
      const double delta = m % 5 == 0 ? -pp.delta_adh * u01(rng) : 1e-2 * R_min * u01(rng);
      cs.mesh_set[m] = -1;
      if (walls) {
        const WallFrame& f = ws.walls_now[m % 3];
        const Vec3 t = tangential(unit(), f.normal);
        p.add(0, Ri, 3827.0, f.point + 5e-3 * t + (Ri - delta) * f.normal, v * unit(), w * unit());
        cs.i[m] = m;
        cs.j[m] = -(m % 3 + 1);
        continue;
      }
      const Vec3 n = unit();
      Vec3 xi{5e-3 * u(rng), 1e-2 * m, 5e-3 * u(rng)};
      Vec3 xj = xi - (Ri + Rj - delta) * n;
      if (periodic) xi += wrap_shift(b, xi), xj += wrap_shift(b, xj);
      p.add(0, Ri, 3827.0, xi, v * unit(), w * unit());
      p.add(0, Rj, 3827.0, xj, v * unit(), w * unit());
      cs.i[m] = 2 * m;
      cs.j[m] = 2 * m + 1;
    }
    const int n_p = static_cast<int>(p.size());
    ws.v_eval.resize(n_p);
    ws.w_eval.resize(n_p);
    for (int q = 0; q < n_p; ++q) {
      ws.v_eval[q] = p.v[q] + Vec3{1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng)};
      ws.w_eval[q] = p.w[q] + Vec3{1e-2 * u(rng), 1e-2 * u(rng), 1e-2 * u(rng)};
    }
    for (int m = 0; m < kContacts; ++m) {
      contact::ContactHistory& h = cs.history[m];
      h.xi = (1e-7 * std::pow(10.0, 2.0 * u01(rng))) * unit();
      h.m_roll = (1e-8 * std::pow(10.0, 2.5 * u01(rng))) * unit();
      h.is_sliding = m % 2;
      h.e_spring = 1e-9 * u01(rng);
      // below and above the overlaps of the scene (up to 1 % of R)
      h.delta_max = static_cast<float>(2e-5 * u01(rng));
    }
    // a slot for every contact: the wall entries' shares are kept there
    ws.slot.resize(kContacts);
    for (int m = 0; m < kContacts; ++m) ws.slot[m] = m;
    ws.kept_force.assign(kContacts, Vec3{});
    ws.kept_torque.assign(kContacts, Vec3{});
  }
};

// What the kernels left, after every contact went through in batches of 1, 2, ..., kLanes, 1, ...
struct Outcome {
  std::vector<contact::ContactHistory> history;
  std::vector<double> delta, F_normal, F_t;
  std::vector<char> active;
  std::vector<Vec3> f, t, kept_force, kept_torque;
  EnergyTerms e;
  WorstOverlap worst;
  std::vector<VectorLevel> ran;  // the level each batch reports
};

template <bool kPeriodic, RollingModel R, AdhesionModel A>
Outcome run_at(VectorLevel level, bool walls, uint64_t seed) {
  const contact::PairParams pp = params(R, A);
  Scene s(walls, kPeriodic, pp, seed);
  s.model.simd = level;
  auto sums = std::make_unique<BlockSums>();
  sums->i0 = 0;
  sums->i1 = static_cast<int>(s.state.particles.size());
  for (int q = 0; q < sums->i1; ++q) sums->f[q] = sums->t[q] = Vec3{};
  Outcome o;
  std::vector<int> ks(Scene::kContacts);
  for (int m = 0; m < Scene::kContacts; ++m) ks[m] = m;
  for (int at = 0, size = 1; at < Scene::kContacts; at += size, size = size % kLanes + 1) {
    const int n = std::min(size, Scene::kContacts - at);
    o.ran.push_back(walls ? plane_batch<R, A>(s.model, s.state, s.ws, ks.data() + at, n, true, pp,
                                              o.e, o.worst, *sums)
                          : pair_batch<kPeriodic, R, A>(s.model, s.state, s.ws, ks.data() + at, n,
                                                        true, pp, o.e, o.worst, *sums));
  }
  const Contacts& cs = s.state.contacts;
  o.history.assign(cs.history.begin(), cs.history.end());
  o.delta.assign(cs.delta.begin(), cs.delta.end());
  o.F_normal.assign(cs.F_normal.begin(), cs.F_normal.end());
  o.F_t.assign(cs.F_t.begin(), cs.F_t.end());
  o.active.assign(cs.is_active.begin(), cs.is_active.end());
  o.f.assign(sums->f, sums->f + sums->i1);
  o.t.assign(sums->t, sums->t + sums->i1);
  o.kept_force = s.ws.kept_force;
  o.kept_torque = s.ws.kept_torque;
  return o;
}

// The number of values compared that differ in a bit (each reported).
int count_differences(const Outcome& a, const Outcome& b, const std::string& what) {
  int n = 0;
  const auto one = [&](double x, double y, const char* name, size_t at) {
    if (same_bits(x, y)) return;
    ++n;
    ADD_FAILURE() << what << ": " << name << "[" << at << "] " << x << " against baseline " << y;
  };
  const auto vec = [&](const std::vector<Vec3>& x, const std::vector<Vec3>& y, const char* name) {
    EXPECT_EQ(x.size(), y.size()) << what << ": " << name;
    for (size_t k = 0; k < x.size() && k < y.size(); ++k) {
      one(x[k].x, y[k].x, name, k);
      one(x[k].y, y[k].y, name, k);
      one(x[k].z, y[k].z, name, k);
    }
  };
  const auto scalars = [&](const std::vector<double>& x, const std::vector<double>& y,
                           const char* name) {
    for (size_t k = 0; k < x.size(); ++k) one(x[k], y[k], name, k);
  };
  std::vector<Vec3> xi_a, xi_b, m_a, m_b;
  std::vector<double> e_a, e_b;
  for (size_t k = 0; k < a.history.size(); ++k) {
    xi_a.push_back(a.history[k].xi), xi_b.push_back(b.history[k].xi);
    m_a.push_back(a.history[k].m_roll), m_b.push_back(b.history[k].m_roll);
    e_a.push_back(a.history[k].e_spring), e_b.push_back(b.history[k].e_spring);
    if (a.history[k].is_sliding != b.history[k].is_sliding || a.active[k] != b.active[k] ||
        a.history[k].delta_max != b.history[k].delta_max) {
      ++n;
      ADD_FAILURE() << what << ": sliding or active flag or delta_max of contact " << k;
    }
  }
  vec(xi_a, xi_b, "xi");
  vec(m_a, m_b, "m_roll");
  scalars(e_a, e_b, "e_spring");
  scalars(a.delta, b.delta, "delta");
  scalars(a.F_normal, b.F_normal, "F_normal");
  scalars(a.F_t, b.F_t, "F_t");
  vec(a.f, b.f, "force on a particle");
  vec(a.t, b.t, "torque on a particle");
  vec(a.kept_force, b.kept_force, "kept force");
  vec(a.kept_torque, b.kept_torque, "kept torque");
  one(a.e.power, b.e.power, "power", 0);
  one(a.e.power_ext, b.e.power_ext, "wall power", 0);
  one(a.e.released, b.e.released, "released", 0);
  one(a.worst.ratio, b.worst.ratio, "worst overlap", 0);
  if (a.worst.k != b.worst.k) ++n, ADD_FAILURE() << what << ": worst overlap's contact";
  return n;
}

// Every level against baseline, for pairs (periodic or not) or for plane walls.
template <bool kPeriodic, RollingModel R, AdhesionModel A>
void check_levels(bool walls) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Outcome base = run_at<kPeriodic, R, A>(VectorLevel::baseline, walls, seed);
    // the scene is not trivial: forces, sliding, gaps all present
    int touching = 0, gaps = 0;
    for (double d : base.delta) ++(d > 0.0 ? touching : gaps);
    ASSERT_GT(touching, 10);
    ASSERT_GT(gaps, 3);
    ASSERT_NE(base.e.power, 0.0);
    for (VectorLevel level : levels_here()) {
      const Outcome o = run_at<kPeriodic, R, A>(level, walls, seed);
      for (VectorLevel ran : o.ran) EXPECT_EQ(ran, level) << "the kernel ran at another level";
      const std::string what = std::string(vector_level_name(level)) +
                               (walls ? " plane" : kPeriodic ? " periodic pair" : " pair") +
                               ", rolling " + std::to_string(static_cast<int>(R)) +
                               ", adhesion " + std::to_string(static_cast<int>(A)) + ", seed " +
                               std::to_string(seed);
      EXPECT_EQ(count_differences(o, base, what), 0) << what;
    }
  }
}

template <RollingModel R>
void check_all_adhesion(bool walls, bool periodic) {
  // every adhesion law of the table (contact/laws.hpp), none first
  contact::for_each_adhesion_model([&]<AdhesionModel A>() {
    if (periodic)
      check_levels<true, R, A>(walls);
    else
      check_levels<false, R, A>(walls);
  });
}

void check_all(bool walls, bool periodic) {
  if (levels_here().size() < 2) GTEST_SKIP() << "this CPU and build have one vector level";
  check_all_adhesion<RollingModel::none>(walls, periodic);
  check_all_adhesion<RollingModel::type_a>(walls, periodic);
  check_all_adhesion<RollingModel::type_c>(walls, periodic);
}

TEST(VectorLevels, PairKernelGivesTheBaselinesBitsAtEveryLevel) { check_all(false, false); }
TEST(VectorLevels, PeriodicPairKernelGivesTheBaselinesBitsAtEveryLevel) {
  check_all(false, true);
}
// (the plane kernel has no periodic variant: walls are not periodic; a periodic model runs it
// unchanged, which the second case shows)
TEST(VectorLevels, PlaneKernelGivesTheBaselinesBitsAtEveryLevel) { check_all(true, false); }
TEST(VectorLevels, PlaneKernelInAPeriodicModelGivesTheBaselinesBitsAtEveryLevel) {
  check_all(true, true);
}

// This machine's CPU: the x86-64 build dispatches, so every level the CPU has is there.
TEST(VectorLevels, DispatchingBuildHasEveryLevelTheCpuHas) {
#ifdef SG_BATCH_DISPATCH
  const unsigned m = available_vector_levels();
  EXPECT_TRUE(has_vector_level(m, VectorLevel::baseline));
  EXPECT_EQ(has_vector_level(m, VectorLevel::avx2), __builtin_cpu_supports("avx2") != 0);
  EXPECT_EQ(has_vector_level(m, VectorLevel::avx512),
            __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl"));
  EXPECT_EQ(Model{}.simd, widest_vector_level(m));  // the default: the widest
#else
  GTEST_SKIP() << "a build for one CPU: one level";
#endif
}

// ---------------------------------------------------------------- the CLI, end to end

int run_command(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("sg_simd_" + tag + "_" + std::to_string(getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// About 300 beads (three sizes) on a loose lattice just above the floor of a box of planes,
// thrown down at 0.5 m/s: 400 steps of impacts on the floor and between beads, friction, Type C
// and Type A rolling, constant adhesion; the state written every 100 steps (14 significant
// digits). periodic: the box's x walls replaced by a periodic x axis (the periodic pair kernel).
std::string pour_case(bool periodic) {
  std::string c = R"(time: {end: 4.0e-3, step: 1.0e-5}
gravity: [0, 0, -9.80665]
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
  wall: {density: 7800 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.5, distance: 10 um}
  - materials: [alumina, wall]
    restitution: 0.3
    static_friction: 0.33
    rolling: {model: type_a, coefficient: 0.13}
fill:
  - material: alumina
    radii: [0.45 mm, 0.5 mm, 0.55 mm]
    mass_fractions: [0.3, 0.4, 0.3]
    min: [-4.7 mm, -4.7 mm, 0.1 mm]
    max: [4.7 mm, 4.7 mm, 8.9 mm]
    spacing: 1.3 mm
    jitter: 0.1 mm
    velocity: [0.05 m/s, 0.02 m/s, -0.5 m/s]
    seed: 3
walls:
  - {type: plane, material: wall, point: [0, 0, 0], normal: [0, 0, 1]}
  - {type: plane, material: wall, point: [0, -5 mm, 0], normal: [0, 1, 0]}
  - {type: plane, material: wall, point: [0, 5 mm, 0], normal: [0, -1, 0]}
)";
  if (periodic) {
    c += "domain: {min: [-5 mm, -6 mm, -1 mm], max: [5 mm, 6 mm, 20 mm], periodic: [x]}\n";
  } else {
    c += "  - {type: plane, material: wall, point: [-5 mm, 0, 0], normal: [1, 0, 0]}\n";
    c += "  - {type: plane, material: wall, point: [5 mm, 0, 0], normal: [-1, 0, 0]}\n";
  }
  c += "output: {directory: out, interval: 1.0e-3, particles_csv: true, contacts_csv: false, "
       "vtk: false}\n";
  return c;
}

// SANDGLASS_SIMD=value sandglass run CASE --out DIR; returns the exit code.
int run_with_level(const fs::path& case_path, const fs::path& out, const std::string& value) {
  const std::string cmd = "SANDGLASS_SIMD='" + value + "' \"" + std::string(SANDGLASS_CLI) +
                          "\" run \"" + case_path.string() + "\" --out \"" + out.string() +
                          "\" --threads 1 --quiet > \"" + out.string() + ".stdout\" 2> \"" +
                          out.string() + ".stderr\"";
  return run_command(cmd);
}

void check_cli_levels(bool periodic) {
  TempDir tmp(periodic ? "periodic" : "box");
  const fs::path case_path = tmp.path / "pour.yaml";
  { std::ofstream(case_path) << pour_case(periodic); }
  std::string particles0, energy0;
  for (VectorLevel level : levels_here()) {
    const std::string name = vector_level_name(level);
    const fs::path out = tmp.path / name;
    ASSERT_EQ(run_with_level(case_path, out, name), 0) << slurp(out.string() + ".stderr");
    const YAML::Node summary = YAML::LoadFile((out / "summary.json").string());  // JSON is YAML
    EXPECT_EQ(summary["status"].as<std::string>(), "completed");
    ASSERT_TRUE(summary["simd"].IsScalar());
    EXPECT_EQ(summary["simd"].as<std::string>(), name);
    const size_t n = summary["n_particles"].as<size_t>();
    EXPECT_GT(n, 200u);
    EXPECT_LT(n, 500u);
    EXPECT_EQ(summary["steps"].as<int>(), 400);
    EXPECT_GT(summary["active_contacts"].as<int>(), 50);  // the beads met the floor and each other
    const std::string particles = slurp(out / "particles.csv");
    const std::string energy = slurp(out / "energy.csv");
    ASSERT_GT(particles.size(), 1000u);
    ASSERT_GT(energy.size(), 100u);
    if (level == VectorLevel::baseline) {
      particles0 = particles;
      energy0 = energy;
      continue;
    }
    EXPECT_TRUE(particles == particles0) << name << ": particles.csv differs from baseline";
    EXPECT_TRUE(energy == energy0) << name << ": energy.csv differs from baseline";
  }
  // unset: the widest level
  const fs::path out = tmp.path / "default";
  ASSERT_EQ(run_with_level(case_path, out, ""), 0) << slurp(out.string() + ".stderr");
  EXPECT_EQ(YAML::LoadFile((out / "summary.json").string())["simd"].as<std::string>(),
            vector_level_name(widest_vector_level(available_vector_levels())));
  EXPECT_TRUE(slurp(out / "particles.csv") == particles0);
}

TEST(VectorLevelsCli, PourGivesTheSameFilesAtEveryLevel) { check_cli_levels(false); }
TEST(VectorLevelsCli, PeriodicPourGivesTheSameFilesAtEveryLevel) { check_cli_levels(true); }

// A value that is no level, and (where the CPU lacks one) a level the CPU lacks: exit 3 before
// anything is written, the message naming the variable, the value and the levels there are.
TEST(VectorLevelsCli, RefusesAnUnknownOrMissingLevel) {
  TempDir tmp("refused");
  const fs::path case_path = tmp.path / "pour.yaml";
  { std::ofstream(case_path) << pour_case(false); }
  std::vector<std::string> refused = {"sse9", "AVX2", "avx512 "};
  for (int l = 0; l < kVectorLevels; ++l)
    if (!has_vector_level(available_vector_levels(), static_cast<VectorLevel>(l)))
      refused.push_back(vector_level_name(static_cast<VectorLevel>(l)));
  for (const std::string& value : refused) {
    const fs::path out = tmp.path / ("run" + std::to_string(&value - refused.data()));
    EXPECT_EQ(run_with_level(case_path, out, value), 3) << value;
    const std::string err = slurp(out.string() + ".stderr");
    EXPECT_NE(err.find("SANDGLASS_SIMD=" + value + ":"), std::string::npos) << err;
    EXPECT_NE(err.find("baseline"), std::string::npos) << err;  // the levels there are
    EXPECT_FALSE(fs::exists(out / "summary.json")) << value;
  }
}

}  // namespace
}  // namespace sg
