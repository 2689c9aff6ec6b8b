// core/aligned.hpp: LineVector storage starts on a cache line, and a large block on a huge-page
// boundary, whatever the element type; contents survive growth across that threshold.
#include "sandglass/core/aligned.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "sandglass/state/state.hpp"

namespace sg {
namespace {

uintptr_t address(const void* p) { return reinterpret_cast<uintptr_t>(p); }

TEST(LineAligned, SmallBlocksStartOnACacheLine) {
  for (int n : {1, 3, 17, 1000}) {
    LineVector<char> c(n);
    LineVector<double> d(n);
    EXPECT_EQ(address(c.data()) % kCacheLine, 0u) << n;
    EXPECT_EQ(address(d.data()) % kCacheLine, 0u) << n;
  }
}

TEST(LineAligned, LargeBlocksStartOnAHugePageAndKeepTheirContents) {
  LineVector<double> v;
  const size_t n = kHugePage / sizeof(double) * 3 + 7;  // grows across the threshold
  for (size_t q = 0; q < n; ++q) v.push_back(static_cast<double>(q));
  EXPECT_GE(v.capacity() * sizeof(double), kHugePage);
  EXPECT_EQ(address(v.data()) % kHugePage, 0u);
  for (size_t q = 0; q < n; q += 4099) ASSERT_EQ(v[q], static_cast<double>(q)) << q;
  EXPECT_EQ(v.back(), static_cast<double>(n - 1));
}

TEST(LineAligned, ContactHistoriesAreOneLineEach) {
  static_assert(sizeof(contact::ContactHistory) == kCacheLine);
  Contacts c;
  for (size_t n : {size_t{5}, size_t{40000}}) {  // below and above the huge-page threshold
    c.resize(n);
    EXPECT_EQ(address(c.history.data()) % kCacheLine, 0u) << n;
    EXPECT_EQ(address(c.delta.data()) % kCacheLine, 0u) << n;
  }
}

}  // namespace
}  // namespace sg
