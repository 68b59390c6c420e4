#include "text_writer.h"

#include <pthread.h>
#include <unistd.h>

#include <csignal>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <utility>

#include "pending_files_registry.h"

namespace tandem::io::detail {

Result<AtomicTextFile> AtomicTextFile::open(const std::string& path) {
  AtomicTextFile out;
  out.path_ = path;
  // The termination signals wait while the temporary is created and recorded: a handler that runs
  // in between would miss it (a left-over temporary).
  sigset_t termination, previous;
  sigemptyset(&termination);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&termination, s);
  pthread_sigmask(SIG_BLOCK, &termination, &previous);
  // "x": created exclusively (C11 / glibc), so no existing file is ever replaced by the temporary.
  int open_errno = 0;
  for (int k = 0; k < 100 && out.file_ == nullptr; ++k) {
    out.tmp_path_ = k == 0 ? path + ".tmp" : path + "." + std::to_string(::getpid()) + "-" + std::to_string(k) + ".tmp";
    out.file_ = std::fopen(out.tmp_path_.c_str(), "wbx");
    open_errno = errno;
    if (out.file_ == nullptr && open_errno != EEXIST) break;
  }
  if (out.file_ != nullptr) out.pending_slot_ = registerPendingTemporary(out.tmp_path_);
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (out.file_ == nullptr) {
    return fileError(path, 0, std::string("cannot open for writing (") + std::strerror(open_errno) + ")");
  }
  out.buffer_.reserve(kFlushBytes + 4096);
  return out;
}

AtomicTextFile::AtomicTextFile(AtomicTextFile&& other) noexcept
    : path_(std::move(other.path_)),
      tmp_path_(std::move(other.tmp_path_)),
      file_(std::exchange(other.file_, nullptr)),
      buffer_(std::move(other.buffer_)),
      failed_(other.failed_),
      pending_slot_(std::exchange(other.pending_slot_, -1)) {}

AtomicTextFile& AtomicTextFile::operator=(AtomicTextFile&& other) noexcept {
  if (this != &other) {
    discard();
    path_ = std::move(other.path_);
    tmp_path_ = std::move(other.tmp_path_);
    file_ = std::exchange(other.file_, nullptr);
    buffer_ = std::move(other.buffer_);
    failed_ = other.failed_;
    pending_slot_ = std::exchange(other.pending_slot_, -1);
  }
  return *this;
}

AtomicTextFile::~AtomicTextFile() { discard(); }

void AtomicTextFile::discard() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  file_ = nullptr;
  std::remove(tmp_path_.c_str());
  releasePendingTemporary(std::exchange(pending_slot_, -1));
}

void AtomicTextFile::flush() {
  if (file_ == nullptr || buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) failed_ = true;
  buffer_.clear();
}

void AtomicTextFile::appendExact(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  buffer_.append(text, result.ptr);
}

void AtomicTextFile::appendFixed(double value, int decimals) {
  // Fast path: scale to an integer and print its digits (libstdc++ 12's fixed
  // to_chars costs ~10x more). Exact to the last printed digit up to one ulp of
  // value * 10^decimals, far below the printed resolution.
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9,
                                      1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16};
  if (decimals >= 0 && decimals <= 16 && std::isfinite(value) &&
      std::abs(value) * kPow10[decimals] < 9e15) {
    const double scaled_value = value * kPow10[decimals];
    // Round half away from zero without the libm call.
    const long long scaled = static_cast<long long>(scaled_value < 0 ? scaled_value - 0.5 : scaled_value + 0.5);
    unsigned long long magnitude = static_cast<unsigned long long>(scaled < 0 ? -scaled : scaled);
    // Two digits per division (the classic 00..99 table).
    static constexpr char kPairs[] =
        "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
        "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
        "8081828384858687888990919293949596979899";
    char text[32];
    char* p = text + sizeof(text);
    int i = 0;
    for (; i + 1 < decimals; i += 2) {
      const unsigned pair = static_cast<unsigned>(magnitude % 100);
      magnitude /= 100;
      *--p = kPairs[2 * pair + 1];
      *--p = kPairs[2 * pair];
    }
    if (i < decimals) {
      *--p = static_cast<char>('0' + magnitude % 10);
      magnitude /= 10;
    }
    if (decimals > 0) *--p = '.';
    do {
      *--p = static_cast<char>('0' + magnitude % 10);
      magnitude /= 10;
    } while (magnitude > 0);
    if (scaled < 0) *--p = '-';
    buffer_.append(p, static_cast<std::size_t>(text + sizeof(text) - p));
    return;
  }
  char text[64];
  const auto result =
      std::to_chars(text, text + sizeof(text), value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) {  // |value| too large for the buffer: not a navigation value
    appendExact(value);
    return;
  }
  buffer_.append(text, result.ptr);
}

void AtomicTextFile::appendSeconds(Timestamp t) {
  std::int64_t ns = t.ns();
  if (ns < 0) {
    buffer_.push_back('-');
    ns = -ns;
  }
  appendInt(static_cast<long long>(ns / kNanosecondsPerSecond));
  char frac[10];
  std::int64_t rest = ns % kNanosecondsPerSecond;
  for (int k = 8; k >= 0; --k) {
    frac[k] = static_cast<char>('0' + rest % 10);
    rest /= 10;
  }
  int keep = 9;
  while (keep > 3 && frac[keep - 1] == '0') --keep;
  buffer_.push_back('.');
  buffer_.append(frac, static_cast<std::size_t>(keep));
}

void AtomicTextFile::appendInt(long long value) {
  char text[24];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  buffer_.append(text, result.ptr);
}

Status AtomicTextFile::commit() {
  if (file_ == nullptr) return fileError(path_, 0, "already committed or never opened");
  flush();
  if (std::fflush(file_) != 0) failed_ = true;
  if (std::ferror(file_) != 0) failed_ = true;
  const int close_result = std::fclose(file_);
  file_ = nullptr;
  if (close_result != 0) failed_ = true;
  if (failed_) {
    std::remove(tmp_path_.c_str());
    releasePendingTemporary(std::exchange(pending_slot_, -1));
    return fileError(path_, 0, "write failed (disk full?); nothing written");
  }
  const bool renamed = std::rename(tmp_path_.c_str(), path_.c_str()) == 0;
  const std::string reason = renamed ? "" : std::strerror(errno);
  if (!renamed) std::remove(tmp_path_.c_str());
  releasePendingTemporary(std::exchange(pending_slot_, -1));
  if (!renamed) return fileError(path_, 0, "cannot replace the file (" + reason + "); nothing written");
  return Ok{};
}

std::string exactText(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

}  // namespace tandem::io::detail
