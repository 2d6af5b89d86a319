// tako-bench-aero: the cost of one kite's aerodynamic force and moment evaluation,
// the call the simulation makes every 1 ms step (target: the diamond under 1 µs).

#include "tako/aero/FrameDeflection.h"
#include "tako/aero/KiteAero.h"
#include "tako/aero/Trim.h"

#include "tako/core/Paths.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace tako;
using namespace tako::aero;

const CoefficientTables& tables() {
  static const CoefficientTables t = [] {
    auto r = loadCoefficientTables();
    if (!r.ok()) {
      std::fprintf(stderr, "%s\n", r.error().describe().c_str());
      std::exit(1);
    }
    return *r;
  }();
  return t;
}

KiteAero kite(const std::string& name) {
  auto def = loadKiteFile(paths::contentPath("kites/" + name + ".json"));
  if (!def.ok()) {
    std::fprintf(stderr, "%s\n", def.error().describe().c_str());
    std::exit(1);
  }
  auto k = KiteAero::create(*def, tables());
  if (!k.ok()) std::exit(1);
  return std::move(k).value();
}

// A flying state: near trim, moving and turning a little, so every branch is live.
KiteAeroState flyingState() {
  KiteAeroState s;
  s.cgPositionWorldM = Vec3(10.0, 25.0, 1.0);
  s.orientationWorldFromBody = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitY())) * trimOrientation(degToRad(24.0));
  s.velocityWorldMps = Vec3(0.3, -0.2, 0.5);
  s.angularVelocityWorldRadps = Vec3(0.2, 0.4, -0.3);
  return s;
}

void perElementWind(benchmark::State& state, const std::string& name) {
  const KiteAero k = kite(name);
  std::vector<Vec3> winds(k.elementCount());
  for (std::size_t i = 0; i < winds.size(); ++i) winds[i] = Vec3(6.0 + 0.01 * static_cast<double>(i), 0.1, -0.05);
  KiteAeroState s = flyingState();
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    AeroLoads l = k.evaluate(s, winds, 1.21);
    benchmark::DoNotOptimize(l);
  }
  state.counters["elements"] = static_cast<double>(k.elementCount());
}

void uniformWind(benchmark::State& state, const std::string& name) {
  const KiteAero k = kite(name);
  KiteAeroState s = flyingState();
  Vec3 wind(6.0, 0.1, -0.05);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(wind);
    AeroLoads l = k.evaluate(s, wind, 1.21);
    benchmark::DoNotOptimize(l);
  }
  state.counters["elements"] = static_cast<double>(k.elementCount());
}

void BM_DiamondPerElementWind(benchmark::State& s) { perElementWind(s, "diamond"); }

// The paper's diamond as it evaluated it: one element per rectangle (5 + 5), no cells.
void BM_DiamondOneElementPerRectangle(benchmark::State& state) {
  auto def = loadKiteFile(paths::contentPath("kites/diamond.json"));
  if (!def.ok()) std::exit(1);
  for (auto* set : {&def->pitchSet, &def->rollSet})
    for (auto& r : *set) r.cellsX = r.cellsY = 1;
  auto k = KiteAero::create(*def, tables());
  if (!k.ok()) std::exit(1);
  std::vector<Vec3> winds(k->elementCount(), Vec3(6.0, 0.1, -0.05));
  KiteAeroState s = flyingState();
  for (auto _ : state) {
    benchmark::DoNotOptimize(s);
    AeroLoads l = k->evaluate(s, winds, 1.21);
    benchmark::DoNotOptimize(l);
  }
  state.counters["elements"] = static_cast<double>(k->elementCount());
}
void BM_DiamondUniformWind(benchmark::State& s) { uniformWind(s, "diamond"); }
void BM_RectanglePerElementWind(benchmark::State& s) { perElementWind(s, "rectangle"); }
void BM_YakkoPerElementWind(benchmark::State& s) { perElementWind(s, "yakko"); }

void BM_FrameDeflectionUpdate(benchmark::State& state) {
  auto def = loadKiteFile(paths::contentPath("kites/diamond.json"));
  if (!def.ok()) std::exit(1);
  FrameDeflection f(*def, computeMassProperties(*def));
  double tension = 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tension);
    f.update(tension);
    benchmark::DoNotOptimize(f.areaFactor());
  }
}

BENCHMARK(BM_DiamondPerElementWind);
BENCHMARK(BM_DiamondOneElementPerRectangle);
BENCHMARK(BM_DiamondUniformWind);
BENCHMARK(BM_RectanglePerElementWind);
BENCHMARK(BM_YakkoPerElementWind);
BENCHMARK(BM_FrameDeflectionUpdate);

}  // namespace

BENCHMARK_MAIN();
