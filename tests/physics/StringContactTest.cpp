#include "tako/physics/PhysicsWorld.h"
#include "tako/physics/StringContact.h"
#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tako::physics {
namespace {

constexpr double kDt = 0.001;  // the sim's default step (s)

// ---- Geometry -------------------------------------------------------------------------

// The smallest distance between two segments by dense sampling of both (a brute-force
// reference: 400 × 400 samples resolve the minimum to about (1/400)² of the lengths).
double sampledDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  double best = std::numeric_limits<double>::infinity();
  constexpr int kSamples = 400;
  for (int i = 0; i <= kSamples; ++i)
    for (int j = 0; j <= kSamples; ++j) {
      const Vec3 p = p0 + (p1 - p0) * (static_cast<double>(i) / kSamples);
      const Vec3 q = q0 + (q1 - q0) * (static_cast<double>(j) / kSamples);
      best = std::min(best, (p - q).norm());
    }
  return best;
}

TEST(StringContactGeometry, SkewPerpendicularSegmentsMeetAtTheirCommonNormal) {
  const auto c = closestPointsSegmentSegment(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.3, -1), Vec3(0.5, 0.3, 1));
  EXPECT_NEAR(c.distanceM, 0.3, 1e-12);
  EXPECT_NEAR(c.s, 0.75, 1e-12);
  EXPECT_NEAR(c.t, 0.5, 1e-12);
}

TEST(StringContactGeometry, ClosestPointsMatchABruteForceSearch) {
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    auto point = [&] { return Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)); };
    const Vec3 p0 = point(), p1 = point(), q0 = point();
    // Every fifth pair parallel, to exercise the degenerate branch.
    const Vec3 q1 = trial % 5 == 0 ? Vec3(q0 + 0.7 * (p1 - p0)) : point();
    const auto c = closestPointsSegmentSegment(p0, p1, q0, q1);
    const double sampled = sampledDistance(p0, p1, q0, q1);
    // The exact distance is never above the sampled one (up to rounding), and the
    // sampled one is above it by at most the sampling's resolution (√3·2/400 ≈ 0.01 m).
    EXPECT_LE(c.distanceM, sampled + 1e-12);
    EXPECT_GE(c.distanceM, sampled - 0.01);
    EXPECT_NEAR((c.pointOnFirstM - c.pointOnSecondM).norm(), c.distanceM, 1e-12);
    EXPECT_TRUE(c.s >= 0.0 && c.s <= 1.0 && c.t >= 0.0 && c.t <= 1.0);
  }
}

TEST(StringContactGeometry, SegmentThroughARectangleTouchesIt) {
  const auto pierce = closestPointsSegmentRectangle(Vec3(0.1, 0.2, -1), Vec3(0.1, 0.2, 1), 0.4, 0.6);
  EXPECT_DOUBLE_EQ(pierce.distanceM, 0.0);
  EXPECT_NEAR(pierce.s, 0.5, 1e-12);
  // Beside the rectangle: the closest point is on its edge x = 0.4.
  const auto beside = closestPointsSegmentRectangle(Vec3(0.7, 0.0, -1), Vec3(0.7, 0.0, 1), 0.4, 0.6);
  EXPECT_NEAR(beside.distanceM, 0.3, 1e-12);
  EXPECT_NEAR(beside.pointOnSecondM.x(), 0.4, 1e-12);
  // Above it, parallel: the distance is the height.
  const auto above = closestPointsSegmentRectangle(Vec3(-0.2, 0.0, 0.25), Vec3(0.2, 0.0, 0.25), 0.4, 0.6);
  EXPECT_NEAR(above.distanceM, 0.25, 1e-12);
}

TEST(StringContactGeometry, GridFindsExactlyTheOverlappingPairsOfDifferentGroups) {
  Rng rng(11);
  std::vector<BroadPhaseBox> boxes;
  for (int i = 0; i < 300; ++i) {
    BroadPhaseBox b;
    b.minM = Vec3(rng.uniform(0, 20), rng.uniform(0, 5), rng.uniform(0, 5));
    b.maxM = b.minM + Vec3(rng.uniform(0, 0.6), rng.uniform(0, 0.6), rng.uniform(0, 0.6));
    b.group = static_cast<std::uint32_t>(i % 4);
    boxes.push_back(b);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs, expected;
  for (std::uint32_t i = 0; i < boxes.size(); ++i)
    for (std::uint32_t j = i + 1; j < boxes.size(); ++j) {
      const BroadPhaseBox &a = boxes[i], &b = boxes[j];
      const bool overlapping = (a.minM.array() <= b.maxM.array()).all() && (b.minM.array() <= a.maxM.array()).all();
      if (overlapping && a.group != b.group) expected.emplace_back(i, j);
    }
  SegmentGrid grid;
  grid.findPairs(boxes, 0.6, pairs);
  EXPECT_EQ(pairs, expected);
  ASSERT_FALSE(expected.empty());
}

// ---- Sawing ---------------------------------------------------------------------------

// A small rigid "kite": only a body to tie a string to (no aerodynamics in these tests).
KiteBodyDef smallBody(double massKg = 0.2) {
  KiteBodyDef def;
  def.massKg = massKg;
  def.inertiaBodyKgM2 = Mat3::Identity() * (massKg * 0.01);
  def.collisionHalfExtentsM = Vec3(0.05, 0.05, 0.01);
  def.bridlePointBodyM = Vec3(0.0, 0.05, 0.0);
  def.tailPointsBodyM.clear();
  return def;
}

Pose bridleAt(const KiteBodyDef& def, const Vec3& bridleWorldM) {
  return Pose{bridleWorldM - def.bridlePointBodyM, Quat::Identity()};
}

// String A (cotton) is held taut along x between a hand and a held body, 1.5 m long in
// three segments, so that its middle x = 5 lies mid-segment. String B (bidoro) crosses
// over it at x = 5 in a V: its hand side runs down at β below the horizontal toward −z,
// its kite side at β toward +z, where a free body pulls it with a constant force F along
// that side. No gravity: the normal force is set by F and β alone.
struct SawRig {
  static constexpr double kBetaRad = kPi / 6.0;  // 30°
  static constexpr double kPullN = 10.0;
  static constexpr double kHandSideM = 4.0, kKiteSideM = 3.0;
  static constexpr double kDampingNsPerM = 2.0;  // settles the free body's bounce (as the air would)
  PhysicsWorldDef worldDef;
  std::unique_ptr<PhysicsWorld> world;
  KiteHandle kiteA, kiteB;
  RopeHandle ropeA, ropeB;
  LineDef lineA, lineB;
  Vec3 apex, handSide, kiteSide, handB;
  double dampingNsPerM = kDampingNsPerM;

  explicit SawRig(double friction = PhysicsWorldDef{}.stringFriction) {
    worldDef.gravityWorldMps2 = Vec3::Zero();
    worldDef.stringFriction = friction;
    world = PhysicsWorld::create(worldDef, Heightfield()).value();
    const KiteBodyDef body = smallBody();
    lineA.lengthM = 1.5;
    lineA.segmentLengthM = 0.5;
    lineA.maxLengthM = 1.5;
    lineA.abrasiveness = 0.1;   // cotton
    lineA.cutStrengthNm = 50.0;
    kiteA = world->addKite(body, bridleAt(body, Vec3(5.75, 5.0, 0.0))).value();
    world->setKiteHeld(kiteA, true);
    ropeA = world->attachString(kiteA, Vec3(4.25, 5.0, 0.0), lineA).value();

    apex = Vec3(5.0, 5.0 + 2.0 * worldDef.stringContactRadiusM, 0.0);
    handSide = Vec3(0.0, -std::sin(kBetaRad), -std::cos(kBetaRad));
    kiteSide = Vec3(0.0, -std::sin(kBetaRad), std::cos(kBetaRad));
    handB = apex + kHandSideM * handSide;
    lineB.lengthM = kHandSideM + kKiteSideM;
    lineB.segmentLengthM = 0.25;
    lineB.maxLengthM = lineB.lengthM;
    lineB.abrasiveness = 1.0;   // glass-coated bidoro
    lineB.cutStrengthNm = 1000.0;
    // B starts straight and slack just above A; the body then pulls it over A into the V.
    const Vec3 startHand(5.0, apex.y() + 0.05, apex.z() - kHandSideM * std::cos(kBetaRad));
    const Vec3 startBridle(5.0, apex.y() + 0.05, apex.z() + kKiteSideM * std::cos(kBetaRad));
    kiteB = world->addKite(body, bridleAt(body, startBridle)).value();
    ropeB = world->attachString(kiteB, startHand, lineB).value();
  }

  // One step with B's hand at `hand` and the body pulled along the kite side.
  bool step(const Vec3& hand) {
    world->setHandTarget(kiteB, hand);
    const Vec3 v = world->kiteState(kiteB).velocityWorldMps;
    world->applyKiteLoads(kiteB, kPullN * kiteSide - dampingNsPerM * v, Vec3::Zero());
    return world->step(kDt).ok();
  }

  // Lowers B's hand to its place over 1 s and lets the V settle for `settleS`.
  void settle(double settleS) {
    const Vec3 start = world->lineReading(kiteB).handPositionWorldM;
    // Slowly, the body held back hard: B wraps over A at a walking pace, not with a snap.
    dampingNsPerM = 20.0;
    for (int i = 0; i < 2000; ++i) ASSERT_TRUE(step(start + (handB - start) * std::min(1.0, (i + 1) / 1000.0)));
    dampingNsPerM = kDampingNsPerM;
    for (int i = 0; i < static_cast<int>(settleS / kDt); ++i) ASSERT_TRUE(step(handB));
  }
};

TEST(StringContact, CrossedStringsPressOnEachOtherWithEqualAndOppositeForces) {
  // Frictionless, so that at rest both sides of B's V pull with F.
  SawRig rig(/*friction=*/0.0);
  rig.settle(2.0);
  Vec3 onA = Vec3::Zero(), onB = Vec3::Zero();
  constexpr int kSteps = 500;
  for (int i = 0; i < kSteps; ++i) {
    ASSERT_TRUE(rig.step(rig.handB));
    const Vec3 a = rig.world->ropeContactForce(rig.ropeA), b = rig.world->ropeContactForce(rig.ropeB);
    // Action and reaction in every step (the sum cancels to rounding of ~10 N forces).
    EXPECT_LT((a + b).norm(), 1e-9 * std::max(1.0, a.norm()));
    onA += a / kSteps;
    onB += b / kSteps;
  }
  // B presses A down. At rest the two sides of the V pull with F each, so the normal
  // force is 2·F·sin β = 10 N; 15 %: A's sag tilts the hand side by ~1°, and the contact
  // on B's 0.25 m segments sits up to half a segment off the V's kink.
  const double expectedN = 2.0 * SawRig::kPullN * std::sin(SawRig::kBetaRad);
  EXPECT_NEAR(-onA.y(), expectedN, 0.15 * expectedN);
  EXPECT_GT(onB.y(), 0.0);
  ASSERT_FALSE(rig.world->contacts().empty());
  EXPECT_FALSE(rig.world->lineWear(rig.kiteA).cut);
}

TEST(StringContact, SawnStringIsCutWhenTheWearModelSays) {
  SawRig rig;
  rig.settle(1.0);
  // Saw: B's hand moves to and fro along its own side at v, 0.4 m each way, so B slides
  // over A at v while A's contact stays at its middle segment.
  constexpr double kSawMps = 0.5, kStrokeM = 0.4;
  const double strokeS = kStrokeM / kSawMps;
  const double wearAtStart = rig.world->lineWear(rig.kiteA).maxWearFraction * rig.lineA.cutStrengthNm;
  // By hand: with B's apex quasi-static, its two sides' tensions T_h and T_k (= F ± c·v,
  // the body's drag adds while it is pulled toward A and subtracts while it runs back)
  // and friction μN along B balance as N = (T_h + T_k) sin β, T_h cos β = T_k cos β ± μN:
  //   pulling:   N = 2 T_k sin β / (1 − μ tan β);   releasing: N = 2 T_k sin β / (1 + μ tan β).
  // Equal times in each stroke: the mean wear rate is a_B · v · (N_pull + N_release) / 2.
  const double mu = rig.worldDef.stringFriction, beta = SawRig::kBetaRad;
  const double c = SawRig::kDampingNsPerM;
  const double nPull = 2.0 * (SawRig::kPullN + c * kSawMps) * std::sin(beta) / (1.0 - mu * std::tan(beta));
  const double nRelease = 2.0 * (SawRig::kPullN - c * kSawMps) * std::sin(beta) / (1.0 + mu * std::tan(beta));
  const double rateNmPerS = wearRateNmPerS(rig.lineB.abrasiveness, 0.5 * (nPull + nRelease), kSawMps);
  const double expectedS = (rig.lineA.cutStrengthNm - wearAtStart) / rateNmPerS;
  double cutS = -1.0;
  for (int i = 0; i < static_cast<int>(3.0 * expectedS / kDt); ++i) {
    const double t = (i + 1) * kDt;
    const double phase = std::fmod(t, 2.0 * strokeS);
    const double offsetM = phase < strokeS ? kSawMps * phase : kStrokeM - kSawMps * (phase - strokeS);
    ASSERT_TRUE(rig.step(rig.handB + offsetM * rig.handSide));
    if (rig.world->lineWear(rig.kiteA).cut) {
      cutS = t;
      break;
    }
  }
  ASSERT_GT(cutS, 0.0) << "not cut within three times the expected " << expectedS << " s";
  // ±20 % (the bound): the hand model leaves out A's sag (≈ 2 % on N), the body's
  // inertia at each reversal (≈ 0.02 s of a 0.8 s stroke) and the line's discretisation.
  EXPECT_NEAR(cutS, expectedS, 0.2 * expectedS);
  const LineWear wear = rig.world->lineWear(rig.kiteA);
  EXPECT_EQ(wear.cutBy.index, rig.kiteB.index);
  ASSERT_EQ(rig.world->cuts().size(), 1u);
  EXPECT_EQ(rig.world->cuts()[0].kite.index, rig.kiteA.index);
  // It parted where it was sawn: in A's middle, under B.
  EXPECT_NEAR(wear.cutPointWorldM.x(), 5.0, 0.25);
  // B, sliding, spread its own wear along its length: it is not cut.
  EXPECT_FALSE(rig.world->lineWear(rig.kiteB).cut);
}

TEST(StringContact, StringsThatNeverTouchAreNeverCut) {
  // A as in the saw; B pulled out along +z from a hand 1 m beside A and swung to and fro
  // along x: the lines never come within 1 m of each other.
  PhysicsWorldDef def;
  def.gravityWorldMps2 = Vec3::Zero();
  auto world = PhysicsWorld::create(def, Heightfield()).value();
  const KiteBodyDef body = smallBody();
  LineDef line;
  line.lengthM = 1.5;
  line.segmentLengthM = 0.5;
  line.maxLengthM = 1.5;
  line.cutStrengthNm = 1e-6;  // the slightest wear would cut it
  const KiteHandle a = world->addKite(body, bridleAt(body, Vec3(5.75, 5.0, 0.0))).value();
  world->setKiteHeld(a, true);
  ASSERT_TRUE(world->attachString(a, Vec3(4.25, 5.0, 0.0), line).ok());
  // B starts with its line straight out along +z (attachString lays a line straight from
  // hand to bridle: a 7 m line laid over 1 m would start folded 7 times, and unfold in
  // loops that reach back past the hand).
  const KiteHandle b = world->addKite(body, bridleAt(body, Vec3(5.0, 5.0, 7.9))).value();
  LineDef lineB;
  lineB.lengthM = 7.0;
  lineB.segmentLengthM = 0.25;
  lineB.maxLengthM = 7.0;
  lineB.abrasiveness = 1.0;
  ASSERT_TRUE(world->attachString(b, Vec3(5.0, 5.0, 1.0), lineB).ok());
  for (int i = 0; i < 5000; ++i) {
    const double t = i * kDt;
    world->setHandTarget(b, Vec3(5.0 + 0.5 * std::sin(4.0 * t), 5.0, 1.0));
    world->applyKiteLoads(b, Vec3(0.0, 0.0, 5.0) - 2.0 * world->kiteState(b).velocityWorldMps, Vec3::Zero());
    ASSERT_TRUE(world->step(kDt).ok());
    ASSERT_TRUE(world->contacts().empty()) << "step " << i;
  }
  EXPECT_FALSE(world->lineWear(a).cut);
  EXPECT_DOUBLE_EQ(world->lineWear(a).maxWearFraction, 0.0);
}

}  // namespace
}  // namespace tako::physics
