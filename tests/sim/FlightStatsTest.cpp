#include "tako/sim/FlightStats.h"

#include <gtest/gtest.h>

namespace tako::sim {
namespace {

TEST(RunningStats, MeanAndDeviationOfAKnownSet) {
  RunningStats s;
  for (double x : {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}) s.add(x);
  EXPECT_DOUBLE_EQ(s.mean(), 5.0);
  EXPECT_DOUBLE_EQ(s.stddev(), 2.0);  // the textbook population example
  EXPECT_DOUBLE_EQ(s.min(), 2.0);
  EXPECT_DOUBLE_EQ(s.max(), 9.0);
}

TEST(FlightStats, ElevationAndLateralOffset) {
  KiteSample s;
  s.handPositionM = Vec3(0, 1, 0);
  s.kitePositionM = Vec3(10, 11, 0);
  EXPECT_NEAR(elevationDeg(s), 45.0, 1e-12);
  EXPECT_NEAR(lateralOffsetM(s, Vec3::UnitX()), 0.0, 1e-12);
  s.kitePositionM = Vec3(10, 11, 3);
  // Across the +X wind is up × x = −z, so a kite at +z is −3 m "across".
  EXPECT_NEAR(std::abs(lateralOffsetM(s, Vec3::UnitX())), 3.0, 1e-12);
}

TEST(KiteRecorder, MeansCoverOnlyTheSecondHalfButMaximaTheWholeRun) {
  KiteRecorder r("rectangle", 5.0, Vec3::UnitX());
  for (int i = 0; i <= 100; ++i) {
    KiteSample s;
    s.timeS = 0.1 * i;
    s.kitePositionM = Vec3(5, s.timeS < 5.0 ? 1.0 : 10.0, 0);
    s.tensionAtHandN = s.timeS < 1.0 ? 50.0 : 10.0;  // a launch spike
    s.maxStrain = s.timeS < 1.0 ? 0.009 : 0.004;
    r.add(s);
  }
  const KiteSummary k = r.summary();
  EXPECT_DOUBLE_EQ(k.altitudeMeanM, 10.0);
  EXPECT_DOUBLE_EQ(k.altitudeStdM, 0.0);
  EXPECT_DOUBLE_EQ(k.tensionMeanN, 10.0);
  EXPECT_DOUBLE_EQ(k.tensionMaxN, 50.0);
  EXPECT_DOUBLE_EQ(k.maxStrain, 0.009);
  EXPECT_EQ(k.kite, "rectangle");
}

TEST(KiteRecorder, RemembersWhenTheKiteWasFirstGrounded) {
  KiteRecorder r("k", 0.0, Vec3::UnitX());
  for (int i = 0; i < 10; ++i) {
    KiteSample s;
    s.timeS = i;
    s.state = i >= 4 ? KiteState::Grounded : KiteState::Flying;
    r.add(s);
  }
  EXPECT_DOUBLE_EQ(r.summary().groundedAtS, 4.0);
  EXPECT_EQ(r.summary().state, KiteState::Grounded);
}

}  // namespace
}  // namespace tako::sim
