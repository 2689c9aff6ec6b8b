#include "sandglass/scenario/shear_analysis.hpp"

#include <numbers>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sg::scenario {

std::vector<ShearSample> shear_curve(const std::vector<ShearBoxRecord>& records,
                                     const ShearBoxConstants& k) {
  std::vector<ShearSample> out;
  const ShearBoxRecord* first = nullptr;
  for (const ShearBoxRecord& r : records) {
    if (r.time < k.shear_start_time - 1e-12) continue;
    if (!first) first = &r;
    ShearSample s;
    s.time = r.time;
    s.displacement = r.upper_x - first->upper_x;
    s.shear_stress = -(r.upper_fx + r.lid_fx) / k.area;
    s.normal_stress = (r.lid_fz + r.upper_fz + k.upper_weight) / k.area;
    s.vertical_displacement = r.lid_z - first->lid_z;
    const double h = r.lid_z - k.floor_z;
    s.packing_fraction = h > 0.0 ? k.particle_volume / (k.area * h) : 0.0;
    out.push_back(s);
  }
  return out;
}

ShearStrength shear_strength(const std::vector<ShearSample>& c, double smoothing,
                             double residual_fraction) {
  const size_t n = c.size();
  if (n < 3) throw std::invalid_argument("a shear curve needs at least 3 samples");
  ShearStrength s;
  // peak of the centred moving average (window in displacement, [u - w/2, u + w/2])
  size_t lo = 0, hi = 0;  // samples [lo, hi) in the window
  double sum_t = 0.0, sum_s = 0.0;
  s.peak = -1e300;
  for (size_t q = 0; q < n; ++q) {
    const double u = c[q].displacement;
    while (hi < n && c[hi].displacement <= u + 0.5 * smoothing + 1e-15) {
      sum_t += c[hi].shear_stress;
      sum_s += c[hi].normal_stress;
      ++hi;
    }
    while (c[lo].displacement < u - 0.5 * smoothing - 1e-15) {
      sum_t -= c[lo].shear_stress;
      sum_s -= c[lo].normal_stress;
      ++lo;
    }
    const double m = static_cast<double>(hi - lo);
    if (sum_t / m > s.peak) {
      s.peak = sum_t / m;
      s.peak_displacement = u;
      s.peak_normal_stress = sum_s / m;
    }
  }
  // residual: mean over the last part of the displacement
  double u_max = 0.0;
  for (const ShearSample& x : c) u_max = std::max(u_max, x.displacement);
  const double from = (1.0 - residual_fraction) * u_max - 1e-12 * u_max;
  double st = 0.0, ss = 0.0, st2 = 0.0;
  int m = 0;
  for (const ShearSample& x : c)
    if (x.displacement >= from) {
      st += x.shear_stress;
      st2 += x.shear_stress * x.shear_stress;
      ss += x.normal_stress;
      ++m;
    }
  s.residual_samples = m;
  s.residual = st / m;
  s.residual_normal_stress = ss / m;
  s.residual_std = std::sqrt(std::max(0.0, st2 / m - s.residual * s.residual));
  return s;
}

MohrCoulomb mohr_coulomb_fit(const std::vector<double>& sigma, const std::vector<double>& tau) {
  if (sigma.size() != tau.size())
    throw std::invalid_argument("mohr_coulomb_fit: sigma and tau differ in length");
  const size_t n = sigma.size();
  double ms = 0.0, mt = 0.0;
  for (size_t q = 0; q < n; ++q) ms += sigma[q], mt += tau[q];
  if (n < 2) throw std::invalid_argument("a Mohr-Coulomb fit needs two normal stresses or more");
  ms /= static_cast<double>(n);
  mt /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t q = 0; q < n; ++q) {
    sxx += (sigma[q] - ms) * (sigma[q] - ms);
    sxy += (sigma[q] - ms) * (tau[q] - mt);
    syy += (tau[q] - mt) * (tau[q] - mt);
  }
  if (!(sxx > 1e-24 * std::max(1.0, ms * ms)))
    throw std::invalid_argument("a Mohr-Coulomb fit needs two distinct normal stresses");
  MohrCoulomb f;
  const double slope = sxy / sxx;
  f.friction_angle = std::atan(slope);
  f.cohesion = mt - slope * ms;
  f.r2 = syy > 0.0 ? sxy * sxy / (sxx * syy) : 1.0;
  return f;
}

double inertial_number(double speed, double band, double diameter, double density, double sigma) {
  return speed / band * diameter * std::sqrt(density / sigma);
}

std::string shear_csv(const std::vector<ShearSample>& curve) {
  std::string out =
      "time,shear_displacement,shear_stress,normal_stress,vertical_displacement,"
      "packing_fraction\n";
  char buf[256];
  for (const ShearSample& s : curve) {
    std::snprintf(buf, sizeof buf, "%.14g,%.14g,%.14g,%.14g,%.14g,%.14g\n", s.time, s.displacement,
                  s.shear_stress, s.normal_stress, s.vertical_displacement, s.packing_fraction);
    out += buf;
  }
  return out;
}

std::vector<std::pair<std::string, double>> mohr_coulomb_results(
    const std::vector<PackingStrengths>& packings) {
  std::vector<std::pair<std::string, double>> out;
  bool first = true;
  const double deg = 180.0 / std::numbers::pi;
  for (const PackingStrengths& p : packings) {
    std::vector<double> sp, tp, sr, tr;
    for (const ShearStrength& r : p.runs) {
      sp.push_back(r.peak_normal_stress);
      tp.push_back(r.peak);
      sr.push_back(r.residual_normal_stress);
      tr.push_back(r.residual);
    }
    if (sp.size() < 2) continue;
    const MohrCoulomb fp = mohr_coulomb_fit(sp, tp), fr = mohr_coulomb_fit(sr, tr);
    if (first) {  // the contract's names: the first packing listed
      out.emplace_back("peak_friction_angle_deg", fp.friction_angle * deg);
      out.emplace_back("residual_friction_angle_deg", fr.friction_angle * deg);
      out.emplace_back("cohesion_pa", fp.cohesion);
      out.emplace_back("residual_cohesion_pa", fr.cohesion);
      first = false;
    }
    out.emplace_back(p.packing + "_peak_friction_angle_deg", fp.friction_angle * deg);
    out.emplace_back(p.packing + "_residual_friction_angle_deg", fr.friction_angle * deg);
    out.emplace_back(p.packing + "_cohesion_pa", fp.cohesion);
    out.emplace_back(p.packing + "_residual_cohesion_pa", fr.cohesion);
    out.emplace_back(p.packing + "_peak_fit_r2", fp.r2);
    out.emplace_back(p.packing + "_residual_fit_r2", fr.r2);
  }
  return out;
}

}  // namespace sg::scenario
