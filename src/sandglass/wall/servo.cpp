#include "sandglass/wall/servo.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sg {

namespace {

// What the adhesion law sees of touching contact k of particle i with plane wall w (at the
// contact's g: integrate/step.cpp adhesion_g; R* = R, m = m_i against a plane).
contact::AdhesionInput adhesion_input(const Model& model, const State& state, const Workspace& ws,
                                      const contact::PairParams& pp, int i, int w, double delta) {
  const Particles& p = state.particles;
  double g = pp.g_adh;
  if (pp.g_adh_local) {
    const Vec3 g_lab = model.has_frame
                           ? motion::gravity_in_frame(model.frame, state.time, model.gravity)
                           : model.gravity;
    const Vec3 x_c = p.x[i] - (p.radius[i] - 0.5 * delta) * ws.walls_now[w].normal;
    g = motion::artificial_gravity_magnitude(model.frame, state.time, x_c, g_lab);
  }
  return {delta, pp.delta_adh, g, p.mass[i], p.radius[i], pp.E_star};
}

}  // namespace

// Servo walls: move along the normal towards the target force (explicit, once a step).
void update_servos(const Model& model, State& state, const Workspace& ws) {
  const size_t n_w = model.walls.size();
  bool any = false;
  for (const Wall& w : model.walls) any = any || w.has_servo;
  if (!any) return;
  std::vector<double> push(n_w, 0.0);       // the particles' push on each wall along -normal (N)
  std::vector<double> stiffness(n_w, 0.0);  // summed S_n - dF_adh/d delta of its contacts (N/m)
  std::vector<double> damping(n_w, 0.0);    // summed dashpot force F_c - F_e of its contacts (N)
  const Contacts& cs = state.contacts;
  const Particles& p = state.particles;
  for (size_t k = 0; k < cs.size(); ++k)
    if (cs.j[k] < 0) {
      const int w = -(cs.j[k] + 1), i = cs.i[k];
      push[w] += dot(ws.kept_force[ws.slot[k]], ws.walls_now[w].normal);
      if (cs.delta[k] > 0.0 && model.walls[w].has_servo) {
        // (a servo wall is a plane: R* = R, the contact normal is the wall's)
        const contact::PairParams& pp = model.pair(p.material[i], model.walls[w].material);
        const double delta = cs.delta[k], a = std::sqrt(p.radius[i] * delta);
        // the normal force F_e + F_d - F_adh: Hertz stiffness less the adhesion law's, and the
        // dashpot's part of the force (contact/laws.hpp: the law's force and stiffness)
        double F_adh = 0.0, S_adh = 0.0;
        if (pp.adhesion != contact::AdhesionModel::none) {
          const contact::AdhesionInput in = adhesion_input(model, state, ws, pp, i, w, delta);
          F_adh = contact::adhesion_force(pp.adhesion, pp, in, cs.history[k]);
          S_adh = contact::adhesion_stiffness(pp.adhesion, pp, in, cs.history[k]);
        }
        stiffness[w] += 2.0 * pp.E_star * a - S_adh;
        const double F_e = (4.0 / 3.0) * pp.E_star * a * delta;
        damping[w] += cs.F_normal[k] + F_adh - F_e;
      }
    }
  for (size_t w = 0; w < n_w; ++w) {
    const Wall& wall = model.walls[w];
    if (!wall.has_servo) continue;
    const double gain = wall.servo_gain > 0.0 ? wall.servo_gain
                        : stiffness[w] > 0.0  ? wall.servo_relaxation / (model.dt * stiffness[w])
                                              : 1e300;  // no contact yet: approach at max_speed
    double rate = gain * (wall.servo_force - push[w]);
    rate = std::clamp(rate, -wall.servo_max_speed, wall.servo_max_speed);
    // energy.csv: the wall moves at this rate until the next force pass, so the trapezoid over
    // the coming step must take this pass's powers at the new rate too (the pass computed them
    // at the old one): the wall's power F.v_wall by push dr, and the dashpots' dissipative power
    // (F_e - F_c) v_n, with v_n the normal relative velocity (lower by dr), by (F_c - F_e) dr.
    // Left at the old rate, each change dr would cost dt/2 (F_e - F_adh) dr: a first-order error
    // (tests/physics/energy_ledger_test.cpp).
    if (model.track_energy) {
      const double dr = rate - state.wall_offset_rate[w];
      state.energy.power_ext += push[w] * dr;
      state.energy.power += damping[w] * dr;
    }
    state.wall_offset_rate[w] = rate;
    state.wall_offset[w] += rate * model.dt;
  }
}

}  // namespace sg
