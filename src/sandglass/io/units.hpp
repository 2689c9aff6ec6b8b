#pragma once
// Quantities in the case file: a plain number is SI; a string "VALUE UNIT" (e.g. "20 MPa",
// "258 um", "10 nm", "3.827 g/cm^3") is converted to SI here, at the boundary, and checked
// against the dimension the key expects.
#include <optional>
#include <string>

namespace sg {

enum class Dim {
  none,
  length,
  time,
  mass,
  density,
  pressure,
  velocity,
  acceleration,
  angular_velocity,
  force,
  angle,
  area,
  mass_rate,
  energy
};

const char* dim_name(Dim d);

// Parse "VALUE UNIT" into SI. Returns nullopt and sets why on failure.
std::optional<double> parse_quantity(const std::string& text, Dim expected, std::string& why);

}  // namespace sg
