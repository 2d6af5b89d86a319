// tako-bench-render: the time of one game frame at 1280 × 720 on this machine's GL
// (llvmpipe here): the 3D scene, the HUD and panels, read to completion (glFinish).
// Cases: one kite with overlays off (the 60 fps target), every overlay on, three kites,
// and one kite at 640 × 360 (the pixels --render-scale 0.5 draws).
// The simulation is not stepped inside the timing; its cost is tako-bench-sim's.
//   ./tako bench render   (writes out/bench/render.json)
#include "Game.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <algorithm>
#include <ctime>
#include <memory>
#include <string>

namespace {

using namespace tako;

// Google Benchmark calls a case several times while it sizes the iteration count: the
// game (window, world, ten seconds of flight) is built once per case and kept until the
// next case (ImGui allows one live UI per process).
game::Game* gameFor(const std::string& key, std::vector<std::string> kites, std::vector<std::string> overlays, int widthPx, int heightPx,
                    std::string& error) {
  static std::string liveKey;
  static std::unique_ptr<game::Game> live;
  if (live && liveKey == key) return live.get();
  live.reset();
  ::setenv("SDL_VIDEODRIVER", "offscreen", 0);
  game::GameOptions o;
  o.kites = std::move(kites);
  o.overlays = std::move(overlays);
  o.screenshot = "unused.png";  // hidden window, lockstep
  o.widthPx = widthPx;
  o.heightPx = heightPx;
  auto g = game::Game::create(o);
  if (!g) {
    error = g.error().describe();
    return nullptr;
  }
  // Ten seconds of flight so the kites are up, then a few frames to settle ImGui's layout.
  (*g)->advanceSimulation(10.0);
  (*g)->runLockstep(5);
  liveKey = key;
  live = std::move(*g);
  return live.get();
}

void frame(benchmark::State& state, const std::string& key, std::vector<std::string> kites, std::vector<std::string> overlays,
           int widthPx = 1280, int heightPx = 720) {
  std::string error;
  game::Game* g = gameFor(key, std::move(kites), std::move(overlays), widthPx, heightPx, error);
  if (g == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  // CPU time of the whole process (llvmpipe rasterises on its own threads): on a machine
  // shared with other work, wall time mostly measures the wait for a core.
  timespec c0{}, c1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
  for (auto _ : state) g->drawFrame();
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
  const double cpuS = static_cast<double>(c1.tv_sec - c0.tv_sec) + 1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec);
  state.counters["process_cpu_ms_per_frame"] = 1000.0 * cpuS / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["gl_errors"] = static_cast<double>(g->renderer().glErrorCount());
}

void BM_Frame_OneKite(benchmark::State& s) { frame(s, "one", {"rectangle"}, {}); }
void BM_Frame_OneKite_AllOverlays(benchmark::State& s) { frame(s, "overlays", {"rectangle"}, {"all"}); }
void BM_Frame_ThreeKites(benchmark::State& s) { frame(s, "three", {"rectangle", "diamond", "yakko"}, {}); }
// What --render-scale 0.5 draws: a quarter of the pixels.
void BM_Frame_OneKite_HalfScale(benchmark::State& s) { frame(s, "half", {"rectangle"}, {}, 640, 360); }

BENCHMARK(BM_Frame_OneKite)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Frame_OneKite_AllOverlays)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Frame_ThreeKites)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Frame_OneKite_HalfScale)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
