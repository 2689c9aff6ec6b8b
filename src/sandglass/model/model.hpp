#pragma once
// Model: what a step reads and never writes (MuJoCo's mjModel): materials, the pair parameter
// table, walls, gravity, the time step. Built by run/load_case.cpp (the readers of io/) or by
// tests; between steps it changes only at set-up (the vector level) and when a phase starts
// (its walls' motion schedules), everything else a run changes is State.
#include <string>
#include <vector>

#include "sandglass/core/constants.hpp"
#include "sandglass/contact/contact_law.hpp"
#include "sandglass/core/simd.hpp"
#include "sandglass/core/vec3.hpp"
#include "sandglass/geometry/triangle_mesh.hpp"
#include "sandglass/model/periodic.hpp"
#include "sandglass/motion/rotating_frame.hpp"
#include "sandglass/motion/schedule.hpp"
#include "sandglass/wall/wall.hpp"

namespace sg {

struct Material {
  std::string name;
  double density = 0.0;         // kg/m^3
  double youngs_modulus = 0.0;  // Pa
  double poisson_ratio = 0.0;   // -
};

// Input of one interaction, before the pair parameters are resolved.
struct InteractionDef {
  int material_a = -1, material_b = -1;
  double restitution = 0.5;
  double static_friction = 0.0;
  double dynamic_friction = 0.0;
  contact::RollingModel rolling = contact::RollingModel::none;
  double rolling_coefficient = 0.0;
  double rolling_damping = 0.3;
  contact::AdhesionModel adhesion = contact::AdhesionModel::none;
  // the law's parameters as stated (contact/laws.hpp; the real bead's: see coarse_grain below)
  contact::AdhesionParams adhesion_params;
  double adhesion_distance = 0.0;
  bool adhesion_gravity_earth = false;  // false: |gravity| of the case; true: 9.80665 m/s^2
  // coarse graining of the adhesion (adhesion.coarse_grain, .coarse_grain_rule): the block
  // states the real bead's adhesion; beads k times larger get it scaled by the rule, term by
  // term (each law's coarse_grain, contact/adhesion.hpp: a force proportional to the bead mass
  // grows as k^3 by itself, so the bond rule keeps it and the stress rule takes 1 / k; a force
  // in newtons is multiplied by k^3 or k^2)
  double adhesion_coarse_grain = 1.0;
  bool adhesion_stress_rule = false;  // false: bond (F ~ k^3, Bond number kept); true: stress
                                      // (F ~ k^2, cohesive stress F / d^2 kept)
};


struct Model {
  std::vector<Material> materials;
  std::vector<contact::PairParams> pairs;  // n_materials^2, symmetric
  std::vector<char> has_pair;              // n_materials^2
  std::vector<Wall> walls;
  std::vector<geometry::TriangleMesh> meshes;  // of the mesh walls, t = 0 coordinates
  Vec3 gravity;
  double dt = 0.0;            // s
  double impact_speed = 0.0;  // time.impact_speed (m/s); 0: not stated
  double contact_time = 0.0;  // shortest Hertz pair contact time at impact_speed (s); 0: none
  double t_end = 0.0;         // s
  double skin = 0.0;          // Verlet skin (m)
  // neighbor.sort: reorder the particles along a space-filling curve every kSortEvery-th rebuild
  // (neighbor/neighbor_list.hpp), so that neighbours sit together in memory
  bool sort_particles = true;
  double max_adhesion_distance = 0.0;  // largest delta_adh of any pair (m)
  double max_overlap_fraction = 0.1;   // guard: overlap / smaller radius
  double max_speed = 100.0;            // guard: m/s; beyond it energy grew without a source
  bool has_domain = false;
  bool remove_outside_domain = false;  // false: leaving the domain stops the run
  Vec3 domain_min, domain_max;
  // periodic axes of the domain (model/periodic.hpp); set with set_periodic after the domain
  PeriodicBox periodic;
  // centrifuge: the simulation runs in a frame rotating about an axis (motion/rotating_frame.hpp)
  bool track_energy = true;  // keep State::energy (energy.csv); costs one pass over the contacts
  bool has_frame = false;
  motion::RotatingFrame frame;
  // the vector level of the batch kernels (core/simd.hpp): the widest this CPU has, or what
  // SANDGLASS_SIMD asks for (run/simulation.cpp); every level gives the same bits
  VectorLevel simd = widest_vector_level(available_vector_levels());

  int n_materials() const { return static_cast<int>(materials.size()); }
  const contact::PairParams& pair(int a, int b) const { return pairs[a * n_materials() + b]; }
  bool has_interaction(int a, int b) const { return has_pair[a * n_materials() + b] != 0; }
};

// Fill model.pairs from the interaction list (effective moduli, damping from restitution, g of
// the adhesion model), and max_adhesion_distance. Materials and gravity must be set first.
void resolve_interactions(Model& model, const std::vector<InteractionDef>& interactions);

// Make the given axes of the domain periodic (has_domain must be set): period domain_max -
// domain_min. All false: no periodic axis.
void set_periodic(Model& model, bool x, bool y, bool z);

// Rayleigh time pi R sqrt(rho/G)/(0.1631 nu + 0.8766) of a sphere (s).
double rayleigh_time(const Material& m, double radius);

}  // namespace sg
