#pragma once
// The vector level the pair and plane-wall batch kernels run at (integrate/pair_batch.hpp):
// baseline (the build's own target, SSE2 on x86-64), AVX2 or AVX-512. A build for generic x86-64
// with GCC or Clang has all three and picks one at run time (SG_BATCH_DISPATCH); the default is
// the widest this CPU has, and `SANDGLASS_SIMD=baseline|avx2|avx512` forces one (read by
// run/simulation.cpp into Model::simd, recorded as "simd" in summary.json). Every level gives
// the same bits (-ffp-contract=off; tests/unit/integrate/vector_levels_test.cpp). A build that
// targets AVX2 or more already (SANDGLASS_NATIVE) has one kernel, of the build's level.
#include <string>

#include "sandglass/core/error.hpp"

namespace sg {

enum class VectorLevel : int { baseline = 0, avx2 = 1, avx512 = 2 };
inline constexpr int kVectorLevels = 3;

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__AVX2__)
#define SG_BATCH_DISPATCH 1
#endif

inline const char* vector_level_name(VectorLevel level) {
  switch (level) {
    case VectorLevel::avx2:
      return "avx2";
    case VectorLevel::avx512:
      return "avx512";
    case VectorLevel::baseline:
      break;
  }
  return "baseline";
}

// The levels this CPU and build can run, as a mask: bit l for VectorLevel l.
inline unsigned available_vector_levels() {
#ifdef SG_BATCH_DISPATCH
  static const unsigned mask =
      1u | (__builtin_cpu_supports("avx2") ? 2u : 0u) |
      (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") ? 4u : 0u);
  return mask;
#elif defined(__AVX512F__) && defined(__AVX512VL__) && (defined(__GNUC__) || defined(__clang__))
  return 1u << static_cast<int>(VectorLevel::avx512);
#elif defined(__AVX2__)
  return 1u << static_cast<int>(VectorLevel::avx2);
#else
  return 1u << static_cast<int>(VectorLevel::baseline);
#endif
}

inline bool has_vector_level(unsigned available, VectorLevel level) {
  return (available >> static_cast<int>(level)) & 1u;
}

// The widest level in the mask.
inline VectorLevel widest_vector_level(unsigned available) {
  for (int l = kVectorLevels - 1; l > 0; --l)
    if (has_vector_level(available, static_cast<VectorLevel>(l))) return static_cast<VectorLevel>(l);
  return VectorLevel::baseline;
}

// The level SANDGLASS_SIMD asks for: `asked` is its value (null or empty: the widest available).
// Throws RunError naming the variable, the value and the available levels when the value is no
// level's name or names one that is not available.
inline VectorLevel choose_vector_level(const char* asked, unsigned available) {
  if (!asked || !*asked) return widest_vector_level(available);
  std::string have;
  for (int l = 0; l < kVectorLevels; ++l)
    if (has_vector_level(available, static_cast<VectorLevel>(l)))
      have += (have.empty() ? "" : ", ") + std::string(vector_level_name(static_cast<VectorLevel>(l)));
  const std::string a = asked;
  for (int l = 0; l < kVectorLevels; ++l) {
    const auto level = static_cast<VectorLevel>(l);
    if (a != vector_level_name(level)) continue;
    if (has_vector_level(available, level)) return level;
    throw RunError("SANDGLASS_SIMD=" + a + ": this CPU (or build) cannot run the " + a +
                   " kernels; it has " + have);
  }
  throw RunError("SANDGLASS_SIMD=" + a +
                 ": unknown level (baseline, avx2 or avx512); this CPU (and build) has " + have);
}

}  // namespace sg
