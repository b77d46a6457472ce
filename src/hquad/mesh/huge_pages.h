#pragma once
// Storage for the pipeline's large arrays (per-vertex, per-face and
// per-halfedge data of a big mesh, the solver's matrices, the proximity
// grid's segments). First-touch page faults are very expensive on some
// machines (about 10 us a 4 KiB page on the VM of docs/PERFORMANCE.md), and a
// 1M-vertex run touches hundreds of MiB of fresh memory; huge pages make
// those faults 512 times rarer and shorten TLB walks. All of it is advice to
// the kernel: where transparent huge pages are off or unsupported it changes
// nothing, and it never changes the contents of a buffer.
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

/// Gives an empty std::vector room for n elements and advises that room
/// before anything is written to it, so a resize() or assign() to at most n
/// that follows faults it in as huge pages.
template <class T, class A>
void reserve_huge(std::vector<T, A>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

/// A std::vector of `n` copies of `value` whose buffer was advised before the
/// fill (std::vector's own constructor writes the buffer as it allocates it).
template <class T>
std::vector<T> huge_vector(std::size_t n, const T& value = T()) {
  std::vector<T> v;
  reserve_huge(v, n);
  v.assign(n, value);
  return v;
}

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
  bool operator==(const LargeAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const LargeAllocator<U>&) const noexcept { return false; }
};

/// A vector whose every reallocation of 2 MiB or more is advised (a buffer
/// that grows, as the proximity grid's segments do, is faulted in afresh on
/// every doubling).
template <class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

}  // namespace hquad::detail
