#include "tako/core/Heightfield.h"

#include <gtest/gtest.h>

namespace tako {
namespace {

Heightfield ramp() {
  // 3 × 3 samples, 2 m apart, from (−2, −2); height = x (a slope of 1 along +X).
  std::vector<double> h;
  for (int iz = 0; iz < 3; ++iz)
    for (int ix = 0; ix < 3; ++ix) h.push_back(-2.0 + 2.0 * ix);
  return Heightfield(3, 3, 2.0, -2.0, -2.0, h);
}

TEST(Heightfield, ExactAtSamplesAndBilinearBetween) {
  Heightfield f = ramp();
  EXPECT_DOUBLE_EQ(f.heightAt(-2, -2), -2.0);
  EXPECT_DOUBLE_EQ(f.heightAt(2, 2), 2.0);
  EXPECT_DOUBLE_EQ(f.heightAt(0.5, 1.3), 0.5);
}

TEST(Heightfield, ClampsOutsideTheGrid) {
  Heightfield f = ramp();
  EXPECT_DOUBLE_EQ(f.heightAt(10, 0), 2.0);
  EXPECT_DOUBLE_EQ(f.heightAt(-10, 50), -2.0);
}

TEST(Heightfield, NormalTiltsAgainstTheSlope) {
  Heightfield f = ramp();
  const Vec3 n = f.normalAt(0, 0);
  EXPECT_NEAR(n.x(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(n.y(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(n.z(), 0.0, 1e-12);
}

TEST(Heightfield, FlatCoversItsArea) {
  Heightfield f = Heightfield::flat(-50, -25, 100, 50, 5, 1.5);
  EXPECT_EQ(f.countX(), 21u);
  EXPECT_EQ(f.countZ(), 11u);
  EXPECT_DOUBLE_EQ(f.sizeXM(), 100.0);
  EXPECT_DOUBLE_EQ(f.heightAt(3, 4), 1.5);
  EXPECT_DOUBLE_EQ(f.minHeightM(), 1.5);
  EXPECT_DOUBLE_EQ(f.maxHeightM(), 1.5);
}

}  // namespace
}  // namespace tako
