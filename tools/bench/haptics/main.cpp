// tako-bench-haptics: the servo loop's timing, the tension-to-force latency and the
// OSC path at 1 kHz over loopback, each over a real-time run (default 10 s).
//   tako-bench-haptics [--duration=S] [--realtime=PRIORITY] [--benchmark_out=FILE] [--benchmark_out_format=json]
// --realtime=N asks for SCHED_FIFO priority N for the servo threads (default: normal scheduling).
#include "HapticSim.h"

#include <tako/core/Rng.h>
#include <tako/haptics/OscDevice.h>
#include <tako/haptics/ScriptedDevice.h>
#include <tako/haptics/ServoLoop.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace tako;
using namespace tako::haptics;

namespace {

struct Summary {
  std::size_t count = 0;
  double mean = 0.0, p50 = 0.0, p99 = 0.0, max = 0.0, min = 0.0;
};

Summary summarise(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.count = v.size();
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5))]; };
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.max = v.back();
  s.min = v.front();
  return s;
}

std::string json(const Summary& s, double scale) {
  std::ostringstream o;
  o.precision(6);
  o << std::fixed << "{\"count\": " << s.count << ", \"mean\": " << s.mean * scale << ", \"p50\": " << s.p50 * scale
    << ", \"p99\": " << s.p99 * scale << ", \"min\": " << s.min * scale << ", \"max\": " << s.max * scale << "}";
  return o.str();
}

// The bench's own instrument: a scripted device that logs every force write with its time.
class LoggingDevice final : public Device {
 public:
  explicit LoggingDevice(ScriptDef def, std::size_t capacity) : m_inner(std::move(def)) { m_log.reserve(capacity); }
  Status open() override { return m_inner.open(); }
  void close() override { m_inner.close(); }
  bool connected() const override { return m_inner.connected(); }
  DeviceLimits limits() const override { return m_inner.limits(); }
  DeviceSample read(double nowS) override { return m_inner.read(nowS); }
  void writeForce(const Vec3& f, double nowS) override {
    m_inner.writeForce(f, nowS);
    if (m_log.size() < m_log.capacity()) m_log.push_back({ServoLoop::steadyNowS(), f.norm()});
  }
  std::string name() const override { return "bench"; }
  struct Write {
    double timeS;
    double forceN;
  };
  const std::vector<Write>& log() const { return m_log; }

 private:
  ScriptedDevice m_inner;
  std::vector<Write> m_log;
};

void sleepUntilS(double tS) {
  const auto target = std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(tS)));
  std::this_thread::sleep_until(target);
}

// A stand-in for the simulation thread: publishes feedback every 1 ms, stepping the
// tension between two levels every 100 ms and noting when each step was published.
// The simulation's phase against the servo tick is arbitrary in the game, so each
// step is published at a random point inside its millisecond.
void runFeedback(HandExchange& exchange, double startS, double durationS, std::atomic<bool>& stop, std::vector<double>& stepTimes,
                 std::vector<double>& stepLevels) {
  std::uint64_t sequence = 0;
  double tensionN = 5.0;
  Rng rng(2026);
  for (int k = 0; !stop.load(std::memory_order_relaxed); ++k) {
    const double due = startS + 0.001 * k;
    if (due - startS > durationS) break;
    sleepUntilS(due);
    if (k % 100 == 50) {
      sleepUntilS(due + rng.uniform(0.0, 0.0009));
      tensionN = tensionN == 5.0 ? 15.0 : 5.0;
      stepTimes.push_back(ServoLoop::steadyNowS());
      stepLevels.push_back(0.15 * tensionN);
    }
    HandFeedback f;
    f.tensionN = tensionN;
    f.directionWorld = Vec3::UnitX();
    f.sequence = ++sequence;
    exchange.publishFeedback(f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  double durationS = 10.0;
  int realtimePriority = 0;
  std::string outPath;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--duration=", 0) == 0) {
      durationS = std::atof(arg.c_str() + 11);
      if (!(durationS > 0.0)) {
        std::fprintf(stderr, "tako-bench-haptics: --duration needs seconds > 0\n");
        return 2;
      }
    } else if (arg.rfind("--realtime=", 0) == 0) {
      realtimePriority = std::atoi(arg.c_str() + 11);
    } else if (arg.rfind("--benchmark_out=", 0) == 0) {
      outPath = arg.substr(16);
    } else if (arg.rfind("--benchmark_out_format=", 0) == 0) {
      if (arg != "--benchmark_out_format=json") {
        std::fprintf(stderr, "tako-bench-haptics: only json output is written\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: tako-bench-haptics [--duration=S] [--realtime=N] [--benchmark_out=FILE] [--benchmark_out_format=json]\n");
      return 2;
    }
  }
  const auto ticks = static_cast<std::size_t>(durationS * 1000.0) + 1000;

  // ---- 1. Servo period and tension-to-force latency (scripted device, feedback thread) ----
  ScriptDef script;
  script.waypoints.push_back({0.0, Vec3::Zero(), 0, 0.0});
  script.waypoints.push_back({1.0, Vec3(0.03, 0.0, 0.0), 0, 0.0});
  script.waypoints.push_back({2.0, Vec3::Zero(), 0, 0.0});
  script.loop = true;
  LoggingDevice device(script, ticks);
  (void)device.open();
  HandExchange exchange;
  ServoDef def;
  def.realtimePriority = realtimePriority;
  if (auto valid = validate(def); !valid.ok()) {
    std::fprintf(stderr, "tako-bench-haptics: %s\n", valid.error().describe().c_str());
    return 2;
  }
  ServoLoop servo(device, exchange, def);
  servo.recordTickTimes(ticks);
  std::atomic<bool> stop{false};
  std::vector<double> stepTimes, stepLevels;
  stepTimes.reserve(ticks / 100 + 2);
  stepLevels.reserve(ticks / 100 + 2);
  const double startS = ServoLoop::steadyNowS() + 0.01;
  std::thread feedback([&] { runFeedback(exchange, startS, durationS + 0.6, stop, stepTimes, stepLevels); });
  // Ramp-in takes 0.5 s: the latency steps start after it (the first step is at 50 ms, skipped below).
  sleepUntilS(startS);
  (void)servo.start();
  sleepUntilS(startS + durationS);
  servo.stop();
  stop.store(true);
  feedback.join();
  const ServoStats stats = servo.stats();
  const bool realtime = servo.realtimeActive();

  std::vector<double> periods, deviations;
  const auto& times = servo.tickTimes();
  for (std::size_t i = 1; i < times.size(); ++i) {
    periods.push_back(times[i] - times[i - 1]);
    deviations.push_back(std::abs(times[i] - times[i - 1] - 0.001));
  }
  std::size_t over100us = 0;
  for (double d : deviations) over100us += d > 0.0001 ? 1 : 0;
  const Summary period = summarise(periods);
  const Summary deviation = summarise(deviations);

  // Latency: from publishing a tension step to the first device write that moved at
  // least 10 % of the step toward the new level, and to 90 % of it.
  std::vector<double> firstResponse, to90;
  const auto& writes = device.log();
  for (std::size_t s = 0; s < stepTimes.size(); ++s) {
    if (stepTimes[s] < startS + 0.6) continue;  // still ramping in
    const double target = stepLevels[s];
    const double from = target > 1.0 ? 0.75 : 2.25;
    auto it = std::lower_bound(writes.begin(), writes.end(), stepTimes[s], [](const LoggingDevice::Write& w, double t) { return w.timeS < t; });
    bool got10 = false;
    for (; it != writes.end() && it->timeS < stepTimes[s] + 0.05; ++it) {
      const double progress = (it->forceN - from) / (target - from);
      if (!got10 && progress >= 0.1) {
        firstResponse.push_back(it->timeS - stepTimes[s]);
        got10 = true;
      }
      if (progress >= 0.9) {
        to90.push_back(it->timeS - stepTimes[s]);
        break;
      }
    }
  }
  const Summary latency = summarise(firstResponse);
  const Summary latency90 = summarise(to90);

  // ---- 2. The OSC path at 1 kHz over loopback: haptic-sim thread ↔ OscDevice servo ----
  OscDevice oscDevice;
  const Status opened = oscDevice.open();
  if (!opened.ok()) {
    std::fprintf(stderr, "tako-bench-haptics: %s\n", opened.error().describe().c_str());
    return 1;
  }
  HandExchange oscExchange;
  ServoLoop oscServo(oscDevice, oscExchange, def);
  hapticsim::HapticSimDef simDef;
  simDef.takoPort = oscDevice.port();
  auto sim = hapticsim::HapticSim::create(simDef);
  if (!sim.ok()) {
    std::fprintf(stderr, "tako-bench-haptics: %s\n", sim.error().describe().c_str());
    return 1;
  }
  sim->recordRoundTrips(ticks);
  std::atomic<bool> oscStop{false};
  std::vector<double> unusedTimes, unusedLevels;
  unusedTimes.reserve(ticks);
  unusedLevels.reserve(ticks);
  const double oscStartS = ServoLoop::steadyNowS() + 0.01;
  std::thread oscFeedback([&] { runFeedback(oscExchange, oscStartS, durationS + 0.2, oscStop, unusedTimes, unusedLevels); });
  (void)oscServo.start();
  (void)sim->sendHello();
  std::uint64_t simSendErrors = 0;
  for (int k = 0;; ++k) {
    const double due = oscStartS + 0.001 * k;
    if (due - oscStartS > durationS) break;
    // Between steps, take forces as they come (a 20 µs poll, so the round trip is
    // not rounded up to the next step), then step on the deadline.
    while (ServoLoop::steadyNowS() < due) {
      if (sim->waitForForce(0)) {
        sim->receiveForces(ServoLoop::steadyNowS());
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
    }
    if (!sim->step(ServoLoop::steadyNowS(), 0.001).ok()) ++simSendErrors;
  }
  // Stop the servo (its last message is a zero force), then let everything arrive.
  oscServo.stop();
  sleepUntilS(ServoLoop::steadyNowS() + 0.02);
  sim->receiveForces(ServoLoop::steadyNowS());
  oscStop.store(true);
  oscFeedback.join();
  const OscStats osc = oscDevice.stats();
  const auto& simStats = sim->stats();
  const Summary rtt = summarise(sim->roundTripsS());
  // Accepted counts the hello too; stale states arrived (late), so they are not lost.
  const std::uint64_t statesArrived = (osc.accepted > 0 ? osc.accepted - 1 : 0) + osc.stale;
  const std::uint64_t statesLost = simStats.statesSent - std::min(simStats.statesSent, statesArrived);
  const std::uint64_t forcesLost = osc.forcesSent - std::min(osc.forcesSent, simStats.forcesReceived);

  // ---- 3. One-way cost of the OSC hop itself: ping-pong of state messages between two loopback sockets ----
  std::vector<double> oneWay;
  {
    auto a = OscSocket::bindLoopback(0);
    auto b = OscSocket::bindLoopback(0);
    if (a.ok() && b.ok()) {
      OscEndpoint toB, toA;
      toB.port = b->port();
      toA.port = a->port();
      OscMessage m{"/tako/device/state", "iffffffif", {}};
      m.args.push_back(OscArg::int32(1));
      for (int k = 0; k < 6; ++k) m.args.push_back(OscArg::float32(0.01f));
      m.args.push_back(OscArg::int32(0));
      m.args.push_back(OscArg::float32(0.0f));
      std::vector<std::uint8_t> buffer;
      OscEndpoint from;
      OscMessage decoded;
      for (int k = 0; k < 2000; ++k) {
        const double t0 = ServoLoop::steadyNowS();
        (void)a->send(toB, m);
        while (!b->receive(buffer, from)) {
        }
        decodeOsc(buffer.data(), buffer.size(), decoded);
        (void)b->send(toA, decoded);
        while (!a->receive(buffer, from)) {
        }
        decodeOsc(buffer.data(), buffer.size(), decoded);
        oneWay.push_back((ServoLoop::steadyNowS() - t0) / 2.0);
      }
    }
  }
  const Summary hop = summarise(oneWay);

  std::ostringstream out;
  out.precision(6);
  out << std::fixed;
  out << "{\n  \"context\": {\"duration_s\": " << durationS << ", \"rate_hz\": " << def.rateHz << ", \"hardware_threads\": "
      << std::thread::hardware_concurrency() << ", \"realtime_priority_requested\": " << realtimePriority
      << ", \"realtime_active\": " << (realtime ? "true" : "false") << "},\n"
      << "  \"servo_period_ms\": " << json(period, 1e3) << ",\n"
      << "  \"servo_period_deviation_ms\": " << json(deviation, 1e3) << ",\n"
      << "  \"servo_ticks_deviating_over_0_1_ms\": " << over100us << ",\n"
      << "  \"servo_deadline_misses\": " << stats.deadlineMisses << ",\n"
      << "  \"tension_to_force_first_response_ms\": " << json(latency, 1e3) << ",\n"
      << "  \"tension_to_force_90_percent_ms\": " << json(latency90, 1e3) << ",\n"
      << "  \"low_pass_delay_ms\": " << ForceShaper::lowPassDelayS(def.shaping.lowPassTimeConstantS, 1.0 / def.rateHz) * 1e3 << ",\n"
      << "  \"osc\": {\"states_sent\": " << simStats.statesSent << ", \"states_accepted\": " << (osc.accepted > 0 ? osc.accepted - 1 : 0)
      << ", \"states_lost\": " << statesLost << ", \"forces_sent\": " << osc.forcesSent << ", \"forces_received\": " << simStats.forcesReceived
      << ", \"forces_lost\": " << forcesLost << ", \"bad_packets\": " << (osc.malformed + osc.wrongTypes + osc.outOfRange + osc.unknownAddress)
      << ", \"stale\": " << osc.stale << ", \"flood_ticks\": " << osc.floodTicks << ", \"sim_send_errors\": " << simSendErrors
      << ",\n          \"round_trip_ms\": " << json(rtt, 1e3) << ",\n          \"one_hop_ms\": " << json(hop, 1e3) << ",\n          \"extra_latency_two_hops_p50_ms\": " << 2.0 * hop.p50 * 1e3
      << ", \"extra_latency_two_hops_p99_ms\": " << 2.0 * hop.p99 * 1e3 << "}\n}\n";
  std::fputs(out.str().c_str(), stdout);
  if (!outPath.empty()) {
    std::ofstream file(outPath);
    file << out.str();
    if (!file) {
      std::fprintf(stderr, "tako-bench-haptics: cannot write %s\n", outPath.c_str());
      return 1;
    }
  }
  return 0;
}
