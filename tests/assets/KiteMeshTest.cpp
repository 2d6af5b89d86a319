// The shipped kites' painted meshes (made by tools/kitegen): they load by name in the
// body frame, cover their kite file's rectangles, and carry the traditional palette.

#include "tako/assets/KiteMesh.h"
#include "tako/assets/ScenarioLoader.h"

#include <gtest/gtest.h>

namespace tako::assets {
namespace {

TEST(KiteMesh, EveryShippedKiteHasAPaintedMeshInItsBodyFrame) {
  for (const char* name : {"rectangle", "diamond", "yakko"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(kiteMeshPath(name).filename().string(), std::string(name) + ".glb");
    auto def = loadKite(name);
    ASSERT_TRUE(def.ok()) << def.error().describe();
    auto mesh = loadKiteMeshNamed(name);
    ASSERT_TRUE(mesh.ok()) << mesh.error().describe();
    ASSERT_TRUE(mesh->validate(name).ok());
    // Enough vertices for the frame's bow to bend the sail (kitegen's ~4 cm cells).
    EXPECT_GT(mesh->positionsM.size(), 200u);
    // The body frame: the mesh's box, moved back by the CG, is the outline's box.
    const aero::KiteMassProperties mass = aero::computeMassProperties(*def);
    const aero::Outline o = aero::outlineOf(*def);
    Vec3 lo = Vec3::Constant(1e9), hi = -lo;
    for (const Vec3& p : mesh->positionsM) lo = lo.cwiseMin(p + mass.cgM), hi = hi.cwiseMax(p + mass.cgM);
    // The diamond's rhombus reaches past its staircase; the others are their rectangles.
    EXPECT_LE(lo.x(), o.minM.x() + 1e-6);
    EXPECT_GE(hi.y(), o.maxM.y() - 1e-6);
    EXPECT_NEAR(hi.z() - lo.z(), 0.0, 1e-9);  // flat: the bow comes from the renderer
    // Paper white, vermilion and indigo each cover a real part of the painting.
    int paper = 0, red = 0, indigo = 0, opaque = 0;
    const Image& t = mesh->texture;
    for (int y = 0; y < t.height; y += 4)
      for (int x = 0; x < t.width; x += 4) {
        const Vec4 c = t.pixel(x, y);
        if (c.w() < 0.99) continue;
        ++opaque;
        paper += c.x() > 0.9 && c.y() > 0.85 && c.z() > 0.75;
        red += c.x() > 0.7 && c.y() < 0.3 && c.z() < 0.3;
        indigo += c.z() > 0.3 && c.x() < 0.2 && c.y() < 0.3;
      }
    ASSERT_GT(opaque, 0);
    EXPECT_GT(paper, opaque / 10);
    EXPECT_GT(red, opaque / 20);
    EXPECT_GT(indigo, opaque / 20);
  }
}

TEST(KiteMesh, AKiteWithoutAMeshSaysWhichFileIsMissing) {
  auto mesh = loadKiteMeshNamed("no-such-kite");
  ASSERT_FALSE(mesh.ok());
  EXPECT_NE(mesh.error().describe().find("no-such-kite"), std::string::npos);
}

}  // namespace
}  // namespace tako::assets
