#include "tandem/config/flat_document.h"

#include <yaml-cpp/yaml.h>

namespace tandem::config {

Result<FlatDocument> readFlatDocument(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return fileError(path, 0, "cannot open");
  } catch (const YAML::Exception& e) {
    return fileError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "not JSON or YAML (" + e.msg + ")");
  }
  if (!root.IsMap()) return fileError(path, 0, "expected a map of keys");
  FlatDocument doc;
  for (const auto& entry : root) {
    const long line = entry.first.Mark().line + 1;
    if (!entry.first.IsScalar()) return fileError(path, line, "expected a scalar key");
    const std::string key = entry.first.Scalar();
    const YAML::Node& value = entry.second;
    if (value.IsScalar()) {
      doc.scalars[key] = value.Scalar();
    } else if (value.IsSequence()) {
      std::vector<std::string>& items = doc.lists[key];
      for (const YAML::Node& item : value) {
        if (!item.IsScalar()) return fileError(path, line, "'" + key + "': expected a list of scalars");
        items.push_back(item.Scalar());
      }
    } else {
      return fileError(path, line, "'" + key + "': expected a scalar or a list of scalars");
    }
  }
  return doc;
}

}  // namespace tandem::config
