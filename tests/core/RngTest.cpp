#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tako {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.nextU64();
    EXPECT_EQ(x, b.nextU64());
    differs |= (x != c.nextU64());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, KnownFirstValuesArePinned) {
  // Pinned so that a change to the generator (which would change every replay) is noticed.
  Rng r(0);
  EXPECT_EQ(r.nextU64(), 0x99ec5f36cb75f2b4ull);
  EXPECT_EQ(r.nextU64(), 0xbf6e1f784956452aull);
}

TEST(Rng, UniformMomentsMatch) {
  // 200k samples: the standard error of the mean of U(0,1) is 0.289/sqrt(n) ≈ 6.5e-4; allow 5 sigma.
  Rng r(7);
  const int n = 200000;
  double sum = 0, sumSq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sumSq += u * u;
  }
  const double mean = sum / n, var = sumSq / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * 6.5e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 1e-3);
}

TEST(Rng, NormalMomentsMatch) {
  // Standard error of the mean 1/sqrt(n) ≈ 2.2e-3; of the variance sqrt(2/n) ≈ 3.2e-3. 5 sigma.
  Rng r(11);
  const int n = 200000;
  double sum = 0, sumSq = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sumSq += x * x;
  }
  const double mean = sum / n, var = sumSq / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5 * 2.2e-3);
  EXPECT_NEAR(var, 1.0, 5 * 3.2e-3);
}

TEST(Rng, BelowIsInRangeAndCoversIt) {
  Rng r(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 7000; ++i) ++counts[r.below(7)];
  for (int c : counts) EXPECT_GT(c, 800);  // expected 1000 each; 800 is > 6 sigma below
}

TEST(Rng, ForkedStreamsAreIndependentAndRepeatable) {
  Rng base(99);
  Rng a1 = base.fork(1), a2 = base.fork(1), b = base.fork(2);
  const auto x = a1.nextU64();
  EXPECT_EQ(x, a2.nextU64());
  EXPECT_NE(x, b.nextU64());
}

}  // namespace
}  // namespace tako
