#include "tako/haptics/HapticsConfig.h"
#include "tako/haptics/ScriptedDevice.h"

#include <gtest/gtest.h>

namespace tako::haptics {
namespace {

TEST(HapticsConfig, EmptyFileGivesTheDefaults) {
  auto c = readHapticsConfigText("{}", "<test>");
  ASSERT_TRUE(c.ok()) << c.error().describe();
  EXPECT_EQ(c->servo.shaping.betaF, ForceShapingDef{}.betaF);
  EXPECT_EQ(c->servo.mapping.axes, MappingDef{}.axes);
  EXPECT_EQ(c->osc.port, 0);
}

TEST(HapticsConfig, ReadsEveryGroup) {
  auto c = readHapticsConfigText(R"({
    "servo": {"rate_hz": 500, "max_hand_speed_mps": 4, "realtime_priority": 10},
    "mapping": {"scale": 5, "origin_m": [0, 1.2, 0], "axes": [0, 1, 2], "signs": [1, 1, -1]},
    "shaping": {"beta_f": 0.08, "max_force_n": 2.0, "ramp_slope_n_per_s": 4, "low_pass_tau_s": 0.002, "watchdog_s": 0.02},
    "osc": {"port": 9000, "limits": {"max_force_n": 7.9}},
    "controller": {"deadzone": 0.2},
    "mouse_keyboard": {"metres_per_pixel": 0.001}
  })", "<test>");
  ASSERT_TRUE(c.ok()) << c.error().describe();
  EXPECT_EQ(c->servo.rateHz, 500.0);
  EXPECT_EQ(c->servo.realtimePriority, 10);
  EXPECT_EQ(c->servo.mapping.signs[2], -1);
  EXPECT_EQ(c->servo.mapping.originWorldM, Vec3(0, 1.2, 0));
  EXPECT_EQ(c->servo.shaping.betaF, 0.08);  // a child's setting: lighter pull
  EXPECT_EQ(c->osc.port, 9000);
  EXPECT_EQ(c->osc.limits.maxForceN, 7.9);
  EXPECT_EQ(c->controller.deadzone, 0.2);
  EXPECT_EQ(c->mouseKeyboard.metresPerPixel, 0.001);
}

TEST(HapticsConfig, ErrorsNameTheFieldAndNeverFallBack) {
  auto unknown = readHapticsConfigText(R"({"shaping": {"beta": 0.1}})", "h.json");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().describe().find("shaping.beta"), std::string::npos);
  auto range = readHapticsConfigText(R"({"shaping": {"max_force_n": -1}})", "h.json");
  ASSERT_FALSE(range.ok());
  EXPECT_NE(range.error().describe().find("max_force_n"), std::string::npos);
  auto notPermutation = readHapticsConfigText(R"({"mapping": {"axes": [0, 0, 1]}})", "h.json");
  ASSERT_FALSE(notPermutation.ok());
  EXPECT_NE(notPermutation.error().describe().find("mapping.axes"), std::string::npos);
  EXPECT_NE(notPermutation.error().describe().find("h.json"), std::string::npos);
  EXPECT_FALSE(readHapticsConfigText(R"({"mapping": {"signs": [1, 0, 1]}})", "h.json").ok());
  EXPECT_FALSE(readHapticsConfigText(R"({"mapping": {"axes": [0, 1]}})", "h.json").ok());
  EXPECT_FALSE(readHapticsConfigText(R"({"osc": {"port": 70000}})", "h.json").ok());
}

TEST(Script, ReadsWaypointsAndRejectsBadOnes) {
  auto s = readScriptText(R"({"waypoints": [{"t_s": 0, "position_m": [0, 0, 0]},
                                            {"t_s": 1, "position_m": [0.05, 0, 0], "buttons": 1, "reel_rate_mps": 0.5}],
                              "loop": true})", "<script>");
  ASSERT_TRUE(s.ok()) << s.error().describe();
  ASSERT_EQ(s->waypoints.size(), 2u);
  EXPECT_EQ(s->waypoints[1].buttons, 1u);
  ScriptedMotion motion(*s);
  EXPECT_NEAR(motion.sample(0.5).positionM.x(), 0.025, 1e-15);
  EXPECT_NEAR(motion.sample(0.5).velocityMps.x(), 0.05, 1e-15);
  auto backwards = readScriptText(R"({"waypoints": [{"t_s": 1, "position_m": [0, 0, 0]}, {"t_s": 0.5, "position_m": [0, 0, 0]}]})", "<script>");
  ASSERT_FALSE(backwards.ok());
  EXPECT_NE(backwards.error().describe().find("waypoints[1].t_s"), std::string::npos);
  EXPECT_FALSE(readScriptText(R"({"waypoints": []})", "<script>").ok());
}

}  // namespace
}  // namespace tako::haptics
