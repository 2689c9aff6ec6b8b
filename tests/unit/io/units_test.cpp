// Quantities of the case file: "VALUE UNIT" strings to SI, and wrong-dimension errors.
#include "sandglass/io/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace sg {
namespace {

// Parse and expect success; the result is compared with a relative tolerance of 1e-12.
void expect_si(const std::string& text, Dim dim, double si) {
  std::string why;
  const auto q = parse_quantity(text, dim, why);
  ASSERT_TRUE(q.has_value()) << "'" << text << "' (" << dim_name(dim) << "): " << why;
  EXPECT_NEAR(*q, si, 1e-12 * std::fabs(si)) << "'" << text << "'";
  EXPECT_TRUE(why.empty()) << "'" << text << "' set why = " << why;
}

// Parse and expect failure; returns the reason.
std::string expect_fail(const std::string& text, Dim dim) {
  std::string why;
  const auto q = parse_quantity(text, dim, why);
  EXPECT_FALSE(q.has_value()) << "'" << text << "' was accepted as " << q.value_or(0.0);
  EXPECT_FALSE(why.empty()) << "'" << text << "': no reason given";
  return why;
}

TEST(Units, PlainNumberIsSi) {
  expect_si("3827", Dim::density, 3827.0);
  expect_si("2.0e7", Dim::pressure, 2.0e7);
  expect_si("-9.80665", Dim::acceleration, -9.80665);
  expect_si("1.0e-8", Dim::length, 1.0e-8);
  expect_si("0.3", Dim::none, 0.3);
  expect_si("0", Dim::velocity, 0.0);
  // a plain number is accepted whatever dimension the key expects
  for (Dim d : {Dim::none, Dim::length, Dim::time, Dim::mass, Dim::density, Dim::pressure,
                Dim::velocity, Dim::acceleration, Dim::angular_velocity, Dim::force})
    expect_si("1.5", d, 1.5);
}

TEST(Units, Length) {
  expect_si("2 m", Dim::length, 2.0);
  expect_si("2 cm", Dim::length, 0.02);
  expect_si("2 mm", Dim::length, 2e-3);
  expect_si("258 um", Dim::length, 258e-6);
  expect_si("258 \xC2\xB5m", Dim::length, 258e-6);  // µm, UTF-8 micro sign
  expect_si("10 nm", Dim::length, 1e-8);
  expect_si("-10 mm", Dim::length, -1e-2);
  expect_si("0.666 mm", Dim::length, 0.666e-3);
}

TEST(Units, Time) {
  expect_si("1 s", Dim::time, 1.0);
  expect_si("0.01 s", Dim::time, 0.01);
  expect_si("3 ms", Dim::time, 3e-3);
  expect_si("3 us", Dim::time, 3e-6);
  expect_si("3 \xC2\xB5s", Dim::time, 3e-6);
  expect_si("2 min", Dim::time, 120.0);
}

TEST(Units, Mass) {
  expect_si("2 kg", Dim::mass, 2.0);
  expect_si("2 g", Dim::mass, 2e-3);
  expect_si("2 mg", Dim::mass, 2e-6);
}

TEST(Units, Density) {
  expect_si("3827 kg/m^3", Dim::density, 3827.0);
  expect_si("3827 kg/m3", Dim::density, 3827.0);
  expect_si("3.827 g/cm^3", Dim::density, 3827.0);
  expect_si("3.827 g/cm3", Dim::density, 3827.0);
}

TEST(Units, Pressure) {
  expect_si("5 Pa", Dim::pressure, 5.0);
  expect_si("5 kPa", Dim::pressure, 5e3);
  expect_si("20 MPa", Dim::pressure, 2e7);
  expect_si("70 GPa", Dim::pressure, 7e10);
}

TEST(Units, VelocityAccelerationRotationForce) {
  expect_si("-0.1 m/s", Dim::velocity, -0.1);
  expect_si("5 mm/s", Dim::velocity, 5e-3);
  expect_si("5 cm/s", Dim::velocity, 5e-2);
  expect_si("-1.62 m/s^2", Dim::acceleration, -1.62);
  expect_si("-1.62 m/s2", Dim::acceleration, -1.62);
  expect_si("0.5 G", Dim::acceleration, 0.5 * 9.80665);
  expect_si("-1 G", Dim::acceleration, -9.80665);
  expect_si("3 rad/s", Dim::angular_velocity, 3.0);
  expect_si("60 rpm", Dim::angular_velocity, 2.0 * std::numbers::pi);
  expect_si("2 N", Dim::force, 2.0);
  expect_si("2 mN", Dim::force, 2e-3);
  expect_si("2 uN", Dim::force, 2e-6);
  expect_si("2 \xC2\xB5N", Dim::force, 2e-6);
}

TEST(Units, ScientificNotationAndSpaces) {
  expect_si("1.0e-3 s", Dim::time, 1e-3);
  expect_si("2.58E2 um", Dim::length, 258e-6);
  expect_si("10   nm", Dim::length, 1e-8);   // several spaces
  expect_si("10 nm  ", Dim::length, 1e-8);   // trailing spaces
  expect_si("  10 nm", Dim::length, 1e-8);   // leading spaces
  expect_si("+5 mm", Dim::length, 5e-3);
}

TEST(Units, UnitsAreCaseSensitive) {
  // "G" is standard gravity, "g" is gram; "mm" is not "MM"; "Pa" is not "pa".
  expect_si("1 G", Dim::acceleration, 9.80665);
  expect_si("1 g", Dim::mass, 1e-3);
  expect_fail("1 g", Dim::acceleration);
  expect_fail("1 G", Dim::mass);
  expect_fail("1 MM", Dim::length);
  expect_fail("1 pa", Dim::pressure);
  expect_fail("1 mpa", Dim::pressure);
}

TEST(Units, WrongDimensionNamesBoth) {
  const std::string why = expect_fail("20 m", Dim::pressure);
  EXPECT_NE(why.find("'m'"), std::string::npos) << why;
  EXPECT_NE(why.find("length"), std::string::npos) << why;
  EXPECT_NE(why.find("pressure"), std::string::npos) << why;

  const std::string why2 = expect_fail("5 mm", Dim::time);
  EXPECT_NE(why2.find("length"), std::string::npos) << why2;
  EXPECT_NE(why2.find("time"), std::string::npos) << why2;

  // every pairing of a unit with a different dimension fails
  expect_fail("3 ms", Dim::length);
  expect_fail("3 kg", Dim::density);
  expect_fail("3 g/cm^3", Dim::mass);
  expect_fail("3 MPa", Dim::force);
  expect_fail("3 N", Dim::pressure);
  expect_fail("3 m/s", Dim::acceleration);
  expect_fail("3 m/s^2", Dim::velocity);
  expect_fail("3 rpm", Dim::velocity);
  expect_fail("3 rad/s", Dim::time);
  expect_fail("9.8 m/s^2", Dim::angular_velocity);
  expect_fail("0.3 m", Dim::none);  // a dimensionless key takes no unit
}

TEST(Units, UnknownUnit) {
  const std::string why = expect_fail("20 furlongs", Dim::length);
  EXPECT_NE(why.find("unknown unit 'furlongs'"), std::string::npos) << why;
  EXPECT_NE(why.find("length"), std::string::npos) << why;
  expect_fail("20 %", Dim::none);
  expect_fail("20 m m", Dim::length);
  expect_fail("20 km", Dim::length);  // not in the table
  expect_fail("1,5 m", Dim::length);  // decimal comma
}

TEST(Units, NotANumber) {
  const std::string why = expect_fail("auto", Dim::time);
  EXPECT_NE(why.find("expected a number"), std::string::npos) << why;
  EXPECT_NE(why.find("'auto'"), std::string::npos) << why;
  expect_fail("", Dim::length);
  expect_fail("mm", Dim::length);
  expect_fail("true", Dim::none);
  expect_fail(".inf", Dim::none);  // YAML's infinity spelling is not a number here
}

TEST(Units, NonFiniteRejected) {
  EXPECT_EQ(expect_fail("inf", Dim::length), "value is not finite");
  EXPECT_EQ(expect_fail("-inf m", Dim::length), "value is not finite");
  EXPECT_EQ(expect_fail("nan", Dim::none), "value is not finite");
  EXPECT_EQ(expect_fail("1e400 Pa", Dim::pressure), "value is not finite");
}

TEST(Units, DimNames) {
  EXPECT_STREQ(dim_name(Dim::none), "dimensionless");
  EXPECT_STREQ(dim_name(Dim::length), "length");
  EXPECT_STREQ(dim_name(Dim::time), "time");
  EXPECT_STREQ(dim_name(Dim::mass), "mass");
  EXPECT_STREQ(dim_name(Dim::density), "density");
  EXPECT_STREQ(dim_name(Dim::pressure), "pressure");
  EXPECT_STREQ(dim_name(Dim::velocity), "velocity");
  EXPECT_STREQ(dim_name(Dim::acceleration), "acceleration");
  EXPECT_STREQ(dim_name(Dim::angular_velocity), "angular velocity");
  EXPECT_STREQ(dim_name(Dim::force), "force");
}

}  // namespace
}  // namespace sg
