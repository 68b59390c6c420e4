#include "tandem/io/text_file.h"

#include "tandem/io/text_writer.h"

namespace tandem::io {

Status writeTextFile(const std::string& path, std::string_view text) {
  auto file = detail::AtomicTextFile::open(path);
  if (!file) return file.error();
  file.value().append(text);
  return file.value().commit();
}

}  // namespace tandem::io
