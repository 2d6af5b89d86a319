#include "tako/sim/Scenario.h"

#include <gtest/gtest.h>

namespace tako::sim {
namespace {

KiteSlotDef slotWith(std::vector<ControlDef> controls) {
  KiteSlotDef slot;
  slot.handM = Vec3(0, 1.5, 0);
  slot.controls = std::move(controls);
  return slot;
}

TEST(Controls, HoldKeepsTheHandStill) {
  auto s = evaluateControls(slotWith({}), 42.0);
  EXPECT_EQ(s.handM, Vec3(0, 1.5, 0));
  EXPECT_EQ(s.reelRateMps, 0.0);
}

TEST(Controls, PullMovesAtItsVelocityInsideItsWindowOnly) {
  ControlDef pull;
  pull.kind = ControlDef::Kind::Pull;
  pull.velocityMps = Vec3(-1, 0, 0);
  pull.startS = 10;
  pull.durationS = 3;
  auto slot = slotWith({pull});
  EXPECT_EQ(evaluateControls(slot, 9.0).handM, Vec3(0, 1.5, 0));
  EXPECT_NEAR(evaluateControls(slot, 11.5).handM.x(), -1.5, 1e-12);
  EXPECT_NEAR(evaluateControls(slot, 20.0).handM.x(), -3.0, 1e-12);  // stays where the pull ended
}

TEST(Controls, ReelRateAppliesInsideItsWindow) {
  ControlDef reel;
  reel.kind = ControlDef::Kind::Reel;
  reel.reelRateMps = -0.5;
  reel.startS = 2;
  reel.durationS = 4;
  auto slot = slotWith({reel});
  EXPECT_EQ(evaluateControls(slot, 1.0).reelRateMps, 0.0);
  EXPECT_EQ(evaluateControls(slot, 3.0).reelRateMps, -0.5);
  EXPECT_EQ(evaluateControls(slot, 7.0).reelRateMps, 0.0);
}

TEST(Controls, ScriptInterpolatesBetweenKeysAndHoldsAtTheEnds) {
  ControlDef script;
  script.kind = ControlDef::Kind::Script;
  script.keys = {{1.0, Vec3(0, 1, 0)}, {3.0, Vec3(2, 1, 0)}};
  auto slot = slotWith({script});
  // From the start of the script (t = 0, hand at y 1.5) the hand moves smoothly to the first key.
  EXPECT_NEAR(evaluateControls(slot, 0.5).handM.y(), 1.25, 1e-12);
  EXPECT_EQ(evaluateControls(slot, 1.0).handM, Vec3(0, 1, 0));
  EXPECT_NEAR(evaluateControls(slot, 2.5).handM.x(), 1.5, 1e-12);
  EXPECT_EQ(evaluateControls(slot, 9.0).handM, Vec3(2, 1, 0));
}

}  // namespace
}  // namespace tako::sim
