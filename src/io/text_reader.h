#pragma once
// Internal to the io module: the one line reader, field splitter and number
// parser shared by every text reader (IMU, GNSS, trajectories).
//
// Fields are separated by whitespace runs or by single commas (whitespace
// around a comma is trimmed), so "1, 2,3" and "1 2 3" both give three fields,
// and "1,,3" gives an EMPTY second field (reported, never skipped).
// Numbers are parsed with std::from_chars over the whole field; times are
// parsed from the decimal text straight into integer nanoseconds (exact).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "tandem/core/result.h"
#include "tandem/core/time.h"
#include "tandem/io/read_report.h"

namespace tandem::io::detail {

// A text file read in 256 KiB blocks and iterated line by line (1-based line
// numbers). A returned line stays valid until the next call to next().
// (Blocks, not the whole file: a 100 MB log would otherwise cost a 100 MB
// allocation whose page faults take longer than the parsing.)
class LineReader {
 public:
  // Fails with "path: cannot open (reason)".
  static Result<LineReader> open(const std::string& path);

  // Next line without its terminator ('\n', "\r\n"); false at the end or on
  // a read error (then readFailed()).
  bool next(std::string_view& line);
  // Steps back one line, so that next() returns it again (once).
  void unread();
  // Back to the first line.
  void rewind();
  // The file offset of the line next() returned last, and of the byte after it (its terminator included).
  std::size_t lineOffset() const { return buffer_offset_ + line_start_; }
  std::size_t consumedOffset() const { return buffer_offset_ + begin_; }
  // One more line counted (for lines read elsewhere: TailRows).
  void countLine() { ++line_number_; }
  // Continues at file offset `offset` (the start of a line) as if `lines_before` lines preceded it;
  // the line terminator stays the one found at the start (for a reader that read nothing yet: '\n').
  // False when the file cannot be positioned there.
  bool seek(std::size_t offset, long lines_before);
  bool readFailed() const { return read_failed_; }
  std::size_t sizeBytes() const { return size_bytes_; }  // for reserve() estimates
  long lineNumber() const { return line_number_; }
  const std::string& path() const { return path_; }

  // "path:line: what" for the current line.
  Error error(const std::string& what) const { return fileError(path_, line_number_, what); }
  Error errorAt(long line, const std::string& what) const { return fileError(path_, line, what); }
  std::string where() const { return path_ + ":" + std::to_string(line_number_); }

 private:
  struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  LineReader() = default;
  bool refill();  // false at the end of the file

  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string buffer_;
  std::size_t begin_ = 0;  // unconsumed data is buffer_[begin_, end_)
  std::size_t end_ = 0;
  std::size_t line_start_ = 0;
  std::size_t buffer_offset_ = 0;  // the file offset of buffer_[0]
  bool can_unread_ = false;
  bool at_file_start_ = true;
  bool eof_ = false;
  bool read_failed_ = false;
  char terminator_ = '\n';  // '\r' for a file with CR-only line ends
  std::size_t size_bytes_ = 0;
  long line_number_ = 0;
};

// True for empty / whitespace-only lines.
bool isBlank(std::string_view line);
// True for lines whose first non-blank character is '#' or '%'.
bool isComment(std::string_view line);

// Splits a line into fields (see the header comment). `fields` is reused.
void splitFields(std::string_view line, std::vector<std::string_view>& fields);

// Whole-field parses; nullopt when the field is not entirely a number.
// parseDouble accepts nan/inf (callers check finiteness where required).
std::optional<double> parseDouble(std::string_view field);
std::optional<std::int64_t> parseTimeNs(std::string_view field);

// The text with control and non-ASCII bytes as \xNN (safe to print).
std::string printable(std::string_view text);
// Quotes a field for an error message (printable, shortened if long).
std::string quoted(std::string_view field);

// Reads `count` finite numbers from fields[first .. first+count) into out.
// On failure returns the message "expected a finite number in column N
// (<name>), found '<text>'" (columns are 1-based).
std::optional<std::string> parseFiniteColumns(const std::vector<std::string_view>& fields,
                                              std::size_t first, std::size_t count,
                                              const char* const* names, double* out);

// Reads a data row of exactly 1 + count whitespace-separated fields, a time and `count` finite
// numbers, without splitting it: true when the line is exactly that (then t_ns and values are what
// parseTimeNs and parseFiniteColumns give for the fields the splitter finds); false for anything else
// (commas, other field counts, blank and comment lines, text the general path reports).
bool parseTimeAndFiniteNumbers(std::string_view line, std::size_t count, std::int64_t& t_ns, double* values);

// Iterates the data rows from the reader's position: blank lines are skipped,
// '#'/'%' lines are counted in report.comment_lines, every data row must have
// at least min_fields fields and as many as the first data row. on_row(fields)
// returns an error to stop. Returns the first error, if any; `layout` names
// the expected columns in messages.
// fast_row(line, error) may take a row first (returning true, with error set when the row is bad)
// while the rows have fast_fields fields; a row it leaves (false) goes through the splitter and on_row.
template <typename FastRow, typename OnRow>
std::optional<Error> forEachDataRow(LineReader& reader, ReadReport& report, std::size_t min_fields,
                                    const char* layout, std::size_t fast_fields, FastRow&& fast_row,
                                    OnRow&& on_row) {
  std::string_view line;
  std::vector<std::string_view> fields;
  std::size_t expected_fields = 0;
  long first_line = 0;
  while (reader.next(line)) {
    if (fast_fields >= min_fields && (expected_fields == 0 || expected_fields == fast_fields)) {
      std::optional<Error> error;
      if (fast_row(line, error)) {
        if (error) return error;
        if (expected_fields == 0) {
          expected_fields = fast_fields;
          first_line = reader.lineNumber();
        }
        ++report.rows;
        continue;
      }
    }
    if (isBlank(line)) continue;
    if (isComment(line)) {
      ++report.comment_lines;
      continue;
    }
    splitFields(line, fields);
    if (expected_fields == 0) {
      if (fields.size() < min_fields) {
        return reader.error("expected at least " + std::to_string(min_fields) + " columns (" +
                            layout + "), found " + std::to_string(fields.size()));
      }
      expected_fields = fields.size();
      first_line = reader.lineNumber();
    } else if (fields.size() != expected_fields) {
      return reader.error("expected " + std::to_string(expected_fields) + " columns (as on line " +
                          std::to_string(first_line) + "), found " + std::to_string(fields.size()));
    }
    if (std::optional<Error> error = on_row(fields)) return error;
    ++report.rows;
  }
  if (reader.readFailed()) return reader.error("read error after this line");
  return std::nullopt;
}

template <typename OnRow>
std::optional<Error> forEachDataRow(LineReader& reader, ReadReport& report, std::size_t min_fields,
                                    const char* layout, OnRow&& on_row) {
  return forEachDataRow(reader, report, min_fields, layout, 0,
                        [](std::string_view, std::optional<Error>&) { return false; }, on_row);
}

// Checks values[0 .. count) > 0 (they are finite already); columns are
// 1-based, starting at first_column. Message: "expected a positive <what> in
// column N (<name>), found <value>".
std::optional<std::string> checkPositive(const double* values, std::size_t first_column,
                                         std::size_t count, const char* const* names,
                                         const char* what);

// Formats a time in seconds for messages ("243261.854").
std::string formatSeconds(Timestamp t);

// The time checks shared by the IMU readers: strictly increasing times, and
// intervals longer than 1.5 nominal periods counted as gaps with a note
// (nominal_rate_hz = 0: order check only, for GNSS and trajectories).
class TimeSequenceChecker {
 public:
  TimeSequenceChecker(const LineReader& reader, double nominal_rate_hz, ReadReport& report);
  // Error if t does not increase; records a gap otherwise when the interval is long.
  std::optional<Error> check(Timestamp t);
  void finish();  // adds the summary note for gaps beyond the listed ones

 private:
  const LineReader& reader_;
  ReadReport& report_;
  std::int64_t gap_threshold_ns_;
  double nominal_period_s_;
  std::optional<Timestamp> last_;
  long last_line_ = 0;
};

// The rows parseTimeAndFiniteNumbers(line, count) takes at the end of a file, read on a second thread
// while the caller reads the beginning: from the first line after `split` (the last min(half,
// max_bytes) of the file) up to the first line it does not take, or the end of the file. The
// caller, reaching startOffset() with its own reader, uses the rows instead of reading them, then
// continues at stopOffset(): the same rows, values and line numbers as reading every line itself.
class TailRows {
 public:
  TailRows(const std::string& path, std::size_t size_bytes, std::size_t count, std::size_t max_bytes);
  ~TailRows();
  TailRows(const TailRows&) = delete;
  TailRows& operator=(const TailRows&) = delete;

  std::size_t startOffset() const { return start_; }  // known at construction
  // Waits for the thread. False when it could not read or never started (the caller reads on by itself).
  bool wait();
  std::size_t rows() const { return t_ns_.size(); }
  std::size_t stopOffset() const { return stop_; }
  std::int64_t timeNs(std::size_t row) const { return t_ns_[row]; }
  const double* values(std::size_t row) const { return values_.data() + row * count_; }

 private:
  void run();
  std::size_t count_;
  std::size_t start_ = 0, stop_ = 0;
  bool ok_ = false;
  std::vector<std::int64_t> t_ns_;
  std::vector<double> values_;
  std::optional<LineReader> reader_;  // positioned at start_; the thread's once it runs
  std::thread thread_;
};

// Gap notes listed individually before a summary note takes over.
inline constexpr std::size_t kMaxGapNotes = 50;

}  // namespace tandem::io::detail
