#include "tandem/io/pending_files.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>

#include "pending_files_registry.h"

namespace tandem::io {
namespace {

// A slot is free (kFree), being filled or emptied by its owner (kBusy), or
// holds a path a signal handler may unlink (kReady). Handlers only read kReady
// slots, so they never see a half-written path.
constexpr int kFree = 0;
constexpr int kBusy = 1;
constexpr int kReady = 2;
constexpr std::size_t kMaxPath = 4096;

struct Slot {
  std::atomic<int> state{kFree};
  char path[kMaxPath] = {};
};

std::array<Slot, kMaxPendingFiles>& slots() {
  static std::array<Slot, kMaxPendingFiles> table;  // the one process-wide table (signals need it)
  return table;
}

}  // namespace

namespace detail {

int registerPendingTemporary(const std::string& path) noexcept {
  if (path.size() + 1 > kMaxPath) return -1;
  auto& table = slots();
  for (std::size_t i = 0; i < table.size(); ++i) {
    int expected = kFree;
    if (table[i].state.compare_exchange_strong(expected, kBusy)) {
      std::memcpy(table[i].path, path.c_str(), path.size() + 1);
      table[i].state.store(kReady);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void releasePendingTemporary(int slot) noexcept {
  if (slot < 0 || static_cast<std::size_t>(slot) >= kMaxPendingFiles) return;
  slots()[static_cast<std::size_t>(slot)].state.store(kFree);
}

}  // namespace detail

void removePendingTemporaries() noexcept {
  for (Slot& slot : slots()) {
    if (slot.state.load() == kReady) ::unlink(slot.path);
  }
}

std::size_t pendingTemporaryCount() noexcept {
  std::size_t n = 0;
  for (const Slot& slot : slots()) n += slot.state.load() == kReady ? 1 : 0;
  return n;
}

}  // namespace tandem::io
