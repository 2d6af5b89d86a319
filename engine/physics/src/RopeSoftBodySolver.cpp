#include "RopeSoftBodySolver.h"

#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyInternals.h>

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

void RopeSoftBodySolver::solveConstraints(btScalar /*solverdt: Bullet's body solve uses m_sst*/) {
  for (int b = 0; b < m_softBodySet.size(); ++b) {
    btSoftBody& sb = *m_softBodySet[b];
    if (!sb.isActive()) continue;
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
    // Positions: Bullet's solvers in the body's sequence, piterations times.
    for (int iteration = 0; iteration < sb.m_cfg.piterations; ++iteration) {
      const btScalar ti = static_cast<btScalar>(iteration) / static_cast<btScalar>(sb.m_cfg.piterations);
      for (int k = 0; k < sb.m_cfg.m_psequence.size(); ++k) btSoftBody::getSolver(sb.m_cfg.m_psequence[k])(&sb, 1, ti);
    }
    // Velocities from the position change, damped by kDP; forces cleared.
    if (sb.m_cfg.piterations > 0) {
      const btScalar vc = s.isdt * (1 - sb.m_cfg.kDP);
      for (int i = 0, n = sb.m_nodes.size(); i < n; ++i) {
        btSoftBody::Node& node = sb.m_nodes[i];
        node.m_v = (node.m_x - node.m_q) * vc;
        node.m_f = btVector3(0, 0, 0);
      }
    }
  }
}

void RopeSoftBodySolver::updateSoftBodies() {}

}  // namespace tako::physics
