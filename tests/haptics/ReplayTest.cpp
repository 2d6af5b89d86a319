#include "tako/haptics/Replay.h"
#include "tako/haptics/ScriptedDevice.h"
#include "tako/haptics/ServoLoop.h"

#include "tako/core/Rng.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <unistd.h>

namespace tako::haptics {
namespace {

std::filesystem::path tempFile(const std::string& name) {
  // The process id keeps parallel CTest runs of this file apart.
  return std::filesystem::temp_directory_path() / ("tako-haptics-" + std::to_string(::getpid()) + "-" + name);
}

ScriptDef wanderingScript() {
  ScriptDef s;
  s.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  s.waypoints.push_back({0.3, Vec3(0.04, 0.01, -0.03), 0, 0.5});
  s.waypoints.push_back({0.5, Vec3(0.04, 0.01, -0.03), kButtonClutch, 0.0});  // clutch, re-centre
  s.waypoints.push_back({0.7, Vec3(0.0, 0.0, 0.0), 0, -0.5});
  s.waypoints.push_back({1.2, Vec3(-0.05, 0.03, 0.02), kButtonPrimary, 0.0});
  return s;
}

// One run: the servo loop at the given times, with a tension that depends on the tick
// so the force path runs too. Returns every command and force, as raw doubles.
template <class NextTime>
std::vector<double> run(Device& device, NextTime nextTime, std::size_t ticks) {
  HandExchange exchange;
  ServoDef def;
  def.maxHandSpeedMps = 3.0;  // low enough that the clutch jump is speed-clamped in the run
  ServoLoop servo(device, exchange, def);
  std::vector<double> out;
  for (std::size_t k = 0; k < ticks; ++k) {
    HandFeedback f;
    f.sequence = k + 1;
    f.tensionN = 5.0 + 0.01 * static_cast<double>(k % 97);
    f.directionWorld = Vec3(0.8, 0.6, 0.0);
    exchange.publishFeedback(f);
    servo.tick(nextTime(k));
    HandCommand c;
    exchange.latestCommand(c);
    for (int i = 0; i < 3; ++i) {
      out.push_back(c.targetWorldM[i]);
      out.push_back(c.velocityWorldMps[i]);
    }
    out.push_back(c.reelRateMps);
    out.push_back(static_cast<double>(c.buttons));
    out.push_back(c.timeS);
  }
  return out;
}

bool bitIdentical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Replay, RecordedStreamReplaysBitForBitTwice) {
  constexpr std::size_t kTicks = 1500;
  // Irregular servo times (jitter of ±0.3 ms), as a real clock gives them.
  Rng rng(7);
  std::vector<double> times(kTicks);
  for (std::size_t k = 0; k < kTicks; ++k) times[k] = 0.001 * static_cast<double>(k) + rng.uniform(-0.0003, 0.0003);

  ScriptedDevice scripted(wanderingScript());
  RecordingDevice recorder(scripted, kTicks);
  ASSERT_TRUE(recorder.open().ok());
  const std::vector<double> original = run(recorder, [&](std::size_t k) { return times[k]; }, kTicks);
  const auto path = tempFile("replay.bin");
  ASSERT_TRUE(writeStream(path, recorder.stream()).ok());

  auto loaded = readStream(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().describe();
  ASSERT_EQ(loaded->records.size(), kTicks);
  std::vector<double> replays[2];
  for (auto& replay : replays) {
    ReplayDevice device(*loaded);
    ASSERT_TRUE(device.open().ok());
    replay = run(device, [&](std::size_t) { return device.nextTimeS(); }, kTicks);
    EXPECT_FALSE(device.hasNext());
  }
  EXPECT_TRUE(bitIdentical(replays[0], replays[1]));
  EXPECT_TRUE(bitIdentical(original, replays[0]));
  // The trajectory is not trivial: the hand moved and the clutch was used.
  EXPECT_GT(std::abs(original[original.size() - 9 - 0]), 0.1);
  std::filesystem::remove(path);
}

TEST(Replay, ReplayEndsUnplugged) {
  DeviceStream stream;
  stream.records.push_back({0.0, DeviceSample{Vec3(0.01, 0, 0), Vec3::Zero(), 0, 0.0, true}, true});
  ReplayDevice device(stream);
  ASSERT_TRUE(device.open().ok());
  EXPECT_TRUE(device.read(0.0).valid);
  EXPECT_TRUE(device.connected());
  EXPECT_FALSE(device.read(0.001).valid);
  EXPECT_FALSE(device.connected());
}

TEST(Replay, BadFilesAreErrorsNotCrashes) {
  const auto path = tempFile("bad.bin");
  EXPECT_FALSE(readStream(tempFile("does-not-exist.bin")).ok());
  {
    std::ofstream out(path, std::ios::binary);
    out << "NOTAKITE and some more bytes to fill a header...........";
  }
  auto wrongMagic = readStream(path);
  ASSERT_FALSE(wrongMagic.ok());
  EXPECT_NE(wrongMagic.error().describe().find("magic"), std::string::npos);

  DeviceStream stream;
  for (int k = 0; k < 10; ++k) stream.records.push_back({0.001 * k, DeviceSample{}, true});
  ASSERT_TRUE(writeStream(path, stream).ok());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  auto truncated = readStream(path);
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().describe().find("truncated"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace tako::haptics
