#include "tako/physics/PhysicsWorld.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tako::physics {
namespace {

constexpr double kDt = 0.001;  // the sim's default step (s)
constexpr double kG = 9.8;     // PhysicsWorldDef's default gravity (m/s²)

void stillAirDrag(PhysicsWorld& world, RopeHandle rope) {
  if (!rope.valid()) return;
  const std::vector<Vec3> wind(world.ropeNodeCount(rope), Vec3::Zero());
  world.applyRopeDrag(rope, wind);
}

TEST(Cut, FlyerHoldsTheWeightOfTheRemainingLineAndTheKiteFallsAway) {
  auto world = PhysicsWorld::create(PhysicsWorldDef{}, Heightfield()).value();
  KiteBodyDef body;
  const Vec3 hand(0.0, 50.0, 0.0);
  LineDef line;
  line.lengthM = 10.0;
  line.maxLengthM = 10.0;
  // The kite hangs on its line straight below the hand (as in PhysicsWorldTest's
  // MassHangingOnARope), so that the piece left after the cut already hangs still.
  const Pose pose{hand - Vec3(0.0, 10.0 + body.bridlePointBodyM.y(), 0.0), Quat::Identity()};
  const KiteHandle kite = world->addKite(body, pose).value();
  ASSERT_TRUE(world->attachString(kite, hand, line).ok());
  for (int i = 0; i < 3000; ++i) {
    stillAirDrag(*world, world->stringOf(kite));
    // A linear drag of 2 N s/m settles the kite's bounce on the line, as the air would.
    world->applyKiteLoads(kite, -2.0 * world->kiteState(kite).velocityWorldMps, Vec3::Zero());
    ASSERT_TRUE(world->step(kDt).ok());
  }
  const double beforeN = world->lineReading(kite).tensionAtHandFilteredN;
  EXPECT_NEAR(beforeN, (body.massKg + line.massPerMeterKg * line.lengthM) * kG, 0.01 * beforeN);
  ASSERT_TRUE(world->cutString(kite, 0.33).ok());
  ASSERT_TRUE(world->lineWear(kite).cut);
  ASSERT_TRUE(world->freeLineOf(kite).valid());
  // The flyer's piece: 3.3 m of the line (the cut falls inside a segment).
  const double heldM = world->lineReading(kite).lengthM;
  EXPECT_NEAR(heldM, 3.3, 1e-9);
  double handN = 0.0;
  int samples = 0;
  for (int i = 0; i < 3000; ++i) {
    stillAirDrag(*world, world->stringOf(kite));
    stillAirDrag(*world, world->freeLineOf(kite));
    ASSERT_TRUE(world->step(kDt).ok());
    if (i >= 2000) {
      handN += world->lineReading(kite).tensionAtHandN;
      ++samples;
    }
  }
  handN /= samples;
  // The pull at the hand drops from the kite's and the line's weight to the weight of the
  // flyer's piece, ρ·L·g. The band [0.95, 2.6]·ρ·L·g is measured, not derived: the piece
  // hangs still (its reading is constant to six digits), but the hand sensor reads a
  // free-hanging line of its own mass' order high: Bullet's anchor solve kicks the 1 g
  // sensor once per iteration (1.5× for a 2 m piece, 2.1× here, 2.5× for 8 m at 15
  // iterations; more at more iterations). With a kite on the line the reading is exact
  // (PhysicsWorldTest.MassHangingOnARopeReadsItsWeightAtBothSensors). docs/kenka.md.
  const double weightN = line.massPerMeterKg * heldM * kG;
  EXPECT_GE(handN, 0.95 * weightN);
  EXPECT_LE(handN, 2.6 * weightN);
  EXPECT_LT(handN, 0.05 * beforeN);
  // The kite fell with the rest of the line (no air on the kite here; the line's drag
  // slows it): 3 s later it is far below and far from the flyer's end.
  const KiteState state = world->kiteState(kite);
  EXPECT_LT(state.pose.positionWorldM.y(), hand.y() - 10.0 - 20.0);
  std::vector<Vec3> held(world->ropeNodeCount(world->stringOf(kite)));
  world->ropeNodePositions(world->stringOf(kite), held);
  std::vector<Vec3> free(world->ropeNodeCount(world->freeLineOf(kite)));
  world->ropeNodePositions(world->freeLineOf(kite), free);
  EXPECT_GT((held.back() - free.front()).norm(), 20.0);
  // The flyer's end hangs straight down from the hand.
  EXPECT_NEAR(held.back().x(), hand.x(), 0.05);
  EXPECT_NEAR(held.back().y(), hand.y() - heldM, 0.05);
}

TEST(Cut, ACutStringStaysCutAndTheHashRepeats) {
  auto run = [] {
    auto world = PhysicsWorld::create(PhysicsWorldDef{}, Heightfield()).value();
    KiteBodyDef body;
    const Vec3 hand(0.0, 50.0, 0.0);
    LineDef line;
    line.lengthM = 10.0;
    const KiteHandle kite = world->addKite(body, Pose{hand + Vec3(9.0, 0.0, 0.0) - body.bridlePointBodyM, Quat::Identity()}).value();
    EXPECT_TRUE(world->attachString(kite, hand, line).ok());
    for (int i = 0; i < 1000; ++i) {
      if (i == 200) {
        EXPECT_TRUE(world->cutString(kite, 0.55).ok());
      }
      if (i == 400) {
        EXPECT_TRUE(world->cutString(kite, 0.2).ok());  // already cut: nothing happens
      }
      stillAirDrag(*world, world->stringOf(kite));
      stillAirDrag(*world, world->freeLineOf(kite));
      EXPECT_TRUE(world->step(kDt).ok());
    }
    EXPECT_EQ(world->cuts().size(), 1u);
    StateHash h;
    world->hashInto(h);
    return h.value();
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace tako::physics
