#include "sandglass/model/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sandglass/core/sphere.hpp"

namespace sg {

TimeScales time_scales(const Model& model, const Particles& p, double impact_speed) {
  TimeScales s;
  for (size_t q = 0; q < p.size(); ++q)
    s.rayleigh = std::min(s.rayleigh, rayleigh_time(model.materials[p.material[q]], p.radius[q]));
  if (!(impact_speed > 0.0)) return s;
  std::vector<double> r_min(model.materials.size(), 0.0);
  for (size_t q = 0; q < p.size(); ++q)
    if (r_min[p.material[q]] == 0.0 || p.radius[q] < r_min[p.material[q]])
      r_min[p.material[q]] = p.radius[q];
  for (size_t a = 0; a < r_min.size(); ++a)
    for (size_t b = 0; b < r_min.size(); ++b) {
      if (r_min[a] == 0.0 || r_min[b] == 0.0) continue;
      const Material& ma = model.materials[a];
      const Material& mb = model.materials[b];
      const double m_a = sphere_mass(ma.density, r_min[a]);
      const double m_b = sphere_mass(mb.density, r_min[b]);
      s.contact = std::min(
          s.contact,
          contact::hertz_contact_time(model.pair(static_cast<int>(a), static_cast<int>(b)).E_star,
                                      r_min[a] * r_min[b] / (r_min[a] + r_min[b]),
                                      m_a * m_b / (m_a + m_b), impact_speed));
    }
  return s;
}

double time_step(StepRule rule, double value, const TimeScales& s) {
  switch (rule) {
    case StepRule::rayleigh_fraction:
      return value * s.rayleigh;
    case StepRule::steps_per_contact:
      return s.contact / value;
    case StepRule::given:
      break;
  }
  return value;
}

}  // namespace sg
