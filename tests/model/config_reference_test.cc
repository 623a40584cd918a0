// docs/config-reference.md is generated from the schema; this keeps it from going stale.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "model/case_io.h"

namespace wt {
namespace {

TEST(IoConfigReference, CheckedInDocsMatchTheSchema) {
  const std::string path = std::string(WHEELTRACK_SOURCE_DIR) + "/docs/config-reference.md";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << "cannot read " << path;
  std::stringstream buffer;
  buffer << in.rdbuf();
  EXPECT_TRUE(buffer.str() == ConfigReference())
      << "docs/config-reference.md is out of date with the case schema; regenerate it with\n"
         "  build/wheeltrack config-reference > docs/config-reference.md";
}

TEST(IoConfigReference, ListsEveryKeyOnce) {
  const std::string reference = ConfigReference();
  for (const auto& field : CaseSchema().fields()) {
    const std::string cell = "| `" + field.key + "` |";
    const size_t first = reference.find(cell);
    EXPECT_NE(first, std::string::npos) << field.key;
    EXPECT_EQ(reference.find(cell, first + 1), std::string::npos) << field.key;
  }
  for (const auto& table_array : CaseSchema().table_arrays())
    EXPECT_NE(reference.find("`[[" + table_array.key + "]]`"), std::string::npos);
}

}  // namespace
}  // namespace wt
