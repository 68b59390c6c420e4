// Inputs found by the fuzz targets (tests/fuzz, docs/fuzzing.md) that crashed
// a reader or hit undefined behaviour; each must now be a file:line error.
#include <gtest/gtest.h>

#include "io_test_support.h"
#include "tandem/io/calib_io.h"

namespace tandem::io {
namespace {

using testing::TempDir;

// calib_report_fuzz: an empty allan.yaml threw YAML::InvalidNode out of the reader (std::terminate).
TEST(FuzzFindings, AllanReportThatIsNotAMapIsAnError) {
  const TempDir dir;
  for (const char* text : {"", "42\n", "- 1\n- 2\n", "~\n"}) {
    EXPECT_ERROR_HAS(readAllanInstability(dir.write("allan.yaml", text)), "allan.yaml", "no drift block");
  }
}

}  // namespace
}  // namespace tandem::io
