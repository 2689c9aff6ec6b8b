#include "sandglass/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sandglass/contact/effective.hpp"
#include "sandglass/model/restitution.hpp"

namespace sg {

void set_periodic(Model& model, bool x, bool y, bool z) {
  PeriodicBox b;
  b.axis[0] = x, b.axis[1] = y, b.axis[2] = z;
  b.any = x || y || z;
  b.lo = model.domain_min;
  b.hi = model.domain_max;
  const Vec3 L = model.domain_max - model.domain_min;
  b.L = {x ? L.x : 0.0, y ? L.y : 0.0, z ? L.z : 0.0};
  b.inv_L = {x ? 1.0 / L.x : 0.0, y ? 1.0 / L.y : 0.0, z ? 1.0 / L.z : 0.0};
  model.periodic = b;
}

void resolve_interactions(Model& model, const std::vector<InteractionDef>& interactions) {
  const int n = model.n_materials();
  model.pairs.assign(static_cast<size_t>(n * n), contact::PairParams{});
  model.has_pair.assign(static_cast<size_t>(n * n), 0);
  model.max_adhesion_distance = 0.0;
  for (const InteractionDef& d : interactions) {
    const Material& a = model.materials[d.material_a];
    const Material& b = model.materials[d.material_b];
    contact::PairParams p;
    p.E_star = contact::effective_youngs(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus,
                                         b.poisson_ratio);
    p.G_star = contact::effective_shear(a.youngs_modulus, a.poisson_ratio, b.youngs_modulus,
                                        b.poisson_ratio);
    p.restitution = d.restitution;
    p.gamma_n = normal_damping_for_restitution(d.restitution);
    p.gamma_t = tangential_damping_for_restitution(d.restitution);
    p.mu_s = d.static_friction;
    p.mu_d = d.dynamic_friction;
    p.rolling = d.rolling;
    p.mu_r = d.rolling_coefficient;
    p.eta_r = d.rolling_damping;
    p.adhesion = d.adhesion;
    static_cast<contact::AdhesionParams&>(p) = d.adhesion_params;
    // the stated (real-bead) adhesion, scaled term by term to the coarse beads (each law's
    // coarse_grain, contact/adhesion.hpp)
    contact::coarse_grain_adhesion(p, d.adhesion_coarse_grain, d.adhesion_stress_rule);
    p.delta_adh = d.adhesion == contact::AdhesionModel::none ? 0.0 : d.adhesion_distance;
    p.g_adh = d.adhesion_gravity_earth ? kG0 : norm(model.gravity);
    // in a centrifuge, `case` means the local centrifugal plus lab gravity at the contact
    p.g_adh_local = !d.adhesion_gravity_earth && model.has_frame ? 1 : 0;
    model.pairs[d.material_a * n + d.material_b] = p;
    model.pairs[d.material_b * n + d.material_a] = p;
    model.has_pair[d.material_a * n + d.material_b] = 1;
    model.has_pair[d.material_b * n + d.material_a] = 1;
    model.max_adhesion_distance = std::max(model.max_adhesion_distance, p.delta_adh);
  }
}

double rayleigh_time(const Material& m, double radius) {
  const double G = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(m.density / G) / (0.1631 * m.poisson_ratio + 0.8766);
}

}  // namespace sg
