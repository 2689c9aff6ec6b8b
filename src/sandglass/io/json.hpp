#pragma once
// The JSON the engine writes (summary.json, study.json, `check --json`): one way to quote a
// text and to write a number.
#include <fmt/format.h>

#include <cmath>
#include <string>

namespace sg {

// A JSON string: quotes, backslashes and newlines escaped, other control characters dropped.
inline std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      o += '\\';
      o += ch;
    } else if (ch == '\n') {
      o += "\\n";
    } else if (static_cast<unsigned char>(ch) >= 0x20) {
      o += ch;
    }
  }
  return o + "\"";
}

// A JSON number with `digits` significant digits; null when not finite.
inline std::string json_number(double v, int digits = 10) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : "null";
}

}  // namespace sg
