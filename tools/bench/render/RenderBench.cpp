// tako-bench-render: the time of one game frame at 1280 × 720 on this machine's GL
// (llvmpipe here): the 3D scene, the HUD and panels, read to completion (glFinish).
// Cases: one kite with overlays off (the 60 fps target), every overlay on, three kites.
// The simulation is not stepped inside the timing; its cost is tako-bench-sim's.
//   ./tako bench render   (writes out/bench/render.json)
#include "Game.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

namespace {

using namespace tako;

// Google Benchmark calls a case several times while it sizes the iteration count: the
// game (window, world, ten seconds of flight) is built once per case and kept.
game::Game* gameFor(const std::string& key, std::vector<std::string> kites, std::vector<std::string> overlays, std::string& error) {
  static std::map<std::string, std::unique_ptr<game::Game>> games;
  auto it = games.find(key);
  if (it != games.end()) return it->second.get();
  ::setenv("SDL_VIDEODRIVER", "offscreen", 0);
  game::GameOptions o;
  o.kites = std::move(kites);
  o.overlays = std::move(overlays);
  o.screenshot = "unused.png";  // hidden window, lockstep
  o.widthPx = 1280;
  o.heightPx = 720;
  auto g = game::Game::create(o);
  if (!g) {
    error = g.error().describe();
    return nullptr;
  }
  // Ten seconds of flight so the kites are up, then a few frames to settle ImGui's layout.
  (*g)->advanceSimulation(10.0);
  (*g)->runLockstep(5);
  return games.emplace(key, std::move(*g)).first->second.get();
}

void frame(benchmark::State& state, const std::string& key, std::vector<std::string> kites, std::vector<std::string> overlays) {
  std::string error;
  game::Game* g = gameFor(key, std::move(kites), std::move(overlays), error);
  if (g == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  for (auto _ : state) g->drawFrame();
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["gl_errors"] = static_cast<double>(g->renderer().glErrorCount());
}

void BM_Frame_OneKite(benchmark::State& s) { frame(s, "one", {"rectangle"}, {}); }
void BM_Frame_OneKite_AllOverlays(benchmark::State& s) { frame(s, "overlays", {"rectangle"}, {"all"}); }
void BM_Frame_ThreeKites(benchmark::State& s) { frame(s, "three", {"rectangle", "diamond", "yakko"}, {}); }

BENCHMARK(BM_Frame_OneKite)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Frame_OneKite_AllOverlays)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Frame_ThreeKites)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
