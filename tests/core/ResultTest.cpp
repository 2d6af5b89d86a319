#include "tako/core/Result.h"

#include <gtest/gtest.h>

namespace tako {
namespace {

Result<int> half(int x) {
  if (x % 2 != 0) return makeError("numbers.json", "x", "expected an even number");
  return x / 2;
}

Status quarter(int x, int& out) {
  auto h = half(x);
  TAKO_TRY(h);
  auto q = half(*h);
  TAKO_TRY(q);
  out = *q;
  return Status::success();
}

TEST(Result, CarriesValueOrError) {
  auto good = half(8);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 4);
  auto bad = half(3);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().describe(), "numbers.json: x: expected an even number");
}

TEST(Result, TryPropagatesTheFirstError) {
  int out = 0;
  EXPECT_TRUE(quarter(8, out).ok());
  EXPECT_EQ(out, 2);
  Status s = quarter(6, out);  // 6 → 3 → odd
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().field, "x");
}

TEST(Result, DescribeLeavesOutEmptyParts) {
  EXPECT_EQ(makeError("", "", "plain").describe(), "plain");
  EXPECT_EQ(makeError("f.json", "", "bad").describe(), "f.json: bad");
}

}  // namespace
}  // namespace tako
