// Same case, same seed, different thread counts, also changed mid-run: the same numbers, with the
// features a step treats apart from plain pairs and planes. Each case is run to its end by run_case
// at 1 and at 2 threads and the final states compared bit for bit (positions, velocities, spins,
// the energy ledger, the removed count), so a sum whose order followed the thread count would show.
// Each case has more than kMinParallel particles plus contacts, so its loops really split.
//   - the hourglass scenario (965 beads): a triangle-mesh wall turned by a phase's motion, beads
//     poured by an insert block in batches, phases ended by probes;
//   - a bed under a servo lid, on a floor with a hole over a domain sink that removes what falls
//     through, in the frame of a centrifuge.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "sandglass/io/overrides.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/runner.hpp"

namespace sg {
namespace {

namespace fs = std::filesystem;

struct Final {
  std::vector<int64_t> id;
  std::vector<Vec3> x, v, w;
  double dissipated = 0.0, external = 0.0;
  int64_t removed = 0, steps = 0;
  size_t n = 0;
};

// alternate > 0: the run switches between 1 and `threads` threads every `alternate` windows of 64
// steps (RunOptions::alternate_threads), as the thread governor may under load.
Final run_at(const std::string& text, const std::string& name, int threads, int alternate = 0) {
  Case c = load_case_text(text, name, SANDGLASS_SOURCE_DIR "/examples/study");
  RunOptions o;
  o.threads = threads;
  o.alternate_threads = alternate;
  o.progress = false;
  // one folder per process: another checkout's suite may run this test at the same time
  o.out_dir = (fs::path(testing::TempDir()) /
               ("thread_det_" + name + std::to_string(threads) + "_" + std::to_string(getpid())))
                  .string();
  const RunSummary s = run_case(c, o);
  EXPECT_EQ(s.status, "completed") << s.message;
  EXPECT_EQ(s.threads, threads);
  Final f;
  const Particles& p = c.state.particles;
  f.id = p.id;
  f.x = p.x;
  f.v = p.v;
  f.w = p.w;
  f.n = p.size();
  f.dissipated = c.state.energy.dissipated;
  f.external = c.state.energy.external_work;
  f.removed = c.state.n_removed;
  f.steps = c.state.step;
  fs::remove_all(o.out_dir);
  return f;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_same(const Final& a, const Final& b) {
  ASSERT_EQ(a.n, b.n);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.id, b.id);  // the same memory order too (the sort does not depend on threads)
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.v, b.v));
  EXPECT_TRUE(same_bits(a.w, b.w));
  EXPECT_EQ(a.dissipated, b.dissipated);
  EXPECT_EQ(a.external, b.external);
  EXPECT_EQ(a.removed, b.removed);
}

TEST(ThreadDeterminism, HourglassMeshFlipPourAndProbes) {
  // the default study's case, cut at 0.3 s: fill (5 batches), settle, the 0.1 s flip, the start
  // of the discharge
  const std::string text = expand_case_file(SANDGLASS_SOURCE_DIR "/examples/study/hourglass.yaml",
                                            {Override{"time.end", "0.3 s"}});
  const Final one = run_at(text, "hourglass", 1);
  const Final two = run_at(text, "hourglass", 2);
  EXPECT_GT(one.n, 900u);
  expect_same(one, two);
  // the thread count changed every 64 steps, mid-run
  expect_same(one, run_at(text, "hourglass_alternating", 2, 1));
}

TEST(ThreadDeterminism, ServoLidSinkAndCentrifugeFrame) {
  const std::string text = R"(time: {end: 80 ms, step: auto}
gravity: [0, 0, -9.80665]
frame: {type: centrifuge, axis: [0, 0, 1], centre: [0.2, 0, 0], omega: 3 rad/s}
materials:
  alumina: {density: 3827, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
    adhesion: {model: constant, fraction: 0.5, distance: 10 nm, gravity: case}
fill:
  - material: alumina
    radii: [0.45 mm, 0.55 mm]
    mass_fractions: [0.5, 0.5]
    min: [-6 mm, -6 mm, 1 mm]
    max: [6 mm, 6 mm, 19 mm]
    spacing: 1.25 mm
    jitter: 0.05 mm
    seed: 5
walls:
  - {type: plane, material: alumina, point: [-7 mm, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: alumina, point: [7 mm, 0, 0], normal: [-1, 0, 0]}
  - {type: plane, material: alumina, point: [0, -7 mm, 0], normal: [0, 1, 0]}
  - {type: plane, material: alumina, point: [0, 7 mm, 0], normal: [0, -1, 0]}
  - {type: plane, material: alumina, point: [0, 0, 21 mm], normal: [0, 0, -1],
     servo: {force: 0.05 N, max_speed: 0.2 m/s}}
  - {type: cone, material: alumina, radius_bottom: 2.5 mm, radius_top: 7.5 mm, bottom: -3 mm,
     top: 0.5 mm}
domain: {min: [-9 mm, -9 mm, -3 mm], max: [9 mm, 9 mm, 25 mm], outside: remove}
output: {interval: 20 ms, particles_csv: false, contacts_csv: false, vtk: false}
)";
  const Final one = run_at(text, "servo", 1);
  const Final two = run_at(text, "servo", 2);
  EXPECT_GT(one.n + static_cast<size_t>(one.removed), 1024u);
  EXPECT_GT(one.removed, 0) << "nothing fell through the sink: the case does not test it";
  expect_same(one, two);
  expect_same(one, run_at(text, "servo_alternating", 2, 1));
}

}  // namespace
}  // namespace sg
