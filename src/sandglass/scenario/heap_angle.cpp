#include "sandglass/scenario/heap_angle.hpp"

#include <cmath>

namespace sg::scenario::heap_angle {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

SurfaceProfile surface_profile(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                               Vec3 axis, Vec3 up, double lo, double hi, int bins) {
  SurfaceProfile p;
  if (bins <= 0 || !(hi > lo)) return p;
  const Vec3 a = axis / norm(axis), u = up / norm(up);
  const double w = (hi - lo) / bins;
  p.x.resize(static_cast<size_t>(bins));
  p.h.assign(static_cast<size_t>(bins), std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < bins; ++k) p.x[static_cast<size_t>(k)] = lo + (k + 0.5) * w;
  for (size_t q = 0; q < centres.size(); ++q) {
    const double s = dot(centres[q], a);
    if (!(s >= lo && s < hi)) continue;
    auto k = static_cast<size_t>((s - lo) / w);
    if (k >= p.h.size()) k = p.h.size() - 1;
    const double top = dot(centres[q], u) + radii[q];
    if (std::isnan(p.h[k]) || top > p.h[k]) p.h[k] = top;
  }
  return p;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = x.size();
  if (f.n < 2) return f;
  double mx = 0.0, my = 0.0;
  for (size_t q = 0; q < f.n; ++q) mx += x[q], my += y[q];
  mx /= static_cast<double>(f.n);
  my /= static_cast<double>(f.n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (size_t q = 0; q < f.n; ++q) {
    const double dx = x[q] - mx, dy = y[q] - my;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
  }
  if (!(sxx > 0.0)) return f;
  f.ok = true;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  const double sse = syy - f.slope * sxy;
  f.r2 = syy > 0.0 ? 1.0 - std::fmax(sse, 0.0) / syy : 1.0;
  return f;
}

HeapAngle fit_heap_angle(const SurfaceProfile& p, const FlankOptions& o) {
  HeapAngle out;
  const size_t n = p.x.size();
  out.used_left.assign(n, 0);
  out.used_right.assign(n, 0);
  size_t top = n;
  for (size_t k = 0; k < n; ++k)
    if (!std::isnan(p.h[k]) && (top == n || p.h[k] > p.h[top])) top = k;
  if (top == n) return out;
  out.apex_h = p.h[top];
  out.apex_x = std::isnan(o.apex) ? p.x[top] : o.apex;
  std::vector<double> lx, lh, rx, rh;
  for (size_t k = 0; k < n; ++k) {
    const double x = p.x[k], h = p.h[k];
    if (std::isnan(h) || h < o.min_height) continue;
    if (x < o.lo + o.wall_margin || x > o.hi - o.wall_margin) continue;
    if (x <= out.apex_x - o.apex_margin) {
      lx.push_back(x), lh.push_back(h), out.used_left[k] = 1;
    } else if (x >= out.apex_x + o.apex_margin) {
      rx.push_back(x), rh.push_back(h), out.used_right[k] = 1;
    }
  }
  out.left = fit_line(lx, lh);
  out.right = fit_line(rx, rh);
  if (out.left.ok) out.left_deg = std::atan(out.left.slope) * 180.0 / kPi;
  if (out.right.ok) out.right_deg = -std::atan(out.right.slope) * 180.0 / kPi;
  out.ok = out.left.ok || out.right.ok;
  if (out.left.ok && out.right.ok)
    out.mean_deg = 0.5 * (out.left_deg + out.right_deg);
  else
    out.mean_deg = out.left.ok ? out.left_deg : out.right_deg;
  return out;
}

}  // namespace sg::scenario::heap_angle
