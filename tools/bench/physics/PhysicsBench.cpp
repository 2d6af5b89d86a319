// tako-bench-physics: cost of one physics step for a flying kite (30 m string, two tails),
// split into rope drag, Bullet and the extension limit; how it grows with string
// segments; Bullet iterations against the fast projection at equal strain; rope drag alone.
#include "tako/core/Profile.h"
#include "tako/physics/ExtensionLimit.h"
#include "tako/physics/PhysicsWorld.h"
#include "tako/physics/RopeDrag.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace tako;
using namespace tako::physics;

constexpr double kDt = 0.001;

// A kite held up by a fixed stand-in for its aerodynamics: `pullN` along the initial line
// direction plus its weight, with light damping. Aero is not this module's; the load only
// has to keep the line taut and moving the way flight does.
struct Scene {
  std::unique_ptr<PhysicsWorld> world;
  KiteHandle kite;
  std::vector<RopeHandle> ropes;
  Vec3 pullDirection;
  double pullN = 18.0;
  double gust = 0.0;  // relative amplitude of a 2 Hz load and wind variation
  double windMps = 6.0;
  std::vector<Vec3> wind;
  int step = 0;

  Scene(int segments, int iterations, bool projection, double pull, double gustAmplitude, double windSpeed,
        int tailIterations = PhysicsWorldDef{}.tailIterations) {
    PhysicsWorldDef def;
    def.ropeIterations = iterations;
    def.tailIterations = tailIterations;
    def.extensionProjection = projection;
    world = std::move(PhysicsWorld::create(def, Heightfield::flat(-200.0, -200.0, 400.0, 400.0, 4.0)).value());
    const KiteBodyDef kiteDef;
    LineDef line;
    line.segmentLengthM = line.lengthM / segments;
    line.maxLengthM = line.lengthM;  // no reel in these runs: no spare nodes
    const Vec3 hand(0.0, 1.0, 0.0);
    pullDirection = Vec3(std::cos(degToRad(64.0)), std::sin(degToRad(64.0)), 0.0);
    const Vec3 bridle = hand + 0.999 * line.lengthM * pullDirection;
    kite = world->addKite(kiteDef, Pose{bridle - kiteDef.bridlePointBodyM, Quat::Identity()}).value();
    ropes.push_back(world->attachString(kite, hand, line).value());
    ropes.push_back(world->addTail(kite, 0, TailDef{}).value());
    ropes.push_back(world->addTail(kite, 1, TailDef{}).value());
    pullN = pull;
    gust = gustAmplitude;
    windMps = windSpeed;
  }

  void advance() {
    const double t = step * kDt;
    const double factor = 1.0 + gust * std::sin(2.0 * kPi * 2.0 * t);
    const KiteState s = world->kiteState(kite);
    world->applyKiteLoads(kite, pullN * factor * pullDirection + Vec3(0.0, 0.192 * 9.8, 0.0) - 0.5 * s.velocityWorldMps,
                          -0.05 * s.angularVelocityWorldRadps);
    {
      TAKO_PROFILE_SCOPE("bench.rope_drag");
      for (RopeHandle r : ropes) {
        wind.assign(world->ropeNodeCount(r), Vec3(windMps * factor, 0.0, 0.0));
        world->applyRopeDrag(r, wind);
      }
    }
    benchmark::DoNotOptimize(world->step(kDt));
    ++step;
  }
};

double meanUs(const char* name) {
  for (const auto& e : profile::snapshot())
    if (e.name == name) return e.meanUs();
  return 0.0;
}

void reportSplit(benchmark::State& state, const Scene& scene) {
  state.counters["rope_drag_us"] = meanUs("bench.rope_drag");
  state.counters["bullet_us"] = meanUs("physics.bullet");
  state.counters["extension_limit_us"] = meanUs("physics.extension_limit");
  state.counters["step_us"] = meanUs("physics.step");
  state.counters["max_strain_before_limit"] = scene.world->strain().beforeLimitRun;
  state.counters["max_strain"] = scene.world->strain().run;
  const LineReading r = scene.world->lineReading(scene.kite);
  state.counters["tension_hand_N"] = r.tensionAtHandFilteredN;
  state.counters["tension_hand_total_N"] = r.handForceTotalFilteredWorldN.norm();
  const StrainReport s = scene.world->strain();
  state.counters["projections"] = static_cast<double>(s.projections);
  state.counters["ftl_passes"] = static_cast<double>(s.followTheLeaderPasses);
  state.counters["steps"] = static_cast<double>(scene.step);
}

// The flying scene of issue 5: 60-segment string, two 10-segment tails, 6 m/s, 1 kHz.
void BM_StepKiteStringTwoTails(benchmark::State& state) {
  Scene scene(60, 10, true, 18.0, 0.0, 6.0);
  for (int i = 0; i < 2000; ++i) scene.advance();  // settle the launch transient
  profile::reset();
  for (auto _ : state) scene.advance();
  reportSplit(state, scene);
}
BENCHMARK(BM_StepKiteStringTwoTails)->Unit(benchmark::kMicrosecond);

// Step cost against string segments (15, 30, 60, 120 on 30 m).
void BM_StepSegments(benchmark::State& state) {
  Scene scene(static_cast<int>(state.range(0)), 10, true, 18.0, 0.0, 6.0);
  for (int i = 0; i < 2000; ++i) scene.advance();
  profile::reset();
  for (auto _ : state) scene.advance();
  reportSplit(state, scene);
}
BENCHMARK(BM_StepSegments)->Arg(15)->Arg(30)->Arg(60)->Arg(120)->Unit(benchmark::kMicrosecond);

// Bullet's iterations alone against few iterations plus the projection, in a gale-like
// load (40 N ± 50 % at 2 Hz, 15 m/s on the ropes): compare max_strain at equal cost.
// Args: piterations (string and tails alike), projection (0/1).
void BM_StrainControl(benchmark::State& state) {
  const int iterations = static_cast<int>(state.range(0));
  Scene scene(60, iterations, state.range(1) != 0, 40.0, 0.5, 15.0, iterations);
  for (int i = 0; i < 500; ++i) scene.advance();
  profile::reset();
  for (auto _ : state) scene.advance();
  reportSplit(state, scene);
}
BENCHMARK(BM_StrainControl)
    ->Args({10, 0})->Args({20, 0})->Args({50, 0})->Args({100, 0})
    ->Args({2, 1})->Args({5, 1})->Args({10, 1})
    ->Iterations(5000)->Unit(benchmark::kMicrosecond);

// Drag on a 60-link string alone (pure math, no Bullet).
void BM_RopeDrag60(benchmark::State& state) {
  const std::size_t n = 61;
  std::vector<Vec3> x(n), v(n, Vec3(0.1, 0.2, 0.0)), w(n, Vec3(6.0, 0.0, 0.5)), f(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = Vec3(0.22 * i, 0.45 * i, 0.01 * std::sin(i));
  const RopeDragParams p;
  for (auto _ : state) {
    ropeDragForces(x, v, w, p, f);
    benchmark::DoNotOptimize(f.data());
  }
}
BENCHMARK(BM_RopeDrag60);

// The fast projection alone on a 60-segment chain stretched 2 % with a 1 % zigzag.
void BM_Projection60(benchmark::State& state) {
  const std::size_t n = 61;
  std::vector<Vec3> start(n);
  for (std::size_t i = 0; i < n; ++i) start[i] = Vec3(0.51 * i, (i % 2) * 0.05, 0.0);
  std::vector<double> w(n, 2000.0), rest(n - 1, 0.5);
  w[0] = 0.0;
  w[n - 1] = 5.0;
  ChainProjectionScratch scratch;
  std::vector<Vec3> x;
  int iterations = 0;
  for (auto _ : state) {
    x = start;
    iterations = projectChainExtension(x, w, rest, 0.01, 8, scratch).iterations;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_Projection60);

}  // namespace

BENCHMARK_MAIN();
