#pragma once
// The one step function: velocity Verlet for translation and rotation of spheres.
//   v(n+1/2) = v(n) + dt/2 a(n);  x(n+1) = x(n) + dt v(n+1/2)
//   forces at x(n+1): springs move by the step velocity v(n+1/2); dashpots see the predicted
//   velocity v(n+1/2) + dt/2 a(n), which is second-order consistent where v(n+1/2) alone is
//   first order. Measured (tests/physics/restitution_test.cpp): |e - e_input| <= 0.0024 at 50
//   steps per contact for e in [0.1, 0.98]; up to 0.01 at 12-20 steps per contact, which is what
//   the default 0.2 Rayleigh-time step gives for alumina at 0.5-1 m/s impacts.
//   v(n+1) = v(n+1/2) + dt/2 a(n+1)
// Two force passes: per contact into contact arrays, then per particle in a fixed order, so the
// result does not depend on the thread count.
#include <string>

#include "sandglass/model/model.hpp"
#include "sandglass/state/state.hpp"
#include "sandglass/state/workspace.hpp"

namespace sg {

// Effective radius of a sphere of radius R against a wall whose normal curvature across the
// contact is kappa (1/m; > 0 convex, < 0 concave, 0 flat) and 0 along it (analytic cylinders and
// cones: geometry/frustum.hpp): the two relative radii are R' = R and 1/R'' = 1/R + kappa, and
// the Hertz contact, elliptical, is taken as circular with Johnson's equivalent radius
// R* = sqrt(R' R'') (Contact Mechanics, 1985, sec. 4.2). Inside a cylinder of radius R_w:
// R* = R sqrt(R_w / (R_w - R)); outside: R sqrt(R_w / (R_w + R)). Planes and mesh triangles are
// flat (R* = R): a mesh's curvature lies in its creases, not in its facets.
double wall_R_star(double R, double kappa);

// Build the neighbour list and the forces of the initial state (springs do not move).
void initialize(const Model& model, State& state, Workspace& ws);
// After positions were changed from outside the step (the Python module's set_positions): the
// neighbour list rebuilt (contact histories carried) and the forces evaluated again with the
// springs held, as initialize() does, the energy ledger's reference left as it is.
void reevaluate(const Model& model, State& state, Workspace& ws);

// The largest overlap of the initial state (overlap / smaller radius) and the pair it is in;
// initializes the forces like initialize() but does not throw.
struct OverlapReport {
  double ratio = 0.0;
  bool is_wall = false;
  std::string pair;  // "particles 2 and 3" or "particle 1 and wall 0" (case-file ids)
};
OverlapReport start_overlap(const Model& model, State& state, Workspace& ws);

// Acceleration of a free particle at x moving at v at time t: gravity (turned with a rotating
// frame) plus the frame's fictitious accelerations, as the force pass adds them.
Vec3 body_acceleration(const Model& model, double t, Vec3 x, Vec3 v);

// Advance by model.dt. Throws RunError with a diagnosis when the state goes bad.
void step(const Model& model, State& state, Workspace& ws);

// Total load of the particles on each wall: force, and torque about the wall's current
// reference point (Wall::point carried by its motion).
struct WallLoad {
  Vec3 force;   // N
  Vec3 torque;  // N m
};
std::vector<WallLoad> wall_loads(const Model& model, const State& state, const Workspace& ws);

struct Energies {
  double kinetic = 0.0;    // translational + rotational (J)
  double potential = 0.0;  // -m g.x with the model's gravity (J)
  double elastic = 0.0;    // Hertz energy of the contacts (J)
  double spring = 0.0;     // tangential and rolling springs, S_t |xi|^2/2 + |M_k|^2/(2 k_r) (J)
  double adhesion = 0.0;   // potential of the adhesion laws (contact/laws.hpp) (J, <= 0)
  double stored() const { return elastic + spring + adhesion; }
  double total() const { return kinetic + potential + stored(); }
};
Energies energies(const Model& model, const State& state);

// The energy balance of energy.csv at the current state (J):
//   kinetic + gravitational + elastic + dissipated - external_work - (its value at t = 0),
// elastic = Energies::stored(); dissipated and external work from State::energy. Closes to the
// integrator's error, O(dt^2) (tests/physics/energy_balance_test.cpp).
double energy_balance(const Model& model, const State& state);

}  // namespace sg
