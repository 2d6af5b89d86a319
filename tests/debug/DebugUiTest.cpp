// The ImGui layer: history order, coefficient curves, and the HUD drawn into the frame.
#include "tako/debug/DebugUi.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/render/Render.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include <filesystem>

namespace tako::debug {
namespace {

// Headless GL through SDL's offscreen driver, set here rather than through CTest: the
// test helper's ENVIRONMENT list reaches CTest as separate arguments, so only its first
// entry is applied (reported to the lead).
const bool kOffscreen = [] { return ::setenv("SDL_VIDEODRIVER", "offscreen", 1) == 0; }();

TEST(History, KeepsTheNewestInOrder) {
  History h(3);
  for (int i = 1; i <= 5; ++i) h.add(i);
  std::vector<float> v;
  h.values(v);
  EXPECT_EQ(v, (std::vector<float>{3, 4, 5}));
  EXPECT_DOUBLE_EQ(h.latest(), 5.0);
}

TEST(Curves, LiftRisesFromZeroAndDragGrowsWithAlpha) {
  auto def = assets::loadWorldDef(std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios/steady-flight.json");
  ASSERT_TRUE(def.ok());
  auto c = makeCurves(def->kites[0], def->tables);
  ASSERT_TRUE(c.ok()) << c.error().describe();
  ASSERT_EQ(c->alphaDeg.size(), 91u);
  // A flat plate: no lift at 0°, lift at 20°, and more drag at 60° than at 10°.
  EXPECT_NEAR(c->cl[0], 0.0f, 0.05f);
  EXPECT_GT(c->cl[20], 0.3f);
  EXPECT_GT(c->cd[60], c->cd[10]);
}

TEST(DebugUi, HudIsDrawnIntoTheFrameWithoutGlErrors) {
  render::WindowDef wd;
  wd.widthPx = 480;
  wd.heightPx = 270;
  wd.hidden = true;
  wd.vsync = false;
  auto window = render::Window::create(wd);
  ASSERT_TRUE(window.ok()) << window.error().describe();
  render::RendererDef rd;
  rd.widthPx = 480;
  rd.heightPx = 270;
  rd.shadowMapPx = 256;
  auto renderer = render::Renderer::create(rd);
  ASSERT_TRUE(renderer.ok()) << renderer.error().describe();
  auto ui = DebugUi::create((*window)->sdlWindow(), (*window)->glContext());
  ASSERT_TRUE(ui.ok()) << ui.error().describe();
  sim::WorldSnapshot empty;
  const render::Camera camera;
  auto frame = [&](bool withHud) {
    (*renderer)->render(empty, camera);
    (*renderer)->bindOutput();
    (*ui)->beginFrame();
    if (withHud) {
      HudData hud;
      hud.kiteName = "rectangle";
      hud.tensionN = 20.0;
      (*ui)->hud(hud);
    }
    (*ui)->endFrame(0.0);
    return (*renderer)->readPixels();
  };
  // ImGui's first frame lays out its windows; compare the second frames.
  frame(true);
  const render::Image without = frame(false), with = frame(true);
  // The HUD sits at the bottom left: its gauge changes pixels there.
  int changed = 0;
  for (int y = 200; y < 270; ++y)
    for (int x = 0; x < 200; ++x)
      if (with.at(x, y) != without.at(x, y)) ++changed;
  EXPECT_GT(changed, 500);
  EXPECT_EQ((*renderer)->glErrorCount(), 0u) << (*renderer)->lastGlError();
  ui->reset();
}

// The kenka-dako HUD: a card per flyer along the bottom with a swatch of its colour,
// and the results screen in the middle once the match is over.
TEST(DebugUi, MatchHudCardsAndResultsAreDrawn) {
  render::WindowDef wd;
  wd.widthPx = 640;
  wd.heightPx = 360;
  wd.hidden = true;
  wd.vsync = false;
  auto window = render::Window::create(wd);
  ASSERT_TRUE(window.ok()) << window.error().describe();
  render::RendererDef rd;
  rd.widthPx = 640;
  rd.heightPx = 360;
  rd.shadowMapPx = 256;
  auto renderer = render::Renderer::create(rd);
  ASSERT_TRUE(renderer.ok()) << renderer.error().describe();
  auto ui = DebugUi::create((*window)->sdlWindow(), (*window)->glContext());
  ASSERT_TRUE(ui.ok()) << ui.error().describe();
  MatchHudData hud;
  hud.matchName = "duel";
  hud.timeLeftS = 83.0;
  hud.events = {"red cut blue at 42 s"};
  const Color pureRed{1, 0, 0, 1}, pureBlue{0, 0, 1, 1};
  hud.players.push_back({"red", pureRed, "player 1", 20.0, 40.0, 0.1, "WINNER", false, false});
  hud.players.push_back({"blue", pureBlue, "AI 0.5", 0.2, 40.0, 1.0, "CUT", true, false});
  MatchResultsData results;
  results.title = "red wins";
  results.rows.push_back({"red", pureRed, "flying", -1.0, 1, 42.0, 142.0, true});
  results.rows.push_back({"blue", pureBlue, "cut", 42.0, 0, 42.0, 42.0, false});
  sim::WorldSnapshot empty;
  const render::Camera camera;
  auto frame = [&](bool withHud, bool withResults) {
    (*renderer)->render(empty, camera);
    (*renderer)->bindOutput();
    (*ui)->beginFrame();
    if (withHud) (*ui)->matchHud(hud);
    MatchResultsActions a;
    if (withResults) a = (*ui)->matchResults(results);
    EXPECT_FALSE(a.replay || a.quit) << "nobody clicked";
    (*ui)->endFrame(0.0);
    return (*renderer)->readPixels();
  };
  frame(true, true);
  const render::Image bare = frame(false, false), cards = frame(true, false), both = frame(true, true);
  // Pure red and pure blue appear only in the swatches (the sky has no pure red).
  int red = 0, blue = 0, middle = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 640; ++x) {
      const auto p = cards.at(x, y);
      if (p[0] > 200 && p[1] < 40 && p[2] < 40 && y > 240) ++red;
      if (p[2] > 200 && p[0] < 40 && p[1] < 40 && y > 240) ++blue;
    }
  // The results sit right of the middle: they change pixels there, the cards alone do not.
  int cardsOnly = 0;
  for (int y = 90; y < 170; ++y)
    for (int x = 420; x < 600; ++x) {
      if (both.at(x, y) != cards.at(x, y)) ++middle;
      if (cards.at(x, y) != bare.at(x, y)) ++cardsOnly;
    }
  EXPECT_GT(red, 20) << "the red card's swatch at the bottom";
  EXPECT_GT(blue, 20) << "the blue card's swatch at the bottom";
  EXPECT_GT(middle, 1000) << "the results window";
  EXPECT_EQ(cardsOnly, 0);
  EXPECT_EQ((*renderer)->glErrorCount(), 0u) << (*renderer)->lastGlError();
  ui->reset();
}

}  // namespace
}  // namespace tako::debug
