// tako-game's command line.
#include "GameOptions.h"

#include <gtest/gtest.h>

namespace tako::game {
namespace {

TEST(GameOptions, DefaultsAreOneRectangleOverTheFlatField) {
  auto o = parseOptions({});
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o->kites, std::vector<std::string>{"rectangle"});
  EXPECT_EQ(o->environment, "flat-field");
  EXPECT_EQ(o->device, "mouse");
  EXPECT_EQ(o->camera, render::CameraMode::Flyer);
  EXPECT_TRUE(o->screenshot.empty());
}

TEST(GameOptions, ListsAndCapture) {
  auto o = parseOptions({"--kite", "diamond", "yakko", "--overlay", "forces", "wind", "--camera", "chase", "--screenshot", "a.png",
                         "--frames", "3", "--wind", "7.5", "--size", "320", "200"});
  ASSERT_TRUE(o.ok()) << o.error().describe();
  EXPECT_EQ(o->kites, (std::vector<std::string>{"diamond", "yakko"}));
  EXPECT_EQ(o->overlays, (std::vector<std::string>{"forces", "wind"}));
  EXPECT_EQ(o->camera, render::CameraMode::Chase);
  EXPECT_EQ(o->screenshot, "a.png");
  EXPECT_EQ(o->frames, 3);
  EXPECT_DOUBLE_EQ(*o->windSpeedMps, 7.5);
  EXPECT_EQ(o->widthPx, 320);
}

TEST(GameOptions, MatchWithPlayersAndDevices) {
  auto o = parseOptions({"--match", "content/matches/duel.json", "--players", "2", "--devices", "mouse", "osc", "--camera", "match"});
  ASSERT_TRUE(o.ok()) << o.error().describe();
  EXPECT_EQ(o->match, "content/matches/duel.json");
  EXPECT_EQ(o->players, 2);
  EXPECT_EQ(o->devices, (std::vector<std::string>{"mouse", "osc"}));
  EXPECT_EQ(o->camera, render::CameraMode::Match);
  EXPECT_TRUE(o->cameraGiven);
  auto plain = parseOptions({"--match", "m.json"});
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->players, -1) << "the file's pilots";
  EXPECT_FALSE(plain->cameraGiven);
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--match", "m.json", "--players", "7"},
                                               {"--match", "m.json", "--players", "1.5"},
                                               {"--match", "m.json", "--devices", "mouse", "mouse"},
                                               {"--match", "m.json", "--devices", "wiimote"},
                                               {"--players", "1"},
                                               {"--match", "m.json", "--scenario", "s.json"}}) {
    auto bad = parseOptions(args);
    EXPECT_FALSE(bad.ok()) << args[2 % args.size()];
  }
}

TEST(GameOptions, BadInputNamesTheOption) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--camera", "drone"}, {"--wind", "fast"}, {"--frames"},
                                               {"--device", "joystick"}, {"--render-scale", "3"}, {"--realtime-priority", "-1"}, {"--fly"}}) {
    auto o = parseOptions(args);
    ASSERT_FALSE(o.ok()) << args[0];
    EXPECT_NE(o.error().describe().find(args[0]), std::string::npos) << o.error().describe();
  }
}

}  // namespace
}  // namespace tako::game
