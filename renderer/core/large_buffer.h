#pragma once
// Large frame buffers (read-back targets, encoder output) are fresh memory: without help the
// kernel maps them 4 KiB at a time, one page fault each (on this VM ~40 ms for a 33 MB 1080p
// float target). resize_large() asks for transparent huge pages before the first touch.
#include <cstdint>
#include <vector>

#include <sys/mman.h>

namespace tpps {

/// Reserves room for `n` elements in an empty `v` without touching it (for appending: no zero
/// fill), advised like resize_large.
template <class T>
void reserve_large(std::vector<T>& v, std::size_t n) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::size_t bytes = n * sizeof(T);
  if (v.capacity() >= n) return;
  v.reserve(n);
  if (bytes < (std::size_t{4} << 20)) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + bytes) & ~(kHuge - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

/// Resizes `v` to `n` (value-initialized) elements; a buffer of 4 MiB or more is advised to
/// use huge pages (madvise MADV_HUGEPAGE, where the kernel allows it) before it is touched.
template <class T>
void resize_large(std::vector<T>& v, std::size_t n) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::size_t bytes = n * sizeof(T);
  if (bytes >= (std::size_t{4} << 20) && v.capacity() < n) {
    v.reserve(n);
    const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
    const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + bytes) & ~(kHuge - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
  v.resize(n);
}

}  // namespace tpps
