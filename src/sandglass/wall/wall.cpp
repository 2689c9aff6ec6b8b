#include "sandglass/wall/wall.hpp"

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

}  // namespace sg
