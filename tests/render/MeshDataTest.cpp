// MeshData: the bow of the sail grid carried onto any mesh by interpolation.
#include "tako/render/MeshData.h"

#include "tako/assets/ScenarioLoader.h"

#include <gtest/gtest.h>

namespace tako::render {
namespace {

// A 3 × 3 grid over [−1, 1] × [−0.5, 0.5] whose bow is z = 0.1·x² (a bowed cross spar):
// at the grid points the bow is exact; between them it is bilinear.
struct BowedGrid {
  std::vector<Vec3> points;
  SailGridView view() const { return {3, points, Vec2(-1.0, -0.5), Vec2(1.0, 0.5)}; }
  BowedGrid() {
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 3; ++ix) {
        const double x = -1.0 + ix, y = -0.5 + 0.5 * iy;
        points.emplace_back(x, y, 0.1 * x * x);
      }
  }
};

TEST(MeshData, BowAtGridPointsIsTheGridsBow) {
  BowedGrid g;
  EXPECT_NEAR(bowAt(g.view(), -1.0, 0.0).z(), 0.1, 1e-12);
  EXPECT_NEAR(bowAt(g.view(), 0.0, 0.5).z(), 0.0, 1e-12);
  EXPECT_NEAR(bowAt(g.view(), 1.0, -0.5).z(), 0.1, 1e-12);
}

TEST(MeshData, BowBetweenGridPointsIsBilinearAndClampedOutside) {
  BowedGrid g;
  // Halfway between x = 0 (bow 0) and x = 1 (bow 0.1): 0.05, at any y.
  EXPECT_NEAR(bowAt(g.view(), 0.5, 0.1).z(), 0.05, 1e-12);
  // Past the outline the edge's bow continues.
  EXPECT_NEAR(bowAt(g.view(), 3.0, 0.0).z(), 0.1, 1e-12);
}

TEST(MeshData, HandBuiltMeshIsBowedPerVertexWithUnitNormals) {
  BowedGrid g;
  // A hand-built mesh that does not share the grid's vertices: a strip of 5 × 2 vertices.
  MeshData mesh;
  for (int iy = 0; iy < 2; ++iy)
    for (int ix = 0; ix < 5; ++ix) {
      mesh.positionsBodyM.emplace_back(-1.0f + 0.5f * static_cast<float>(ix), -0.25f + 0.5f * static_cast<float>(iy), 0.0f);
      mesh.normalsBody.emplace_back(0.0f, 0.0f, 1.0f);
      mesh.uv.emplace_back(0.25f * static_cast<float>(ix), static_cast<float>(iy));
      mesh.colours.push_back({255, 255, 255, 255});
    }
  for (std::uint32_t i = 0; i < 4; ++i) mesh.indices.insert(mesh.indices.end(), {i, i + 1, i + 6, i, i + 6, i + 5});
  ASSERT_TRUE(validate(mesh, "strip").ok());
  std::vector<Vec3f> p, n;
  bowVertices(mesh, g.view(), p, n);
  ASSERT_EQ(p.size(), mesh.positionsBodyM.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = mesh.positionsBodyM[i].x();
    // Linear between grid columns: |x| at the grid's spacing of 1 m → 0.1·|x| for |x| ≤ 1.
    EXPECT_NEAR(p[i].z(), 0.1 * std::abs(x), 1e-6) << "vertex " << i;
    EXPECT_NEAR(n[i].norm(), 1.0f, 1e-5f);
    EXPECT_GT(n[i].z(), 0.0f) << "normals keep the flat mesh's side";
  }
  // The bowed surface tilts: at the right edge the normal leans toward −x.
  EXPECT_LT(n[4].x(), -0.01f);
}

TEST(MeshData, ValidateNamesWhatIsWrong) {
  MeshData mesh;
  EXPECT_FALSE(validate(mesh, "empty").ok());
  mesh.positionsBodyM = {Vec3f::Zero(), Vec3f::UnitX(), Vec3f::UnitY()};
  mesh.normalsBody = {Vec3f::UnitZ(), Vec3f::UnitZ(), Vec3f::UnitZ()};
  mesh.uv = {Vec2f::Zero(), Vec2f::Zero(), Vec2f::Zero()};
  mesh.colours = {Rgba8{}, Rgba8{}, Rgba8{}};
  mesh.indices = {0, 1, 3};
  auto s = validate(mesh, "bad.glb");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().describe().find("past the last vertex"), std::string::npos) << s.error().describe();
  mesh.indices = {0, 1, 2};
  EXPECT_TRUE(validate(mesh, "good").ok());
}

TEST(MeshData, SailMeshCoversTheOutlineInTheBodyFrame) {
  auto kite = assets::loadKite("rectangle");
  ASSERT_TRUE(kite.ok()) << kite.error().describe();
  const MeshData mesh = makeSailMesh(*kite, 12, Image::filled(4, 4, {255, 0, 0, 255}));
  ASSERT_TRUE(validate(mesh, "rectangle").ok());
  EXPECT_EQ(mesh.positionsBodyM.size(), 144u);
  EXPECT_EQ(mesh.indices.size(), 11u * 11u * 6u);
  // The rectangle kite is 0.8 × 1.2 m: the mesh spans exactly that.
  float minX = 1e9f, maxX = -1e9f, minY = 1e9f, maxY = -1e9f;
  for (const auto& p : mesh.positionsBodyM) {
    minX = std::min(minX, p.x());
    maxX = std::max(maxX, p.x());
    minY = std::min(minY, p.y());
    maxY = std::max(maxY, p.y());
  }
  EXPECT_NEAR(maxX - minX, 0.8f, 1e-5f);
  EXPECT_NEAR(maxY - minY, 1.2f, 1e-5f);
  // The top edge (+y) samples the image's top row (v = 0).
  EXPECT_FLOAT_EQ(mesh.uv.back().y(), 0.0f);
}

}  // namespace
}  // namespace tako::render
