// The physics' answers to inputs the stress matrix found dangerous (docs/robustness.md):
// a hand target inside the ground, reeling in a line bent at the hand, and a line whose
// ends drift off what they hang on.

#include "tako/physics/PhysicsWorld.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tako::physics {
namespace {

// A ramp rising 0.5 m per metre in +x from x = 0, flat (y = 0) before it, 1 m samples.
Heightfield ramp() {
  const std::size_t count = 61;
  std::vector<double> heights(count * count);
  for (std::size_t iz = 0; iz < count; ++iz)
    for (std::size_t ix = 0; ix < count; ++ix) {
      const double x = -30.0 + static_cast<double>(ix);
      heights[iz * count + ix] = std::max(0.0, 0.5 * x);
    }
  return Heightfield(count, count, 1.0, -30.0, -30.0, heights);
}

std::unique_ptr<PhysicsWorld> makeWorld(const Heightfield& ground, const PhysicsWorldDef& def = {}) {
  auto world = PhysicsWorld::create(def, ground);
  EXPECT_TRUE(world.ok());
  return std::move(world).value();
}

void stillAirDrag(PhysicsWorld& world, RopeHandle rope) {
  const std::vector<Vec3> wind(world.ropeNodeCount(rope), Vec3::Zero());
  world.applyRopeDrag(rope, wind);
}

double fastestNodeMps(const PhysicsWorld& world, RopeHandle rope) {
  std::vector<Vec3> v(world.ropeNodeCount(rope));
  world.ropeNodeVelocities(rope, v);
  double fastest = 0.0;
  for (const Vec3& n : v) fastest = std::max(fastest, n.norm());
  return fastest;
}

// A hand target 3 m inside the ramp (stress seed 1149 yanked the hand into the hill and
// the string's first node ran away): the hand stops at the clearance above the ground,
// never moves faster than maxHandSpeedMps on the way, and the line stays well behaved.
TEST(PhysicsRobustness, HandTargetInsideTheGroundIsLiftedToTheClearance) {
  const Heightfield ground = ramp();
  const PhysicsWorldDef def;
  auto world = makeWorld(ground, def);
  const KiteBodyDef kiteDef;
  const Vec3 hand(-2.0, 1.0, 0.0);
  const Vec3 bridle(-2.0, 11.0, 0.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
  world->setKiteHeld(kite, true);
  LineDef line;
  line.lengthM = 12.0;
  const RopeHandle rope = world->attachString(kite, hand, line).value();
  // x = 8 m: the ground is at 4 m there, the target at 1 m.
  world->setHandTarget(kite, Vec3(8.0, 1.0, 0.0));
  const double dt = 0.001;
  Vec3 previous = world->lineReading(kite).handPositionWorldM;
  for (int i = 0; i < 3000; ++i) {
    stillAirDrag(*world, rope);
    const StepStatus s = world->step(dt);
    ASSERT_TRUE(s.ok()) << s.message << " at step " << i;
    const Vec3 now = world->lineReading(kite).handPositionWorldM;
    // 1e-6 m: the lift and the speed clamp are exact in double; the ground is bilinear.
    ASSERT_GE(now.y(), ground.heightAt(now.x(), now.z()) + def.handGroundClearanceM - 1e-6) << "step " << i;
    ASSERT_LE((now - previous).norm(), def.maxHandSpeedMps * dt * (1.0 + 1e-9)) << "step " << i;
    previous = now;
  }
  // Where it settles: above the target, on the ground plus the clearance.
  const Vec3 end = world->lineReading(kite).handPositionWorldM;
  EXPECT_NEAR(end.x(), 8.0, 1e-9);
  EXPECT_NEAR(end.y(), 4.0 + def.handGroundClearanceM, 1e-9);
  // The line's nodes stay slow: the kite is held, the hand stopped 2.5 s ago (the
  // 1149 runaway reached 1000 m/s; 5 m/s is a settling line's swing).
  EXPECT_LT(fastestNodeMps(*world, rope), 5.0);
  EXPECT_LE(world->strain().run, line.maxStrain + 1e-6);
}

// The clearance is a checked setting.
TEST(PhysicsRobustness, HandClearanceIsValidated) {
  PhysicsWorldDef def;
  def.handGroundClearanceM = -0.1;
  EXPECT_FALSE(validate(def).ok());
  def.handGroundClearanceM = std::nan("");
  EXPECT_FALSE(validate(def).ok());
  def.handGroundClearanceM = 0.0;
  EXPECT_TRUE(validate(def).ok());
}

// Reeling in a line that is slack and bent at the hand (stress seed 106: no wind, the
// line coiled at the hand, reeled in at 8.4 m/s with 0.5 ms steps). A 6 m line from a
// held kite; the hand walks 4 m toward the kite, so the slack line folds down from it,
// and reeling in 3 m then merges six hand segments whose far node is nearer the hand
// than their two rest lengths. No node may be thrown.
TEST(PhysicsRobustness, ReelingInALineFoldedAtTheHandThrowsNoNode) {
  auto world = makeWorld(Heightfield::flat(-50.0, -50.0, 100.0, 100.0, 2.0, 0.0));
  const KiteBodyDef kiteDef;
  const Vec3 hand(0.0, 6.0, 0.0);
  const Vec3 bridle = hand + Vec3(5.9, 0.0, 0.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
  world->setKiteHeld(kite, true);
  LineDef line;
  line.lengthM = 6.0;
  const RopeHandle rope = world->attachString(kite, hand, line).value();
  world->setHandTarget(kite, hand + Vec3(4.0, 0.0, 0.0));
  // Let the slack line fall and swing (damped by the still air) for 3 s.
  const double dt = 0.0005;
  for (int i = 0; i < 6000; ++i) {
    stillAirDrag(*world, rope);
    const StepStatus s = world->step(dt);
    ASSERT_TRUE(s.ok()) << s.message << " at step " << i;
  }
  const int segmentsBefore = world->lineReading(kite).segments;
  world->reel(kite, -8.4);
  double fastest = 0.0;
  double lengthBefore = world->lineReading(kite).lengthM;
  for (int i = 0; i < 700; ++i) {
    stillAirDrag(*world, rope);
    const StepStatus s = world->step(dt);
    ASSERT_TRUE(s.ok()) << s.message << " at step " << i;
    fastest = std::max(fastest, fastestNodeMps(*world, rope));
    // The reel only takes line in: a merge may take in the bend's slack, never pay out.
    const double length = world->lineReading(kite).lengthM;
    ASSERT_LE(length, lengthBefore + 1e-12) << "step " << i;
    lengthBefore = length;
  }
  EXPECT_LT(world->lineReading(kite).segments, segmentsBefore - 4);
  // A hanging line swung in by the reel: the hand end follows at the reel's rate and
  // swings up under gravity (≈ √(2 g · 3 m) ≈ 8 m/s); 40 m/s leaves room for the whip
  // at the hand. Before the merge kept the bend, nodes were thrown at hundreds of m/s.
  EXPECT_LT(fastest, 40.0);
  EXPECT_LE(world->strain().run, line.maxStrain + 1e-6);
}

// Past the terrain grid's edge the ground continues at the edge's height for the ropes
// (Heightfield::heightAt clamps there): a line hung over the edge of a 20 m grid at 2 m
// lies on 2 m beyond it, and is not thrown when it slides back over the edge (stress
// seed 3286: a node lifted 1.4 m in one step, 1800 m/s).
TEST(PhysicsRobustness, RopesLieOnTheGroundPastTheGridsEdge) {
  const Heightfield ground = Heightfield::flat(-10.0, -10.0, 20.0, 20.0, 1.0, 2.0);
  auto world = makeWorld(ground);
  const KiteBodyDef kiteDef;
  // The hand inside the grid, the kite held 1 m above the ground past the grid's edge
  // (x = 10), the 18 m line laid straight between them; then the hand walks 4 m toward the
  // kite and back, so the slack line lies on the ground on both sides of the edge and
  // slides over it.
  const Vec3 hand(-4.0, 3.0, 0.0);
  const Vec3 bridle(13.9, 3.0, 0.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
  world->setKiteHeld(kite, true);
  LineDef line;
  line.lengthM = 18.0;
  const RopeHandle rope = world->attachString(kite, hand, line).value();
  double fastest = 0.0, lowestM = 1e9;
  for (int i = 0; i < 8000; ++i) {
    const double t = i * 0.001;
    world->setHandTarget(kite, Vec3(-2.0 + 2.0 * std::sin(0.8 * t - 1.5708), 3.0, 0.0));
    stillAirDrag(*world, rope);
    const StepStatus s = world->step(0.001);
    ASSERT_TRUE(s.ok()) << s.message << " at step " << i;
    std::vector<Vec3> x(world->ropeNodeCount(rope));
    world->ropeNodePositions(rope, x);
    for (const Vec3& p : x) lowestM = std::min(lowestM, p.y());
    if (i > 1000) fastest = std::max(fastest, fastestNodeMps(*world, rope));
  }
  // Float storage of the node positions (Bullet is float): 1e-5 m at 2 m.
  EXPECT_GE(lowestM, 2.0 - 1e-5);
  // After the first second (the line's fall onto the ground) the hand moves at most
  // 1.6 m/s and the line slides after it; 20 m/s leaves room for a whip of its slack.
  EXPECT_LT(fastest, 20.0);
}

// A kite that comes down past the terrain grid's edge lands there (stress seed 4105: a
// kite blown past the coast's edge fell through the world, and its line ran away). Dropped
// from 3 m, 10 m beyond the edge of a grid at 2 m, it comes to rest on the ground that
// continues at the edge's height, and is grounded there as on the terrain; inside the grid
// it rests on the heightfield the same way. Its CG then lies within 0.3 m above the ground
// (half the kite's thickness and Bullet's margins, or its spars' depth lying flat).
TEST(PhysicsRobustness, AKiteLandsOnTheGroundPastTheGridsEdge) {
  const Heightfield ground = Heightfield::flat(-10.0, -10.0, 20.0, 20.0, 1.0, 2.0);
  for (const double x : {20.0, 0.0}) {
    auto world = makeWorld(ground);
    const KiteBodyDef kiteDef;
    // Lying flat (the sail's normal up): rotate the body's +Z onto world +Y.
    const Quat flat(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitX()));
    const KiteHandle kite = world->addKite(kiteDef, Pose{Vec3(x, 3.0, 0.0), flat}).value();
    for (int i = 0; i < 6000; ++i) {
      const StepStatus s = world->step(0.001);
      ASSERT_TRUE(s.ok()) << s.message << " at step " << i;
    }
    const KiteState k = world->kiteState(kite);
    const double floorM = 2.0;
    EXPECT_GT(k.pose.positionWorldM.y(), floorM - 0.05) << "x " << x;
    EXPECT_LT(k.pose.positionWorldM.y(), floorM + 0.3) << "x " << x;
    EXPECT_TRUE(k.grounded) << "x " << x;
  }
}

}  // namespace
}  // namespace tako::physics
