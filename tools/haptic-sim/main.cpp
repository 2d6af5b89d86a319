// tako-haptic-sim: plays a device over OSC for Tako (docs/osc-protocol.md).
//   tako-haptic-sim --port N [--mode spring|script] [--script FILE.json]
//                   [--duration S] [--rate HZ] [--rest X Y Z]
// Prints a JSON summary on stdout when it ends.
#include "HapticSim.h"

#include <tako/haptics/ServoLoop.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "tako-haptic-sim: %s\nusage: tako-haptic-sim --port N [--mode spring|script] [--script FILE.json]\n"
               "                       [--duration S] [--rate HZ] [--rest X Y Z]\n",
               why);
  return 2;
}

bool parseNumber(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(out);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tako;
  hapticsim::HapticSimDef def;
  double durationS = 10.0;
  double rateHz = 1000.0;
  std::string scriptPath;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&](double& out) { return i + 1 < argc && parseNumber(argv[++i], out); };
    double value = 0.0;
    if (arg == "--port") {
      if (!next(value) || value < 1 || value > 65535) return usage("--port needs a port number");
      def.takoPort = static_cast<std::uint16_t>(value);
    } else if (arg == "--mode") {
      if (i + 1 >= argc) return usage("--mode needs spring or script");
      const std::string mode = argv[++i];
      if (mode == "spring") def.mode = hapticsim::Mode::Spring;
      else if (mode == "script") def.mode = hapticsim::Mode::Script;
      else return usage("--mode is spring or script");
    } else if (arg == "--script") {
      if (i + 1 >= argc) return usage("--script needs a file");
      scriptPath = argv[++i];
    } else if (arg == "--duration") {
      if (!next(durationS) || durationS <= 0.0) return usage("--duration needs seconds > 0");
    } else if (arg == "--rate") {
      if (!next(rateHz) || rateHz < 1.0 || rateHz > 10000.0) return usage("--rate needs Hz in [1, 10000]");
    } else if (arg == "--rest") {
      for (int k = 0; k < 3; ++k) {
        if (!next(value)) return usage("--rest needs three numbers (m)");
        def.restPositionM[k] = value;
      }
    } else {
      return usage(("unknown argument " + arg).c_str());
    }
  }
  if (!scriptPath.empty()) {
    auto script = haptics::readScript(scriptPath);
    if (!script) {
      std::fprintf(stderr, "tako-haptic-sim: %s\n", script.error().describe().c_str());
      return 1;
    }
    def.script = *script;
  }
  auto sim = hapticsim::HapticSim::create(def);
  if (!sim) {
    std::fprintf(stderr, "tako-haptic-sim: %s\n", sim.error().describe().c_str());
    return 1;
  }
  if (auto s = sim->sendHello(); !s.ok()) std::fprintf(stderr, "tako-haptic-sim: %s\n", s.error().describe().c_str());

  // Real time with absolute deadlines, like the servo loop itself.
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rateHz));
  const auto start = Clock::now();
  auto deadline = start;
  std::uint64_t sendErrors = 0;
  while (true) {
    deadline += period;
    std::this_thread::sleep_until(deadline);
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (t > durationS) break;
    if (!sim->step(t, 1.0 / rateHz).ok()) ++sendErrors;
  }
  (void)sim->sendBye();
  const auto& s = sim->stats();
  std::printf("{\"states_sent\": %llu, \"forces_received\": %llu, \"bad_packets\": %llu, \"send_errors\": %llu, "
              "\"final_position_m\": [%.6f, %.6f, %.6f], \"final_force_n\": [%.6f, %.6f, %.6f]}\n",
              static_cast<unsigned long long>(s.statesSent), static_cast<unsigned long long>(s.forcesReceived),
              static_cast<unsigned long long>(s.badPackets), static_cast<unsigned long long>(sendErrors), sim->positionM().x(),
              sim->positionM().y(), sim->positionM().z(), sim->forceN().x(), sim->forceN().y(), sim->forceN().z());
  return 0;
}
