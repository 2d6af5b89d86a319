#include "SimRunner.h"

#include "tako/core/Log.h"

#include <chrono>

#include <pthread.h>
#include <sched.h>
#include <cmath>

namespace tako::game {
namespace {

double nowS() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

StepPacer::StepPacer(double dtS, int maxCatchUpSteps) : m_dtS(dtS), m_max(maxCatchUpSteps) {}

void StepPacer::rebase(double nowS) {
  m_baseS = nowS;
  m_steps = 0;
  m_started = true;
}

double StepPacer::nextDeadlineS() const { return m_baseS + static_cast<double>(m_steps + 1) * m_dtS; }

int StepPacer::due(double nowS) {
  if (!m_started) {
    // The first wake owes one step and starts the schedule.
    rebase(nowS - m_dtS);
  }
  // Steps whose deadline has passed and that have not run yet (a tiny epsilon keeps a
  // wake exactly on its deadline from counting as early).
  const double owed = std::floor((nowS - m_baseS) / m_dtS + 1e-9);
  long long n = static_cast<long long>(owed) - static_cast<long long>(m_steps);
  if (n <= 0) return 0;
  if (n > m_max) {
    // Too far behind: skip the surplus and move the schedule, so the clock stays real-time.
    m_dropped += static_cast<std::uint64_t>(n - m_max);
    m_baseS += static_cast<double>(n - m_max) * m_dtS;
    n = m_max;
  }
  m_doubled += static_cast<std::uint64_t>(n - 1);
  m_steps += static_cast<std::uint64_t>(n);
  return static_cast<int>(n);
}

Simulation::Simulation(std::unique_ptr<sim::World> world) : m_world(std::move(world)) {}
Simulation::Simulation(std::unique_ptr<sim::Match> match) : m_match(std::move(match)) {}

sim::RunStatus Simulation::step() {
  if (!m_match) return m_world->step();
  // Once the match is decided it no longer steps: the world goes on alone, every hand
  // held at its last target, so the view stays alive behind the results.
  if (!m_match->finished()) return m_match->step();
  return m_match->world().step();
}

void Simulation::setHandInput(std::size_t kite, const Vec3& handFromFlyerM, double reelRateMps) {
  if (m_match) {
    if (!m_match->finished()) m_match->setPlayerInput(kite, handFromFlyerM, reelRateMps);
  } else if (kite < m_world->kiteCount()) {
    m_world->setHandInput(kite, handFromFlyerM, reelRateMps);
  }
}

SimRunner::SimRunner(std::unique_ptr<sim::World> world, haptics::HandExchange* exchange)
    : SimRunner(Simulation(std::move(world)), exchange != nullptr ? std::vector<HandLink>{HandLink{0, exchange}} : std::vector<HandLink>{}) {}

SimRunner::SimRunner(Simulation simulation, std::vector<HandLink> links)
    : m_sim(std::make_unique<Simulation>(std::move(simulation))),
      m_links(std::move(links)),
      m_feedbackSequences(m_links.size(), 0),
      m_dtS(m_sim->world().scenario().dtS) {
  publish();
}

SimRunner::~SimRunner() { stop(); }

void SimRunner::start(int realtimePriority) {
  if (m_running.exchange(true)) return;
  m_realtimePriority = realtimePriority;
  m_stop = false;
  m_thread = std::thread([this] { run(); });
}

void SimRunner::stop() {
  m_stop = true;
  if (m_thread.joinable()) m_thread.join();
  m_running = false;
}

void SimRunner::setPaused(bool paused) { m_paused = paused; }

void SimRunner::replaceWorld(std::unique_ptr<sim::World> world) { replace(Simulation(std::move(world))); }

void SimRunner::replace(Simulation simulation) {
  {
    std::lock_guard lock(m_pendingMutex);
    m_pending = std::make_unique<Simulation>(std::move(simulation));
  }
  m_hasPending = true;
  // In lockstep mode there is no thread to pick it up.
  if (!m_running) takePendingWorld();
}

void SimRunner::setSnapshotOptions(bool elements, bool wind) {
  m_wantElements = elements;
  m_wantWind = wind;
}

void SimRunner::takePendingWorld() {
  if (!m_hasPending.exchange(false)) return;
  std::unique_ptr<Simulation> next;
  {
    std::lock_guard lock(m_pendingMutex);
    next = std::move(m_pending);
  }
  if (!next) return;
  // The old simulation is destroyed here, on the simulation thread, between two steps.
  m_sim = std::move(next);
  m_lastWind.reset();
  m_dtS = m_sim->world().scenario().dtS;
  publish();
}

void SimRunner::publish() {
  m_sim->world().snapshot(m_scratch);
  m_snapshots.write(m_scratch);
  publishMatch();
}

void SimRunner::publishMatch() {
  MatchState& m = m_matchScratch;
  const sim::Match* match = m_sim->match();
  m.active = match != nullptr;
  m.steps = m_sim->world().steps();
  m.timeS = m_sim->world().timeS();
  if (match == nullptr) {
    m.kites.clear();
    m.events.clear();
    m.finished = false;
    m.winner = -1;
    m.finishStateHash = 0;
  } else {
    m.kites.resize(match->kiteCount());
    for (std::size_t i = 0; i < match->kiteCount(); ++i) m.kites[i] = match->kiteStatus(i);
    m.events.assign(match->events().begin(), match->events().end());
    m.timeLimitS = match->def().scenario.durationS;
    m.winner = match->winner();
    // The hash is taken once, at the step that decided the match (it walks the whole state).
    if (match->finished() && !m.finished) {
      m.finishStateHash = match->world().stateHash();
      m.finishTimeS = match->world().timeS();
    } else if (!match->finished()) {
      m.finishStateHash = 0;
      m.finishTimeS = 0.0;
    }
    m.finished = match->finished();
  }
  m_matchStates.write(m);
}

void SimRunner::stepOnce() {
  Simulation& simulation = *m_sim;
  sim::World& world = simulation.world();
  // Each device's hand (its servo loop) moves its own kite's hand; the others hold or fly themselves.
  for (const HandLink& link : m_links) {
    if (link.exchange == nullptr || link.kite >= world.kiteCount()) continue;
    haptics::HandCommand command;
    link.exchange->latestCommand(command);
    if (command.sequence != 0 && allFinite(command.targetWorldM))
      simulation.setHandInput(link.kite, command.targetWorldM, command.reelRateMps);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const sim::RunStatus status = simulation.step();
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  // A running mean over about the last thousand steps.
  m_stepUs = m_stepUs.load(std::memory_order_relaxed) * 0.999 + 0.001 * us;
  m_status = static_cast<int>(status);
  m_steps.fetch_add(1, std::memory_order_relaxed);
  m_simTimeS = world.timeS();
  for (std::size_t l = 0; l < m_links.size(); ++l) {
    const HandLink& link = m_links[l];
    if (link.exchange == nullptr || link.kite >= world.kiteCount()) continue;
    const sim::KiteSample& s = world.kiteSample(link.kite);
    haptics::HandFeedback feedback;
    feedback.tensionN = std::isfinite(s.tensionAtHandN) ? std::max(0.0, s.tensionAtHandN) : 0.0;
    feedback.directionWorld = allFinite(s.lineDirectionAtHand) ? s.lineDirectionAtHand : Vec3::UnitY();
    feedback.simTimeS = world.timeS();
    feedback.sequence = ++m_feedbackSequences[l];
    link.exchange->publishFeedback(feedback);
  }
  sim::SnapshotOptions options;
  options.elements = m_wantElements.load(std::memory_order_relaxed);
  // The wind grid changes every wind substep (10 ms); a copy every 50 steps is plenty to look at.
  const bool wantWind = m_wantWind.load(std::memory_order_relaxed);
  options.wind = wantWind && (world.steps() % 50 == 0 || !m_lastWind);
  world.snapshot(m_scratch, options);
  // Between copies every snapshot carries the last one, so the wind view never blinks.
  if (options.wind) m_lastWind = m_scratch.wind;
  else if (wantWind) m_scratch.wind = m_lastWind;
  else m_lastWind.reset();
  m_snapshots.write(m_scratch);
  publishMatch();
}

void SimRunner::advance(int steps) {
  takePendingWorld();
  for (int i = 0; i < steps; ++i) {
    if (m_sim->world().status() != sim::RunStatus::Ok) break;
    stepOnce();
  }
}

void SimRunner::run() {
  // Ask for real-time scheduling (Linux SCHED_FIFO): a 1 ms deadline loses to a busy
  // machine's time slices otherwise. Refusal is not an error; stats() says which it got.
  if (m_realtimePriority > 0) {
    sched_param param{};
    param.sched_priority = m_realtimePriority;
    m_realtime = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  }
  StepPacer pacer(m_dtS);
  pacer.rebase(nowS());
  bool wasPaused = false;
  while (!m_stop.load()) {
    if (m_hasPending.load()) {
      takePendingWorld();
      pacer.rebase(nowS());
    }
    if (m_paused.load()) {
      wasPaused = true;
      if (m_singleSteps.load() > 0) {
        m_singleSteps.fetch_sub(1);
        if (m_sim->world().status() == sim::RunStatus::Ok) stepOnce();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (wasPaused) {
      // Nothing is owed for the time spent paused.
      pacer.rebase(nowS());
      wasPaused = false;
    }
    const int n = pacer.due(nowS());
    for (int i = 0; i < n && m_sim->world().status() == sim::RunStatus::Ok; ++i) stepOnce();
    m_doubled = pacer.doubled();
    m_dropped = pacer.dropped();
    // Sleep to the next deadline; the OS wakes us a little after it.
    const double wait = pacer.nextDeadlineS() - nowS();
    if (wait > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
}

SimStats SimRunner::stats() const {
  SimStats s;
  s.steps = m_steps.load();
  s.doubled = m_doubled.load();
  s.dropped = m_dropped.load();
  s.stepUs = m_stepUs.load();
  s.simTimeS = m_simTimeS.load();
  s.paused = m_paused.load();
  s.realtime = m_realtime.load();
  s.status = static_cast<sim::RunStatus>(m_status.load());
  return s;
}

}  // namespace tako::game
