// SPDX-License-Identifier: BSD-3-Clause
// The storage of one arena chunk (octree_storage.hpp): up to a huge page of elements that,
// once the chunk outgrows a small heap buffer, never move again. The chunks used to grow as
// vectors, each step a copy into fresh memory whose pages a fresh process faults in again:
// at Ouster 0.2 m the first chunks' growth was a seventh of `octoray map --backend serial`
// (perf: the copy loop and its page faults).
#pragma once

#include "core/huge_pages.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>

namespace octoray::detail {

template <class T>
class ChunkBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "elements are moved by memcpy and left unwritten by resize");

 public:
  static constexpr std::size_t kMaxSize = kHugePageBytes / sizeof(T);
  /// A small chunk stays on the heap, doubling, up to this many elements: a process may hold
  /// many small trees, and the kernel limits how many mappings it has.
  static constexpr std::size_t kHeapSize = (std::size_t{64} << 10) / sizeof(T);

  ChunkBuffer() = default;
  /// A copy holds its elements as `other` does, but a heap buffer only their room.
  ChunkBuffer(const ChunkBuffer& other) {
    if (other.size_ == 0) return;
    reserve(other.storage_ == Storage::huge_now ? kMaxSize : other.size_);
    std::memcpy(static_cast<void*>(data_), other.data_, other.size_ * sizeof(T));
    size_ = other.size_;
  }
  ChunkBuffer(ChunkBuffer&& other) noexcept { swap(other); }
  ChunkBuffer& operator=(ChunkBuffer other) noexcept {
    swap(other);
    return *this;
  }
  ~ChunkBuffer() { release(); }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }

  /// Room for `count` elements (at most kMaxSize), the ones there kept: on the heap while
  /// `count` is small; else the whole chunk's addresses, mapped once with pages as they are
  /// written; or, asked for kMaxSize, huge pages faulted in now (a chunk that will fill).
  void reserve(std::size_t count) {
    if (count <= capacity_) return;
    ChunkBuffer fresh;
    if (count <= kHeapSize) {
      fresh.data_ = static_cast<T*>(::operator new(count * sizeof(T)));
      fresh.storage_ = Storage::heap;
      fresh.capacity_ = count;
    } else {
      fresh.storage_ = count == kMaxSize ? Storage::huge_now : Storage::on_touch;
      fresh.data_ = static_cast<T*>(map_pages(kMaxSize * sizeof(T), fresh.paging()));
      fresh.capacity_ = kMaxSize;
    }
    take_elements_into(fresh);
  }

  /// Sizes the chunk to `count` elements (at most kMaxSize) without writing any: the caller
  /// writes the new ones. Grows the heap buffer by doubling, then maps the whole chunk.
  void resize(std::size_t count) {
    if (count > capacity_) reserve(count <= kHeapSize ? std::clamp(2 * capacity_, count, kHeapSize) : count);
    size_ = count;
  }

  /// Gives back the room past size(): the elements move to a heap buffer of their size, or,
  /// from huge pages, to a mapping whose untouched pages cost nothing.
  void shrink_to_fit() {
    if (size_ == capacity_ || storage_ == Storage::on_touch) return;
    ChunkBuffer fresh;
    if (size_ > 0) fresh.reserve(size_);
    take_elements_into(fresh);
  }

  /// The memory the chunk holds: a page-on-touch mapping only the pages its elements fill.
  std::size_t memory_bytes() const {
    if (storage_ == Storage::on_touch) return whole_pages(size_ * sizeof(T));
    if (storage_ == Storage::huge_now) return kHugePageBytes;
    return capacity_ * sizeof(T);
  }

 private:
  enum class Storage { none, heap, on_touch, huge_now };

  Paging paging() const { return storage_ == Storage::huge_now ? Paging::huge_now : Paging::on_touch; }

  void take_elements_into(ChunkBuffer& fresh) {
    if (size_ > 0) std::memcpy(static_cast<void*>(fresh.data_), data_, size_ * sizeof(T));
    fresh.size_ = size_;
    swap(fresh);
  }

  void swap(ChunkBuffer& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
    std::swap(storage_, other.storage_);
  }

  void release() {
    if (storage_ == Storage::heap) ::operator delete(data_);
    if (storage_ == Storage::on_touch || storage_ == Storage::huge_now) unmap_pages(data_, kMaxSize * sizeof(T));
  }

  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
  Storage storage_ = Storage::none;
};

}  // namespace octoray::detail
