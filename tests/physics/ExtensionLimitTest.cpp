#include "tako/physics/ExtensionLimit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tako::physics {
namespace {

// A chain of n segments of rest length l along +x, every segment stretched by `strain`.
std::vector<Vec3> stretchedChain(int segments, double restM, double strain) {
  std::vector<Vec3> x;
  for (int i = 0; i <= segments; ++i) x.emplace_back(i * restM * (1.0 + strain), 0.0, 0.0);
  return x;
}

TEST(ExtensionLimit, ShortensAFreeEndedChainToTheLimit) {
  std::vector<Vec3> x = stretchedChain(60, 0.5, 0.05);
  // Fixed at the hand end, free elsewhere.
  std::vector<double> w(61, 1.0 / 0.0005);
  w[0] = 0.0;
  const std::vector<double> rest(60, 0.5);
  ChainProjectionScratch scratch;
  const ChainProjectionStats s = projectChainExtension(x, w, rest, 0.01, 4, scratch);
  EXPECT_NEAR(s.maxStrainBefore, 0.05, 1e-12);
  EXPECT_LE(s.maxStrainAfter, 0.01);
  EXPECT_LE(s.iterations, 2);  // a straight chain is linear in the constraint: one step solves it
  EXPECT_EQ(x[0], Vec3::Zero());
}

TEST(ExtensionLimit, ZigzagChainBetweenTwoWeightedEndsConvergesInFewIterations) {
  // A zigzag (neighbouring segments at ±30°) makes the system non-trivial.
  std::vector<Vec3> x;
  const double restM = 0.5, strain = 0.08;
  Vec3 p = Vec3::Zero();
  for (int i = 0; i <= 30; ++i) {
    x.push_back(p);
    const double a = (i % 2 == 0 ? 1.0 : -1.0) * 0.5236;
    p += restM * (1.0 + strain) * Vec3(std::cos(a), std::sin(a), 0.0);
  }
  const std::vector<Vec3> original = x;
  std::vector<double> w(31, 2000.0);
  w[0] = 0.0;
  w[30] = 5.0;  // a heavy kite-like end
  const std::vector<double> rest(30, restM);
  ChainProjectionScratch scratch;
  const ChainProjectionStats s = projectChainExtension(x, w, rest, 0.01, 4, scratch);
  EXPECT_LE(s.maxStrainAfter, 0.01);
  EXPECT_GE(s.iterations, 1);
  EXPECT_LE(s.iterations, 4);
  // The fixed end stays; the heavy end (w 5 vs 2000) moves far less than its light neighbour.
  EXPECT_EQ(x[0], Vec3::Zero());
  EXPECT_LT((x[30] - original[30]).norm(), 0.1 * (x[29] - original[29]).norm());
}

TEST(ExtensionLimit, NearlyStraightChainBetweenHeavyEndsEndsWithinTheLimit) {
  // The hard case for the linearisation: 2.5 % stretch, 1 % zigzag, a fixed and a heavy end.
  std::vector<Vec3> x;
  for (int i = 0; i <= 60; ++i) x.emplace_back(0.51 * i, (i % 2) * 0.05, 0.0);
  std::vector<double> w(61, 2000.0);
  w[0] = 0.0;
  w[60] = 5.0;
  const std::vector<double> rest(60, 0.5);
  ChainProjectionScratch scratch;
  const ChainProjectionStats s = projectChainExtension(x, w, rest, 0.01, 4, scratch);
  EXPECT_LE(s.maxStrainAfter, 0.01);
  EXPECT_EQ(x[0], Vec3::Zero());
}

TEST(ExtensionLimit, SlackAndWithinLimitSegmentsAreNotTouched) {
  std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(0.3, 0, 0), Vec3(0.8, 0, 0), Vec3(1.304, 0, 0)};
  const std::vector<Vec3> original = x;
  const std::vector<double> w = {0.0, 1.0, 1.0, 1.0};
  const std::vector<double> rest = {0.5, 0.5, 0.5};  // slack, at rest, 0.8 % stretched
  ChainProjectionScratch scratch;
  const ChainProjectionStats s = projectChainExtension(x, w, rest, 0.01, 4, scratch);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(x, original);
}

TEST(ExtensionLimit, MovesSplitByInverseMass) {
  // One segment stretched 10 %; node 1 is three times lighter than node 0, so it moves three times as far.
  std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(1.1, 0, 0)};
  const std::vector<double> w = {1.0, 3.0};
  const std::vector<double> rest = {1.0};
  ChainProjectionScratch scratch;
  (void)projectChainExtension(x, w, rest, 0.01, 4, scratch);
  const double target = 1.0 + 0.9 * 0.01;  // the projection aims at 0.9 × the limit
  EXPECT_NEAR(x[1].x() - x[0].x(), target, 1e-12);
  EXPECT_NEAR((1.1 - x[1].x()) / x[0].x(), 3.0, 1e-9);
}

}  // namespace
}  // namespace tako::physics
