#pragma once
// Internal to the io module: AtomicTextFile's side of tandem/io/pending_files.h.
#include <string>

namespace tandem::io::detail {

// Records a temporary being written; returns its slot, or -1 when the table is
// full (the file is then written as usual, only not removed on a signal).
int registerPendingTemporary(const std::string& path) noexcept;
// Forgets the slot (after the temporary was renamed or removed).
void releasePendingTemporary(int slot) noexcept;

}  // namespace tandem::io::detail
