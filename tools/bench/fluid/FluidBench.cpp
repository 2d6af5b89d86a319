// tako-bench-fluid: the cost of one wind step (the engine's WindField) at 16³ to
// 128³, side by side with Stam's published method at the same grid, with each
// solver's relative divergence residual reported as a counter. One core, no threads.

#include "StamReference.h"
#include "BenchEnvironment.h"
#include "tako/core/Rng.h"
#include "tako/fluid/EnvironmentDef.h"
#include "tako/fluid/Gusts.h"
#include "tako/fluid/WindField.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

namespace {

using namespace tako;

constexpr double kDtS = 0.01;  // the simulation's default wind step (DESIGN.md)

void windStep(benchmark::State& state, const std::string& env) {
  const auto def = bench::loadBenchEnvironment(env, static_cast<int>(state.range(0)));
  fluid::WindField wind(def, fluid::buildAnalyticTerrain(def), Rng(7));
  // Settle past the start (1 s of wind; 0.1 s on the big grids, whose steps are slow),
  // so the warm-started solver is in its running regime.
  const int settle = state.range(0) <= 32 ? 100 : 10;
  for (int i = 0; i < settle; ++i) wind.step(kDtS);
  double iterations = 0.0, worstRelative = 0.0, steps = 0.0, worstFloor = 0.0;
  for (auto _ : state) {
    wind.step(kDtS);
    const fluid::SolverStats& s = wind.stats();
    iterations += s.iterations;
    worstRelative = std::max(worstRelative, s.relativeResidual());
    // The single-precision floor against the tolerance's target: below 1 on every step
    // means the relative tolerance, not the floor, ended every solve.
    worstFloor = std::max(worstFloor, s.residualFloorRms / (def.solver.tolerance * s.residualBeforeRms));
    steps += 1.0;
  }
  state.counters["cg_iterations"] = iterations / steps;
  state.counters["worst_rel_residual"] = worstRelative;
  state.counters["worst_floor_over_target"] = worstFloor;
  state.counters["cells"] = static_cast<double>(state.range(0) * state.range(0) * state.range(0));
}

void BM_WindStepFlat(benchmark::State& state) { windStep(state, "flat-field"); }
void BM_WindStepHill(benchmark::State& state) { windStep(state, "hill"); }

void BM_StamReference(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  // flat-field's wind (6 m/s, z0 0.03 m, the same gusts from the same seed) in a cube
  // as wide as its box (2·(30 + 1) m), with the original simulator's viscosity 0.0007.
  const auto def = bench::loadBenchEnvironment("flat-field", n);
  bench::StamReference stam(n, 62.0, 0.0007, def.wind.referenceHeightM, def.wind.roughnessLengthM);
  fluid::GustModel gusts(def.wind, Rng(7));
  const auto drive = [&] {
    gusts.step(kDtS);
    const Vec3 d = fluid::windDirection(def.wind.directionDeg), cross(-d.z(), 0.0, d.x());
    const Vec3 v = def.wind.speedMps * (gusts.speedFactor() * d + gusts.crossFraction() * cross + gusts.verticalFraction() * worldUp());
    stam.setInflow(v.x(), v.y(), v.z());
  };
  for (int i = 0; i < 100; ++i) {
    drive();
    stam.step(kDtS);
  }
  for (auto _ : state) {
    drive();
    stam.step(kDtS);
    benchmark::DoNotOptimize(stam);
  }
  // Residuals over 50 further steps (outside the timed loop): the worst relative one.
  double worst = 0.0, worstPoisson = 0.0;
  for (int i = 0; i < 50; ++i) {
    bench::StamReference::Residual r;
    drive();
    stam.step(kDtS, &r);
    if (r.beforeRms > 0.0) worst = std::max(worst, r.afterRms / r.beforeRms);
    worstPoisson = std::max(worstPoisson, r.poissonRelative);
  }
  state.counters["worst_rel_residual"] = worst;
  state.counters["worst_poisson_rel_residual"] = worstPoisson;
  // What the same step needs to reach our 1e-3: the residual after many more sweeps,
  // from copies of the same state (not timed).
  for (int sweeps : {200, 2000}) {
    bench::StamReference copy = stam;
    copy.setProjectionSweeps(sweeps);
    bench::StamReference::Residual r;
    drive();
    copy.step(kDtS, &r);
    state.counters["rel_residual_" + std::to_string(sweeps) + "_sweeps"] = r.beforeRms > 0.0 ? r.afterRms / r.beforeRms : 0.0;
    state.counters["poisson_rel_residual_" + std::to_string(sweeps) + "_sweeps"] = r.poissonRelative;
  }
}

}  // namespace

BENCHMARK(BM_WindStepFlat)->Arg(16)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WindStepHill)->Arg(16)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StamReference)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
