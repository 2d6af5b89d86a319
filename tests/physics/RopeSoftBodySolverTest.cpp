// The ropes' lean soft-body solver must move a rope exactly as Bullet's default solver
// does: same integration, same constraint solve, the wavefront only reordering
// independent work. Two worlds step the same anchored rope under the same random loads;
// every node and body must agree to the last bit (tolerance zero: the solver claims the
// same floating-point operations on the same values, so any difference is a defect).

#include "RopeSoftBodySolver.h"

#include "tako/core/Rng.h"

#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace tako::physics {
namespace {

// One Bullet world with a rope from a light "hand" body to a heavy "kite" body; the rope's
// links are appended in chain order, or shuffled to force Bullet's own sweep.
struct RopeWorld {
  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::unique_ptr<RopeSoftBodySolver> ropeSolver;
  std::unique_ptr<btSoftRigidDynamicsWorld> world;
  btSphereShape sphere{0.01f};
  btBoxShape box{btVector3(0.4f, 0.3f, 0.01f)};
  std::unique_ptr<btRigidBody> hand, kite;
  std::unique_ptr<btSoftBody> rope;

  static constexpr int kNodes = 41;
  static constexpr int kSpare = 10;  // parked, massless, unlinked nodes as the reel keeps

  RopeWorld(bool lean, bool shuffledLinks) {
    if (lean) ropeSolver = std::make_unique<RopeSoftBodySolver>();
    world = std::make_unique<btSoftRigidDynamicsWorld>(&dispatcher, &broadphase, &solver, &config, ropeSolver.get());
    world->setGravity(btVector3(0, -9.81f, 0));
    world->getWorldInfo().m_gravity = btVector3(0, -9.81f, 0);
    world->getWorldInfo().m_sparsesdf.Initialize();
    hand = makeBody(0.001f, &sphere, btVector3(0, 1.5f, 0));
    hand->setGravity(btVector3(0, 0, 0));
    kite = makeBody(0.2f, &box, btVector3(16, 13, 1));
    kite->setLinearVelocity(btVector3(0.5f, 1.0f, -0.3f));
    kite->setAngularVelocity(btVector3(0.2f, -0.1f, 0.4f));

    std::vector<btVector3> x(kNodes + kSpare, btVector3(0, 1.5f, 0));
    std::vector<btScalar> m(kNodes + kSpare, 0);
    for (int i = 0; i < kNodes; ++i) {
      const btScalar t = static_cast<btScalar>(i) / (kNodes - 1);
      x[static_cast<std::size_t>(i)] = btVector3(16 * t, 1.5f + 11.5f * t, 1 * t);
      m[static_cast<std::size_t>(i)] = 0.0005f;
    }
    rope = std::make_unique<btSoftBody>(&world->getWorldInfo(), kNodes + kSpare, x.data(), m.data());
    rope->m_cfg.piterations = 15;
    rope->m_cfg.kDP = 0.005f;
    rope->m_cfg.collisions = 0;
    rope->m_materials[0]->m_kLST = 1;
    std::vector<int> order;
    for (int j = 0; j + 1 < kNodes; ++j) order.push_back(j);
    if (shuffledLinks) std::swap(order[3], order[17]);
    for (int j : order) {
      rope->appendLink(j, j + 1);
      btSoftBody::Link& l = rope->m_links[rope->m_links.size() - 1];
      l.m_rl = 0.49f;  // slightly shorter than laid out: the line starts taut
      l.m_c1 = l.m_rl * l.m_rl;
    }
    rope->m_bUpdateRtCst = false;
    rope->updateLinkConstants();
    rope->setActivationState(DISABLE_DEACTIVATION);
    world->addSoftBody(rope.get(), 1 << 9, 0);
    rope->appendAnchor(kNodes - 1, kite.get(), btVector3(0, 0.1f, 0), true, 1);
    rope->appendAnchor(0, hand.get(), btVector3(0, 0, 0), true, 1);
  }

  ~RopeWorld() {
    world->removeSoftBody(rope.get());
    world->removeRigidBody(hand.get());
    world->removeRigidBody(kite.get());
  }

  std::unique_ptr<btRigidBody> makeBody(btScalar mass, btCollisionShape* shape, const btVector3& at) {
    btVector3 inertia;
    shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, inertia);
    ci.m_startWorldTransform.setIdentity();
    ci.m_startWorldTransform.setOrigin(at);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);
    world->addRigidBody(body.get(), 1 << 8, 0);
    return body;
  }

  // One step with the same pseudo-random wind loads on every node and the kite.
  void step(Rng& rng) {
    for (int i = 0; i < kNodes; ++i) {
      const btVector3 f(static_cast<btScalar>(rng.normal(0.002, 0.001)), static_cast<btScalar>(rng.normal(0.0, 0.001)),
                        static_cast<btScalar>(rng.normal(0.0, 0.001)));
      rope->addForce(f, i);
    }
    kite->applyCentralForce(btVector3(static_cast<btScalar>(rng.normal(2.0, 0.5)), static_cast<btScalar>(rng.normal(3.0, 0.5)), 0));
    world->stepSimulation(0.001f, 0, 0.001f);
  }
};

void expectSameBits(const btVector3& a, const btVector3& b, const char* what, int index) {
  for (int c = 0; c < 3; ++c) EXPECT_EQ(a[c], b[c]) << what << " " << index << " component " << c;
}

void compareRuns(bool shuffledLinks) {
  RopeWorld bullet(false, shuffledLinks), lean(true, shuffledLinks);
  Rng rngA(7), rngB(7);
  for (int s = 0; s < 300; ++s) {
    bullet.step(rngA);
    lean.step(rngB);
  }
  for (int i = 0; i < RopeWorld::kNodes + RopeWorld::kSpare; ++i) {
    expectSameBits(bullet.rope->m_nodes[i].m_x, lean.rope->m_nodes[i].m_x, "node position", i);
    expectSameBits(bullet.rope->m_nodes[i].m_v, lean.rope->m_nodes[i].m_v, "node velocity", i);
  }
  expectSameBits(bullet.kite->getWorldTransform().getOrigin(), lean.kite->getWorldTransform().getOrigin(), "kite position", 0);
  expectSameBits(bullet.kite->getLinearVelocity(), lean.kite->getLinearVelocity(), "kite velocity", 0);
  expectSameBits(bullet.kite->getAngularVelocity(), lean.kite->getAngularVelocity(), "kite spin", 0);
  expectSameBits(bullet.hand->getLinearVelocity(), lean.hand->getLinearVelocity(), "hand sensor velocity", 0);
  // The rope moved: a comparison of two ropes at rest would prove nothing.
  EXPECT_GT((lean.rope->m_nodes[20].m_x - btVector3(8, 7.25f, 0.5f)).length(), 0.01f);
  // The wavefront ran for a chain in order, and Bullet's sweep for shuffled links.
  if (shuffledLinks) EXPECT_EQ(lean.ropeSolver->wavefrontSolves(), 0);
  else EXPECT_EQ(lean.ropeSolver->wavefrontSolves(), 300);
}

TEST(RopeSoftBodySolver, ChainMatchesBulletsDefaultSolverBitForBit) { compareRuns(false); }

TEST(RopeSoftBodySolver, UnorderedLinksFallBackToBulletsSweepBitForBit) { compareRuns(true); }

}  // namespace
}  // namespace tako::physics
