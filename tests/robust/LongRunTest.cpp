// The long run, shortened to fit the test suite (`./tako stress --long-run 1` is the
// hour), and the windless drop.

#include "LongRun.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tako::stress {
namespace {

// Two simulated minutes in 25 % gusts: the line's rest length is exactly what it was
// (nothing reels), the energy has no trend, memory does not grow.
TEST(LongRun, TwoGustyMinutesHoldLengthEnergyAndMemory) {
  LongRunOptions o;
  o.durationS = 120.0;
  o.windows = 8;
  auto r = runLongFlight(o);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  ASSERT_EQ(r->status, "ok");
  EXPECT_NEAR(r->simTimeS, o.durationS, 1e-6);
  // No reel: the rest lengths are only ever summed, so the drift is round-off at most.
  EXPECT_LT(r->restLengthDriftM, 1e-9);
  // The stretched line stays between its rest length and the 1 % limit in every window.
  for (const LongRunWindow& w : r->windows) {
    EXPECT_GE(w.chordLengthMeanM, 0.99 * w.restLengthM) << w.startS;
    EXPECT_LE(w.chordLengthMeanM, 1.01 * w.restLengthM + 1e-6) << w.startS;
  }
  // Gusts feed energy in and drag takes it out; a stationary gust process leaves no
  // trend. The window means scatter by ≈ 1 % (measured over the hour: docs/robustness.md),
  // so a trend worth 10 % of the mean over the run is growth, not noise.
  EXPECT_LT(std::abs(r->energySlopeJPerH) * o.durationS / 3600.0, 0.1 * r->energyMeanJ)
      << "slope " << r->energySlopeJPerH << " J/h, mean " << r->energyMeanJ << " J";
  // The step allocates nothing once built: 4 MB is allocator noise, a leak of even
  // 100 bytes a step would be 12 MB here.
  EXPECT_LT(r->residentGrowthMb, 4.0);
  EXPECT_LE(r->maxStrain, 0.01 + 1e-6);
}

// No wind, no moving hand, no reel: no source at all. The kite falls on its line and
// its mechanical energy (a lower bound of the whole; see LongRun.h) can only fall.
TEST(LongRun, WithoutWindEnergyNeverExceedsTheRelease) {
  auto r = runWindlessDrop(30.0, 20.0, 0.001);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->status, "ok");
  EXPECT_GT(r->initialEnergyJ, 0.0);
  EXPECT_LE(r->maxEnergyJ, r->initialEnergyJ)
      << "energy rose from " << r->initialEnergyJ << " J to " << r->maxEnergyJ << " J";
  // It ends on the ground: most of the energy is gone (the line's weight keeps a little).
  EXPECT_LT(r->finalEnergyJ, 0.1 * r->initialEnergyJ);
}

}  // namespace
}  // namespace tako::stress
