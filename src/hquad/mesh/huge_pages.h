#pragma once
// Storage for the field stage's large arrays (multigrid matrices and
// vectors, assembly scratch, the gradient), kept below field/ so that any
// stage can use it (docs/PERFORMANCE.md says why the other stages do not).
// Advised 2 MiB pages make first-touch page faults 512 times rarer and shorten
// TLB walks. All of it is advice to the kernel: where transparent huge pages
// are off or unsupported it changes nothing, and it never changes the
// contents of a buffer.
#include <cstddef>
#include <new>
#include <vector>

namespace hquad::detail {

/// Blocks of 2 MiB or more are 2 MiB-aligned and advised for transparent huge
/// pages (madvise(MADV_HUGEPAGE)); smaller blocks use operator new.
void* allocate_large(std::size_t bytes);
void deallocate_large(void* p, std::size_t bytes) noexcept;
/// The same advice for a buffer someone else allocated (an Eigen matrix, a
/// std::vector) before it is first written; only whole pages inside it are
/// advised. Harmless where THP is off; never changes the contents.
void advise_huge_pages(void* p, std::size_t bytes) noexcept;

template <class T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <class U>
  LargeAllocator(const LargeAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
    return static_cast<T*>(allocate_large(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_large(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const LargeAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LargeAllocator<U>&) const noexcept {
    return false;
  }
};

/// A vector whose every allocation of 2 MiB or more is advised.
template <class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

}  // namespace hquad::detail
