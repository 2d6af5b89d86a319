#include "KiteLooks.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Paths.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace tako::game {
namespace {

// The conversion keeps every texel where the painter put it: assets stores the bottom
// row first with v up, the renderer the top row first with v down.
TEST(KiteLooks, ConversionFlipsRowsAndVTogether) {
  assets::KiteMesh mesh;
  mesh.positionsM = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  mesh.normals = {Vec3::UnitZ(), Vec3::UnitZ(), Vec3::UnitZ()};
  mesh.uv = {Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(0.0, 1.0)};
  mesh.colours = {Vec4(1, 1, 1, 1), Vec4(0.5, 0.25, 0, 1), Vec4(1, 1, 1, 1)};
  mesh.indices = {0, 1, 2};
  mesh.texture.width = 1;
  mesh.texture.height = 2;
  mesh.texture.rgba = {255, 0, 0, 255, /* row 0 = bottom: red */ 0, 0, 255, 255 /* top: blue */};
  const render::MeshData out = toRenderMesh(mesh);
  ASSERT_TRUE(render::validate(out, "test").ok());
  EXPECT_EQ(out.texture.at(0, 0), (render::Rgba8{0, 0, 255, 255}));  // the renderer's top row: blue
  EXPECT_EQ(out.texture.at(0, 1), (render::Rgba8{255, 0, 0, 255}));
  // v = 0 (the bottom, red) becomes the renderer's v = 1 (its bottom row).
  EXPECT_FLOAT_EQ(out.uv[0].y(), 1.0f);
  EXPECT_FLOAT_EQ(out.uv[2].y(), 0.0f);
  EXPECT_EQ(out.colours[1], (render::Rgba8{128, 64, 0, 255}));
  EXPECT_EQ(out.indices, mesh.indices);
}

// The shipped kites fly with their paintings: each has a mesh that loads, in its own
// body frame (centred on its CG: the vertices straddle the origin across the span).
TEST(KiteLooks, ShippedKitesHaveTheirPaintedMesh) {
  for (const char* name : {"rectangle", "diamond", "yakko"}) {
    auto def = assets::loadKite(name);
    ASSERT_TRUE(def.ok()) << def.error().describe();
    auto look = loadPaintedKite(name, *def);
    ASSERT_TRUE(look.ok()) << look.error().describe();
    ASSERT_TRUE(look->has_value()) << name;
    const render::MeshData& mesh = **look;
    EXPECT_FALSE(mesh.texture.empty()) << name;
    float minX = 1e9f, maxX = -1e9f;
    for (const auto& p : mesh.positionsBodyM) minX = std::min(minX, p.x()), maxX = std::max(maxX, p.x());
    EXPECT_LT(minX, 0.0f) << name;
    EXPECT_GT(maxX, 0.0f) << name;
  }
}

// No mesh is not an error (the built-in painting is used); a broken mesh is, by file name.
TEST(KiteLooks, NoMeshIsNothingAndABrokenMeshIsNamed) {
  auto def = assets::loadKite("rectangle");
  ASSERT_TRUE(def.ok());
  auto none = loadPaintedKite("inline", *def);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());

  // A content folder of our own, with a kite whose mesh file is not a glb.
  const auto root = std::filesystem::temp_directory_path() / ("tako-looks-" + std::to_string(::getpid()));
  std::filesystem::create_directories(root / "kites");
  std::filesystem::copy_file(paths::contentPath("kites/rectangle.json"), root / "kites" / "broken.json",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(root / "kites" / "broken.glb") << "not a mesh";
  const std::string saved = paths::contentDir().string();
  ::setenv("TAKO_CONTENT_DIR", root.c_str(), 1);
  auto broken = loadPaintedKite("broken", *def);
  ::setenv("TAKO_CONTENT_DIR", saved.c_str(), 1);
  std::filesystem::remove_all(root);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().describe().find("broken.glb"), std::string::npos) << broken.error().describe();
}

}  // namespace
}  // namespace tako::game
