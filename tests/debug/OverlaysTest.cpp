// Overlays: toggled by name, nothing built while off, and what is built follows the physics.
#include "tako/debug/Overlays.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace tako::debug {
namespace {

struct Flight {
  sim::WorldDef def;
  std::unique_ptr<sim::World> world;
  sim::WorldSnapshot snap;
  explicit Flight(const char* scenario = "steady-flight.json") {
    auto d = assets::loadWorldDef(std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios" / scenario);
    EXPECT_TRUE(d.ok()) << d.error().describe();
    def = *d;
    auto w = sim::World::create(def);
    EXPECT_TRUE(w.ok());
    world = std::move(*w);
    for (int i = 0; i < 300; ++i) world->step();
    world->snapshot(snap, {true, true});
  }
};

TEST(Overlays, ToggledByNameWithClearErrors) {
  OverlaySet set;
  EXPECT_FALSE(set.anyEnabled());
  ASSERT_TRUE(set.set("wind", true).ok());
  EXPECT_TRUE(set.enabled("wind"));
  EXPECT_TRUE(set.needsWind());
  EXPECT_FALSE(set.needsElements());
  const Status bad = set.set("vorticity", true);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().describe().find("forces"), std::string::npos) << "lists the known names: " << bad.error().describe();
  ASSERT_TRUE(set.set("all", true).ok());
  for (auto name : kOverlayNames) EXPECT_TRUE(set.enabled(name)) << name;
  ASSERT_TRUE(set.set("all", false).ok());
  EXPECT_FALSE(set.anyEnabled());
}

TEST(Overlays, NothingIsBuiltWhileOff) {
  Flight f;
  OverlaySet off;
  OverlayContext context;
  context.kites = f.def.kites;
  DebugDrawQueue queue;
  EXPECT_EQ(buildOverlays(off, f.snap, context, queue), 0u);
  queue.publish();
  EXPECT_EQ(queue.published().size(), 0u);
}

TEST(Overlays, ForcesPointAlongTheKitesLoads) {
  Flight f;
  OverlaySet set;
  ASSERT_TRUE(set.set("forces", true).ok());
  OverlayContext context;
  DebugDrawQueue queue;
  const std::size_t added = buildOverlays(set, f.snap, context, queue);
  queue.publish();
  const DebugFrame frame = queue.published();
  const sim::KiteView& k = f.snap.kites[0];
  ASSERT_FALSE(k.elements.empty());
  EXPECT_EQ(added, 3 + 3 * k.elements.size());
  // The kite's total aero arrow is the aero force scaled, from the CG; gravity points down.
  bool foundAero = false, foundGravity = false;
  for (const DebugArrow& a : frame.arrows) {
    if (a.channel != "debug.forces") continue;
    if (a.vector.isApprox(context.metresPerNewton * k.aeroForceWorldN, 1e-12)) foundAero = true;
    if (a.vector.isApprox(context.metresPerNewton * k.gravityForceWorldN, 1e-12)) foundGravity = a.vector.y() < 0.0;
  }
  EXPECT_TRUE(foundAero);
  EXPECT_TRUE(foundGravity);
}

// A tail hanging straight down pulls the kite down by its weight; one blown back at 45°
// pulls along itself with the same vertical part (the quasi-static estimate): √2 W.
TEST(Overlays, TailPullCarriesTheTailsWeightAlongItsFirstLink) {
  sim::RopeView hanging;
  hanging.nodesWorldM = {Vec3(0, 10, 0), Vec3(0, 9.9, 0), Vec3(0, 9.8, 0)};
  const double m = 0.02, g = 9.81;
  EXPECT_TRUE(tailPullAtKiteN(hanging, m, g).isApprox(Vec3(0, -m * g, 0), 1e-12));
  sim::RopeView blown;
  blown.nodesWorldM = {Vec3(0, 10, 0), Vec3(0.1, 9.9, 0)};
  const Vec3 pull = tailPullAtKiteN(blown, m, g);
  EXPECT_NEAR(pull.y(), -m * g, 1e-12);
  EXPECT_NEAR(pull.norm(), std::sqrt(2.0) * m * g, 1e-12);
  // Streaming level: capped at ten times the weight, not infinite.
  sim::RopeView level;
  level.nodesWorldM = {Vec3(0, 10, 0), Vec3(0.1, 10, 0)};
  EXPECT_NEAR(tailPullAtKiteN(level, m, g).norm(), 10.0 * m * g, 1e-12);
  EXPECT_TRUE(tailPullAtKiteN(sim::RopeView{}, m, g).isZero());
}

TEST(Overlays, ForcesShowEachTailsPullAtItsAttachment) {
  Flight f;
  OverlaySet set;
  ASSERT_TRUE(set.set("forces", true).ok());
  OverlayContext context;
  context.kites = f.def.kites;
  DebugDrawQueue queue;
  buildOverlays(set, f.snap, context, queue);
  queue.publish();
  const DebugFrame frame = queue.published();
  const sim::KiteView& k = f.snap.kites[0];
  ASSERT_FALSE(k.tails.empty()) << "the steady flight's kite has tails";
  std::size_t found = 0;
  for (std::size_t t = 0; t < k.tails.size(); ++t) {
    const Vec3 expected = context.tailMetresPerNewton * tailPullAtKiteN(k.tails[t], f.def.kites[0].tails[t].massKg, 9.81);
    for (const DebugArrow& a : frame.arrows)
      if (a.channel == "debug.forces" && a.origin.isApprox(k.tails[t].nodesWorldM.front(), 1e-12) && a.vector.isApprox(expected, 1e-12)) {
        ++found;
        // It pulls the kite down (the tail hangs below it).
        EXPECT_LT(a.vector.y(), 0.0);
        break;
      }
  }
  EXPECT_EQ(found, k.tails.size());
  std::size_t labels = 0;
  for (const DebugLabel& l : frame.labels) labels += l.text.rfind("tail ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(labels, k.tails.size());
}

TEST(Overlays, ElementRectanglesCarryAlphaClCd) {
  Flight f;
  OverlaySet set;
  ASSERT_TRUE(set.set("elements", true).ok());
  OverlayContext context;
  context.kites = f.def.kites;
  DebugDrawQueue queue;
  buildOverlays(set, f.snap, context, queue);
  queue.publish();
  const DebugFrame frame = queue.published();
  // The rectangle kite: one pitch-set rectangle of 2 × 3 cells and no roll set (the pitch
  // set doubles as the roll set): 6 + 6 cells, 4 edges and one label each.
  const std::size_t cells = f.snap.kites[0].elements.size();
  EXPECT_EQ(frame.lines.size(), 4 * cells);
  ASSERT_EQ(frame.labels.size(), cells);
  EXPECT_NE(frame.labels[0].text.find("CL"), std::string::npos);
}

TEST(Overlays, WindArrowsBlowDownwindOnTheSlice) {
  Flight f;
  ASSERT_NE(f.snap.wind, nullptr);
  OverlaySet set;
  ASSERT_TRUE(set.set("wind", true).ok());
  OverlayContext context;
  context.windSliceHeightM = 10.0;
  DebugDrawQueue queue;
  EXPECT_EQ(buildOverlays(set, f.snap, context, queue), static_cast<std::size_t>(context.windArrowsPerSide * context.windArrowsPerSide));
  queue.publish();
  // The flat field's wind blows toward +X: every arrow on a slice 10 m up points downwind.
  for (const DebugArrow& a : queue.published().arrows) {
    EXPECT_GT(a.vector.x(), 0.0);
    EXPECT_GT(a.vector.x(), 3.0 * std::abs(a.vector.z()));
  }
}

TEST(Overlays, TerrainCellsOutlineTheHill) {
  Flight f("hill-unsteady.json");
  ASSERT_NE(f.snap.wind, nullptr);
  OverlaySet set;
  ASSERT_TRUE(set.set("terrain-cells", true).ok());
  OverlayContext context;
  DebugDrawQueue queue;
  EXPECT_GT(buildOverlays(set, f.snap, context, queue), 0u);
  queue.publish();
  // Boxes of 12 edges, and the highest one reaches up the hill (the hill is 9 m high).
  const DebugFrame frame = queue.published();
  EXPECT_EQ(frame.lines.size() % 12, 0u);
  double top = 0.0;
  for (const DebugLine& l : frame.lines) top = std::max(top, std::max(l.from.y(), l.to.y()));
  EXPECT_GT(top, 4.0);
}

}  // namespace
}  // namespace tako::debug
