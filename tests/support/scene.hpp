#pragma once
// Small helpers to build a Model + State in code for tests and benchmarks.
#include <algorithm>
#include <vector>

#include "sandglass/integrate/step.hpp"
#include "sandglass/model/model.hpp"
#include "sandglass/neighbor/neighbor_list.hpp"
#include "sandglass/state/state.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg::test {

// Alumina of Table 1 of the reference paper.
inline Material alumina() { return {"alumina", 3827.0, 2.0e7, 0.3}; }

// One simulation: model, state, workspace. Set the model, add particles, call init(), then run().
struct Sim {
  Model model;
  State state;
  Workspace ws;

  // materials, interactions and gravity; dt = rayleigh_fraction * T_R of the smallest particle
  // unless dt_override > 0 (set after particles are added, at init()).
  double rayleigh_fraction = 0.2;
  double dt_override = 0.0;

  int add_material(const Material& m) {
    model.materials.push_back(m);
    return model.n_materials() - 1;
  }
  void set_interactions(const std::vector<InteractionDef>& defs) {
    resolve_interactions(model, defs);
  }
  int add_particle(int mat, double r, Vec3 x, Vec3 v = {}, Vec3 w = {}) {
    state.particles.add(mat, r, model.materials[mat].density, x, v, w);
    return static_cast<int>(state.particles.size()) - 1;
  }
  // A plane wall; a non-zero velocity makes it translate steadily from t = 0 on.
  int add_plane(int mat, Vec3 point, Vec3 normal, Vec3 velocity = {}) {
    Wall w{mat, point, normal / norm(normal), {}};
    if (norm(velocity) > 0.0)
      w.motion = motion::make_schedule(
          {motion::Segment::translate(0.0, 1e9, velocity, motion::Frame::world)});
    model.walls.push_back(w);
    return static_cast<int>(model.walls.size()) - 1;
  }
  double min_rayleigh_time() const {
    double t = 1e300;
    const Particles& p = state.particles;
    for (size_t q = 0; q < p.size(); ++q)
      t = std::min(t, rayleigh_time(model.materials[p.material[q]], p.radius[q]));
    return t;
  }
  void init() {
    model.dt = dt_override > 0.0 ? dt_override : rayleigh_fraction * min_rayleigh_time();
    double r_max = 0.0;
    for (double r : state.particles.radius) r_max = std::max(r_max, r);
    if (model.skin <= 0.0) model.skin = 0.4 * r_max;
    initialize(model, state, ws);
  }
  void run(int64_t n_steps) {
    for (int64_t s = 0; s < n_steps; ++s) step(model, state, ws);
  }
};

// Interaction with the given restitution and friction; other settings at their defaults.
inline InteractionDef interaction(int a, int b, double e, double mu_s = 0.0, double mu_d = -1.0) {
  InteractionDef d;
  d.material_a = a;
  d.material_b = b;
  d.restitution = e;
  d.static_friction = mu_s;
  d.dynamic_friction = mu_d < 0.0 ? mu_s : mu_d;
  return d;
}

// Restitution 0.5, friction 0.5, Type C rolling resistance mu_r = 0.1 and constant adhesion
// f = 0.5 within 10 um, between material mat and itself: every contact history in play.
inline InteractionDef sticky_rolling(int mat) {
  InteractionDef d = interaction(mat, mat, 0.5, 0.5);
  d.rolling = contact::RollingModel::type_c;
  d.rolling_coefficient = 0.1;
  d.adhesion = contact::AdhesionModel::constant;
  d.adhesion_params.f_adh = 0.5;
  d.adhesion_distance = 1e-5;
  return d;
}

}  // namespace sg::test
