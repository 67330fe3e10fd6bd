#include "segue/util/Status.h"

#include <gtest/gtest.h>

namespace segue {
namespace {

TEST(Status, DescribeNamesFileLineFrameAndProblem) {
  const Status status(StatusCode::Malformed, "expected 81 numbers, found 80",
                      Location{.file = "a.csv", .line = 12, .field = "column 81"});
  EXPECT_EQ(status.describe(),
            "a.csv, line 12, column 81: malformed: expected 81 numbers, found 80");
  EXPECT_TRUE(Status::ok().isOk());
  EXPECT_EQ(Status::ok().describe(), "ok");
}

TEST(Status, WithinFillsOnlyMissingParts) {
  Status status(StatusCode::Truncated, "ends early", Location{.frame = 4});
  status.within(Location{.file = "depth/000004.png", .frame = 99});
  EXPECT_EQ(status.where().file, "depth/000004.png");
  EXPECT_EQ(status.where().frame, 4);
}

Result<int> parsePositive(int value) {
  if (value <= 0) return Status(StatusCode::InvalidArgument, "must be positive");
  return value;
}

TEST(Result, CarriesValueOrStatus) {
  auto good = parsePositive(3);
  ASSERT_TRUE(good.isOk());
  EXPECT_EQ(*good, 3);
  EXPECT_TRUE(good.status().isOk());
  auto bad = parsePositive(-1);
  EXPECT_FALSE(bad.isOk());
  EXPECT_EQ(bad.status().code(), StatusCode::InvalidArgument);
}

// A function that "fails" with an OK status has a defect; the result says so rather than
// reporting "not ok" with an OK status (or aborting in a debug build).
TEST(Result, MadeFromAnOkStatusIsAnInternalError) {
  const Result<int> broken = Status::ok();
  EXPECT_FALSE(broken.isOk());
  EXPECT_FALSE(broken.status().isOk());
  EXPECT_EQ(broken.status().code(), StatusCode::Internal);
  EXPECT_NE(broken.status().describe().find("internal error"), std::string::npos);
}

}  // namespace
}  // namespace segue
