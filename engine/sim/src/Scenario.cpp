#include "tako/sim/Scenario.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tako::sim {
namespace {

using json::Object;
using json::Range;
using json::Value;

// A content reference is a name (string) or an inline object.
void readContentRef(Object& o, std::string_view key, ContentRef& out) {
  auto v = o.value(key);
  if (!v) return;
  out.sourceFile = o.reader().file();
  out.fieldPath = v->path();
  if (v->isString()) {
    out.name = v->raw().get<std::string>();
    if (out.name.empty() || out.name.find('/') != std::string::npos || out.name.find("..") != std::string::npos)
      v->fail("expected a content name such as \"flat-field\" (no slashes), got \"" + out.name + "\"");
  } else if (v->isObject()) {
    out.inlineObject = v->raw();
  } else {
    v->fail("expected a name (string) or an inline definition (object), got " + json::describeValue(v->raw()));
  }
}

void readControl(const Value& v, ControlDef& c) {
  if (v.isString()) {
    // Shorthand: "hold".
    if (v.raw().get<std::string>() != "hold") v.fail("expected \"hold\" or a control object, got " + json::describeValue(v.raw()));
    return;
  }
  auto o = v.asObject();
  if (!o) return;
  o->enumeration("type", c.kind,
                 {{"hold", ControlDef::Kind::Hold},
                  {"pull", ControlDef::Kind::Pull},
                  {"reel", ControlDef::Kind::Reel},
                  {"script", ControlDef::Kind::Script}});
  o->optNumber("start_s", c.startS, Range::atLeast(0.0));
  o->optNumber("duration_s", c.durationS, Range::atLeast(0.0));
  switch (c.kind) {
    case ControlDef::Kind::Hold: break;
    case ControlDef::Kind::Pull:
      // 20 m/s is a hard yank; beyond that nobody's arm goes.
      o->vec3("velocity_mps", c.velocityMps, Range::between(-20.0, 20.0));
      break;
    case ControlDef::Kind::Reel: o->number("rate_mps", c.reelRateMps, Range::between(-10.0, 10.0)); break;
    case ControlDef::Kind::Script:
      o->array(
          "keys",
          [&](const Value& item, std::size_t i) {
            auto k = item.asObject();
            if (!k) return;
            ControlDef::Key key;
            k->number("t_s", key.timeS, Range::atLeast(0.0));
            k->vec3("hand", key.handM, Range::between(-1e4, 1e4));
            if (i > 0 && !c.keys.empty() && key.timeS <= c.keys.back().timeS)
              k->fail("t_s", "expected times that strictly increase from key to key");
            c.keys.push_back(key);
          },
          1);
      break;
  }
}

void readKiteSlot(const Value& v, KiteSlotDef& slot) {
  auto o = v.asObject();
  if (!o) return;
  readContentRef(*o, "kite", slot.kite);
  // 1 m to 1 km: from a toddler's kite to a long competition line.
  o->optNumber("line_length_m", slot.lineLengthM, Range::between(1.0, 1000.0));
  o->optVec3("hand", slot.handM, Range::between(-1e4, 1e4));
  if (auto l = o->optObject("launch")) {
    // Elevations above 85° put the kite over the flyer's head, where the line's
    // direction is ill-defined; 1° keeps it off the ground.
    l->optNumber("elevation_deg", slot.launch.elevationDeg, Range::between(1.0, 85.0));
    l->optNumber("azimuth_deg", slot.launch.azimuthDeg, Range::between(-80.0, 80.0));
    l->optNumber("roll_deg", slot.launch.rollDeg, Range::between(-90.0, 90.0));
    l->optNumber("angle_of_attack_deg", slot.launch.angleOfAttackDeg, Range::between(0.0, 90.0));
  }
  if (auto c = o->optValue("control")) {
    if (c->isArray()) {
      o->array("control", [&](const Value& item, std::size_t) { readControl(item, slot.controls.emplace_back()); });
    } else {
      readControl(*c, slot.controls.emplace_back());
    }
  }
}

}  // namespace

Result<ScenarioDef> parseScenario(const json::Json& document, const std::string& file) {
  ScenarioDef def;
  def.sourceFile = file;
  json::Reader reader(document, file);
  if (auto o = reader.root()) {
    o->string("name", def.name);
    o->optString("description", def.description);
    o->number("duration_s", def.durationS, Range{0.0, 7 * 24 * 3600.0, true, false});
    // 0.1–10 ms: below, Bullet's float precision; above, the ropes cannot be held to 1 % strain.
    o->optNumber("dt_s", def.dtS, Range::between(1e-4, 0.01));
    std::int64_t substeps = def.windSubsteps;
    if (o->optInteger("wind_substeps", substeps, 1, 1000)) def.windSubsteps = static_cast<int>(substeps);
    o->optUnsigned("seed", def.seed);
    readContentRef(*o, "environment", def.environment);
    if (auto w = o->optObject("wind")) {
      double x = 0;
      if (w->optNumber("speed_mps", x, Range::between(0.0, 60.0))) def.wind.speedMps = x;
      if (w->optNumber("direction_deg", x, Range::between(-360.0, 360.0))) def.wind.directionDeg = x;
      if (w->optNumber("gust_amplitude", x, Range::between(0.0, 1.0))) def.wind.gustAmplitude = x;
      if (w->optNumber("gust_time_scale_s", x, Range::between(0.01, 600.0))) def.wind.gustTimeScaleS = x;
    }
    o->array(
        "kites", [&](const Value& v, std::size_t) { readKiteSlot(v, def.kites.emplace_back()); }, 0, false);
    if (def.name.empty() && !reader.hasErrors()) o->fail("name", "expected a non-empty name");
    if (def.dtS > def.durationS && !reader.hasErrors()) o->fail("dt_s", "expected a step no longer than duration_s");
  }
  TAKO_TRY(reader.finish());
  return def;
}

Result<ScenarioDef> loadScenarioFile(const std::filesystem::path& path) {
  auto doc = json::parseFile(path);
  if (!doc.ok()) return doc.error();
  return parseScenario(*doc, path.string());
}

HandScript evaluateControls(const KiteSlotDef& slot, double timeS) {
  HandScript out{slot.handM, 0.0};
  for (const ControlDef& c : slot.controls) {
    if (timeS < c.startS) continue;
    const double end = c.durationS > 0.0 ? c.startS + c.durationS : std::numeric_limits<double>::infinity();
    const double active = std::min(timeS, end) - c.startS;  // time spent in this control so far
    switch (c.kind) {
      case ControlDef::Kind::Hold: break;
      case ControlDef::Kind::Pull: out.handM += c.velocityMps * active; break;
      case ControlDef::Kind::Reel:
        if (timeS < end) out.reelRateMps += c.reelRateMps;
        break;
      case ControlDef::Kind::Script: {
        // The hand moves from where it was when the script started to the first key,
        // so a script never makes the hand jump.
        std::vector<ControlDef::Key> keys;
        keys.reserve(c.keys.size() + 1);
        if (c.keys.empty() || c.keys.front().timeS > c.startS) keys.push_back({c.startS, out.handM});
        keys.insert(keys.end(), c.keys.begin(), c.keys.end());
        if (timeS >= keys.back().timeS) {
          out.handM = keys.back().handM;
        } else {
          auto next = std::upper_bound(keys.begin(), keys.end(), timeS,
                                       [](double t, const ControlDef::Key& k) { return t < k.timeS; });
          auto prev = next == keys.begin() ? next : next - 1;
          const double f = next == prev ? 0.0 : (timeS - prev->timeS) / (next->timeS - prev->timeS);
          out.handM = prev->handM + f * (next->handM - prev->handM);
        }
        break;
      }
    }
  }
  return out;
}

}  // namespace tako::sim
