#include "sandglass/motion/schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace sg::motion {

namespace {

bool finite(double a) {
  return std::isfinite(a);
}
bool finite(Vec3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

std::string interval(const Segment& s) {
  return fmt::format("[{}, {}] s", s.t_start, s.t_end);
}

const char* kind_name(SegmentKind k) {
  switch (k) {
    case SegmentKind::hold:
      return "hold";
    case SegmentKind::translate:
      return "translate";
    case SegmentKind::ramp:
      return "ramp";
    case SegmentKind::rotate:
      return "rotate";
    case SegmentKind::spin:
      return "spin";
  }
  return "unknown";
}

// Problem of one segment on its own, or an empty string.
std::string check_segment(const Segment& s) {
  if (!finite(s.t_start) || !finite(s.t_end)) return "t_start and t_end must be finite";
  if (s.t_start < 0.0) return "t_start must be >= 0 (the body frame is the wall at t = 0)";
  if (!(s.t_end > s.t_start)) return "t_end must be greater than t_start";
  if (s.frame != Frame::body && s.frame != Frame::world) return "unknown frame";
  switch (s.kind) {
    case SegmentKind::hold:
      return "";
    case SegmentKind::translate:
      return finite(s.velocity) ? "" : "translate: velocity must be finite";
    case SegmentKind::ramp:
      return finite(s.velocity) && finite(s.velocity_end)
                 ? ""
                 : "ramp: start and end velocities must be finite";
    case SegmentKind::rotate:
    case SegmentKind::spin: {
      const char* name = kind_name(s.kind);
      if (!finite(s.axis) || !finite(s.pivot)) {
        return fmt::format("{}: axis and pivot must be finite", name);
      }
      if (!(norm(s.axis) > 0.0)) return fmt::format("{}: axis must not be zero", name);
      if (s.kind == SegmentKind::rotate) {
        if (!finite(s.angle)) return "rotate: angle must be finite";
        if (s.profile != Profile::smootherstep && s.profile != Profile::cycloidal &&
            s.profile != Profile::smoothstep) {
          return "rotate: unknown profile";
        }
      } else if (!finite(s.angular_speed)) {
        return "spin: angular speed must be finite";
      }
      return "";
    }
  }
  return "unknown segment kind";
}

// Own world motion D of a piece after the time s in [0, T] since its start.
Pose increment(const Piece& p, double s) {
  const double T = p.t_end - p.t_start;
  switch (p.kind) {
    case SegmentKind::hold:
      return {};
    case SegmentKind::translate:
      return {Mat3{}, s * p.v0};
    case SegmentKind::ramp:
      // d(s) = v0 s + (v1 - v0) s^2 / (2 T)
      return {Mat3{}, s * p.v0 + (s * s / (2.0 * T)) * (p.v1 - p.v0)};
    case SegmentKind::rotate:
      // theta = angle h(s / T)
      return rotation_about(p.axis, p.pivot, p.angle * profile_value(p.profile, s / T));
    case SegmentKind::spin:
      return rotation_about(p.axis, p.pivot, p.angular_speed * s);
  }
  return {};
}

// Index of the last piece with t_start <= t, or -1.
int piece_index(const Schedule& sc, double t) {
  const auto it = std::upper_bound(sc.pieces.begin(), sc.pieces.end(), t,
                                   [](double tt, const Piece& p) { return tt < p.t_start; });
  return static_cast<int>(it - sc.pieces.begin()) - 1;
}

}  // namespace

Segment Segment::hold(double t_start, double t_end, Frame frame) {
  Segment s;
  s.kind = SegmentKind::hold;
  s.t_start = t_start;
  s.t_end = t_end;
  s.frame = frame;
  return s;
}

Segment Segment::translate(double t_start, double t_end, Vec3 velocity, Frame frame) {
  Segment s = hold(t_start, t_end, frame);
  s.kind = SegmentKind::translate;
  s.velocity = velocity;
  s.velocity_end = velocity;
  return s;
}

Segment Segment::ramp(double t_start, double t_end, Vec3 v0, Vec3 v1, Frame frame) {
  Segment s = hold(t_start, t_end, frame);
  s.kind = SegmentKind::ramp;
  s.velocity = v0;
  s.velocity_end = v1;
  return s;
}

Segment Segment::rotate(double t_start, double t_end, Vec3 axis, Vec3 pivot, double angle,
                        Profile profile, Frame frame) {
  Segment s = hold(t_start, t_end, frame);
  s.kind = SegmentKind::rotate;
  s.axis = axis;
  s.pivot = pivot;
  s.angle = angle;
  s.profile = profile;
  return s;
}

Segment Segment::spin(double t_start, double t_end, Vec3 axis, Vec3 pivot, double angular_speed,
                      Frame frame) {
  Segment s = hold(t_start, t_end, frame);
  s.kind = SegmentKind::spin;
  s.axis = axis;
  s.pivot = pivot;
  s.angular_speed = angular_speed;
  return s;
}

double profile_value(Profile profile, double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  switch (profile) {
    case Profile::smootherstep:
      return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    case Profile::cycloidal:
      return u - std::sin(2.0 * std::numbers::pi * u) / (2.0 * std::numbers::pi);
    case Profile::smoothstep:
      return u * u * (3.0 - 2.0 * u);
  }
  return 0.0;
}

double profile_rate(Profile profile, double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  switch (profile) {
    case Profile::smootherstep:
      return 30.0 * u * u * (1.0 - u) * (1.0 - u);
    case Profile::cycloidal:
      return 1.0 - std::cos(2.0 * std::numbers::pi * u);
    case Profile::smoothstep:
      return 6.0 * u * (1.0 - u);
  }
  return 0.0;
}

std::optional<SegmentError> validate_segments(const std::vector<Segment>& segments) {
  const int n = static_cast<int>(segments.size());
  for (int i = 0; i < n; ++i) {
    const std::string reason = check_segment(segments[i]);
    if (!reason.empty()) {
      return SegmentError{
          i, fmt::format("segment {} ({}): {}", i, kind_name(segments[i].kind), reason)};
    }
  }
  // in time order, each segment must start at or after the end of the one before
  std::vector<int> order(segments.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return segments[a].t_start < segments[b].t_start; });
  for (int k = 1; k < n; ++k) {
    const Segment& a = segments[order[k - 1]];
    const Segment& b = segments[order[k]];
    if (b.t_start < a.t_end) {
      return SegmentError{order[k], fmt::format("segment {} ({}, t = {}) overlaps segment {} "
                                                "({}, t = {})",
                                                order[k], kind_name(b.kind), interval(b),
                                                order[k - 1], kind_name(a.kind), interval(a))};
    }
  }
  return std::nullopt;
}

Schedule make_schedule(std::vector<Segment> segments) {
  if (auto err = validate_segments(segments)) throw std::invalid_argument(err->reason);
  std::stable_sort(segments.begin(), segments.end(),
                   [](const Segment& a, const Segment& b) { return a.t_start < b.t_start; });
  Schedule sc;
  sc.pieces.reserve(segments.size());
  Pose pose;  // identity at t = 0
  for (const Segment& s : segments) {
    Piece p;
    p.kind = s.kind;
    p.t_start = s.t_start;
    p.t_end = s.t_end;
    p.angle = s.angle;
    p.angular_speed = s.angular_speed;
    p.profile = s.profile;
    p.start = pose;
    const bool body = s.frame == Frame::body;
    // body: pivot_world = R_k pivot + T_k, directions R_k d; world: as given
    p.v0 = body ? apply_direction(pose, s.velocity) : s.velocity;
    p.v1 = body ? apply_direction(pose, s.velocity_end) : s.velocity_end;
    if (s.kind == SegmentKind::rotate || s.kind == SegmentKind::spin) {
      const Vec3 a = s.axis / norm(s.axis);
      p.axis = body ? apply_direction(pose, a) : a;
      p.axis = p.axis / norm(p.axis);  // keep unit length against rounding in R_k
      p.pivot = body ? apply(pose, s.pivot) : s.pivot;
    }
    p.end = compose(increment(p, p.t_end - p.t_start), p.start);
    pose = p.end;
    sc.pieces.push_back(p);
  }
  return sc;
}

Pose pose_at(const Schedule& schedule, double t) {
  const int k = piece_index(schedule, t);
  if (k < 0) return {};
  const Piece& p = schedule.pieces[k];
  if (t >= p.t_end) return p.end;
  return compose(increment(p, t - p.t_start), p.start);
}

Twist twist_at(const Schedule& schedule, double t) {
  const int k = piece_index(schedule, t);
  if (k < 0) return {};
  const Piece& p = schedule.pieces[k];
  if (t >= p.t_end) return {};
  const double T = p.t_end - p.t_start;
  const double u = (t - p.t_start) / T;
  switch (p.kind) {
    case SegmentKind::hold:
      return {};
    case SegmentKind::translate:
      return {p.v0, {}, {}};
    case SegmentKind::ramp:
      return {p.v0 + u * (p.v1 - p.v0), {}, {}};  // v0 + (v1 - v0) u
    case SegmentKind::rotate:
      // omega = angle h'(u) / T axis
      return {{}, (p.angle * profile_rate(p.profile, u) / T) * p.axis, p.pivot};
    case SegmentKind::spin:
      return {{}, p.angular_speed * p.axis, p.pivot};
  }
  return {};
}

Vec3 velocity_at(const Schedule& schedule, double t, Vec3 world_point) {
  return velocity_of(twist_at(schedule, t), world_point);
}

Vec3 angular_velocity_at(const Schedule& schedule, double t) {
  return twist_at(schedule, t).omega;
}

}  // namespace sg::motion
