#include "GameOptions.h"

#include <cmath>
#include <cstdlib>

namespace tako::game {
namespace {

bool toNumber(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(out);
}

}  // namespace

const char* usageText() {
  return "usage: tako-game [--kite NAME ...] [--environment NAME] [--wind MPS] [--wind-direction DEG]\n"
         "                 [--gust FRACTION] [--line M] [--device mouse|controller|osc] [--osc-port N]\n"
         "                 [--camera flyer|chase|orbit|match] [--overlay NAME ...] [--scenario FILE.json]\n"
         "                 [--match FILE.json [--players N] [--devices mouse|controller|osc ...]]\n"
         "                 [--kite-texture FILE.png] [--size W H] [--render-scale S] [--realtime-priority P] [--no-vsync]\n"
         "                 [--screenshot OUT.png [--frames N] [--warmup S]] [--headless S [--stats FILE.json]]\n"
         "kites: rectangle diamond yakko (or any in content/kites); environments: flat-field hill coast\n"
         "overlays: forces elements wind terrain-cells plots curves timings (or 'all')\n";
}

Result<GameOptions> parseOptions(const std::vector<std::string>& args) {
  GameOptions o;
  bool kitesGiven = false;
  auto fail = [](const std::string& option, const std::string& what) { return makeError("<command line>", option, what); };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) return false;
      out = args[++i];
      return true;
    };
    auto number = [&](double& out) {
      std::string text;
      return value(text) && toNumber(text, out);
    };
    // Options that take a list read until the next option.
    auto list = [&](std::vector<std::string>& out) {
      std::size_t before = out.size();
      while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) out.push_back(args[++i]);
      return out.size() > before;
    };
    double x = 0.0;
    if (a == "--kite" || a == "--kites") {
      if (!kitesGiven) o.kites.clear();
      kitesGiven = true;
      if (!list(o.kites)) return fail(a, "needs a kite name (rectangle, diamond, yakko)");
    } else if (a == "--environment") {
      if (!value(o.environment)) return fail(a, "needs an environment name (flat-field, hill, coast)");
    } else if (a == "--wind") {
      if (!number(x) || x < 0.0 || x > 40.0) return fail(a, "needs a wind speed in m/s (0-40)");
      o.windSpeedMps = x;
    } else if (a == "--wind-direction") {
      if (!number(x)) return fail(a, "needs a direction in degrees");
      o.windDirectionDeg = x;
    } else if (a == "--gust") {
      if (!number(x) || x < 0.0 || x > 1.0) return fail(a, "needs a gust fraction (0-1)");
      o.gustAmplitude = x;
    } else if (a == "--line") {
      if (!number(x) || x < 2.0 || x > 300.0) return fail(a, "needs a line length in m (2-300)");
      o.lineLengthM = x;
    } else if (a == "--device") {
      if (!value(o.device) || (o.device != "mouse" && o.device != "controller" && o.device != "osc"))
        return fail(a, "needs mouse, controller or osc");
    } else if (a == "--osc-port") {
      if (!number(x) || x < 0 || x > 65535) return fail(a, "needs a UDP port (0-65535)");
      o.oscPort = static_cast<int>(x);
    } else if (a == "--camera") {
      std::string name;
      if (!value(name) || !render::parseCameraMode(name)) return fail(a, "needs flyer, chase, orbit or match");
      o.camera = *render::parseCameraMode(name);
      o.cameraGiven = true;
    } else if (a == "--overlay" || a == "--overlays") {
      if (!list(o.overlays)) return fail(a, "needs an overlay name");
    } else if (a == "--scenario") {
      if (!value(o.scenario)) return fail(a, "needs a scenario file");
    } else if (a == "--match") {
      if (!value(o.match)) return fail(a, "needs a match file (content/matches/duel.json)");
    } else if (a == "--players") {
      if (!number(x) || x < 0 || x > 6 || x != std::floor(x)) return fail(a, "needs a number of players (0-6)");
      o.players = static_cast<int>(x);
    } else if (a == "--devices") {
      o.devices.clear();
      if (!list(o.devices)) return fail(a, "needs a device per player (mouse, controller or osc)");
      int mice = 0;
      for (const auto& d : o.devices) {
        if (d != "mouse" && d != "controller" && d != "osc") return fail(a, "'" + d + "' is not a device (mouse, controller or osc)");
        mice += d == "mouse" ? 1 : 0;
      }
      if (mice > 1) return fail(a, "there is one mouse: at most one player can have it");
    } else if (a == "--kite-texture") {
      if (!value(o.kiteTexture)) return fail(a, "needs a PNG file");
    } else if (a == "--size") {
      double w = 0.0, h = 0.0;
      if (!number(w) || !number(h) || w < 16 || h < 16 || w > 8192 || h > 8192) return fail(a, "needs a width and height in pixels");
      o.widthPx = static_cast<int>(w);
      o.heightPx = static_cast<int>(h);
    } else if (a == "--screenshot") {
      if (!value(o.screenshot)) return fail(a, "needs an output .png file");
    } else if (a == "--frames") {
      if (!number(x) || x < 1 || x > 100000) return fail(a, "needs a frame count (1-100000)");
      o.frames = static_cast<int>(x);
    } else if (a == "--warmup") {
      if (!number(x) || x < 0.0 || x > 600.0) return fail(a, "needs simulated seconds (0-600)");
      o.warmupS = x;
    } else if (a == "--headless") {
      if (!number(x) || x <= 0.0 || x > 3600.0) return fail(a, "needs seconds of real-time play (0-3600)");
      o.headlessS = x;
    } else if (a == "--stats") {
      if (!value(o.statsJson)) return fail(a, "needs a .json file");
    } else if (a == "--render-scale") {
      if (!number(x) || x < 0.25 || x > 1.0) return fail(a, "needs a scale between 0.25 and 1");
      o.renderScale = x;
    } else if (a == "--realtime-priority") {
      if (!number(x) || x < 0 || x > 98) return fail(a, "needs a SCHED_FIFO priority 1-98, or 0 for normal scheduling");
      o.realtimePriority = static_cast<int>(x);
    } else if (a == "--no-vsync") {
      o.vsync = false;
    } else {
      return fail(a, "unknown option");
    }
  }
  if (!o.match.empty() && !o.scenario.empty()) return fail("--match", "a match and a scenario cannot be flown at once");
  if (o.match.empty() && (o.players >= 0 || !o.devices.empty())) return fail(o.players >= 0 ? "--players" : "--devices", "only applies with --match");
  return o;
}

}  // namespace tako::game
