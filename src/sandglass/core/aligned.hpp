#pragma once
// An allocator whose blocks start on a cache line (64 bytes), for arrays of records that are one
// line long (state/state.hpp: the contact history): each record is then one line to load, not
// two, while the record type keeps its natural alignment.
#include <cstddef>
#include <new>

namespace sg {

inline constexpr std::size_t kCacheLine = 64;

template <class T>
struct LineAligned {
  using value_type = T;
  LineAligned() = default;
  template <class U>
  LineAligned(const LineAligned<U>&) {}  // NOLINT: rebinding is implicit by design
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kCacheLine}));
  }
  void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{kCacheLine}); }
  template <class U>
  bool operator==(const LineAligned<U>&) const {
    return true;
  }
};

}  // namespace sg
