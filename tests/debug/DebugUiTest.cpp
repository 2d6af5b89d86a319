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

}  // namespace
}  // namespace tako::debug
