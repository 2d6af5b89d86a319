#include "RopeSoftBodySolver.h"

#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyInternals.h>

#include <algorithm>
#include <cassert>

namespace tako::physics {

bool RopeSoftBodySolver::supports(const btSoftBody& body) {
  const btSoftBody::Config& c = body.m_cfg;
  return body.m_faces.size() == 0 && body.m_tetras.size() == 0 && body.m_clusters.size() == 0 &&
         !body.m_pose.m_bframe && c.kLF <= 0 && c.kDG <= 0 && c.kPR == 0 && c.kVC <= 0 && c.collisions == 0 &&
         c.viterations == 0 && c.diterations == 0;
}

void RopeSoftBodySolver::predictMotion(btScalar solverdt) {
  for (int b = 0; b < m_softBodySet.size(); ++b) {
    btSoftBody& sb = *m_softBodySet[b];
    if (!sb.isActive()) continue;
    assert(supports(sb));
    // Pending constant updates, as Bullet does them (the face tree it would rebuild is empty).
    if (sb.m_bUpdateRtCst) {
      sb.m_bUpdateRtCst = false;
      sb.updateConstants();
    }
    // The solver state, as btSoftBody::predictMotion sets it (the constraint solve reads it).
    btSoftBody::SolverState& s = sb.m_sst;
    s.sdt = solverdt * sb.m_cfg.timescale;
    s.isdt = 1 / s.sdt;
    s.velmrg = s.sdt * 3;
    s.radmrg = sb.getCollisionShape()->getMargin();
    s.updmrg = s.radmrg * static_cast<btScalar>(0.25);
    // Gravity on every node with mass; applyForces adds nothing for a supported body
    // (no aerodynamics, pressure or volume), so it is skipped.
    sb.addVelocity(sb.getWorldInfo()->m_gravity * s.sdt);
    // Explicit integration with Bullet's clamp on the per-step velocity change, the same
    // operations in the same order as btSoftBody::predictMotion.
    const btScalar clampDeltaV = sb.getWorldInfo()->m_maxDisplacement / s.sdt;
    for (int i = 0, n = sb.m_nodes.size(); i < n; ++i) {
      btSoftBody::Node& node = sb.m_nodes[i];
      node.m_q = node.m_x;
      btVector3 deltaV = node.m_f * node.m_im * s.sdt;
      for (int c = 0; c < 3; ++c) {
        if (deltaV[c] > clampDeltaV) deltaV[c] = clampDeltaV;
        if (deltaV[c] < -clampDeltaV) deltaV[c] = -clampDeltaV;
      }
      node.m_v += deltaV;
      node.m_x += node.m_v * s.sdt;
      node.m_f = btVector3(0, 0, 0);
    }
    // Contacts come only from soft-body collisions, which are off: these stay empty.
    if (sb.m_rcontacts.size() > 0) sb.m_rcontacts.clear();
    if (sb.m_scontacts.size() > 0) sb.m_scontacts.clear();
  }
}

void RopeSoftBodySolver::prepareConstraints(btSoftBody& sb) {
  const btSoftBody::SolverState& s = sb.m_sst;
  // Links: the gradient and its weight at the start positions (btSoftBody::solveConstraints).
  for (int i = 0, n = sb.m_links.size(); i < n; ++i) {
    btSoftBody::Link& l = sb.m_links[i];
    l.m_c3 = l.m_n[1]->m_q - l.m_n[0]->m_q;
    l.m_c2 = 1 / (l.m_c3.length2() * l.m_c0);
  }
  // Anchors: the impulse matrix of node and body at the anchor point.
  for (int i = 0, n = sb.m_anchors.size(); i < n; ++i) {
    btSoftBody::Anchor& a = sb.m_anchors[i];
    const btVector3 ra = a.m_body->getWorldTransform().getBasis() * a.m_local;
    a.m_c0 = ImpulseMatrix(s.sdt, a.m_node->m_im, a.m_body->getInvMass(), a.m_body->getInvInertiaTensorWorld(), ra);
    a.m_c1 = ra;
    a.m_c2 = s.sdt * a.m_node->m_im;
    a.m_body->activate();
  }
}

void RopeSoftBodySolver::solvePositions(btSoftBody& sb, int firstIteration, int iterations) {
  // Positions: Bullet's solvers in the body's sequence, piterations times; for a chain,
  // the same operations as a wavefront (RopeSoftBodySolver.h). Iterations in rounds are
  // the same operations as all at once (each iteration reads only the last one's result).
  if (iterations <= 0) return;
  if (fillChain(sb)) {
    solvePositionsWavefront(sb, iterations);
    ++m_wavefrontSolves;
  } else {
    for (int iteration = firstIteration; iteration < firstIteration + iterations; ++iteration) {
      const btScalar ti = static_cast<btScalar>(iteration) / static_cast<btScalar>(sb.m_cfg.piterations);
      for (int k = 0; k < sb.m_cfg.m_psequence.size(); ++k) btSoftBody::getSolver(sb.m_cfg.m_psequence[k])(&sb, 1, ti);
    }
  }
}

void RopeSoftBodySolver::updateVelocities(btSoftBody& sb) {
  // Velocities from the position change, damped by kDP; forces cleared.
  if (sb.m_cfg.piterations > 0) {
    const btScalar vc = sb.m_sst.isdt * (1 - sb.m_cfg.kDP);
    for (int i = 0, n = sb.m_nodes.size(); i < n; ++i) {
      btSoftBody::Node& node = sb.m_nodes[i];
      node.m_v = (node.m_x - node.m_q) * vc;
      node.m_f = btVector3(0, 0, 0);
    }
  }
}

void RopeSoftBodySolver::solveConstraints(btScalar /*solverdt: Bullet's body solve uses m_sst*/) {
  if (m_hook == nullptr || !m_hook->active()) {
    // Body after body, as btSoftBody::solveConstraints does.
    for (int b = 0; b < m_softBodySet.size(); ++b) {
      btSoftBody& sb = *m_softBodySet[b];
      if (!sb.isActive()) continue;
      prepareConstraints(sb);
      solvePositions(sb, 0, sb.m_cfg.piterations);
      updateVelocities(sb);
    }
    return;
  }
  // With contact: the bodies in contact have their iterations in rounds, the hook
  // between them; the others are solved as without a hook.
  for (int b = 0; b < m_softBodySet.size(); ++b) {
    btSoftBody& sb = *m_softBodySet[b];
    if (!sb.isActive()) continue;
    prepareConstraints(sb);
    if (!m_hook->involves(sb)) solvePositions(sb, 0, sb.m_cfg.piterations);
  }
  for (int round = 0; round < kHookRounds; ++round) {
    for (int b = 0; b < m_softBodySet.size(); ++b) {
      btSoftBody& sb = *m_softBodySet[b];
      if (!sb.isActive() || !m_hook->involves(sb)) continue;
      const int total = sb.m_cfg.piterations;
      const int first = total * round / kHookRounds, last = total * (round + 1) / kHookRounds;
      solvePositions(sb, first, last - first);
    }
    // Not after the last round: the links have the last word, so that the contact's
    // pushes do not leave the lines stretched for the velocity update.
    if (round + 1 < kHookRounds) m_hook->afterRound(round, kHookRounds);
  }
  for (int b = 0; b < m_softBodySet.size(); ++b)
    if (m_softBodySet[b]->isActive()) updateVelocities(*m_softBodySet[b]);
}

bool RopeSoftBodySolver::fillChain(btSoftBody& sb) {
  const int links = sb.m_links.size();
  if (links == 0 || sb.m_cfg.piterations < 2 || sb.m_rcontacts.size() > 0 || sb.m_scontacts.size() > 0) return false;
  // The sequence must be anchors (at most once) before links (exactly once); contact
  // solvers are allowed anywhere, as their contact lists are empty.
  bool anchorsSeen = false, linksSeen = false;
  for (int k = 0; k < sb.m_cfg.m_psequence.size(); ++k) {
    switch (sb.m_cfg.m_psequence[k]) {
      case btSoftBody::ePSolver::Anchors:
        if (anchorsSeen || linksSeen) return false;
        anchorsSeen = true;
        break;
      case btSoftBody::ePSolver::Linear:
        if (linksSeen) return false;
        linksSeen = true;
        break;
      case btSoftBody::ePSolver::RContacts:
      case btSoftBody::ePSolver::SContacts:
        break;
      default:
        return false;
    }
  }
  if (!linksSeen) return false;
  // One chain: link j ends where link j+1 starts.
  m_chain.resize(static_cast<std::size_t>(links) + 1);
  m_chain[0] = sb.m_links[0].m_n[0];
  for (int j = 0; j < links; ++j) {
    const btSoftBody::Link& l = sb.m_links[j];
    if (l.m_n[0] != m_chain[static_cast<std::size_t>(j)]) return false;
    m_chain[static_cast<std::size_t>(j) + 1] = l.m_n[1];
  }
  // Anchors: each on a chain node, each on its own rigid body (so that their impulses on
  // bodies keep Bullet's order), run just before link max(m − 1, 0) of their iteration.
  const int anchors = anchorsSeen ? sb.m_anchors.size() : 0;
  m_anchorSlot.resize(static_cast<std::size_t>(anchors));
  for (int i = 0; i < anchors; ++i) {
    const btSoftBody::Anchor& a = sb.m_anchors[i];
    for (int k = 0; k < i; ++k)
      if (sb.m_anchors[k].m_body == a.m_body) return false;
    int position = -1;
    for (int m = 0; m <= links; ++m)
      if (m_chain[static_cast<std::size_t>(m)] == a.m_node) {
        if (position >= 0) return false;  // a node twice: not a simple chain
        position = m;
      }
    if (position < 0) return false;
    m_anchorSlot[static_cast<std::size_t>(i)] = position > 0 ? position - 1 : 0;
  }
  return true;
}

void RopeSoftBodySolver::solvePositionsWavefront(btSoftBody& sb, int iterations) {
  const int links = sb.m_links.size();
  const int anchors = static_cast<int>(m_anchorSlot.size());
  // Bullet's anchor and link solves with kst = 1 (btSoftBody::PSolve_Anchors, PSolve_Links).
  const btScalar kAHR = sb.m_cfg.kAHR * 1;
  const btScalar dt = sb.m_sst.sdt;
  auto solveAnchor = [&](btSoftBody::Anchor& a) {
    btSoftBody::Node& n = *a.m_node;
    const btVector3 wa = a.m_body->getWorldTransform() * a.m_local;
    const btVector3 va = a.m_body->getVelocityInLocalPoint(a.m_c1) * dt;
    const btVector3 vb = n.m_x - n.m_q;
    const btVector3 vr = (va - vb) + (wa - n.m_x) * kAHR;
    const btVector3 impulse = a.m_c0 * vr * a.m_influence;
    n.m_x += impulse * a.m_c2;
    a.m_body->applyImpulse(-impulse, a.m_c1);
  };
  auto solveLink = [](btSoftBody::Link& l) {
    if (!(l.m_c0 > 0)) return;
    btSoftBody::Node& a = *l.m_n[0];
    btSoftBody::Node& b = *l.m_n[1];
    const btVector3 del = b.m_x - a.m_x;
    const btScalar len = del.length2();
    if (!(l.m_c1 + len > SIMD_EPSILON)) return;
    const btScalar k = ((l.m_c1 - len) / (l.m_c0 * (l.m_c1 + len))) * 1;
    a.m_x -= del * (k * a.m_im);
    b.m_x += del * (k * b.m_im);
  };
  // Time t runs link t − 2k of every iteration k in range, each anchor of iteration k
  // at time slot + 2k before those links. Items at one time touch disjoint nodes (links
  // two apart; an anchor's node is on no link of another iteration at that time), so
  // their order within t does not matter, as long as an anchor precedes its own link.
  const int lastTime = (links - 1) + 2 * (iterations - 1);
  for (int t = 0; t <= lastTime; ++t) {
    for (int i = 0; i < anchors; ++i) {
      const int lag = t - m_anchorSlot[static_cast<std::size_t>(i)];
      if (lag >= 0 && lag % 2 == 0 && lag / 2 < iterations) solveAnchor(sb.m_anchors[i]);
    }
    const int kFirst = t >= links ? (t - links) / 2 + 1 : 0;
    const int kLast = std::min(iterations - 1, t / 2);
    for (int k = kFirst; k <= kLast; ++k) solveLink(sb.m_links[t - 2 * k]);
  }
}

void RopeSoftBodySolver::updateSoftBodies() {}

}  // namespace tako::physics
