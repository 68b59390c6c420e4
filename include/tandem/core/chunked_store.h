#pragma once
// A growing sequence of large objects (the RTS recorder's ~11 kB boundaries, thousands per hour of data)
// stored in chunks of kChunk elements: elements never move, growing never copies, and each chunk is
// advised to transparent huge pages (huge_pages.h), so that filling it costs a few page faults instead
// of one per 4 KiB. Elements are default-initialized in place (no zero-fill of the whole object, as
// std::deque::emplace_back()'s value-initialization does), and only as they are added: a chunk's unused
// tail is never touched.
#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "tandem/core/huge_pages.h"

namespace tandem {

template <typename T, std::size_t kChunk>
class ChunkedStore {
  static_assert(kChunk > 0);

 public:
  ChunkedStore() = default;
  ChunkedStore(const ChunkedStore&) = delete;
  ChunkedStore& operator=(const ChunkedStore&) = delete;
  ChunkedStore(ChunkedStore&& other) noexcept : chunks_(std::move(other.chunks_)), size_(other.size_) {
    other.chunks_.clear();
    other.size_ = 0;
  }
  ChunkedStore& operator=(ChunkedStore&& other) noexcept {
    if (this != &other) {
      destroyAll();
      chunks_ = std::move(other.chunks_);
      size_ = other.size_;
      other.chunks_.clear();
      other.size_ = 0;
    }
    return *this;
  }
  ~ChunkedStore() { destroyAll(); }

  // A new element at the end, default-initialized; the reference stays valid while the store lives.
  T& emplace_back() {
    if (size_ == chunks_.size() * kChunk) {
      std::unique_ptr<void, Free> chunk(::operator new(kBytes, kAlign));  // owned before the vector grows
      adviseHugePages(chunk.get(), kBytes);
      chunks_.push_back(std::move(chunk));
    }
    T* element = new (slot(size_)) T;
    ++size_;
    return *element;
  }

  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return *std::launder(reinterpret_cast<T*>(slot(i))); }
  const T& operator[](std::size_t i) const { return *std::launder(reinterpret_cast<const T*>(slot(i))); }

 private:
  // Chunks of 2 MiB or more start on a 2 MiB boundary, so that all of them can be huge pages.
  static constexpr std::size_t kBytes = sizeof(T) * kChunk;
  static constexpr std::align_val_t kAlign{kBytes >= kHugePageBytes ? kHugePageBytes : alignof(T)};
  struct Free {
    void operator()(void* p) const { ::operator delete(p, kAlign); }
  };
  void destroyAll() {
    for (std::size_t i = size_; i-- > 0;) (*this)[i].~T();
    size_ = 0;
  }
  void* slot(std::size_t i) const { return static_cast<T*>(chunks_[i / kChunk].get()) + i % kChunk; }

  std::vector<std::unique_ptr<void, Free>> chunks_;
  std::size_t size_ = 0;
};

}  // namespace tandem
