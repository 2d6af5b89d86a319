// KitePaint: the built-in paintings follow each kite's outline and palette.
#include "tako/render/KitePaint.h"

#include "tako/aero/KiteDef.h"
#include "tako/assets/ScenarioLoader.h"

#include <gtest/gtest.h>

namespace tako::render {
namespace {

TEST(KitePaint, YakkoOutlineIsTheFigureNotItsBoundingBox) {
  auto kite = assets::loadKite("yakko");
  ASSERT_TRUE(kite.ok()) << kite.error().describe();
  // The sleeves (y 0.1–0.4 across the full span) and the body (|x| ≤ 0.2) are sail;
  // below the sleeves at the sides is open air.
  EXPECT_TRUE(onSail(*kite, "yakko", 0.45, 0.25));
  EXPECT_TRUE(onSail(*kite, "yakko", 0.0, -0.3));
  EXPECT_FALSE(onSail(*kite, "yakko", 0.45, -0.3));
}

TEST(KitePaint, AlphaFollowsTheOutline) {
  auto kite = assets::loadKite("diamond");
  ASSERT_TRUE(kite.ok()) << kite.error().describe();
  const Image image = paintKite(*kite, "diamond", 64);
  ASSERT_FALSE(image.empty());
  // A diamond: the corners of its bounding box are cut out, the centre is painted.
  EXPECT_EQ(image.at(0, 0)[3], 0);
  EXPECT_EQ(image.at(image.width - 1, image.height - 1)[3], 0);
  EXPECT_EQ(image.at(image.width / 2, image.height / 2)[3], 255);
}

TEST(KitePaint, RectangleIsVermilionAndIndigoOnPaper) {
  auto kite = assets::loadKite("rectangle");
  ASSERT_TRUE(kite.ok()) << kite.error().describe();
  const Image image = paintKite(*kite, "rectangle", 128);
  // The 0.8 × 1.2 m kite keeps its proportions.
  EXPECT_EQ(image.height, 128);
  EXPECT_NEAR(image.width, 85, 1);
  // The border is indigo (blue-dominant), a point in the red sun away from the ink is vermilion.
  const Rgba8 border = image.at(1, image.height / 2);
  EXPECT_GT(border[2], border[0] + 40);
  // u = -0.15, v = 0.05 of the half-span and half-chord: inside the sun, between the strokes.
  const Rgba8 sun = image.at(static_cast<int>(0.425 * image.width), static_cast<int>(0.475 * image.height));
  EXPECT_GT(sun[0], sun[1] + 80) << int(sun[0]) << "," << int(sun[1]) << "," << int(sun[2]);
}

}  // namespace
}  // namespace tako::render
