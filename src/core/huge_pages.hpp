// SPDX-License-Identifier: BSD-3-Clause
// Transparent huge pages for the few large buffers a scan fills: the octree's node chunks
// and the per-scan update list. A fresh process touches them page by page, and at 4 KiB a
// page the first scans of `octoray map` spent as long in page faults as in traversal
// (65,000 faults at Ouster 0.1 m). Linux's default THP mode is `madvise`, so they must be
// asked for; elsewhere the advice is a no-op.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace octoray::detail {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;
inline constexpr std::size_t kPageBytes = 4096;

/// `bytes` rounded up to whole 4 KiB pages.
inline constexpr std::size_t whole_pages(std::size_t bytes) { return (bytes + kPageBytes - 1) & ~(kPageBytes - 1); }

/// Asks the kernel to back the whole huge pages inside [data, data + bytes) with huge
/// pages. Only pages not touched yet benefit, so call it before the first write.
inline void advise_huge_pages(void* data, std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHugePageBytes - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // advice only
#else
  (void)data;
  (void)bytes;
#endif
}

/// How a mapping gets its pages.
enum class Paging {
  on_touch,  ///< 4 KiB pages as they are first written: memory only for what is used
  huge_now,  ///< huge pages, faulted in at once: for memory that is all written soon
};

/// `bytes` of zeroed memory that starts on a huge page. Mapped, not taken from malloc:
/// glibc gives a freed block's pages back (the main heap is trimmed) or grows and shrinks a
/// thread's heap around it (mprotect, then madvise), and a tree whose chunks were allocated
/// by TBB workers spent more time in those calls than in copying (from_octomap on 2 threads:
/// 40-58 ms of system time a copy, against 3 ms on 1).
inline void* map_pages(std::size_t bytes, Paging paging) {
#if defined(MADV_HUGEPAGE)
  const std::size_t mapped = whole_pages(bytes);
  const std::size_t span = mapped + kHugePageBytes;  // room to start on a huge page
  void* raw = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto begin = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t first = (begin + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  if (first > begin) munmap(raw, first - begin);
  if (begin + span > first + mapped) munmap(reinterpret_cast<void*>(first + mapped), begin + span - first - mapped);
  void* data = reinterpret_cast<void*>(first);
  if (paging == Paging::on_touch) return data;
  advise_huge_pages(data, bytes);
#if defined(MADV_POPULATE_WRITE)
  // Faulted in now, by one call (Linux 5.14 and later; advice only): threads that took
  // the huge pages of one mapping one fault at a time ran one after the other
  // (from_octomap on 2 threads: 28-46 ms -> 22 ms).
  madvise(data, mapped, MADV_POPULATE_WRITE);
#endif
  return data;
#else
  (void)paging;
  return ::operator new(bytes, std::align_val_t(kHugePageBytes));
#endif
}

inline void unmap_pages(void* data, std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
  munmap(data, bytes);
#else
  (void)bytes;
  ::operator delete(data, std::align_val_t(kHugePageBytes));
#endif
}

/// Gives `v` room for `count` elements, in memory advised for huge pages when it is large.
template <class T, class Allocator>
void reserve_with_huge_pages(std::vector<T, Allocator>& v, std::size_t count) {
  if (v.capacity() >= count) return;
  std::vector<T, Allocator> fresh;
  fresh.reserve(count);
  advise_huge_pages(fresh.data(), count * sizeof(T));
  fresh.insert(fresh.end(), v.begin(), v.end());
  v.swap(fresh);
}

}  // namespace octoray::detail
