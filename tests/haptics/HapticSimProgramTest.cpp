#include "tako/haptics/OscDevice.h"
#include "tako/haptics/ServoLoop.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>

namespace tako::haptics {
namespace {

// Runs the real tako-haptic-sim program against an OscDevice on a free port. The
// servo is ticked on fake time whenever a datagram arrives; nothing is asserted
// about real time: the script ends at 0.2 s and the program runs for 0.8 s, so the
// last state it sends is the script's end, however slow the machine.
TEST(HapticSimProgram, DrivesTheHandOverOscAndSaysBye) {
  OscDevice device;
  ASSERT_TRUE(device.open().ok());
  HandExchange exchange;
  ServoDef def;
  def.mapping.scale = 10.0;
  def.mapping.originWorldM = Vec3::Zero();
  def.mapping.axes = {0, 1, 2};
  def.mapping.signs = {1, 1, 1};
  ServoLoop servo(device, exchange, def);

  const auto dir = std::filesystem::temp_directory_path();
  const auto scriptPath = dir / ("tako-haptics-" + std::to_string(::getpid()) + "-script.json");
  const auto outPath = dir / ("tako-haptics-" + std::to_string(::getpid()) + "-summary.json");
  {
    std::ofstream script(scriptPath);
    script << R"({"waypoints": [{"t_s": 0, "position_m": [0, 0, 0]}, {"t_s": 0.2, "position_m": [0.04, -0.01, 0]}]})";
  }
  const std::string command = std::string(TAKO_HAPTIC_SIM_EXE) + " --port " + std::to_string(device.port()) +
                              " --mode script --script " + scriptPath.string() + " --duration 0.8 > " + outPath.string();
  std::atomic<bool> finished{false};
  int exitCode = -1;
  std::thread program([&] {
    exitCode = std::system(command.c_str());
    finished.store(true);
  });

  double t = 0.0;
  bool wasConnected = false;
  bool saidBye = false;
  HandCommand last;
  std::uint64_t sequence = 0;
  for (int k = 0; k < 200000 && !saidBye; ++k) {
    if (!device.waitForInput(50)) {
      if (finished.load()) break;
      continue;
    }
    HandFeedback f;
    f.tensionN = 10.0;
    f.directionWorld = Vec3::UnitX();
    f.sequence = ++sequence;
    exchange.publishFeedback(f);
    servo.tick(t);
    t += 0.001;
    if (device.connected()) {
      wasConnected = true;
      exchange.latestCommand(last);
    } else if (wasConnected) {
      saidBye = true;
    }
  }
  program.join();
  ASSERT_EQ(exitCode, 0);
  EXPECT_TRUE(wasConnected);
  // Unplugged at the end: by its bye, or (should a loaded machine overflow the socket
  // buffer and drop it) by 0.1 s of silence.
  for (int k = 0; k < 200; ++k, t += 0.001) servo.tick(t);
  EXPECT_FALSE(device.connected());
  // float32 on the wire, ×10 by the mapping.
  EXPECT_NEAR(last.targetWorldM.x(), 0.4, 1e-5);
  EXPECT_NEAR(last.targetWorldM.y(), -0.1, 1e-5);
  EXPECT_EQ(device.stats().malformed + device.stats().wrongTypes + device.stats().outOfRange, 0u);

  std::ifstream out(outPath);
  const auto summary = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(summary.is_discarded());
  EXPECT_GT(summary.at("states_sent").get<int>(), 0);
  EXPECT_GT(summary.at("forces_received").get<int>(), 0);
  EXPECT_EQ(summary.at("bad_packets").get<int>(), 0);
  std::filesystem::remove(scriptPath);
  std::filesystem::remove(outPath);
}

TEST(HapticSimProgram, RefusesBadArguments) {
  const std::string exe = TAKO_HAPTIC_SIM_EXE;
  EXPECT_NE(std::system((exe + " --bogus 2>/dev/null").c_str()), 0);
  EXPECT_NE(std::system((exe + " --mode script 2>/dev/null").c_str()), 0);            // no port
  EXPECT_NE(std::system((exe + " --port 9 --script /nonexistent.json 2>/dev/null").c_str()), 0);
}

}  // namespace
}  // namespace tako::haptics
