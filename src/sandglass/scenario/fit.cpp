#include "sandglass/scenario/fit.hpp"

#include <algorithm>
#include <numbers>

namespace sg::scenario {

double distance_to_outline(const std::vector<geometry::Point2>& outline, double x, double z) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = outline.size();
  for (size_t k = 0; k < n; ++k) {
    const geometry::Point2 a = outline[k], b = outline[(k + 1) % n];
    const double ex = b.u - a.u, ez = b.z - a.z;
    const double len2 = ex * ex + ez * ez;
    double s = len2 > 0.0 ? ((x - a.u) * ex + (z - a.z) * ez) / len2 : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    const double dx = x - (a.u + s * ex), dz = z - (a.z + s * ez);
    best = std::min(best, std::sqrt(dx * dx + dz * dz));
  }
  return best;
}

const char* bin_use_name(BinUse u) {
  static const char* names[] = {"empty", "wall", "apex", "left", "right", "toe"};
  return names[static_cast<int>(u)];
}

void side_view(const std::vector<Vec3>& centres, const std::vector<double>& radii, Vec3 axis,
               Vec3 up, std::vector<double>& x, std::vector<double>& top) {
  const Vec3 a = axis / norm(axis), u = up / norm(up);
  const size_t n = std::min(centres.size(), radii.size());
  x.resize(n);
  top.resize(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] = dot(centres[i], a);
    top[i] = dot(centres[i], u) + radii[i];
  }
}

HeapFit fit_heap(const std::vector<double>& x, const std::vector<double>& top,
                 const HeapProfileDef& def) {
  HeapFit h;
  if (!(def.x_max > def.x_min) || (def.bins == 0 && !(def.bin_width > 0.0))) return h;
  const size_t nb =
      def.bins > 0 ? def.bins
                   : std::max<size_t>(1, static_cast<size_t>(
                                             std::ceil((def.x_max - def.x_min) / def.bin_width)));
  const double w = (def.x_max - def.x_min) / static_cast<double>(nb);
  h.bins.resize(nb);
  for (size_t b = 0; b < nb; ++b) h.bins[b].x = def.x_min + (static_cast<double>(b) + 0.5) * w;
  for (size_t i = 0; i < std::min(x.size(), top.size()); ++i) {
    if (!(x[i] >= def.x_min && x[i] <= def.x_max)) continue;
    const size_t b = std::min(nb - 1, static_cast<size_t>((x[i] - def.x_min) / w));
    if (std::isnan(h.bins[b].top) || top[i] > h.bins[b].top) h.bins[b].top = top[i];
  }
  size_t apex = nb;
  for (size_t b = 0; b < nb; ++b) {
    HeapBin& bin = h.bins[b];
    if (std::isnan(bin.top)) continue;
    if (distance_to_outline(def.outline, bin.x, bin.top) < def.wall_margin ||
        bin.x < def.x_min + def.edge_margin || bin.x > def.x_max - def.edge_margin) {
      bin.use = BinUse::wall;
      continue;
    }
    bin.use = BinUse::left;  // sorted below
    if (apex == nb || bin.top > h.bins[apex].top) apex = b;
  }
  if (apex == nb) return h;
  h.x_apex = std::isnan(def.apex) ? h.bins[apex].x : def.apex;
  h.z_apex = h.bins[apex].top;
  std::vector<double> lx, lz, rx, rz;
  for (HeapBin& bin : h.bins) {
    if (bin.use == BinUse::empty || bin.use == BinUse::wall) continue;
    if (std::fabs(bin.x - h.x_apex) < def.apex_margin || bin.x == h.x_apex) {
      bin.use = BinUse::apex;
    } else if (bin.top < def.min_height) {
      bin.use = BinUse::toe;
    } else if (bin.x < h.x_apex) {
      bin.use = BinUse::left;
      lx.push_back(bin.x);
      lz.push_back(bin.top);
    } else {
      bin.use = BinUse::right;
      rx.push_back(bin.x);
      rz.push_back(bin.top);
    }
  }
  const double deg = 180.0 / std::numbers::pi;
  if (lx.size() >= def.min_bins) {
    h.left = fit_line(lx, lz);
    h.angle_left_deg = std::atan(h.left.slope) * deg;
  }
  if (rx.size() >= def.min_bins) {
    h.right = fit_line(rx, rz);
    h.angle_right_deg = std::atan(-h.right.slope) * deg;
  }
  const bool l = std::isfinite(h.angle_left_deg), r = std::isfinite(h.angle_right_deg);
  h.angle_deg = l && r ? 0.5 * (h.angle_left_deg + h.angle_right_deg)
                       : (l ? h.angle_left_deg : (r ? h.angle_right_deg : kNaN));
  return h;
}

}  // namespace sg::scenario
