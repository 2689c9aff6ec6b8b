// The thread governor (run/thread_governor.hpp) on synthetic window times: it keeps all threads
// on a quiet machine at a small cost, drops to one thread when two are slower (another job holds
// a core) and comes back when the machine is free again.
#include "sandglass/run/thread_governor.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

namespace sg {
namespace {

struct Machine {
  double per_step;  // s
  double cpu;       // CPU seconds the process gets per wall second
};
using Load = std::function<Machine(int threads)>;

// Run `windows` windows on the machine; returns the number run with more than one thread.
int drive(ThreadGovernor& g, int windows, const Load& m) {
  int multi = 0;
  for (int w = 0; w < windows; ++w) {
    const int t = g.threads();
    if (t > 1) ++multi;
    const Machine now = m(t);
    const double wall = now.per_step * ThreadGovernor::kWindowSteps;
    g.window(ThreadGovernor::kWindowSteps, wall, now.cpu * wall);
  }
  return multi;
}

// quiet: 2 threads 1.8x faster than one, each thread on its core (spinning at barriers)
Machine quiet(int t) { return t > 1 ? Machine{1.0e-4, 2.0} : Machine{1.8e-4, 1.0}; }
// a busy loop on one core: 2 threads 3x slower than one, sharing 2 cores with it (2/3 each)
Machine loaded(int t) { return t > 1 ? Machine{3.0e-4, 1.33} : Machine{1.0e-4, 1.0}; }
// the CPU time unknown: the governor probes T threads as it probes one
Machine quiet_blind(int t) { return Machine{quiet(t).per_step, -1.0}; }

TEST(ThreadGovernor, OneThreadRequestedIsNeverChanged) {
  ThreadGovernor g(1);
  EXPECT_EQ(drive(g, 1000, loaded), 0);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.probes(), 0);
}

TEST(ThreadGovernor, AQuietMachineIsNeverProbed) {
  ThreadGovernor g(2);
  const int windows = 20000;  // 1.28 million steps
  EXPECT_EQ(drive(g, windows, quiet), windows);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.probes(), 0);
  EXPECT_EQ(g.steps_at_one(), 0);
}

TEST(ThreadGovernor, WithoutTheCpuTimeAQuietMachineIsProbedRarely) {
  ThreadGovernor g(2);
  const int windows = 20000;
  const int multi = drive(g, windows, quiet_blind);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.switches(), 0);
  // the probes back off: the one-thread share of the steps is well under 1 %
  const double one = static_cast<double>(g.steps_at_one()) / (windows * 64.0);
  std::printf("probes %d, one-thread share of the steps %.4f\n", g.probes(), one);
  EXPECT_LT(one, 0.005);
  EXPECT_GT(multi, windows - 0.005 * windows);
}

TEST(ThreadGovernor, ALoadedMachineRunsOnOneThreadAndComesBackWhenFree) {
  ThreadGovernor g(2);
  // loaded: after the first probe it runs on one thread, probing two now and then
  const int multi_loaded = drive(g, 4000, loaded);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.switches(), 1);
  EXPECT_LT(multi_loaded, 0.03 * 4000);  // the first 16 windows plus the probes
  // the machine is free again: back to two threads for good within one long probe interval
  int back = -1;
  for (int w = 0; w < 4 * ThreadGovernor::kMaxIntervalOne && back < 0; ++w) {
    drive(g, 1, quiet);
    if (g.switches() == 2) back = w;
  }
  ASSERT_GE(back, 0);
  EXPECT_LE(back, ThreadGovernor::kMaxIntervalOne + ThreadGovernor::kProbeWindows);
  EXPECT_EQ(g.threads(), 2);
  // and it stays there
  EXPECT_EQ(drive(g, 1000, quiet), 1000);
  EXPECT_EQ(g.switches(), 2);
}

TEST(ThreadGovernor, ALoadThatArrivesLaterIsNoticedSoon) {
  ThreadGovernor g(2);
  drive(g, 10000, quiet);
  ASSERT_EQ(g.threads(), 2);
  int w = 0;
  while (g.threads() == 2 && w < 100) drive(g, 1, loaded), ++w;
  EXPECT_EQ(g.threads(), 1);
  EXPECT_LE(w, ThreadGovernor::kFirstInterval + ThreadGovernor::kProbeWindows + 1);
}

TEST(ThreadGovernor, ThreadsStarvedButStillFasterAreKept) {
  // another job takes some CPU, yet two threads stay faster than one: the probes confirm T and
  // back off
  ThreadGovernor g(2);
  const Load partly = [](int t) { return t > 1 ? Machine{1.2e-4, 1.5} : Machine{1.8e-4, 1.0}; };
  const int multi = drive(g, 20000, partly);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.switches(), 0);
  EXPECT_GT(multi, 20000 - 0.005 * 20000);
}

TEST(ThreadGovernor, NoTimeMeasuredChangesNothing) {
  ThreadGovernor g(4);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(g.window(64, 0.0, 0.0), 4);
  EXPECT_EQ(g.probes(), 0);
}

}  // namespace
}  // namespace sg
