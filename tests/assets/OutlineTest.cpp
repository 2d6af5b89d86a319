// Auto rectangles (§3.7 of the seed paper done by program): a rectangle is one band
// each way, a diamond a symmetric staircase whose area converges to the diamond's,
// the yakko's outline its body and sleeves.

#include "tako/assets/Outline.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tako::assets {
namespace {

// Polygons as triangle fans from their first point (convex pieces only).
struct Shape {
  std::vector<Vec2> points;
  std::vector<std::uint32_t> indices;
  void addRect(double x0, double y0, double x1, double y1) {
    const auto b = static_cast<std::uint32_t>(points.size());
    points.insert(points.end(), {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)});
    indices.insert(indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
};

Shape diamond() {
  Shape s;
  s.points = {Vec2(0, -0.5), Vec2(0.5, 0), Vec2(0, 0.5), Vec2(-0.5, 0)};
  s.indices = {0, 1, 2, 0, 2, 3};
  return s;
}

// The paper's yakko (docs/kite-format.md): a 0.4 × 0.8 m body, sleeves 1.0 m across
// from y = 0.1 to 0.4 m.
Shape yakko() {
  Shape s;
  s.addRect(-0.2, -0.4, 0.2, 0.4);
  s.addRect(-0.5, 0.1, -0.2, 0.4);
  s.addRect(0.2, 0.1, 0.5, 0.4);
  return s;
}

double area(const std::vector<aero::RectangleDef>& set) {
  double a = 0;
  for (const auto& r : set) a += r.sizeM.prod();
  return a;
}

TEST(Outline, RectangleIsOneBandEachWay) {
  Shape s;
  s.addRect(-0.4, -0.6, 0.4, 0.6);
  auto d = decomposeOutline(rasteriseOutline(s.points, s.indices, 256));
  ASSERT_TRUE(d.ok()) << d.error().describe();
  ASSERT_EQ(d->pitchSet.size(), 1u);
  ASSERT_EQ(d->rollSet.size(), 1u);
  // The raster spans the box exactly, so the band is the rectangle to round-off.
  EXPECT_NEAR(d->pitchSet[0].sizeM.x(), 0.8, 1e-12);
  EXPECT_NEAR(d->pitchSet[0].sizeM.y(), 1.2, 1e-12);
  EXPECT_NEAR(d->rollSet[0].centerM.norm(), 0.0, 1e-12);
  EXPECT_NEAR(d->pitchShapeError, 0.0, 1e-12);
}

TEST(Outline, DiamondIsASymmetricStaircase) {
  const Shape s = diamond();
  auto d = decomposeOutline(rasteriseOutline(s.points, s.indices, 256));
  ASSERT_TRUE(d.ok()) << d.error().describe();
  const auto& p = d->pitchSet;
  ASSERT_GE(p.size(), 3u);
  // Symmetric about x = 0 to a raster cell (1/256 m), heights rising to the middle.
  const double cell = 1.0 / 256;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[p.size() - 1 - i];
    EXPECT_NEAR(a.centerM.x(), -b.centerM.x(), cell) << i;
    EXPECT_NEAR(a.sizeM.x(), b.sizeM.x(), cell) << i;
    EXPECT_NEAR(a.sizeM.y(), b.sizeM.y(), 2 * cell) << i;
    EXPECT_NEAR(a.centerM.y(), 0.0, cell) << i;
    if (i + 1 < (p.size() + 1) / 2) {
      EXPECT_LT(a.sizeM.y(), p[i + 1].sizeM.y()) << i;
    }
  }
  // The roll set is the same staircase turned: the diamond is symmetric under x ↔ y.
  ASSERT_EQ(d->rollSet.size(), p.size());
  EXPECT_NEAR(area(d->rollSet), area(p), 1e-9);
  EXPECT_LE(d->pitchShapeError, BandOptions{}.shapeTolerance);
}

TEST(Outline, DiamondAreaConvergesWithResolution) {
  // Both the raster and the band count refine: the area error must shrink toward the
  // diamond's 0.5 m², and the staircase must follow the slanted edges more closely.
  const Shape s = diamond();
  double lastAreaErr = 1e9, lastShape = 1e9;
  for (const auto& [cells, tol] : {std::pair{32, 0.2}, std::pair{128, 0.1}, std::pair{512, 0.05}}) {
    BandOptions o;
    o.shapeTolerance = tol;
    o.maxBands = 64;
    auto d = decomposeOutline(rasteriseOutline(s.points, s.indices, cells), o);
    ASSERT_TRUE(d.ok()) << d.error().describe();
    const double err = std::abs(area(d->pitchSet) - 0.5);
    // Half a cell of the 2√2 m perimeter bounds the raster's area error.
    EXPECT_LE(err, 0.5 * (1.0 / cells) * 2.0 * std::sqrt(2.0)) << cells;
    EXPECT_LT(err, lastAreaErr + 1e-12) << cells;
    EXPECT_LT(d->pitchShapeError, lastShape) << cells;
    lastAreaErr = err;
    lastShape = d->pitchShapeError;
  }
  EXPECT_LT(lastAreaErr, 0.002);
}

TEST(Outline, YakkoIsItsBodyAndSleeves) {
  const Shape s = yakko();
  auto d = decomposeOutline(rasteriseOutline(s.points, s.indices, 250));  // 4 mm cells: the edges fall on cell edges
  ASSERT_TRUE(d.ok()) << d.error().describe();
  // Pitch: sleeve, body, sleeve — the shipped yakko's three rectangles.
  ASSERT_EQ(d->pitchSet.size(), 3u);
  const double cell = 0.004;
  EXPECT_NEAR(d->pitchSet[0].centerM.x(), -0.35, cell);
  EXPECT_NEAR(d->pitchSet[0].sizeM.y(), 0.3, cell);
  EXPECT_NEAR(d->pitchSet[0].centerM.y(), 0.25, cell);
  EXPECT_NEAR(d->pitchSet[1].sizeM.x(), 0.4, cell);
  EXPECT_NEAR(d->pitchSet[1].sizeM.y(), 0.8, cell);
  EXPECT_NEAR(d->pitchSet[2].centerM.x(), 0.35, cell);
  // Roll: the body below the sleeves, then the sleeve band across the whole span.
  ASSERT_EQ(d->rollSet.size(), 2u);
  EXPECT_NEAR(d->rollSet[0].sizeM.x(), 0.4, cell);
  EXPECT_NEAR(d->rollSet[0].sizeM.y(), 0.5, cell);
  EXPECT_NEAR(d->rollSet[1].sizeM.x(), 1.0, cell);
  EXPECT_NEAR(d->rollSet[1].centerM.y(), 0.25, cell);
  // Area 0.32 + 0.18 = 0.5 m², exact on this raster.
  EXPECT_NEAR(area(d->pitchSet), 0.5, 1e-9);
  EXPECT_NEAR(area(d->rollSet), 0.5, 1e-9);
}

TEST(Outline, ARingCannotBeBandsAndSaysSo) {
  Shape s;  // a square frame: every middle column has a hole
  s.addRect(-0.5, -0.5, 0.5, -0.4);
  s.addRect(-0.5, 0.4, 0.5, 0.5);
  s.addRect(-0.5, -0.4, -0.4, 0.4);
  s.addRect(0.4, -0.4, 0.5, 0.4);
  auto d = decomposeOutline(rasteriseOutline(s.points, s.indices, 128));
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("--rectangles"), std::string::npos) << d.error().describe();
}

}  // namespace
}  // namespace tako::assets
