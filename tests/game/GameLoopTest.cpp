// The whole game loop, headless: every camera with every kite renders without a GL
// error, overlays included; a device that is missing or disappears hands the line to
// the mouse and the game goes on.
#include "Game.h"

#include <SDL2/SDL.h>
#include "support/VirtualController.h"
#include <gtest/gtest.h>

#include <cstdlib>

namespace tako::game {
namespace {

// Headless GL through SDL's offscreen driver, set here rather than through CTest: the
// test helper's ENVIRONMENT list reaches CTest as separate arguments, so only its first
// entry is applied (reported to the lead).
const bool kOffscreen = [] { return ::setenv("SDL_VIDEODRIVER", "offscreen", 1) == 0; }();

GameOptions small() {
  GameOptions o;
  o.widthPx = 192;
  o.heightPx = 108;
  o.screenshot = "unused.png";  // capture mode: hidden window, lockstep
  o.warmupS = 0.0;
  return o;
}

TEST(GameLoop, EveryCameraWithEveryKiteRendersWithoutGlErrors) {
  for (const char* kite : {"rectangle", "diamond", "yakko"}) {
    GameOptions o = small();
    o.kites = {kite};
    auto game = Game::create(o);
    ASSERT_TRUE(game.ok()) << game.error().describe();
    for (auto camera : {render::CameraMode::Flyer, render::CameraMode::Chase, render::CameraMode::Orbit}) {
      (*game)->setCamera(camera);
      (*game)->runLockstep(2);
    }
    EXPECT_EQ((*game)->renderer().glErrorCount(), 0u) << kite << ": " << (*game)->renderer().lastGlError();
    EXPECT_TRUE((*game)->renderer().debugOutput()) << "llvmpipe has KHR_debug: errors would be reported";
  }
}

TEST(GameLoop, AllOverlaysOnThreeKitesNoGlErrors) {
  GameOptions o = small();
  o.kites = {"rectangle", "diamond", "yakko"};
  o.overlays = {"all"};
  o.environment = "hill";
  auto game = Game::create(o);
  ASSERT_TRUE(game.ok()) << game.error().describe();
  (*game)->runLockstep(3);
  EXPECT_EQ((*game)->shownSnapshot().kites.size(), 3u);
  EXPECT_NE((*game)->shownSnapshot().wind, nullptr) << "the wind view asked for the grid";
  EXPECT_FALSE((*game)->shownSnapshot().kites[0].elements.empty()) << "the force view asked for elements";
  EXPECT_EQ((*game)->renderer().glErrorCount(), 0u) << (*game)->renderer().lastGlError();
}

TEST(GameLoop, MissingDeviceAndBadNamesFallBack) {
  GameOptions o = small();
  o.device = "controller";  // no controller on a headless machine
  o.kites = {"kite-that-is-not-there"};
  o.overlays = {"sparkles"};
  o.kiteTexture = "/nonexistent/texture.png";
  auto game = Game::create(o);
  ASSERT_TRUE(game.ok()) << game.error().describe();
  EXPECT_EQ((*game)->deviceName(), "mouse+keyboard");
  // kite, overlay, texture, device: each said what was wrong.
  EXPECT_GE((*game)->warnings().size(), 4u);
  (*game)->runLockstep(1);
  EXPECT_EQ((*game)->renderer().glErrorCount(), 0u);
}

TEST(GameLoop, ControllerUnpluggedMidFlightHandsTheLineToTheMouse) {
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER), 0) << SDL_GetError();
  // A virtual game controller (SDL 2.24+), plugged in before the game starts.
  const int index = test::attachVirtualGameController();
  ASSERT_GE(index, 0) << SDL_GetError();
  GameOptions o = small();
  o.device = "controller";
  auto game = Game::create(o);
  ASSERT_TRUE(game.ok()) << game.error().describe();
  EXPECT_NE((*game)->deviceName(), "mouse+keyboard");
  (*game)->runLockstep(2);
  SDL_JoystickDetachVirtual(index);
  (*game)->runLockstep(2);
  EXPECT_EQ((*game)->deviceName(), "mouse+keyboard");
  ASSERT_FALSE((*game)->warnings().empty());
  EXPECT_NE((*game)->warnings().back().find("disconnected"), std::string::npos) << (*game)->warnings().back();
  (*game)->runLockstep(2);
  EXPECT_EQ((*game)->renderer().glErrorCount(), 0u);
  game->reset();
  SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER);
}

}  // namespace
}  // namespace tako::game
