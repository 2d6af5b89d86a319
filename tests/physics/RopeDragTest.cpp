#include "tako/physics/RopeDrag.h"

#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <vector>

namespace tako::physics {
namespace {

// Tolerances: these are closed-form checks in double precision; 1e-12 relative covers rounding.
constexpr double kRel = 1e-12;

TEST(RopeDrag, CylinderDragIsPerpendicularToTheLink) {
  const RopeDragParams p{1.21, 0.001, 1.2, 0.0};
  const Vec3 link(0.3, 0.4, 0.0);  // 0.5 m, oblique
  const Vec3 wind(6.0, 1.0, -2.0);
  const Vec3 f = linkDragN(link, wind, p);
  EXPECT_NEAR(f.dot(link.normalized()), 0.0, kRel * f.norm());
  EXPECT_GT(f.norm(), 0.0);
  // Along the cross-flow: ½ρ·Cd·d·L·|v⊥|·v⊥.
  const Vec3 across = wind - link.normalized() * link.normalized().dot(wind);
  const Vec3 expected = 0.5 * 1.21 * 1.2 * 0.001 * 0.5 * across.norm() * across;
  EXPECT_NEAR((f - expected).norm(), 0.0, kRel * expected.norm());
}

TEST(RopeDrag, CylinderDragScalesWithTheSquareOfTheCrossFlow) {
  const RopeDragParams p{1.21, 0.001, 1.2, 0.0};
  const Vec3 link(0.0, 0.5, 0.0);
  const Vec3 f1 = linkDragN(link, Vec3(3.0, 0.0, 0.0), p);
  const Vec3 f2 = linkDragN(link, Vec3(6.0, 0.0, 0.0), p);
  EXPECT_NEAR(f2.norm() / f1.norm(), 4.0, 4.0 * kRel);
  // Flow along the link adds nothing to a cylinder.
  const Vec3 f3 = linkDragN(link, Vec3(6.0, 5.0, 0.0), p);
  EXPECT_NEAR((f3 - f2).norm(), 0.0, kRel * f2.norm());
  EXPECT_NEAR(linkDragN(link, Vec3(0.0, 7.0, 0.0), p).norm(), 0.0, 1e-15);
}

TEST(RopeDrag, RibbonFeelsTangentialFrictionToo) {
  const RopeDragParams p{1.21, 0.05, 1.2, 0.1};
  const Vec3 link(0.0, 0.08, 0.0);
  const Vec3 f = linkDragN(link, Vec3(0.0, -4.0, 0.0), p);
  // ½ρ·Cf·w·L·|v∥|·v∥ along the ribbon.
  EXPECT_NEAR(f.y(), -0.5 * 1.21 * 0.1 * 0.05 * 0.08 * 16.0, 1e-15);
  EXPECT_NEAR(f.x(), 0.0, 1e-15);
}

TEST(RopeDrag, ChainDragUsesWindRelativeToTheLinkAndSplitsItHalfAndHalf) {
  const RopeDragParams p{1.21, 0.001, 1.2, 0.0};
  const std::vector<Vec3> x = {Vec3(0, 0, 0), Vec3(0, 0.5, 0), Vec3(0, 1.0, 0)};
  // A line moving with the wind feels nothing.
  const std::vector<Vec3> v(3, Vec3(5.0, 0.0, 0.0));
  const std::vector<Vec3> wind(3, Vec3(5.0, 0.0, 0.0));
  std::vector<Vec3> f(3);
  ropeDragForces(x, v, wind, p, f);
  for (const Vec3& fi : f) EXPECT_EQ(fi.norm(), 0.0);
  // At rest: the middle node takes half of each link, the ends half of one.
  const std::vector<Vec3> still(3, Vec3::Zero());
  ropeDragForces(x, still, wind, p, f);
  const Vec3 link = linkDragN(x[1] - x[0], wind[0], p);
  EXPECT_NEAR((f[0] - 0.5 * link).norm(), 0.0, kRel * link.norm());
  EXPECT_NEAR((f[1] - link).norm(), 0.0, kRel * link.norm());
  EXPECT_NEAR((f[2] - 0.5 * link).norm(), 0.0, kRel * link.norm());
}

TEST(RopeDrag, ChainLoopMatchesLinkDragOnRandomLinks) {
  // The chain's scalar loop is linkDragN written out; they agree to round-off (1e-12
  // relative) for lines and for ribbons, on links in every direction.
  Rng rng(7);
  for (const RopeDragParams p : {RopeDragParams{1.21, 0.001, 1.2, 0.0}, RopeDragParams{1.225, 0.05, 1.2, 0.1}}) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<Vec3> x(2), v(2), wind(2), f(2);
      for (int k = 0; k < 2; ++k) {
        x[k] = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        v[k] = Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
        wind[k] = Vec3(rng.uniform(-15, 15), rng.uniform(-15, 15), rng.uniform(-15, 15));
      }
      ropeDragForces(x, v, wind, p, f);
      const Vec3 expected = 0.5 * linkDragN(x[1] - x[0], 0.5 * (wind[0] + wind[1]) - 0.5 * (v[0] + v[1]), p);
      EXPECT_NEAR((f[0] - expected).norm(), 0.0, 1e-12 * (1.0 + expected.norm()));
      EXPECT_NEAR((f[1] - expected).norm(), 0.0, 1e-12 * (1.0 + expected.norm()));
    }
  }
}

}  // namespace
}  // namespace tako::physics
