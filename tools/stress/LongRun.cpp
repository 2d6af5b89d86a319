#include "LongRun.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Json.h"
#include "tako/sim/Scenario.h"
#include "tako/sim/World.h"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>

namespace tako::stress {
namespace {

// Energy is sampled every 50 ms: far below the kite's slowest motions (seconds), and a
// snapshot is cheap next to 50 steps.
constexpr double kSampleIntervalS = 0.05;

Result<std::unique_ptr<sim::World>> buildWorld(const json::OrderedJson& scenario, sim::WorldDef& defOut) {
  auto parsed = sim::parseScenario(json::Json::parse(scenario.dump()), "<long run>");
  if (!parsed.ok()) return parsed.error();
  auto def = assets::resolveScenario(*parsed);
  if (!def.ok()) return def.error();
  defOut = std::move(*def);
  return sim::World::create(defOut);
}

json::OrderedJson scenarioJson(const std::string& name, double durationS, double dtS, std::uint64_t seed,
                               double windMps, double gust, double lineM) {
  using J = json::OrderedJson;
  return J{
      {"name", name},
      {"duration_s", durationS},
      {"dt_s", dtS},
      {"seed", seed},
      {"environment", "flat-field"},
      {"wind", {{"speed_mps", windMps}, {"direction_deg", 0.0}, {"gust_amplitude", gust}, {"gust_time_scale_s", 3.0}}},
      {"kites", J::array({{{"kite", "rectangle"},
                           {"line_length_m", lineM},
                           {"hand", J::array({0.0, 1.5, 0.0})},
                           {"launch", {{"elevation_deg", 40.0}, {"azimuth_deg", 10.0}}}}})}};
}

// Potential energy (from y = 0) of a chain of nodes carrying `kgPerM` along its length
// (J): each segment's mass at its midpoint.
double chainPotentialJ(const std::vector<Vec3>& nodes, double kgPerM, double g) {
  double e = 0.0;
  for (std::size_t i = 1; i < nodes.size(); ++i)
    e += kgPerM * (nodes[i] - nodes[i - 1]).norm() * g * 0.5 * (nodes[i].y() + nodes[i - 1].y());
  return e;
}

double chainLengthM(const std::vector<Vec3>& nodes) {
  double l = 0.0;
  for (std::size_t i = 1; i < nodes.size(); ++i) l += (nodes[i] - nodes[i - 1]).norm();
  return l;
}

// The kite's translational kinetic and potential energy plus the potential energy of
// its line and tails (J). Rotation and the ropes' kinetic energy are left out; both are
// ≥ 0, so this never overstates the mechanical energy.
double mechanicalEnergyJ(const sim::WorldSnapshot& snap, const sim::WorldDef& def) {
  double e = 0.0;
  const double g = def.gravityMps2;
  for (std::size_t i = 0; i < snap.kites.size(); ++i) {
    const sim::KiteView& k = snap.kites[i];
    const double massKg = -k.gravityForceWorldN.y() / g;
    e += 0.5 * massKg * k.velocityWorldMps.squaredNorm() + massKg * g * k.positionWorldM.y();
    e += chainPotentialJ(k.string.nodesWorldM, def.kites[i].line.massPerMKg, g);
    for (std::size_t t = 0; t < k.tails.size(); ++t) {
      const aero::TailDef& tail = def.kites[i].tails[t];
      e += chainPotentialJ(k.tails[t].nodesWorldM, tail.massKg / tail.lengthM, g);
    }
  }
  return e;
}

}  // namespace

double residentMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return -1.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

Result<LongRunResult> runLongFlight(const LongRunOptions& o) {
  const auto wallStart = std::chrono::steady_clock::now();
  sim::WorldDef def;
  auto created = buildWorld(
      scenarioJson("long-run", o.durationS, 0.001, o.seed, o.windSpeedMps, o.gustAmplitude, o.lineLengthM), def);
  if (!created.ok()) return created.error();
  sim::World& world = **created;
  const double dt = world.scenario().dtS;
  const auto totalSteps = static_cast<std::uint64_t>(std::llround(o.durationS / dt));
  const auto sampleEvery = static_cast<std::uint64_t>(std::llround(kSampleIntervalS / dt));
  const std::uint64_t windowSteps =
      std::max<std::uint64_t>(1, totalSteps / static_cast<std::uint64_t>(std::max(1, o.windows)));

  LongRunResult r;
  const double restStartM = world.kiteSample(0).lineOutM;
  sim::WorldSnapshot snap;
  LongRunWindow w;
  std::uint64_t samples = 0;
  double energySum = 0.0, chordSum = 0.0, tensionSum = 0.0;
  while (world.steps() < totalSteps) {
    if (world.step() != sim::RunStatus::Ok) break;
    r.maxStrain = std::max(r.maxStrain, world.kiteSample(0).maxStrain);
    if (world.steps() % sampleEvery == 0) {
      world.snapshot(snap);
      const double e = mechanicalEnergyJ(snap, def);
      energySum += e;
      w.energyMaxJ = std::max(w.energyMaxJ, e);
      chordSum += chainLengthM(snap.kites[0].string.nodesWorldM);
      tensionSum += world.kiteSample(0).tensionAtHandN;
      ++samples;
    }
    if (world.steps() % windowSteps == 0 && samples > 0) {
      w.endS = world.timeS();
      w.energyMeanJ = energySum / static_cast<double>(samples);
      w.chordLengthMeanM = chordSum / static_cast<double>(samples);
      w.tensionMeanN = tensionSum / static_cast<double>(samples);
      w.restLengthM = world.kiteSample(0).lineOutM;
      w.residentMb = residentMb();
      r.windows.push_back(w);
      w = LongRunWindow{};
      w.startS = world.timeS();
      samples = 0;
      energySum = chordSum = tensionSum = 0.0;
    }
  }
  r.status = sim::runStatusName(world.status());
  r.simTimeS = world.timeS();
  r.steps = world.steps();
  r.restLengthDriftM = std::abs(world.kiteSample(0).lineOutM - restStartM);
  // The first window holds the launch; the trend is fitted over the rest.
  if (r.windows.size() >= 3) {
    double st = 0, se = 0, stt = 0, ste = 0;
    const auto n = static_cast<double>(r.windows.size() - 1);
    for (std::size_t i = 1; i < r.windows.size(); ++i) {
      const double t = 0.5 * (r.windows[i].startS + r.windows[i].endS) / 3600.0, e = r.windows[i].energyMeanJ;
      st += t;
      se += e;
      stt += t * t;
      ste += t * e;
    }
    r.energySlopeJPerH = (n * ste - st * se) / (n * stt - st * st);
    r.energyMeanJ = se / n;
    r.residentGrowthMb = r.windows.back().residentMb - r.windows.front().residentMb;
  }
  r.wallTimeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  return r;
}

Result<DropResult> runWindlessDrop(double lineLengthM, double durationS, double dtS) {
  sim::WorldDef def;
  auto created = buildWorld(scenarioJson("windless-drop", durationS, dtS, 3, 0.0, 0.0, lineLengthM), def);
  if (!created.ok()) return created.error();
  sim::World& world = **created;
  DropResult r;
  sim::WorldSnapshot snap;
  world.snapshot(snap);
  r.initialEnergyJ = mechanicalEnergyJ(snap, def);
  const auto totalSteps = static_cast<std::uint64_t>(std::llround(durationS / dtS));
  while (world.steps() < totalSteps && world.step() == sim::RunStatus::Ok) {
    world.snapshot(snap);
    const double e = mechanicalEnergyJ(snap, def);
    r.maxEnergyJ = std::max(r.maxEnergyJ, e);
    r.finalEnergyJ = e;
  }
  r.status = sim::runStatusName(world.status());
  return r;
}

}  // namespace tako::stress
