#include "sandglass/motion/schedule.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace sg::motion {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_mat_near(const Mat3& a, const Mat3& b, double tol) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.m[i][j], b.m[i][j], tol) << i << "," << j;
  }
}

void expect_vec_near(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// Flip about the x axis through (0, 0, 0.1): hold 0.5 s, rotate pi in 1 s, hold.
Schedule flip(Profile profile) {
  return make_schedule({Segment::hold(0.0, 0.5),
                        Segment::rotate(0.5, 1.5, {2.0, 0.0, 0.0}, {0.0, 0.0, 0.1}, kPi, profile),
                        Segment::hold(1.5, 2.0)});
}

TEST(Schedule, FlipEndsAtTheHalfTurn) {
  const Schedule sc = flip(Profile::smootherstep);
  // 180 degrees about x through p: R = diag(1, -1, -1), T = p - R p = (0, 0, 0.2)
  Mat3 r_exact;
  r_exact.m[1][1] = -1.0;
  r_exact.m[2][2] = -1.0;
  for (double t : {1.5, 1.75, 2.0, 10.0}) {
    const Pose p = pose_at(sc, t);
    expect_mat_near(p.rotation, r_exact, 1e-15);
    expect_vec_near(p.translation, {0.0, 0.0, 0.2}, 1e-15);
  }
  for (double t : {-1.0, 0.0, 0.25, 0.5}) {
    const Pose p = pose_at(sc, t);
    expect_mat_near(p.rotation, Mat3{}, 0.0);
    expect_vec_near(p.translation, {}, 0.0);
  }
  // the pivot is a fixed point throughout
  for (double t = 0.0; t <= 2.0; t += 0.125) {
    expect_vec_near(apply(pose_at(sc, t), {0.0, 0.0, 0.1}), {0.0, 0.0, 0.1}, 1e-16);
  }
}

TEST(Schedule, FlipAngularVelocityStartsAndEndsAtZero) {
  const Schedule sc = flip(Profile::smootherstep);
  EXPECT_EQ(norm(angular_velocity_at(sc, 0.5)), 0.0);
  EXPECT_EQ(norm(angular_velocity_at(sc, 1.5)), 0.0);
  EXPECT_LT(norm(angular_velocity_at(sc, std::nextafter(1.5, 0.0))), 1e-25);
  // h'(u) = 30 u^2 (1 - u)^2: |omega| ~ 30 pi u^2 near the ends
  EXPECT_LT(norm(angular_velocity_at(sc, 0.5 + 1e-6)), 30.0 * kPi * 1e-12 * 1.0001);
  EXPECT_LT(norm(angular_velocity_at(sc, 1.5 - 1e-6)), 30.0 * kPi * 1e-12 * 1.0001);
  // and the angular acceleration too (C2): omega(u) = O(u^2)
  const double w1 = norm(angular_velocity_at(sc, 0.5 + 1e-4));
  const double w2 = norm(angular_velocity_at(sc, 0.5 + 2e-4));
  EXPECT_NEAR(w2 / w1, 4.0, 1e-3);
}

TEST(Schedule, FlipPeakAngularVelocityMatchesTheProfile) {
  struct Case {
    Profile profile;
    double peak_rate;  // max h'(u)
  };
  for (const Case c : {Case{Profile::smootherstep, 15.0 / 8.0}, Case{Profile::cycloidal, 2.0},
                       Case{Profile::smoothstep, 1.5}}) {
    const Schedule sc = flip(c.profile);
    const double analytic = kPi * c.peak_rate / 1.0;  // angle h'_max / T
    double peak = 0.0, t_peak = 0.0;
    for (int k = 0; k <= 20000; ++k) {
      const double t = 0.5 + 1.0 * k / 20000.0;
      const double w = norm(angular_velocity_at(sc, t));
      if (w > peak) {
        peak = w;
        t_peak = t;
      }
    }
    EXPECT_NEAR(peak, analytic, 1e-12 * analytic);
    EXPECT_NEAR(t_peak, 1.0, 1e-12);
    const Vec3 w_mid = angular_velocity_at(sc, 1.0);
    expect_vec_near(w_mid, {analytic, 0.0, 0.0}, 1e-13);
  }
}

TEST(Schedule, ProfilesAreSmoothSteps) {
  for (Profile p : {Profile::smootherstep, Profile::cycloidal, Profile::smoothstep}) {
    EXPECT_EQ(profile_value(p, 0.0), 0.0);
    EXPECT_EQ(profile_value(p, 1.0), 1.0);
    EXPECT_EQ(profile_rate(p, 0.0), 0.0);
    EXPECT_EQ(profile_rate(p, 1.0), 0.0);
    // h' is the derivative of h (central difference)
    for (double u : {0.1, 0.3, 0.5, 0.77}) {
      const double e = 1e-6;
      const double fd = (profile_value(p, u + e) - profile_value(p, u - e)) / (2.0 * e);
      EXPECT_NEAR(profile_rate(p, u), fd, 1e-8);
    }
  }
}

TEST(Schedule, RejectsOverlappingSegments) {
  const std::vector<Segment> segs = {Segment::translate(0.0, 1.0, {1.0, 0.0, 0.0}),
                                     Segment::hold(0.5, 2.0)};
  const auto err = validate_segments(segs);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->segment, 1);
  EXPECT_NE(err->reason.find("overlaps segment 0"), std::string::npos) << err->reason;
  EXPECT_THROW(make_schedule(segs), std::invalid_argument);

  // given out of order, still found, naming the later one in time
  const std::vector<Segment> unordered = {Segment::hold(2.0, 3.0), Segment::hold(0.0, 1.0),
                                          Segment::hold(2.5, 4.0)};
  const auto err2 = validate_segments(unordered);
  ASSERT_TRUE(err2.has_value());
  EXPECT_EQ(err2->segment, 2);
  EXPECT_NE(err2->reason.find("overlaps segment 0"), std::string::npos) << err2->reason;

  // touching segments are fine, and may be given in any order
  EXPECT_FALSE(validate_segments({Segment::hold(1.0, 2.0), Segment::hold(0.0, 1.0)}));
}

TEST(Schedule, RejectsBadSegments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    Segment seg;
    const char* needle;
  };
  const std::vector<Bad> bad = {
      {Segment::hold(1.0, 1.0), "t_end must be greater than t_start"},
      {Segment::hold(1.0, 0.5), "t_end must be greater than t_start"},
      {Segment::hold(-0.1, 0.5), "t_start must be >= 0"},
      {Segment::hold(0.0, inf), "finite"},
      {Segment::translate(0.0, 1.0, {nan, 0.0, 0.0}), "velocity must be finite"},
      {Segment::ramp(0.0, 1.0, {}, {0.0, inf, 0.0}), "velocities must be finite"},
      {Segment::rotate(0.0, 1.0, {}, {}, 1.0), "axis must not be zero"},
      {Segment::spin(0.0, 1.0, {}, {}, 1.0), "axis must not be zero"},
      {Segment::rotate(0.0, 1.0, {0.0, 0.0, 1.0}, {nan, 0.0, 0.0}, 1.0), "finite"},
      {Segment::rotate(0.0, 1.0, {0.0, 0.0, 1.0}, {}, inf), "angle must be finite"},
      {Segment::spin(0.0, 1.0, {0.0, 0.0, 1.0}, {}, nan), "angular speed must be finite"},
  };
  for (const Bad& b : bad) {
    const auto err = validate_segments({Segment::hold(5.0, 6.0), b.seg});
    ASSERT_TRUE(err.has_value()) << b.needle;
    EXPECT_EQ(err->segment, 1);
    EXPECT_NE(err->reason.find(b.needle), std::string::npos) << err->reason;
    EXPECT_NE(err->reason.find("segment 1"), std::string::npos) << err->reason;
  }
}

TEST(Schedule, BodyPivotFollowsEarlierTranslation) {
  // translate by (1, 0, 0), then a quarter turn about z through the pivot
  const Vec3 z{0.0, 0.0, 1.0};
  const Schedule body = make_schedule(
      {Segment::translate(0.0, 1.0, {1.0, 0.0, 0.0}), Segment::rotate(1.0, 2.0, z, {}, kPi / 2.0)});
  const Schedule world = make_schedule(
      {Segment::translate(0.0, 1.0, {1.0, 0.0, 0.0}),
       Segment::rotate(1.0, 2.0, z, {}, kPi / 2.0, Profile::smootherstep, Frame::world)});
  // body frame: the wall's own origin, now at (1, 0, 0), is the pivot and stays put
  expect_vec_near(apply(pose_at(body, 2.0), {}), {1.0, 0.0, 0.0}, 1e-15);
  expect_vec_near(apply(pose_at(body, 2.0), {1.0, 0.0, 0.0}), {1.0, 1.0, 0.0}, 1e-15);
  // world frame: the pivot is the world origin, so the wall's origin swings to (0, 1, 0)
  expect_vec_near(apply(pose_at(world, 2.0), {}), {0.0, 1.0, 0.0}, 1e-15);
  // and the velocity field rotates about the respective pivots
  expect_vec_near(velocity_at(body, 1.5, {1.0, 0.0, 0.0}), {}, 1e-15);
  expect_vec_near(velocity_at(world, 1.5, {}), {}, 1e-15);
}

TEST(Schedule, BodyVelocityTurnsWithTheWall) {
  // half turn about z, then translate along body +x, which is world -x by then
  const Schedule sc = make_schedule({Segment::rotate(0.0, 1.0, {0.0, 0.0, 1.0}, {}, kPi),
                                     Segment::translate(1.0, 2.0, {1.0, 0.0, 0.0}),
                                     Segment::translate(2.0, 3.0, {1.0, 0.0, 0.0}, Frame::world)});
  expect_vec_near(velocity_at(sc, 1.5, {}), {-1.0, 0.0, 0.0}, 1e-15);
  expect_vec_near(velocity_at(sc, 2.5, {}), {1.0, 0.0, 0.0}, 1e-15);
  expect_vec_near(apply(pose_at(sc, 2.0), {}), {-1.0, 0.0, 0.0}, 1e-15);
  expect_vec_near(apply(pose_at(sc, 3.0), {}), {0.0, 0.0, 0.0}, 1e-15);
}

TEST(Schedule, EmptyScheduleHoldsTheWall) {
  const Schedule sc = make_schedule({});
  expect_vec_near(apply(pose_at(sc, 3.0), {1.0, 2.0, 3.0}), {1.0, 2.0, 3.0}, 0.0);
  expect_vec_near(velocity_at(sc, 3.0, {1.0, 2.0, 3.0}), {}, 0.0);
}

// dx/dt = velocity_at(t, x), RK4 with n steps per segment (stage times inside each step, the last
// one just before the step end so it stays in the step's segment), against pose_at.
TEST(Schedule, IntegratedVelocityReproducesThePose) {
  const Schedule sc = make_schedule({
      Segment::translate(0.0, 0.3, {0.2, -0.1, 0.05}),
      Segment::ramp(0.3, 0.8, {0.2, -0.1, 0.05}, {-0.4, 0.3, 0.0}),
      // gap [0.8, 1.0] is a hold
      Segment::rotate(1.0, 2.0, {1.0, 1.0, 0.0}, {0.05, 0.0, 0.1}, 0.75 * kPi),
      Segment::spin(2.0, 2.5, {0.0, 0.3, 1.0}, {0.0, 0.02, 0.0}, 4.0),
      Segment::ramp(2.5, 3.0, {0.0, 0.0, 0.3}, {0.1, 0.0, -0.2}),
      Segment::rotate(3.0, 3.4, {0.0, 1.0, 0.0}, {0.1, 0.1, 0.1}, -1.3, Profile::cycloidal,
                      Frame::world),
      Segment::spin(3.4, 3.6, {1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, -6.0, Frame::world),
      Segment::rotate(3.6, 4.0, {0.0, 0.0, 1.0}, {0.0, 0.1, 0.0}, 2.0, Profile::smoothstep),
  });
  std::vector<double> marks = {0.0};
  for (const Piece& p : sc.pieces) {
    marks.push_back(p.t_start);
    marks.push_back(p.t_end);
  }
  std::sort(marks.begin(), marks.end());
  marks.erase(std::unique(marks.begin(), marks.end()), marks.end());

  const std::vector<Vec3> body_points = {
      {0.0, 0.0, 0.0}, {0.1, 0.0, 0.0}, {0.0, -0.2, 0.05}, {0.3, 0.2, -0.1}};
  const int n_per_interval = 2000;
  double worst = 0.0;
  for (const Vec3 xb : body_points) {
    Vec3 x = xb;
    for (size_t k = 0; k + 1 < marks.size(); ++k) {
      const double a = marks[k], b = marks[k + 1];
      const double h = (b - a) / n_per_interval;
      for (int i = 0; i < n_per_interval; ++i) {
        const double t = a + i * h;
        const double t_end = std::nextafter(a + (i + 1) * h, a);
        const Vec3 k1 = velocity_at(sc, t, x);
        const Vec3 k2 = velocity_at(sc, t + 0.5 * h, x + (0.5 * h) * k1);
        const Vec3 k3 = velocity_at(sc, t + 0.5 * h, x + (0.5 * h) * k2);
        const Vec3 k4 = velocity_at(sc, t_end, x + h * k3);
        x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
      const Vec3 exact = apply(pose_at(sc, b), xb);
      const double scale = std::max(norm(exact), 0.1);
      const double rel = norm(x - exact) / scale;
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-9) << "t = " << b;
    }
  }
  std::printf("[ measured ] RK4 of velocity_at vs pose_at: max relative error %.3g\n", worst);
}

// velocity_at is the time derivative of pose_at (central difference inside each segment).
TEST(Schedule, VelocityIsTheDerivativeOfThePose) {
  const Schedule sc = make_schedule({
      Segment::ramp(0.0, 1.0, {0.1, 0.0, 0.0}, {0.0, 0.3, 0.0}),
      Segment::rotate(1.0, 2.0, {0.0, 1.0, 1.0}, {0.1, 0.0, 0.0}, 2.0),
      Segment::spin(2.0, 3.0, {1.0, 0.0, 0.0}, {0.0, 0.1, 0.0}, 3.0),
  });
  const Vec3 xb{0.2, -0.1, 0.3};
  for (double t : {0.3, 0.7, 1.2, 1.5, 1.9, 2.4}) {
    const double e = 1e-6;
    const Vec3 fd = (apply(pose_at(sc, t + e), xb) - apply(pose_at(sc, t - e), xb)) / (2.0 * e);
    const Vec3 v = velocity_at(sc, t, apply(pose_at(sc, t), xb));
    expect_vec_near(v, fd, 1e-8);
  }
}

}  // namespace
}  // namespace sg::motion
