// STL reader: format detection, binary and ASCII parsing, facet validation, welding.
#include "sandglass/geometry/stl_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <system_error>
#include <vector>

#include "sandglass/core/error.hpp"

namespace sg::geometry {
namespace {

constexpr std::size_t kBinaryHeader = 84;  // 80-byte comment + uint32 facet count
constexpr std::size_t kBinaryFacet = 50;   // 12 float32 + uint16 attribute

// Facets read so far, with the line of each (0 for binary) for messages after welding.
struct Soup {
  std::vector<std::array<Vec3, 3>> facets;
  std::vector<int> lines;
};

// A token for an error message: at most 40 characters, non-printable bytes as '?'.
std::string printable(std::string_view s) {
  std::string out;
  for (std::size_t k = 0; k < s.size() && k < 40; ++k) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    out.push_back(c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?');
  }
  if (s.size() > 40) out += "...";
  return out;
}

// Little-endian uint32 at p.
std::uint32_t get_u32(const char* p) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(p[k]);
  return v;
}

// Little-endian float32 at p, as a double.
double get_f32(const char* p) {
  const std::uint32_t u = get_u32(p);
  float f = 0.0f;
  std::memcpy(&f, &u, sizeof f);
  return static_cast<double>(f);
}

// Case-insensitive comparison of a token with a lower-case keyword.
bool is_keyword(std::string_view tok, std::string_view kw) {
  if (tok.size() != kw.size()) return false;
  for (std::size_t k = 0; k < tok.size(); ++k) {
    char c = tok[k];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != kw[k]) return false;
  }
  return true;
}

// True for the whitespace that separates STL tokens.
bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Bytes that never occur in an ASCII STL (controls other than whitespace).
bool has_control_bytes(std::string_view d) {
  for (const char ch : d) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && !is_space(ch)) || c == 0x7f) return true;
  }
  return false;
}

// Offset after a UTF-8 byte-order mark, if any.
std::size_t skip_bom(std::string_view d) {
  return d.size() >= 3 && static_cast<unsigned char>(d[0]) == 0xef &&
                 static_cast<unsigned char>(d[1]) == 0xbb &&
                 static_cast<unsigned char>(d[2]) == 0xbf
             ? 3
             : 0;
}

// True when the first word is "solid".
bool starts_with_solid(std::string_view d) {
  std::size_t p = skip_bom(d);
  while (p < d.size() && is_space(d[p])) ++p;
  if (d.size() - p < 5 || !is_keyword(d.substr(p, 5), "solid")) return false;
  return d.size() - p == 5 || is_space(d[p + 5]);
}

// Check one facet (1-based number no, source line) and append it to the soup.
void add_facet(Soup& soup, const std::array<Vec3, 3>& f, const std::string& file, int line,
               std::size_t no) {
  const auto key = [no] { return fmt::format("facet {}", no); };  // built only for an error
  for (int k = 0; k < 3; ++k) {
    const Vec3 v = f[k];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw InputError(file, line, key(),
                       fmt::format("non-finite vertex {} ({}, {}, {})", k + 1, v.x, v.y, v.z));
  }
  const double l2 = std::max({norm2(f[1] - f[0]), norm2(f[2] - f[1]), norm2(f[0] - f[2])});
  const double area = 0.5 * norm(cross(f[1] - f[0], f[2] - f[0]));
  if (!std::isfinite(l2) || !std::isfinite(area))
    throw InputError(file, line, key(), "coordinates too large (edge lengths overflow)");
  if (!(area > 1e-12 * l2))
    throw InputError(file, line, key(),
                     fmt::format("degenerate facet: area {:.3g} is not above 1e-12 of its longest "
                                 "edge squared ({:.3g})",
                                 area, l2));
  soup.facets.push_back(f);
  soup.lines.push_back(line);
}

// Binary STL of known valid size.
Soup parse_binary(std::string_view d, const std::string& file, double scale) {
  const std::uint32_t n = get_u32(d.data() + 80);
  Soup soup;
  soup.facets.reserve(n);  // n * 50 bytes are present, so this is bounded by the input
  soup.lines.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const char* p = d.data() + kBinaryHeader + kBinaryFacet * static_cast<std::size_t>(i) + 12;
    std::array<Vec3, 3> f;
    for (int k = 0; k < 3; ++k)
      f[k] = scale * Vec3{get_f32(p + 12 * k), get_f32(p + 12 * k + 4), get_f32(p + 12 * k + 8)};
    add_facet(soup, f, file, 0, static_cast<std::size_t>(i) + 1);
  }
  return soup;
}

// Whitespace tokenizer over ASCII STL text with line numbers.
class Tokens {
 public:
  explicit Tokens(std::string_view d) : d_(d), pos_(skip_bom(d)) {}
  // The next token, empty at the end of the data; line() is its line.
  std::string_view next() {
    while (pos_ < d_.size() && is_space(d_[pos_])) {
      if (d_[pos_] == '\n') ++line_;
      ++pos_;
    }
    tok_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < d_.size() && !is_space(d_[pos_])) ++pos_;
    return d_.substr(start, pos_ - start);
  }
  // Skip to the end of the current line (a solid's name).
  void skip_line() {
    while (pos_ < d_.size() && d_[pos_] != '\n') ++pos_;
  }
  int line() const { return tok_line_; }

 private:
  std::string_view d_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int tok_line_ = 1;
};

// ASCII STL.
Soup parse_ascii(std::string_view d, const std::string& file, double scale) {
  Tokens tk(d);
  Soup soup;
  std::size_t no = 0;  // facets started
  const auto key = [&no] { return no == 0 ? std::string("stl") : fmt::format("facet {}", no); };
  // a required keyword
  auto expect = [&](std::string_view kw) {
    const std::string_view t = tk.next();
    if (t.empty())
      throw InputError(file, tk.line(), key(),
                       fmt::format("truncated file: it ends where '{}' was expected", kw));
    if (!is_keyword(t, kw))
      throw InputError(file, tk.line(), key(),
                       fmt::format("expected '{}', found '{}'", kw, printable(t)));
  };
  // a number
  auto number = [&]() {
    std::string_view t = tk.next();
    if (t.empty())
      throw InputError(file, tk.line(), key(),
                       "truncated file: it ends where a number was expected");
    const std::string_view all = t;
    if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range)
      throw InputError(file, tk.line(), key(),
                       fmt::format("number out of range '{}'", printable(all)));
    if (ec != std::errc() || ptr != t.data() + t.size())
      throw InputError(file, tk.line(), key(), fmt::format("bad number '{}'", printable(all)));
    return v;
  };
  expect("solid");
  tk.skip_line();
  for (;;) {
    const std::string_view t = tk.next();
    if (t.empty())
      throw InputError(file, tk.line(), "stl", "truncated file: it ends before 'endsolid'");
    if (is_keyword(t, "endsolid")) {
      tk.skip_line();
      const std::string_view after = tk.next();
      if (after.empty()) break;
      if (!is_keyword(after, "solid"))
        throw InputError(file, tk.line(), "stl",
                         fmt::format("unexpected '{}' after 'endsolid'", printable(after)));
      tk.skip_line();
      continue;
    }
    ++no;
    if (!is_keyword(t, "facet"))
      throw InputError(file, tk.line(), key(),
                       fmt::format("expected 'facet' or 'endsolid', found '{}'", printable(t)));
    const int line = tk.line();
    expect("normal");
    for (int k = 0; k < 3; ++k) number();
    expect("outer");
    expect("loop");
    std::array<Vec3, 3> f;
    for (int k = 0; k < 3; ++k) {
      expect("vertex");
      const double x = number(), y = number(), z = number();
      f[k] = scale * Vec3{x, y, z};
    }
    expect("endloop");
    expect("endfacet");
    add_facet(soup, f, file, line, no);
  }
  return soup;
}

// Welded mesh from validated facets; a facet whose corners weld together is degenerate.
TriangleMesh weld_soup(const Soup& soup, const std::string& file) {
  std::vector<Vec3> pts;
  pts.reserve(3 * soup.facets.size());
  Aabb box;
  for (const auto& f : soup.facets)
    for (const Vec3& v : f) {
      pts.push_back(v);
      box = grown(box, v);
    }
  const Welded w = weld_vertices(pts, kWeldRelTol * norm(extent(box)));
  TriangleMesh m;
  m.vertices = w.vertices;
  m.triangles.resize(soup.facets.size());
  for (std::size_t t = 0; t < soup.facets.size(); ++t) {
    auto& tr = m.triangles[t];
    for (int k = 0; k < 3; ++k) tr[k] = w.id[3 * t + k];
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[2] == tr[0])
      throw InputError(file, soup.lines[t], fmt::format("facet {}", t + 1),
                       fmt::format("degenerate facet: two corners closer than the welding "
                                   "tolerance ({} of the mesh size)",
                                   kWeldRelTol));
  }
  m.rebuild();
  return m;
}

}  // namespace

// Size rule: exactly 84 + 50 n bytes.
bool is_binary_stl(std::string_view d) {
  if (d.size() < kBinaryHeader) return false;
  const std::uint64_t n = get_u32(d.data() + 80);
  return static_cast<std::uint64_t>(d.size()) == kBinaryHeader + kBinaryFacet * n;
}

// Detect the format, parse, validate, weld.
TriangleMesh parse_stl(std::string_view d, const std::string& file, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw InputError(file, 0, "scale", fmt::format("must be positive and finite, got {}", scale));
  Soup soup;
  if (is_binary_stl(d)) {
    soup = parse_binary(d, file, scale);
  } else if (starts_with_solid(d) && !has_control_bytes(d)) {
    soup = parse_ascii(d, file, scale);
  } else if (d.size() < kBinaryHeader) {
    throw InputError(file, 0, "stl",
                     fmt::format("not an STL file: {} bytes, too short for binary STL (84 or more) "
                                 "and not ASCII STL (text beginning with 'solid')",
                                 d.size()));
  } else {
    const std::uint64_t n = get_u32(d.data() + 80);
    const std::uint64_t want = kBinaryHeader + kBinaryFacet * n;
    const std::uint64_t have = d.size();
    if (have < want) {
      const std::uint64_t facet = (have - kBinaryHeader) / kBinaryFacet + 1;
      throw InputError(file, 0, fmt::format("facet {}", facet),
                       fmt::format("truncated binary STL: the header announces {} facets ({} "
                                   "bytes) but the file has {} bytes (or it is not an STL file)",
                                   n, want, have));
    }
    throw InputError(file, 0, "stl",
                     fmt::format("binary STL size mismatch: the header announces {} facets ({} "
                                 "bytes) but the file has {} bytes (or it is not an STL file)",
                                 n, want, have));
  }
  if (soup.facets.empty()) throw InputError(file, 0, "stl", "empty mesh: no facets");
  return weld_soup(soup, file);
}

// Read the whole file, then parse it.
TriangleMesh read_stl(const std::string& path, double scale) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, "stl", "cannot open the file");
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  if (size < 0) throw InputError(path, 0, "stl", "cannot read the file size");
  f.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(size), '\0');
  f.read(data.data(), size);
  if (!f) throw InputError(path, 0, "stl", "cannot read the file");
  return parse_stl(data, path, scale);
}

}  // namespace sg::geometry
