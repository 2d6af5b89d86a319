// The pressure solver's one-off costs, through WindField's public API: building a wind
// field (geometry, the operator with its MIC(0) and coarse factors, the three inflow-basis
// solves, the start-up projection) and turning the wind across 90° (the operator and the
// basis rebuilt, then one step). These run when a level loads and when the wind turns,
// not every step, so they are timed apart from tako-bench-fluid's step benchmarks.

#include "BenchEnvironment.h"
#include "tako/core/Rng.h"
#include "tako/fluid/EnvironmentDef.h"
#include "tako/fluid/WindField.h"

#include <benchmark/benchmark.h>

#include <string>

namespace {

using namespace tako;

void BM_WindFieldBuild(benchmark::State& state) {
  const auto def = bench::loadBenchEnvironment("hill", static_cast<int>(state.range(0)));
  const Heightfield terrain = fluid::buildAnalyticTerrain(def);
  for (auto _ : state) {
    fluid::WindField wind(def, terrain, Rng(7));
    benchmark::DoNotOptimize(wind.stats());
  }
}

void BM_WindTurn90(benchmark::State& state) {
  const auto def = bench::loadBenchEnvironment("hill", static_cast<int>(state.range(0)));
  fluid::WindField wind(def, fluid::buildAnalyticTerrain(def), Rng(7));
  double directionDeg = def.wind.directionDeg;
  for (auto _ : state) {
    directionDeg = directionDeg == def.wind.directionDeg ? def.wind.directionDeg + 90.0 : def.wind.directionDeg;
    wind.setWind(def.wind.speedMps, directionDeg);
    wind.step(0.01);
    benchmark::DoNotOptimize(wind.stats());
  }
}

}  // namespace

BENCHMARK(BM_WindFieldBuild)->Arg(16)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WindTurn90)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);
