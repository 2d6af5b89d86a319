#include "tako/core/FixedStepClock.h"

#include <gtest/gtest.h>

namespace tako {
namespace {

TEST(FixedStepClock, TurnsFrameTimeIntoWholeSteps) {
  FixedStepClock clock(0.001);
  EXPECT_EQ(clock.advance(0.0165), 16);
  EXPECT_NEAR(clock.alpha(), 0.5, 1e-9);
  EXPECT_EQ(clock.advance(0.0005), 1);
  EXPECT_NEAR(clock.alpha(), 0.0, 1e-9);
  EXPECT_EQ(clock.totalSteps(), 17u);
  EXPECT_NEAR(clock.simTimeS(), 0.017, 1e-12);
}

TEST(FixedStepClock, CapsStepsAndCountsDroppedTime) {
  FixedStepClock clock(0.001, 10);
  EXPECT_EQ(clock.advance(1.0), 10);
  EXPECT_NEAR(clock.droppedS(), 0.99, 1e-9);
  EXPECT_LT(clock.alpha(), 1.0);
}

TEST(FixedStepClock, IgnoresNegativeTime) {
  FixedStepClock clock(0.01);
  EXPECT_EQ(clock.advance(-5.0), 0);
  EXPECT_EQ(clock.totalSteps(), 0u);
}

}  // namespace
}  // namespace tako
