#pragma once
// Prescribed rigid motion of a wall: a piecewise schedule of segments in time. Typed motions
// (never expression strings), each with a closed-form pose, so pose_at is exact and
// velocity_at is its time derivative.
//
// Segment kinds, with s = t - t_start, T = t_end - t_start, u = s / T in [0, 1]:
//   hold       x' = 0
//   translate  v(t) = v                                  displacement d(s) = v s
//   ramp       v(t) = v0 + (v1 - v0) u                   d(s) = v0 s + (v1 - v0) s^2 / (2 T)
//   rotate     theta(t) = angle h(u), omega(t) = angle h'(u) / T axis about `pivot`, with a
//              profile h(0) = 0, h(1) = 1, h'(0) = h'(1) = 0:
//                smootherstep (C2, default)  h = 10u^3 - 15u^4 + 6u^5,  h' = 30u^2 (1-u)^2,
//                                            peak h'(1/2) = 15/8
//                cycloidal (C2)              h = u - sin(2 pi u) / (2 pi), h' = 1 - cos(2 pi u),
//                                            peak h'(1/2) = 2
//                smoothstep (C1)             h = 3u^2 - 2u^3,           h' = 6u (1-u),
//                                            peak h'(1/2) = 3/2
//   spin       theta(t) = omega s, constant angular velocity omega axis about `pivot`
// Within a segment the wall's material point at world x moves with
//   v(x, t) = v_lin(t) + omega(t) x (x - pivot)
// (v_lin = 0 for rotate and spin, omega = 0 for translate and ramp).
//
// Composition. The pose P(t) maps body coordinates (the wall's coordinates at t = 0) to world.
// P = identity until the first segment; in segment k, P(t) = D_k(s) o P_k, with P_k the pose at
// t_start of segment k (the end pose of all earlier segments) and D_k the segment's own world
// motion: translation by d(s), or the rotation x -> p + R(axis, theta) (x - p). Gaps between
// segments, and all time after the last one, are holds.
//
// Frames of a segment's vectors (`Segment::frame`):
//   body (default): pivot is a point of the wall, in the wall's coordinates at t = 0; axis and
//     velocities are directions fixed to the wall. They are carried to world by P_k, the pose at
//     the segment start (pivot_world = R_k pivot + T_k, axis_world = R_k axis,
//     v_world = R_k v), so earlier translations and rotations move the pivot with the wall.
//   world: pivot, axis and velocities are world quantities, unaffected by earlier segments.
// Before any rotation the two agree on directions; the pivots differ by the earlier translation.
//
// Time convention: segment k governs t in [t_start, t_end) (right-continuous velocities; the
// pose is continuous everywhere). Segments must start at t >= 0.
//
// Errors: validate_segments returns the first problem (segment index and reason) or nothing;
// the case-file reader wraps it into InputError with the file, line and key of that segment.
// make_schedule throws std::invalid_argument with the same reason when given invalid segments
// (a programming error: validate first).
#include <optional>
#include <string>
#include <vector>

#include "sandglass/core/hd.hpp"
#include "sandglass/core/vec3.hpp"
#include "sandglass/motion/pose.hpp"

namespace sg::motion {

enum class SegmentKind : int { hold = 0, translate = 1, ramp = 2, rotate = 3, spin = 4 };
enum class Frame : int { body = 0, world = 1 };
enum class Profile : int { smootherstep = 0, cycloidal = 1, smoothstep = 2 };

struct Segment {
  SegmentKind kind = SegmentKind::hold;
  double t_start = 0.0;  // s
  double t_end = 0.0;    // s
  Frame frame = Frame::body;
  Vec3 velocity;               // translate: v; ramp: v0 at t_start (m/s)
  Vec3 velocity_end;           // ramp: v1 at t_end (m/s)
  Vec3 axis;                   // rotate, spin: direction of the axis, any non-zero length
  Vec3 pivot;                  // rotate, spin: a point on the axis (m)
  double angle = 0.0;          // rotate: total angle (rad), right hand about axis
  double angular_speed = 0.0;  // spin: omega (rad/s), right hand about axis
  Profile profile = Profile::smootherstep;  // rotate

  static Segment hold(double t_start, double t_end, Frame frame = Frame::body);
  static Segment translate(double t_start, double t_end, Vec3 velocity, Frame frame = Frame::body);
  static Segment ramp(double t_start, double t_end, Vec3 v0, Vec3 v1, Frame frame = Frame::body);
  static Segment rotate(double t_start, double t_end, Vec3 axis, Vec3 pivot, double angle,
                        Profile profile = Profile::smootherstep, Frame frame = Frame::body);
  static Segment spin(double t_start, double t_end, Vec3 axis, Vec3 pivot, double angular_speed,
                      Frame frame = Frame::body);
};

struct SegmentError {
  int segment = -1;  // index into the list given to validate_segments
  std::string reason;
};

// A segment resolved to world: unit axis, world pivot and velocities, start and end poses.
struct Piece {
  SegmentKind kind = SegmentKind::hold;
  double t_start = 0.0, t_end = 0.0;
  Vec3 v0, v1;                 // world velocities (translate: v0 = v1)
  Vec3 axis;                   // world, unit
  Vec3 pivot;                  // world, fixed during the piece
  double angle = 0.0;          // rotate
  double angular_speed = 0.0;  // spin
  Profile profile = Profile::smootherstep;
  Pose start;  // P(t_start)
  Pose end;    // P(t_end)
};

// Pieces sorted by t_start, not overlapping. An empty schedule holds the wall at rest.
struct Schedule {
  std::vector<Piece> pieces;
};

// Velocity field of the wall at one time: v(x) = velocity + omega x (x - pivot).
struct Twist {
  Vec3 velocity;  // m/s
  Vec3 omega;     // rad/s
  Vec3 pivot;     // m
};

// First problem of the list: t_start < 0, t_end <= t_start, non-finite values, zero axis,
// overlapping segments (in time order, touching is allowed). nullopt when valid.
std::optional<SegmentError> validate_segments(const std::vector<Segment>& segments);

// Sorts by t_start and resolves every segment to world. Throws std::invalid_argument when
// validate_segments finds a problem.
Schedule make_schedule(std::vector<Segment> segments);

// Profile h(u) and its derivative dh/du, for u in [0, 1] (clamped outside).
double profile_value(Profile profile, double u);
double profile_rate(Profile profile, double u);

// Pose at time t: body coordinates (the wall at t = 0) -> world.
Pose pose_at(const Schedule& schedule, double t);

// Velocity field at t: the wall's material point at world x moves with
// twist.velocity + twist.omega x (x - twist.pivot).
Twist twist_at(const Schedule& schedule, double t);

// Velocity of the wall's material point currently at world_point (m/s).
Vec3 velocity_at(const Schedule& schedule, double t, Vec3 world_point);

// Angular velocity of the wall in world coordinates (rad/s).
Vec3 angular_velocity_at(const Schedule& schedule, double t);

// Velocity of the point at world x for a twist.
SG_HD inline Vec3 velocity_of(const Twist& tw, Vec3 x) {
  return tw.velocity + cross(tw.omega, x - tw.pivot);
}

}  // namespace sg::motion
