// String–string contact's cost against the number of kites (docs/kenka.md). Pairs of
// held kites whose 30 m, 60-segment strings cross in an X and rest on each other, the
// pairs 10 m apart: segments and contacts both grow with the kites, so a broad phase
// that pairs every segment with every other would show as a square law.
//   ./tako bench physics   → out/bench/physics.json
// BM_ContactStep/N/1 is a whole physics step with contact, /N/0 the same without; the
// difference is the contact's cost (counters: segments, contacts, contact_us).

#include "tako/physics/PhysicsWorld.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <vector>

namespace {

using tako::Vec3;
using namespace tako::physics;

struct Scene {
  std::unique_ptr<PhysicsWorld> world;
  std::vector<RopeHandle> strings;
};

Scene crossedPairs(int kites, bool contact) {
  PhysicsWorldDef def;
  def.stringContact = contact;
  Scene scene;
  scene.world = PhysicsWorld::create(def, tako::Heightfield()).value();
  KiteBodyDef body;
  body.collisionHalfExtentsM = Vec3(0.3, 0.3, 0.01);
  LineDef line;
  line.lengthM = 30.0;
  line.maxLengthM = 30.0;
  for (int k = 0; k < kites; ++k) {
    const double pairZ = 10.0 * (k / 2);
    const double side = (k % 2 == 0) ? -1.0 : 1.0;
    // The second flyer's hand 2 cm higher, so that its string lies on the first's where they cross.
    const Vec3 hand(0.0, 1.5 + 0.02 * (k % 2), pairZ + 2.0 * side);
    const Vec3 bridle(24.0, 17.0, pairZ - 2.0 * side);
    const tako::physics::Pose pose{bridle - body.bridlePointBodyM, tako::Quat::Identity()};
    const KiteHandle kite = scene.world->addKite(body, pose).value();
    scene.world->setKiteHeld(kite, true);
    scene.strings.push_back(scene.world->attachString(kite, hand, line).value());
  }
  return scene;
}

void stepOnce(Scene& scene) {
  for (RopeHandle r : scene.strings) {
    static thread_local std::vector<Vec3> wind;
    wind.assign(scene.world->ropeNodeCount(r), Vec3::Zero());
    scene.world->applyRopeDrag(r, wind);
  }
  scene.world->step(0.001);
}

void BM_ContactStep(benchmark::State& state) {
  const int kites = static_cast<int>(state.range(0));
  const bool contact = state.range(1) != 0;
  Scene scene = crossedPairs(kites, contact);
  // Let the lines sag onto each other first.
  for (int i = 0; i < 2000; ++i) stepOnce(scene);
  std::size_t contacts = 0, steps = 0;
  for (auto _ : state) {
    stepOnce(scene);
    contacts += scene.world->contacts().size();
    ++steps;
  }
  std::size_t segments = 0;
  for (RopeHandle r : scene.strings) segments += scene.world->ropeNodeCount(r) - 1;
  state.counters["segments"] = static_cast<double>(segments);
  state.counters["contacts"] = steps ? static_cast<double>(contacts) / static_cast<double>(steps) : 0.0;
}
BENCHMARK(BM_ContactStep)
    ->ArgsProduct({{2, 4, 8, 16}, {0, 1}})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
