// Parametric hourglass outline and its slab or revolved mesh.
#include "sandglass/geometry/hourglass.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sg::geometry {
namespace {

// Tangent of the hopper half-angle.
double tan_half_angle(const HourglassDef& d) {
  return std::tan(d.hopper_half_angle_deg * std::numbers::pi / 180.0);
}

// The right half of the outline from the bottom end wall up, (x or r, z), without the axis.
std::vector<Point2> right_half(const HourglassDef& d) {
  const double hw = 0.5 * d.chamber_width, ht = 0.5 * d.throat_width;
  const double zt = 0.5 * d.throat_length, zc = zt + hourglass_hopper_height(d);
  const double ze = 0.5 * d.total_length;
  std::vector<Point2> p = {{hw, -ze}, {hw, -zc}, {ht, -zt}};
  if (d.throat_length > 0.0) p.push_back({ht, zt});
  p.push_back({hw, zc});
  p.push_back({hw, ze});
  return p;
}

}  // namespace

// Checks in the order of the members.
std::optional<DefProblem> check_hourglass(const HourglassDef& d) {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(d.chamber_width))
    return DefProblem{"chamber_width", fmt::format("must be positive, got {} m", d.chamber_width)};
  if (!d.axisymmetric && !positive(d.thickness))
    return DefProblem{"thickness", fmt::format("must be positive, got {} m", d.thickness)};
  if (!positive(d.total_length))
    return DefProblem{"total_length", fmt::format("must be positive, got {} m", d.total_length)};
  if (!(d.hopper_half_angle_deg > 0.0 && d.hopper_half_angle_deg < 90.0))
    return DefProblem{"hopper_half_angle_deg",
                      fmt::format("must lie in (0, 90) degrees from the vertical, got {}",
                                  d.hopper_half_angle_deg)};
  if (!positive(d.throat_width))
    return DefProblem{"throat_width", fmt::format("must be positive, got {} m", d.throat_width)};
  if (!(d.throat_width < d.chamber_width))
    return DefProblem{"throat_width",
                      fmt::format("must be smaller than chamber_width ({} m), got {} m",
                                  d.chamber_width, d.throat_width)};
  if (!(d.throat_length >= 0.0) || !std::isfinite(d.throat_length))
    return DefProblem{"throat_length",
                      fmt::format("must be zero or positive, got {} m", d.throat_length)};
  const double hc = hourglass_chamber_height(d);
  if (!(hc > 1e-9 * d.total_length))
    return DefProblem{
        "total_length",
        fmt::format("too short: throat_length + 2 hopper heights = {} m leave no straight chamber "
                    "wall (total_length = {} m)",
                    d.throat_length + 2.0 * hourglass_hopper_height(d), d.total_length)};
  if (d.axisymmetric && d.segments < 3)
    return DefProblem{"segments", fmt::format("must be at least 3, got {}", d.segments)};
  return std::nullopt;
}

// (W - w) / (2 tan(angle)).
double hourglass_hopper_height(const HourglassDef& d) {
  return 0.5 * (d.chamber_width - d.throat_width) / tan_half_angle(d);
}

// (L - L_t) / 2 - h_h.
double hourglass_chamber_height(const HourglassDef& d) {
  return 0.5 * (d.total_length - d.throat_length) - hourglass_hopper_height(d);
}

// Right half upwards, then the mirrored left half downwards.
std::vector<Point2> hourglass_outline(const HourglassDef& d) {
  const std::vector<Point2> r = right_half(d);
  std::vector<Point2> p = r;
  for (auto it = r.rbegin(); it != r.rend(); ++it) p.push_back({-it->u, it->z});
  return p;
}

// Two chambers, two trapezoidal hoppers, the throat.
double hourglass_outline_area(const HourglassDef& d) {
  const double W = d.chamber_width, w = d.throat_width;
  return 2.0 * W * hourglass_chamber_height(d) + (W + w) * hourglass_hopper_height(d) +
         w * d.throat_length;
}

// Slab: area times thickness; revolved: regular n-gon frustums between consecutive profile points.
double hourglass_mesh_volume(const HourglassDef& d) {
  if (!d.axisymmetric) return hourglass_outline_area(d) * d.thickness;
  const double n = d.segments;
  const double k = 0.5 * n * std::sin(2.0 * std::numbers::pi / n);
  const std::vector<Point2> r = right_half(d);
  double v = 0.0;
  for (std::size_t j = 0; j + 1 < r.size(); ++j) {
    const double r0 = r[j].u, r1 = r[j + 1].u;  // right_half holds radii
    const double h = r[j + 1].z - r[j].z;
    v += k * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
  }
  return v;
}

// Validate, then extrude or revolve the outline.
TriangleMesh make_hourglass(const HourglassDef& d) {
  if (const auto problem = check_hourglass(d))
    throw std::invalid_argument("hourglass " + problem->key + ": " + problem->reason);
  if (!d.axisymmetric)
    return extrude_outline(hourglass_outline(d), -0.5 * d.thickness, 0.5 * d.thickness);
  std::vector<Point2> prof = right_half(d);
  prof.insert(prof.begin(), Point2{0.0, prof.front().z});
  prof.push_back({0.0, prof.back().z});
  return revolve_profile(prof, d.segments);
}

}  // namespace sg::geometry
