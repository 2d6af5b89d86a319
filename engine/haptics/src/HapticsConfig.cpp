#include "tako/haptics/HapticsConfig.h"

#include "tako/core/Json.h"

namespace tako::haptics {

namespace {

void readLimits(json::Object& o, DeviceLimits& l) {
  o.optNumber("workspace_radius_m", l.workspaceRadiusM, json::Range::above(0.0));
  o.optNumber("max_force_n", l.maxForceN, json::Range::above(0.0));
  o.optNumber("stiffness_n_per_m", l.stiffnessNpm, json::Range::above(0.0));
}

// Three whole numbers in [lo, hi] written as [a, b, c].
void readInt3(json::Object& o, const char* key, std::array<int, 3>& out, double lo, double hi) {
  std::array<int, 3> values = out;
  std::size_t count = 0;
  const bool present = o.array(key, [&](const json::Value& item, std::size_t index) {
    ++count;
    const auto v = item.asNumber(json::Range::between(lo, hi));
    if (!v) return;
    if (*v != static_cast<double>(static_cast<int>(*v))) {
      item.fail("expected a whole number");
      return;
    }
    if (index < 3) values[index] = static_cast<int>(*v);
  }, 0, false);
  if (!present) return;
  if (count != 3) {
    o.fail(key, "expected exactly three numbers");
    return;
  }
  out = values;
}

Result<HapticsConfig> readConfig(const json::Json& document, const std::string& label) {
  HapticsConfig c;
  json::Reader reader(document, label);
  auto root = reader.root();
  if (root) {
    if (auto s = root->optObject("servo")) {
      s->optNumber("rate_hz", c.servo.rateHz, json::Range::between(10.0, 10000.0));
      s->optNumber("max_hand_speed_mps", c.servo.maxHandSpeedMps, json::Range::above(0.0));
      s->optNumber("spin_s", c.servo.spinS, json::Range::between(0.0, 0.01));
      std::int64_t priority = c.servo.realtimePriority;
      if (s->optInteger("realtime_priority", priority, 0, 99)) c.servo.realtimePriority = static_cast<int>(priority);
    }
    if (auto m = root->optObject("mapping")) {
      m->optNumber("scale", c.servo.mapping.scale, json::Range::above(0.0));
      m->optVec3("origin_m", c.servo.mapping.originWorldM);
      readInt3(*m, "axes", c.servo.mapping.axes, 0.0, 2.0);
      readInt3(*m, "signs", c.servo.mapping.signs, -1.0, 1.0);
    }
    if (auto f = root->optObject("shaping")) {
      f->optNumber("beta_f", c.servo.shaping.betaF, json::Range::atLeast(0.0));
      f->optNumber("max_force_n", c.servo.shaping.maxForceN, json::Range::above(0.0));
      f->optNumber("ramp_slope_n_per_s", c.servo.shaping.rampSlopeNps, json::Range::above(0.0));
      f->optNumber("low_pass_tau_s", c.servo.shaping.lowPassTimeConstantS, json::Range::above(0.0));
      f->optNumber("watchdog_s", c.servo.shaping.watchdogS, json::Range::above(0.0));
    }
    if (auto o = root->optObject("osc")) {
      std::int64_t port = c.osc.port;
      if (o->optInteger("port", port, 0, 65535)) c.osc.port = static_cast<std::uint16_t>(port);
      o->optNumber("silence_timeout_s", c.osc.silenceTimeoutS, json::Range::above(0.0));
      std::int64_t packets = c.osc.maxPacketsPerTick;
      if (o->optInteger("max_packets_per_tick", packets, 1, 4096)) c.osc.maxPacketsPerTick = static_cast<int>(packets);
      std::int64_t discards = c.osc.maxDiscardsPerTick;
      if (o->optInteger("max_discards_per_tick", discards, 0, 65536)) c.osc.maxDiscardsPerTick = static_cast<int>(discards);
      o->optNumber("max_position_m", c.osc.maxPositionM, json::Range::above(0.0));
      o->optNumber("max_speed_mps", c.osc.maxSpeedMps, json::Range::above(0.0));
      o->optNumber("max_reel_rate_mps", c.osc.maxReelRateMps, json::Range::atLeast(0.0));
      if (auto l = o->optObject("limits")) readLimits(*l, c.osc.limits);
    }
    if (auto g = root->optObject("controller")) {
      std::int64_t index = c.controller.joystickIndex;
      if (g->optInteger("joystick_index", index, -1, 255)) c.controller.joystickIndex = static_cast<int>(index);
      g->optNumber("full_stick_speed_mps", c.controller.fullStickSpeedMps, json::Range::above(0.0));
      g->optNumber("deadzone", c.controller.deadzone, {0.0, 1.0, false, true});
      g->optNumber("workspace_radius_m", c.controller.workspaceRadiusM, json::Range::above(0.0));
      g->optNumber("max_reel_rate_mps", c.controller.maxReelRateMps, json::Range::atLeast(0.0));
      g->optNumber("max_force_n", c.controller.maxForceN, json::Range::above(0.0));
      g->optNumber("rumble_full_scale_n", c.controller.rumbleFullScaleN, json::Range::above(0.0));
      g->optNumber("rumble_refresh_s", c.controller.rumbleRefreshS, json::Range::above(0.0));
    }
    if (auto k = root->optObject("mouse_keyboard")) {
      k->optNumber("metres_per_pixel", c.mouseKeyboard.metresPerPixel, json::Range::above(0.0));
      k->optNumber("metres_per_wheel_click", c.mouseKeyboard.metresPerWheelClick, json::Range::atLeast(0.0));
      k->optNumber("workspace_radius_m", c.mouseKeyboard.workspaceRadiusM, json::Range::above(0.0));
      k->optNumber("reel_rate_mps", c.mouseKeyboard.reelRateMps, json::Range::atLeast(0.0));
      k->optNumber("max_force_n", c.mouseKeyboard.maxForceN, json::Range::above(0.0));
    }
  }
  TAKO_TRY(reader.finish());
  // Checks across fields (a permutation, the spin inside a period) name the file too.
  if (Status s = validate(c.servo); !s.ok()) return makeError(label, s.error().field, s.error().message);
  return c;
}

}  // namespace

Result<HapticsConfig> readHapticsConfig(const std::filesystem::path& path) {
  auto document = json::parseFile(path);
  if (!document) return document.error();
  return readConfig(*document, path.string());
}

Result<HapticsConfig> readHapticsConfigText(const std::string& text, const std::string& label) {
  auto document = json::parseText(text, label);
  if (!document) return document.error();
  return readConfig(*document, label);
}

}  // namespace tako::haptics
