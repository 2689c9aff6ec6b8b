// STL reader (geometry/stl_reader.hpp): ASCII and binary round trips, scale, detection by size,
// variants (several solids, upper case, CRLF, '+' signs), every rejection with its facet number,
// and a small mutation fuzz that must only ever raise sg::InputError.
#include "sandglass/geometry/stl_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/geometry/hourglass.hpp"
#include "sandglass/geometry/primitives.hpp"

namespace sg::geometry {
namespace {

// Same triangles, corner by corner, within tol (0: bit for bit), and the same topology.
void expect_same_mesh(const TriangleMesh& a, const TriangleMesh& b, double tol) {
  ASSERT_EQ(a.n_triangles(), b.n_triangles());
  EXPECT_EQ(a.n_vertices(), b.n_vertices());
  double worst = 0.0;
  for (int t = 0; t < a.n_triangles(); ++t)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, norm(a.vertex(t, k) - b.vertex(t, k)));
  EXPECT_LE(worst, tol);
  EXPECT_EQ(a.is_closed(), b.is_closed());
  EXPECT_EQ(a.n_open_edges(), b.n_open_edges());
  for (int t = 0; t < a.n_triangles(); ++t) EXPECT_LT(norm(a.normals[t] - b.normals[t]), 1e-6);
}

// The error parse_stl raises (fails the test when it raises none).
std::string error_of(const std::string& data, double scale = 1.0) {
  try {
    parse_stl(data, "part.stl", scale);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

const char* kTwoFacets =
    "solid two\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 1 0 0\n"
    "      vertex 1 1 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid two\n";

// Three facets, the one numbered `bad` with its text replaced by `facet`.
std::string three_facets(int bad, const std::string& facet) {
  std::string s = "solid x\n";
  for (int k = 1; k <= 3; ++k) {
    if (k == bad) {
      s += facet;
      continue;
    }
    const double z = k;
    s += "facet normal 0 0 1\nouter loop\nvertex 0 0 " + std::to_string(z) + "\nvertex 1 0 " +
         std::to_string(z) + "\nvertex 0 1 " + std::to_string(z) + "\nendloop\nendfacet\n";
  }
  return s + "endsolid x\n";
}

// Binary STL of n facets of the unit right triangle, header text first.
std::string binary(int n, const std::string& header = "binary") {
  TriangleMesh m = build_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 2}}});
  std::string one = m.to_binary_stl();
  std::string out = header;
  out.resize(80, ' ');
  const std::uint32_t c = static_cast<std::uint32_t>(n);
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((c >> (8 * k)) & 0xff));
  for (int i = 0; i < n; ++i) {
    std::string f = one.substr(84, 50);
    const float z = static_cast<float>(i);  // stack them so they do not coincide
    for (int v = 0; v < 3; ++v) std::memcpy(&f[12 + 12 * v + 8], &z, 4);
    out += f;
  }
  return out;
}

TEST(StlReader, AsciiRoundTripIsExact) {
  HourglassDef def;
  const TriangleMesh m = make_hourglass(def);
  const TriangleMesh r = parse_stl(m.to_ascii_stl("hourglass"), "hourglass.stl");
  expect_same_mesh(m, r, 0.0);
  EXPECT_TRUE(r.is_closed());
  EXPECT_EQ(r.enclosed_volume(), m.enclosed_volume());
}

TEST(StlReader, BinaryRoundTrip) {
  // float-representable coordinates come back bit for bit
  const TriangleMesh box = make_box({-0.5, 0.25, 1.0}, {2.0, 0.75, 3.5});
  const std::string bin = box.to_binary_stl("box");
  EXPECT_EQ(bin.size(), 84u + 50u * 12u);
  EXPECT_TRUE(is_binary_stl(bin));
  expect_same_mesh(box, parse_stl(bin, "box.stl"), 0.0);
  // others to float precision, topology kept
  const TriangleMesh hg = make_hourglass(HourglassDef{});
  const TriangleMesh r = parse_stl(hg.to_binary_stl(), "hg.stl");
  expect_same_mesh(hg, r, 1e-7 * 75e-3);
  EXPECT_TRUE(r.is_closed());
  EXPECT_NEAR(r.enclosed_volume() / hg.enclosed_volume(), 1.0, 1e-6);
}

TEST(StlReader, FilesAndScale) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / "sandglass_geometry_test_box.stl").string();
  const TriangleMesh box = make_box({0, 0, 0}, {1.5, 2, 3});
  for (const StlFormat f : {StlFormat::ascii, StlFormat::binary}) {
    box.write_stl(path, f, "box_mm");
    const TriangleMesh r = read_stl(path, 1e-3);
    ASSERT_EQ(r.n_triangles(), 12);
    for (int t = 0; t < 12; ++t)
      for (int k = 0; k < 3; ++k) {
        const Vec3 want = 1e-3 * box.vertex(t, k);
        EXPECT_EQ(r.vertex(t, k).x, want.x);
        EXPECT_EQ(r.vertex(t, k).y, want.y);
        EXPECT_EQ(r.vertex(t, k).z, want.z);
      }
    EXPECT_NEAR(r.enclosed_volume(), 9e-9, 1e-22);
  }
  std::filesystem::remove(path);
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
  EXPECT_THROW(read_stl((dir / "sandglass_no_such_file.stl").string()), InputError);
}

TEST(StlReader, BinaryDetectedBySizeNotKeyword) {
  const std::string b = binary(3, "solid but binary");
  EXPECT_TRUE(is_binary_stl(b));
  EXPECT_EQ(parse_stl(b, "b.stl").n_triangles(), 3);
  EXPECT_FALSE(is_binary_stl(kTwoFacets));
}

TEST(StlReader, AsciiVariants) {
  EXPECT_EQ(parse_stl(kTwoFacets, "a.stl").n_vertices(), 4);
  // two solids, upper case, CRLF, explicit '+' and exponents, no names, a byte-order mark
  const std::string v =
      "\xEF\xBB\xBFSOLID\r\nFACET NORMAL 0 0 0\r\nOUTER LOOP\r\nVERTEX +0 0 0\r\nVERTEX 1e0 0 0\r\n"
      "VERTEX 0 +1.0E+00 0\r\nENDLOOP\r\nENDFACET\r\nENDSOLID\r\n"
      "solid second\nfacet normal 0 0 1 outer loop vertex 0 0 1 vertex 1 0 1 vertex 0 1 1 endloop "
      "endfacet endsolid second";
  const TriangleMesh m = parse_stl(v, "v.stl");
  EXPECT_EQ(m.n_triangles(), 2);
  EXPECT_EQ(m.vertex(0, 2).y, 1.0);
}

TEST(StlReader, RejectsDegenerateFacet) {
  const std::string e = error_of(three_facets(
      2,
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\n"
      "endfacet\n"));
  EXPECT_NE(e.find("part.stl:9:"), std::string::npos) << e;  // the line of facet 2
  EXPECT_NE(e.find("facet 2"), std::string::npos) << e;
  EXPECT_NE(e.find("degenerate"), std::string::npos) << e;
  // a sliver far thinner than its length, and a facet welded shut on a large mesh
  EXPECT_NE(error_of(three_facets(3,
                                  "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 "
                                  "vertex 0.5 1e-13 0 endloop endfacet\n"))
                .find("facet 3"),
            std::string::npos);
  const std::string welded =
      error_of(three_facets(1,
                            "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1e-13 0 0 "
                            "vertex 0 1e-13 0 endloop endfacet\n"));
  EXPECT_NE(welded.find("facet 1"), std::string::npos) << welded;
  EXPECT_NE(welded.find("welding"), std::string::npos) << welded;
}

TEST(StlReader, RejectsNonFinite) {
  const std::string e = error_of(
      three_facets(3,
                   "facet normal 0 0 1 outer loop vertex 0 0 0 vertex nan 0 0 vertex 0 1 0 endloop "
                   "endfacet\n"));
  EXPECT_NE(e.find("facet 3"), std::string::npos) << e;
  EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
  std::string b = binary(3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&b[84 + 50 + 12 + 4], &nan, 4);  // facet 2, vertex 1, y
  const std::string eb = error_of(b);
  EXPECT_NE(eb.find("part.stl:0:"), std::string::npos) << eb;
  EXPECT_NE(eb.find("facet 2"), std::string::npos) << eb;
  const float inf = std::numeric_limits<float>::infinity();
  b = binary(3);
  std::memcpy(&b[84 + 100 + 36], &inf, 4);
  EXPECT_NE(error_of(b).find("facet 3"), std::string::npos);
  // finite in the file, overflowing once scaled
  EXPECT_NE(error_of(kTwoFacets, 1e308).find("too large"), std::string::npos);
}

TEST(StlReader, RejectsTruncatedBinary) {
  const std::string b = binary(4);
  const std::string e = error_of(b.substr(0, 84 + 50 * 2 + 17));
  EXPECT_NE(e.find("facet 3"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated binary"), std::string::npos) << e;
  // header and count only
  EXPECT_NE(error_of(b.substr(0, 84)).find("facet 1"), std::string::npos);
  // trailing bytes
  EXPECT_NE(error_of(b + "xx").find("size mismatch"), std::string::npos);
  // a count that would need 200 GB: refused before any allocation
  std::string bomb = binary(0);
  for (int k = 80; k < 84; ++k) bomb[k] = static_cast<char>(0xff);
  EXPECT_NE(error_of(bomb).find("4294967295 facets"), std::string::npos);
  // truncated binary whose header begins with "solid": still reported as binary
  const std::string s = binary(2, "solid lookalike");
  EXPECT_NE(error_of(s.substr(0, 120)).find("truncated binary"), std::string::npos);
}

TEST(StlReader, RejectsBadAscii) {
  // bad keyword inside facet 3, with its line
  std::string e = error_of(three_facets(
      3,
      "facet normal 0 0 1\nouter loop\nvertx 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\n"));
  EXPECT_NE(e.find("part.stl:18:"), std::string::npos) << e;
  EXPECT_NE(e.find("facet 3"), std::string::npos) << e;
  EXPECT_NE(e.find("'vertx'"), std::string::npos) << e;
  // bad number
  e = error_of(three_facets(2,
                            "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0x1 0 vertex "
                            "0 1 0 endloop endfacet\n"));
  EXPECT_NE(e.find("facet 2"), std::string::npos) << e;
  EXPECT_NE(e.find("bad number"), std::string::npos) << e;
  // not a facet
  EXPECT_NE(error_of(three_facets(2, "facets normal\n")).find("facet 2"), std::string::npos);
  // ends inside a facet, ends before endsolid, text after endsolid
  const std::string two = kTwoFacets;
  e = error_of(two.substr(0, two.find("vertex 1 1 0")));
  EXPECT_NE(e.find("facet 2"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(error_of(two.substr(0, two.find("endsolid"))).find("endsolid"), std::string::npos);
  EXPECT_NE(error_of(two + "garbage\n").find("after 'endsolid'"), std::string::npos);
  // empty mesh, empty file, not an STL, bad scale
  EXPECT_NE(error_of("solid empty\nendsolid empty\n").find("empty mesh"), std::string::npos);
  EXPECT_NE(error_of("").find("not an STL"), std::string::npos);
  EXPECT_NE(error_of("hello world").find("not an STL"), std::string::npos);
  EXPECT_NE(error_of(kTwoFacets, -1.0).find("scale"), std::string::npos);
  EXPECT_NE(error_of(kTwoFacets, NAN).find("scale"), std::string::npos);
}

// Mutated valid files (bit flips, byte overwrites, truncations, insertions) and random bytes:
// parse_stl either returns a mesh or throws sg::InputError, never anything else.
TEST(StlReader, MutationFuzzOnlyRaisesInputError) {
  const TriangleMesh hg = make_hourglass(HourglassDef{});
  const std::string seeds[] = {hg.to_ascii_stl(), hg.to_binary_stl(), kTwoFacets, binary(5)};
  std::mt19937_64 rng(2024);
  int n_ok = 0, n_err = 0;
  for (int iter = 0; iter < 6000; ++iter) {
    std::string d = seeds[iter % 4];
    const int n_mut = 1 + static_cast<int>(rng() % 4);
    for (int m = 0; m < n_mut && !d.empty(); ++m) {
      const std::size_t at = rng() % d.size();
      switch (rng() % 5) {
        case 0:
          d[at] = static_cast<char>(d[at] ^ (1 << (rng() % 8)));
          break;
        case 1:
          d[at] = static_cast<char>(rng() % 256);
          break;
        case 2:
          d.resize(at);
          break;
        case 3:
          d.insert(at, 1 + rng() % 8, static_cast<char>(rng() % 256));
          break;
        default:
          d.erase(at, 1 + rng() % 8);
          break;
      }
    }
    if (iter % 50 == 0) {
      d.resize(rng() % 300);
      for (char& c : d) c = static_cast<char>(rng() % 256);
    }
    try {
      parse_stl(d, "fuzz.stl", iter % 3 == 0 ? 1e-3 : 1.0);
      ++n_ok;
    } catch (const InputError&) {
      ++n_err;
    }
  }
  std::printf("mutation fuzz: %d parsed, %d rejected with InputError\n", n_ok, n_err);
  EXPECT_GT(n_err, 1000);
}

}  // namespace
}  // namespace sg::geometry
