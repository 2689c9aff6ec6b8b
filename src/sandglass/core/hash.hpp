#pragma once
// FNV-1a over bytes: state hashes, checkpoint checksums, geometry fingerprints.
#include <cstddef>
#include <cstdint>

namespace sg {

inline constexpr uint64_t kFnvOffset = 1469598103934665603ull;

// Mix n bytes at data into h.
inline void fnv1a(uint64_t& h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
}

}  // namespace sg
