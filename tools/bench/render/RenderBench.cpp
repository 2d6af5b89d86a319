// tako-bench-render: the time of one game frame at 1280 × 720 on this machine's GL
// (llvmpipe here): the 3D scene, the HUD and panels, read to completion (glFinish).
// Cases: one kite with overlays off (the 60 fps target), every overlay on, three kites.
// The simulation is not stepped inside the timing; its cost is tako-bench-sim's.
//   ./tako bench render   (writes out/bench/render.json)
#include "Game.h"

#include <benchmark/benchmark.h>

#include <cstdlib>

namespace {

using namespace tako;

void frame(benchmark::State& state, std::vector<std::string> kites, std::vector<std::string> overlays) {
  ::setenv("SDL_VIDEODRIVER", "offscreen", 0);
  game::GameOptions o;
  o.kites = std::move(kites);
  o.overlays = std::move(overlays);
  o.screenshot = "unused.png";  // hidden window, lockstep
  o.widthPx = 1280;
  o.heightPx = 720;
  auto g = game::Game::create(o);
  if (!g) {
    state.SkipWithError(g.error().describe().c_str());
    return;
  }
  // Ten seconds of flight so the kites are up, then a few frames to settle ImGui's layout.
  (*g)->runLockstep(1);
  for (int i = 0; i < 600; ++i) (*g)->runLockstep(1);
  for (auto _ : state) (*g)->drawFrame();
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["gl_errors"] = static_cast<double>((*g)->renderer().glErrorCount());
}

void BM_Frame_OneKite(benchmark::State& s) { frame(s, {"rectangle"}, {}); }
void BM_Frame_OneKite_AllOverlays(benchmark::State& s) { frame(s, {"rectangle"}, {"all"}); }
void BM_Frame_ThreeKites(benchmark::State& s) { frame(s, {"rectangle", "diamond", "yakko"}, {}); }

BENCHMARK(BM_Frame_OneKite)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_Frame_OneKite_AllOverlays)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_Frame_ThreeKites)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
