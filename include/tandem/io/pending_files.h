#pragma once
// The temporaries of the files being written ("<path>.tmp", renamed onto
// <path> on commit), so that a signal handler can remove them: an interrupted
// run leaves neither a partial final file nor a partial temporary.
//
// The library never installs handlers (the apps decide); it only keeps the
// list. Up to kMaxPendingFiles temporaries are tracked at once (more are
// written as usual, just not removed on a signal).
#include <cstddef>

namespace tandem::io {

inline constexpr std::size_t kMaxPendingFiles = 64;

// Removes every temporary still being written. Async-signal-safe (unlink over
// a fixed table of atomics), so it may be called from a signal handler.
void removePendingTemporaries() noexcept;

// Number of temporaries being written now (for tests).
std::size_t pendingTemporaryCount() noexcept;

}  // namespace tandem::io
