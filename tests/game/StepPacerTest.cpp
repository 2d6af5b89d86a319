// Real-time pacing of fixed steps, on made-up wake times (no clock is read).
#include "SimRunner.h"

#include <gtest/gtest.h>

namespace tako::game {
namespace {

constexpr double kDt = 0.001;

TEST(StepPacer, OnTimeWakesRunOneStepEach) {
  StepPacer p(kDt);
  p.rebase(0.0);
  // Woken 0.1 ms after each deadline, as a sleep_until usually does.
  for (int k = 1; k <= 1000; ++k) EXPECT_EQ(p.due(k * kDt + 0.0001), 1) << k;
  EXPECT_EQ(p.doubled(), 0u);
  EXPECT_EQ(p.dropped(), 0u);
  EXPECT_NEAR(p.nextDeadlineS(), 1.001, 1e-12);
}

TEST(StepPacer, EarlyWakesRunNothing) {
  StepPacer p(kDt);
  p.rebase(0.0);
  EXPECT_EQ(p.due(0.0005), 0);
  EXPECT_EQ(p.due(0.001), 1);
  EXPECT_EQ(p.due(0.0015), 0);
}

TEST(StepPacer, ALateWakeDoublesAndALongStallDrops) {
  StepPacer p(kDt, 50);
  p.rebase(0.0);
  EXPECT_EQ(p.due(0.001), 1);
  // 2.5 periods late: three steps are due, two of them run back to back.
  EXPECT_EQ(p.due(0.0045), 3);
  EXPECT_EQ(p.doubled(), 2u);
  // A 200 ms stall: 50 steps catch up, the other 150 are dropped and the schedule moves on.
  EXPECT_EQ(p.due(0.2045), 50);
  EXPECT_EQ(p.dropped(), 150u);
  EXPECT_EQ(p.due(0.2055), 1);
}

TEST(StepPacer, RebaseForgivesTheTimeSpentPaused) {
  StepPacer p(kDt);
  p.rebase(0.0);
  EXPECT_EQ(p.due(0.001), 1);
  p.rebase(5.0);
  EXPECT_EQ(p.due(5.0005), 0);
  EXPECT_EQ(p.due(5.0011), 1);
  EXPECT_EQ(p.doubled(), 0u);
  EXPECT_EQ(p.dropped(), 0u);
}

}  // namespace
}  // namespace tako::game
