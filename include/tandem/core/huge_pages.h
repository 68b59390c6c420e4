#pragma once
// Asks the kernel to back a large buffer with transparent huge pages (Linux madvise MADV_HUGEPAGE):
// one page fault per 2 MiB instead of 512. A log's sample buffers are written once, front to back, so
// on a machine whose THP mode is "madvise" (Debian's default) their page faults are most of the cost of
// filling them (a 600 s, 200 Hz log: 4 480 faults per `tandem run -e ekf`, ~2 µs each in a VM). Only the
// 2 MiB-aligned pages inside [data, data + bytes) are advised; a hint, never an error: the memory and its
// contents are the same with or without it (a no-op where THP is "always", "never", or not Linux).
#include <cstddef>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tandem {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

inline void adviseHugePages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = kHugePageBytes;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (data == nullptr || end <= begin) return;
  (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// The same for a container's reserved storage (std::vector after reserve()).
template <typename Vector>
void adviseHugePages(const Vector& v) {
  adviseHugePages(v.data(), v.capacity() * sizeof(typename Vector::value_type));
}

}  // namespace tandem
