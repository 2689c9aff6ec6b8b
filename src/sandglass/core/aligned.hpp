#pragma once
// An allocator whose blocks start on a cache line (64 bytes), for arrays of records that are one
// line long (state/state.hpp: the contact history): each record is then one line to load, not
// two, while the record type keeps its natural alignment. A block of a huge page or more starts on
// a 2 MiB boundary, and its whole 2 MiB pages are marked for transparent huge pages (Debian's
// kernels run them in `madvise` mode: none unless asked). The records of a large bed are read
// in an order that no 4 KiB translation buffer covers.
#include <cstddef>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace sg {

inline constexpr std::size_t kCacheLine = 64;
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

template <class T>
struct LineAligned {
  using value_type = T;
  LineAligned() = default;
  template <class U>
  LineAligned(const LineAligned<U>&) {}  // NOLINT: rebinding is implicit by design
  static std::align_val_t alignment(std::size_t bytes) {
    return std::align_val_t{bytes >= kHugePage ? kHugePage : kCacheLine};
  }
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    void* p = ::operator new (bytes, alignment(bytes));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= kHugePage) madvise(p, bytes / kHugePage * kHugePage, MADV_HUGEPAGE);  // a hint
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) { ::operator delete (p, alignment(n * sizeof(T))); }
  template <class U>
  bool operator==(const LineAligned<U>&) const {
    return true;
  }
};

template <class T>
using LineVector = std::vector<T, LineAligned<T>>;

}  // namespace sg
