// Large buffers backed by transparent huge pages where the kernel allows it (Linux
// madvise mode, Debian's default). The chains read the per-vertex arrays at random, and a
// fresh output of millions of points is written once: with 4 KiB pages both are dominated
// by TLB misses and page faults, which huge pages mostly remove.
// Memory from AllocateLarge is released with std::free, so VTK arrays can own it
// (VTK_DATA_ARRAY_FREE).
#ifndef LargeAllocation_h
#define LargeAllocation_h

#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace metropolis
{

/// A huge page (Linux, x86-64) and the smallest allocation AllocateLarge backs with them:
/// half a huge page. On the development VM a 4 KiB page's fault costs about 10 us, 2.5 ms a
/// MB, where a huge page's costs its zeroing, about 0.3 ms a MB, so from 1 MiB a huge page
/// is cheaper even rounded up (the blocks' 2 MB tables and the alias table's 1-2 MB arrays
/// at 512^3: 13-17% off the set-up, issue 28, stop 43; at most 1 MiB more a buffer).
constexpr std::size_t HugePageBytes = std::size_t(2) << 20;
constexpr std::size_t LargeAllocationMinimum = HugePageBytes / 2;

/// The bytes AllocateLarge takes for `bytes` of at least LargeAllocationMinimum: whole huge
/// pages.
constexpr std::size_t LargeAllocationSize(std::size_t bytes)
{
  return (bytes + HugePageBytes - 1) / HugePageBytes * HugePageBytes;
}

/// At least `bytes` bytes, aligned to 2 MiB and advised for huge pages when large; free
/// with std::free. Throws std::bad_alloc on failure.
inline void* AllocateLarge(std::size_t bytes)
{
  constexpr std::size_t huge = HugePageBytes;
  void* p = nullptr;
  if (bytes >= LargeAllocationMinimum)
  {
    const std::size_t rounded = LargeAllocationSize(bytes);
    if (posix_memalign(&p, huge, rounded) != 0)
    {
      throw std::bad_alloc();
    }
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return p;
  }
  p = std::malloc(bytes > 0 ? bytes : 1);
  if (!p)
  {
    throw std::bad_alloc();
  }
  return p;
}

/// A std::allocator that uses AllocateLarge.
template<class T>
struct LargeAllocator
{
  using value_type = T;
  LargeAllocator() = default;
  template<class U>
  LargeAllocator(const LargeAllocator<U>&) noexcept
  {
  }
  T* allocate(std::size_t n) { return static_cast<T*>(AllocateLarge(n * sizeof(T))); }
  /// New elements from resize() or a sized constructor are default-initialised, not
  /// zeroed: the kernel already zeroes fresh pages, and a second pass over gigabytes costs
  /// as much again (every buffer kept in a LargeVector is written in full before it is
  /// read; assign(n, value) still writes value).
  template<class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value)
  {
    ::new (static_cast<void*>(p)) U;
  }
  template<class U, class... Args>
  void construct(U* p, Args&&... args)
  {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template<class U>
  bool operator==(const LargeAllocator<U>&) const noexcept
  {
    return true;
  }
  template<class U>
  bool operator!=(const LargeAllocator<U>&) const noexcept
  {
    return false;
  }
};

/// A vector for the per-vertex and per-cell arrays (huge pages when large).
template<class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

} // namespace metropolis

#endif
