#include "sandglass/io/units.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string_view>

#include "sandglass/core/constants.hpp"

namespace sg {
namespace {

struct Unit {
  std::string_view name;
  double to_si;
  Dim dim;
};

constexpr Unit kUnits[] = {
    {"m", 1.0, Dim::length},
    {"cm", 1e-2, Dim::length},
    {"mm", 1e-3, Dim::length},
    {"um", 1e-6, Dim::length},
    {"µm", 1e-6, Dim::length},
    {"nm", 1e-9, Dim::length},
    {"s", 1.0, Dim::time},
    {"ms", 1e-3, Dim::time},
    {"us", 1e-6, Dim::time},
    {"µs", 1e-6, Dim::time},
    {"min", 60.0, Dim::time},
    {"kg", 1.0, Dim::mass},
    {"g", 1e-3, Dim::mass},
    {"mg", 1e-6, Dim::mass},
    {"kg/m^3", 1.0, Dim::density},
    {"kg/m3", 1.0, Dim::density},
    {"g/cm^3", 1e3, Dim::density},
    {"g/cm3", 1e3, Dim::density},
    {"Pa", 1.0, Dim::pressure},
    {"kPa", 1e3, Dim::pressure},
    {"MPa", 1e6, Dim::pressure},
    {"GPa", 1e9, Dim::pressure},
    {"m/s", 1.0, Dim::velocity},
    {"mm/s", 1e-3, Dim::velocity},
    {"cm/s", 1e-2, Dim::velocity},
    {"m/s^2", 1.0, Dim::acceleration},
    {"m/s2", 1.0, Dim::acceleration},
    {"G", kG0, Dim::acceleration},
    {"rad/s", 1.0, Dim::angular_velocity},
    {"rpm", 2.0 * std::numbers::pi / 60.0, Dim::angular_velocity},
    {"N", 1.0, Dim::force},
    {"mN", 1e-3, Dim::force},
    {"uN", 1e-6, Dim::force},
    {"µN", 1e-6, Dim::force},
    {"m^2", 1.0, Dim::area},
    {"mm^2", 1e-6, Dim::area},
    {"cm^2", 1e-4, Dim::area},
    {"m2", 1.0, Dim::area},
    {"rad", 1.0, Dim::angle},
    {"deg", std::numbers::pi / 180.0, Dim::angle},
    {"kg/s", 1.0, Dim::mass_rate},
    {"g/s", 1e-3, Dim::mass_rate},
    {"mg/s", 1e-6, Dim::mass_rate},
    {"J", 1.0, Dim::energy},
    {"mJ", 1e-3, Dim::energy},
    {"uJ", 1e-6, Dim::energy},
    {"µJ", 1e-6, Dim::energy},
    {"nJ", 1e-9, Dim::energy},
    {"pJ", 1e-12, Dim::energy},
};

}  // namespace

const char* dim_name(Dim d) {
  switch (d) {
    case Dim::none:
      return "dimensionless";
    case Dim::length:
      return "length";
    case Dim::time:
      return "time";
    case Dim::mass:
      return "mass";
    case Dim::density:
      return "density";
    case Dim::pressure:
      return "pressure";
    case Dim::velocity:
      return "velocity";
    case Dim::acceleration:
      return "acceleration";
    case Dim::angular_velocity:
      return "angular velocity";
    case Dim::force:
      return "force";
    case Dim::angle:
      return "angle";
    case Dim::area:
      return "area";
    case Dim::mass_rate:
      return "mass rate";
    case Dim::energy:
      return "energy";
  }
  return "?";
}

std::optional<double> parse_quantity(const std::string& text, Dim expected, std::string& why) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin) {
    why = "expected a number, optionally followed by a unit, got '" + text + "'";
    return std::nullopt;
  }
  std::string_view rest(end);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  while (!rest.empty() && rest.back() == ' ') rest.remove_suffix(1);
  if (!std::isfinite(value)) {
    why = "value is not finite";
    return std::nullopt;
  }
  if (rest.empty()) return value;
  for (const Unit& u : kUnits) {
    if (u.name != rest) continue;
    if (u.dim != expected) {
      why = "unit '" + std::string(rest) + "' is of " + dim_name(u.dim) + ", expected " +
            dim_name(expected);
      return std::nullopt;
    }
    return value * u.to_si;
  }
  why = "unknown unit '" + std::string(rest) + "' (expected " + dim_name(expected) + ")";
  return std::nullopt;
}

}  // namespace sg
