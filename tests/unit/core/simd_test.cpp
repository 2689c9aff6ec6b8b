// SANDGLASS_SIMD's value to a vector level (core/simd.hpp: choose_vector_level), for CPUs with
// one, two or three levels: the named level when there, the widest when unset or empty, and a
// RunError naming the variable, the value and the levels there are otherwise.
#include "sandglass/core/simd.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sg {
namespace {

constexpr unsigned kBaseline = 1u, kAvx2 = 2u, kAvx512 = 4u;

std::string refusal(const char* asked, unsigned available) {
  try {
    choose_vector_level(asked, available);
  } catch (const RunError& e) {
    return e.what();
  }
  ADD_FAILURE() << "SANDGLASS_SIMD=" << asked << " was not refused";
  return {};
}

TEST(Simd, UnsetOrEmptyGivesTheWidestLevel) {
  EXPECT_EQ(choose_vector_level(nullptr, kBaseline | kAvx2 | kAvx512), VectorLevel::avx512);
  EXPECT_EQ(choose_vector_level("", kBaseline | kAvx2 | kAvx512), VectorLevel::avx512);
  EXPECT_EQ(choose_vector_level(nullptr, kBaseline | kAvx2), VectorLevel::avx2);
  EXPECT_EQ(choose_vector_level("", kBaseline), VectorLevel::baseline);
  EXPECT_EQ(choose_vector_level(nullptr, kAvx512), VectorLevel::avx512);  // a native build
}

TEST(Simd, NamedLevelIsTakenWhenAvailable) {
  const unsigned all = kBaseline | kAvx2 | kAvx512;
  EXPECT_EQ(choose_vector_level("baseline", all), VectorLevel::baseline);
  EXPECT_EQ(choose_vector_level("avx2", all), VectorLevel::avx2);
  EXPECT_EQ(choose_vector_level("avx512", all), VectorLevel::avx512);
  EXPECT_EQ(choose_vector_level("baseline", kBaseline | kAvx2), VectorLevel::baseline);
}

TEST(Simd, MissingLevelIsRefusedNamingWhatThereIs) {
  EXPECT_EQ(refusal("avx512", kBaseline | kAvx2),
            "SANDGLASS_SIMD=avx512: this CPU (or build) cannot run the avx512 kernels; it has "
            "baseline, avx2");
  EXPECT_EQ(refusal("avx2", kBaseline),
            "SANDGLASS_SIMD=avx2: this CPU (or build) cannot run the avx2 kernels; it has "
            "baseline");
  // a build for one CPU has its own level only
  EXPECT_EQ(refusal("baseline", kAvx512),
            "SANDGLASS_SIMD=baseline: this CPU (or build) cannot run the baseline kernels; it "
            "has avx512");
}

TEST(Simd, UnknownValueIsRefusedNamingTheLevels) {
  EXPECT_EQ(refusal("sse4", kBaseline | kAvx2 | kAvx512),
            "SANDGLASS_SIMD=sse4: unknown level (baseline, avx2 or avx512); this CPU (and build) "
            "has baseline, avx2, avx512");
  for (const char* v : {"AVX2", "avx512 ", " avx2", "avx-512", "0", "none"})
    EXPECT_NE(refusal(v, kBaseline | kAvx2 | kAvx512).find("unknown level"), std::string::npos)
        << v;
}

TEST(Simd, NamesAndWidest) {
  EXPECT_STREQ(vector_level_name(VectorLevel::baseline), "baseline");
  EXPECT_STREQ(vector_level_name(VectorLevel::avx2), "avx2");
  EXPECT_STREQ(vector_level_name(VectorLevel::avx512), "avx512");
  EXPECT_EQ(widest_vector_level(kBaseline | kAvx512), VectorLevel::avx512);
  EXPECT_EQ(widest_vector_level(kBaseline), VectorLevel::baseline);
  EXPECT_TRUE(has_vector_level(available_vector_levels(),
                               widest_vector_level(available_vector_levels())));
}

}  // namespace
}  // namespace sg
