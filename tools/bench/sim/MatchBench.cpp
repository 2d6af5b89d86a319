// Kenka-dako's whole step: content/matches/melee.json — six kites on 30 m strings of 60
// segments, AI pilots, string contact on — against real time (docs/kenka.md). The
// counter real_time_factor is simulated seconds per wall second on one core.

#include "tako/assets/MatchLoader.h"
#include "tako/sim/Match.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace {

void BM_MeleeMatchStep(benchmark::State& state) {
  auto loaded = tako::assets::loadMatchFile(std::filesystem::path(TAKO_SOURCE_DIR) / "content/matches/melee.json");
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().describe().c_str());
    std::abort();
  }
  auto match = tako::sim::Match::create(loaded->match, loaded->world);
  if (!match.ok()) std::abort();
  tako::sim::Match& m = **match;
  // Past the launch, into the fight (the pilots walk across from ~3 s on).
  while (m.world().timeS() < 12.0 && !m.finished()) m.step();
  std::size_t steps = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    if (m.finished()) {
      state.SkipWithError("the match ended before the measurement did");
      break;
    }
    m.step();
    ++steps;
  }
  const double wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::size_t segments = 0;
  tako::sim::WorldSnapshot snap;
  m.world().snapshot(snap);
  for (const auto& k : snap.kites) segments += k.string.nodesWorldM.size() - 1;
  state.counters["real_time_factor"] = wallS > 0.0 ? static_cast<double>(steps) * m.world().scenario().dtS / wallS : 0.0;
  state.counters["string_segments"] = static_cast<double>(segments);
  state.counters["contacts"] = static_cast<double>(snap.contacts.size());
}
BENCHMARK(BM_MeleeMatchStep)->Unit(benchmark::kMicrosecond)->Iterations(5000);

}  // namespace
