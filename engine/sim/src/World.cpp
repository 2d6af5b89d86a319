#include "tako/sim/World.h"

#include "tako/aero/FrameDeflection.h"
#include "tako/aero/KiteAero.h"
#include "tako/core/Profile.h"
#include "tako/fluid/Gusts.h"
#include "tako/fluid/WindField.h"
#include "tako/physics/PhysicsWorld.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace tako::sim {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Stage timing reads the clock twice per stage; it is off unless asked for, so a
// plain run does not pay for its own accounting.
struct StageTimer {
  bool on;
  Clock::time_point start;
  void restart() {
    if (on) start = Clock::now();
  }
  void addTo(double& totalS) const {
    if (on) totalS += secondsSince(start);
  }
};

// Segments for a string: about 0.5 m each (60 for the 30 m reference line), but at
// least 10 so short lines still sag, and at most 120 so a 300 m line stays affordable.
int stringSegments(double lengthM) { return std::clamp(static_cast<int>(std::lround(lengthM / 0.5)), 10, 120); }

// The kite's attitude for a given downwind direction and angle of attack: the span
// horizontal and across the wind, the top edge tilted upwind, the windward face
// (body +z) looking down at the flyer; then rolled about its own chord (body y).
Quat launchOrientation(const Vec3& downwind, double alphaRad, double rollRad) {
  const Vec3 up = worldUp();
  const Vec3 bodyX = downwind.cross(up).normalized();
  const Vec3 bodyY = -std::cos(alphaRad) * downwind + std::sin(alphaRad) * up;
  const Vec3 bodyZ = bodyX.cross(bodyY);
  Mat3 r;
  r.col(0) = bodyX;
  r.col(1) = bodyY;
  r.col(2) = bodyZ;
  return (Quat(r) * Quat(Eigen::AngleAxisd(rollRad, Vec3::UnitY()))).normalized();
}

}  // namespace

const char* runStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::Ok: return "ok";
    case RunStatus::NaN: return "nan";
    case RunStatus::Diverged: return "diverged";
  }
  return "?";
}

/// One kite's runtime: its aerodynamics, frame, bodies and scratch buffers.
struct KiteRuntime {
  std::optional<aero::KiteAero> aero;
  std::optional<aero::FrameDeflection> deflection;
  physics::KiteHandle handle;
  physics::RopeHandle string;
  std::vector<physics::RopeHandle> ropes;  // the string first, then the tails
  // After a cut: the piece of line still tied to the kite, and when it parted.
  physics::RopeHandle freeLine;
  std::vector<Vec3> freeLineWindMps;
  double cutAtS = -1.0;
  const KiteSlotDef* slot = nullptr;
  double lineLengthM = 0.0;
  // Scratch, sized once so the step does not allocate.
  std::vector<Vec3> elementWorldM, elementWindMps;
  std::vector<Vec3> nodeWorldM;
  // The wind at each rope's nodes, sampled when the wind grid steps: the grid holds
  // still in between, and in 10 ms a node moves a small part of a cell (≤ 0.2 m at a
  // 20 m/s yank against 4 m cells), so re-sampling every 1 ms step buys nothing.
  std::vector<std::vector<Vec3>> ropeWindMps;
  // Live input (the game or a haptic device) overrides the scenario's controls.
  bool liveInput = false;
  Vec3 liveHandFromFlyerM = Vec3::Zero();
  double liveReelRateMps = 0.0;
  double appliedReelRateMps = std::numeric_limits<double>::quiet_NaN();
  // Grounded is latched: a kite lying on the ground rocks and is nudged by its slack
  // line, and must not flicker back to "flying"; it flies again once it is clearly up.
  bool grounded = false;
  // The last step's loads, kept for snapshots (force overlays).
  aero::AeroLoads lastLoads;
  aero::KiteAeroState lastAeroState;
};

struct World::Impl {
  std::optional<fluid::WindField> grid;
  std::optional<fluid::ProfileWind> profile;
  std::unique_ptr<physics::PhysicsWorld> physics;
  std::vector<KiteRuntime> kites;

  Vec3 windAt(const Vec3& p) const { return grid ? grid->velocityAt(p) : profile->velocityAt(p); }
  void sampleWind(std::span<const Vec3> points, std::span<Vec3> out) const {
    if (grid) grid->sample(points, out);
    else profile->sample(points, out);
  }
};

World::World(const WorldDef& def) : m_def(def), m_impl(std::make_unique<Impl>()) {}

World::~World() = default;

Result<std::unique_ptr<World>> World::create(const WorldDef& def) {
  const ScenarioDef& scenario = def.scenario;
  if (def.kites.size() != scenario.kites.size() || def.kiteNames.size() != scenario.kites.size())
    return makeError(scenario.sourceFile, "kites", "internal: the world definition does not match its scenario");
  if (def.terrain.empty()) return makeError(scenario.sourceFile, "environment", "the environment has no terrain");
  if (!def.lineWear.empty() && def.lineWear.size() != scenario.kites.size())
    return makeError(scenario.sourceFile, "kites", "internal: line wear is given for some kites but not all");

  std::unique_ptr<World> world(new World(def));
  Impl& impl = *world->m_impl;
  const Heightfield& terrain = world->m_def.terrain;
  const fluid::EnvironmentDef& env = world->m_def.environment;
  world->m_meanWindDir = fluid::windDirection(env.wind.directionDeg);
  world->m_flyerM = Vec3(env.flyerXM, terrain.heightAt(env.flyerXM, env.flyerZM), env.flyerZM);

  // The wind: one seeded sub-stream, so adding kites never changes the gusts.
  const Rng rootRng(scenario.seed);
  double longestLineM = 0.0;
  for (const KiteSlotDef& slot : scenario.kites) longestLineM = std::max(longestLineM, slot.lineLengthM);
  if (def.windGrid) impl.grid.emplace(env, terrain, rootRng.fork(1), longestLineM);
  else impl.profile.emplace(env.wind, terrain, rootRng.fork(1));

  physics::PhysicsWorldDef physicsDef;
  physicsDef.gravityWorldMps2 = Vec3(0.0, -def.gravityMps2, 0.0);
  physicsDef.airDensityKgM3 = def.airDensityKgM3;
  physicsDef.stringContact = def.stringContact;
  auto physicsWorld = physics::PhysicsWorld::create(physicsDef, terrain);
  if (!physicsWorld.ok()) return physicsWorld.error();
  impl.physics = std::move(*physicsWorld);

  for (std::size_t i = 0; i < scenario.kites.size(); ++i) {
    const KiteSlotDef& slot = scenario.kites[i];
    const aero::KiteDef& kiteDef = world->m_def.kites[i];
    const std::string where = "kites[" + std::to_string(i) + "]";
    KiteRuntime& k = impl.kites.emplace_back();
    k.slot = &world->m_def.scenario.kites[i];
    k.lineLengthM = slot.lineLengthM;

    auto kiteAero = aero::KiteAero::create(kiteDef, def.tables, def.coefficientModel);
    if (!kiteAero.ok()) return makeError(scenario.sourceFile, where + ".kite", kiteAero.error().describe());
    k.aero.emplace(std::move(*kiteAero));
    k.deflection.emplace(kiteDef, k.aero->massProperties());

    // The rigid body from the derived mass properties; a thin box over the outline.
    physics::KiteBodyDef body;
    body.massKg = k.aero->massProperties().massKg;
    body.inertiaBodyKgM2 = k.aero->massProperties().inertiaBodyKgM2;
    body.collisionHalfExtentsM = Vec3(0.5 * k.aero->spanM(), 0.5 * k.aero->chordM(), 0.01);
    body.bridlePointBodyM = k.aero->bridleBodyM();
    body.tailPointsBodyM = k.aero->tailAttachBodyM();

    // Launch: a helper holds the kite downwind on a straight line, then lets go.
    const Vec3 handWorld = world->m_flyerM + slot.handM;
    const Vec3 downwind =
        Eigen::AngleAxisd(degToRad(-slot.launch.azimuthDeg), worldUp()) * world->m_meanWindDir;
    const double elevation = degToRad(slot.launch.elevationDeg);
    const Vec3 lineDir = std::cos(elevation) * downwind + std::sin(elevation) * worldUp();
    const Vec3 bridleWorld = handWorld + slot.lineLengthM * lineDir;
    physics::Pose pose;
    pose.orientationWorld = launchOrientation(downwind, degToRad(slot.launch.angleOfAttackDeg), degToRad(slot.launch.rollDeg));
    pose.positionWorldM = bridleWorld - pose.orientationWorld * body.bridlePointBodyM;
    if (pose.positionWorldM.y() - terrain.heightAt(pose.positionWorldM.x(), pose.positionWorldM.z()) < 0.5 * k.aero->chordM())
      return makeError(scenario.sourceFile, where + ".launch.elevation_deg",
                       "the kite would start inside the ground; expected a higher launch elevation or a longer line");

    auto handle = impl.physics->addKite(body, pose);
    if (!handle.ok()) return makeError(scenario.sourceFile, where + ".kite", handle.error().describe());
    k.handle = *handle;

    physics::LineDef line;
    line.lengthM = slot.lineLengthM;
    const int segments = def.stringSegments > 0 ? def.stringSegments : stringSegments(slot.lineLengthM);
    line.segmentLengthM = slot.lineLengthM / segments;
    line.diameterM = kiteDef.line.diameterM;
    line.massPerMeterKg = kiteDef.line.massPerMKg;
    line.dragCoefficient = kiteDef.line.dragCoefficient;
    line.maxLengthM = slot.lineLengthM + 30.0;
    if (!def.lineWear.empty()) {
      line.abrasiveness = def.lineWear[i].abrasiveness;
      line.cutStrengthNm = def.lineWear[i].cutStrengthNm;
    }
    auto string = impl.physics->attachString(k.handle, handWorld, line);
    if (!string.ok()) return makeError(scenario.sourceFile, where + ".line_length_m", string.error().describe());
    k.string = *string;
    k.ropes.push_back(k.string);

    for (std::size_t t = 0; t < kiteDef.tails.size(); ++t) {
      const aero::TailDef& src = kiteDef.tails[t];
      physics::TailDef tail;
      tail.lengthM = src.lengthM;
      tail.widthM = src.widthM;
      tail.massKg = src.massKg;
      tail.segments = static_cast<int>(src.segments);
      tail.crossFlowCd = src.crossFlowCd;
      tail.tangentialCf = src.tangentialCf;
      auto rope = impl.physics->addTail(k.handle, t, tail);
      if (!rope.ok()) return makeError(scenario.sourceFile, where + ".kite", rope.error().describe());
      k.ropes.push_back(*rope);
    }

    k.elementWorldM.resize(k.aero->elementCount());
    k.elementWindMps.resize(k.aero->elementCount());
    world->m_kiteSamples.emplace_back();
  }
  world->refreshSamples();
  return world;
}

void World::setHandInput(std::size_t kite, const Vec3& handFromFlyerM, double reelRateMps) {
  KiteRuntime& k = m_impl->kites.at(kite);
  k.liveInput = true;
  k.liveHandFromFlyerM = handFromFlyerM;
  k.liveReelRateMps = reelRateMps;
}

void World::clearHandInput(std::size_t kite) { m_impl->kites.at(kite).liveInput = false; }

Vec3 World::windAt(const Vec3& pointWorldM) const { return m_impl->windAt(pointWorldM); }

RunStatus World::step() {
  if (m_status != RunStatus::Ok) return m_status;
  Impl& impl = *m_impl;
  const ScenarioDef& scenario = m_def.scenario;
  const double dt = scenario.dtS;
  const double rho = m_def.airDensityKgM3;
  StageTimer stage{m_measureCosts, {}};
  stage.restart();

  // 1. Each flyer's hand from its input; the physics clamps the hand's speed.
  for (KiteRuntime& k : impl.kites) {
    const HandScript script = evaluateControls(*k.slot, m_timeS);
    const Vec3 handFromFlyer = k.liveInput ? k.liveHandFromFlyerM : script.handM;
    const double reelRate = k.liveInput ? k.liveReelRateMps : script.reelRateMps;
    impl.physics->setHandTarget(k.handle, m_flyerM + handFromFlyer);
    if (!(reelRate == k.appliedReelRateMps)) {
      impl.physics->reel(k.handle, reelRate);
      k.appliedReelRateMps = reelRate;
    }
  }
  stage.addTo(m_costs.otherS);

  // 2. The wind grid advances every wind_substeps steps (10 ms by default).
  stage.restart();
  if (m_steps % static_cast<std::uint64_t>(scenario.windSubsteps) == 0) {
    const double windDt = dt * scenario.windSubsteps;
    if (impl.grid) impl.grid->step(windDt);
    else impl.profile->step(windDt);
    ++m_costs.windSteps;
  }
  const bool windStepped = m_steps % static_cast<std::uint64_t>(scenario.windSubsteps) == 0;
  stage.addTo(m_costs.windS);

  // 3. Per kite: wind at every element, lift and drag, onto the rigid body.
  stage.restart();
  for (KiteRuntime& k : impl.kites) {
    const physics::KiteState body = impl.physics->kiteState(k.handle);
    const auto points = k.aero->elementPointsBody();
    for (std::size_t e = 0; e < points.size(); ++e)
      k.elementWorldM[e] = body.pose.positionWorldM + body.pose.orientationWorld * points[e];
    impl.sampleWind(k.elementWorldM, k.elementWindMps);
    aero::KiteAeroState state;
    state.cgPositionWorldM = body.pose.positionWorldM;
    state.orientationWorldFromBody = body.pose.orientationWorld;
    state.velocityWorldMps = body.velocityWorldMps;
    state.angularVelocityWorldRadps = body.angularVelocityWorldRadps;
    state.areaFactor = k.deflection->areaFactor();
    const aero::AeroLoads loads = k.aero->evaluate(state, k.elementWindMps, rho);
    if (!allFinite(loads.forceWorldN) || !allFinite(loads.momentAboutCgWorldNm)) {
      m_status = RunStatus::NaN;
      m_statusMessage = "aerodynamic load on " + m_def.kiteNames[static_cast<std::size_t>(&k - impl.kites.data())] +
                        " is not finite at t = " + std::to_string(m_timeS) + " s";
      return m_status;
    }
    impl.physics->applyKiteLoads(k.handle, loads.forceWorldN, loads.momentAboutCgWorldNm);
    k.lastLoads = loads;
    k.lastAeroState = state;
  }
  stage.addTo(m_costs.aeroS);

  // Drag (Eq. 2) on every string and tail link, from the wind at its own nodes.
  stage.restart();
  for (KiteRuntime& k : impl.kites) {
    k.ropeWindMps.resize(k.ropes.size());
    for (std::size_t r = 0; r < k.ropes.size(); ++r) {
      const physics::RopeHandle rope = k.ropes[r];
      const std::size_t n = impl.physics->ropeNodeCount(rope);
      std::vector<Vec3>& wind = k.ropeWindMps[r];
      if (windStepped || wind.size() != n) {  // a reel changes the node count
        k.nodeWorldM.resize(n);
        wind.resize(n);
        impl.physics->ropeNodePositions(rope, k.nodeWorldM);
        impl.sampleWind(k.nodeWorldM, wind);
      }
      impl.physics->applyRopeDrag(rope, wind);
    }
    // A cut kite's remaining line feels the air as its string did.
    if (k.freeLine.valid()) {
      const std::size_t n = impl.physics->ropeNodeCount(k.freeLine);
      if (windStepped || k.freeLineWindMps.size() != n) {
        k.nodeWorldM.resize(n);
        k.freeLineWindMps.resize(n);
        impl.physics->ropeNodePositions(k.freeLine, k.nodeWorldM);
        impl.sampleWind(k.nodeWorldM, k.freeLineWindMps);
      }
      impl.physics->applyRopeDrag(k.freeLine, k.freeLineWindMps);
    }
  }
  stage.addTo(m_costs.ropeDragS);

  // 4–6. Bullet's step; tensions read before the extension limit; the limit.
  stage.restart();
  physics::StepStatus physicsStatus;
  {
    physicsStatus = impl.physics->step(dt);
  }
  stage.addTo(m_costs.physicsS);

  ++m_steps;
  // Time is steps × dt, not a running sum, so it never drifts over long runs.
  m_timeS = static_cast<double>(m_steps) * dt;
  ++m_costs.steps;

  if (!physicsStatus.ok()) {
    m_status = physicsStatus.kind == physics::StepStatus::Kind::nonFinite ? RunStatus::NaN : RunStatus::Diverged;
    m_statusMessage = physicsStatus.message + " (t = " + std::to_string(m_timeS) + " s)";
    return m_status;
  }
  noteCuts();

  // 8. The frame bows under the line's pull at the kite (Eq. 6); the smaller area feeds the next step.
  stage.restart();
  refreshSamples(/*updateDeflection=*/true);
  stage.addTo(m_costs.otherS);
  return m_status;
}

void World::refreshSamples(bool updateDeflection) {
  Impl& impl = *m_impl;
  for (std::size_t i = 0; i < impl.kites.size(); ++i) {
    KiteRuntime& k = impl.kites[i];
    const physics::KiteState body = impl.physics->kiteState(k.handle);
    const physics::LineReading line = impl.physics->lineReading(k.handle);
    // Why: the tension is the line's whole pull, the sensor reading plus what the 1 %
    // extension limit carried this step. Past about 7 m/s the limit carries a growing
    // share; the sensor alone then saturates (it read 34 N at every wind from 8 to 12 m/s
    // while the equilibrium asks for 71 N at 10 m/s) and the HUD, the haptic device and
    // the frame's bow would all see a wind that stopped getting stronger.
    const double tensionAtKiteN = line.kiteForceTotalFilteredWorldN.norm();
    if (updateDeflection) k.deflection->update(tensionAtKiteN);
    KiteSample& s = m_kiteSamples[i];
    s.timeS = m_timeS;
    s.kitePositionM = body.pose.positionWorldM;
    s.handPositionM = line.handPositionWorldM;
    // At the hand neither the limit's estimate nor the sensor alone will do: the hand
    // end is driven, so the impulse that moves its light first node is mostly the hand's
    // own motion (hand sensor + limit read 118 N at 10 m/s against 67 N at the kite and
    // the equilibrium's 71 N), and the sensor alone saturates like the kite's. A light
    // line (≤ 0.2 N of weight on the shipped kites) passes on the pull it puts through
    // the kite, so the hand feels at least that; in a yank the hand's sensor reads the
    // snatch first and is the larger. Direction: the sensed line at the hand.
    const Vec3 handSensed = line.handForceFilteredWorldN;
    const double handSensedN = handSensed.norm();
    if (handSensedN > 1e-9) s.lineDirectionAtHand = handSensed / handSensedN;
    // Once the string is cut the kite's pull no longer reaches the hand: the hand holds
    // only its limp end, and its own sensor is the whole story.
    s.tensionAtHandN = k.freeLine.valid() ? handSensedN : std::max(handSensedN, tensionAtKiteN);
    s.tensionAtKiteN = tensionAtKiteN;
    s.maxStrain = impl.physics->strain().thisStep;
    s.lineOutM = line.lengthM;
    const double heightAboveGroundM =
        body.pose.positionWorldM.y() - m_def.terrain.heightAt(body.pose.positionWorldM.x(), body.pose.positionWorldM.z());
    if (body.grounded) k.grounded = true;
    else if (k.grounded && heightAboveGroundM > std::max(1.0, k.aero->chordM())) k.grounded = false;
    s.state = k.grounded ? KiteState::Grounded : KiteState::Flying;
    if (k.freeLine.valid()) s.state = KiteState::Cut;
    // Angle of attack of the airflow relative to the kite at its CG: asin(|Û·n|).
    s.windAtKiteMps = impl.windAt(body.pose.positionWorldM);
    const Vec3 relative = s.windAtKiteMps - body.velocityWorldMps;
    const Vec3 normal = body.pose.orientationWorld * Vec3::UnitZ();
    const double speed = relative.norm();
    s.angleOfAttackDeg = speed > 1e-9 ? radToDeg(std::asin(std::min(1.0, std::abs(relative.dot(normal)) / speed))) : 0.0;
  }
}

void World::noteCuts() {
  // A string the physics parted in this step: its kite's remaining line joins the drag.
  for (KiteRuntime& k : m_impl->kites) {
    if (k.freeLine.valid()) continue;
    k.freeLine = m_impl->physics->freeLineOf(k.handle);
    if (k.freeLine.valid()) k.cutAtS = m_timeS;
  }
}

KiteCombat World::combat(std::size_t kite) const {
  const KiteRuntime& k = m_impl->kites.at(kite);
  const physics::LineWear wear = m_impl->physics->lineWear(k.handle);
  KiteCombat c;
  c.cut = wear.cut;
  c.cutAtS = k.cutAtS;
  c.cutBy = wear.cut && wear.cutBy.valid() ? static_cast<int>(wear.cutBy.index) : -1;
  c.cutPointWorldM = wear.cutPointWorldM;
  c.lineWearFraction = wear.maxWearFraction;
  c.inGroundContact = m_impl->physics->kiteState(k.handle).inGroundContact;
  for (const physics::StringContact& contact : m_impl->physics->contacts()) {
    if (contact.kiteA.index != k.handle.index && (contact.withKiteBody || contact.kiteB.index != k.handle.index)) continue;
    ++c.contacts;
    c.contactForceN = std::max(c.contactForceN, contact.normalForceN);
  }
  return c;
}

bool World::stringsTouch(std::size_t a, std::size_t b) const {
  const std::uint32_t ia = m_impl->kites.at(a).handle.index, ib = m_impl->kites.at(b).handle.index;
  for (const physics::StringContact& c : m_impl->physics->contacts())
    if (!c.withKiteBody && ((c.kiteA.index == ia && c.kiteB.index == ib) || (c.kiteA.index == ib && c.kiteB.index == ia)))
      return true;
  return false;
}

bool World::stringContact(std::size_t a, std::size_t b, Vec3& pointWorldM, Vec3& normalTowardA) const {
  const std::uint32_t ia = m_impl->kites.at(a).handle.index, ib = m_impl->kites.at(b).handle.index;
  for (const physics::StringContact& c : m_impl->physics->contacts()) {
    if (c.withKiteBody) continue;
    if (c.kiteA.index == ia && c.kiteB.index == ib) {
      pointWorldM = c.pointWorldM;
      normalTowardA = c.normalWorld;
      return true;
    }
    if (c.kiteA.index == ib && c.kiteB.index == ia) {
      pointWorldM = c.pointWorldM;
      normalTowardA = -c.normalWorld;
      return true;
    }
  }
  return false;
}

Status World::cutString(std::size_t kite, double fractionFromHand) {
  if (kite >= m_impl->kites.size()) return makeError("", "cutString", "no such kite");
  TAKO_TRY(m_impl->physics->cutString(m_impl->kites[kite].handle, fractionFromHand));
  noteCuts();
  refreshSamples();
  return Status::success();
}

std::uint64_t World::stateHash() const {
  StateHash h;
  h.add(m_steps);
  h.add(m_timeS);
  if (m_impl->grid) m_impl->grid->hashInto(h);
  if (m_impl->profile) m_impl->profile->hashInto(h);
  m_impl->physics->hashInto(h);
  for (const KiteRuntime& k : m_impl->kites) h.add(k.deflection->tensionN());
  return h.value();
}

void World::snapshot(WorldSnapshot& out, const SnapshotOptions& options) const {
  const Impl& impl = *m_impl;
  out.timeS = m_timeS;
  out.steps = m_steps;
  out.stateHash = 0;
  out.flyerPositionM = m_flyerM;
  out.meanWindDirection = m_meanWindDir;
  out.kites.resize(impl.kites.size());
  const auto copyRope = [&](physics::RopeHandle rope, RopeView& view) {
    view.nodesWorldM.resize(impl.physics->ropeNodeCount(rope));
    impl.physics->ropeNodePositions(rope, view.nodesWorldM);
  };
  for (std::size_t i = 0; i < impl.kites.size(); ++i) {
    const KiteRuntime& k = impl.kites[i];
    KiteView& v = out.kites[i];
    const physics::KiteState body = impl.physics->kiteState(k.handle);
    const physics::LineReading line = impl.physics->lineReading(k.handle);
    const aero::KiteDef& def = m_def.kites[i];
    v.name = m_def.kiteNames[i];
    v.positionWorldM = body.pose.positionWorldM;
    v.orientationWorld = body.pose.orientationWorld;
    v.velocityWorldMps = body.velocityWorldMps;
    v.angularVelocityWorldRadps = body.angularVelocityWorldRadps;
    v.sample = m_kiteSamples[i];
    copyRope(k.string, v.string);
    v.string.widthM = def.line.diameterM;
    v.tails.resize(k.ropes.size() - 1);
    for (std::size_t t = 0; t + 1 < k.ropes.size(); ++t) {
      copyRope(k.ropes[t + 1], v.tails[t]);
      v.tails[t].widthM = def.tails[t].widthM;
    }
    // The sail: the deflection's flat grid plus its bow, both in the body frame.
    const int n = k.deflection->gridPoints();
    const auto bow = k.deflection->bowOffsetsBodyM();
    v.sailGridPoints = n;
    v.sailGridBodyM.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        const std::size_t index = static_cast<std::size_t>(ix + n * iy);
        v.sailGridBodyM[index] = k.deflection->gridPointFlatBodyM(ix, iy) + bow[index];
      }
    v.sailFlatMinBodyM = k.deflection->gridPointFlatBodyM(0, 0).head<2>();
    v.sailFlatMaxBodyM = k.deflection->gridPointFlatBodyM(n - 1, n - 1).head<2>();
    v.bridleBodyM = k.aero->bridleBodyM();
    v.areaFactor = k.deflection->areaFactor();
    v.bowCentreM = k.deflection->centreDeflectionM();
    v.aeroForceWorldN = k.lastLoads.forceWorldN;
    v.aeroMomentWorldNm = k.lastLoads.momentAboutCgWorldNm;
    v.gravityForceWorldN = Vec3(0.0, -m_def.gravityMps2 * k.aero->massProperties().massKg, 0.0);
    v.stringForceAtKiteWorldN = line.kiteForceTotalFilteredWorldN;
    const physics::LineWear wear = impl.physics->lineWear(k.handle);
    v.cut = wear.cut;
    v.lineWearFraction = wear.maxWearFraction;
    v.cutPointWorldM = wear.cutPointWorldM;
    v.stringWearFraction.resize(v.string.nodesWorldM.empty() ? 0 : v.string.nodesWorldM.size() - 1);
    impl.physics->lineWearFractions(k.handle, v.stringWearFraction);
    if (k.freeLine.valid()) {
      copyRope(k.freeLine, v.freeString);
    } else {
      v.freeString.nodesWorldM.clear();
    }
    v.freeString.widthM = def.line.diameterM;
    v.elements.clear();
    if (options.elements && m_steps > 0) {
      v.elements.resize(k.aero->elementCount());
      k.aero->evaluateWithDiagnostics(k.lastAeroState, k.elementWindMps, m_def.airDensityKgM3, v.elements);
    }
  }
  out.contacts.clear();
  for (const physics::StringContact& c : impl.physics->contacts())
    out.contacts.push_back(ContactView{static_cast<int>(c.kiteA.index), static_cast<int>(c.kiteB.index), c.withKiteBody,
                                       c.pointWorldM, c.normalForceN, c.slidingSpeedMps});
  out.wind.reset();
  if (options.wind && impl.grid) out.wind = impl.grid->snapshot();
}

}  // namespace tako::sim
