#include "sandglass/wall/servo.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sg {

// Servo walls: move along the normal towards the target force (explicit, once a step).
void update_servos(const Model& model, State& state, const Workspace& ws) {
  const size_t n_w = model.walls.size();
  bool any = false;
  for (const Wall& w : model.walls) any = any || w.has_servo;
  if (!any) return;
  std::vector<double> push(n_w, 0.0);       // the particles' push on each wall along -normal (N)
  std::vector<double> stiffness(n_w, 0.0);  // summed S_n of its contacts (N/m)
  const Contacts& cs = state.contacts;
  const Particles& p = state.particles;
  for (size_t k = 0; k < cs.size(); ++k)
    if (cs.j[k] < 0) {
      const int w = -(cs.j[k] + 1);
      push[w] += dot(ws.kept_force[ws.slot[k]], ws.walls_now[w].normal);
      if (cs.delta[k] > 0.0)
        stiffness[w] += 2.0 * model.pair(p.material[cs.i[k]], model.walls[w].material).E_star *
                        std::sqrt(p.radius[cs.i[k]] * cs.delta[k]);
    }
  for (size_t w = 0; w < n_w; ++w) {
    const Wall& wall = model.walls[w];
    if (!wall.has_servo) continue;
    const double gain = wall.servo_gain > 0.0 ? wall.servo_gain
                        : stiffness[w] > 0.0  ? wall.servo_relaxation / (model.dt * stiffness[w])
                                              : 1e300;  // no contact yet: approach at max_speed
    double rate = gain * (wall.servo_force - push[w]);
    rate = std::clamp(rate, -wall.servo_max_speed, wall.servo_max_speed);
    state.wall_offset_rate[w] = rate;
    state.wall_offset[w] += rate * model.dt;
  }
}

}  // namespace sg
