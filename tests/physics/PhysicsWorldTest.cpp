#include "tako/physics/PhysicsWorld.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace tako::physics {
namespace {

constexpr double kDt = 0.001;  // the sim's default step (s)
constexpr double kG = 9.8;

Heightfield flatGround() { return Heightfield::flat(-100.0, -100.0, 200.0, 200.0, 2.0, 0.0); }

std::unique_ptr<PhysicsWorld> makeWorld(const Heightfield& ground, const PhysicsWorldDef& def = {}) {
  auto world = PhysicsWorld::create(def, ground);
  EXPECT_TRUE(world.ok());
  return std::move(world).value();
}

// The kite lying flat, its normal (body z) up.
Quat faceUp() { return Quat(Eigen::AngleAxisd(-kPi / 2.0, Vec3::UnitX())); }

// Zero wind still damps the rope physically (its nodes move through still air).
void stillAirDrag(PhysicsWorld& world, RopeHandle rope) {
  const std::vector<Vec3> wind(world.ropeNodeCount(rope), Vec3::Zero());
  world.applyRopeDrag(rope, wind);
}

// Largest segment strain recomputed from the positions read back (float storage).
double readBackStrain(const PhysicsWorld& world, RopeHandle rope) {
  std::vector<Vec3> x(world.ropeNodeCount(rope));
  std::vector<double> rest(x.size() - 1);
  world.ropeNodePositions(rope, x);
  world.ropeRestLengths(rope, rest);
  double maxStrain = 0.0;
  for (std::size_t j = 0; j < rest.size(); ++j) maxStrain = std::max(maxStrain, (x[j + 1] - x[j]).norm() / rest[j] - 1.0);
  return maxStrain;
}

TEST(PhysicsWorld, MassHangingOnARopeReadsItsWeightAtBothSensors) {
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  const Vec3 hand(0.0, 20.0, 0.0);
  LineDef line;
  line.lengthM = 10.0;
  // Bridle above the CG (identity orientation: body y up), 10 m below the hand.
  const Pose pose{hand - Vec3(0.0, 10.0 + kiteDef.bridlePointBodyM.y(), 0.0), Quat::Identity()};
  const KiteHandle kite = world->addKite(kiteDef, pose).value();
  const RopeHandle rope = world->attachString(kite, hand, line).value();
  double kiteN = 0.0, handN = 0.0;
  int samples = 0;
  for (int i = 0; i < 4000; ++i) {
    stillAirDrag(*world, rope);
    // The line is an undamped spring for the kite: a linear drag of 2 N s/m (about
    // critical for its 0.8 s bounce) settles it, as the air does in flight.
    world->applyKiteLoads(kite, -2.0 * world->kiteState(kite).velocityWorldMps, Vec3::Zero());
    ASSERT_TRUE(world->step(kDt).ok());
    if (i >= 3000) {
      kiteN += world->lineReading(kite).tensionAtKiteN;
      handN += world->lineReading(kite).tensionAtHandN;
      ++samples;
    }
  }
  kiteN /= samples;
  handN /= samples;
  // At rest the kite sensor carries the kite's weight, the hand sensor the kite's and the
  // line's (the 1 g sensors have no gravity). 0.5 %: the residual bounce of the released
  // line averaged over the last second, well above float rounding.
  EXPECT_NEAR(kiteN, kiteDef.massKg * kG, 0.005 * kiteDef.massKg * kG);
  const double lineKg = line.lengthM * line.massPerMeterKg;
  EXPECT_NEAR(handN, (kiteDef.massKg + lineKg) * kG, 0.005 * (kiteDef.massKg + lineKg) * kG);
  // The line's force on the hand points down, toward the kite.
  EXPECT_LT(world->lineReading(kite).handForceFilteredWorldN.y(), 0.0);
}

// Catenary through (0, 0) and (D, 0) with length L: y = a·cosh((x − D/2)/a) − a·cosh(D/2a),
// where 2a·sinh(D/2a) = L.
double catenaryParameter(double spanM, double lengthM) {
  // 2a·sinh(D/2a) falls monotonically from ∞ to D as a grows: bisect.
  double lo = 0.01 * spanM, hi = 100.0 * spanM;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.5 * (lo + hi);
    (2.0 * a * std::sinh(spanM / (2.0 * a)) > lengthM ? lo : hi) = a;
  }
  return 0.5 * (lo + hi);
}

TEST(PhysicsWorld, StringBetweenTwoFixedPointsHangsAsACatenary) {
  // Velocity damping settles the swing; it does not change the static shape.
  PhysicsWorldDef def;
  def.ropeVelocityDamping = 0.01;
  auto world = makeWorld(flatGround(), def);
  const KiteBodyDef kiteDef;
  const double spanM = 20.0;
  LineDef line;
  line.lengthM = 25.0;
  const Vec3 hand(0.0, 15.0, 0.0);
  const Pose pose{hand + Vec3(spanM, -kiteDef.bridlePointBodyM.y(), 0.0), Quat::Identity()};
  const KiteHandle kite = world->addKite(kiteDef, pose).value();
  world->setKiteHeld(kite, true);
  const RopeHandle rope = world->attachString(kite, hand, line).value();
  Vec3 handSumN = Vec3::Zero(), kiteSumN = Vec3::Zero();
  int samples = 0;
  // The shape is averaged over the last 5 s, like the forces: what is left of the swing
  // after 30 s (a few mm, more with more solver iterations) averages out of the mean.
  std::vector<Vec3> x(world->ropeNodeCount(rope), Vec3::Zero()), now(x.size());
  for (int i = 0; i < 30000; ++i) {
    stillAirDrag(*world, rope);
    ASSERT_TRUE(world->step(kDt).ok());
    if (i >= 25000) {
      handSumN += world->lineReading(kite).handForceWorldN;
      kiteSumN += world->lineReading(kite).kiteForceWorldN;
      world->ropeNodePositions(rope, now);
      for (std::size_t n = 0; n < x.size(); ++n) x[n] += now[n];
      ++samples;
    }
  }
  for (Vec3& p : x) p /= samples;
  const double a = catenaryParameter(spanM, line.lengthM);
  double worstM = 0.0;
  for (const Vec3& p : x) {
    const double u = p.x() - hand.x();
    const double expected = a * std::cosh((u - spanM / 2.0) / a) - a * std::cosh(spanM / (2.0 * a));
    worstM = std::max(worstM, std::abs((p.y() - hand.y()) - expected));
    EXPECT_NEAR(p.z(), 0.0, 1e-4);
  }
  // Tolerance 2.5 cm on a 6.6 m sag (0.4 %): lumped masses on l = 0.5 m chords differ
  // from the continuous catenary by O(l²/a) ≈ 0.25/6.8 ≈ 3.7 cm at most; 1.6 cm was
  // measured at 15 solver iterations (the stretch under its own weight, strain 5e-5,
  // adds about 1 mm). A wrong weight, rest length or gravity would be off by metres.
  EXPECT_LT(worstM, 0.025);
  // End forces: horizontal H = w·a at both ends, vertical w·L/2 each (w: weight per metre).
  // 3 %: the sensors' readings still sway ±2 % at 30 s (measured); averaged over the last 5 s.
  handSumN /= samples;
  kiteSumN /= samples;
  const double horizontalN = line.massPerMeterKg * kG * a;
  const double verticalN = 0.5 * line.massPerMeterKg * kG * line.lengthM;
  EXPECT_NEAR(handSumN.x(), horizontalN, 0.03 * horizontalN);
  EXPECT_NEAR(kiteSumN.x(), -horizontalN, 0.03 * horizontalN);
  EXPECT_NEAR(handSumN.y(), -verticalN, 0.03 * verticalN);
  EXPECT_NEAR(kiteSumN.y(), -verticalN, 0.03 * verticalN);
}

TEST(PhysicsWorld, StrainStaysWithinOnePercentUnderAHardPull) {
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  const LineDef line;
  const Vec3 hand(0.0, 1.0, 0.0);
  // The kite 30 m downwind at 64° elevation (the prototype's steady state).
  const Vec3 bridle = hand + line.lengthM * Vec3(std::cos(degToRad(64.0)), std::sin(degToRad(64.0)), 0.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
  const RopeHandle rope = world->attachString(kite, hand, line).value();
  const RopeHandle tail = world->addTail(kite, 0, TailDef{}).value();
  // A 20 m/s yank of the hand away from the kite, with 100 N pulling the kite the other way.
  world->setHandTarget(kite, hand + Vec3(-20.0, 0.0, 0.0));
  double worstReadBack = 0.0, peakHandN = 0.0;
  for (int i = 0; i < 1500; ++i) {
    world->applyKiteLoads(kite, i < 1000 ? Vec3(100.0, 30.0, 0.0) : Vec3::Zero(), Vec3::Zero());
    stillAirDrag(*world, rope);
    stillAirDrag(*world, tail);
    ASSERT_TRUE(world->step(kDt).ok()) << "step " << i;
    worstReadBack = std::max(worstReadBack, readBackStrain(*world, rope));
    const LineReading r = world->lineReading(kite);
    peakHandN = std::max(peakHandN, (r.handForceWorldN + r.handLimitForceWorldN).norm());
  }
  // Bullet's iterations alone let it stretch well past the limit here ...
  EXPECT_GT(world->strain().beforeLimitRun, 0.01);
  // ... the extension limit keeps every segment within 1 %. Read back through float
  // storage the positions carry up to 2 ulp (4 µm at 30 m) each: 1e-5 of a 0.5 m segment.
  EXPECT_LE(world->strain().run, 0.01);
  EXPECT_LE(worstReadBack, 0.01 + 1e-5);
  EXPECT_GT(peakHandN, 50.0);  // it was a hard pull
}

TEST(PhysicsWorld, ReelChangesLengthAtTheCommandedRateAndKeepsSegmentsNearRest) {
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  const LineDef line;
  const Vec3 hand(0.0, 1.0, 0.0);
  const Vec3 bridle = hand + Vec3(25.0, 10.0, 0.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
  world->setKiteHeld(kite, true);
  const RopeHandle rope = world->attachString(kite, hand, line).value();
  auto checkSegments = [&] {
    std::vector<double> rest(world->ropeNodeCount(rope) - 1);
    world->ropeRestLengths(rope, rest);
    double sum = 0.0;
    for (std::size_t j = 0; j < rest.size(); ++j) {
      sum += rest[j];
      EXPECT_GE(rest[j], 0.5 * line.segmentLengthM - 1e-9);
      EXPECT_LE(rest[j], 1.5 * line.segmentLengthM + 1e-9);
      if (j > 0) {
        EXPECT_NEAR(rest[j], line.segmentLengthM, 1e-9);  // only the hand segment varies
      }
    }
    EXPECT_NEAR(sum, world->lineReading(kite).lengthM, 1e-9);
  };
  world->reel(kite, 2.0);
  for (int i = 0; i < 3000; ++i) {
    stillAirDrag(*world, rope);
    ASSERT_TRUE(world->step(kDt).ok());
    if (i % 250 == 0) checkSegments();
  }
  // 2 m/s for 3 s: 6 m more line (1e-9: the sum of 3000 steps in double).
  EXPECT_NEAR(world->lineReading(kite).lengthM, 36.0, 1e-9);
  EXPECT_EQ(world->lineReading(kite).segments, 72);
  // Reel in to 28 m, still longer than the 26.9 m from the hand to the held kite.
  world->reel(kite, -4.0);
  for (int i = 0; i < 2000; ++i) {
    stillAirDrag(*world, rope);
    ASSERT_TRUE(world->step(kDt).ok());
    if (i % 250 == 0) checkSegments();
  }
  EXPECT_NEAR(world->lineReading(kite).lengthM, 28.0, 1e-9);
  EXPECT_EQ(world->lineReading(kite).segments, 56);
  checkSegments();
  EXPECT_LE(world->strain().run, 0.01);
}

TEST(PhysicsWorld, KiteDroppedOnFlatGroundLandsAndIsGrounded) {
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  // Slightly tilted so that it does not land perfectly flat.
  const Quat tilt = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ())) * faceUp();
  const KiteHandle kite = world->addKite(kiteDef, Pose{Vec3(0.0, 2.0, 0.0), tilt}).value();
  const RopeHandle tail = world->addTail(kite, 1, TailDef{}).value();
  bool wasGroundedEarly = false;
  for (int i = 0; i < 3000; ++i) {
    stillAirDrag(*world, tail);
    ASSERT_TRUE(world->step(kDt).ok());
    if (i < 500) wasGroundedEarly |= world->kiteState(kite).grounded;
  }
  const KiteState s = world->kiteState(kite);
  EXPECT_FALSE(wasGroundedEarly);  // falling (0.6 s from 2 m) is not grounded
  EXPECT_TRUE(s.grounded);
  EXPECT_TRUE(s.pose.positionWorldM.allFinite());
  // Lying flat: the CG one half thickness (0.02 m) above the ground, within Bullet's 4 cm collision margin.
  EXPECT_GT(s.pose.positionWorldM.y(), 0.0);
  EXPECT_LT(s.pose.positionWorldM.y(), 0.08);
  // The tail lies on the ground too, not under it.
  std::vector<Vec3> x(world->ropeNodeCount(tail));
  world->ropeNodePositions(tail, x);
  for (const Vec3& p : x) EXPECT_GE(p.y(), -1e-6);
}

TEST(PhysicsWorld, KiteDroppedOnASlopeLandsAndIsGrounded) {
  // A 0.3 slope (16.7°) rising along +x, flatter than friction 0.8 can hold.
  const std::size_t n = 51;
  std::vector<double> heights(n * n);
  for (std::size_t iz = 0; iz < n; ++iz)
    for (std::size_t ix = 0; ix < n; ++ix) heights[iz * n + ix] = 0.3 * (static_cast<double>(ix) * 2.0 - 50.0);
  const Heightfield slope(n, n, 2.0, -50.0, -50.0, heights);
  auto world = makeWorld(slope);
  const KiteBodyDef kiteDef;
  const Vec3 start(10.0, slope.heightAt(10.0, 5.0) + 1.5, 5.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{start, faceUp()}).value();
  for (int i = 0; i < 4000; ++i) ASSERT_TRUE(world->step(kDt).ok());
  const KiteState s = world->kiteState(kite);
  EXPECT_TRUE(s.grounded);
  const Vec3 p = s.pose.positionWorldM;
  // On the slope: CG above the local ground by the half thickness over cos(slope) plus
  // Bullet's collision margin (≤ 0.04 m).
  const double above = p.y() - slope.heightAt(p.x(), p.z());
  EXPECT_GT(above, 0.0);
  EXPECT_LT(above, 0.1);
  // It landed near where it fell (friction holds it on this slope).
  EXPECT_LT((Vec2(p.x(), p.z()) - Vec2(start.x(), start.z())).norm(), 1.0);
}

// A kite on 30 m of line with two tails, pushed by a varying load and a cross wind on the ropes.
std::uint64_t runScene(double loadN) {
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  const Vec3 hand(0.0, 1.0, 0.0);
  const Vec3 bridle = hand + 29.9 * Vec3(std::cos(degToRad(60.0)), std::sin(degToRad(60.0)), 0.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
  const RopeHandle rope = world->attachString(kite, hand, LineDef{}).value();
  const RopeHandle tails[2] = {world->addTail(kite, 0, TailDef{}).value(), world->addTail(kite, 1, TailDef{}).value()};
  for (int i = 0; i < 2000; ++i) {
    const double t = i * kDt;
    world->applyKiteLoads(kite, Vec3(loadN * (1.0 + 0.3 * std::sin(7.0 * t)), 2.0, 0.5 * std::cos(3.0 * t)),
                          Vec3(0.0, 0.0, 0.01));
    for (RopeHandle r : {rope, tails[0], tails[1]}) {
      const std::vector<Vec3> wind(world->ropeNodeCount(r), Vec3(6.0, 0.0, 1.0));
      world->applyRopeDrag(r, wind);
    }
    world->setHandTarget(kite, hand + Vec3(-0.5 * t, 0.0, 0.0));
    world->reel(kite, i < 1000 ? 1.0 : -1.5);  // the reel's splits and merges are in the hash too
    if (!world->step(kDt).ok()) return 0;
  }
  StateHash hash;
  world->hashInto(hash);
  return hash.value();
}

TEST(PhysicsWorld, SameInputsGiveTheSameHash) {
  const std::uint64_t a = runScene(5.0);
  const std::uint64_t b = runScene(5.0);
  EXPECT_NE(a, 0u);
  EXPECT_EQ(a, b);
  // A different input changes it, so the hash sees the state.
  EXPECT_NE(runScene(5.001), a);
}

TEST(PhysicsWorld, RopeDragAcrossTheLinePushesItDownwind) {
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  const Vec3 hand(0.0, 10.0, 0.0);
  const Pose pose{hand + Vec3(0.0, 10.0 - kiteDef.bridlePointBodyM.y(), 0.0), Quat::Identity()};
  const KiteHandle kite = world->addKite(kiteDef, pose).value();
  world->setKiteHeld(kite, true);
  const RopeHandle rope = world->attachString(kite, hand, LineDef{.lengthM = 10.0}).value();
  // A vertical line in a 10 m/s wind along +z bows toward +z, and the sensors feel the drag.
  for (int i = 0; i < 3000; ++i) {
    const std::vector<Vec3> wind(world->ropeNodeCount(rope), Vec3(0.0, 0.0, 10.0));
    world->applyRopeDrag(rope, wind);
    ASSERT_TRUE(world->step(kDt).ok());
  }
  std::vector<Vec3> x(world->ropeNodeCount(rope));
  world->ropeNodePositions(rope, x);
  EXPECT_GT(x[x.size() / 2].z(), 0.05);
  const LineReading r = world->lineReading(kite);
  // Cross-flow drag ½ρ·Cd·d·L·v² on the whole line ≈ 0.73 N is shared by the two ends;
  // each feels a downwind (+z) pull from the line's drag: the hand force's z is positive.
  EXPECT_GT(r.handForceFilteredWorldN.z(), 0.1);
  EXPECT_GT(r.kiteForceFilteredWorldN.z(), 0.1);
}

TEST(PhysicsWorld, RunawayIsReportedNotPropagated) {
  auto world = makeWorld(flatGround());
  const KiteHandle kite = world->addKite(KiteBodyDef{}, Pose{Vec3(0.0, 50.0, 0.0), Quat::Identity()}).value();
  StepStatus status;
  for (int i = 0; i < 100 && status.ok(); ++i) {
    world->applyKiteLoads(kite, Vec3(1e6, 0.0, 0.0), Vec3::Zero());
    status = world->step(kDt);
  }
  EXPECT_EQ(status.kind, StepStatus::Kind::runaway);
  EXPECT_FALSE(status.message.empty());
}

TEST(PhysicsWorld, NonFiniteInputIsReportedByTheNextStep) {
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  const KiteHandle kite = world->addKite(kiteDef, Pose{Vec3(20.0, 10.0, 0.0), Quat::Identity()}).value();
  const RopeHandle rope = world->attachString(kite, Vec3(0.0, 1.0, 0.0), LineDef{}).value();
  ASSERT_TRUE(world->step(kDt).ok());
  world->applyKiteLoads(kite, Vec3(std::nan(""), 0.0, 0.0), Vec3::Zero());
  const StepStatus status = world->step(kDt);
  EXPECT_EQ(status.kind, StepStatus::Kind::nonFinite);
  EXPECT_NE(status.message.find("applyKiteLoads"), std::string::npos);
  // The state itself stayed finite, and a good step after it is fine again.
  EXPECT_TRUE(world->kiteState(kite).pose.positionWorldM.allFinite());
  EXPECT_TRUE(world->step(kDt).ok());
  std::vector<Vec3> wind(world->ropeNodeCount(rope), Vec3(6.0, 0.0, 0.0));
  wind[3].y() = std::numeric_limits<double>::infinity();
  world->applyRopeDrag(rope, wind);
  EXPECT_EQ(world->step(kDt).kind, StepStatus::Kind::nonFinite);
}

TEST(PhysicsWorld, KiteWithoutWindComesDownWithItsLineAndIsGrounded) {
  // The no-wind case: nothing holds the kite up; it falls, the line and tails fall with
  // it, everything ends on the ground and the kite is grounded, with no NaN.
  auto world = makeWorld(flatGround());
  const KiteBodyDef kiteDef;
  const Vec3 hand(0.0, 1.0, 0.0);
  const Vec3 bridle = hand + 29.9 * Vec3(std::cos(degToRad(50.0)), std::sin(degToRad(50.0)), 0.0);
  const KiteHandle kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
  const RopeHandle rope = world->attachString(kite, hand, LineDef{}).value();
  const RopeHandle tails[2] = {world->addTail(kite, 0, TailDef{}).value(), world->addTail(kite, 1, TailDef{}).value()};
  bool grounded = false;
  for (int i = 0; i < 20000 && !grounded; ++i) {
    for (RopeHandle r : {rope, tails[0], tails[1]}) stillAirDrag(*world, r);
    const StepStatus status = world->step(kDt);
    ASSERT_TRUE(status.ok()) << status.message;
    grounded = world->kiteState(kite).grounded;
  }
  EXPECT_TRUE(grounded);
  EXPECT_LE(world->strain().run, 0.01);
  for (RopeHandle r : {rope, tails[0], tails[1]}) {
    std::vector<Vec3> x(world->ropeNodeCount(r));
    world->ropeNodePositions(r, x);
    for (std::size_t i = 1; i < x.size(); ++i) {
      EXPECT_TRUE(x[i].allFinite());
      EXPECT_GE(x[i].y(), -1e-6);  // nothing under the ground
    }
  }
}

TEST(PhysicsWorld, BadDefinitionsAreRejectedWithTheirField) {
  auto world = makeWorld(flatGround());
  KiteBodyDef badKite;
  badKite.massKg = -1.0;
  const auto k = world->addKite(badKite, Pose{});
  ASSERT_FALSE(k.ok());
  EXPECT_EQ(k.error().field, "KiteBodyDef.massKg");
  const KiteHandle kite = world->addKite(KiteBodyDef{}, Pose{Vec3(0.0, 10.0, 0.0), Quat::Identity()}).value();
  LineDef tooShort;
  tooShort.lengthM = 2.0;
  EXPECT_FALSE(world->attachString(kite, Vec3(0.0, 1.0, 50.0), tooShort).ok());  // the kite is 50 m away
  EXPECT_FALSE(world->addTail(kite, 7, TailDef{}).ok());
  PhysicsWorldDef badWorld;
  badWorld.ropeIterations = 1;  // diverges (STACK.md)
  EXPECT_FALSE(PhysicsWorld::create(badWorld, flatGround()).ok());
}

}  // namespace
}  // namespace tako::physics
