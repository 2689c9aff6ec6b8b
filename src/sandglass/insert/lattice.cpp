#include "sandglass/insert/lattice.hpp"

#include "sandglass/core/rng.hpp"

namespace sg::insert {

void place_lattice(const LatticeFill& f, Particles& p) {
  Rng rng{f.seed};
  // number fractions from mass fractions: n_k ~ w_k / r_k^3
  std::vector<double> cdf;
  double total = 0.0;
  for (size_t q = 0; q < f.radii.size(); ++q) {
    total += f.weights[q] / (f.radii[q] * f.radii[q] * f.radii[q]);
    cdf.push_back(total);
  }
  double r_max = 0.0;
  for (double r : f.radii) r_max = std::max(r_max, r);
  int64_t made = 0;
  const Vec3 start = f.lo + Vec3{r_max + f.jitter, r_max + f.jitter, r_max + f.jitter};
  for (int64_t iz = 0; iz < f.nz && made != f.count; ++iz)
    for (int64_t iy = 0; iy < f.ny && made != f.count; ++iy)
      for (int64_t ix = 0; ix < f.nx && made != f.count; ++ix) {
        Vec3 x =
            start + Vec3{f.spacing * static_cast<double>(ix), f.spacing * static_cast<double>(iy),
                         f.spacing * static_cast<double>(iz)};
        x += Vec3{f.jitter * (2.0 * rng.uniform() - 1.0), f.jitter * (2.0 * rng.uniform() - 1.0),
                  f.jitter * (2.0 * rng.uniform() - 1.0)};
        const double u = rng.uniform() * total;
        size_t q = 0;
        while (q + 1 < cdf.size() && u >= cdf[q]) ++q;
        p.add(f.material, f.radii[q], f.density, x, f.velocity, {});
        ++made;
      }
}

}  // namespace sg::insert
