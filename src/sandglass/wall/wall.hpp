#pragma once
// The wall concept, one home: the wall record (plane, analytic frustum or triangle mesh), its pose
// and velocity field at a time (prescribed motion plus the servo's offset), and the servo
// (wall/servo.hpp). Walls enter the one contact path as j = -(wall + 1).
#include <optional>
#include <string>
#include <vector>

#include "sandglass/core/vec3.hpp"
#include "sandglass/motion/schedule.hpp"

namespace sg {

// A wall: an infinite plane (the solid is behind the normal; point and normal are its pose at
// t = 0), or, when mesh >= 0, the triangle mesh Model::meshes[mesh] in its t = 0 coordinates,
// acting on both sides. A prescribed motion schedule (motion/schedule.hpp) moves it rigidly.
struct Wall {
  int material = -1;
  Vec3 point;
  Vec3 normal;              // unit
  motion::Schedule motion;  // no pieces: the wall stays put
  // servo: on top of its motion the wall moves along its normal to hold a target normal force,
  //   velocity = clamp(gain (F_target - F), +-max_speed),  F = the particles' push on the wall,
  // gain = servo_gain if set (m/(s N)), else relaxation / (dt K) with K the summed Hertz
  // stiffness S_n of the wall's contacts: the wall then corrects that fraction of the force error
  // a step, which stays stable whatever the stiffness (a fixed gain with gain K dt > 1 chatters).
  bool has_servo = false;
  double servo_force = 0.0;        // target (N)
  double servo_gain = 0.0;         // m/(s N); 0: from relaxation
  double servo_relaxation = 0.02;  // fraction of the force error corrected per step
  double servo_max_speed = 0.0;    // m/s
  int mesh = -1;                   // >= 0: a mesh wall
  // analytic frustum (geometry/frustum.hpp): point is the axis base, normal the axis direction
  bool is_frustum = false;
  double r0 = 0.0, z0 = 0.0, r1 = 0.0, z1 = 0.0;  // m
  // motion measured from the start of a phase (`phase:` in a motion segment): its times are
  // relative to the phase's start until the run resolves them (add_phase_segments), then the
  // segment joins `segments`, the absolute list `motion` is built from
  struct PhaseSegment {
    int phase = -1;
    int index = 0;         // position in the case file's motion list
    bool has_end = false;  // false: ends with the phase (known length)
    motion::Segment segment;
  };
  std::vector<motion::Segment> segments{};
  std::vector<PhaseSegment> phase_segments{};
  bool is_moving() const { return !motion.pieces.empty() || has_servo || !phase_segments.empty(); }
};

// Phase `phase` started at `start` (s), with `length` when known: its segments get absolute
// times, join w.segments, and w.motion is rebuilt. Returns the problem (a segment with no end
// left, one overlapping another) or an empty string.
std::string add_phase_segments(Wall& w, int phase, double start, std::optional<double> length);

// A wall's pose and velocity field at one time.
struct WallFrame {
  Vec3 point, normal;
  motion::Twist twist;  // velocity of the wall's material at x: velocity_of(twist, x)
  motion::Pose pose;    // t = 0 coordinates -> world (meshes)
};
// Pose at time t: the prescribed motion, then `offset` (m) along the normal moving at `rate`
// (m/s), the servo's part (State::wall_offset).
WallFrame wall_frame(const Wall& w, double t, double offset = 0.0, double rate = 0.0);

}  // namespace sg
