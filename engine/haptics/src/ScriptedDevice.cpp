#include "tako/haptics/ScriptedDevice.h"

#include "tako/core/Json.h"

#include <cassert>
#include <cmath>
#include <iterator>
#include <utility>

namespace tako::haptics {

namespace {

Status validateLimits(const DeviceLimits& limits, const std::string& file) {
  if (!std::isfinite(limits.workspaceRadiusM) || limits.workspaceRadiusM <= 0.0) return makeError(file, "limits.workspace_radius_m", "expected a finite number > 0");
  if (!std::isfinite(limits.maxForceN) || limits.maxForceN <= 0.0) return makeError(file, "limits.max_force_n", "expected a finite number > 0");
  if (!std::isfinite(limits.stiffnessNpm) || limits.stiffnessNpm <= 0.0) return makeError(file, "limits.stiffness_n_per_m", "expected a finite number > 0");
  return Status::success();
}

Result<ScriptDef> readScriptJson(const json::Json& document, const std::string& label) {
  ScriptDef def;
  json::Reader reader(document, label);
  auto root = reader.root();
  if (root) {
    root->array("waypoints", [&](const json::Value& item, std::size_t) {
      auto o = item.asObject();
      if (!o) return;
      ScriptWaypoint w;
      o->number("t_s", w.timeS, json::Range::atLeast(0.0));
      o->vec3("position_m", w.positionM, json::Range::between(-10.0, 10.0));
      std::int64_t buttons = 0;
      o->optInteger("buttons", buttons, 0, 0xFFFF);
      w.buttons = static_cast<std::uint32_t>(buttons);
      o->optNumber("reel_rate_mps", w.reelRateMps, json::Range::between(-100.0, 100.0));
      def.waypoints.push_back(w);
    }, 1);
    root->optBoolean("loop", def.loop);
    if (auto limits = root->optObject("limits")) {
      limits->optNumber("workspace_radius_m", def.limits.workspaceRadiusM, json::Range::above(0.0));
      limits->optNumber("max_force_n", def.limits.maxForceN, json::Range::above(0.0));
      limits->optNumber("stiffness_n_per_m", def.limits.stiffnessNpm, json::Range::above(0.0));
    }
  }
  TAKO_TRY(reader.finish());
  for (std::size_t i = 1; i < def.waypoints.size(); ++i) {
    if (!(def.waypoints[i].timeS > def.waypoints[i - 1].timeS)) {
      return makeError(label, "waypoints[" + std::to_string(i) + "].t_s", "expected a time after the previous waypoint's");
    }
  }
  return def;
}

}  // namespace

Status validate(const ScriptDef& def) {
  if (def.waypoints.empty()) return makeError("", "waypoints", "expected at least one waypoint");
  for (std::size_t i = 0; i < def.waypoints.size(); ++i) {
    const ScriptWaypoint& w = def.waypoints[i];
    const std::string at = "waypoints[" + std::to_string(i) + "]";
    if (!std::isfinite(w.timeS) || w.timeS < 0.0) return makeError("", at + ".t_s", "expected a finite number >= 0");
    if (i > 0 && !(w.timeS > def.waypoints[i - 1].timeS)) return makeError("", at + ".t_s", "expected a time after the previous waypoint's");
    if (!allFinite(w.positionM)) return makeError("", at + ".position_m", "expected three finite numbers");
    if (!std::isfinite(w.reelRateMps)) return makeError("", at + ".reel_rate_mps", "expected a finite number");
  }
  return validateLimits(def.limits, "");
}

Result<ScriptDef> readScript(const std::filesystem::path& path) {
  auto document = json::parseFile(path);
  if (!document) return document.error();
  return readScriptJson(*document, path.string());
}

Result<ScriptDef> readScriptText(const std::string& text, const std::string& label) {
  auto document = json::parseText(text, label);
  if (!document) return document.error();
  return readScriptJson(*document, label);
}

ScriptedMotion::ScriptedMotion(ScriptDef def) : m_def(std::move(def)) { assert(validate(m_def).ok()); }

DeviceSample ScriptedMotion::sample(double tS) const {
  const auto& w = m_def.waypoints;
  DeviceSample s;
  s.valid = true;
  if (m_def.loop && durationS() > 0.0) tS = std::fmod(std::max(0.0, tS), durationS());
  // Before the first or after the last waypoint the device rests there.
  if (w.size() == 1 || tS <= w.front().timeS) {
    s.positionM = w.front().positionM;
    s.buttons = w.front().buttons;
    s.reelRateMps = w.front().reelRateMps;
    return s;
  }
  if (tS >= w.back().timeS) {
    s.positionM = w.back().positionM;
    s.buttons = w.back().buttons;
    s.reelRateMps = w.back().reelRateMps;
    return s;
  }
  std::size_t i = 0;
  while (i + 1 < w.size() && w[i + 1].timeS <= tS) ++i;
  const ScriptWaypoint& a = w[i];
  const ScriptWaypoint& b = w[i + 1];
  const double spanS = b.timeS - a.timeS;
  const double u = (tS - a.timeS) / spanS;
  s.positionM = a.positionM + u * (b.positionM - a.positionM);
  s.velocityMps = (b.positionM - a.positionM) / spanS;
  s.buttons = a.buttons;
  s.reelRateMps = a.reelRateMps;
  return s;
}

ScriptedDevice::ScriptedDevice(ScriptDef def) : m_motion(std::move(def)) {}

Status ScriptedDevice::open() {
  m_open = true;
  m_ended = false;
  m_started = false;
  return Status::success();
}

void ScriptedDevice::close() { m_open = false; }

DeviceSample ScriptedDevice::read(double nowS) {
  if (!m_open) return {};
  if (!m_started) {
    m_started = true;
    m_startS = nowS;
  }
  const double tS = nowS - m_startS;
  if (!m_motion.def().loop && tS > m_motion.durationS()) m_ended = true;
  return m_motion.sample(tS);
}

void ScriptedDevice::writeForce(const Vec3& forceDeviceN, double) {
  m_lastForceN = forceDeviceN;
  ++m_forcesWritten;
}

}  // namespace tako::haptics
