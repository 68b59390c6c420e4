#include "tandem/io/table_writer.h"

#include <cmath>
#include <optional>

#include "tandem/io/text_writer.h"

namespace tandem::io {

namespace {

// Time columns ("time_s", "*_time_s", "t0_s", "t1_s") are written as decimal seconds rounded to the
// nanosecond ("100000.200", never "1e+05" or "100000.20000000001").
bool isTimeColumn(const std::string& name) {
  const std::string suffix = "time_s";
  return name == "t0_s" || name == "t1_s" ||
         (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0);
}

}  // namespace

struct TableWriter::Impl {
  std::optional<detail::AtomicTextFile> file;
  std::size_t columns = 0;
  std::vector<bool> time_column;
};

Result<TableWriter> TableWriter::open(const std::string& path, std::vector<std::string> columns) {
  auto file = detail::AtomicTextFile::open(path);
  if (!file) return file.error();
  TableWriter w;
  w.impl_ = std::make_unique<Impl>();
  w.impl_->file.emplace(std::move(file).value());
  w.impl_->columns = columns.size();
  for (const std::string& c : columns) w.impl_->time_column.push_back(isTimeColumn(c));
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) w.impl_->file->appendChar(',');
    w.impl_->file->append(columns[i]);
  }
  w.impl_->file->endLine();
  return w;
}

TableWriter::TableWriter(TableWriter&&) noexcept = default;
TableWriter& TableWriter::operator=(TableWriter&&) noexcept = default;
TableWriter::~TableWriter() = default;

void TableWriter::write(const std::vector<double>& values) {
  TANDEM_ASSERT(values.size() == impl_->columns, "TableWriter::write: wrong number of values");
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) impl_->file->appendChar(',');
    if (impl_->time_column[i] && std::isfinite(values[i]) && std::abs(values[i]) < 9.0e9) {
      impl_->file->appendSeconds(Timestamp::fromSeconds(values[i]));
    } else {
      impl_->file->appendExact(values[i]);
    }
  }
  impl_->file->endLine();
}

Status TableWriter::commit() { return impl_->file->commit(); }

}  // namespace tandem::io
