// The content-file target: the same bytes as a kite, an environment, a scenario and a
// kenka-dako match.

#include "FuzzTargets.h"

#include "tako/aero/FrameDeflection.h"
#include "tako/aero/KiteAero.h"
#include "tako/aero/KiteDef.h"
#include "tako/assets/EnvironmentLoader.h"
#include "tako/assets/MatchLoader.h"
#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Math.h"
#include "tako/sim/Scenario.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tako::fuzz {
namespace {

bool finiteVec(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// The shipped tables, read once: a kite is evaluated on them as the engine would.
const aero::CoefficientTables& tables() {
  static const aero::CoefficientTables t = [] {
    auto loaded = aero::loadCoefficientTables();
    TAKO_FUZZ_CHECK(loaded.ok());
    return *loaded;
  }();
  return t;
}

// An accepted kite must build its aerodynamics (or say why not) and give finite mass,
// inertia and loads, and a frame that bows to a finite area factor in (0, 1].
void checkKite(const aero::KiteDef& def) {
  auto kite = aero::KiteAero::create(def, tables());
  if (!kite.ok()) {
    TAKO_FUZZ_CHECK(!kite.error().describe().empty());
    return;
  }
  const aero::KiteMassProperties& mass = kite->massProperties();
  TAKO_FUZZ_CHECK(std::isfinite(mass.massKg) && mass.massKg > 0.0);
  TAKO_FUZZ_CHECK(mass.inertiaBodyKgM2.allFinite());
  TAKO_FUZZ_CHECK(std::isfinite(kite->sailAreaM2()) && kite->sailAreaM2() > 0.0);
  TAKO_FUZZ_CHECK(kite->elementCount() > 0);
  aero::FrameDeflection frame(def, mass);
  frame.update(50.0);
  TAKO_FUZZ_CHECK(std::isfinite(frame.areaFactor()) && frame.areaFactor() > 0.0 && frame.areaFactor() <= 1.0 + 1e-12);
  aero::KiteAeroState state;
  state.orientationWorldFromBody = Quat(Eigen::AngleAxisd(0.4, Vec3::UnitX()));
  state.areaFactor = frame.areaFactor();
  const std::vector<Vec3> wind(kite->elementCount(), Vec3(8.0, 0.0, 0.0));
  const aero::AeroLoads loads = kite->evaluate(state, wind, 1.225);
  TAKO_FUZZ_CHECK(finiteVec(loads.forceWorldN) && finiteVec(loads.momentAboutCgWorldNm));
}

// An accepted environment has a terrain of finite heights, and a finite wind domain.
void checkEnvironment(const assets::Environment& env) {
  TAKO_FUZZ_CHECK(!env.terrain.empty());
  const auto& h = env.terrain.heightsM();
  TAKO_FUZZ_CHECK(std::all_of(h.begin(), h.end(), [](double x) { return std::isfinite(x); }));
  TAKO_FUZZ_CHECK(std::isfinite(env.terrain.heightAt(env.def.flyerXM, env.def.flyerZM)));
  const fluid::Domain d = fluid::resolveDomain(env.def, env.terrain, 30.0);
  TAKO_FUZZ_CHECK(finiteVec(d.sizeM) && finiteVec(d.originM) && (d.sizeM.array() > 0.0).all());
}

// An accepted match has one match entry per kite, a finite positive time limit and
// finite rules, and resolves into a world with those kites (the same checks as any kite).
void checkMatch(const std::filesystem::path& path) {
  auto match = assets::loadMatchFile(path);
  if (!match.ok()) {
    TAKO_FUZZ_CHECK(!match.error().describe().empty());
    return;
  }
  TAKO_FUZZ_CHECK(match->match.kites.size() == match->match.scenario.kites.size());
  TAKO_FUZZ_CHECK(std::isfinite(match->match.scenario.durationS) && match->match.scenario.durationS > 0.0);
  const sim::MatchRulesDef& rules = match->match.rules;
  TAKO_FUZZ_CHECK(std::isfinite(rules.graceS) && std::isfinite(rules.pointsPerCut) && std::isfinite(rules.pointsPerS));
  TAKO_FUZZ_CHECK(match->world.kites.size() == match->match.kites.size());
  TAKO_FUZZ_CHECK(!match->world.terrain.empty());
  for (const aero::KiteDef& k : match->world.kites) checkKite(k);
}

}  // namespace

int contentFile(const std::uint8_t* data, std::size_t size) {
  const auto path = writeScratch("content.json", data, size);
  checkMatch(path);

  auto kite = aero::loadKiteFile(path);
  if (kite.ok())
    checkKite(*kite);
  else
    TAKO_FUZZ_CHECK(!kite.error().describe().empty());

  auto env = assets::loadEnvironmentFile(path);
  if (env.ok())
    checkEnvironment(*env);
  else
    TAKO_FUZZ_CHECK(!env.error().describe().empty());

  auto scenario = sim::loadScenarioFile(path);
  if (!scenario.ok()) {
    TAKO_FUZZ_CHECK(!scenario.error().describe().empty());
    return 0;
  }
  TAKO_FUZZ_CHECK(std::isfinite(scenario->durationS) && scenario->durationS > 0.0);
  TAKO_FUZZ_CHECK(scenario->dtS > 0.0 && scenario->dtS <= scenario->durationS);
  for (const sim::KiteSlotDef& slot : scenario->kites) {
    TAKO_FUZZ_CHECK(std::isfinite(slot.lineLengthM) && slot.lineLengthM > 0.0);
    // The hand script must be finite at any time of the run.
    for (double t : {0.0, 0.5 * scenario->durationS, scenario->durationS}) {
      const sim::HandScript s = sim::evaluateControls(slot, t);
      TAKO_FUZZ_CHECK(finiteVec(s.handM) && std::isfinite(s.reelRateMps));
    }
  }
  // Named content resolves from content/; a name may never reach outside it.
  auto world = assets::resolveScenario(*scenario);
  if (!world.ok()) {
    TAKO_FUZZ_CHECK(!world.error().describe().empty());
    return 0;
  }
  TAKO_FUZZ_CHECK(world->kites.size() == scenario->kites.size());
  TAKO_FUZZ_CHECK(!world->terrain.empty());
  for (const aero::KiteDef& k : world->kites) checkKite(k);
  return 0;
}

}  // namespace tako::fuzz
