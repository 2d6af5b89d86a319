// The flight scenarios of content/scenarios/, run through the same path as
// `./tako sim` (assets resolves the scenario, sim::World steps it).

#include "QuasiStatic.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/fluid/Gusts.h"
#include "tako/sim/Runner.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace tako::sim {
namespace {

std::filesystem::path scenarioPath(const std::string& name) {
  return std::filesystem::path(TAKO_SOURCE_DIR) / "content" / "scenarios" / (name + ".json");
}

WorldDef load(const std::string& name) {
  auto def = assets::loadWorldDef(scenarioPath(name));
  EXPECT_TRUE(def.ok()) << (def.ok() ? "" : def.error().describe());
  return def.ok() ? std::move(*def) : WorldDef{};
}

std::unique_ptr<World> build(const WorldDef& def) {
  auto world = World::create(def);
  EXPECT_TRUE(world.ok()) << (world.ok() ? "" : world.error().describe());
  return world.ok() ? std::move(*world) : nullptr;
}

// A run's per-step samples of kite 0, kept for comparisons between runs.
struct Track {
  std::vector<KiteSample> samples;
  RunSummary summary;
  double maxAltitudeBetween(double t0, double t1) const {
    double best = -1e9;
    for (const auto& s : samples)
      if (s.timeS >= t0 && s.timeS <= t1) best = std::max(best, s.kitePositionM.y());
    return best;
  }
  double maxTensionBetween(double t0, double t1) const {
    double best = 0;
    for (const auto& s : samples)
      if (s.timeS >= t0 && s.timeS <= t1) best = std::max(best, s.tensionAtHandN);
    return best;
  }
};

Track fly(WorldDef def, double untilS = -1.0) {
  if (untilS > 0) def.scenario.durationS = untilS;
  Track track;
  auto world = build(def);
  if (!world) return track;
  // Sample every 10 ms: enough to see a 3 s pull and cheap to keep.
  const auto totalSteps = static_cast<std::uint64_t>(std::llround(def.scenario.durationS / def.scenario.dtS));
  std::vector<KiteRecorder> recorders;
  for (std::size_t i = 0; i < world->kiteCount(); ++i)
    recorders.emplace_back(world->kiteName(i), 0.5 * def.scenario.durationS, world->meanWindDirection());
  while (world->steps() < totalSteps && world->step() == RunStatus::Ok) {
    for (std::size_t i = 0; i < recorders.size(); ++i) recorders[i].add(world->kiteSample(i));
    if (world->steps() % 10 == 0 && world->kiteCount() > 0) track.samples.push_back(world->kiteSample(0));
  }
  track.summary.status = world->status();
  track.summary.message = world->statusMessage();
  track.summary.simTimeS = world->timeS();
  track.summary.stateHash = world->stateHash();
  for (const auto& r : recorders) track.summary.kites.push_back(r.summary());
  return track;
}

// The paper's 1 % extension limit; the projection enforces it to round-off.
constexpr double kStrainLimit = 0.01 + 1e-6;

// Flies `def` and compares its second half with the independent quasi-static
// equilibrium (tests/scenarios/QuasiStatic.h) in the same wind the world blows.
void expectQuasiStaticFlight(const WorldDef& def) {
  Track track = fly(def);
  ASSERT_EQ(track.summary.status, RunStatus::Ok) << track.summary.message;
  ASSERT_EQ(track.summary.kites.size(), 1u);
  const KiteSummary& k = track.summary.kites[0];
  EXPECT_EQ(k.state, KiteState::Flying);
  EXPECT_LE(k.maxStrain, kStrainLimit);
  // Steady: over the second minute the line's angle wanders by less than 3° rms (a
  // kite on its trim; the original shows a few degrees of vibration at most).
  EXPECT_LT(k.elevationStdDeg, 3.0);

  // The independent equilibrium, in the same wind the world blows (sampled above the hand).
  auto world = build(def);
  ASSERT_TRUE(world);
  const Vec3 flyer = world->flyerPositionM();
  test::QuasiStaticInput in;
  in.kite = &def.kites[0];
  in.tables = &def.tables;
  in.model = def.coefficientModel.value_or(def.kites[0].coefficientModel);
  in.lineLengthM = def.scenario.kites[0].lineLengthM;
  in.handHeightM = def.scenario.kites[0].handM.y();
  in.groundHeightM = flyer.y();
  in.gravityMps2 = def.gravityMps2;
  in.airDensityKgM3 = def.airDensityKgM3;
  const World* w = world.get();
  const double downwindX = flyer.x() + 0.5 * in.lineLengthM;
  in.windSpeedAt = [w, downwindX, flyer](double y) { return w->windAt(Vec3(downwindX, y, flyer.z())).x(); };
  auto eq = test::solveQuasiStatic(in);
  ASSERT_TRUE(eq.ok()) << eq.error().describe();
  // The bound: elevation and tension within 10 % of the equilibrium.
  EXPECT_NEAR(k.elevationMeanDeg, eq->elevationDeg, 0.10 * eq->elevationDeg)
      << "quasi-static: alpha " << eq->alphaDeg << " deg, elevation " << eq->elevationDeg << " deg, tension "
      << eq->tensionAtHandN << " N; simulated alpha " << k.angleOfAttackMeanDeg;
  EXPECT_NEAR(k.tensionMeanN, eq->tensionAtHandN, 0.10 * eq->tensionAtHandN);
}

TEST(Flight, SteadyFlightMatchesTheQuasiStaticEquilibrium) { expectQuasiStaticFlight(load("steady-flight")); }

// In a stronger wind the pull grows with the dynamic pressure; the line then rides its
// 1 % extension limit, and the tension reported (to the HUD, the haptic device and the
// frame's bow) must include what the limit carries, or it saturates (it once read a
// constant 34 N from 7 m/s up while the equilibrium asks for about twice that at 10 m/s).
TEST(Flight, TensionInAStrongWindMatchesTheQuasiStaticEquilibrium) {
  WorldDef def = load("steady-flight");
  def.environment.wind.speedMps = 10.0;
  expectQuasiStaticFlight(def);
}

TEST(Flight, PullingTheLineMakesTheKiteClimb) {
  WorldDef held = load("steady-flight");
  WorldDef pulled = load("pull-to-climb");
  Track a = fly(held, 70.0), b = fly(pulled);
  ASSERT_EQ(a.summary.status, RunStatus::Ok) << a.summary.message;
  ASSERT_EQ(b.summary.status, RunStatus::Ok) << b.summary.message;
  // Walking upwind at 1 m/s in a 6 m/s wind raises the airflow by ~1/6, the force by
  // ~(7/6)² − 1 ≈ 36 %: require at least 15 % more peak tension during the pull.
  const double tHeld = a.maxTensionBetween(60.0, 63.5), tPulled = b.maxTensionBetween(60.0, 63.5);
  EXPECT_GT(tPulled, 1.15 * tHeld) << "held " << tHeld << " N, pulled " << tPulled << " N";
  // The kite climbs: its highest point in the 5 s after the pull starts is higher than
  // the held kite's (the prototype in STACK.md rose by ~1° of elevation ≈ 0.5 m).
  const double zHeld = a.maxAltitudeBetween(60.0, 65.0), zPulled = b.maxAltitudeBetween(60.0, 65.0);
  EXPECT_GT(zPulled, zHeld + 0.2) << "held " << zHeld << " m, pulled " << zPulled << " m";
  EXPECT_LE(b.summary.kites[0].maxStrain, kStrainLimit);
}

TEST(Flight, KiteNearTheHillIsShakenMoreThanOverTheFlatField) {
  // The same kite, launch and gusts; only the ground differs. The paper's Fig. 12: the
  // slope's updraft and the shear above it shake the kite. What the slope changes is the
  // vertical wind and its shear, so the kite's attitude (angle of attack) and height
  // vary more; its lateral wander comes from the cross-wind turbulence, the same in both
  // environments, and is not a discriminator (seeds 11–16 on a6c3958: hill/flat lateral
  // std 0.88–1.43, two of six below 1). Each run is one realisation of chaotic flight,
  // so the claim is checked on three seeds:
  // - per seed, the angle of attack's standard deviation is at least 1.2× the flat
  //   field's (measured on seeds 11–16: 1.33–4.1×);
  // - over the three seeds, the mean altitude standard deviation is larger (measured
  //   over 11–16: 0.288 m against 0.218 m, 1.32×; per seed it ties once, seed 15).
  double flatAltitudeStd = 0.0, hillAltitudeStd = 0.0;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    WorldDef flatDef = load("flat-gusty"), hillDef = load("hill-unsteady");
    flatDef.scenario.seed = seed;
    hillDef.scenario.seed = seed;
    Track flat = fly(flatDef, 90.0), hill = fly(hillDef, 90.0);
    ASSERT_EQ(flat.summary.status, RunStatus::Ok) << flat.summary.message;
    ASSERT_EQ(hill.summary.status, RunStatus::Ok) << hill.summary.message;
    const KiteSummary& f = flat.summary.kites[0];
    const KiteSummary& h = hill.summary.kites[0];
    EXPECT_GT(h.angleOfAttackStdDeg, 1.2 * f.angleOfAttackStdDeg)
        << "seed " << seed << ": hill " << h.angleOfAttackStdDeg << " deg, flat " << f.angleOfAttackStdDeg << " deg";
    EXPECT_LE(h.maxStrain, kStrainLimit) << "seed " << seed;
    flatAltitudeStd += f.altitudeStdM / 3.0;
    hillAltitudeStd += h.altitudeStdM / 3.0;
  }
  EXPECT_GT(hillAltitudeStd, flatAltitudeStd) << "hill " << hillAltitudeStd << " m, flat " << flatAltitudeStd << " m";
}

TEST(Flight, ThreeKitesAllFly) {
  Track t = fly(load("three-kites"));
  ASSERT_EQ(t.summary.status, RunStatus::Ok) << t.summary.message;
  ASSERT_EQ(t.summary.kites.size(), 3u);
  for (const KiteSummary& k : t.summary.kites) {
    EXPECT_EQ(k.state, KiteState::Flying) << k.kite;
    // Flying, not dragged along the ground: the line stands well up (a flat kite's
    // trim puts it at 50–70°; anything above 25° is flight) and the kite is high.
    EXPECT_GT(k.elevationMeanDeg, 25.0) << k.kite;
    EXPECT_GT(k.altitudeMeanM, 10.0) << k.kite;
    EXPECT_LE(k.maxStrain, kStrainLimit) << k.kite;
  }
}

TEST(Flight, WithoutWindTheKiteComesDownAndIsGrounded) {
  Track t = fly(load("no-wind"));
  ASSERT_EQ(t.summary.status, RunStatus::Ok) << t.summary.message;
  const KiteSummary& k = t.summary.kites[0];
  EXPECT_EQ(k.state, KiteState::Grounded);
  EXPECT_GE(k.groundedAtS, 0.0);
  // It lies on the flat ground (y = 0): its CG is within a kite's size of it.
  EXPECT_LT(k.finalPositionM.y(), 1.0);
}

TEST(Flight, GaleStaysFiniteAndBounded) {
  WorldDef def = load("gale");
  Track t = fly(def);
  ASSERT_EQ(t.summary.status, RunStatus::Ok) << t.summary.message;
  const KiteSummary& k = t.summary.kites[0];
  EXPECT_LE(k.maxStrain, kStrainLimit);
  // Bound: the dynamic pressure of a gust 4 standard deviations strong, at 1.3× the
  // 10 m speed for the kite's height (log law), on a plate with the largest normal
  // force coefficient (1.3) — doubled for the snatch of a line going taut.
  const double u = 15.0 * (1.0 + 4.0 * 0.25) * 1.3;
  const double bound = 2.0 * 0.5 * def.airDensityKgM3 * 1.3 * 0.96 * u * u;
  EXPECT_LT(k.tensionMaxN, bound);
  EXPECT_GT(k.tensionMeanN, 0.0);
}

TEST(Flight, ReelPaysOutAndTakesInTheLine) {
  Track t = fly(load("reel-out"));
  ASSERT_EQ(t.summary.status, RunStatus::Ok) << t.summary.message;
  // 30 m + 20 s × 1 m/s − 10 s × 1 m/s = 40 m; one segment (0.5 m) of slack either way.
  EXPECT_NEAR(t.summary.kites[0].lineOutM, 40.0, 0.5);
  EXPECT_LE(t.summary.kites[0].maxStrain, kStrainLimit);
}

TEST(Flight, SameScenarioSameStateHash) {
  WorldDef def = load("steady-flight");
  Track a = fly(def, 3.0), b = fly(def, 3.0);
  EXPECT_EQ(a.summary.stateHash, b.summary.stateHash);
  WorldDef other = def;
  other.scenario.seed += 1;
  other.environment.wind.gust.amplitudeFraction = 0.1;  // so the seed matters
  def.environment.wind.gust.amplitudeFraction = 0.1;
  Track c = fly(def, 3.0), d = fly(other, 3.0);
  EXPECT_NE(c.summary.stateHash, d.summary.stateHash);
}

// The snapshot is what the renderer and overlays see: it must describe the same kite
// the simulation flies, and taking one must not disturb the simulation.
TEST(Snapshot, DescribesTheFlyingKiteWithoutChangingTheState) {
  WorldDef def = load("steady-flight");
  auto world = build(def);
  ASSERT_TRUE(world);
  for (int i = 0; i < 500; ++i) ASSERT_EQ(world->step(), RunStatus::Ok);
  const std::uint64_t before = world->stateHash();
  WorldSnapshot snap;
  SnapshotOptions options;
  options.elements = true;
  options.wind = true;
  world->snapshot(snap, options);
  EXPECT_EQ(world->stateHash(), before);
  ASSERT_EQ(snap.kites.size(), 1u);
  const KiteView& k = snap.kites[0];
  EXPECT_EQ(snap.steps, 500u);
  EXPECT_EQ(k.positionWorldM, world->kiteSample(0).kitePositionM);
  // The string runs from the hand to the bridle. Its end nodes hang on Bullet anchors,
  // which are soft (a few cm at 25 N, measured), so the bound is half a segment (0.25 m):
  // the string's own resolution, and well under what a viewer could see.
  ASSERT_GE(k.string.nodesWorldM.size(), 2u);
  const double halfSegmentM = 0.5 * k.sample.lineOutM / static_cast<double>(k.string.nodesWorldM.size() - 1);
  EXPECT_LT((k.string.nodesWorldM.front() - world->kiteSample(0).handPositionM).norm(), halfSegmentM);
  const Vec3 bridleWorld = k.positionWorldM + k.orientationWorld * k.bridleBodyM;
  EXPECT_LT((k.string.nodesWorldM.back() - bridleWorld).norm(), halfSegmentM);
  // The sail grid is n × n (the paper draws at least 12 × 12) and spans the outline.
  EXPECT_GE(k.sailGridPoints, 12);
  EXPECT_EQ(k.sailGridBodyM.size(), static_cast<std::size_t>(k.sailGridPoints * k.sailGridPoints));
  // Loads: gravity is m·g down; the aero force holds the kite up against it and the line.
  EXPECT_LT(k.gravityForceWorldN.y(), 0.0);
  EXPECT_GT(k.aeroForceWorldN.y(), -k.gravityForceWorldN.y());
  EXPECT_GT(k.stringForceAtKiteWorldN.norm(), 1.0);
  EXPECT_FALSE(k.elements.empty());
  ASSERT_TRUE(snap.wind);
  // A second snapshot into the same storage gives the same content.
  WorldSnapshot again = snap;
  world->snapshot(again, options);
  EXPECT_EQ(again.kites[0].string.nodesWorldM, snap.kites[0].string.nodesWorldM);
}

}  // namespace
}  // namespace tako::sim
