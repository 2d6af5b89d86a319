#include "tako/physics/PhysicsWorld.h"

#include "tako/core/Profile.h"
#include "tako/physics/ExtensionLimit.h"
#include "tako/physics/RopeDrag.h"
#include "tako/physics/StringContact.h"

#include "RopeSoftBodySolver.h"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace tako::physics {
namespace {

// Collision groups: kites collide with the terrain only. Sensors and ropes collide with
// nothing in Bullet (a rope must not collide with its own kite, STACK.md); the ropes'
// ground contact is handled here, against the same heightfield.
constexpr int kGroupTerrain = 1 << 6;
constexpr int kGroupKite = 1 << 7;
constexpr int kGroupSensor = 1 << 8;
constexpr int kGroupRope = 1 << 9;
constexpr int kTerrainUserIndex = -2;

constexpr double kSensorMassKg = 0.001;   // STACK.md: a 1 g sphere between rope and kite
constexpr double kSensorRadiusM = 0.01;
// A string's end node may sit at most this fraction of a segment from the hand or bridle
// it hangs on (docs/physics.md, "Ends").
constexpr double kMaxEndGapFraction = 0.5;
constexpr double kContactDistanceM = 0.005;  // a manifold point this close counts as touching
// How far beyond touching a string pair is kept as a candidate for the step's contact
// rounds (m): what the rest of the step may still move a node (≤ 5 cm at 1 kHz and 50 m/s).
constexpr double kContactPairMarginM = 0.02;
// Segments per chunk of the broad phase's coarse level: a 0.5 m segment's chunk is 4 m.
constexpr std::uint32_t kContactChunk = 4;
// Time constant of each of the two low-passes on the rate at which a string's material
// passes a contact, which gives the sliding speed for wear (s). A line pressed over
// another jitters along itself by about a centimetre a step (the contact and the links'
// solve push it back and forth at hundreds of hertz); two 30 ms poles take that down by
// 10⁻⁴ and keep a saw's strokes (~1 Hz, ≈ 4 % lost around each reversal).
constexpr double kContactSlideFilterS = 0.03;

btVector3 toBt(const Vec3& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}
Vec3 toVec(const btVector3& v) {
  return Vec3(static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z()));
}
btQuaternion toBt(const Quat& q) {
  return btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()), static_cast<btScalar>(q.z()),
                      static_cast<btScalar>(q.w()));
}
Quat toQuat(const btQuaternion& q) {
  return Quat(static_cast<double>(q.w()), static_cast<double>(q.x()), static_cast<double>(q.y()),
              static_cast<double>(q.z()));
}
Mat3 toMat(const btMatrix3x3& m) {
  Mat3 out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = static_cast<double>(m[r][c]);
  return out;
}

}  // namespace

struct Rope {
  btSoftBody* body = nullptr;
  bool isString = false;
  std::uint32_t kite = 0;
  std::vector<int> chain;          // Bullet node indices in chain order
  std::vector<double> restLengthsM;
  std::vector<int> parkedNodes;    // spare nodes for the reel (mass 0, unlinked)
  RopeDragParams drag;
  double massPerMeterKg = 0.0;
  double segmentLengthM = 0.0;
  double maxStrain = 0.01;
  double maxLengthM = 0.0;
  // Line a reel-in merge took in beyond the reel's command (the slack of a bent hand
  // pair, see updateReel), paid back over the following reel steps (m).
  double reelDebtM = 0.0;
  // Which ends are held: a whole string has both; after a cut, the flyer's piece keeps the
  // hand end and the kite's piece the kite end. A tail hangs from the kite at its front.
  bool handEnd = false;
  bool kiteEnd = false;
  // After a cut both pieces live in the one soft body (btSoftBody::cutLink): the body is
  // deleted with the piece that owns it, and relinking rebuilds both pieces' links.
  bool ownsBody = true;
  int sibling = -1;
  // Wear (docs/kenka.md): per segment (N m), how hard this line abrades others (–), how
  // much wear a segment takes before it parts (N m), and whether it still can.
  std::vector<double> wearNm;
  double abrasiveness = 0.0;
  double cutStrengthNm = 1.0;
  bool cuttable = false;
  Vec3 contactForceWorldN = Vec3::Zero();  // sum of this step's contact forces on it

  // Work arrays so that a step allocates nothing.
  std::vector<Vec3> positions, velocities, before, forces;
  std::vector<double> inverseMasses;
  ChainProjectionScratch scratch;
};

struct Kite {
  KiteBodyDef def;
  btRigidBody* body = nullptr;
  btCollisionShape* boxShape = nullptr;
  btCollisionShape* compoundShape = nullptr;
  Mat3 principalToBody = Mat3::Identity();  // kite body axes = principalToBody · Bullet body axes
  bool held = false;
  // String and its sensors (STACK.md "A kite that flies").
  int stringRope = -1;
  int freeRope = -1;  // after a cut: the piece still tied to the kite
  LineWear wear;
  // The body frame (kite axes) at the start of the step, for contacts crossed within it.
  Vec3 startOriginWorldM = Vec3::Zero();
  Mat3 startRotation = Mat3::Identity();
  std::vector<RopeHandle> tails;
  btRigidBody* kiteSensor = nullptr;
  btRigidBody* handSensor = nullptr;
  btPoint2PointConstraint* kiteJoint = nullptr;
  btPoint2PointConstraint* handJoint = nullptr;
  btJointFeedback kiteFeedback;
  btJointFeedback handFeedback;
  Vec3 handPositionWorldM = Vec3::Zero();
  Vec3 handTargetWorldM = Vec3::Zero();
  double reelRateMps = 0.0;
  LineReading reading;
  bool readingPrimed = false;
  bool totalsPrimed = false;
  // Ground state.
  bool inContact = false;
  bool onGroundPastEdge = false;  // held up on the ground past the terrain grid's edge this step
  bool grounded = false;
  double groundedTimerS = 0.0;
};

struct PhysicsWorld::Impl {
  PhysicsWorldDef def;
  Heightfield terrain;
  std::vector<float> terrainHeights;
  double terrainMaxM = 0.0;  // highest sample (m): rope nodes above it skip the ground test
  btSoftBodyRigidBodyCollisionConfiguration* collisionConfig = nullptr;
  btCollisionDispatcher* dispatcher = nullptr;
  btDbvtBroadphase* broadphase = nullptr;
  btSequentialImpulseConstraintSolver* solver = nullptr;
  RopeSoftBodySolver* softSolver = nullptr;
  btSoftRigidDynamicsWorld* world = nullptr;
  btHeightfieldTerrainShape* terrainShape = nullptr;
  btRigidBody* terrainBody = nullptr;
  btSphereShape* sensorShape = nullptr;
  std::vector<std::unique_ptr<Kite>> kites;
  std::vector<std::unique_ptr<Rope>> ropes;
  StrainReport strain;
  std::uint64_t steps = 0;
  std::string rejectedInput;  // the first input refused since the last step, reported by step()
  // Contact: this step's contacts, every cut so far, and the broad phase's work arrays.
  std::vector<StringContact> contacts;
  std::vector<CutEvent> cuts;
  SegmentGrid grid;
  std::vector<BroadPhaseBox> boxes;
  std::vector<std::uint32_t> boxRope, boxSegment;  // per box: rope and segment, or kite (rope = UINT32_MAX)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<double> pairLambda;  // per pair: the normal impulse of this step's rounds so far (kg m)
  std::vector<const btSoftBody*> contactBodies;  // the soft bodies of this step's string pairs, sorted
  bool pairsFound = false;         // this step's pairs were found before the step
  std::vector<Vec3> nodeLo, nodeHi;  // per string node: its box over the step (m, world)
  std::vector<BroadPhaseBox> chunkBoxes;  // a few segments of a string, or a kite
  std::vector<std::uint32_t> chunkRope, chunkSegment, chunkNode;  // per chunk: rope (or UINT32_MAX), first segment (or kite), first node
  std::vector<unsigned char> chunkNear;
  SegmentGrid chunkGrid;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chunkPairs;
  // Per pair of strings in contact: where the contact is along each (m from the kite
  // end) and the filtered rates at which that changes (m/s), for the sliding speed.
  struct SlideTrack {
    std::uint32_t ropeA = 0, ropeB = 0;
    double arcA = 0.0, arcB = 0.0;
    double rateA1 = 0.0, rateB1 = 0.0, rateA = 0.0, rateB = 0.0;
    std::uint64_t step = 0;
  };
  std::vector<SlideTrack> slideTracks;
  double slideSpeed(std::uint32_t ropeA, std::uint32_t segA, double s, const Vec3& uA, std::uint32_t ropeB,
                    std::uint32_t segB, double t, const Vec3& uB, const Vec3& normal, double dtS);
  // The hook that runs contact rounds inside the rope solve.
  struct RoundHook final : PositionRoundHook {
    Impl* impl = nullptr;
    bool active() const override { return impl->pairsFound && !impl->contactBodies.empty(); }
    bool involves(const btSoftBody& body) const override {
      return std::binary_search(impl->contactBodies.begin(), impl->contactBodies.end(), &body);
    }
    void afterRound(int /*round*/, int /*rounds*/) override { impl->contactRound(); }
  } roundHook;
  struct PendingCut {
    std::uint32_t rope;
    std::uint32_t segment;
    double at;
    KiteHandle by;
  };
  std::vector<PendingCut> pendingCuts;

  void reject(std::string message) {
    if (rejectedInput.empty()) rejectedInput = std::move(message);
  }

  ~Impl();
  Kite* kite(KiteHandle h) const { return h.index < kites.size() ? kites[h.index].get() : nullptr; }
  Rope* rope(RopeHandle h) const { return h.index < ropes.size() ? ropes[h.index].get() : nullptr; }

  btRigidBody* makeSensor(const Vec3& positionWorldM);
  Rope* makeRope(const std::vector<Vec3>& nodePositions, const std::vector<double>& restLengthsM, int capacity);
  void setNodeMasses(Rope& rope, std::size_t chainIndex);
  void relink(Rope& rope);
  void updateReel(Kite& kite, double dtS);
  void holdStringEnds(Rope& rope, double dtS);
  // The point, raised to handGroundClearanceM above the terrain where it is lower (m, world).
  Vec3 aboveGround(const Vec3& pointWorldM) const;
  void readTension(Kite& kite, double dtS);
  void filterTotals(Kite& kite, double dtS);
  void groundRope(Rope& rope);
  void groundKitePastTheEdge(Kite& kite);
  void limitExtension(Rope& rope, double dtS);
  void detectGround(double dtS);
  bool contactThisStep() const;
  void findContactPairs(double dtS);
  void contactRound();
  void resolveContacts(double dtS);
  // One pair's contact. dtS = 0: a round inside the rope solve (positions only; the
  // impulse is added to lambdaKgM); dtS > 0: the step's last pass, with the step's
  // whole impulse for friction and wear.
  void stringStringContact(std::uint32_t ropeA, std::uint32_t segA, std::uint32_t ropeB, std::uint32_t segB, double dtS,
                           double& lambdaKgM);
  void kiteStringContact(std::uint32_t kite, std::uint32_t rope, std::uint32_t segment, double dtS);
  void cutRope(std::uint32_t rope, std::uint32_t segment, double at, KiteHandle by);
  double nodeInverseMass(const Rope& rope, std::size_t chainIndex) const;
  Mat3 kiteRotation(const Kite& kite) const;
  StepStatus check() const;
  Vec3 bridleWorld(const Kite& kite) const;
};

PhysicsWorld::Impl::~Impl() {
  if (!world) return;
  for (auto& k : kites) {
    if (k->kiteJoint) world->removeConstraint(k->kiteJoint);
    if (k->handJoint) world->removeConstraint(k->handJoint);
    delete k->kiteJoint;
    delete k->handJoint;
  }
  for (auto& r : ropes) {
    if (!r->ownsBody) continue;
    world->removeSoftBody(r->body);
    delete r->body;
  }
  for (auto& k : kites) {
    for (btRigidBody* b : {k->body, k->kiteSensor, k->handSensor}) {
      if (!b) continue;
      world->removeRigidBody(b);
      delete b;
    }
    delete k->compoundShape;
    delete k->boxShape;
  }
  if (terrainBody) {
    world->removeRigidBody(terrainBody);
    delete terrainBody;
  }
  delete terrainShape;
  delete sensorShape;
  delete world;
  delete softSolver;
  delete solver;
  delete broadphase;
  delete dispatcher;
  delete collisionConfig;
}

Result<std::unique_ptr<PhysicsWorld>> PhysicsWorld::create(const PhysicsWorldDef& def, const Heightfield& terrain) {
  TAKO_TRY(validate(def));
  auto impl = std::make_unique<Impl>();
  impl->def = def;
  impl->terrain = terrain;
  impl->collisionConfig = new btSoftBodyRigidBodyCollisionConfiguration();
  impl->dispatcher = new btCollisionDispatcher(impl->collisionConfig);
  impl->broadphase = new btDbvtBroadphase();
  impl->solver = new btSequentialImpulseConstraintSolver();
  // The ropes' own soft-body solver: Bullet's integration and constraint solve without the
  // collision-tree and face work that ropes with collisions off never use (RopeSoftBodySolver.h).
  impl->softSolver = new RopeSoftBodySolver();
  impl->roundHook.impl = impl.get();
  impl->softSolver->setPositionRoundHook(&impl->roundHook);
  impl->world = new btSoftRigidDynamicsWorld(impl->dispatcher, impl->broadphase, impl->solver, impl->collisionConfig,
                                             impl->softSolver);
  // Soft bodies take gravity from the world info, not from setGravity: set both (STACK.md).
  impl->world->setGravity(toBt(def.gravityWorldMps2));
  btSoftBodyWorldInfo& info = impl->world->getWorldInfo();
  info.m_gravity = toBt(def.gravityWorldMps2);
  info.air_density = static_cast<btScalar>(def.airDensityKgM3);
  info.water_density = 0;
  info.m_sparsesdf.Initialize();
  impl->sensorShape = new btSphereShape(static_cast<btScalar>(kSensorRadiusM));

  if (!terrain.empty()) {
    // Bullet reads the heights in place: keep a float copy for the world's lifetime.
    impl->terrainHeights.reserve(terrain.heightsM().size());
    for (double h : terrain.heightsM()) impl->terrainHeights.push_back(static_cast<float>(h));
    const double minH = terrain.minHeightM(), maxH = terrain.maxHeightM();
    impl->terrainMaxM = maxH;
    impl->terrainShape = new btHeightfieldTerrainShape(
        static_cast<int>(terrain.countX()), static_cast<int>(terrain.countZ()), impl->terrainHeights.data(),
        static_cast<btScalar>(minH), static_cast<btScalar>(maxH), 1, false);
    impl->terrainShape->setLocalScaling(btVector3(static_cast<btScalar>(terrain.spacingM()), 1,
                                                  static_cast<btScalar>(terrain.spacingM())));
    // Bullet centres the grid on the body's origin, halfway between the lowest and highest sample.
    btTransform t;
    t.setIdentity();
    t.setOrigin(toBt(Vec3(terrain.originXM() + 0.5 * terrain.sizeXM(), 0.5 * (minH + maxH),
                          terrain.originZM() + 0.5 * terrain.sizeZM())));
    btRigidBody::btRigidBodyConstructionInfo ci(0, nullptr, impl->terrainShape);
    ci.m_startWorldTransform = t;
    ci.m_friction = static_cast<btScalar>(def.groundFriction);
    impl->terrainBody = new btRigidBody(ci);
    impl->terrainBody->setUserIndex(kTerrainUserIndex);
    impl->world->addRigidBody(impl->terrainBody, kGroupTerrain, kGroupKite);
  }
  return std::unique_ptr<PhysicsWorld>(new PhysicsWorld(std::move(impl)));
}

PhysicsWorld::PhysicsWorld(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
PhysicsWorld::~PhysicsWorld() = default;

Result<KiteHandle> PhysicsWorld::addKite(const KiteBodyDef& def, const Pose& pose, const Vec3& velocityWorldMps) {
  TAKO_TRY(validate(def));
  if (!pose.positionWorldM.allFinite() || !pose.orientationWorld.coeffs().allFinite() || !velocityWorldMps.allFinite())
    return makeError("", "addKite", "expected a finite pose and velocity");
  auto kite = std::make_unique<Kite>();
  kite->def = def;
  // Bullet wants a diagonal inertia in the body's own frame: use the principal axes of
  // the given tensor, and remember how they sit in the kite's body frame.
  Vec3 principalInertia = def.inertiaBodyKgM2.diagonal();
  const Mat3& inertia = def.inertiaBodyKgM2;
  const double offDiagonal = std::abs(inertia(0, 1)) + std::abs(inertia(0, 2)) + std::abs(inertia(1, 2));
  if (offDiagonal > 1e-12 * inertia.trace()) {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
    kite->principalToBody = eig.eigenvectors();
    if (kite->principalToBody.determinant() < 0.0) kite->principalToBody.col(2) *= -1.0;
    principalInertia = eig.eigenvalues();
  }
  kite->boxShape = new btBoxShape(toBt(def.collisionHalfExtentsM));
  btCollisionShape* shape = kite->boxShape;
  if (!kite->principalToBody.isIdentity()) {
    // The box is laid out in kite axes; the body's frame is the principal one.
    auto* compound = new btCompoundShape();
    btTransform child;
    child.setIdentity();
    child.setRotation(toBt(Quat(Mat3(kite->principalToBody.transpose()))));
    compound->addChildShape(child, kite->boxShape);
    kite->compoundShape = compound;
    shape = compound;
  }
  btTransform t;
  t.setIdentity();
  t.setOrigin(toBt(pose.positionWorldM));
  t.setRotation(toBt(Quat(pose.orientationWorld.normalized().toRotationMatrix() * kite->principalToBody)));
  btRigidBody::btRigidBodyConstructionInfo ci(static_cast<btScalar>(def.massKg), nullptr, shape, toBt(principalInertia));
  ci.m_startWorldTransform = t;
  ci.m_friction = static_cast<btScalar>(m_impl->def.groundFriction);
  kite->body = new btRigidBody(ci);
  kite->body->setActivationState(DISABLE_DEACTIVATION);
  kite->body->setLinearVelocity(toBt(velocityWorldMps));
  kite->body->setUserIndex(static_cast<int>(m_impl->kites.size()));
  // Kites collide with the terrain and, for kenka-dako, with each other.
  m_impl->world->addRigidBody(kite->body, kGroupKite, kGroupTerrain | (m_impl->def.kiteCollisions ? kGroupKite : 0));
  m_impl->kites.push_back(std::move(kite));
  return KiteHandle{static_cast<std::uint32_t>(m_impl->kites.size() - 1)};
}

btRigidBody* PhysicsWorld::Impl::makeSensor(const Vec3& positionWorldM) {
  btVector3 inertia;
  sensorShape->calculateLocalInertia(static_cast<btScalar>(kSensorMassKg), inertia);
  btRigidBody::btRigidBodyConstructionInfo ci(static_cast<btScalar>(kSensorMassKg), nullptr, sensorShape, inertia);
  ci.m_startWorldTransform.setIdentity();
  ci.m_startWorldTransform.setOrigin(toBt(positionWorldM));
  auto* sensor = new btRigidBody(ci);
  // The sensor must not weigh on the reading: no gravity (set before it enters the world).
  sensor->setFlags(sensor->getFlags() | BT_DISABLE_WORLD_GRAVITY);
  sensor->setGravity(btVector3(0, 0, 0));
  sensor->setActivationState(DISABLE_DEACTIVATION);
  world->addRigidBody(sensor, kGroupSensor, 0);
  return sensor;
}

Rope* PhysicsWorld::Impl::makeRope(const std::vector<Vec3>& nodePositions, const std::vector<double>& restLengthsM,
                                   int capacity) {
  // All nodes the rope may ever need are made now: Bullet keeps pointers to its nodes, so
  // the node array must never grow. Spare nodes are parked (mass 0, unlinked) at the first node.
  std::vector<btVector3> x(static_cast<std::size_t>(capacity), toBt(nodePositions.front()));
  std::vector<btScalar> m(static_cast<std::size_t>(capacity), 0);
  for (std::size_t i = 0; i < nodePositions.size(); ++i) x[i] = toBt(nodePositions[i]);
  auto rope = std::make_unique<Rope>();
  rope->body = new btSoftBody(&world->getWorldInfo(), capacity, x.data(), m.data());
  for (std::size_t i = 0; i < nodePositions.size(); ++i) rope->chain.push_back(static_cast<int>(i));
  for (int i = capacity - 1; i >= static_cast<int>(nodePositions.size()); --i) rope->parkedNodes.push_back(i);
  rope->restLengthsM = restLengthsM;
  btSoftBody* sb = rope->body;
  sb->m_cfg.piterations = def.ropeIterations;
  sb->m_cfg.kDP = static_cast<btScalar>(def.ropeVelocityDamping);
  sb->m_cfg.collisions = 0;
  sb->m_materials[0]->m_kLST = 1;
  sb->setActivationState(DISABLE_DEACTIVATION);
  assert(RopeSoftBodySolver::supports(*sb));
  world->addSoftBody(sb, kGroupRope, 0);
  ropes.push_back(std::move(rope));
  return ropes.back().get();
}

void PhysicsWorld::Impl::setNodeMasses(Rope& rope, std::size_t chainIndex) {
  // A node carries half of each adjacent segment (lumped masses, §3.4).
  const std::size_t n = rope.chain.size();
  double lengthM = 0.0;
  if (chainIndex > 0) lengthM += 0.5 * rope.restLengthsM[chainIndex - 1];
  if (chainIndex + 1 < n) lengthM += 0.5 * rope.restLengthsM[chainIndex];
  rope.body->setMass(rope.chain[chainIndex], static_cast<btScalar>(lengthM * rope.massPerMeterKg));
}

void PhysicsWorld::Impl::relink(Rope& rope) {
  btSoftBody* sb = rope.body;
  sb->m_links.resize(0);
  // A cut string's two pieces share the body: both are linked, the flyer's piece first.
  Rope* pieces[2] = {&rope, rope.sibling >= 0 ? ropes[static_cast<std::size_t>(rope.sibling)].get() : nullptr};
  if (pieces[1] && pieces[1]->handEnd) std::swap(pieces[0], pieces[1]);
  for (Rope* piece : pieces) {
    if (!piece) continue;
    for (std::size_t j = 0; j + 1 < piece->chain.size(); ++j) {
      sb->appendLink(piece->chain[j], piece->chain[j + 1]);
      btSoftBody::Link& link = sb->m_links[sb->m_links.size() - 1];
      link.m_rl = static_cast<btScalar>(piece->restLengthsM[j]);
      link.m_c1 = link.m_rl * link.m_rl;
    }
  }
  // Bullet's own constant update would reset the rest lengths to the current
  // (stretched) lengths: do only the mass-dependent part here, and keep it off.
  sb->m_bUpdateRtCst = false;
  sb->updateLinkConstants();
}

Vec3 PhysicsWorld::Impl::bridleWorld(const Kite& kite) const {
  const btTransform& t = kite.body->getWorldTransform();
  return toVec(t * toBt(kite.principalToBody.transpose() * kite.def.bridlePointBodyM));
}

Result<RopeHandle> PhysicsWorld::attachString(KiteHandle kiteHandle, const Vec3& handPositionWorldM, const LineDef& def) {
  Kite* kite = m_impl->kite(kiteHandle);
  if (!kite) return makeError("", "attachString", "no such kite");
  if (kite->stringRope >= 0) return makeError("", "attachString", "the kite already has a string");
  TAKO_TRY(validate(def));
  if (!handPositionWorldM.allFinite()) return makeError("", "attachString", "expected a finite hand position");
  const Vec3 bridle = m_impl->bridleWorld(*kite);
  const double distanceM = (bridle - handPositionWorldM).norm();
  if (distanceM > def.lengthM * (1.0 + def.maxStrain))
    return makeError("", "LineDef.lengthM", "the kite's bridle is farther from the hand than the line is long");

  // Equal segments near the requested length, laid straight from the hand to the bridle.
  const int segments = std::max(2, static_cast<int>(std::lround(def.lengthM / def.segmentLengthM)));
  const double restM = def.lengthM / segments;
  std::vector<Vec3> nodes;
  for (int i = 0; i <= segments; ++i)
    nodes.push_back(handPositionWorldM + (bridle - handPositionWorldM) * (static_cast<double>(i) / segments));
  // Enough nodes for the longest line the reel can pay out: every segment but the hand's
  // is at least min(restM, segmentLengthM) long.
  const int capacity = static_cast<int>(std::ceil(def.maxLengthM / std::min(restM, def.segmentLengthM))) + 2;
  Rope* rope = m_impl->makeRope(nodes, std::vector<double>(static_cast<std::size_t>(segments), restM),
                                std::max(capacity, segments + 1));
  rope->isString = true;
  rope->handEnd = true;
  rope->kiteEnd = true;
  rope->abrasiveness = def.abrasiveness;
  rope->cutStrengthNm = def.cutStrengthNm;
  rope->cuttable = true;
  rope->wearNm.assign(static_cast<std::size_t>(segments), 0.0);
  rope->kite = kiteHandle.index;
  rope->massPerMeterKg = def.massPerMeterKg;
  rope->segmentLengthM = def.segmentLengthM;
  rope->maxStrain = def.maxStrain;
  rope->maxLengthM = def.maxLengthM;
  rope->drag = RopeDragParams{m_impl->def.airDensityKgM3, def.diameterM, def.dragCoefficient, 0.0};
  for (std::size_t i = 0; i < rope->chain.size(); ++i) m_impl->setNodeMasses(*rope, i);
  m_impl->relink(*rope);

  // Tension sensors at both ends (STACK.md): 1 g spheres without gravity, joined by
  // point-to-point constraints whose joint feedback is the force through them.
  btDynamicsWorld* world = m_impl->world;
  kite->kiteSensor = m_impl->makeSensor(bridle);
  kite->handSensor = m_impl->makeSensor(handPositionWorldM);
  kite->kiteJoint = new btPoint2PointConstraint(*kite->body, *kite->kiteSensor,
                                                toBt(kite->principalToBody.transpose() * kite->def.bridlePointBodyM),
                                                btVector3(0, 0, 0));
  kite->handJoint = new btPoint2PointConstraint(*kite->handSensor, btVector3(0, 0, 0));
  kite->kiteJoint->setJointFeedback(&kite->kiteFeedback);
  kite->handJoint->setJointFeedback(&kite->handFeedback);
  kite->kiteJoint->enableFeedback(true);
  kite->handJoint->enableFeedback(true);
  world->addConstraint(kite->kiteJoint, true);
  world->addConstraint(kite->handJoint, true);
  rope->body->appendAnchor(rope->chain.back(), kite->kiteSensor, btVector3(0, 0, 0), true, 1);
  rope->body->appendAnchor(rope->chain.front(), kite->handSensor, btVector3(0, 0, 0), true, 1);

  kite->handPositionWorldM = handPositionWorldM;
  kite->handTargetWorldM = handPositionWorldM;
  kite->stringRope = static_cast<int>(m_impl->ropes.size() - 1);
  kite->reading.handPositionWorldM = handPositionWorldM;
  kite->reading.lengthM = def.lengthM;
  kite->reading.segments = segments;
  return RopeHandle{static_cast<std::uint32_t>(kite->stringRope)};
}

Result<RopeHandle> PhysicsWorld::addTail(KiteHandle kiteHandle, std::size_t attachIndex, const TailDef& def) {
  Kite* kite = m_impl->kite(kiteHandle);
  if (!kite) return makeError("", "addTail", "no such kite");
  if (attachIndex >= kite->def.tailPointsBodyM.size())
    return makeError("", "addTail", "the kite has no tail point with that index");
  TAKO_TRY(validate(def));
  const Vec3 localPivot = kite->principalToBody.transpose() * kite->def.tailPointsBodyM[attachIndex];
  const Vec3 top = toVec(kite->body->getWorldTransform() * toBt(localPivot));
  // Hung straight down from its tail point, at rest length.
  const double restM = def.lengthM / def.segments;
  std::vector<Vec3> nodes;
  for (int i = 0; i <= def.segments; ++i) nodes.push_back(top - worldUp() * (restM * i));
  Rope* rope = m_impl->makeRope(nodes, std::vector<double>(static_cast<std::size_t>(def.segments), restM),
                                def.segments + 1);
  rope->isString = false;
  rope->body->m_cfg.piterations = m_impl->def.tailIterations;
  rope->kite = kiteHandle.index;
  rope->massPerMeterKg = def.massKg / def.lengthM;
  rope->segmentLengthM = restM;
  rope->maxStrain = def.maxStrain;
  rope->maxLengthM = def.lengthM;
  rope->drag = RopeDragParams{m_impl->def.airDensityKgM3, def.widthM, def.crossFlowCd, def.tangentialCf};
  for (std::size_t i = 0; i < rope->chain.size(); ++i) m_impl->setNodeMasses(*rope, i);
  m_impl->relink(*rope);
  rope->body->appendAnchor(rope->chain.front(), kite->body, toBt(localPivot), true, 1);
  const RopeHandle handle{static_cast<std::uint32_t>(m_impl->ropes.size() - 1)};
  kite->tails.push_back(handle);
  return handle;
}

void PhysicsWorld::setHandTarget(KiteHandle kite, const Vec3& positionWorldM) {
  Kite* k = m_impl->kite(kite);
  if (!k) return;
  if (!positionWorldM.allFinite()) {
    m_impl->reject("setHandTarget: kite[" + std::to_string(kite.index) + "]: target is not finite");
    return;
  }
  k->handTargetWorldM = positionWorldM;
}

void PhysicsWorld::reel(KiteHandle kite, double rateMps) {
  Kite* k = m_impl->kite(kite);
  if (!k) return;
  if (!std::isfinite(rateMps)) {
    m_impl->reject("reel: kite[" + std::to_string(kite.index) + "]: rate is not finite");
    return;
  }
  k->reelRateMps = rateMps;
}

void PhysicsWorld::setKiteHeld(KiteHandle kite, bool held) {
  Kite* k = m_impl->kite(kite);
  if (!k) return;
  k->held = held;
  // A zero motion factor makes the body immovable to the solver while it stays dynamic.
  const btScalar factor = held ? 0 : 1;
  k->body->setLinearFactor(btVector3(factor, factor, factor));
  k->body->setAngularFactor(factor);
  if (held) {
    k->body->setLinearVelocity(btVector3(0, 0, 0));
    k->body->setAngularVelocity(btVector3(0, 0, 0));
  }
}

RopeHandle PhysicsWorld::stringOf(KiteHandle kite) const {
  const Kite* k = m_impl->kite(kite);
  return (k && k->stringRope >= 0) ? RopeHandle{static_cast<std::uint32_t>(k->stringRope)} : RopeHandle{};
}

std::span<const RopeHandle> PhysicsWorld::tailsOf(KiteHandle kite) const {
  const Kite* k = m_impl->kite(kite);
  return k ? std::span<const RopeHandle>(k->tails) : std::span<const RopeHandle>();
}

std::size_t PhysicsWorld::ropeNodeCount(RopeHandle rope) const {
  const Rope* r = m_impl->rope(rope);
  return r ? r->chain.size() : 0;
}

void PhysicsWorld::ropeNodePositions(RopeHandle rope, std::span<Vec3> out) const {
  const Rope* r = m_impl->rope(rope);
  if (!r) return;
  assert(out.size() == r->chain.size());
  for (std::size_t i = 0; i < r->chain.size() && i < out.size(); ++i)
    out[i] = toVec(r->body->m_nodes[r->chain[i]].m_x);
}

void PhysicsWorld::ropeNodeVelocities(RopeHandle rope, std::span<Vec3> out) const {
  const Rope* r = m_impl->rope(rope);
  if (!r) return;
  assert(out.size() == r->chain.size());
  for (std::size_t i = 0; i < r->chain.size() && i < out.size(); ++i)
    out[i] = toVec(r->body->m_nodes[r->chain[i]].m_v);
}

void PhysicsWorld::ropeRestLengths(RopeHandle rope, std::span<double> out) const {
  const Rope* r = m_impl->rope(rope);
  if (!r) return;
  assert(out.size() == r->restLengthsM.size());
  std::copy_n(r->restLengthsM.begin(), std::min(out.size(), r->restLengthsM.size()), out.begin());
}

void PhysicsWorld::applyKiteLoads(KiteHandle kite, const Vec3& forceWorldN, const Vec3& momentWorldNm) {
  Kite* k = m_impl->kite(kite);
  if (!k) return;
  // A non-finite load is not applied; the next step reports it instead of running on.
  if (!forceWorldN.allFinite() || !momentWorldNm.allFinite()) {
    m_impl->reject("applyKiteLoads: kite[" + std::to_string(kite.index) + "]: force or moment is not finite");
    return;
  }
  // Rigid-body forces are cleared once per stepSimulation call, so they hold for the one step.
  k->body->applyCentralForce(toBt(forceWorldN));
  k->body->applyTorque(toBt(momentWorldNm));
}

void PhysicsWorld::applyRopeDrag(RopeHandle rope, std::span<const Vec3> windWorldMps) {
  Rope* r = m_impl->rope(rope);
  if (!r) return;
  assert(windWorldMps.size() == r->chain.size());
  if (windWorldMps.size() != r->chain.size()) {
    m_impl->reject("applyRopeDrag: rope[" + std::to_string(rope.index) + "]: wind has " +
                   std::to_string(windWorldMps.size()) + " entries for " + std::to_string(r->chain.size()) + " nodes");
    return;
  }
  const std::size_t n = r->chain.size();
  r->positions.resize(n);
  r->velocities.resize(n);
  r->forces.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const btSoftBody::Node& node = r->body->m_nodes[r->chain[i]];
    r->positions[i] = toVec(node.m_x);
    r->velocities[i] = toVec(node.m_v);
  }
  ropeDragForces(r->positions, r->velocities, windWorldMps, r->drag, r->forces);
  // Node forces are cleared inside every Bullet substep; with one substep per step
  // (stepSimulation(dt, 0, dt)) they act for exactly this step (STACK.md). A non-finite
  // sum means a non-finite input somewhere: refuse the whole rope's drag then.
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += r->forces[i].x() + r->forces[i].y() + r->forces[i].z();
  if (!std::isfinite(sum)) {
    m_impl->reject("applyRopeDrag: rope[" + std::to_string(rope.index) + "]: wind or drag is not finite");
    return;
  }
  for (std::size_t i = 0; i < n; ++i) r->body->addForce(toBt(r->forces[i]), r->chain[i]);
}

Vec3 PhysicsWorld::Impl::aboveGround(const Vec3& pointWorldM) const {
  if (terrain.empty()) return pointWorldM;
  const double lowestM = terrain.heightAt(pointWorldM.x(), pointWorldM.z()) + def.handGroundClearanceM;
  return pointWorldM.y() >= lowestM ? pointWorldM : Vec3(pointWorldM.x(), lowestM, pointWorldM.z());
}

void PhysicsWorld::Impl::updateReel(Kite& kite, double dtS) {
  if (kite.stringRope < 0 || kite.reelRateMps == 0.0) return;
  Rope& rope = *ropes[static_cast<std::size_t>(kite.stringRope)];
  double totalM = 0.0;
  for (double l : rope.restLengthsM) totalM += l;
  double deltaM = kite.reelRateMps * dtS;
  // What a merge took in beyond the command is paid back at up to half the reel's step:
  // reeling in runs slower, paying out faster, until the line is what was commanded.
  const double repayM = std::min(rope.reelDebtM, 0.5 * std::abs(deltaM));
  deltaM += repayM;
  rope.reelDebtM -= repayM;
  // Pay out up to the reel's capacity; reel in down to two half segments. At either limit
  // the line is what the limit says, and nothing is owed.
  if (deltaM > 0.0 && deltaM >= rope.maxLengthM - totalM) {
    deltaM = rope.maxLengthM - totalM;
    rope.reelDebtM = 0.0;
  }
  const double minFirstM = 0.5 * rope.segmentLengthM;
  if (deltaM < 0.0 && rope.chain.size() <= 3 && deltaM <= minFirstM - rope.restLengthsM[0]) {
    deltaM = std::max(deltaM, minFirstM - rope.restLengthsM[0]);
    rope.reelDebtM = 0.0;
  }
  if (deltaM == 0.0) return;
  rope.restLengthsM[0] += deltaM;
  btSoftBody* sb = rope.body;
  bool topologyChanged = false;
  if (rope.restLengthsM[0] > 1.5 * rope.segmentLengthM && !rope.parkedNodes.empty()) {
    // Split the hand segment: a new node one rest length before the old second node.
    const int newNode = rope.parkedNodes.back();
    rope.parkedNodes.pop_back();
    const double firstM = rope.restLengthsM[0] - rope.segmentLengthM;
    const double t = firstM / rope.restLengthsM[0];
    btSoftBody::Node& hand = sb->m_nodes[rope.chain[0]];
    btSoftBody::Node& next = sb->m_nodes[rope.chain[1]];
    btSoftBody::Node& added = sb->m_nodes[newNode];
    const btScalar tb = static_cast<btScalar>(t);
    added.m_x = hand.m_x + (next.m_x - hand.m_x) * tb;
    added.m_q = added.m_x;
    added.m_v = hand.m_v + (next.m_v - hand.m_v) * tb;
    added.m_f = btVector3(0, 0, 0);
    // Insert at index 1 (push and rotate: GCC 12 misreports vector::insert as a null dereference).
    rope.chain.push_back(newNode);
    std::rotate(rope.chain.begin() + 1, rope.chain.end() - 1, rope.chain.end());
    rope.restLengthsM[0] = firstM;
    rope.restLengthsM.push_back(rope.segmentLengthM);
    std::rotate(rope.restLengthsM.begin() + 1, rope.restLengthsM.end() - 1, rope.restLengthsM.end());
    // Both halves of the split segment are the same worn line.
    if (!rope.wearNm.empty()) {
      rope.wearNm.push_back(rope.wearNm[0]);
      std::rotate(rope.wearNm.begin() + 1, rope.wearNm.end() - 1, rope.wearNm.end());
    }
    topologyChanged = true;
  } else if (rope.restLengthsM[0] < minFirstM && rope.chain.size() > 3) {
    // Merge the hand segment into the next one and park the node between them. Bullet's
    // links hold their rest length both ways (a slack line bends at its nodes, it never
    // shortens), so the merged link must start at the distance its two ends are apart:
    // r0 + r1 when hand, node 1 and node 2 are in line, less when the line is bent or
    // coiled at the hand. A rest length of r0 + r1 across a bent pair would push node 2
    // out by the difference in one step (seed 106: node 2 coiled 0.41 m from the hand, a
    // merged rest length of 1.19 m, node 1 thrown at 1000 m/s). The bend's excess,
    // r0 + r1 − d ≤ 2·r0 < one segment, is slack line next to the hand: the reel takes it
    // in with the node, and owes it back (reelDebtM) so that the line's length follows the
    // reel's command. A stretched pair (d > r0 + r1) keeps r0 + r1 and its tension.
    const int removed = rope.chain[1];
    const double apartM = static_cast<double>((sb->m_nodes[rope.chain[2]].m_x - sb->m_nodes[rope.chain[0]].m_x).length());
    const double pairM = rope.restLengthsM[1] + rope.restLengthsM[0];
    rope.restLengthsM[1] = std::clamp(apartM, std::min(minFirstM, pairM), pairM);
    rope.reelDebtM += pairM - rope.restLengthsM[1];
    rope.restLengthsM.erase(rope.restLengthsM.begin());
    // The merged segment is as worn as the more worn of the two.
    if (rope.wearNm.size() > 1) {
      rope.wearNm[1] = std::max(rope.wearNm[0], rope.wearNm[1]);
      rope.wearNm.erase(rope.wearNm.begin());
    }
    rope.chain.erase(rope.chain.begin() + 1);
    sb->setMass(removed, 0);
    btSoftBody::Node& parked = sb->m_nodes[removed];
    parked.m_x = sb->m_nodes[rope.chain[0]].m_x;
    parked.m_q = parked.m_x;
    parked.m_v = btVector3(0, 0, 0);
    parked.m_f = btVector3(0, 0, 0);
    rope.parkedNodes.push_back(removed);
    topologyChanged = true;
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(3, rope.chain.size()); ++i) setNodeMasses(rope, i);
  if (topologyChanged) {
    relink(rope);
  } else {
    btSoftBody::Link& first = sb->m_links[0];
    first.m_rl = static_cast<btScalar>(rope.restLengthsM[0]);
    first.m_c1 = first.m_rl * first.m_rl;
    sb->m_bUpdateRtCst = false;
    sb->updateLinkConstants();
  }
}

void PhysicsWorld::Impl::readTension(Kite& kite, double dtS) {
  if (kite.stringRope < 0) return;
  LineReading& r = kite.reading;
  // The kite joint pulls the sensor (body B) against the line, so the line's force on
  // the kite is its negative (body A's feedback is scaled by the kite's motion factor,
  // which is zero while the kite is held); likewise the hand joint holds its sensor
  // against the line, so the line's force on the hand is the negative of that.
  r.kiteForceWorldN = -toVec(kite.kiteFeedback.m_appliedForceBodyB);
  r.handForceWorldN = -toVec(kite.handFeedback.m_appliedForceBodyA);
  r.tensionAtKiteN = r.kiteForceWorldN.norm();
  r.tensionAtHandN = r.handForceWorldN.norm();
  // One-pole low-pass y += a·(x − y), a = 1 − exp(−dt/τ): exact for a first-order
  // lag of time constant τ, whose delay at low frequency is τ.
  const double tau = def.tensionFilterTimeS;
  const double a = (tau > 0.0 && kite.readingPrimed) ? 1.0 - std::exp(-dtS / tau) : 1.0;
  r.kiteForceFilteredWorldN += a * (r.kiteForceWorldN - r.kiteForceFilteredWorldN);
  r.handForceFilteredWorldN += a * (r.handForceWorldN - r.handForceFilteredWorldN);
  r.tensionAtKiteFilteredN = r.kiteForceFilteredWorldN.norm();
  r.tensionAtHandFilteredN = r.handForceFilteredWorldN.norm();
  kite.readingPrimed = true;
  const Rope& rope = *ropes[static_cast<std::size_t>(kite.stringRope)];
  r.handPositionWorldM = kite.handPositionWorldM;
  r.lengthM = 0.0;
  for (double l : rope.restLengthsM) r.lengthM += l;
  r.segments = static_cast<int>(rope.restLengthsM.size());
}

void PhysicsWorld::Impl::filterTotals(Kite& kite, double dtS) {
  // The same one-pole filter as the sensor readings (see readTension).
  LineReading& r = kite.reading;
  const double tau = def.tensionFilterTimeS;
  const double a = (tau > 0.0 && kite.totalsPrimed) ? 1.0 - std::exp(-dtS / tau) : 1.0;
  r.handForceTotalFilteredWorldN += a * (r.handForceWorldN + r.handLimitForceWorldN - r.handForceTotalFilteredWorldN);
  r.kiteForceTotalFilteredWorldN += a * (r.kiteForceWorldN + r.kiteLimitForceWorldN - r.kiteForceTotalFilteredWorldN);
  kite.totalsPrimed = true;
}

void PhysicsWorld::Impl::groundRope(Rope& rope) {
  if (terrain.empty()) return;
  // Bullet's soft-rigid contact ignores concave shapes (its signed-distance field is
  // for convex ones), so rope nodes meet the ground here: pushed up to the surface,
  // their inward velocity removed and their sliding slowed by Coulomb friction. Past the
  // grid's edge the ground continues at the edge's height (Heightfield::heightAt): a line
  // lying out there used to sink below it, and a node coming back over the edge 1.4 m
  // under the surface was lifted in one step and thrown at 1800 m/s (stress seed 3286,
  // a 105 m line blown past the 128 m coast).
  const std::size_t first = (rope.isString && rope.handEnd) ? 1 : 0;  // the hand end is driven, not grounded
  for (std::size_t i = first; i < rope.chain.size(); ++i) {
    btSoftBody::Node& node = rope.body->m_nodes[rope.chain[i]];
    if (node.m_im <= 0 || static_cast<double>(node.m_x.y()) >= terrainMaxM) continue;
    const double x = static_cast<double>(node.m_x.x()), z = static_cast<double>(node.m_x.z());
    const double groundM = terrain.heightAt(x, z);
    if (static_cast<double>(node.m_x.y()) >= groundM) continue;
    node.m_x.setY(static_cast<btScalar>(groundM));
    const Vec3 normal = terrain.normalAt(x, z);
    Vec3 v = toVec(node.m_v);
    const double vn = v.dot(normal);
    if (vn < 0.0) {
      v -= vn * normal;
      const Vec3 vt = v;
      const double speedT = vt.norm();
      const double dropT = def.groundFriction * -vn;
      v = speedT > dropT ? Vec3(vt * (1.0 - dropT / speedT)) : Vec3::Zero();
    }
    node.m_v = toBt(v);
  }
}

void PhysicsWorld::Impl::groundKitePastTheEdge(Kite& kite) {
  // Bullet's heightfield ends at the grid's edge, and a kite blown past it fell through the
  // world (stress seed 4105: a 101 m line in a 25 m/s gale over the 128 m coast; its line,
  // held on the ground, then ran away). Past the edge the kite's ground continues at the
  // edge's height, as the ropes' does (Heightfield::heightAt): its lowest point is lifted
  // onto it, its downward velocity removed and its sliding slowed by Coulomb friction.
  // Only there: a Bullet body for it (a plane under the field) changed landings inside the
  // grid that never touched it (the no-wind golden moved), so this is done by hand.
  kite.onGroundPastEdge = false;
  if (terrain.empty()) return;
  const Vec3 cg = toVec(kite.body->getCenterOfMassPosition());
  const bool inside = cg.x() >= terrain.originXM() && cg.x() <= terrain.originXM() + terrain.sizeXM() &&
                      cg.z() >= terrain.originZM() && cg.z() <= terrain.originZM() + terrain.sizeZM();
  if (inside) return;
  btVector3 lo, hi;
  kite.body->getAabb(lo, hi);
  const double groundM = terrain.heightAt(cg.x(), cg.z());
  const double depthM = groundM - static_cast<double>(lo.y());
  if (!(depthM > 0.0)) return;
  btTransform t = kite.body->getWorldTransform();
  t.setOrigin(t.getOrigin() + btVector3(0, static_cast<btScalar>(depthM), 0));
  kite.body->setWorldTransform(t);
  if (kite.body->getMotionState() != nullptr) kite.body->getMotionState()->setWorldTransform(t);
  Vec3 v = toVec(kite.body->getLinearVelocity());
  if (v.y() < 0.0) {
    const double vn = -v.y();
    v.y() = 0.0;
    const double speedT = v.norm(), dropT = def.groundFriction * vn;
    v = speedT > dropT ? Vec3(v * (1.0 - dropT / speedT)) : Vec3::Zero();
  }
  kite.body->setLinearVelocity(toBt(v));
  kite.onGroundPastEdge = true;
}

void PhysicsWorld::Impl::holdStringEnds(Rope& rope, double dtS) {
  // The string's end nodes hang on their sensors through Bullet's soft anchors, which act
  // as springs: a few centimetres at 1 kHz under a pull of 25 N (the tension sensors read
  // exactly that). The projection holds the segments, not these gaps, so nothing bounds
  // them. On a line reeled to two segments in a gale at 4 ms steps (stress seed 1045) they
  // grew from 6 cm to metres in two seconds, the line slid off the hand and the kite ran
  // away. Each end node is kept within half a segment of what it hangs on, its velocity
  // corrected by Δx/dt as the projection's are; in ordinary flight (gaps ≤ 5 cm of 25 cm
  // allowed) this never acts, and no golden summary moved.
  if (!rope.isString || rope.chain.size() < 2) return;
  Kite& kite = *kites[rope.kite];
  const double maxGapM = kMaxEndGapFraction * rope.segmentLengthM;
  const btScalar invDt = static_cast<btScalar>(1.0 / dtS);
  auto hold = [&](int nodeIndex, const Vec3& attachmentWorldM) {
    btSoftBody::Node& node = rope.body->m_nodes[nodeIndex];
    const Vec3 gap = toVec(node.m_x) - attachmentWorldM;
    const double gapM = gap.norm();
    if (!(gapM > maxGapM)) return;
    const Vec3 held = attachmentWorldM + gap * (maxGapM / gapM);
    const btVector3 delta = toBt(held) - node.m_x;
    node.m_x = toBt(held);
    node.m_v += delta * invDt;
  };
  if (rope.handEnd) hold(rope.chain.front(), kite.handPositionWorldM);
  if (rope.kiteEnd) hold(rope.chain.back(), bridleWorld(kite));
}

void PhysicsWorld::Impl::limitExtension(Rope& rope, double dtS) {
  const std::size_t n = rope.chain.size();
  btSoftBody* sb = rope.body;
  Kite& kite = *kites[rope.kite];
  // Most steps Bullet's iterations already hold every segment within the limit: measure
  // the largest strain straight from the nodes (the same operations as maxChainStrain on
  // the same values) and, when there is nothing to project, stop there with zero limit
  // forces, exactly what the projection would have reported.
  {
    double maxStrainBefore = 0.0;
    Vec3 previous = toVec(sb->m_nodes[rope.chain[0]].m_x);
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const Vec3 next = toVec(sb->m_nodes[rope.chain[j + 1]].m_x);
      maxStrainBefore = std::max(maxStrainBefore, (next - previous).norm() / rope.restLengthsM[j] - 1.0);
      previous = next;
    }
    if (maxStrainBefore <= rope.maxStrain || n < 2) {
      strain.beforeLimitThisStep = std::max(strain.beforeLimitThisStep, maxStrainBefore);
      strain.thisStep = std::max(strain.thisStep, maxStrainBefore);
      if (rope.isString && rope.handEnd) kite.reading.handLimitForceWorldN = Vec3::Zero();
      if (rope.isString && rope.kiteEnd) kite.reading.kiteLimitForceWorldN = Vec3::Zero();
      return;
    }
  }
  rope.positions.resize(n);
  rope.before.resize(n);
  rope.inverseMasses.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const btSoftBody::Node& node = sb->m_nodes[rope.chain[i]];
    rope.positions[i] = toVec(node.m_x);
    rope.inverseMasses[i] = static_cast<double>(node.m_im);
  }
  rope.before = rope.positions;
  // The ends: the hand is driven (fixed for the projection); a tail's top hangs on the
  // kite (≥ 40 × heavier than a tail); the string's kite end moves with the kite's
  // effective inverse mass at the bridle along the line, 1/m + (r×n)·I⁻¹·(r×n).
  // A cut string's kite piece has a free front end (the cut), its hand piece a free back end.
  if (!rope.isString || rope.handEnd) rope.inverseMasses[0] = 0.0;
  Vec3 leverWorldM = Vec3::Zero();
  Mat3 inverseInertiaWorld = Mat3::Zero();
  if (rope.isString && rope.kiteEnd) {
    if (kite.held) {
      rope.inverseMasses[n - 1] = 0.0;
    } else {
      leverWorldM = bridleWorld(kite) - toVec(kite.body->getCenterOfMassPosition());
      inverseInertiaWorld = toMat(kite.body->getInvInertiaTensorWorld());
      const Vec3 d = rope.positions[n - 1] - rope.positions[n - 2];
      const Vec3 dir = d.norm() > 0.0 ? Vec3(d.normalized()) : Vec3::UnitY();
      const Vec3 rn = leverWorldM.cross(dir);
      rope.inverseMasses[n - 1] = 1.0 / kite.def.massKg + rn.dot(inverseInertiaWorld * rn);
    }
  }
  const ChainProjectionStats stats = def.extensionProjection
                                         ? projectChainExtension(rope.positions, rope.inverseMasses, rope.restLengthsM,
                                                                 rope.maxStrain, def.projectionIterations, rope.scratch)
                                         : ChainProjectionStats{0, maxChainStrain(rope.positions, rope.restLengthsM),
                                                                maxChainStrain(rope.positions, rope.restLengthsM)};
  strain.beforeLimitThisStep = std::max(strain.beforeLimitThisStep, stats.maxStrainBefore);
  strain.thisStep = std::max(strain.thisStep, stats.maxStrainAfter);
  if (rope.isString) {
    // Impulse into the chain at an end = the line's pull on what holds that end.
    const double perDt2 = 1.0 / (dtS * dtS);
    if (rope.handEnd) kite.reading.handLimitForceWorldN = stats.startImpulseKgM * perDt2;
    if (rope.kiteEnd) {
      kite.reading.kiteLimitForceWorldN = stats.endImpulseKgM * perDt2;
      // A movable kite end: its whole move (the finishing pass included) is the impulse Δx/w.
      if (rope.inverseMasses[n - 1] > 0.0)
        kite.reading.kiteLimitForceWorldN =
            (rope.positions[n - 1] - rope.before[n - 1]) / rope.inverseMasses[n - 1] * perDt2;
    }
  }
  if (stats.iterations > 0) ++strain.projections;
  if (stats.usedFollowTheLeader) ++strain.followTheLeaderPasses;
  if (stats.iterations == 0 && !stats.usedFollowTheLeader) return;
  // Positions moved by Δx: velocities change by Δx/dt, as in Goldenthal's velocity update.
  const btScalar invDt = static_cast<btScalar>(1.0 / dtS);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 delta = rope.positions[i] - rope.before[i];
    if (delta.isZero(0.0)) continue;
    btSoftBody::Node& node = sb->m_nodes[rope.chain[i]];
    node.m_x = toBt(rope.positions[i]);
    node.m_v += toBt(delta) * invDt;
  }
  // The kite end's move is the bridle's: turn it into the position impulse J = Δx/w and
  // move and spin the kite by J/m and I⁻¹(r×J), with the matching velocity change.
  if (rope.isString && rope.kiteEnd && !kite.held) {
    const Vec3 delta = rope.positions[n - 1] - rope.before[n - 1];
    if (!delta.isZero(0.0) && rope.inverseMasses[n - 1] > 0.0) {
      const Vec3 impulse = delta / rope.inverseMasses[n - 1];
      const Vec3 moveM = impulse / kite.def.massKg;
      const Vec3 turnRad = inverseInertiaWorld * leverWorldM.cross(impulse);
      btTransform t = kite.body->getWorldTransform();
      t.setOrigin(t.getOrigin() + toBt(moveM));
      const double angle = turnRad.norm();
      if (angle > 0.0) {
        const Quat q = Quat(Eigen::AngleAxisd(angle, turnRad / angle)) * toQuat(t.getRotation());
        t.setRotation(toBt(q.normalized()));
      }
      kite.body->setWorldTransform(t);
      // The velocity is not kicked by Δx/dt as the nodes' are: a millimetre's correction
      // would throw the kite at a metre per second, and each catch of a line that creeps
      // up to the limit would shake it (a pitch jolt of ~10° was measured in steady
      // flight). The catch is inelastic instead: only the speed at which the bridle moves
      // away from its neighbour node along the line is taken out, by an impulse at the
      // bridle through the same effective mass.
      const Vec3 lever = bridleWorld(kite) - toVec(kite.body->getCenterOfMassPosition());
      const Vec3 along = (rope.positions[n - 1] - rope.positions[n - 2]).normalized();
      const Vec3 bridleVelocity = toVec(kite.body->getVelocityInLocalPoint(toBt(lever)));
      const Vec3 neighbourVelocity = toVec(sb->m_nodes[rope.chain[n - 2]].m_v);
      const double separatingMps = (bridleVelocity - neighbourVelocity).dot(along);
      if (separatingMps > 0.0 && std::isfinite(separatingMps)) {
        const Vec3 catchImpulse = -separatingMps / rope.inverseMasses[n - 1] * along;
        kite.body->setLinearVelocity(kite.body->getLinearVelocity() + toBt(catchImpulse / kite.def.massKg));
        kite.body->setAngularVelocity(kite.body->getAngularVelocity() +
                                      toBt(inverseInertiaWorld * lever.cross(catchImpulse)));
      }
      kite.kiteSensor->setWorldTransform(btTransform(btQuaternion::getIdentity(), toBt(bridleWorld(kite))));
      kite.kiteSensor->setLinearVelocity(
          kite.body->getVelocityInLocalPoint(toBt(bridleWorld(kite)) - kite.body->getCenterOfMassPosition()));
    }
  }
}

void PhysicsWorld::Impl::detectGround(double dtS) {
  for (auto& k : kites) k->inContact = false;
  // A kite touches the ground when a contact manifold between it and the terrain has a
  // point within kContactDistanceM.
  const int manifolds = dispatcher->getNumManifolds();
  for (int i = 0; i < manifolds; ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    const int a = m->getBody0()->getUserIndex(), b = m->getBody1()->getUserIndex();
    int kiteIndex = -1;
    if (a == kTerrainUserIndex && b >= 0) kiteIndex = b;
    if (b == kTerrainUserIndex && a >= 0) kiteIndex = a;
    if (kiteIndex < 0 || static_cast<std::size_t>(kiteIndex) >= kites.size()) continue;
    for (int p = 0; p < m->getNumContacts(); ++p)
      if (static_cast<double>(m->getContactPoint(p).getDistance()) < kContactDistanceM) kites[static_cast<std::size_t>(kiteIndex)]->inContact = true;
  }
  for (auto& k : kites)
    if (k->onGroundPastEdge) k->inContact = true;
  // Grounded: lying still on the ground for a while, not bouncing or sliding through.
  for (auto& k : kites) {
    const double speed = toVec(k->body->getLinearVelocity()).norm();
    const double spin = toVec(k->body->getAngularVelocity()).norm();
    const bool resting = k->inContact && speed < def.groundedSpeedMps && spin < def.groundedAngularSpeedRadps;
    k->groundedTimerS = resting ? k->groundedTimerS + dtS : 0.0;
    k->grounded = resting && k->groundedTimerS >= def.groundedTimeS;
  }
}

StepStatus PhysicsWorld::Impl::check() const {
  // Names are built only on failure: this runs every step.
  auto fail = [](StepStatus::Kind kind, const std::string& where, const std::string& what) {
    return StepStatus{kind, where + ": " + what};
  };
  auto kiteName = [](std::size_t i) { return "kite[" + std::to_string(i) + "]"; };
  auto nodeName = [](std::size_t i, std::size_t j) {
    return "rope[" + std::to_string(i) + "].node[" + std::to_string(j) + "]";
  };
  for (std::size_t i = 0; i < kites.size(); ++i) {
    const Kite& k = *kites[i];
    const Vec3 x = toVec(k.body->getCenterOfMassPosition());
    const Vec3 v = toVec(k.body->getLinearVelocity());
    const Vec3 w = toVec(k.body->getAngularVelocity());
    if (!x.allFinite() || !v.allFinite() || !w.allFinite())
      return fail(StepStatus::Kind::nonFinite, kiteName(i), "position or velocity is not finite");
    if (v.norm() > def.runawaySpeedMps)
      return fail(StepStatus::Kind::runaway, kiteName(i), "speed " + std::to_string(v.norm()) + " m/s");
    const LineReading& r = k.reading;
    if (!std::isfinite(r.tensionAtHandN) || !std::isfinite(r.tensionAtKiteN))
      return fail(StepStatus::Kind::nonFinite, kiteName(i), "line tension is not finite");
    const double tensionN = std::max(r.tensionAtHandN, r.tensionAtKiteN);
    if (tensionN > def.runawayTensionN)
      return fail(StepStatus::Kind::runaway, kiteName(i), "line tension " + std::to_string(tensionN) + " N");
  }
  const double maxSpeed2 = def.runawaySpeedMps * def.runawaySpeedMps;
  // A cheap screen in Bullet's precision passes the common case: a sum of finite
  // components is finite (a non-finite one makes it inf or NaN), and a speed clearly
  // under the limit needs no exact test. Anything else takes the exact tests below.
  const btScalar screenSpeed2 = static_cast<btScalar>(0.99 * maxSpeed2);
  for (std::size_t i = 0; i < ropes.size(); ++i) {
    const Rope& r = *ropes[i];
    for (std::size_t j = 0; j < r.chain.size(); ++j) {
      const btSoftBody::Node& node = r.body->m_nodes[r.chain[j]];
      const btScalar sum = node.m_x.x() + node.m_x.y() + node.m_x.z() + node.m_v.x() + node.m_v.y() + node.m_v.z();
      if (std::isfinite(sum) && node.m_v.length2() < screenSpeed2) continue;
      const Vec3 x = toVec(node.m_x), v = toVec(node.m_v);
      if (!x.allFinite() || !v.allFinite())
        return fail(StepStatus::Kind::nonFinite, nodeName(i, j), "position or velocity is not finite");
      if (v.squaredNorm() > maxSpeed2)
        return fail(StepStatus::Kind::runaway, nodeName(i, j), "speed " + std::to_string(v.norm()) + " m/s");
    }
  }
  return {};
}

StepStatus PhysicsWorld::step(double dtS) {
  TAKO_PROFILE_SCOPE("physics.step");
  Impl& w = *m_impl;
  if (!(dtS > 0.0) || !std::isfinite(dtS)) return StepStatus{StepStatus::Kind::nonFinite, "step: dt must be positive"};
  // Inputs: the hand moves toward its target at a clamped speed, the reel pays out or in.
  for (auto& k : w.kites) {
    if (k->stringRope < 0) continue;
    // A hand inside the ground cannot hold a line: its first node would be pushed out by
    // the ground pass every step while its link pulls it back in, and the string's end
    // ran away (stress seed 1149, a yank into the hill). The target is lifted to the
    // ground's clearance, and so is the hand where its way there crosses a bump.
    const Vec3 target = w.aboveGround(k->handTargetWorldM);
    const Vec3 toTarget = target - k->handPositionWorldM;
    const double maxMoveM = w.def.maxHandSpeedMps * dtS;
    const double distM = toTarget.norm();
    Vec3 moved = w.aboveGround(k->handPositionWorldM +
                               (distM > maxMoveM ? Vec3(toTarget * (maxMoveM / distM)) : toTarget));
    // Lifting may lengthen the move on a slope: the hand still moves at most maxMoveM.
    const Vec3 move = moved - k->handPositionWorldM;
    if (move.norm() > maxMoveM) moved = k->handPositionWorldM + move * (maxMoveM / move.norm());
    k->handPositionWorldM = moved;
    k->handJoint->setPivotB(toBt(k->handPositionWorldM));
    w.updateReel(*k, dtS);
    k->kiteFeedback = btJointFeedback();
    k->handFeedback = btJointFeedback();
  }
  // The kites' frames before the step: a string that passes through a sail within one
  // step is caught by comparing sides then and now.
  if (w.contactThisStep()) {
    for (auto& k : w.kites) {
      k->startOriginWorldM = toVec(k->body->getWorldTransform().getOrigin());
      k->startRotation = w.kiteRotation(*k);
    }
    // The candidate pairs for the step's contact rounds and its last pass.
    TAKO_PROFILE_SCOPE("physics.contact_broadphase");
    w.findContactPairs(dtS);
    w.pairsFound = true;
  }
  // One Bullet step per call: soft-body forces are cleared in every internal substep, so
  // substeps would drop the rope drag after the first (STACK.md).
  {
    TAKO_PROFILE_SCOPE("physics.bullet");
    w.world->stepSimulation(static_cast<btScalar>(dtS), 0, static_cast<btScalar>(dtS));
  }
  for (auto& k : w.kites) w.groundKitePastTheEdge(*k);
  // Eq. 5 and §3.5: the tensions are read before the shortening pass.
  for (auto& k : w.kites) w.readTension(*k, dtS);
  {
    TAKO_PROFILE_SCOPE("physics.extension_limit");
    w.strain.beforeLimitThisStep = 0.0;
    w.strain.thisStep = 0.0;
    for (auto& r : w.ropes) {
      w.groundRope(*r);
      w.holdStringEnds(*r, dtS);
      w.limitExtension(*r, dtS);
    }
    for (auto& k : w.kites)
      if (k->stringRope >= 0) w.filterTotals(*k, dtS);
    w.strain.beforeLimitRun = std::max(w.strain.beforeLimitRun, w.strain.beforeLimitThisStep);
    w.strain.run = std::max(w.strain.run, w.strain.thisStep);
  }
  // Contact last, after the extension limit: the limit's shortening pass would otherwise
  // pull a string bent over another straight back through it.
  {
    TAKO_PROFILE_SCOPE("physics.contact");
    w.resolveContacts(dtS);
  }
  w.detectGround(dtS);
  ++w.steps;
  if (!w.rejectedInput.empty()) {
    StepStatus status{StepStatus::Kind::nonFinite, std::move(w.rejectedInput)};
    w.rejectedInput.clear();
    return status;
  }
  return w.check();
}

KiteState PhysicsWorld::kiteState(KiteHandle kite) const {
  const Kite* k = m_impl->kite(kite);
  if (!k) return {};
  KiteState s;
  const btTransform& t = k->body->getWorldTransform();
  s.pose.positionWorldM = toVec(t.getOrigin());
  s.pose.orientationWorld = Quat(toQuat(t.getRotation()).toRotationMatrix() * k->principalToBody.transpose());
  s.velocityWorldMps = toVec(k->body->getLinearVelocity());
  s.angularVelocityWorldRadps = toVec(k->body->getAngularVelocity());
  s.inGroundContact = k->inContact;
  s.grounded = k->grounded;
  return s;
}

LineReading PhysicsWorld::lineReading(KiteHandle kite) const {
  const Kite* k = m_impl->kite(kite);
  return k ? k->reading : LineReading{};
}

StrainReport PhysicsWorld::strain() const { return m_impl->strain; }

std::uint64_t PhysicsWorld::stepCount() const { return m_impl->steps; }

void PhysicsWorld::hashInto(StateHash& hash) const {
  hash.add(static_cast<std::uint64_t>(m_impl->steps));
  for (const auto& k : m_impl->kites) {
    const btTransform& t = k->body->getWorldTransform();
    hash.add(toVec(t.getOrigin()));
    hash.add(toQuat(t.getRotation()));
    hash.add(toVec(k->body->getLinearVelocity()));
    hash.add(toVec(k->body->getAngularVelocity()));
    hash.add(k->grounded);
    hash.add(k->handPositionWorldM);
    for (const btRigidBody* s : {k->kiteSensor, k->handSensor})
      if (s) hash.add(toVec(s->getWorldTransform().getOrigin()));
  }
  for (const auto& r : m_impl->ropes) {
    for (int idx : r->chain) {
      hash.add(toVec(r->body->m_nodes[idx].m_x));
      hash.add(toVec(r->body->m_nodes[idx].m_v));
    }
    for (double l : r->restLengthsM) hash.add(l);
    for (double wear : r->wearNm) hash.add(wear);
  }
  hash.add(static_cast<std::uint64_t>(m_impl->cuts.size()));
}

Mat3 PhysicsWorld::Impl::kiteRotation(const Kite& kite) const {
  // Bullet's body frame is the principal one; the kite's axes are principalToBody from it.
  return toMat(kite.body->getWorldTransform().getBasis()) * kite.principalToBody.transpose();
}

double PhysicsWorld::Impl::nodeInverseMass(const Rope& rope, std::size_t chainIndex) const {
  // The hand end is driven: contact cannot move it.
  if (rope.handEnd && chainIndex == 0) return 0.0;
  return static_cast<double>(rope.body->m_nodes[rope.chain[chainIndex]].m_im);
}

bool PhysicsWorld::Impl::contactThisStep() const { return def.stringContact && kites.size() > 1; }

void PhysicsWorld::Impl::findContactPairs(double dtS) {
  const double radiusM = def.stringContactRadiusM;
  // Broad phase, before the step: a box per string segment around where it is and where
  // its velocity takes it in the step (so that a crossing within the step is found), and
  // one per kite around its sail now and then; all grown by a contact radius and a
  // margin for what the step's forces and solve may add (a few centimetres at 1 kHz).
  const Vec3 grow = Vec3::Constant(radiusM + kContactPairMarginM);
  const btScalar dt = static_cast<btScalar>(dtS);
  // Per string node: the box of where it is and where its velocity takes it. A segment's
  // box is its two nodes' boxes, a chunk's its nodes' boxes (min and max are exact, so
  // these are the same numbers as boxing each segment's four points).
  nodeLo.clear();
  nodeHi.clear();
  chunkBoxes.clear();
  chunkRope.clear();
  chunkSegment.clear();
  chunkNode.clear();
  for (std::size_t r = 0; r < ropes.size(); ++r) {
    const Rope& rope = *ropes[r];
    if (!rope.isString || rope.chain.size() < 2) continue;
    const std::uint32_t firstNode = static_cast<std::uint32_t>(nodeLo.size());
    for (const int index : rope.chain) {
      const btSoftBody::Node& node = rope.body->m_nodes[index];
      const Vec3 now = toVec(node.m_x), next = toVec(node.m_x + node.m_v * dt);
      nodeLo.push_back(now.cwiseMin(next));
      nodeHi.push_back(now.cwiseMax(next));
    }
    // Two levels: a chunk is kContactChunk consecutive segments of a string (or one kite);
    // the chunks go through the grid first, and only the segments of chunks that meet
    // another kite's chunk go through it again. Lines flying apart, or crossing at one
    // place, put a handful of segments into the fine grid.
    const std::uint32_t segments = static_cast<std::uint32_t>(rope.chain.size() - 1);
    for (std::uint32_t first = 0; first < segments; first += kContactChunk) {
      const std::uint32_t last = std::min(first + kContactChunk, segments);  // one past the chunk's last segment
      BroadPhaseBox box;
      box.minM = nodeLo[firstNode + first];
      box.maxM = nodeHi[firstNode + first];
      for (std::uint32_t m = first + 1; m <= last; ++m) {
        box.minM = box.minM.cwiseMin(nodeLo[firstNode + m]);
        box.maxM = box.maxM.cwiseMax(nodeHi[firstNode + m]);
      }
      box.minM -= grow;
      box.maxM += grow;
      box.group = rope.kite;
      chunkBoxes.push_back(box);
      chunkRope.push_back(static_cast<std::uint32_t>(r));
      chunkSegment.push_back(first);
      chunkNode.push_back(firstNode + first);
    }
  }
  // A kite's box around its sail now and then, a chunk of its own.
  for (std::size_t k = 0; k < kites.size(); ++k) {
    const Kite& kite = *kites[k];
    const Vec3 h = kite.def.collisionHalfExtentsM;
    const Vec3 extent = kiteRotation(kite).cwiseAbs() * h;
    const Vec3 now = toVec(kite.body->getWorldTransform().getOrigin());
    const Vec3 next = now + toVec(kite.body->getLinearVelocity()) * dtS;
    BroadPhaseBox box;
    box.minM = now.cwiseMin(next) - extent - grow;
    box.maxM = now.cwiseMax(next) + extent + grow;
    box.group = static_cast<std::uint32_t>(k);
    chunkBoxes.push_back(box);
    chunkRope.push_back(UINT32_MAX);
    chunkSegment.push_back(static_cast<std::uint32_t>(k));
    chunkNode.push_back(0);
  }
  double largestChunkM = 0.0;
  for (const BroadPhaseBox& c : chunkBoxes) largestChunkM = std::max(largestChunkM, (c.maxM - c.minM).maxCoeff());
  chunkGrid.findPairs(chunkBoxes, std::max(largestChunkM, 0.1), chunkPairs);
  chunkNear.assign(chunkBoxes.size(), 0);
  for (const auto& [a, b] : chunkPairs) chunkNear[a] = chunkNear[b] = 1;
  // The fine boxes, in the chunks' order: each near chunk's segments, or its kite.
  boxes.clear();
  boxRope.clear();
  boxSegment.clear();
  double largestM = 0.0;
  for (std::size_t c = 0; c < chunkBoxes.size(); ++c) {
    if (!chunkNear[c]) continue;
    const std::uint32_t r = chunkRope[c];
    if (r == UINT32_MAX) {
      boxes.push_back(chunkBoxes[c]);
      boxRope.push_back(UINT32_MAX);
      boxSegment.push_back(chunkSegment[c]);
      continue;
    }
    const std::uint32_t segments = static_cast<std::uint32_t>(ropes[r]->chain.size() - 1);
    const std::uint32_t last = std::min(chunkSegment[c] + kContactChunk, segments);
    for (std::uint32_t j = chunkSegment[c], m = chunkNode[c]; j < last; ++j, ++m) {
      BroadPhaseBox box;
      box.minM = nodeLo[m].cwiseMin(nodeLo[m + 1]) - grow;
      box.maxM = nodeHi[m].cwiseMax(nodeHi[m + 1]) + grow;
      box.group = chunkBoxes[c].group;
      boxes.push_back(box);
      boxRope.push_back(r);
      boxSegment.push_back(j);
      largestM = std::max(largestM, (box.maxM - box.minM).maxCoeff());
    }
  }
  // Cells twice a segment's box: a segment enters 1 to 8 cells (3.4 on average), a kite a few.
  if (boxes.empty()) pairs.clear();
  else grid.findPairs(boxes, std::max(2.0 * largestM, 0.1), pairs);
  pairLambda.assign(pairs.size(), 0.0);
  contactBodies.clear();
  for (const auto& [i, j] : pairs)
    if (boxRope[i] != UINT32_MAX && boxRope[j] != UINT32_MAX) {
      contactBodies.push_back(ropes[boxRope[i]]->body);
      contactBodies.push_back(ropes[boxRope[j]]->body);
    }
  std::sort(contactBodies.begin(), contactBodies.end());
  contactBodies.erase(std::unique(contactBodies.begin(), contactBodies.end()), contactBodies.end());
}

void PhysicsWorld::Impl::contactRound() {
  // Inside the rope solve: push crossed strings apart, nothing else (no friction, wear or
  // velocities; the solve's own velocity update follows the moved positions).
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto [i, j] = pairs[p];
    if (boxRope[i] == UINT32_MAX || boxRope[j] == UINT32_MAX) continue;
    stringStringContact(boxRope[i], boxSegment[i], boxRope[j], boxSegment[j], 0.0, pairLambda[p]);
  }
}

void PhysicsWorld::Impl::resolveContacts(double dtS) {
  contacts.clear();
  for (auto& r : ropes) r->contactForceWorldN = Vec3::Zero();
  // Contact is between different kites: with one kite there is nothing to do.
  if (!contactThisStep()) return;
  if (!pairsFound) findContactPairs(dtS);
  pairsFound = false;
  pendingCuts.clear();
  // The step's last pass, after the extension limit: push apart, friction, wear, forces,
  // pair by pair in the sorted order (deterministic).
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto [i, j] = pairs[p];
    const bool iKite = boxRope[i] == UINT32_MAX, jKite = boxRope[j] == UINT32_MAX;
    if (iKite && jKite) continue;  // kite against kite is Bullet's
    if (iKite) kiteStringContact(boxSegment[i], boxRope[j], boxSegment[j], dtS);
    else if (jKite) kiteStringContact(boxSegment[j], boxRope[i], boxSegment[i], dtS);
    else stringStringContact(boxRope[i], boxSegment[i], boxRope[j], boxSegment[j], dtS, pairLambda[p]);
  }
  // Cuts after the whole pass, so that no index above changes under it; one per rope.
  for (std::size_t c = 0; c < pendingCuts.size(); ++c) {
    bool first = true;
    for (std::size_t e = 0; e < c; ++e) first = first && pendingCuts[e].rope != pendingCuts[c].rope;
    if (first) cutRope(pendingCuts[c].rope, pendingCuts[c].segment, pendingCuts[c].at, pendingCuts[c].by);
  }
}

void PhysicsWorld::Impl::stringStringContact(std::uint32_t ropeA, std::uint32_t segA, std::uint32_t ropeB,
                                             std::uint32_t segB, double dtS, double& lambdaKgM) {
  Rope& a = *ropes[ropeA];
  Rope& b = *ropes[ropeB];
  // Two flyers' hand segments: both ends driven, nothing the contact could move apart
  // (the flyers' hands meeting is theirs to avoid).
  if (segA == 0 && segB == 0 && a.handEnd && b.handEnd) return;
  btSoftBody::Node* n[4] = {&a.body->m_nodes[a.chain[segA]], &a.body->m_nodes[a.chain[segA + 1]],
                            &b.body->m_nodes[b.chain[segB]], &b.body->m_nodes[b.chain[segB + 1]]};
  const SegmentClosestPoints now =
      closestPointsSegmentSegment(toVec(n[0]->m_x), toVec(n[1]->m_x), toVec(n[2]->m_x), toVec(n[3]->m_x));
  const double contactM = 2.0 * def.stringContactRadiusM;
  // Which side of B's line A's line was on at the start of the step: the sign of their
  // signed distance along the common normal uA × uB. If it flipped while the two were in
  // touch at the start, the strings were pulled through each other within the step (a
  // taut line over light nodes straightens by centimetres in one solve), and are pushed
  // back to the side they came from, however far through they went.
  // (Near-parallel strings have no such side: they take the closest points' direction.)
  const SegmentClosestPoints start =
      closestPointsSegmentSegment(toVec(n[0]->m_q), toVec(n[1]->m_q), toVec(n[2]->m_q), toVec(n[3]->m_q));
  if (now.distanceM >= contactM && start.distanceM >= 1.5 * contactM) return;
  const Vec3 separation = now.pointOnFirstM - now.pointOnSecondM;
  const Vec3 uA = toVec(n[1]->m_x - n[0]->m_x), uB = toVec(n[3]->m_x - n[2]->m_x);
  const Vec3 uA0 = toVec(n[1]->m_q - n[0]->m_q), uB0 = toVec(n[3]->m_q - n[2]->m_q);
  const Vec3 across = uA.cross(uB), across0 = uA0.cross(uB0);
  constexpr double kMinSine = 0.05;  // below ~3° the strings count as parallel
  Vec3 normal = worldUp();
  double gapM = std::numeric_limits<double>::infinity();
  bool crossed = false;
  if (across.norm() > kMinSine * uA.norm() * uB.norm() && across0.norm() > kMinSine * uA0.norm() * uB0.norm()) {
    const Vec3 m = across.normalized();
    const Vec3 m0 = across0.dot(across) >= 0.0 ? Vec3(across0.normalized()) : Vec3(-across0.normalized());
    const double sideNow = toVec(n[0]->m_x - n[2]->m_x).dot(m);
    const double sideStart = toVec(n[0]->m_q - n[2]->m_q).dot(m0);
    if (sideNow * sideStart < 0.0) {
      if (start.distanceM < 1.5 * contactM) {
        crossed = true;
        normal = sideStart > 0.0 ? m : Vec3(-m);
        gapM = separation.dot(normal);
      }
    }
    if (!crossed && !(now.distanceM > 1e-9)) {
      normal = sideStart >= 0.0 ? m : Vec3(-m);
      gapM = 0.0;
    }
  }
  if (!crossed && now.distanceM > 1e-9) {
    normal = separation / now.distanceM;
    gapM = now.distanceM;
  } else if (!crossed && !std::isfinite(gapM)) {
    gapM = 0.0;
  }
  // A polyline kinks at its nodes where a real line bends smoothly, and the straight
  // segments' normal would make a line bent over another near a node push sideways (a
  // kinked line pressed at a segment's middle is held only if its two sides pull
  // differently). The normal used is that of the smooth curves through the nodes at the
  // contact: tangents interpolated between the nodes' central-difference tangents.
  const auto smoothTangent = [&](const Rope& rope, std::uint32_t seg, double at) -> Vec3 {
    const auto x = [&](std::size_t i) { return toVec(rope.body->m_nodes[rope.chain[i]].m_x); };
    const Vec3 segment = x(seg + 1) - x(seg);
    const Vec3 t0 = seg > 0 ? Vec3(x(seg + 1) - x(seg - 1)) : segment;
    const Vec3 t1 = seg + 2 < rope.chain.size() ? Vec3(x(seg + 2) - x(seg)) : segment;
    return (1.0 - at) * t0.normalized() + at * t1.normalized();
  };
  {
    const Vec3 smooth = smoothTangent(a, segA, now.s).cross(smoothTangent(b, segB, now.t));
    if (smooth.norm() > kMinSine) {
      const Vec3 candidate = smooth.dot(normal) >= 0.0 ? Vec3(smooth.normalized()) : Vec3(-smooth.normalized());
      normal = candidate;
      gapM = crossed || !(now.distanceM > 1e-9) ? std::min(gapM, separation.dot(normal)) : separation.dot(normal);
    }
  }
  if (gapM >= contactM) return;
  // At most a contact's width per pass: a line dragged far through another by a driven
  // hand comes back over a few passes instead of being thrown (and its neighbours with
  // it) in one.
  const double depthM = std::min(contactM - gapM, 2.0 * contactM);
  // Position-based response (as the extension limit): the closest points are pushed
  // apart along the normal by the depth, each node by its share (barycentric weight ×
  // inverse mass), with equal and opposite impulses λ on the two strings.
  const double s = now.s, t = now.t;
  const double weight[4] = {1.0 - s, s, 1.0 - t, t};
  const double inverseMass[4] = {nodeInverseMass(a, segA), nodeInverseMass(a, segA + 1), nodeInverseMass(b, segB),
                                 nodeInverseMass(b, segB + 1)};
  double w = 0.0;
  for (int k = 0; k < 4; ++k) w += weight[k] * weight[k] * inverseMass[k];
  if (!(w > 0.0)) return;
  const double roundLambda = depthM / w;  // kg m
  const double sign[4] = {1.0, 1.0, -1.0, -1.0};
  const bool finalPass = dtS > 0.0;
  // After the solve, a move also changes the velocity by Δx/dt (as the extension limit's).
  const btScalar invDt = finalPass ? static_cast<btScalar>(1.0 / dtS) : 0;
  auto move = [&](const Vec3& impulseOnA) {
    for (int k = 0; k < 4; ++k) {
      const Vec3 dx = sign[k] * weight[k] * inverseMass[k] * impulseOnA;
      n[k]->m_x += toBt(dx);
      if (finalPass) n[k]->m_v += toBt(dx) * invDt;
    }
  };
  move(roundLambda * normal);
  lambdaKgM += roundLambda;
  if (!finalPass) return;
  // The step's whole normal impulse: the solve's rounds and this pass.
  const double lambda = lambdaKgM;
  // The sliding that wears the lines and that friction resists: how far the contact
  // moved along each string's material in this step, Δt·u_B − Δs·u_A (the relative
  // motion of the two materials at the contact), from the closest points' parameters at
  // the start of the step and after the push. Unlike the contact points' displacement it
  // does not see the push through and back across the normal that a taut line's solve
  // and the contact repeat every step.
  const SegmentClosestPoints after =
      closestPointsSegmentSegment(toVec(n[0]->m_x), toVec(n[1]->m_x), toVec(n[2]->m_x), toVec(n[3]->m_x));
  const Vec3 materialSlip = (after.t - start.t) * uB - (after.s - start.s) * uA;
  const Vec3 tangentSlip = materialSlip - materialSlip.dot(normal) * normal;
  const double slipM = tangentSlip.norm();
  // Coulomb friction as a position impulse against that slip (Müller et al. 2020,
  // "Detailed rigid body simulation with extended position based dynamics"): the slip is
  // stopped outright if that takes an impulse within μ·λ, otherwise reduced by μ·λ.
  double frictionImpulse = 0.0;
  Vec3 slipDirection = Vec3::Zero();
  if (slipM > 0.0) {
    slipDirection = tangentSlip / slipM;
    frictionImpulse = std::min(slipM / w, def.stringFriction * lambda);
    // The slip is A's material moving relative to B's (v_A − v_B = ṫ·u_B − ṡ·u_A):
    // friction pushes A back against it, and B the other way.
    move(-frictionImpulse * slipDirection);
  }
  // The sliding speed for wear: how fast each string's material passes the contact,
  // from the contact's distance along each line (from its kite end, so that reeling at
  // the hand does not count) step to step, through two one-pole low-passes of time
  // constant kContactSlideFilterS: v_A − v_B = ȧ_A·û_A − ȧ_B·û_B, across the normal.
  const double slidingMps = slideSpeed(ropeA, segA, s, uA, ropeB, segB, t, uB, normal, dtS);
  // Forces from the impulses over the step: F = λ / dt².
  const double perDt2 = 1.0 / (dtS * dtS);
  const double normalForceN = lambda * perDt2;
  const Vec3 forceOnA = (lambda * normal - frictionImpulse * slipDirection) * perDt2;
  a.contactForceWorldN += forceOnA;
  b.contactForceWorldN -= forceOnA;
  StringContact c;
  c.kiteA = KiteHandle{a.kite};
  c.kiteB = KiteHandle{b.kite};
  c.pointWorldM = 0.5 * (now.pointOnFirstM + now.pointOnSecondM);
  c.normalWorld = normal;
  c.normalForceN = normalForceN;
  c.slidingSpeedMps = slidingMps;
  contacts.push_back(c);
  // Wear: each line is abraded by the other's abrasiveness × normal force × sliding
  // speed, on the segment that carries the contact.
  const auto wear = [&](Rope& rope, std::uint32_t ropeIndex, std::uint32_t segment, double at, const Rope& other) {
    if (segment >= rope.wearNm.size()) return;
    rope.wearNm[segment] += wearRateNmPerS(other.abrasiveness, normalForceN, slidingMps) * dtS;
    if (rope.cuttable && rope.wearNm[segment] >= rope.cutStrengthNm)
      pendingCuts.push_back({ropeIndex, segment, at, KiteHandle{other.kite}});
  };
  wear(a, ropeA, segA, s, b);
  wear(b, ropeB, segB, t, a);
}

double PhysicsWorld::Impl::slideSpeed(std::uint32_t ropeA, std::uint32_t segA, double s, const Vec3& uA,
                                      std::uint32_t ropeB, std::uint32_t segB, double t, const Vec3& uB,
                                      const Vec3& normal, double dtS) {
  const auto arcFromKite = [&](std::uint32_t rope, std::uint32_t seg, double at) {
    const std::vector<double>& rest = ropes[rope]->restLengthsM;
    double arc = (1.0 - at) * rest[seg];
    for (std::size_t k = seg + 1; k < rest.size(); ++k) arc += rest[k];
    return arc;
  };
  const double arcA = arcFromKite(ropeA, segA, s), arcB = arcFromKite(ropeB, segB, t);
  // The pair's track (few: one per pair of crossed strings), dropped when stale.
  SlideTrack* track = nullptr;
  for (SlideTrack& k : slideTracks)
    if (k.ropeA == ropeA && k.ropeB == ropeB) track = &k;
  if (track == nullptr || track->step + 1 < steps) {
    if (track == nullptr) track = &slideTracks.emplace_back();
    *track = SlideTrack{ropeA, ropeB, arcA, arcB, 0.0, 0.0, 0.0, 0.0, steps};
  } else if (track->step + 1 == steps) {
    // Once a step (a second contact of the same pair in this step reads the same rates).
    const double alpha = 1.0 - std::exp(-dtS / kContactSlideFilterS);
    track->rateA1 += alpha * ((arcA - track->arcA) / dtS - track->rateA1);
    track->rateB1 += alpha * ((arcB - track->arcB) / dtS - track->rateB1);
    track->rateA += alpha * (track->rateA1 - track->rateA);
    track->rateB += alpha * (track->rateB1 - track->rateB);
    track->arcA = arcA;
    track->arcB = arcB;
    track->step = steps;
  }
  // Arcs grow toward the hand, against u (which points toward the kite).
  const Vec3 relative = -track->rateA * uA.normalized() + track->rateB * uB.normalized();
  return (relative - relative.dot(normal) * normal).norm();
}

void PhysicsWorld::Impl::kiteStringContact(std::uint32_t kiteIndex, std::uint32_t ropeIndex, std::uint32_t segment,
                                           double dtS) {
  Kite& kite = *kites[kiteIndex];
  Rope& rope = *ropes[ropeIndex];
  btSoftBody::Node* n[2] = {&rope.body->m_nodes[rope.chain[segment]], &rope.body->m_nodes[rope.chain[segment + 1]]};
  // The sail is the collision box's mid-plane, a rectangle in the kite's x–y plane; the
  // string touches it within the box's half thickness plus its contact radius.
  const Vec3 h = kite.def.collisionHalfExtentsM;
  const Vec3 origin = toVec(kite.body->getWorldTransform().getOrigin());
  const Mat3 rotation = kiteRotation(kite);
  const auto local = [&](const btVector3& x, const Vec3& o, const Mat3& r) { return Vec3(r.transpose() * (toVec(x) - o)); };
  const SegmentClosestPoints now =
      closestPointsSegmentRectangle(local(n[0]->m_x, origin, rotation), local(n[1]->m_x, origin, rotation), h.x(), h.y());
  const SegmentClosestPoints start = closestPointsSegmentRectangle(
      local(n[0]->m_q, kite.startOriginWorldM, kite.startRotation), local(n[1]->m_q, kite.startOriginWorldM, kite.startRotation),
      h.x(), h.y());
  const double contactM = h.z() + def.stringContactRadiusM;
  const Vec3 startSeparation = start.pointOnFirstM - start.pointOnSecondM;
  const Vec3 separation = now.pointOnFirstM - now.pointOnSecondM;
  Vec3 normalLocal;
  double gapM;
  if (start.distanceM > 1e-9 && separation.dot(startSeparation) < 0.0) {
    normalLocal = startSeparation / start.distanceM;
    gapM = separation.dot(normalLocal);
  } else if (now.distanceM > 1e-9) {
    normalLocal = separation / now.distanceM;
    gapM = now.distanceM;
  } else {
    normalLocal = startSeparation.z() < 0.0 ? Vec3(-Vec3::UnitZ()) : Vec3(Vec3::UnitZ());
    gapM = 0.0;
  }
  if (gapM >= contactM) return;
  const double depthM = contactM - gapM;
  const Vec3 normal = rotation * normalLocal;  // from the kite toward the string (world)
  const Vec3 pointWorld = origin + rotation * now.pointOnSecondM;
  // The kite's inverse mass at the contact point along the normal, 1/m + (r×n)·I⁻¹·(r×n).
  const Vec3 lever = pointWorld - toVec(kite.body->getCenterOfMassPosition());
  const Mat3 inverseInertia = toMat(kite.body->getInvInertiaTensorWorld());
  const Vec3 rn = lever.cross(normal);
  const double kiteW = kite.held ? 0.0 : 1.0 / kite.def.massKg + rn.dot(inverseInertia * rn);
  const double s = now.s;
  const double weight[2] = {1.0 - s, s};
  const double inverseMass[2] = {nodeInverseMass(rope, segment), nodeInverseMass(rope, segment + 1)};
  const double w = weight[0] * weight[0] * inverseMass[0] + weight[1] * weight[1] * inverseMass[1] + kiteW;
  if (!(w > 0.0)) return;
  // The string's nodes are pushed out of the sail; the kite takes the opposite impulse
  // as a velocity change at the contact point (its position follows next step).
  const double lambda = depthM / w;
  const btScalar invDt = static_cast<btScalar>(1.0 / dtS);
  for (int k = 0; k < 2; ++k) {
    const Vec3 dx = weight[k] * inverseMass[k] * lambda * normal;
    n[k]->m_x += toBt(dx);
    n[k]->m_v += toBt(dx) * invDt;
  }
  if (!kite.held) kite.body->applyImpulse(toBt(-lambda / dtS * normal), toBt(lever));
  const double perDt2 = 1.0 / (dtS * dtS);
  rope.contactForceWorldN += lambda * perDt2 * normal;
  StringContact c;
  c.kiteA = KiteHandle{rope.kite};
  c.kiteB = KiteHandle{kiteIndex};
  c.withKiteBody = true;
  c.pointWorldM = pointWorld;
  c.normalWorld = normal;
  c.normalForceN = lambda * perDt2;
  contacts.push_back(c);
}

void PhysicsWorld::Impl::cutRope(std::uint32_t ropeIndex, std::uint32_t segment, double at, KiteHandle by) {
  Rope& rope = *ropes[ropeIndex];
  if (!rope.cuttable || !rope.handEnd || !rope.kiteEnd || segment + 1 >= rope.chain.size()) return;
  Kite& kite = *kites[rope.kite];
  // Part the segment where it was sawn, but not within a tenth of its ends: a sliver of a
  // link would be far stiffer than its neighbours.
  const double s = std::clamp(at, 0.1, 0.9);
  btSoftBody* sb = rope.body;
  const int node0 = rope.chain[segment], node1 = rope.chain[segment + 1];
  const int added = sb->m_nodes.size();
  // Bullet's cut: two new nodes at the cut point, the link split into two that end there
  // (the first from node0, the second to node1). Its new nodes weigh 1 kg each (STACK.md):
  // their masses are set below, and the links are rebuilt from the two chains.
  if (!sb->cutLink(node0, node1, static_cast<btScalar>(s))) return;
  const int handSide = added, kiteSide = added + 1;
  const double restM = rope.restLengthsM[segment];
  auto piece = std::make_unique<Rope>();
  Rope& free = *piece;
  free.body = sb;
  free.ownsBody = false;
  free.isString = true;
  free.kite = rope.kite;
  free.handEnd = false;
  free.kiteEnd = true;
  free.drag = rope.drag;
  free.massPerMeterKg = rope.massPerMeterKg;
  free.segmentLengthM = rope.segmentLengthM;
  free.maxStrain = rope.maxStrain;
  free.maxLengthM = rope.maxLengthM;
  free.abrasiveness = rope.abrasiveness;
  free.cutStrengthNm = rope.cutStrengthNm;
  free.cuttable = false;
  free.chain.push_back(kiteSide);
  free.chain.insert(free.chain.end(), rope.chain.begin() + segment + 1, rope.chain.end());
  free.restLengthsM.push_back((1.0 - s) * restM);
  free.restLengthsM.insert(free.restLengthsM.end(), rope.restLengthsM.begin() + segment + 1, rope.restLengthsM.end());
  free.wearNm.push_back(0.0);
  free.wearNm.insert(free.wearNm.end(), rope.wearNm.begin() + segment + 1, rope.wearNm.end());
  // The flyer's piece: from the hand to the cut.
  rope.chain.resize(segment + 1);
  rope.chain.push_back(handSide);
  rope.restLengthsM.resize(segment);
  rope.restLengthsM.push_back(s * restM);
  rope.wearNm.resize(segment);
  rope.wearNm.push_back(0.0);
  rope.kiteEnd = false;
  rope.cuttable = false;
  const int freeIndex = static_cast<int>(ropes.size());
  rope.sibling = freeIndex;
  free.sibling = static_cast<int>(ropeIndex);
  ropes.push_back(std::move(piece));
  for (std::size_t i = 0; i < rope.chain.size(); ++i) setNodeMasses(rope, i);
  for (std::size_t i = 0; i < free.chain.size(); ++i) setNodeMasses(free, i);
  relink(rope);
  kite.freeRope = freeIndex;
  kite.reading.lengthM = 0.0;
  for (double l : rope.restLengthsM) kite.reading.lengthM += l;
  kite.reading.segments = static_cast<int>(rope.restLengthsM.size());
  const Vec3 point = toVec(sb->m_nodes[handSide].m_x);
  kite.wear.cut = true;
  kite.wear.cutStep = steps + 1;
  kite.wear.cutBy = by;
  kite.wear.cutPointWorldM = point;
  cuts.push_back(CutEvent{KiteHandle{rope.kite}, by, steps + 1, point});
}

std::span<const StringContact> PhysicsWorld::contacts() const { return m_impl->contacts; }

LineWear PhysicsWorld::lineWear(KiteHandle kite) const {
  const Kite* k = m_impl->kite(kite);
  if (!k || k->stringRope < 0) return {};
  LineWear out = k->wear;
  out.maxWearFraction = 0.0;
  out.mostWornSegment = -1;
  for (int r : {k->stringRope, k->freeRope}) {
    if (r < 0) continue;
    const Rope& rope = *m_impl->ropes[static_cast<std::size_t>(r)];
    for (std::size_t j = 0; j < rope.wearNm.size(); ++j) {
      const double f = std::min(1.0, rope.wearNm[j] / rope.cutStrengthNm);
      if (f > out.maxWearFraction) {
        out.maxWearFraction = f;
        out.mostWornSegment = r == k->stringRope ? static_cast<int>(j) : -1;
      }
    }
  }
  if (out.cut) out.maxWearFraction = 1.0;
  return out;
}

void PhysicsWorld::lineWearFractions(KiteHandle kite, std::span<double> out) const {
  const Kite* k = m_impl->kite(kite);
  if (!k || k->stringRope < 0) return;
  const Rope& rope = *m_impl->ropes[static_cast<std::size_t>(k->stringRope)];
  assert(out.size() == rope.wearNm.size());
  for (std::size_t j = 0; j < rope.wearNm.size() && j < out.size(); ++j)
    out[j] = std::min(1.0, rope.wearNm[j] / rope.cutStrengthNm);
}

RopeHandle PhysicsWorld::freeLineOf(KiteHandle kite) const {
  const Kite* k = m_impl->kite(kite);
  return (k && k->freeRope >= 0) ? RopeHandle{static_cast<std::uint32_t>(k->freeRope)} : RopeHandle{};
}

std::span<const CutEvent> PhysicsWorld::cuts() const { return m_impl->cuts; }

Vec3 PhysicsWorld::ropeContactForce(RopeHandle rope) const {
  const Rope* r = m_impl->rope(rope);
  return r ? r->contactForceWorldN : Vec3::Zero();
}

Status PhysicsWorld::cutString(KiteHandle kite, double fractionFromHand) {
  Kite* k = m_impl->kite(kite);
  if (!k || k->stringRope < 0) return makeError("", "cutString", "no such kite, or it has no string");
  if (!(fractionFromHand >= 0.0 && fractionFromHand <= 1.0))
    return makeError("", "cutString", "expected a fraction of the line from 0 to 1");
  if (k->wear.cut) return Status::success();
  Rope& rope = *m_impl->ropes[static_cast<std::size_t>(k->stringRope)];
  double totalM = 0.0;
  for (double l : rope.restLengthsM) totalM += l;
  double remainingM = fractionFromHand * totalM;
  std::size_t segment = 0;
  while (segment + 1 < rope.restLengthsM.size() && remainingM > rope.restLengthsM[segment]) {
    remainingM -= rope.restLengthsM[segment];
    ++segment;
  }
  m_impl->cutRope(static_cast<std::uint32_t>(k->stringRope), static_cast<std::uint32_t>(segment),
                  remainingM / rope.restLengthsM[segment], KiteHandle{});
  return Status::success();
}

}  // namespace tako::physics
