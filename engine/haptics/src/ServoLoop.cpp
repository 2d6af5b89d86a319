#include "tako/haptics/ServoLoop.h"

#include "tako/core/Profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <pthread.h>
#include <sched.h>

#include "tako/core/Log.h"

namespace tako::haptics {

Status validate(const ServoDef& def) {
  if (!std::isfinite(def.rateHz) || def.rateHz < 10.0 || def.rateHz > 10000.0) return makeError("", "servo.rate_hz", "expected a number in [10, 10000]");
  if (!std::isfinite(def.maxHandSpeedMps) || def.maxHandSpeedMps <= 0.0) return makeError("", "servo.max_hand_speed_mps", "expected a finite number > 0");
  if (!std::isfinite(def.spinS) || def.spinS < 0.0 || def.spinS * def.rateHz >= 1.0) return makeError("", "servo.spin_s", "expected a number in [0, one period)");
  if (def.realtimePriority < 0 || def.realtimePriority > 99) return makeError("", "servo.realtime_priority", "expected 0 (off) or 1-99");
  TAKO_TRY(validate(def.mapping));
  TAKO_TRY(validate(def.shaping));
  return Status::success();
}

ServoLoop::ServoLoop(Device& device, HandExchange& exchange, const ServoDef& def)
    : m_device(device), m_exchange(exchange), m_def(def), m_mapping(def.mapping), m_shaper(def.shaping),
      m_handWorldM(def.mapping.originWorldM) {}

ServoLoop::~ServoLoop() { stop(); }

double ServoLoop::steadyNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void ServoLoop::tick(double nowS) {
  TAKO_PROFILE_SCOPE("haptics.servo_tick");
  const double dtS = m_hasTick ? std::max(0.0, nowS - m_lastTickS) : 0.0;
  m_lastTickS = nowS;
  m_hasTick = true;
  if (m_tickTimes.size() < m_tickTimes.capacity()) m_tickTimes.push_back(nowS);

  // Read the device and map it; a disconnected device holds the hand where it is.
  const DeviceSample sample = m_device.read(nowS);
  const bool connected = m_device.connected() && sample.valid && allFinite(sample.positionM);
  const bool clutch = connected && (sample.buttons & kButtonClutch) != 0;
  Vec3 stepWorldM = Vec3::Zero();
  if (connected) {
    const Vec3 wantedWorldM = m_mapping.update(sample.positionM, clutch);
    // Speed clamp (DESIGN.md step 1): a jump in the input — the first sample, a
    // re-centre, a bad packet, a replugged device — moves the hand at most
    // maxHandSpeed·dt. The hand starts at the mapping's origin.
    stepWorldM = wantedWorldM - m_handWorldM;
    const double maxStepM = m_def.maxHandSpeedMps * dtS;
    const double stepM = stepWorldM.norm();
    if (stepM > maxStepM) {
      stepWorldM *= stepM > 0.0 ? maxStepM / stepM : 0.0;
      m_speedClamps.fetch_add(1, std::memory_order_relaxed);
    }
    m_handWorldM += stepWorldM;
  }

  // Hand the target to the simulation; the velocity is that of the clamped target.
  HandCommand command;
  command.targetWorldM = m_handWorldM;
  command.velocityWorldMps = dtS > 0.0 ? Vec3(stepWorldM / dtS) : Vec3::Zero();
  command.reelRateMps = connected && std::isfinite(sample.reelRateMps) ? sample.reelRateMps : 0.0;
  command.buttons = connected ? sample.buttons : 0u;
  command.sequence = ++m_commandSequence;
  command.timeS = nowS;
  m_exchange.publishCommand(command);

  // Take the latest tension, whatever step it is from, and shape it.
  m_exchange.latestFeedback(m_feedback);
  const bool hasFeedback = m_feedback.sequence != 0;
  const bool fresh = hasFeedback && m_feedback.sequence != m_lastFeedbackSequence;
  m_lastFeedbackSequence = m_feedback.sequence;
  const std::uint64_t nonFiniteBefore = m_shaper.nonFiniteCount();
  const std::uint64_t tripsBefore = m_shaper.watchdogTrips();
  const Vec3 forceWorldN = m_shaper.update(nowS, hasFeedback ? &m_feedback : nullptr, fresh, connected && !clutch,
                                           m_device.limits().maxForceN);
  m_nonFiniteFeedback.fetch_add(m_shaper.nonFiniteCount() - nonFiniteBefore, std::memory_order_relaxed);
  m_watchdogTrips.fetch_add(m_shaper.watchdogTrips() - tripsBefore, std::memory_order_relaxed);
  sendForce(m_mapping.worldToDevice(forceWorldN), nowS);

  ServoReport report;
  report.timeS = nowS;
  report.forceDeviceN = m_lastForceDeviceN;
  report.handTargetWorldM = m_handWorldM;
  report.feedbackSequence = m_feedback.sequence;
  report.commandSequence = command.sequence;
  report.shaper = m_shaper.state();
  m_report.write(report);
  m_ticks.fetch_add(1, std::memory_order_relaxed);
}

void ServoLoop::sendForce(const Vec3& forceDeviceN, double nowS) {
  // The one place every device force passes: finite and within both maxima, always.
  bool clamped = false;
  bool nonFinite = false;
  const double maxN = std::min(m_def.shaping.maxForceN, m_device.limits().maxForceN);
  m_lastForceDeviceN = limitForDevice(forceDeviceN, maxN, clamped, nonFinite);
  if (clamped) m_forceClamps.fetch_add(1, std::memory_order_relaxed);
  if (nonFinite) m_nonFiniteForces.fetch_add(1, std::memory_order_relaxed);
  m_device.writeForce(m_lastForceDeviceN, nowS);
}

Status ServoLoop::start() {
  if (m_running.load(std::memory_order_acquire)) return makeError("", "", "servo loop already running");
  m_stopRequested.store(false, std::memory_order_release);
  m_running.store(true, std::memory_order_release);
  m_thread = std::thread([this] { run(); });
  return Status::success();
}

void ServoLoop::run() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / m_def.rateHz));
  const auto spin = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(m_def.spinS));
  // Real-time scheduling, when asked for and allowed, keeps other processes from
  // preempting the loop (what the period's tail is made of on a busy machine).
  if (m_def.realtimePriority > 0) {
    sched_param param{};
    param.sched_priority = m_def.realtimePriority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    m_realtime.store(error == 0, std::memory_order_release);
    if (error != 0) log::warn("haptics: SCHED_FIFO refused (error ", error, "); the servo loop runs with normal scheduling");
  }
  auto deadline = Clock::now();
  while (!m_stopRequested.load(std::memory_order_acquire)) {
    // Absolute deadlines, so sleep jitter never accumulates into drift; the OS
    // sleep wakes early by spinS and a short spin hits the deadline itself.
    deadline += period;
    std::this_thread::sleep_until(deadline - spin);
    while (Clock::now() < deadline) {
    }
    const auto now = Clock::now();
    // A whole period late: skip the lost ticks instead of bursting to catch up.
    if (now - deadline > period) {
      m_deadlineMisses.fetch_add(1, std::memory_order_relaxed);
      deadline = now;
    }
    tick(std::chrono::duration<double>(now.time_since_epoch()).count());
  }
}

void ServoLoop::stop() {
  if (m_thread.joinable()) {
    m_stopRequested.store(true, std::memory_order_release);
    m_thread.join();
    sendForce(Vec3::Zero(), steadyNowS());
  }
  m_running.store(false, std::memory_order_release);
}

void ServoLoop::recordTickTimes(std::size_t capacity) {
  m_tickTimes.clear();
  m_tickTimes.reserve(capacity);
}

ServoStats ServoLoop::stats() const {
  ServoStats s;
  s.ticks = m_ticks.load(std::memory_order_relaxed);
  s.speedClamps = m_speedClamps.load(std::memory_order_relaxed);
  s.forceClamps = m_forceClamps.load(std::memory_order_relaxed);
  s.nonFiniteForces = m_nonFiniteForces.load(std::memory_order_relaxed);
  s.nonFiniteFeedback = m_nonFiniteFeedback.load(std::memory_order_relaxed);
  s.watchdogTrips = m_watchdogTrips.load(std::memory_order_relaxed);
  s.deadlineMisses = m_deadlineMisses.load(std::memory_order_relaxed);
  return s;
}

}  // namespace tako::haptics
