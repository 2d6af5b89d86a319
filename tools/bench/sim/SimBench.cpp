// The whole simulation step on the reference scene (steady-flight: the
// rectangle kite, 30 m string of 60 segments, two 10-segment tails, 16³ wind at
// 100 Hz, physics at 1 kHz), split by stage, and its growth with string segments.
//   ./tako bench sim    → out/bench/sim.json

#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Profile.h"
#include "tako/sim/World.h"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

tako::sim::WorldDef steadyFlight() {
  auto def = tako::assets::loadWorldDef(std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios/steady-flight.json");
  if (!def.ok()) {
    std::fprintf(stderr, "%s\n", def.error().describe().c_str());
    std::abort();
  }
  return std::move(*def);
}

// Flies 20 s first so the timing is of steady flight, not of the launch.
void flyIn(tako::sim::World& world) {
  while (world.timeS() < 20.0) world.step();
}

void reportCosts(benchmark::State& state, const tako::sim::World& world, const tako::sim::StepCosts& before) {
  const tako::sim::StepCosts& c = world.costs();
  const double steps = static_cast<double>(c.steps - before.steps);
  auto us = [&](double now, double then) { return (now - then) / steps * 1e6; };
  state.counters["wind_us"] = us(c.windS, before.windS);
  state.counters["aero_us"] = us(c.aeroS, before.aeroS);
  state.counters["rope_drag_us"] = us(c.ropeDragS, before.ropeDragS);
  state.counters["physics_us"] = us(c.physicsS, before.physicsS);
  // The physics split, from the profiling scopes inside PhysicsWorld::step (wall time,
  // like the stage totals): Bullet's step, and the rope–ground pass with the extension limit.
  for (const tako::profile::Entry& e : tako::profile::snapshot()) {
    if (e.name == "physics.bullet") state.counters["bullet_us"] = e.totalS / steps * 1e6;
    if (e.name == "physics.extension_limit") state.counters["extension_limit_us"] = e.totalS / steps * 1e6;
  }
  state.counters["other_us"] = us(c.otherS, before.otherS);
  state.counters["real_time_factor"] =
      benchmark::Counter(world.scenario().dtS, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SteadyFlightStep(benchmark::State& state) {
  tako::sim::WorldDef def = steadyFlight();
  def.stringSegments = static_cast<int>(state.range(0));
  auto world = tako::sim::World::create(def);
  if (!world.ok()) {
    state.SkipWithError(world.error().describe().c_str());
    return;
  }
  flyIn(**world);
  // The timed loop runs as a plain run does, without stage timing.
  for (auto _ : state) {
    if ((*world)->step() != tako::sim::RunStatus::Ok) {
      state.SkipWithError((*world)->statusMessage().c_str());
      break;
    }
  }
  // The split by stage comes from 5 s more of flight with the stage clocks on (they
  // add their own reads of the clock, so their sum is a little above the plain step).
  (*world)->setMeasureCosts(true);
  const tako::sim::StepCosts before = (*world)->costs();
  tako::profile::reset();
  for (int i = 0; i < 5000; ++i) (*world)->step();
  reportCosts(state, **world, before);
}
BENCHMARK(BM_SteadyFlightStep)->Arg(60)->Arg(15)->Arg(30)->Arg(120)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
