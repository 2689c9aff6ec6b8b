#include "sandglass/wall/wall.hpp"

#include <fmt/format.h>

namespace sg {

WallFrame wall_frame(const Wall& w, double t, double offset, double rate) {
  WallFrame f{w.point, w.normal, {}, {}};
  if (!w.motion.pieces.empty()) {
    const motion::Pose pose = motion::pose_at(w.motion, t);
    f = {motion::apply(pose, w.point), motion::apply_direction(pose, w.normal),
         motion::twist_at(w.motion, t), pose};
  }
  f.point += offset * f.normal;
  f.twist.velocity += rate * f.normal;
  return f;
}

std::string add_phase_segments(Wall& w, int phase, double start, std::optional<double> length) {
  bool any = false;
  std::vector<motion::Segment> all = w.segments;
  for (const Wall::PhaseSegment& ps : w.phase_segments) {
    if (ps.phase != phase) continue;
    motion::Segment g = ps.segment;
    if (!ps.has_end && !length)
      return fmt::format("motion[{}]: the phase has no known length; give the segment an end",
                         ps.index);
    g.t_end = start + (ps.has_end ? g.t_end : *length);
    g.t_start = start + g.t_start;
    if (!(g.t_end > g.t_start))
      return fmt::format(
          "motion[{}]: ends at t = {} s, not after its start t = {} s (the phase "
          "started at t = {} s)",
          ps.index, g.t_end, g.t_start, start);
    all.push_back(g);
    any = true;
  }
  if (!any) return "";
  if (const auto err = motion::validate_segments(all)) return "motion: " + err->reason;
  w.segments = std::move(all);
  w.motion = motion::make_schedule(w.segments);
  return "";
}

}  // namespace sg
