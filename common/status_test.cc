#include "common/status.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace tagfleet {
namespace {

StatusOr<int> Half(int n) {
  if (n % 2 != 0) return InvalidArgumentError("odd: " + std::to_string(n));
  return n / 2;
}

StatusOr<int> Quarter(int n) {
  TAGFLEET_ASSIGN_OR_RETURN(const int half, Half(n));
  TAGFLEET_ASSIGN_OR_RETURN(auto quarter, Half(half));
  return quarter;
}

Status QuarterInto(int n, int* out) {
  TAGFLEET_ASSIGN_OR_RETURN(*out, Quarter(n));
  return Status::Ok();
}

StatusOr<std::unique_ptr<int>> Boxed(int n) {
  if (n < 0) return NotFoundError("negative");
  return std::make_unique<int>(n);
}

StatusOr<int> Unboxed(int n) {
  TAGFLEET_ASSIGN_OR_RETURN(std::unique_ptr<int> box, Boxed(n));  // Move-only values move.
  return *box;
}

TEST(StatusOrTest, AssignOrReturnGivesTheValueOrReturnsTheError) {
  EXPECT_EQ(*Quarter(12), 3);
  const StatusOr<int> odd = Quarter(6);
  ASSERT_FALSE(odd.ok());
  EXPECT_EQ(odd.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(odd.status().message(), "odd: 3");
  int out = 0;
  EXPECT_TRUE(QuarterInto(8, &out).ok());
  EXPECT_EQ(out, 2);
  EXPECT_EQ(QuarterInto(2, &out).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(out, 2) << "an error leaves the target alone";
  EXPECT_EQ(*Unboxed(7), 7);
  EXPECT_EQ(Unboxed(-1).status().code(), StatusCode::kNotFound);
}

TEST(StatusOrDeathTest, ValueOfAnErrorAbortsInEveryBuild) {
  const StatusOr<int> error = NotFoundError("no such robot 'r9'");
  EXPECT_DEATH((void)error.value(), "no such robot 'r9'");
  EXPECT_DEATH((void)*error, "NOT_FOUND");
  StatusOr<std::string> moved = DataLossError("torn record");
  EXPECT_DEATH((void)std::move(moved).value(), "torn record");
}

}  // namespace
}  // namespace tagfleet
