// readFlatDocument: scalars and lists of scalars; anything else is an error naming file and line.
#include "tandem/config/flat_document.h"

#include <gtest/gtest.h>

#include "../io/io_test_support.h"

namespace tandem::config {
namespace {

using io::testing::TempDir;

TEST(FlatDocument, ScalarsAndListsOfAJsonFile) {
  TempDir dir;
  auto doc = readFlatDocument(dir.write("m.json", R"({"format": "x 1", "runs": 3, "lengths_s": [15, 30.5], "names": []})"));
  ASSERT_TRUE(doc.ok()) << doc.error().message;
  EXPECT_EQ(doc.value().scalars.at("format"), "x 1");
  EXPECT_EQ(doc.value().scalars.at("runs"), "3");
  EXPECT_EQ(doc.value().lists.at("lengths_s"), (std::vector<std::string>{"15", "30.5"}));
  EXPECT_TRUE(doc.value().lists.at("names").empty());
}

TEST(FlatDocument, NestedValuesAndBadTextAreErrorsWithTheirLine) {
  TempDir dir;
  auto nested = readFlatDocument(dir.write("n.json", "{\"a\": 1,\n \"b\": {\"c\": 2}}\n"));
  ASSERT_FALSE(nested.ok());
  EXPECT_NE(nested.error().message.find("n.json:2:"), std::string::npos) << nested.error().message;
  auto list = readFlatDocument(dir.write("l.json", "{\"a\": [1, [2]]}\n"));
  ASSERT_FALSE(list.ok());
  EXPECT_NE(list.error().message.find("list of scalars"), std::string::npos) << list.error().message;
  auto broken = readFlatDocument(dir.write("b.json", "{\"a\": 1,\n\n \"b\": [}\n"));
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message.find("b.json:"), std::string::npos) << broken.error().message;
  auto not_map = readFlatDocument(dir.write("s.json", "[1, 2]\n"));
  ASSERT_FALSE(not_map.ok());
  auto missing = readFlatDocument((dir.path() / "none.json").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos) << missing.error().message;
}

}  // namespace
}  // namespace tandem::config
