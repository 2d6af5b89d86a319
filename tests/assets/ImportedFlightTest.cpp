// An imported kite flies like its built-in twin: the same outline, imported from a
// mesh, must give the same flight in the steady-flight scenario.

#include "MeshFiles.h"

#include "tako/assets/KiteImport.h"
#include "tako/assets/ScenarioLoader.h"
#include "tako/sim/Runner.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <unistd.h>

namespace tako::assets {
namespace {

namespace fs = std::filesystem;

sim::RunSummary flySteady(const aero::KiteDef* replacement, const std::string& builtIn, double durationS) {
  auto def = loadWorldDef(fs::path(TAKO_SOURCE_DIR) / "content" / "scenarios" / "steady-flight.json");
  EXPECT_TRUE(def.ok()) << def.error().describe();
  if (!def.ok()) return {};
  def->scenario.durationS = durationS;
  auto kite = loadKite(builtIn);
  EXPECT_TRUE(kite.ok()) << kite.error().describe();
  def->kites[0] = replacement ? *replacement : *kite;
  auto world = sim::World::create(*def);
  EXPECT_TRUE(world.ok()) << world.error().describe();
  if (!world.ok()) return {};
  return sim::run(**world);
}

class ImportedFlight : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() / ("tako-imported-flight-" + std::to_string(::getpid()) + "-" +
                                         std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }
  fs::path m_dir;
};

TEST_F(ImportedFlight, RectangleFromAMeshFliesLikeTheBuiltInRectangle) {
  test::writeObj(m_dir / "rect.obj", {test::quad(-0.4, -0.6, 0.4, 0.6)});
  ImportOptions o;
  o.name = "twin";
  o.kitesDir = m_dir;
  auto rep = importKite(m_dir / "rect.obj", o);
  ASSERT_TRUE(rep.ok()) << rep.error().describe();
  auto imported = aero::loadKiteFile(m_dir / "twin" / "kite.json");
  ASSERT_TRUE(imported.ok()) << imported.error().describe();
  const sim::RunSummary a = flySteady(nullptr, "rectangle", 60.0), b = flySteady(&*imported, "rectangle", 60.0);
  ASSERT_EQ(a.kites.size(), 1u);
  ASSERT_EQ(b.kites.size(), 1u);
  ASSERT_EQ(b.status, sim::RunStatus::Ok) << b.message;
  // Same outline, same rules for bridle, spars and tails as the shipped file: the
  // import reproduces the shipped rectangle's numbers (to the micrometre rounding of
  // kite.json), so the flights agree to far better than the steady flight's own wander
  // (< 3° rms, tests/scenarios): 0.1° and 0.5 % are a thousandth of the physics' scale.
  EXPECT_NEAR(b.kites[0].elevationMeanDeg, a.kites[0].elevationMeanDeg, 0.1);
  EXPECT_NEAR(b.kites[0].tensionMeanN, a.kites[0].tensionMeanN, 0.005 * a.kites[0].tensionMeanN);
  EXPECT_NEAR(b.kites[0].angleOfAttackMeanDeg, a.kites[0].angleOfAttackMeanDeg, 0.1);
}

TEST_F(ImportedFlight, AutoDiamondFlightConvergesAsItsStaircaseIsRefined) {
  // A diamond has no exact band decomposition: its flight must settle as the staircase
  // follows the outline more closely (20 % → 10 % shape tolerance: 5 → 9 bands).
  test::TestMesh d;
  d.positions = {Vec3(0, -0.5, 0), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0), Vec3(-0.5, 0, 0)};
  d.uv = {Vec2(0.5, 0), Vec2(1, 0.5), Vec2(0.5, 1), Vec2(0, 0.5)};
  d.indices = {0, 1, 2, 0, 2, 3};
  test::writeObj(m_dir / "diamond.obj", {d});
  std::vector<aero::KiteDef> defs;
  for (const double tol : {0.2, 0.1}) {
    ImportOptions o;
    o.name = tol > 0.15 ? "coarse" : "fine";
    o.kitesDir = m_dir;
    o.bands.shapeTolerance = tol;
    auto rep = importKite(m_dir / "diamond.obj", o);
    ASSERT_TRUE(rep.ok()) << rep.error().describe();
    defs.push_back(rep->def);
  }
  ASSERT_LT(defs[0].pitchSet.size(), defs[1].pitchSet.size());
  const sim::RunSummary a = flySteady(&defs[0], "diamond", 60.0), b = flySteady(&defs[1], "diamond", 60.0);
  ASSERT_EQ(a.kites.size(), 1u);
  ASSERT_EQ(b.kites.size(), 1u);
  ASSERT_EQ(a.status, sim::RunStatus::Ok) << a.message;
  ASSERT_EQ(b.status, sim::RunStatus::Ok) << b.message;
  EXPECT_EQ(a.kites[0].state, sim::KiteState::Flying);
  EXPECT_EQ(b.kites[0].state, sim::KiteState::Flying);
  // Converged trim and pull: a tenth of the 10 % the flight tests allow against the
  // equilibrium (tests/scenarios). The elevation moves more with the bands' layout
  // (measured 61.9° vs 65.4° at equal tension and trim; docs/import.md): it is held to
  // the flight tests' own 10 %.
  EXPECT_NEAR(b.kites[0].tensionMeanN, a.kites[0].tensionMeanN, 0.01 * a.kites[0].tensionMeanN);
  EXPECT_NEAR(b.kites[0].angleOfAttackMeanDeg, a.kites[0].angleOfAttackMeanDeg, 0.1);
  EXPECT_NEAR(b.kites[0].elevationMeanDeg, a.kites[0].elevationMeanDeg, 0.10 * a.kites[0].elevationMeanDeg);
}

}  // namespace
}  // namespace tako::assets
